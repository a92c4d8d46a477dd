//! Ports no original routine: `sphm validate`: how right a run is, against exact and
//! reference solutions.
//!
//! No original routine: SPHM's `Driver_Sod_shocktube.m` draws the exact Sod solution over
//! the particles (paper Sec. 7.1, Fig. 11) and its cavity driver draws the velocity field
//! (Sec. 7.2, Fig. 13); neither measures an error. Three validations:
//!
//! - [`shock_tube`]: the norms of [`crate::app::shock_error`] at t = 0.2 for each profile, a
//!   table, a CSV and the four profiles rho, v, p, e against the exact solution (Fig. 11);
//! - [`convergence`]: the L1 errors and wall times of a refinement sweep N = 400 2^k
//!   (dx and dt halved together) for a few method choices, the observed order, and the
//!   plots error-vs-N and error-vs-time;
//! - [`shear_cavity`]: the SPH cavity run to steady state, its velocity interpolated with
//!   the SPH kernel on the two centrelines and compared with the finite-difference
//!   reference of [`crate::app::cavity_reference`].

use crate::app::cavity_reference::{self, CavityReference};
use crate::app::config::Config;
use crate::app::output::fmt_f64;
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::shock_error::{
    shock_errors, shock_errors_in, ShockErrors, ERROR_WINDOW, INNER_WINDOW,
};
use crate::app::simulation::Simulation;
use crate::examples::shear_cavity::{SIDE, V_INF};
use crate::kernel::{kernel, scale_k, SmoothingKernel};
use crate::particles::Particles;
use crate::shocktube_exact::{shocktube_exact, SOD};
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Final time of the shock tube (SPHM paper Sec. 7.1, Liu & Liu Example 3.6).
pub const SHOCK_T_FINAL: f64 = 0.2;
/// Points on which the exact solution is drawn.
const EXACT_SAMPLES: usize = 801;

/// Integrate `cfg` from `parts` (or its initial state) until `t_end` (fixed or adaptive
/// dt: until t >= t_end minus half a step) or, when `t_end` is None, for
/// `cfg.tip.max_nts` steps. `monitor` sees the state after every step.
pub fn integrate<const D: usize>(
    cfg: &Config,
    parts: Option<Particles<D>>,
    t_end: Option<f64>,
    mut monitor: impl FnMut(&Simulation<D>) -> Result<()>,
) -> Result<Simulation<D>> {
    let mut sim = match parts {
        Some(p) => {
            cfg.validate()?;
            Simulation::from_particles(cfg, p)
        }
        None => Simulation::new(cfg)?,
    };
    let last = cfg.tip.nstart + cfg.tip.max_nts;
    loop {
        let done = match t_end {
            Some(t) => sim.time >= t - 0.5 * sim.dt,
            None => sim.its >= last,
        };
        if done {
            break;
        }
        sim.step()?;
        monitor(&sim)?;
    }
    Ok(sim)
}

/// Fewest steps a validation run must take to its end time for its errors to mean
/// anything (with fewer, the solution has hardly moved).
pub const MIN_STEPS: usize = 10;

/// Refuse a `--set tip.max_nts` that a command would ignore (it runs to a time).
fn refuse_step_count(sets: &[String], why: &str) -> Result<()> {
    if let Some(s) = sets
        .iter()
        .find(|s| s.trim_start().starts_with("tip.max_nts"))
    {
        bail!("--set {s} is not allowed: {why}, whatever tip.max_nts is; leave it out");
    }
    Ok(())
}

/// Refuse a time step that reaches `t_end` in fewer than [`MIN_STEPS`] steps.
fn check_resolves(cfg: &Config, t_end: f64) -> Result<()> {
    if cfg.tip.dt * MIN_STEPS as f64 > t_end {
        bail!(
            "tip.dt = {} is not allowed here: the run to t = {t_end} would take fewer than \
             {MIN_STEPS} steps, too few for its errors to mean anything; at most tip.dt = {}",
            cfg.tip.dt,
            t_end / MIN_STEPS as f64
        );
    }
    Ok(())
}

/// Result of one shock-tube validation run.
#[derive(Clone, Debug)]
pub struct ShockRun {
    pub label: String,
    pub cfg: Config,
    pub parts: Particles<1>,
    pub time: f64,
    pub steps: usize,
    pub wall_seconds: f64,
    pub errors: ShockErrors,
}

