//! Ports no original routine: `sphm validate dam-collapse`: the surge front of the water
//! column against Martin & Moyce's (1952) measurements, at three resolutions.
//!
//! No original has the scene (SPHM's example 3 is a gas column; Liu & Liu's Example 4.6
//! is not in their code). The water column of [`crate::app::walled_profiles`] (a wide,
//! 2a high, Martin & Moyce's n^2 = 2) collapses in its tank; after every step the front
//! is the largest x of a fluid particle, Z = x_front / a, at T = t sqrt(2 g / a). At each
//! measured T of Martin & Moyce's two series for n^2 = 2 ([`MARTIN_MOYCE`]) before the
//! SPH front reaches the far wall, Z is interpolated linearly between the two steps
//! around T and its relative error (Z_sph - Z_exp) / Z_exp is tabulated; the summary of
//! a run is the mean and the largest |error| over the points with T <= [`T_TARGET`].
//! Target: mean <= 5 %, none above 10 %, read with one fitted delay of the time origin
//! dT in [0, [`MAX_TIME_SHIFT`]] ([`best_time_shift`]): the experiments' t = 0 lags the
//! gate's opening, so that an inviscid code that converges leads them (DualSPHysics 4.4
//! needs 0.175 at dp = 0.02 and 0.275 at 0.01, docs/dam_collapse.md); the errors as run
//! are reported beside. Koshizuka & Oka's (1996) measurements of the same column are
//! drawn beside and their errors listed the same way, not scored.
//!
//! Output: a table on stdout; `dam_collapse_front.csv` (Z(T) of each run, every
//! [`FRONT_SAMPLE_DT`] of T), `dam_collapse_errors.csv` (each measured point),
//! `dam_collapse_summary.csv` and the figure `dam_collapse_front.png`.

use crate::app::config::Config;
use crate::app::output::{fmt_f64, write_atomic};
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::validate::integrate;
use crate::app::walled_profiles::{dam_resolution, dam_time_scale, DAM_T_END};
use crate::particles::Particles;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Martin & Moyce (1952), Phil. Trans. R. Soc. A 244:312-324, Fig. 3, n^2 = 2: (T, Z)
/// for the column of a = 1.125 in and of a = 2.25 in, as digitised in PySPH
/// (`pysph/examples/db_exp_data.py`, `mm_data_1`, `mm_data_2`).
pub const MARTIN_MOYCE: [(&str, &[(f64, f64)]); 2] = [
    (
        "Martin & Moyce a = 1.125 in",
        &[
            (0.849, 1.245),
            (1.212, 1.443),
            (1.602, 1.884),
            (2.283, 2.689),
            (2.950, 3.728),
            (3.598, 4.528),
            (3.905, 4.999),
            (4.592, 5.841),
            (4.961, 6.271),
            (5.316, 6.717),
        ],
    ),
    (
        "Martin & Moyce a = 2.25 in",
        &[
            (0.832, 1.217),
            (1.219, 1.474),
            (1.997, 2.292),
            (2.547, 2.995),
            (3.345, 4.134),
            (4.034, 4.944),
            (4.418, 5.881),
            (5.091, 6.980),
            (5.685, 7.945),
            (6.306, 8.966),
        ],
    ),
];

/// Koshizuka & Oka (1996), Nucl. Sci. Eng. 123:421-434, their measurement of the same
/// column (as digitised in PySPH, `ko_data`): drawn and listed, not scored.
pub const KOSHIZUKA_OKA_LABEL: &str = "Koshizuka & Oka 1996";
/// The points of [`KOSHIZUKA_OKA_LABEL`] (T, Z).
pub const KOSHIZUKA_OKA: &[(f64, f64)] = &[
    (0.0, 1.000),
    (0.381, 1.111),
    (0.769, 1.252),
    (1.153, 1.505),
    (1.537, 1.892),
    (1.935, 2.241),
    (2.323, 2.615),
    (2.719, 3.003),
    (3.096, 3.624),
];

/// The points scored by the target: T <= this.
pub const T_TARGET: f64 = 3.0;
/// Target of the mean |error| over those points.
pub const TARGET_MEAN: f64 = 0.05;
/// Target of the largest |error| over those points.
pub const TARGET_MAX: f64 = 0.10;
/// Spacing in T of the samples of Z(T) written to the CSV.
pub const FRONT_SAMPLE_DT: f64 = 0.01;
/// Largest delay of the time origin the target allows, in T ([`best_time_shift`]).
pub const MAX_TIME_SHIFT: f64 = 0.3;
/// Spacing in T of the shifts tried by [`best_time_shift`].
pub const TIME_SHIFT_STEP: f64 = 0.005;
/// Resolutions of the study: particles across the column.
pub const DEFAULT_CELLS: [usize; 3] = [20, 40, 80];

