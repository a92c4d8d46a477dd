//! Ports no original routine: a run in memory: the state, the step counter, and the code
//! that advances it.
//!
//! Not a routine of either original: it holds what SPHM's `time_integration` keeps in
//! its local variables between two passes of its loop, so that the run driver can save,
//! check and stop between steps. `engine = "literal"` steps with the literal port
//! ([`crate::time_integration::time_step`]; `sph.NNPS` picks its search), `engine =
//! "fast"` with the fast engine ([`crate::engine::fast::FastEngine`]), or with the
//! literal port and one line saying why, where the fast engine does not support a switch
//! ([`crate::engine::fast::unsupported`]); after each step the state is checked
//! ([`crate::app::stability`]).

use crate::app::config::{Config, EngineChoice};
use crate::app::scene::{check_scene, Scene};
use crate::app::stability::check_state;
use crate::engine::fast::{unsupported, FastEngine};
use crate::paper::body::BodyLoad;
use crate::particles::Particles;
use crate::scheme::keys::Setup;
use crate::scheme::step::{initial_state, Scheme};
use crate::single_step::Rates;
use crate::time_integration::{time_step, TimeState};
use anyhow::Result;

/// What advances the state.
#[derive(Clone, Debug)]
enum Stepper<const D: usize> {
    /// The literal routines: the rates and the bodies' loads of the last step, and the
    /// passes of the step (SPHM's `single_step` itself where they are its calls).
    Literal(Rates<D>, Vec<BodyLoad>, Box<Scheme<D>>),
    /// The fast engine, with its scratch.
    Fast(Box<FastEngine<D>>),
}

/// A run: the configuration, the state and the time-stepping bookkeeping (SPHM's `tip`).
#[derive(Clone, Debug)]
pub struct Simulation<const D: usize> {
    pub cfg: Config,
    pub params: Setup,
    pub parts: Particles<D>,
    /// Number of the last completed step (SPHM `current_ts`).
    pub its: usize,
    /// Simulated time after the last completed step.
    pub time: f64,
    /// `tip.dt`: the time step of the last completed step (or the first, before any).
    pub dt: f64,
    /// The limits of the scene, from the state the run started (or restarted) from.
    pub scene: Scene,
    /// The time of that state.
    scene_time: f64,
    stepper: Stepper<D>,
    /// `cfg` as TOML, made once (a restart file holds it, written at every save).
    toml: std::sync::OnceLock<String>,
}

/// What one step did.
#[derive(Clone, Copy, Debug)]
pub struct StepInfo {
    pub its: usize,
    pub time: f64,
    pub dt: f64,
}

/// The rates the next step's predictor reads, as flat arrays (SPHM `tip.dvdt` and
/// `tip.avg_v` row by row, `tip.dedt`, `tip.drhodt`): what a restart file keeps.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SavedRates {
    pub dvdt: Vec<f64>,
    pub dedt: Vec<f64>,
    pub drhodt: Vec<f64>,
    pub avg_v: Vec<f64>,
    /// The floating bodies' loads, which a dummy-particle body's next step reads
    /// (crate::beyond::dummy_body): force x, y and torque of each in 2D; force x, y, z and
    /// torque x, y, z of each in 3D ([`body_load_row`]).
    pub bodies: Vec<f64>,
}

impl<const D: usize> Simulation<D> {
    /// The initial state of `cfg.example` at step `tip.nstart`.
    pub fn new(cfg: &Config) -> Result<Self> {
        cfg.validate()?;
        let params = cfg.setup();
        let parts = initial_state::<D>(&params);
        crate::app::config_checks::region_problem(&cfg.geom, &parts)?;
        Ok(Self::from_particles(cfg, parts))
    }

    /// A run that starts from the given particles.
    pub fn from_particles(cfg: &Config, parts: Particles<D>) -> Self {
        let params = cfg.setup();
        let stepper = match cfg.engine {
            EngineChoice::Literal => literal(&params),
            EngineChoice::Fast => match unsupported(&params) {
                None => Stepper::Fast(Box::new(FastEngine::new(&params))),
                Some(why) => {
                    say_once(format!(
                        "engine = \"fast\" does not support {why} yet: this run steps with \
                         the literal engine"
                    ));
                    literal(&params)
                }
            },
        };
        Simulation {
            cfg: cfg.clone(),
            its: params.tip.nstart,
            time: 0.0,
            dt: params.tip.dt,
            scene: Scene::of(cfg, &parts),
            scene_time: 0.0,
            params,
            parts,
            stepper,
            toml: std::sync::OnceLock::new(),
        }
    }

