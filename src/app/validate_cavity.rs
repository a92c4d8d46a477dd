//! Ports no original routine: `sphm validate shear-cavity`: the cavity at Re = 1 against a finite-difference solution.
//!
//! No original routine: SPHM's cavity driver draws the velocity field (paper Sec. 7.2,
//! Fig. 13) and measures no error. The SPH cavity is run to steady state, its velocity
//! interpolated with the SPH kernel on the two centrelines and compared with the
//! finite-difference reference of [`crate::app::cavity_reference`]; a monitor records how
//! fast the field still changes. `--re 100` is [`crate::app::validate_ghia`].

use crate::app::cavity_reference::{self, CavityReference};
use crate::app::output::fmt_f64;
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::validate::integrate;
use crate::examples::shear_cavity::{SIDE, V_INF};
use crate::kernel::{kernel, scale_k, SmoothingKernel};
use crate::particles::Particles;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// SPH kernel interpolation of the velocity at `at`, with Shepard normalisation:
/// u(x) = sum_j (m_j/rho_j) u_j W(x - x_j, h_j) / sum_j (m_j/rho_j) W(x - x_j, h_j),
/// over all particles (real and virtual: the walls carry their velocity).
pub fn interpolate_velocity(p: &Particles<2>, k: &SmoothingKernel, at: [f64; 2]) -> [f64; 2] {
    let mut num = [0.0; 2];
    let mut den = 0.0;
    for j in 0..p.tnp() {
        let dx = [at[0] - p.x[j][0], at[1] - p.x[j][1]];
        let r = dx[0].hypot(dx[1]);
        if r >= scale_k(k.skf) * p.hsml[j] {
            continue;
        }
        let (w, _) = kernel::<2>(r, dx, p.hsml[j], k);
        let vol = p.mass[j] / p.rho[j];
        num[0] += vol * w * p.v[j][0];
        num[1] += vol * w * p.v[j][1];
        den += vol * w;
    }
    if den > 0.0 {
        [num[0] / den, num[1] / den]
    } else {
        [f64::NAN, f64::NAN]
    }
}

/// Options of `sphm validate shear-cavity`.
#[derive(Clone, Debug, clap::Args)]
pub struct CavityOptions {
    /// Profile of the SPH run (default corrected; accurate with --re 100).
    #[arg(long)]
    pub profile: Option<String>,
    /// Reynolds number rho U L / eta: 1 (SPHM's water, against the finite-difference
    /// reference) or 100 (flp.eta = 1e-5, to t = 10 L/U, against Ghia et al. 1982).
    #[arg(long, default_value_t = 1.0)]
    pub re: f64,
    /// Override any key, e.g. --set sph.skf=2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Steps of the SPH run (default the profile's tip.max_nts).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Cells per side of the finite-difference reference.
    #[arg(long, default_value_t = 128)]
    pub grid: usize,
    /// Steps between two samples of the steadiness monitor.
    #[arg(long, default_value_t = 500)]
    pub monitor_every: usize,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

impl CavityOptions {
    /// The profile of the run: `--profile`, else corrected (accurate at `--re 100`).
    pub fn profile(&self) -> &str {
        match (&self.profile, self.re == 1.0) {
            (Some(p), _) => p,
            (None, true) => "corrected",
            (None, false) => "accurate",
        }
    }
}

/// One sample of the steadiness monitor: how fast the velocity field still changes, and
/// the centreline errors at that time.
#[derive(Clone, Copy, Debug)]
pub struct Steadiness {
    pub t: f64,
    /// rms_i |v_i(t) - v_i(t - T)| / (V_INF T), T the monitor interval [1/s].
    pub rms_rate: f64,
    /// max_i of the same.
    pub max_rate: f64,
    /// rms centreline errors of u and v relative to V_INF.
    pub u_l2: f64,
    pub v_l2: f64,
}

/// What `sphm validate shear-cavity` measured.
#[derive(Clone, Debug)]
pub struct CavityValidation {
    pub steps: usize,
    pub time: f64,
    pub wall_seconds: f64,
    /// The steadiness monitor, every `monitor_every` steps.
    pub monitor: Vec<Steadiness>,
    /// L2 (rms) and max error of u on the vertical centreline x = L/2, relative to V_INF.
    pub u_l2: f64,
    pub u_max: f64,
    /// The same for v on the horizontal centreline y = L/2.
    pub v_l2: f64,
    pub v_max: f64,
    /// (y, u_sph, u_ref) and (x, v_sph, v_ref).
    pub u_line: Vec<LinePoint>,
    pub v_line: Vec<LinePoint>,
}

/// (s, SPH value, reference value) at one point of a centreline.
pub type LinePoint = (f64, f64, f64);

/// The accurate cavity's targets: centreline L2 errors at most this (of the lid speed) at
/// the end and at every monitored time from [`CAVITY_TARGET_FROM`] on.
pub const CAVITY_TARGET_L2: f64 = 0.01;
/// From this time (s) on the L2 target holds at every monitored time.
pub const CAVITY_TARGET_FROM: f64 = 0.2;
/// The vortex strength: min u on x = L/2 within this fraction of the reference's.
pub const CAVITY_TARGET_U_MIN: f64 = 0.03;

/// x <= limit, false for a NaN x (a NaN error misses its target).
pub fn within(x: f64, limit: f64) -> bool {
    x <= limit
}

impl CavityValidation {
    /// min u on x = L/2 over the reference's (1: the same vortex strength).
    pub fn u_min_ratio(&self) -> f64 {
        let min =
            |f: fn(&LinePoint) -> f64| self.u_line.iter().map(f).fold(f64::INFINITY, f64::min);
        min(|p| p.1) / min(|p| p.2)
    }