/// Options of `sphm validate dam-collapse`.
#[derive(Clone, Debug, clap::Args)]
pub struct DamOptions {
    /// Profiles (repeatable; default corrected and accurate).
    #[arg(long = "profile")]
    pub profiles: Vec<String>,
    /// Particles across the column (repeatable; default 20, 40, 80).
    #[arg(long = "cells")]
    pub cells: Vec<usize>,
    /// End of each run in T = t sqrt(2 g / a).
    #[arg(long, default_value_t = DAM_T_END)]
    pub t_end: f64,
    /// Override any key of every run, e.g. --set walls.slip=2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

/// One measured point against the run.
#[derive(Clone, Debug, PartialEq)]
pub struct FrontError {
    pub series: &'static str,
    pub t: f64,
    pub z_exp: f64,
    pub z_sph: f64,
    /// (Z_sph - Z_exp) / Z_exp.
    pub rel: f64,
}

/// What one run measured.
#[derive(Clone, Debug)]
pub struct DamRun {
    pub profile: String,
    pub cells: usize,
    /// (T, Z) after every step, from T = 0.
    pub front: Vec<(f64, f64)>,
    /// T at which the front first reached the far wall (None: it did not).
    pub t_wall: Option<f64>,
    pub errors: Vec<FrontError>,
    /// The same against Koshizuka & Oka (not scored).
    pub ko_errors: Vec<FrontError>,
    /// The best-fitting time origin in [0, [`MAX_TIME_SHIFT`]] (scored).
    pub shift: Option<TimeShift>,
    /// None when the run reached its end time; the stability check's message otherwise.
    pub failure: Option<String>,
    pub steps: usize,
    pub wall_seconds: f64,
}

/// Mean |error| over the points with T <= [`T_TARGET`] (NaN without any).
pub fn mean_abs(errors: &[FrontError]) -> f64 {
    let (s, n) = errors
        .iter()
        .filter(|e| e.t <= T_TARGET)
        .fold((0.0, 0usize), |(s, n), e| (s + e.rel.abs(), n + 1));
    s / n as f64
}

/// Largest |error| over the points with T <= [`T_TARGET`] (NaN without any).
pub fn max_abs(errors: &[FrontError]) -> f64 {
    errors
        .iter()
        .filter(|e| e.t <= T_TARGET)
        .map(|e| e.rel.abs())
        .fold(f64::NAN, |m, v| if m.is_nan() || v > m { v } else { m })
}

impl DamRun {
    /// The scored points (T <= [`T_TARGET`]).
    fn scored(&self) -> impl Iterator<Item = &FrontError> {
        self.errors.iter().filter(|e| e.t <= T_TARGET)
    }

    /// Mean |error| over the scored points (NaN without any).
    pub fn mean_abs(&self) -> f64 {
        mean_abs(&self.errors)
    }

    /// Largest |error| over the scored points (NaN without any).
    pub fn max_abs(&self) -> f64 {
        max_abs(&self.errors)
    }