    /// The configuration as TOML ([`Config::to_toml`]), made once.
    pub fn config_toml(&self) -> &str {
        self.toml.get_or_init(|| self.cfg.to_toml())
    }

    /// Take the current state as the one the scene's limits start from (a restart).
    pub fn rebase_scene(&mut self) {
        self.scene = Scene::of(&self.cfg, &self.parts);
        self.scene_time = self.time;
    }

    /// The checks of a step on the current state (the initial or restarted state of a
    /// run, before its first step): every field sound, inside the scene.
    pub fn check(&self) -> Result<()> {
        check_state(&self.parts, &self.cfg.geom, self.its)?;
        check_scene(
            &self.parts,
            &self.scene,
            self.its,
            self.time - self.scene_time,
        )
    }

    /// One pass of the time loop; fails (and says where) when the state goes bad.
    pub fn step(&mut self) -> Result<StepInfo> {
        match &mut self.stepper {
            Stepper::Literal(rates, loads, scheme) => {
                let mut ts = TimeState {
                    its: self.its,
                    time: self.time,
                    dt: self.dt,
                    rates: std::mem::take(rates),
                };
                let done = if scheme.originals_only() {
                    time_step(&mut self.parts, &self.params, &mut ts)
                } else {
                    scheme.time_step(&mut self.parts, &self.params, &mut ts, loads)
                };
                (self.its, self.time, self.dt) = (ts.its, ts.time, ts.dt);
                *rates = ts.rates;
                done?;
            }
            Stepper::Fast(engine) => {
                engine.step(&mut self.parts, &mut self.its, &mut self.time, &mut self.dt)?;
            }
        }
        self.check()?;
        Ok(StepInfo {
            its: self.its,
            time: self.time,
            dt: self.dt,
        })
    }

    /// The rates of the last step, flat.
    pub fn saved_rates(&self) -> SavedRates {
        match &self.stepper {
            Stepper::Literal(r, loads, _) => SavedRates {
                dvdt: r.dvdt.as_flattened().to_vec(),
                dedt: r.dedt.clone(),
                drhodt: r.drhodt.clone(),
                avg_v: r.avg_v.as_flattened().to_vec(),
                bodies: loads.iter().flat_map(body_load_row::<D>).collect(),
            },
            Stepper::Fast(e) => SavedRates {
                dvdt: e.rates.dvdt.clone(),
                dedt: e.rates.dedt.clone(),
                drhodt: e.rates.drhodt.clone(),
                avg_v: e.rates.avg_v.clone(),
                bodies: e.rates.bodies.iter().flat_map(body_load_row::<D>).collect(),
            },
        }
    }

    /// Continue from saved rates (a restart).
    pub fn restore_rates(&mut self, saved: SavedRates) {
        match &mut self.stepper {
            Stepper::Literal(r, loads, _) => {
                *r = Rates {
                    dvdt: rows(&saved.dvdt),
                    dedt: saved.dedt,
                    drhodt: saved.drhodt,
                    avg_v: rows(&saved.avg_v),
                };
                *loads = saved
                    .bodies
                    .chunks_exact(body_load_width::<D>())
                    .map(body_load_of_row::<D>)
                    .collect();
            }
            Stepper::Fast(e) => {
                e.rates.dvdt = saved.dvdt;
                e.rates.dedt = saved.dedt;
                e.rates.drhodt = saved.drhodt;
                e.rates.avg_v = saved.avg_v;
                e.rates.bodies = saved
                    .bodies
                    .chunks_exact(body_load_width::<D>())
                    .map(body_load_of_row::<D>)
                    .collect();
            }
        }
    }

    /// Whether the fast engine steps this run.
    pub fn uses_engine(&self) -> bool {
        matches!(self.stepper, Stepper::Fast(_))
    }