/// Run the shock tube of `cfg` to t = 0.2 and measure its errors.
pub fn shock_tube_run(label: &str, cfg: &Config) -> Result<ShockRun> {
    let start = Instant::now();
    let sim = integrate::<1>(cfg, None, Some(SHOCK_T_FINAL), |_| Ok(()))
        .with_context(|| format!("shock tube {label}"))?;
    let wall_seconds = start.elapsed().as_secs_f64();
    Ok(ShockRun {
        label: label.to_string(),
        cfg: cfg.clone(),
        errors: shock_errors(&sim.parts, sim.time),
        time: sim.time,
        steps: sim.its - cfg.tip.nstart,
        parts: sim.parts,
        wall_seconds,
    })
}

/// The norms of `runs` as a table (text) and as CSV.
pub fn shock_table(runs: &[ShockRun]) -> (String, String) {
    let mut txt = String::new();
    let mut csv = String::from("profile,quantity,L1,L2,Linf,t,n_window\n");
    let _ = writeln!(
        txt,
        "{:<10} {:<4} {:>12} {:>12} {:>12}",
        "profile", "q", "L1", "L2", "Linf"
    );
    for r in runs {
        for (q, n) in r.errors.quantities() {
            let _ = writeln!(
                txt,
                "{:<10} {:<4} {:>12.4e} {:>12.4e} {:>12.4e}",
                r.label, q, n.l1, n.l2, n.linf
            );
            let _ = writeln!(
                csv,
                "{},{q},{},{},{},{},{}",
                r.label,
                fmt_f64(n.l1),
                fmt_f64(n.l2),
                fmt_f64(n.linf),
                fmt_f64(r.time),
                r.errors.n
            );
        }
    }
    (txt, csv)
}

/// Fig. 11: rho, v, p, e of each run over |x| <= 0.4 with the exact solution.
pub fn shock_figure(path: &Path, runs: &[ShockRun]) -> Result<()> {
    let t = runs.first().map_or(SHOCK_T_FINAL, |r| r.time);
    let exact = shocktube_exact(&SOD);
    let xs: Vec<f64> = (0..EXACT_SAMPLES)
        .map(|k| -ERROR_WINDOW + 2.0 * ERROR_WINDOW * k as f64 / (EXACT_SAMPLES - 1) as f64)
        .collect();
    let quantities: [(&str, &str); 4] = [
        ("density", "rho"),
        ("velocity", "v"),
        ("pressure", "p"),
        ("specific internal energy", "e"),
    ];
    let pick = |q: usize, p: &Particles<1>, i: usize| match q {
        0 => p.rho[i],
        1 => p.v[i][0],
        2 => p.p[i],
        _ => p.e[i],
    };
    let mut panels = Vec::new();
    for (q, (name, sym)) in quantities.iter().enumerate() {
        let mut series = vec![Series {
            label: "exact".into(),
            points: xs
                .iter()
                .map(|&x| {
                    let s = exact.sample(x, t);
                    (x, [s.rho, s.u, s.p, s.e][q])
                })
                .collect(),
            mark: Mark::Line,
            color: PALETTE[0],
        }];
        for (k, r) in runs.iter().enumerate() {
            let p = &r.parts;
            series.push(Series {
                label: r.label.clone(),
                points: (0..p.nrp)
                    .filter(|&i| p.x[i][0].abs() <= ERROR_WINDOW)
                    .map(|i| (p.x[i][0], pick(q, p, i)))
                    .collect(),
                mark: Mark::Points,
                color: PALETTE[1 + k % (PALETTE.len() - 1)],
            });
        }
        panels.push(Panel {
            title: format!("{name}, t = {t:.3}"),
            xlabel: "x".into(),
            ylabel: sym.to_string(),
            series,
            loglog: false,
        });
    }
    plot::panels(path, &panels, 2)
}