    /// Whether the run meets the target: with its fitted delay, mean and largest |error|
    /// within [`TARGET_MEAN`] and [`TARGET_MAX`].
    pub fn passes(&self) -> bool {
        self.failure.is_none()
            && self
                .shift
                .is_some_and(|s| s.mean <= TARGET_MEAN && s.max <= TARGET_MAX)
    }
}

/// Z = max_i x_i / a over the real particles.
pub fn front<const D: usize>(p: &Particles<D>, a: f64) -> f64 {
    p.x[..p.nrp]
        .iter()
        .fold(f64::NEG_INFINITY, |m, x| m.max(x[0]))
        / a
}

/// Z at `t` from the samples `front` (T increasing), linearly between the two around it;
/// None outside them.
pub fn interpolate(front: &[(f64, f64)], t: f64) -> Option<f64> {
    let k = front.partition_point(|&(tk, _)| tk < t);
    if k == 0 {
        return (front.first()?.0 == t).then_some(front[0].1);
    }
    let (t1, z1) = *front.get(k)?;
    let (t0, z0) = front[k - 1];
    Some(z0 + (z1 - z0) * (t - t0) / (t1 - t0))
}

/// The errors of `front` at Martin & Moyce's points before `t_last` (the far wall, or
/// the run's end).
pub fn front_errors(front: &[(f64, f64)], t_last: f64) -> Vec<FrontError> {
    series_errors(front, t_last, &MARTIN_MOYCE)
}

/// The errors of `front` at the points of `data` before `t_last`.
pub fn series_errors(
    front: &[(f64, f64)],
    t_last: f64,
    data: &[(&'static str, &[(f64, f64)])],
) -> Vec<FrontError> {
    let mut out = Vec::new();
    for &(series, points) in data {
        for &(t, z_exp) in points.iter().filter(|(t, _)| *t < t_last) {
            if let Some(z_sph) = interpolate(front, t) {
                out.push(FrontError {
                    series,
                    t,
                    z_exp,
                    z_sph,
                    rel: (z_sph - z_exp) / z_exp,
                });
            }
        }
    }
    out
}

/// The time origin that fits Martin & Moyce best: the SPH front delayed by `dt`,
/// Z_sph(T - dt) against Z_exp(T), with the mean and largest |error| over the points
/// with T <= [`T_TARGET`]. The experiment's release (its retaining wall removed) leaves
/// its t = 0 behind the column's; the target is read with this delay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeShift {
    pub dt: f64,
    pub mean: f64,
    pub max: f64,
}

/// The delay in [0, [`MAX_TIME_SHIFT`]] (steps of [`TIME_SHIFT_STEP`]) with the least
/// mean |error| against Martin & Moyce, the front known up to `t_last`; None when no
/// delay leaves a point to score.
pub fn best_time_shift(front: &[(f64, f64)], t_last: f64) -> Option<TimeShift> {
    let shifts = (MAX_TIME_SHIFT / TIME_SHIFT_STEP).round() as usize;
    (0..=shifts)
        .filter_map(|k| {
            let dt = k as f64 * TIME_SHIFT_STEP;
            let delayed: Vec<(f64, f64)> = front.iter().map(|&(t, z)| (t + dt, z)).collect();
            let e = front_errors(&delayed, t_last + dt);
            let mean = mean_abs(&e);
            (!mean.is_nan()).then(|| TimeShift {
                dt,
                mean,
                max: max_abs(&e),
            })
        })
        .min_by(|a, b| a.mean.total_cmp(&b.mean))
}

/// Run the water column of `profile` at `cells` particles across (see module doc).
pub fn dam_run(profile: &str, cells: usize, opts: &DamOptions) -> Result<DamRun> {
    // The resolution first (with its dt, steps and x0), then the user's keys over it.
    let mut cfg = resolve("dam-collapse", Some(profile), &[], None)?;
    if cfg.ext.geom.column_width <= 0.0 {
        bail!(
            "profile {profile} runs SPHM's gas column (geom.column_width = 0): the surge front \
             is measured on the water column, profiles corrected or accurate"
        );
    }
    dam_resolution(&mut cfg, cells);
    let keys: Vec<String> = opts
        .sets
        .iter()
        .map(|s| s.split('=').next().unwrap_or("").trim().to_string())
        .collect();
    let apply = |mut c: Config| -> Result<Config> {
        for (s, key) in opts.sets.iter().zip(&keys) {
            if matches!(
                key.as_str(),
                "geom.column_cells" | "geom.nrp" | "tip.max_nts"
            ) {
                bail!(
                    "--set {s} is not allowed here: --cells sets the resolution (and geom.nrp), \
                     --t-end the run's end"
                );
            }
            c = c.set(s)?;
        }
        Ok(c)
    };
    // (The column's size or wall model set: what follows from them derived again.)
    let (cfg, _) = crate::app::walled_profiles::follow_resolution(apply(cfg)?, &keys, apply)?;
    cfg.validate()
        .with_context(|| format!("--cells {cells} --profile {profile}"))?;
    let a = cfg.ext.geom.column_width;
    let scale = dam_time_scale(&cfg);
    let dx = a / cells as f64;
    // The front has reached the far wall when a particle's centre is within dx of it.
    let wall_z = (cfg.ext.geom.tank_width - dx) / a;
    crate::app::memory::check_until(&cfg, opts.t_end / scale, "--t-end")?;
    let start = Instant::now();
    let mut front_z = Vec::new();
    let mut t_wall = None;
    let first = crate::app::simulation::Simulation::<2>::new(&cfg)?;
    front_z.push((0.0, front(&first.parts, a)));
    let outcome = integrate::<2>(&cfg, Some(first.parts), Some(opts.t_end / scale), |sim| {
        let z = front(&sim.parts, a);
        let t = sim.time * scale;
        front_z.push((t, z));
        if t_wall.is_none() && z >= wall_z {
            t_wall = Some(t);
        }
        Ok(())
    });
    let (steps, failure) = match outcome {
        Ok(sim) => (sim.its, None),
        Err(e) => (front_z.len() - 1, Some(format!("{e:#}"))),
    };
    let t_last = t_wall.unwrap_or_else(|| front_z.last().map_or(0.0, |f| f.0));
    Ok(DamRun {
        profile: profile.to_string(),
        cells,
        errors: front_errors(&front_z, t_last),
        ko_errors: series_errors(&front_z, t_last, &[(KOSHIZUKA_OKA_LABEL, KOSHIZUKA_OKA)]),
        shift: best_time_shift(&front_z, t_last),
        front: front_z,
        t_wall,
        failure,
        steps,
        wall_seconds: start.elapsed().as_secs_f64(),
    })
}

/// `sphm validate dam-collapse`: the runs, the table, the CSV files and the figure.
pub fn dam_collapse(opts: &DamOptions) -> Result<Vec<DamRun>> {
    if !(opts.t_end > 0.0 && opts.t_end.is_finite()) {
        bail!("--t-end {} is not allowed: a time T > 0", opts.t_end);
    }
    let profiles: Vec<String> = if opts.profiles.is_empty() {
        vec!["corrected".into(), "accurate".into()]
    } else {
        opts.profiles.clone()
    };
    let cells: Vec<usize> = if opts.cells.is_empty() {
        DEFAULT_CELLS.to_vec()
    } else {
        opts.cells.clone()
    };
    if let Some(n) = cells
        .iter()
        .find(|&&n| n < crate::scene::walls::DAM_MIN_CELLS)
    {
        bail!(
            "--cells {n} is not allowed: at least {} particles across the column",
            crate::scene::walls::DAM_MIN_CELLS
        );
    }
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    println!(
        "dam collapse, n^2 = 2: surge front Z = x/a against Martin & Moyce (1952), errors at \
         the measured T <= {T_TARGET} before the front reaches the far wall:"
    );
    println!(
        "{:<10} {:>6} {:>7} {:>7} {:>7} {:>9} {:>9} {:>6} {:>9} {:>9} {:>9} {:>9} {:>8}  result",
        "profile",
        "cells",
        "steps",
        "T wall",
        "points",
        "mean|e|",
        "max|e|",
        "dT",
        "dT mean",
        "dT max",
        "K&O mean",
        "K&O max",
        "wall s"
    );
    let mut runs = Vec::new();
    for profile in &profiles {
        for &n in &cells {
            let r = dam_run(profile, n, opts)?;
            let verdict = match &r.failure {
                Some(f) => format!("FAILS: {f}"),
                None if r.passes() => "meets the target".into(),
                None => "misses the target".into(),
            };
            let (dt, dt_mean, dt_max) = r
                .shift
                .map_or((f64::NAN, f64::NAN, f64::NAN), |s| (s.dt, s.mean, s.max));
            println!(
                "{:<10} {:>6} {:>7} {:>7} {:>7} {:>8.2}% {:>8.2}% {:>6.3} {:>8.2}% {:>8.2}% {:>8.2}% {:>8.2}% {:>8.1}  {verdict}",
                r.profile,
                r.cells,
                r.steps,
                r.t_wall.map_or("-".to_string(), |t| format!("{t:.3}")),
                r.scored().count(),
                100.0 * r.mean_abs(),
                100.0 * r.max_abs(),
                dt,
                100.0 * dt_mean,
                100.0 * dt_max,
                100.0 * mean_abs(&r.ko_errors),
                100.0 * max_abs(&r.ko_errors),
                r.wall_seconds
            );
            runs.push(r);
            write_outputs(&runs, opts)?;
        }
    }
    println!("points (T, Z measured, Z SPH, error) of each run:");
    for r in &runs {
        let each: Vec<String> = r
            .errors
            .iter()
            .map(|e| {
                format!(
                    "{:.3} {:.3} {:.3} {:+.1}%",
                    e.t,
                    e.z_exp,
                    e.z_sph,
                    100.0 * e.rel
                )
            })
            .collect();
        println!("  {} {}: {}", r.profile, r.cells, each.join(" | "));
    }
    println!(
        "the time origin that fits Martin & Moyce best, dT in [0, {MAX_TIME_SHIFT}] (scored: \
         Z_sph(T - dT) against Z(T)):"
    );
    for r in &runs {
        if let Some(s) = r.shift {
            println!(
                "  {} {}: dT = {:.3}, mean |e| {:.2}%, max |e| {:.2}%",
                r.profile,
                r.cells,
                s.dt,
                100.0 * s.mean,
                100.0 * s.max
            );
        }
    }
    println!("wrote {}", opts.out.join("dam_collapse_*.csv").display());
    Ok(runs)
}

/// The CSV files and the figure of the runs so far.
fn write_outputs(runs: &[DamRun], opts: &DamOptions) -> Result<()> {
    let mut front = String::from("profile,cells,T,Z\n");
    let mut errors = String::from("profile,cells,series,T,Z_measured,Z_sph,rel_error\n");
    let mut summary = String::from(
        "profile,cells,steps,t_wall,points,mean_abs_error,max_abs_error,passes,ko_mean_abs_error,ko_max_abs_error,shift_T,shift_mean_abs_error,shift_max_abs_error,wall_s,failure\n",
    );
    for r in runs {
        let mut next = 0.0;
        for &(t, z) in &r.front {
            if t >= next {
                let _ = writeln!(
                    front,
                    "{},{},{},{}",
                    r.profile,
                    r.cells,
                    fmt_f64(t),
                    fmt_f64(z)
                );
                next = t + FRONT_SAMPLE_DT;
            }
        }
        for e in r.errors.iter().chain(&r.ko_errors) {
            let _ = writeln!(
                errors,
                "{},{},{},{},{},{},{}",
                r.profile,
                r.cells,
                e.series,
                fmt_f64(e.t),
                fmt_f64(e.z_exp),
                fmt_f64(e.z_sph),
                fmt_f64(e.rel)
            );
        }
        let _ = writeln!(
            summary,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
            r.profile,
            r.cells,
            r.steps,
            r.t_wall.map_or(String::new(), fmt_f64),
            r.scored().count(),
            fmt_f64(r.mean_abs()),
            fmt_f64(r.max_abs()),
            r.passes(),
            fmt_f64(mean_abs(&r.ko_errors)),
            fmt_f64(max_abs(&r.ko_errors)),
            r.shift.map_or(String::new(), |s| fmt_f64(s.dt)),
            r.shift.map_or(String::new(), |s| fmt_f64(s.mean)),
            r.shift.map_or(String::new(), |s| fmt_f64(s.max)),
            fmt_f64(r.wall_seconds),
            r.failure.clone().unwrap_or_default().replace('"', "'")
        );
    }
    write_atomic(&opts.out.join("dam_collapse_front.csv"), &front)?;
    write_atomic(&opts.out.join("dam_collapse_errors.csv"), &errors)?;
    write_atomic(&opts.out.join("dam_collapse_summary.csv"), &summary)?;
    if !plot::ENABLED {
        println!("{}", plot::DISABLED_NOTE);
        return Ok(());
    }
    let mut profiles: Vec<&str> = runs.iter().map(|r| r.profile.as_str()).collect();
    profiles.dedup();
    let panels: Vec<Panel> = profiles
        .iter()
        .map(|&profile| {
            let mut series: Vec<Series> = runs
                .iter()
                .filter(|r| r.profile == profile)
                .enumerate()
                .map(|(k, r)| Series {
                    label: format!("SPH, {} across", r.cells),
                    points: r.front.clone(),
                    mark: Mark::Line,
                    color: PALETTE[1 + k % (PALETTE.len() - 1)],
                })
                .collect();
            // (The measurements within the runs' time.)
            let within = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
                points
                    .iter()
                    .copied()
                    .filter(|p| p.0 <= opts.t_end)
                    .collect()
            };
            for (k, (label, points)) in MARTIN_MOYCE.iter().enumerate() {
                series.push(Series {
                    label: label.to_string(),
                    points: within(points),
                    mark: Mark::Points,
                    color: PALETTE[if k == 0 { 0 } else { 4 }],
                });
            }
            series.push(Series {
                label: KOSHIZUKA_OKA_LABEL.into(),
                points: within(KOSHIZUKA_OKA),
                mark: Mark::Points,
                color: PALETTE[5],
            });
            Panel {
                title: format!("dam collapse, n^2 = 2, {profile}"),
                xlabel: "T = t sqrt(2g/a)".into(),
                ylabel: "Z = x_front / a".into(),
                series,
                loglog: false,
            }
        })
        .collect();
    plot::panels(
        &opts.out.join("dam_collapse_front.png"),
        &panels,
        panels.len(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_errors_of_a_known_front() {
        let f = [(0.0, 1.0), (1.0, 2.0), (2.0, 4.0)];
        assert_eq!(interpolate(&f, 0.0), Some(1.0));
        assert_eq!(interpolate(&f, 0.5), Some(1.5));
        assert_eq!(interpolate(&f, 1.5), Some(3.0));
        assert_eq!(interpolate(&f, 2.5), None);
        assert_eq!(interpolate(&f, -0.1), None);
        // A front through the measured points scores zero there; 10 % ahead, +10 %.
        let (_, points) = MARTIN_MOYCE[0];
        let exact: Vec<(f64, f64)> = points.to_vec();
        let e = front_errors(&exact, 3.0);
        let n1 = points.iter().filter(|p| p.0 < 3.0).count();
        assert!(e.iter().take(n1).all(|e| e.rel.abs() < 1e-12), "{e:?}");
        let ahead: Vec<(f64, f64)> = points.iter().map(|&(t, z)| (t, 1.1 * z)).collect();
        let e = front_errors(&ahead, 3.0);
        assert!(
            e.iter().take(n1).all(|e| (e.rel - 0.1).abs() < 1e-12),
            "{e:?}"
        );
        // Points past the far wall are not scored.
        assert!(front_errors(&exact, 1.0).iter().all(|e| e.t < 1.0));
    }

    #[test]
    fn the_best_time_shift_finds_a_front_that_runs_early() {
        // Martin & Moyce's first series as a front 0.2 in T early. Delayed by 0.2 it
        // is the series again: the fit lands on 0.2 and scores what the series on time
        // scores (its own points exactly, the second series' scatter about them), far
        // better than the front as run.
        let (_, points) = MARTIN_MOYCE[0];
        let early: Vec<(f64, f64)> = points.iter().map(|&(t, z)| (t - 0.2, z)).collect();
        let s = best_time_shift(&early, 6.0).unwrap();
        assert!((s.dt - 0.2).abs() < 1e-9, "{s:?}");
        let as_run = mean_abs(&front_errors(&early, 6.0));
        assert!(as_run > 0.05 && s.mean < 0.02, "{as_run} {s:?}");
        // The series on time fits best with no delay at all.
        let on_time = best_time_shift(points, 6.0).unwrap();
        assert!(
            on_time.dt == 0.0 && (on_time.mean - s.mean).abs() < 1e-12,
            "{on_time:?}"
        );
        // No front, no fit.
        assert_eq!(best_time_shift(&[], 3.0), None);
        // A front 0.4 early is fitted at the largest delay allowed, 0.3, and still leads.
        let too_early: Vec<(f64, f64)> = points.iter().map(|&(t, z)| (t - 0.4, z)).collect();
        let s = best_time_shift(&too_early, 6.0).unwrap();
        assert!(
            (s.dt - MAX_TIME_SHIFT).abs() < 1e-9 && s.mean > 0.02,
            "{s:?}"
        );
    }

    #[test]
    fn the_target_is_read_with_the_fitted_delay() {
        let (_, points) = MARTIN_MOYCE[0];
        let run = |lead: f64| {
            let front: Vec<(f64, f64)> = points.iter().map(|&(t, z)| (t - lead, z)).collect();
            DamRun {
                profile: "accurate".into(),
                cells: 40,
                errors: front_errors(&front, 6.0),
                ko_errors: Vec::new(),
                shift: best_time_shift(&front, 6.0),
                front,
                t_wall: None,
                failure: None,
                steps: 1,
                wall_seconds: 0.0,
            }
        };
        // 0.2 early: 7-30 % off as run, within the target delayed.
        let early = run(0.2);
        assert!(
            early.max_abs() > TARGET_MAX && early.passes(),
            "{:?}",
            early.shift
        );
        // 0.6 early: beyond the delay the target allows.
        assert!(!run(0.6).passes());
        let mut failed = run(0.0);
        assert!(failed.passes());
        failed.failure = Some("unstable".into());
        assert!(!failed.passes());
    }
}
