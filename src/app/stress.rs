//! Ports no original routine: `sphm stress`: how far a run can be pushed before it fails,
//! and what it conserves.
//!
//! No original routine (neither SPHM nor Liu & Liu checks its state). Three tests of an
//! example under each profile:
//!
//! - dt sweep: the fixed time step is doubled from the preset's `tip.dt` until the run
//!   fails the checks of [`crate::app::stability`] within the simulated time t_end, then the
//!   bracket is bisected. The largest stable dt is compared with the CFL estimate of the
//!   adaptive step of SPHM paper Sec. 5.4.1 (Monaghan 1994,
//!   [`adaptive_dt_monaghan_1992`]: min(0.4 h/(c + 0.6(alpha c + beta max phi)),
//!   0.25 sqrt(h/|f|))), evaluated after every step of the run at the preset's dt, minimum
//!   over the run. Every trial runs at a fixed dt (`tip.ts_type = 1`, also for SPHM's
//!   adaptive cavity). "Stable" means: passes the checks; the printed result relative
//!   to dt0's shows whether a stable run is still right (a bounded run can be wrong).
//! - perturbation: the initial real particles are displaced by a uniform random amount in
//!   [-a, a] s_i per axis (s_i = (m_i/rho_i)^(1/d), the local spacing; ChaCha8 generator,
//!   seed `seed + sample`); the spread (mean, standard deviation, min, max) of one result
//!   measure over the samples: the L1 density error at the end for the shock tube, max |v|
//!   for the other examples.
//! - drift: a run of `long_factor` times the usual steps; total mass sum m_i, momentum
//!   sum m_i v_i and energy sum m_i (|v_i|^2/2 + e_i) of the real particles, their drift
//!   from the initial values. (The shock tube has no walls, so momentum and energy are
//!   conserved by the equations; SPHM's frozen energy breaks the energy balance. The
//!   cavity's lid does work and its walls exert forces, so there drift is expected.)

