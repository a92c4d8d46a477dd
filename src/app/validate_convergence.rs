//! Ports no original routine: `sphm validate convergence`: the shock tube refined, N = 400 2^k particles.
//!
//! No original routine (SPHM and Liu & Liu run the tube at 400 particles only). The L1
//! errors (of [`crate::app::shock_error`]) and wall times of a refinement sweep with dx
//! and dt halved together, for a few method choices; the observed order p of
//! L1 ~ N^-p; the plots error-vs-N and error-vs-time.

use crate::app::output::fmt_f64;
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::shock_error::{shock_errors_in, ShockErrors, ERROR_WINDOW, INNER_WINDOW};
use crate::app::validate::shock_tube_run;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::PathBuf;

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
