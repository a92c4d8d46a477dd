//! Ports no original routine: `sphm validate`: how right a run is, against exact and
//! reference solutions.
//!
//! No original routine: SPHM's `Driver_Sod_shocktube.m` draws the exact Sod solution over
//! the particles (paper Sec. 7.1, Fig. 11) and its cavity driver draws the velocity field
//! (Sec. 7.2, Fig. 13); neither measures an error. This module holds what every
//! validation shares ([`integrate`], the checks of a run's length) and the first of them:
//!
//! - [`shock_tube`]: the norms of [`crate::app::shock_error`] at t = 0.2 for each profile, a
//!   table, a CSV and the four profiles rho, v, p, e against the exact solution (Fig. 11).
//!
//! The others: [`crate::app::validate_convergence`] (the shock tube refined),
//! [`crate::app::validate_cavity`] (the cavity at Re = 1 against a finite-difference
//! solution), [`crate::app::validate_ghia`] (the cavity at Re = 100 against Ghia, Ghia &
//! Shin 1982), [`crate::app::validate_tank`], [`crate::app::validate_dam`],
//! [`crate::app::validate_bodies`].

use crate::app::config::Config;
use crate::app::output::fmt_f64;
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::shock_error::{
    part_errors, shock_errors, PartError, ShockErrors, ERROR_WINDOW, PARTS,
};
use crate::app::simulation::Simulation;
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
pub fn refuse_step_count(sets: &[String], why: &str) -> Result<()> {
    if let Some(s) = sets
        .iter()
        .find(|s| s.trim_start().starts_with("tip.max_nts"))
    {
        bail!("--set {s} is not allowed: {why}, whatever tip.max_nts is; leave it out");
    }
    Ok(())
}

/// Refuse a time step that reaches `t_end` in fewer than [`MIN_STEPS`] steps.
pub fn check_resolves(cfg: &Config, t_end: f64) -> Result<()> {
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
    /// The L1 errors split into the parts of the window ([`PARTS`]).
    pub parts_l1: [PartError; 4],
}

/// The accurate profile's target: L1(rho) at t = 0.2, 400 particles.
pub const TARGET_L1_RHO: f64 = 0.005;
/// ... with L1(v) and L1(p) no worse than the accurate profile's before its shock-tube
/// methods (the cubic spline, fixed h, free ends: 0.0268 and 0.0180).
pub const TARGET_L1_V: f64 = 0.0268;
pub const TARGET_L1_P: f64 = 0.0180;

impl ShockRun {
    /// The targets this run misses (the `accurate` profile's; none for the others).
    pub fn missed_targets(&self) -> Vec<String> {
        if self.label != "accurate" {
            return Vec::new();
        }
        let e = &self.errors;
        [
            ("rho", e.rho.l1, TARGET_L1_RHO),
            ("v", e.v.l1, TARGET_L1_V),
            ("p", e.p.l1, TARGET_L1_P),
        ]
        .iter()
        // (A NaN misses too.)
        .filter(|(_, got, target)| {
            !matches!(
                got.partial_cmp(target),
                Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
            )
        })
        .map(|(q, got, target)| format!("shock tube {}: L1({q}) = {got:.4} > {target}", self.label))
        .collect()
    }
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
        parts_l1: part_errors(&sim.parts, sim.time),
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

/// The L1 errors of `runs` split into the parts of the window, as a table and as CSV.
pub fn parts_table(runs: &[ShockRun]) -> (String, String) {
    let mut txt = String::new();
    let mut csv = String::from("profile,part,n,L1_rho,L1_v,L1_p\n");
    let _ = writeln!(
        txt,
        "{:<10} {:<12} {:>4} {:>11} {:>11} {:>11}",
        "profile", "part", "n", "L1(rho)", "L1(v)", "L1(p)"
    );
    for r in runs {
        for e in &r.parts_l1 {
            let name = PARTS[e.part];
            let _ = writeln!(
                txt,
                "{:<10} {:<12} {:>4} {:>11.4e} {:>11.4e} {:>11.4e}",
                r.label, name, e.n, e.rho, e.v, e.p
            );
            let _ = writeln!(
                csv,
                "{},{name},{},{},{},{}",
                r.label,
                e.n,
                fmt_f64(e.rho),
                fmt_f64(e.v),
                fmt_f64(e.p)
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
    let (parts_txt, parts_csv) = parts_table(&runs);
    println!(
        "the L1 errors by part of the window (the share of each; they add up to the L1 \
         above):"
    );
    print!("{parts_txt}");
    for r in &runs {
        if r.label == "accurate" {
            println!(
                "target (accurate): L1(rho) <= {TARGET_L1_RHO}, L1(v) <= {TARGET_L1_V}, \
                 L1(p) <= {TARGET_L1_P}"
            );
        }
    }
    let csv_path = opts.out.join("shock_tube_errors.csv");
    crate::app::output::write_atomic(&csv_path, &csv)?;
    crate::app::output::write_atomic(&opts.out.join("shock_tube_parts.csv"), &parts_csv)?;
    let png = opts.out.join("shock_tube_profiles.png");
    if plot::ENABLED {
        shock_figure(&png, &runs)?;
        println!("wrote {} and {}", csv_path.display(), png.display());
    } else {
        println!("wrote {}; {}", csv_path.display(), plot::DISABLED_NOTE);
    }
    Ok(runs)
}