use crate::app::config::Config;
use crate::app::output::fmt_f64;
use crate::app::run::resolve;
use crate::app::shock_error::l1_density_error;
use crate::app::simulation::Simulation;
use crate::app::validate::integrate;
use crate::art_visc::art_visc;
use crate::direct_find::direct_find;
use crate::external_force::external_force;
use crate::parameters::{Example, TsType};
use crate::particles::Particles;
use crate::scheme::step::initial_state;
use crate::single_step::{adaptive_dt_monaghan_1992, smoothing_kernel};
use anyhow::{bail, Context, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::path::PathBuf;

/// At most this many steps at the preset dt when `--steps` is not given (the cavity's
/// 10000 steps are too long for a sweep).
pub const DEFAULT_MAX_STEPS: usize = 1000;
/// Fewest steps a trial of the dt sweep takes to t_end (fewer: stable whatever dt is).
pub const MIN_TRIAL_STEPS: usize = 10;
/// Most doublings (or halvings) of dt a sweep tries (2^30 ~ 10^9).
const MAX_DOUBLINGS: u32 = 30;
/// The three tests, in order.
pub const TESTS: &[&str] = &["dt", "perturb", "drift"];

/// Options of `sphm stress`.
#[derive(Clone, Debug, clap::Parser)]
#[command(name = "stress")]
pub struct StressOptions {
    /// Example name (shock-tube, shear-cavity, dam-collapse, box-3d).
    pub example: String,
    /// Profile (repeatable; default every profile the example has: dam-collapse has no
    /// liu).
    #[arg(long = "profile")]
    pub profiles: Vec<String>,
    /// Override any key, e.g. --set sph.skf=2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Tests to run: dt, perturb, drift (repeatable; default all).
    #[arg(long = "test")]
    pub tests: Vec<String>,
    /// Steps at the preset dt that define t_end = steps * dt (default: the preset's
    /// tip.max_nts, at most 1000).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Doublings of dt tried at most.
    #[arg(long, default_value_t = 8)]
    pub max_doublings: u32,
    /// Bisections of the stable/unstable bracket.
    #[arg(long, default_value_t = 4)]
    pub bisections: u32,
    /// Perturbed samples.
    #[arg(long, default_value_t = 8)]
    pub samples: usize,
    /// Perturbation amplitude a, a fraction of the local particle spacing.
    #[arg(long, default_value_t = 0.1)]
    pub amplitude: f64,
    /// Seed of the first perturbed sample (ChaCha8).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The long run has this many times the steps.
    #[arg(long, default_value_t = 10)]
    pub long_factor: usize,
    /// Directory for the CSV files (none: print only).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

impl StressOptions {
    /// The command line's defaults for `example`.
    pub fn new(example: &str) -> Self {
        <Self as clap::Parser>::parse_from(["stress", example])
    }
}

/// One trial of the dt sweep.
#[derive(Clone, Debug)]
pub struct DtTrial {
    pub dt: f64,
    pub steps: usize,
    /// None if the run completed; else the error.
    pub failure: Option<String>,
    /// L1 density error (shock tube) or max |v| at the end (others), NaN on failure.
    pub measure: f64,
}

/// The dt sweep of one profile.
#[derive(Clone, Debug)]
pub struct DtSweep {
    pub profile: String,
    pub dt0: f64,
    pub t_end: f64,
    pub trials: Vec<DtTrial>,
    /// Largest dt that completed (NaN if none did).
    pub dt_stable: f64,
    /// Smallest dt that failed (None if none did).
    pub dt_unstable: Option<f64>,
    /// Minimum over the run at dt0 of the Monaghan (1994) CFL estimate.
    pub dt_cfl: f64,
}

/// The perturbation spread of one profile.
#[derive(Clone, Debug)]
pub struct Spread {
    pub profile: String,
    pub measure_name: &'static str,
    pub unperturbed: f64,
    pub values: Vec<f64>,
    pub failures: Vec<String>,
    pub mean: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
}

/// Conserved totals at one time.
#[derive(Clone, Copy, Debug)]
pub struct Totals {
    pub t: f64,
    pub mass: f64,
    pub momentum: [f64; 3],
    pub energy: f64,
    /// Kinetic part sum m_i |v_i|^2 / 2 (in the cavity the internal part dwarfs it).
    pub kinetic: f64,
    /// sum m_i |v_i|: the scale of the momentum drift.
    pub momentum_scale: f64,
}

/// The long run of one profile.
#[derive(Clone, Debug)]
pub struct Drift {
    pub profile: String,
    pub steps: usize,
    pub failure: Option<String>,
    pub history: Vec<Totals>,
    /// |M - M0| / M0, max over the run.
    pub mass_drift: f64,
    /// |P - P0| / max_t sum m|v|, max over the run.
    pub momentum_drift: f64,
    /// |E - E0| / E0, max over the run, and at the end.
    pub energy_drift: f64,
    pub energy_drift_final: f64,
}

/// Totals of the real particles.
pub fn totals<const D: usize>(p: &Particles<D>, t: f64) -> Totals {
    let mut tot = Totals {
        t,
        mass: 0.0,
        momentum: [0.0; 3],
        energy: 0.0,
        kinetic: 0.0,
        momentum_scale: 0.0,
    };
    for i in 0..p.nrp {
        let m = p.mass[i];
        let mut v2 = 0.0;
        for d in 0..D {
            let v = p.v[i][d];
            tot.momentum[d] += m * v;
            v2 += v * v;
        }
        tot.mass += m;
        tot.energy += m * (0.5 * v2 + p.e[i]);
        tot.kinetic += 0.5 * m * v2;
        tot.momentum_scale += m * v2.sqrt();
    }
    tot
}

fn measure<const D: usize>(p: &Particles<D>, t: f64) -> f64 {
    match (p as &dyn std::any::Any).downcast_ref::<Particles<1>>() {
        Some(tube) => l1_density_error(tube, t),
        None => max_speed(p),
    }
}

fn measure_name(cfg: &Config) -> &'static str {
    if cfg.example == Example::ShockTube {
        "L1 density error"
    } else {
        "max |v| [m/s]"
    }
}

fn max_speed<const D: usize>(p: &Particles<D>) -> f64 {
    (0..p.nrp)
        .map(|i| (0..D).map(|d| p.v[i][d].powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
}

/// Run `cfg` at a fixed `dt` to `t_end`.
fn trial<const D: usize>(cfg: &Config, dt: f64, t_end: f64) -> Result<DtTrial> {
    let mut c = cfg.clone();
    c.tip.ts_type = TsType::Fixed;
    c.tip.dt = dt;
    c.validate()?;
    let steps = (t_end / dt - 1e-9).ceil().max(1.0) as usize;
    c.tip.max_nts = steps;
    Ok(match integrate::<D>(&c, None, None, |_| Ok(())) {
        Ok(sim) => DtTrial {
            dt,
            steps,
            failure: None,
            measure: measure(&sim.parts, sim.time),
        },
        Err(e) => DtTrial {
            dt,
            steps,
            failure: Some(format!("{e:#}")),
            measure: f64::NAN,
        },
    })
}

/// The dt sweep of `cfg` (its `tip.dt` is dt0, its `tip.max_nts` steps define t_end).
/// The CFL estimate of the adaptive step (Monaghan 1994) on the state of `sim`: its pairs,
/// artificial-viscosity phi and external force evaluated afresh with the literal routines.
fn cfl_estimate<const D: usize>(sim: &Simulation<D>) -> Result<f64> {
    let p = &sim.params;
    let ia = direct_find(&sim.parts, &smoothing_kernel(p), p.sph.max_nia)?;
    let max_phi = art_visc(&sim.parts, &ia, p.sph.alpha, p.sph.beta).max_phi;
    let f = if p.sph.ext_force {
        external_force(&sim.parts, &ia, &p.sph).magnitude
    } else {
        vec![0.0; sim.parts.tnp()]
    };
    Ok(adaptive_dt_monaghan_1992(
        &sim.parts,
        p.sph.alpha,
        p.sph.beta,
        max_phi,
        &f,
    ))
}

pub fn dt_sweep<const D: usize>(
    cfg: &Config,
    max_doublings: u32,
    bisections: u32,
) -> Result<DtSweep> {
    let dt0 = cfg.tip.dt;
    let t_end = dt0 * cfg.tip.max_nts as f64;
    // The CFL estimate along the run at dt0.
    let mut dt_cfl = f64::INFINITY;
    let mut c0 = cfg.clone();
    c0.tip.ts_type = TsType::Fixed;
    let base = integrate::<D>(&c0, None, None, |sim| {
        dt_cfl = dt_cfl.min(cfl_estimate(sim)?);
        Ok(())
    });
    let mut trials = vec![match base {
        Ok(sim) => DtTrial {
            dt: dt0,
            steps: cfg.tip.max_nts,
            failure: None,
            measure: measure(&sim.parts, sim.time),
        },
        Err(e) => DtTrial {
            dt: dt0,
            steps: cfg.tip.max_nts,
            failure: Some(format!("{e:#}")),
            measure: f64::NAN,
        },
    }];
    let (mut lo, mut hi) = if trials[0].failure.is_none() {
        (Some(dt0), None)
    } else {
        (None, Some(dt0))
    };
    // Upward by doubling (or downward by halving when dt0 itself fails), upward only as
    // long as a trial takes MIN_TRIAL_STEPS steps to t_end (a shorter one is stable
    // whatever dt is: the sweep then ends without a failure, and says so).
    for k in 1..=max_doublings.min(MAX_DOUBLINGS) {
        let dt = if lo.is_some() {
            dt0 * f64::from(1u32 << k)
        } else {
            dt0 / f64::from(1u32 << k)
        };
        if t_end / dt < MIN_TRIAL_STEPS as f64 {
            break;
        }
        let t = trial::<D>(cfg, dt, t_end)?;
        let ok = t.failure.is_none();
        trials.push(t);
        if ok {
            lo = Some(lo.map_or(dt, |l: f64| l.max(dt)));
            if hi.is_some() {
                break;
            }
        } else {
            hi = Some(hi.map_or(dt, |h: f64| h.min(dt)));
            if lo.is_some() {
                break;
            }
        }
    }
    if let (Some(mut l), Some(mut h)) = (lo, hi) {
        for _ in 0..bisections {
            let dt = 0.5 * (l + h);
            let t = trial::<D>(cfg, dt, t_end)?;
            if t.failure.is_none() {
                l = dt;
            } else {
                h = dt;
            }
            trials.push(t);
        }
        lo = Some(l);
        hi = Some(h);
    }
    Ok(DtSweep {
        profile: cfg.profile.to_string(),
        dt0,
        t_end,
        trials,
        dt_stable: lo.unwrap_or(f64::NAN),
        dt_unstable: hi,
        dt_cfl,
    })
}

/// Randomly displaced initial particles (real ones only), reproducible from `seed`.
pub fn perturbed<const D: usize>(cfg: &Config, amplitude: f64, seed: u64) -> Particles<D> {
    let mut p = initial_state::<D>(&cfg.setup());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let inv_d = 1.0 / D as f64;
    for i in 0..p.nrp {
        let spacing = (p.mass[i] / p.rho[i]).powf(inv_d);
        for d in 0..D {
            p.x[i][d] += amplitude * spacing * rng.random_range(-1.0..=1.0);
        }
    }
    p
}

/// The spread of the result measure over `samples` perturbed runs of `cfg`.
pub fn perturbation<const D: usize>(
    cfg: &Config,
    samples: usize,
    amplitude: f64,
    seed: u64,
) -> Result<Spread> {
    let base = integrate::<D>(cfg, None, None, |_| Ok(()))
        .with_context(|| format!("unperturbed {} {}", cfg.example, cfg.profile))?;
    let unperturbed = measure(&base.parts, base.time);
    let mut values = Vec::new();
    let mut failures = Vec::new();
    for s in 0..samples as u64 {
        let p = perturbed::<D>(cfg, amplitude, seed + s);
        match integrate(cfg, Some(p), None, |_| Ok(())) {
            Ok(sim) => values.push(measure(&sim.parts, sim.time)),
            Err(e) => failures.push(format!("seed {}: {e:#}", seed + s)),
        }
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    Ok(Spread {
        profile: cfg.profile.to_string(),
        measure_name: measure_name(cfg),
        unperturbed,
        mean,
        std: var.sqrt(),
        min: values.iter().copied().fold(f64::INFINITY, f64::min),
        max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        values,
        failures,
    })
}

/// The steps of the long run, `long_factor * cfg.tip.max_nts`, if a run can take them
/// (the configuration's estimate, [`crate::app::memory`]).
fn long_steps(cfg: &Config, long_factor: usize) -> Result<usize> {
    let too_long = || {
        anyhow::anyhow!(
            "--long-factor {long_factor} is not allowed: {long_factor} x {} steps is more than \
             a run may take",
            cfg.tip.max_nts
        )
    };
    let steps = cfg
        .tip
        .max_nts
        .checked_mul(long_factor)
        .ok_or_else(too_long)?;
    let mut c = cfg.clone();
    c.tip.max_nts = steps;
    c.validate()
        .map_err(|e| anyhow::anyhow!("--long-factor {long_factor} is not allowed: {e:#}"))?;
    Ok(steps)
}

/// The long run: `long_factor * cfg.tip.max_nts` steps, totals after every step.
pub fn drift<const D: usize>(cfg: &Config, long_factor: usize) -> Result<Drift> {
    let mut c = cfg.clone();
    c.tip.max_nts = long_steps(cfg, long_factor)?;
    let init = initial_state::<D>(&c.setup());
    let mut history = vec![totals(&init, 0.0)];
    let result = integrate::<D>(&c, None, None, |sim| {
        history.push(totals(&sim.parts, sim.time));
        Ok(())
    });
    let failure = result.err().map(|e| format!("{e:#}"));
    let t0 = history[0];
    let scale = history
        .iter()
        .map(|t| t.momentum_scale)
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut d = Drift {
        profile: cfg.profile.to_string(),
        steps: history.len() - 1,
        failure,
        mass_drift: 0.0,
        momentum_drift: 0.0,
        energy_drift: 0.0,
        energy_drift_final: 0.0,
        history: Vec::new(),
    };
    for t in &history {
        d.mass_drift = d.mass_drift.max((t.mass - t0.mass).abs() / t0.mass);
        let dp = (0..3)
            .map(|k| (t.momentum[k] - t0.momentum[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        d.momentum_drift = d.momentum_drift.max(dp / scale);
        d.energy_drift = d
            .energy_drift
            .max((t.energy - t0.energy).abs() / t0.energy.abs());
    }
    let last = history.last().copied().unwrap_or(t0);
    d.energy_drift_final = (last.energy - t0.energy) / t0.energy.abs();
    d.history = history;
    Ok(d)
}

/// Everything `sphm stress` measured.
#[derive(Clone, Debug, Default)]
pub struct StressReport {
    pub dt: Vec<DtSweep>,
    pub spread: Vec<Spread>,
    pub drift: Vec<Drift>,
}

/// `sphm stress <example>`: run the chosen tests for each profile and print them.
pub fn stress(opts: &StressOptions) -> Result<StressReport> {
    for t in &opts.tests {
        if !TESTS.contains(&t.as_str()) {
            bail!("--test {t:?} is not allowed: one of {TESTS:?}");
        }
    }
    if opts.samples == 0 || opts.long_factor == 0 {
        bail!("--samples and --long-factor must be positive");
    }
    if opts.steps == Some(0) {
        bail!("--steps 0 is not allowed: the steps at the preset dt that define t_end, at least 1");
    }
    if !(opts.amplitude.is_finite() && opts.amplitude >= 0.0) {
        bail!(
            "--amplitude {} is not allowed: a fraction of the spacing >= 0",
            opts.amplitude
        );
    }
    let want = |t: &str| opts.tests.is_empty() || opts.tests.iter().any(|x| x == t);
    let mut profiles = crate::app::profiles::profiles_or_all(&opts.profiles)?;
    if opts.profiles.is_empty() {
        // (Only the profiles that have the example, when none was asked for.)
        if let Ok(example) = crate::app::profiles::example(&opts.example) {
            profiles.retain(|&p| crate::app::profiles::preset(example, p).is_ok());
        }
    }
    let mut report = StressReport::default();
    // What failed outright: every perturbed run of a profile, a long run that stopped.
    let mut failed = Vec::new();
    for prof in &profiles {
        let mut cfg = resolve(&opts.example, Some(&prof.code()), &opts.sets, None)?;
        cfg.tip.max_nts = opts
            .steps
            .unwrap_or_else(|| cfg.tip.max_nts.min(DEFAULT_MAX_STEPS));
        println!(
            "== {} {prof}: dt0 = {}, {} steps (t_end = {:.4})",
            cfg.example,
            cfg.tip.dt,
            cfg.tip.max_nts,
            cfg.tip.dt * cfg.tip.max_nts as f64
        );
        if want("dt") {
            if cfg.tip.max_nts < MIN_TRIAL_STEPS {
                bail!(
                    "--steps {} is not allowed for the dt sweep: a trial of fewer than \
                     {MIN_TRIAL_STEPS} steps is stable whatever dt is; at least \
                     {MIN_TRIAL_STEPS}",
                    cfg.tip.max_nts
                );
            }
            let s = match cfg.example.dim() {
                1 => dt_sweep::<1>(&cfg, opts.max_doublings, opts.bisections)?,
                2 => dt_sweep::<2>(&cfg, opts.max_doublings, opts.bisections)?,
                _ => dt_sweep::<3>(&cfg, opts.max_doublings, opts.bisections)?,
            };
            print_dt(&s);
            report.dt.push(s);
        }
        if want("perturb") {
            let (n, a, seed) = (opts.samples, opts.amplitude, opts.seed);
            let s = match cfg.example.dim() {
                1 => perturbation::<1>(&cfg, n, a, seed)?,
                2 => perturbation::<2>(&cfg, n, a, seed)?,
                _ => perturbation::<3>(&cfg, n, a, seed)?,
            };
            if s.values.is_empty() {
                failed.push(format!("every perturbed run of {prof} failed"));
                println!(
                    "perturbation (a = {} spacing, {} samples, seeds {}..): {} unperturbed \
                     {:.5e}; every perturbed run failed",
                    opts.amplitude, opts.samples, opts.seed, s.measure_name, s.unperturbed
                );
            } else {
                println!(
                "perturbation (a = {} spacing, {} samples, seeds {}..): {} unperturbed {:.5e}, \
                 mean {:.5e}, std {:.3e}, min {:.5e}, max {:.5e}, {} failed",
                opts.amplitude,
                opts.samples,
                opts.seed,
                s.measure_name,
                s.unperturbed,
                s.mean,
                s.std,
                s.min,
                s.max,
                s.failures.len()
            );
            }
            for f in &s.failures {
                println!("  failed: {f}");
            }
            report.spread.push(s);
        }
        if want("drift") {
            long_steps(&cfg, opts.long_factor)?;
            let d = match cfg.example.dim() {
                1 => drift::<1>(&cfg, opts.long_factor)?,
                2 => drift::<2>(&cfg, opts.long_factor)?,
                _ => drift::<3>(&cfg, opts.long_factor)?,
            };
            let last = d.history.last().expect("initial state");
            println!(
                "drift over {} steps (t = {:.4}): mass {:.2e}, momentum {:.2e} (of sum m|v|), \
                 energy max {:.3e}, final {:+.3e}; kinetic energy {:.4e} -> {:.4e}{}",
                d.steps,
                last.t,
                d.mass_drift,
                d.momentum_drift,
                d.energy_drift,
                d.energy_drift_final,
                d.history[0].kinetic,
                last.kinetic,
                d.failure
                    .as_deref()
                    .map(|f| format!("; STOPPED: {f}"))
                    .unwrap_or_default()
            );
            if d.failure.is_some() {
                failed.push(format!(
                    "the long run of {prof} stopped at step {}",
                    d.steps + 1
                ));
            }
            report.drift.push(d);
        }
    }
    if let Some(out) = &opts.out {
        write_csv(out, &opts.example, &report)?;
    }
    if !failed.is_empty() {
        bail!(crate::app::run::RunFailed(format!(
            "stress {}: {}",
            opts.example,
            failed.join("; ")
        )));
    }
    Ok(report)
}

fn print_dt(s: &DtSweep) {
    println!(
        "dt sweep to t_end = {:.4} (stable = passes the checks; the result relative to \
         dt0's shows whether it is still right):",
        s.t_end
    );
    let m0 = s.trials.first().map_or(f64::NAN, |t| t.measure);
    for t in &s.trials {
        match &t.failure {
            None => println!(
                "  dt = {:.5e} ({:>5} steps): stable, result {:.5e} ({:.3} x dt0's)",
                t.dt,
                t.steps,
                t.measure,
                t.measure / m0
            ),
            Some(f) => println!(
                "  dt = {:.5e} ({:>5} steps): FAILED: {}",
                t.dt,
                t.steps,
                f.lines().last().unwrap_or_default()
            ),
        }
    }
    match s.dt_unstable {
        Some(fail) => println!(
            "  largest stable dt {:.5e} (first failure {fail:.5e}), CFL estimate (Monaghan \
             1994, min over the run at dt0) {:.5e}: ratio {:.2}",
            s.dt_stable,
            s.dt_cfl,
            s.dt_stable / s.dt_cfl
        ),
        None => println!(
            "  no failure up to dt {:.5e}, the largest that takes {MIN_TRIAL_STEPS} steps to \
             t_end: the stable limit is at least that (more --steps to look further); CFL \
             estimate {:.5e}",
            s.dt_stable, s.dt_cfl
        ),
    }
}

fn write_csv(out: &std::path::Path, example: &str, r: &StressReport) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut dt = String::from("profile,dt,steps,stable,measure,dt_cfl\n");
    for s in &r.dt {
        for t in &s.trials {
            let _ = writeln!(
                dt,
                "{},{},{},{},{},{}",
                s.profile,
                fmt_f64(t.dt),
                t.steps,
                t.failure.is_none(),
                fmt_f64(t.measure),
                fmt_f64(s.dt_cfl)
            );
        }
    }
    crate::app::output::write_atomic(&out.join(format!("{example}_dt_sweep.csv")), &dt)?;
    let mut sp = String::from("profile,sample,measure\n");
    for s in &r.spread {
        for (k, v) in s.values.iter().enumerate() {
            let _ = writeln!(sp, "{},{k},{}", s.profile, fmt_f64(*v));
        }
    }
    crate::app::output::write_atomic(&out.join(format!("{example}_perturbation.csv")), &sp)?;
    let mut dr = String::from("profile,t,mass,px,py,pz,energy,kinetic\n");
    for d in &r.drift {
        for t in &d.history {
            let _ = writeln!(
                dr,
                "{},{},{},{},{},{},{},{}",
                d.profile,
                fmt_f64(t.t),
                fmt_f64(t.mass),
                fmt_f64(t.momentum[0]),
                fmt_f64(t.momentum[1]),
                fmt_f64(t.momentum[2]),
                fmt_f64(t.energy),
                fmt_f64(t.kinetic)
            );
        }
    }
    crate::app::output::write_atomic(&out.join(format!("{example}_drift.csv")), &dr)?;
    println!(
        "wrote {}/{example}_{{dt_sweep,perturbation,drift}}.csv",
        out.display()
    );
    Ok(())
}
