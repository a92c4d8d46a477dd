//! Ports no original routine: `sphm validate hydrostatic-tank`: water at rest in a closed
//! tank, one run per wall model, against the hydrostatic pressure p = rho0 g (H - y).
//!
//! No original has the scene (Adami, Hu & Adams 2012, Sec. 6, and PySPH's
//! `hydrostatic_tank.py` use it to test wall treatments). For each wall model (the
//! Lennard-Jones force of Sec. 6.2, the normal force of Secs. 6.3.1-6.3.2 choice 1 as
//! printed, the radial force of Sec. 6.3.4, and dummy particles, Adami et al. 2012) the
//! tank of [`crate::scene::walls`] runs to `--t-end` ([`VALIDATE_T_END`] by default) and is
//! measured on its real particles:
//!
//! - the pressure error |p_i - rho0 g (H - y_i)| relative to the local rho0 g (H - y_i),
//!   largest and rms over the particles below the first two rows (y < H - 2 dx; the
//!   surface rows have an incomplete kernel), and the largest relative to rho0 g H over
//!   every particle, the surface rows too; both at half the run (1 s by default) and at
//!   its end (2 s), the worse of the two kept;
//! - how many particles lie inside a wall (a run whose particle crosses a wall is
//!   stopped by the stability check, which names the wall and the step: that is the
//!   model's result);
//! - the kinetic energy per particle relative to m g H, the largest of the samples (every
//!   50 steps) of the run's second half: a motion that decays and grows again (the 3D tank
//!   at alpha = 0.24 does after t ~ 0.5 s) is caught, not only the last state.
//!
//! Targets, at both times: [`TARGET_LOCAL`] of the local pressure, [`TARGET_DEPTH`] of
//! rho0 g H, no particle in a wall, kinetic energy below [`TARGET_KINETIC`] m g H.
//!
//! Pressure against depth: the real particles of the last state grouped in rows of the
//! lattice, counted from the surface (row k holds H - y in [k dx, (k+1) dx)), with each
//! row's mean pressure beside rho0 g (H - y) and the mean, least and largest relative
//! error; written per wall model to `hydrostatic_tank_<D>d_rows.csv` and drawn in
//! `hydrostatic_tank_<D>d_pressure.png`.

use crate::app::output::{fmt_f64, write_atomic};
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::validate::integrate;
use crate::particles::Particles;
use crate::scene::walls::{scene_walls, tank_lattice, TANK_DEPTH};
use crate::scheme::keys::Setup;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// The wall models of the table: label and the `--set`s that select it.
pub const TANK_MODELS: &[(&str, &[&str])] = &[
    (
        "lennard-jones",
        &["walls.model=1", "sph.boundary_force_approach=1"],
    ),
    (
        "normal-force",
        &["walls.model=1", "sph.boundary_force_approach=3"],
    ),
    (
        "radial-force",
        &["walls.model=1", "sph.boundary_force_approach=4"],
    ),
    ("ghost", &["walls.model=2"]),
];

/// The validation's default simulated time (s): twice the scene's 1 s, long enough to
/// see a motion that grows again.
pub const VALIDATE_T_END: f64 = 2.0;
/// Largest pressure error relative to the local rho0 g (H - y), below the first two rows.
pub const TARGET_LOCAL: f64 = 0.01;
/// Largest pressure error relative to rho0 g H, every particle.
pub const TARGET_DEPTH: f64 = 0.003;
/// Largest kinetic energy per particle over m g H of the run's second half.
pub const TARGET_KINETIC: f64 = 1e-6;

/// Options of `sphm validate hydrostatic-tank`.
#[derive(Clone, Debug, clap::Args)]
pub struct TankOptions {
    /// Dimension of the tank: 2 or 3.
    #[arg(long, default_value_t = 2)]
    pub dim: usize,
    /// Profile the runs start from.
    #[arg(long, default_value = "corrected")]
    pub profile: String,
    /// Wall model (repeatable; default all): lennard-jones, normal-force, radial-force, ghost.
    #[arg(long = "model")]
    pub models: Vec<String>,
    /// Override any key of every run, e.g. --set sph.skf=3 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Simulated time of each run (s).
    #[arg(long, default_value_t = VALIDATE_T_END)]
    pub t_end: f64,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

/// What one run of the tank measured.
#[derive(Clone, Debug)]
pub struct TankResult {
    pub model: String,
    /// None when the run completed; the stability check's message otherwise.
    pub failure: Option<String>,
    pub time: f64,
    pub steps: usize,
    pub wall_seconds: f64,
    /// The largest local error below the first two rows (the worse of half the run and its
    /// end), its rms (at the end), the largest error over rho0 g H of every particle (the
    /// worse of the two times).
    pub p_local_max: f64,
    pub p_local_rms: f64,
    pub p_depth_max: f64,
    /// The time of the first check (half the run; None when the run stopped before it)
    /// and its two largest errors (local, over rho0 g H).
    pub half: Option<(f64, f64, f64)>,
    pub inside_walls: usize,
    /// The largest kinetic energy per particle over m g H of the run's second half.
    pub kinetic_per_mgh: f64,
    /// Pressure against depth, row by row from the surface ([`pressure_rows`]).
    pub rows: Vec<PressureRow>,
}

/// One row of the tank's lattice (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct PressureRow {
    /// Rows from the surface (0: the top row).
    pub row: usize,
    /// Mean depth H - y of its particles (m).
    pub depth: f64,
    /// Particles in the row.
    pub count: usize,
    /// Mean SPH pressure (Pa).
    pub p_mean: f64,
    /// Mean rho0 g (H - y_i) (Pa).
    pub p_exact: f64,
    /// Mean, least and largest (p_i - rho0 g (H - y_i)) / (rho0 g (H - y_i)).
    pub err_mean: f64,
    pub err_min: f64,
    pub err_max: f64,
}