    /// Forget the engine's candidate (Verlet) list, so that the next step searches the
    /// cells again (the pairs are the same either way; for tests and benchmarks).
    pub fn forget_candidates(&mut self) {
        if let Stepper::Fast(e) = &mut self.stepper {
            e.forget_candidates();
        }
    }

    /// How many times the engine's cell list has built its candidate list (0 without
    /// the engine).
    pub fn candidate_builds(&self) -> usize {
        match &self.stepper {
            Stepper::Fast(e) => e.candidate_builds(),
            Stepper::Literal(..) => 0,
        }
    }

    /// The pairs of every step so far, added up (the fast engine counts them; `None`
    /// under the literal port, whose searches find the same pairs).
    pub fn pair_steps(&self) -> Option<u64> {
        match &self.stepper {
            Stepper::Fast(e) => Some(e.pair_steps()),
            Stepper::Literal(..) => None,
        }
    }

    /// The fast engine of this run, if it has one (for tests and benchmarks).
    pub fn engine_mut(&mut self) -> Option<&mut FastEngine<D>> {
        match &mut self.stepper {
            Stepper::Fast(e) => Some(e),
            Stepper::Literal(..) => None,
        }
    }
}

/// Set (by `sphm run --quiet`) to keep the notes of [`say_once`] off the terminal.
pub static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The stepper of the literal routines, before the first step.
fn literal<const D: usize>(p: &Setup) -> Stepper<D> {
    Stepper::Literal(Rates::default(), Vec::new(), Box::new(Scheme::new(p)))
}

/// Print `line` on stderr, once per process (a benchmark makes many runs of one
/// configuration).
fn say_once(line: String) {
    use std::sync::Mutex;
    static SAID: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let mut said = SAID.lock().unwrap_or_else(|e| e.into_inner());
    if !said.contains(&line) && !QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        eprintln!("{line}");
        said.push(line);
    }
}

/// Rows of D numbers from a flat array (a trailing partial row is dropped).
fn rows<const D: usize>(flat: &[f64]) -> Vec<[f64; D]> {
    flat.chunks_exact(D)
        .map(|c| std::array::from_fn(|d| c[d]))
        .collect()
}

/// The real particles' state after the last step as text, each number to 12 digits (the
/// originals' fields in their order, under a line naming example, profile, step and
/// time): what `golden/` stores and what a probe compares against it.
pub fn state_text<const D: usize>(sim: &Simulation<D>) -> String {
    let p = &sim.parts;
    let mut s = format!(
        "# {} {} after step {} (t = {:.12e})\n",
        sim.cfg.example, sim.cfg.profile, sim.its, sim.time
    );
    s.push_str(&crate::app::output::header(p.dim()).join(","));
    s.push('\n');
    for i in 0..p.nrp {
        let mut row: Vec<String> = Vec::new();
        row.extend((0..D).map(|d| format!("{:.12e}", p.x[i][d])));
        row.extend((0..D).map(|d| format!("{:.12e}", p.v[i][d])));
        for v in [p.rho[i], p.p[i], p.e[i], p.hsml[i]] {
            row.push(format!("{v:.12e}"));
        }
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// Numbers of one body's load in the restart data: 3 in 2D (force x, y, torque z), 6 in
/// 3D (force and torque x, y, z).
pub fn body_load_width<const D: usize>() -> usize {
    if D == 3 {
        6
    } else {
        3
    }
}

/// One body's load as the restart data holds it ([`body_load_width`]).
pub fn body_load_row<const D: usize>(l: &crate::paper::rigid_body::BodyLoad) -> Vec<f64> {
    if D == 3 {
        let mut row = l.force.to_vec();
        row.extend(l.torque);
        row
    } else {
        vec![l.force[0], l.force[1], l.torque[2]]
    }
}

/// One body's load from its restart row ([`body_load_row`]).
pub fn body_load_of_row<const D: usize>(c: &[f64]) -> crate::paper::rigid_body::BodyLoad {
    if D == 3 {
        crate::paper::rigid_body::BodyLoad {
            force: [c[0], c[1], c[2]],
            torque: [c[3], c[4], c[5]],
        }
    } else {
        crate::paper::rigid_body::BodyLoad {
            force: [c[0], c[1], 0.0],
            torque: [0.0, 0.0, c[2]],
        }
    }
}