/// Options of `sphm validate shock-tube`.
#[derive(Clone, Debug, clap::Args)]
pub struct ShockOptions {
    /// Profile (repeatable; default all three).
    #[arg(long = "profile")]
    pub profiles: Vec<String>,
    /// Override any key, e.g. --set sph.skf=2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

/// `sphm validate shock-tube`: run, print the table, write CSV and PNG.
pub fn shock_tube(opts: &ShockOptions) -> Result<Vec<ShockRun>> {
    let profiles = crate::app::profiles::profiles_or_all(&opts.profiles)?;
    refuse_step_count(&opts.sets, "validate shock-tube runs to t = 0.2")?;
    let mut runs = Vec::new();
    for prof in &profiles {
        let name = prof.code();
        let cfg = resolve("shock-tube", Some(&name), &opts.sets, None)?;
        check_resolves(&cfg, SHOCK_T_FINAL)?;
        runs.push(shock_tube_run(&name, &cfg)?);
    }
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    let (txt, csv) = shock_table(&runs);
    println!(
        "shock tube at t = {:.4} ({} steps), errors over |x| <= {ERROR_WINDOW} \
         (volume-weighted, weights m/rho):",
        runs[0].time, runs[0].steps
    );
    print!("{txt}");
    let csv_path = opts.out.join("shock_tube_errors.csv");
    crate::app::output::write_atomic(&csv_path, &csv)?;
    let png = opts.out.join("shock_tube_profiles.png");
    if plot::ENABLED {
        shock_figure(&png, &runs)?;
        println!("wrote {} and {}", csv_path.display(), png.display());
    } else {
        println!("wrote {}; {}", csv_path.display(), plot::DISABLED_NOTE);
    }
    Ok(runs)
}

/// One method of the convergence sweep: a label, its `--set` overrides of the corrected
/// profile, and the factor of its time step relative to the preset's 5e-3 / 2^k.
#[derive(Clone, Debug)]
pub struct SweepMethod {
    pub label: &'static str,
    pub sets: &'static [&'static str],
    pub dt_factor: f64,
}

/// The methods of the sweep: two kernels, artificial heat, variable smoothing length.
/// `sle = 2` blows up at the preset dt = 5e-3 (step 12; `sle = 1` at step 5, and still
/// at 2.5e-3), so it runs at half the time step; `sle = 1` needs a quarter.
pub const SWEEP_METHODS: &[SweepMethod] = &[
    SweepMethod {
        label: "cubic",
        sets: &["sph.skf=1"],
        dt_factor: 1.0,
    },
    SweepMethod {
        label: "quartic",
        sets: &["sph.skf=4"],
        dt_factor: 1.0,
    },
    SweepMethod {
        label: "quartic+heat",
        sets: &["sph.skf=4", "sph.heat_artificial=true"],
        dt_factor: 1.0,
    },
    SweepMethod {
        label: "quartic+sle2",
        sets: &["sph.skf=4", "sph.sle=2"],
        dt_factor: 0.5,
    },
];

/// Base resolution of the sweep (k = 0): the originals' 400 particles, dt = 5e-3.
const SWEEP_N0: usize = 400;

/// One point of the sweep.
#[derive(Clone, Debug)]
pub struct SweepPoint {
    pub method: String,
    pub k: u32,
    pub n: usize,
    pub dt: f64,
    pub steps: usize,
    pub errors: ShockErrors,
    /// The norms over |x| <= [`INNER_WINDOW`] (free of the end waves).
    pub inner: ShockErrors,
    pub wall_seconds: f64,
}

/// The observed order p of L1 ~ N^-p: least-squares slope of log L1 against log N.
pub fn observed_order(points: &[(f64, f64)]) -> f64 {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(n, e)| *n > 0.0 && *e > 0.0)
        .map(|(n, e)| (n.ln(), e.ln()))
        .collect();
    if pts.len() < 2 {
        return f64::NAN;
    }
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / m, sy / m);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx) * (p.0 - mx))
    });
    -sxy / sxx
}