/// The rows of [`PressureRow`] of a tank state, from the surface down.
pub fn pressure_rows<const D: usize>(p: &Particles<D>, params: &Setup) -> Vec<PressureRow> {
    let dx = tank_lattice(&params.ext.geom, D).1;
    let rho0g = crate::beyond::tait::TAIT_RHO0 * params.sph.g.abs();
    let mut rows: Vec<PressureRow> = Vec::new();
    for i in 0..p.nrp {
        let depth = TANK_DEPTH - p.x[i][D - 1];
        if !(depth > 0.0 && depth.is_finite()) {
            continue;
        }
        let k = (depth / dx).floor() as usize;
        if rows.len() <= k {
            rows.extend((rows.len()..=k).map(|row| PressureRow {
                row,
                depth: 0.0,
                count: 0,
                p_mean: 0.0,
                p_exact: 0.0,
                err_mean: 0.0,
                err_min: f64::INFINITY,
                err_max: f64::NEG_INFINITY,
            }));
        }
        let exact = rho0g * depth;
        let e = (p.p[i] - exact) / exact;
        let r = &mut rows[k];
        r.count += 1;
        r.depth += depth;
        r.p_mean += p.p[i];
        r.p_exact += exact;
        r.err_mean += e;
        r.err_min = r.err_min.min(e);
        r.err_max = r.err_max.max(e);
    }
    rows.retain(|r| r.count > 0);
    for r in &mut rows {
        let n = r.count as f64;
        r.depth /= n;
        r.p_mean /= n;
        r.p_exact /= n;
        r.err_mean /= n;
    }
    rows
}

impl TankResult {
    /// Whether the run meets the three targets.
    pub fn passes(&self) -> bool {
        self.failure.is_none()
            && self.half.is_some()
            && self.p_local_max <= TARGET_LOCAL
            && self.p_depth_max <= TARGET_DEPTH
            && self.inside_walls == 0
            && self.kinetic_per_mgh < TARGET_KINETIC
    }
}

/// The measures of the module doc on a tank state.
pub fn tank_measures<const D: usize>(
    p: &Particles<D>,
    params: &Setup,
) -> (f64, f64, f64, usize, f64) {
    let g = params.sph.g.abs();
    let dx = tank_lattice(&params.ext.geom, D).1;
    let rho0g = crate::beyond::tait::TAIT_RHO0 * g;
    let walls = scene_walls::<D>(params);
    let (mut lmax, mut l2, mut n, mut dmax, mut inside) = (0.0f64, 0.0, 0, 0.0f64, 0);
    for i in 0..p.nrp {
        let y = p.x[i][D - 1];
        if walls.iter().any(|w| w.depth(&p.x[i]) > 0.0) {
            inside += 1;
        }
        let exact = rho0g * (TANK_DEPTH - y);
        let e = (p.p[i] - exact).abs();
        dmax = dmax.max(e / (rho0g * TANK_DEPTH));
        if y < TANK_DEPTH - 2.0 * dx {
            lmax = lmax.max(e / exact);
            l2 += (e / exact).powi(2);
            n += 1;
        }
    }
    (
        lmax,
        (l2 / n.max(1) as f64).sqrt(),
        dmax,
        inside,
        kinetic_per_mgh(p, params),
    )
}

/// The kinetic energy per real particle over m g H.
pub fn kinetic_per_mgh<const D: usize>(p: &Particles<D>, params: &Setup) -> f64 {
    let ke: f64 = (0..p.nrp)
        .map(|i| 0.5 * p.mass[i] * p.v[i].iter().map(|v| v * v).sum::<f64>())
        .sum();
    ke / p.nrp.max(1) as f64 / (p.mass[0] * params.sph.g.abs() * TANK_DEPTH)
}