    /// The accurate profile's targets this run misses, each named with its value.
    pub fn missed_targets(&self) -> Vec<String> {
        let mut missed = Vec::new();
        let l2 = [("u", self.u_l2), ("v", self.v_l2)];
        for (name, e) in l2 {
            if !within(e, CAVITY_TARGET_L2) {
                missed.push(format!(
                    "L2({name}) = {e:.4} > {CAVITY_TARGET_L2} at the end"
                ));
            }
        }
        for m in self
            .monitor
            .iter()
            .filter(|m| m.t >= CAVITY_TARGET_FROM - 1e-12)
        {
            let worst = m.u_l2.max(m.v_l2);
            if !within(worst, CAVITY_TARGET_L2) {
                missed.push(format!(
                    "L2 = {worst:.4} > {CAVITY_TARGET_L2} at t = {:.4} s",
                    m.t
                ));
                break;
            }
        }
        let r = self.u_min_ratio();
        if !within((r - 1.0).abs(), CAVITY_TARGET_U_MIN) {
            missed.push(format!(
                "u_min {:+.1} % off the reference's (target {} %)",
                100.0 * (r - 1.0),
                100.0 * CAVITY_TARGET_U_MIN
            ));
        }
        missed
    }
}

/// Centreline sample points: the particle lattice's cell centres (k + 1/2) L / n.
fn centreline_points(n: usize) -> Vec<f64> {
    (0..n).map(|k| (k as f64 + 0.5) * SIDE / n as f64).collect()
}

/// Compare the SPH cavity `p` with `reference` on the two centrelines.
pub fn cavity_errors(
    p: &Particles<2>,
    kernel: &SmoothingKernel,
    reference: &CavityReference,
    n_points: usize,
) -> (Vec<LinePoint>, Vec<LinePoint>) {
    let mid = SIDE / 2.0;
    let s = centreline_points(n_points);
    let u_line = s
        .iter()
        .map(|&y| {
            (
                y,
                interpolate_velocity(p, kernel, [mid, y])[0],
                reference.velocity(mid, y)[0],
            )
        })
        .collect();
    let v_line = s
        .iter()
        .map(|&x| {
            (
                x,
                interpolate_velocity(p, kernel, [x, mid])[1],
                reference.velocity(x, mid)[1],
            )
        })
        .collect();
    (u_line, v_line)
}

/// rms and max of (sph - ref) / V_INF.
pub fn line_norms(line: &[(f64, f64, f64)]) -> (f64, f64) {
    let n = line.len().max(1) as f64;
    let (s2, mx) = line.iter().fold((0.0, 0.0f64), |(a, b), &(_, s, r)| {
        let d = (s - r) / V_INF;
        (a + d * d, b.max(d.abs()))
    });
    ((s2 / n).sqrt(), mx)
}

/// Length of the longest arrow of the velocity figure, in lattice spacings.
const ARROW_SPACINGS: f64 = 2.0;
/// Lattice points per side of the SPH cavity (the centreline samples).
const CAVITY_LATTICE: usize = crate::examples::shear_cavity::MP;

/// Run the cavity of `cfg` for its `tip.max_nts` steps, sampling the steadiness monitor
/// every `every` steps with the centreline errors `errors` gives (u, v); returns the
/// final state, the samples and the wall time of the run.
pub fn run_monitored(
    cfg: &crate::app::config::Config,
    every: usize,
    errors: impl Fn(&Particles<2>) -> (f64, f64),
) -> Result<(crate::app::simulation::Simulation<2>, Vec<Steadiness>, f64)> {
    let start = Instant::now();
    let mut monitor = Vec::new();
    let mut prev: Option<(f64, Vec<f64>)> = None;
    let sim = integrate::<2>(cfg, None, None, |sim| {
        if sim.its % every == 0 {
            let nrp = sim.parts.nrp;
            let v = sim.parts.v.as_flattened()[..2 * nrp].to_vec();
            if let Some((t0, v0)) = &prev {
                let dt = sim.time - t0;
                let (mut sum2, mut dmax) = (0.0, 0.0f64);
                for i in 0..nrp {
                    let d = (v[2 * i] - v0[2 * i]).hypot(v[2 * i + 1] - v0[2 * i + 1]);
                    sum2 += d * d;
                    dmax = dmax.max(d);
                }
                let (u_l2, v_l2) = errors(&sim.parts);
                monitor.push(Steadiness {
                    t: sim.time,
                    rms_rate: (sum2 / nrp as f64).sqrt() / V_INF / dt,
                    max_rate: dmax / V_INF / dt,
                    u_l2,
                    v_l2,
                });
            }
            prev = Some((sim.time, v));
        }
        Ok(())
    })
    .context("shear cavity")?;
    Ok((sim, monitor, start.elapsed().as_secs_f64()))
}

/// `sphm validate shear-cavity`.
pub fn shear_cavity(opts: &CavityOptions) -> Result<CavityValidation> {
    if opts.monitor_every == 0 {
        bail!("--monitor-every 0 is not allowed: a positive number of steps");
    }
    if opts.re != 1.0 {
        bail!(
            "--re {} is not allowed here: 1 (against the finite-difference reference) or 100 \
             (against Ghia et al. 1982)",
            crate::parameters::value_text(opts.re)
        );
    }
    let profile = opts.profile();
    let cfg = resolve("shear-cavity", Some(profile), &opts.sets, opts.steps)?;
    crate::app::memory::check_grid(opts.grid, "--grid")?;
    let start = Instant::now();
    let reference =
        cavity_reference::solve(&cavity_reference::CavityProblem::sphm_cavity(), opts.grid)?;
    let ref_seconds = start.elapsed().as_secs_f64();
    eprintln!(
        "finite-difference reference: {0} x {0} cells, {1} iterations, residual {2:.2e}, {3:.2} s",
        opts.grid, reference.iterations, reference.residual, ref_seconds
    );
    let kernel = SmoothingKernel::new(cfg.sph.skf);
    let (sim, monitor, wall_seconds) = run_monitored(&cfg, opts.monitor_every, |p| {
        let (ul, vl) = cavity_errors(p, &kernel, &reference, CAVITY_LATTICE);
        (line_norms(&ul).0, line_norms(&vl).0)
    })?;
    let (u_line, v_line) = cavity_errors(&sim.parts, &kernel, &reference, CAVITY_LATTICE);
    let (u_l2, u_max) = line_norms(&u_line);
    let (v_l2, v_max) = line_norms(&v_line);
    let res = CavityValidation {
        steps: sim.its - cfg.tip.nstart,
        time: sim.time,
        wall_seconds,
        monitor,
        u_l2,
        u_max,
        v_l2,
        v_max,
        u_line,
        v_line,
    };
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    write_cavity_outputs(&opts.out, profile, &sim.parts, &res)?;
    Ok(res)
}

fn write_cavity_outputs(
    out: &Path,
    profile: &str,
    p: &Particles<2>,
    res: &CavityValidation,
) -> Result<()> {
    println!(
        "shear cavity ({profile}), {} steps to t = {:.4} s ({:.1} s wall)",
        res.steps, res.time, res.wall_seconds
    );
    println!(
        "steadiness: change of the particle velocities per monitor interval, |dv|/(V_INF dt) \
         [1/s], rms and max over the particles; centreline rms errors at that time:"
    );
    let k = res.monitor.len();
    for (n, m) in res.monitor.iter().enumerate() {
        if n < 3 || n + 4 >= k || n % 4 == 3 {
            println!(
                "  t = {:.4} s: rms {:.3e}, max {:.3e}; L2(u) {:.4e}, L2(v) {:.4e}",
                m.t, m.rms_rate, m.max_rate, m.u_l2, m.v_l2
            );
        }
    }
    println!("centreline errors relative to the lid speed (SPH kernel interpolation):");
    println!(
        "  u on x = L/2: L2 (rms) {:.4e}, max {:.4e}",
        res.u_l2, res.u_max
    );
    println!(
        "  v on y = L/2: L2 (rms) {:.4e}, max {:.4e}",
        res.v_l2, res.v_max
    );
    println!(
        "  min u on x = L/2: {:.4} of the reference's",
        res.u_min_ratio()
    );
    let mut csv = String::from("line,s,sph,reference\n");
    for (name, line) in [("u(x=L/2,y)", &res.u_line), ("v(x,y=L/2)", &res.v_line)] {
        for &(s, a, b) in line.iter() {
            let _ = writeln!(csv, "{name},{},{},{}", fmt_f64(s), fmt_f64(a), fmt_f64(b));
        }
    }
    let csv_path = out.join("shear_cavity_centrelines.csv");
    crate::app::output::write_atomic(&csv_path, &csv)?;
    let mut mon = String::from("t,rms_rate,max_rate,u_l2,v_l2\n");
    for m in &res.monitor {
        let _ = writeln!(
            mon,
            "{},{},{},{},{}",
            fmt_f64(m.t),
            fmt_f64(m.rms_rate),
            fmt_f64(m.max_rate),
            fmt_f64(m.u_l2),
            fmt_f64(m.v_l2)
        );
    }
    crate::app::output::write_atomic(&out.join("shear_cavity_steadiness.csv"), &mon)?;
    if !plot::ENABLED {
        println!("wrote {}; {}", csv_path.display(), plot::DISABLED_NOTE);
        return Ok(());
    }
    let xy: Vec<[f64; 2]> = (0..p.nrp).map(|i| [p.x[i][0], p.x[i][1]]).collect();
    let uv: Vec<[f64; 2]> = (0..p.nrp).map(|i| [p.v[i][0], p.v[i][1]]).collect();
    let field = out.join("shear_cavity_velocity.png");
    let spacing = SIDE / CAVITY_LATTICE as f64;
    plot::quiver(
        &field,
        &format!("shear cavity velocity, t = {:.3} s ({profile})", res.time),
        &xy,
        &uv,
        ARROW_SPACINGS * spacing,
        ((0.0, SIDE), (0.0, SIDE)),
    )?;
    let lines = out.join("shear_cavity_centrelines.png");
    let panel = |title: &str, xl: &str, yl: &str, line: &[(f64, f64, f64)]| Panel {
        title: title.into(),
        xlabel: xl.into(),
        ylabel: yl.into(),
        series: vec![
            Series {
                label: "finite-difference reference".into(),
                points: line.iter().map(|&(s, _, r)| (s, r / V_INF)).collect(),
                mark: Mark::Line,
                color: PALETTE[0],
            },
            Series {
                label: format!("SPH ({profile})"),
                points: line.iter().map(|&(s, a, _)| (s, a / V_INF)).collect(),
                mark: Mark::Points,
                color: PALETTE[2],
            },
        ],
        loglog: false,
    };
    plot::panels(
        &lines,
        &[
            panel(
                "u on the vertical centreline x = L/2",
                "y [m]",
                "u / V_lid",
                &res.u_line,
            ),
            panel(
                "v on the horizontal centreline y = L/2",
                "x [m]",
                "v / V_lid",
                &res.v_line,
            ),
        ],
        2,
    )?;
    println!(
        "wrote {}, {} and {}",
        csv_path.display(),
        field.display(),
        lines.display()
    );
    Ok(())
}