/// Options of `sphm validate convergence`.
#[derive(Clone, Debug, clap::Args)]
pub struct ConvergenceOptions {
    /// Largest k (N = 400 2^k, dt = 5e-3 / 2^k).
    #[arg(long, default_value_t = 5)]
    pub max_k: u32,
    /// sph.NNPS of every run: 2, the cell list (1: the literal all-pairs search).
    #[arg(long, default_value_t = 2)]
    pub nnps: u8,
    /// Method (repeatable; default all): cubic, quartic, quartic+heat, quartic+sle2.
    #[arg(long = "method")]
    pub methods: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

/// Whether the sweep's finest run, N = 400 2^`max_k`, can be counted and held in this
/// machine's memory ([`crate::app::memory`]): refused before the first run, not after
/// the coarser ones.
fn sweep_fits(max_k: u32) -> Result<()> {
    let n = SWEEP_N0 as f64 * 2f64.powf(f64::from(max_k));
    let mut finest = resolve("shock-tube", Some("corrected"), &[], None)?;
    if n > crate::scene::walls::COUNT_LIMIT as f64 {
        bail!("--max-k {max_k} is not allowed: N = 400 2^k = {n:e} particles is more than a run counts");
    }
    finest.geom.nrp = n as usize;
    if let Some((_, _, why)) = crate::app::memory::problem_here(&finest) {
        bail!(
            "--max-k {max_k} is too large: the run of N = {} particles: {why}",
            n as usize
        );
    }
    Ok(())
}

/// `sphm validate convergence`: the sweep, its CSV, the two plots, the orders.
pub fn convergence(opts: &ConvergenceOptions) -> Result<Vec<SweepPoint>> {
    let methods: Vec<&SweepMethod> = if opts.methods.is_empty() {
        SWEEP_METHODS.iter().collect()
    } else {
        let mut v = Vec::new();
        for m in &opts.methods {
            match SWEEP_METHODS.iter().find(|s| s.label == m) {
                Some(s) => v.push(s),
                None => bail!(
                    "--method {m:?} is not allowed: one of {:?}",
                    SWEEP_METHODS.iter().map(|s| s.label).collect::<Vec<_>>()
                ),
            }
        }
        v
    };
    sweep_fits(opts.max_k)?;
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    let csv_path = opts.out.join("convergence.csv");
    let mut csv = String::from(
        "method,k,N,dt,steps,L1_rho,L1_v,L1_p,L1_e,L2_rho,Linf_rho,L1_rho_inner,wall_s\n",
    );
    let mut points = Vec::new();
    println!(
        "{:<14} {:>2} {:>6} {:>10} {:>6} {:>11} {:>11} {:>11} {:>9}",
        "method", "k", "N", "dt", "steps", "L1 rho", "L1 v", "L1 rho .35", "wall s"
    );
    for m in &methods {
        for k in 0..=opts.max_k {
            let n = SWEEP_N0 << k;
            let base = resolve("shock-tube", Some("corrected"), &[], None)?;
            let dt = m.dt_factor * base.tip.dt / f64::from(1u32 << k);
            let mut sets: Vec<String> = m.sets.iter().map(|s| s.to_string()).collect();
            sets.push(format!("geom.nrp={n}"));
            sets.push(format!("geom.max_nrp={}", n.max(base.geom.max_nrp)));
            sets.push(format!("tip.dt={}", fmt_f64(dt)));
            sets.push(format!("sph.NNPS={}", opts.nnps));
            let cfg = resolve("shock-tube", Some("corrected"), &sets, None)?;
            let r = match shock_tube_run(m.label, &cfg) {
                Ok(r) => r,
                Err(e) => {
                    // An unstable method is a result of the sweep, not its end.
                    println!(
                        "{:<14} {:>2} {:>6} {:>10.4e} unstable: {e:#}",
                        m.label, k, n, dt
                    );
                    let _ = writeln!(csv, "{},{k},{n},{},unstable,,,,,,,,", m.label, fmt_f64(dt));
                    crate::app::output::write_atomic(&csv_path, &csv)?;
                    break;
                }
            };
            let inner = shock_errors_in(&r.parts, r.time, INNER_WINDOW);
            println!(
                "{:<14} {:>2} {:>6} {:>10.4e} {:>6} {:>11.4e} {:>11.4e} {:>11.4e} {:>9.3}",
                m.label,
                k,
                n,
                dt,
                r.steps,
                r.errors.rho.l1,
                r.errors.v.l1,
                inner.rho.l1,
                r.wall_seconds
            );
            let e = &r.errors;
            let _ = writeln!(
                csv,
                "{},{k},{n},{},{},{},{},{},{},{},{},{},{}",
                m.label,
                fmt_f64(dt),
                r.steps,
                fmt_f64(e.rho.l1),
                fmt_f64(e.v.l1),
                fmt_f64(e.p.l1),
                fmt_f64(e.e.l1),
                fmt_f64(e.rho.l2),
                fmt_f64(e.rho.linf),
                fmt_f64(inner.rho.l1),
                fmt_f64(r.wall_seconds)
            );
            // Keep what is measured so far, should a later, larger run be interrupted.
            crate::app::output::write_atomic(&csv_path, &csv)?;
            points.push(SweepPoint {
                method: m.label.to_string(),
                k,
                n,
                dt,
                steps: r.steps,
                errors: r.errors,
                inner,
                wall_seconds: r.wall_seconds,
            });
        }
    }
    println!("observed order p of L1(rho) ~ N^-p (least squares over all k; over the two finest):");
    let mut by_n = [Vec::new(), Vec::new()];
    let mut by_t = [Vec::new(), Vec::new()];
    let picks: [fn(&SweepPoint) -> f64; 2] = [|p| p.errors.rho.l1, |p| p.inner.rho.l1];
    for (c, m) in methods.iter().enumerate() {
        let mine: Vec<&SweepPoint> = points.iter().filter(|p| p.method == m.label).collect();
        let color = PALETTE[1 + c % (PALETTE.len() - 1)];
        let mut orders = Vec::new();
        for (w, pick) in picks.iter().enumerate() {
            let en: Vec<(f64, f64)> = mine.iter().map(|p| (p.n as f64, pick(p))).collect();
            let et: Vec<(f64, f64)> = mine.iter().map(|p| (p.wall_seconds, pick(p))).collect();
            let order = observed_order(&en);
            let finest = if en.len() >= 2 {
                observed_order(&en[en.len() - 2..])
            } else {
                f64::NAN
            };
            orders.push((order, finest));
            by_n[w].push(Series {
                label: format!("{} (p = {order:.2})", m.label),
                points: en,
                mark: Mark::LinePoints,
                color,
            });
            by_t[w].push(Series {
                label: m.label.to_string(),
                points: et,
                mark: Mark::LinePoints,
                color,
            });
        }
        println!(
            "  {:<14} |x| <= {ERROR_WINDOW}: p = {:.3} ({:.3});  |x| <= {INNER_WINDOW}: p = {:.3} ({:.3})",
            m.label, orders[0].0, orders[0].1, orders[1].0, orders[1].1
        );
    }
    if !plot::ENABLED {
        println!("wrote {}; {}", csv_path.display(), plot::DISABLED_NOTE);
        return Ok(points);
    }
    let png_n = opts.out.join("convergence_error_vs_n.png");
    let png_t = opts.out.join("convergence_error_vs_time.png");
    let [n_outer, n_inner] = by_n;
    let [t_outer, t_inner] = by_t;
    let panel = |title: String, xlabel: &str, series| Panel {
        title,
        xlabel: xlabel.into(),
        ylabel: "L1(rho)".into(),
        series,
        loglog: true,
    };
    let nx = "N (real particles)";
    let tx = "wall time [s]";
    plot::panels(
        &png_n,
        &[
            panel(
                format!("L1(rho), |x| <= {ERROR_WINDOW}, t = 0.2"),
                nx,
                n_outer,
            ),
            panel(
                format!("L1(rho), |x| <= {INNER_WINDOW} (no end waves)"),
                nx,
                n_inner,
            ),
        ],
        2,
    )?;
    plot::panels(
        &png_t,
        &[
            panel(
                format!("L1(rho), |x| <= {ERROR_WINDOW}, vs wall time"),
                tx,
                t_outer,
            ),
            panel(
                format!("L1(rho), |x| <= {INNER_WINDOW}, vs wall time"),
                tx,
                t_inner,
            ),
        ],
        2,
    )?;
    println!(
        "wrote {}, {} and {}",
        csv_path.display(),
        png_n.display(),
        png_t.display()
    );
    Ok(points)
}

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
    /// Profile of the SPH run.
    #[arg(long, default_value = "corrected")]
    pub profile: String,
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
fn within(x: f64, limit: f64) -> bool {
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
fn line_norms(line: &[(f64, f64, f64)]) -> (f64, f64) {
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

/// `sphm validate shear-cavity`.
pub fn shear_cavity(opts: &CavityOptions) -> Result<CavityValidation> {
    if opts.monitor_every == 0 {
        bail!("--monitor-every 0 is not allowed: a positive number of steps");
    }
    let cfg = resolve("shear-cavity", Some(&opts.profile), &opts.sets, opts.steps)?;
    crate::app::memory::check_grid(opts.grid, "--grid")?;
    let start = Instant::now();
    let reference =
        cavity_reference::solve(&cavity_reference::CavityProblem::sphm_cavity(), opts.grid)?;
    let ref_seconds = start.elapsed().as_secs_f64();
    eprintln!(
        "finite-difference reference: {0} x {0} cells, {1} iterations, residual {2:.2e}, {3:.2} s",
        opts.grid, reference.iterations, reference.residual, ref_seconds
    );
    let start = Instant::now();
    let mut monitor = Vec::new();
    let mut prev: Option<(f64, Vec<f64>)> = None;
    let every = opts.monitor_every;
    let kernel = SmoothingKernel::new(cfg.sph.skf);
    let sim = integrate::<2>(&cfg, None, None, |sim| {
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
                let (ul, vl) = cavity_errors(&sim.parts, &kernel, &reference, CAVITY_LATTICE);
                monitor.push(Steadiness {
                    t: sim.time,
                    rms_rate: (sum2 / nrp as f64).sqrt() / V_INF / dt,
                    max_rate: dmax / V_INF / dt,
                    u_l2: line_norms(&ul).0,
                    v_l2: line_norms(&vl).0,
                });
            }
            prev = Some((sim.time, v));
        }
        Ok(())
    })
    .context("shear cavity")?;
    let wall_seconds = start.elapsed().as_secs_f64();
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
    write_cavity_outputs(&opts.out, &opts.profile, &sim.parts, &res)?;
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