fn run_one<const D: usize>(label: &str, sets: &[String], opts: &TankOptions) -> Result<TankResult> {
    let example = if D == 3 {
        "hydrostatic-tank-3d"
    } else {
        "hydrostatic-tank"
    };
    let cfg = resolve(example, Some(&opts.profile), sets, None)?;
    crate::app::memory::check_until(&cfg, opts.t_end, "--t-end")?;
    let params = cfg.setup();
    let start = Instant::now();
    let mut last: Option<(Particles<D>, f64, usize)> = None;
    let t_end = opts.t_end;
    let mut late_kinetic = 0.0f64;
    let mut half = None;
    let outcome = integrate::<D>(&cfg, None, Some(t_end), |sim| {
        if half.is_none() && sim.time >= 0.5 * t_end - 0.5 * sim.dt {
            let (local, _, depth, _, _) = tank_measures(&sim.parts, &params);
            half = Some((sim.time, local, depth));
        }
        if sim.its % 50 == 0 {
            last = Some((sim.parts.clone(), sim.time, sim.its));
            if sim.time >= 0.5 * t_end {
                late_kinetic = late_kinetic.max(kinetic_per_mgh(&sim.parts, &params));
            }
        }
        Ok(())
    });
    let wall_seconds = start.elapsed().as_secs_f64();
    let (parts, time, steps, failure) = match outcome {
        Ok(sim) => (sim.parts, sim.time, sim.its, None),
        Err(e) => {
            let (parts, time, steps) =
                last.with_context(|| format!("{label}: failed before step 50: {e:#}"))?;
            (parts, time, steps, Some(format!("{e:#}")))
        }
    };
    let (local_end, p_local_rms, depth_end, inside_walls, kinetic_end) =
        tank_measures(&parts, &params);
    let (p_local_max, p_depth_max) = match half {
        Some((_, local, depth)) => (local.max(local_end), depth.max(depth_end)),
        None => (local_end, depth_end),
    };
    let kinetic_per_mgh = late_kinetic.max(kinetic_end);
    let rows = pressure_rows(&parts, &params);
    Ok(TankResult {
        model: label.to_string(),
        failure,
        time,
        steps,
        wall_seconds,
        p_local_max,
        p_local_rms,
        p_depth_max,
        half,
        inside_walls,
        kinetic_per_mgh,
        rows,
    })
}

/// `sphm validate hydrostatic-tank`: a run per wall model, the table and its CSV.
pub fn hydrostatic_tank(opts: &TankOptions) -> Result<Vec<TankResult>> {
    if opts.dim != 2 && opts.dim != 3 {
        bail!("--dim {} is not allowed: 2 or 3", opts.dim);
    }
    if !(opts.t_end > 0.0 && opts.t_end.is_finite()) {
        bail!(
            "--t-end {} is not allowed: a finite time > 0 (s)",
            opts.t_end
        );
    }
    let models: Vec<&(&str, &[&str])> = if opts.models.is_empty() {
        TANK_MODELS.iter().collect()
    } else {
        let mut v = Vec::new();
        for m in &opts.models {
            match TANK_MODELS.iter().find(|(l, _)| l == m) {
                Some(x) => v.push(x),
                None => bail!(
                    "--model {m:?} is not allowed: one of {:?}",
                    TANK_MODELS.iter().map(|(l, _)| *l).collect::<Vec<_>>()
                ),
            }
        }
        v
    };
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    let mut results = Vec::new();
    println!(
        "hydrostatic tank ({}D, H = {TANK_DEPTH} m, profile {}), pressure errors below the \
         first two rows:",
        opts.dim, opts.profile
    );
    println!(
        "{:<14} {:>7} {:>10} {:>10} {:>10} {:>7} {:>10} {:>7}  result",
        "wall model", "t", "p max", "p rms", "p/(rgH)", "inside", "KE/(mgH)", "wall s"
    );
    println!(
        "(p max below the first two rows, local; p/(rgH) every particle: the worse of \
         t_end/2 and t_end; KE/(mgH): the largest of the second half of the run, t >= \
         t_end/2; targets {TARGET_LOCAL}, {TARGET_DEPTH}, {TARGET_KINETIC})"
    );
    let mut csv = String::from(
        "dim,model,t,steps,p_local_max,p_local_rms,p_depth_max,inside_walls,kinetic_per_mgh,wall_s,passes,failure\n",
    );
    for (label, model_sets) in models {
        let mut sets: Vec<String> = model_sets.iter().map(|s| s.to_string()).collect();
        sets.extend(opts.sets.iter().cloned());
        let r = if opts.dim == 3 {
            run_one::<3>(label, &sets, opts)?
        } else {
            run_one::<2>(label, &sets, opts)?
        };
        let verdict = match &r.failure {
            Some(f) => format!("FAILS: {f}"),
            None if r.passes() => "passes".to_string(),
            None => "fails a target".to_string(),
        };
        if let Some((t, local, depth)) = r.half {
            println!(
                "{:<14} {t:>7.4} {local:>10.3e} {:>10} {depth:>10.3e}",
                r.model, ""
            );
        }
        println!(
            "{:<14} {:>7.4} {:>10.3e} {:>10.3e} {:>10.3e} {:>7} {:>10.3e} {:>7.1}  {verdict}",
            r.model,
            r.time,
            r.p_local_max,
            r.p_local_rms,
            r.p_depth_max,
            r.inside_walls,
            r.kinetic_per_mgh,
            r.wall_seconds
        );
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
            opts.dim,
            r.model,
            fmt_f64(r.time),
            r.steps,
            fmt_f64(r.p_local_max),
            fmt_f64(r.p_local_rms),
            fmt_f64(r.p_depth_max),
            r.inside_walls,
            fmt_f64(r.kinetic_per_mgh),
            fmt_f64(r.wall_seconds),
            r.passes(),
            r.failure.clone().unwrap_or_default().replace('"', "'")
        );
        crate::app::output::write_atomic(
            &opts.out.join(format!("hydrostatic_tank_{}d.csv", opts.dim)),
            &csv,
        )?;
        results.push(r);
    }
    write_rows(opts, &results)?;
    println!(
        "wrote {} and its _rows.csv (pressure against depth)",
        opts.out
            .join(format!("hydrostatic_tank_{}d.csv", opts.dim))
            .display()
    );
    Ok(results)
}

/// The rows of every model's last state, and the figure of their errors against depth.
fn write_rows(opts: &TankOptions, results: &[TankResult]) -> Result<()> {
    let mut csv = String::from("model,row,depth,count,p_mean,p_exact,err_mean,err_min,err_max\n");
    for r in results {
        for w in &r.rows {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{}",
                r.model,
                w.row,
                fmt_f64(w.depth),
                w.count,
                fmt_f64(w.p_mean),
                fmt_f64(w.p_exact),
                fmt_f64(w.err_mean),
                fmt_f64(w.err_min),
                fmt_f64(w.err_max)
            );
        }
    }
    let stem = format!("hydrostatic_tank_{}d", opts.dim);
    write_atomic(&opts.out.join(format!("{stem}_rows.csv")), &csv)?;
    if !plot::ENABLED {
        println!("{}", plot::DISABLED_NOTE);
        return Ok(());
    }
    // (Rows 0 and 1, the surface rows outside the target, are left out of the figure:
    // their tens of per cent would flatten the rest.)
    let series = results
        .iter()
        .enumerate()
        .map(|(k, r)| Series {
            label: r.model.clone(),
            points: r
                .rows
                .iter()
                .filter(|w| w.row >= 2)
                .map(|w| (w.depth / TANK_DEPTH, 100.0 * w.err_mean))
                .collect(),
            mark: Mark::LinePoints,
            color: PALETTE[(1 + k) % PALETTE.len()],
        })
        .collect();
    let panel = Panel {
        title: format!(
            "hydrostatic tank {}D, {}: row-mean pressure error",
            opts.dim, opts.profile
        ),
        xlabel: "depth (H - y) / H".into(),
        ylabel: "(p - rho0 g (H - y)) / (rho0 g (H - y)), %".into(),
        series,
        loglog: false,
    };
    plot::panels(&opts.out.join(format!("{stem}_pressure.png")), &[panel], 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(local: f64, depth: f64, half: Option<(f64, f64, f64)>) -> TankResult {
        TankResult {
            model: "ghost".into(),
            failure: None,
            time: 2.0,
            steps: 1,
            wall_seconds: 0.0,
            p_local_max: local,
            p_local_rms: 0.0,
            p_depth_max: depth,
            half,
            inside_walls: 0,
            kinetic_per_mgh: 0.0,
            rows: Vec::new(),
        }
    }

    /// Both measures at both times: a run misses with either measure over its target, or
    /// without the check at half the run.
    #[test]
    fn the_tank_targets_are_both_measures_at_both_times() {
        let half = Some((1.0, 0.005, 0.001));
        assert!(result(0.009, 0.002, half).passes());
        assert!(!result(0.011, 0.002, half).passes());
        assert!(!result(0.009, 0.004, half).passes());
        assert!(!result(0.009, 0.002, None).passes());
        assert!(!result(f64::NAN, 0.002, half).passes());
    }
}
