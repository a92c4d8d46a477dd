//! Ports no original routine: `sphm validate shear-cavity --re 100`: the cavity at Re = 100 against Ghia et al. (1982).
//!
//! Ports no original routine: SPHM's cavity is water at Re = 1 (paper Sec. 7.2). The
//! cavity the field compares is Re = U L / nu = 100, against U. Ghia, K. N. Ghia and
//! C. T. Shin, "High-Re solutions for incompressible flow using the Navier-Stokes
//! equations and a multigrid method", J. Comput. Phys. 48:387-411 (1982), Table I (u on
//! the vertical centreline) and Table II (v on the horizontal one), whose Re = 100
//! columns are [`GHIA_U`] and [`GHIA_V`] (cross-checked against the copy in PySPH's
//! `pysph/examples/ghia_cavity_data.py`), and the primary vortex of their table of vortex
//! properties, [`GHIA_VORTEX`].
//!
//! The run: the cavity of the profile (default `accurate`) with `flp.eta` =
//! rho0 U L / 100 = 1e-5 Pa s, to t = 10 L/U ([`GHIA_T_END`]; the time step follows from
//! eta under `accurate`, [`crate::app::cavity_step`]). Measured: the SPH velocity
//! interpolated with the kernel ([`interpolate_velocity`]) at Ghia's points, the rms and
//! largest error relative to the lid speed over the interior points
//! 0.05 <= s <= 0.955 ([`INTERIOR`]); the extremes u_min, v_max, v_min on dense
//! centrelines; the primary vortex's centre, the minimum of the stream function
//! psi(x, y) = int_0^y u(x, s) ds on a grid, refined by a parabola through its
//! neighbours. Target: rms <= [`GHIA_TARGET_RMS`] in u and in v.

use crate::app::output::fmt_f64;
use crate::app::plot::{self, Mark, Panel, Series, PALETTE};
use crate::app::run::resolve;
use crate::app::validate::refuse_step_count;
use crate::app::validate_cavity::{
    interpolate_velocity, run_monitored, within, CavityOptions, LinePoint, Steadiness,
};
use crate::examples::shear_cavity::{RHO0, SIDE, V_INF};
use crate::kernel::SmoothingKernel;
use crate::particles::Particles;
use anyhow::{bail, Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The Reynolds number of Ghia et al.'s columns held here.
pub const GHIA_RE: f64 = 100.0;
/// Ghia et al. (1982), Table I, Re = 100: (y / L, u / U) on the vertical centreline.
pub const GHIA_U: [(f64, f64); 17] = [
    (1.0000, 1.00000),
    (0.9766, 0.84123),
    (0.9688, 0.78871),
    (0.9609, 0.73722),
    (0.9531, 0.68717),
    (0.8516, 0.23151),
    (0.7344, 0.00332),
    (0.6172, -0.13641),
    (0.5000, -0.20581),
    (0.4531, -0.21090),
    (0.2813, -0.15662),
    (0.1719, -0.10150),
    (0.1016, -0.06434),
    (0.0703, -0.04775),
    (0.0625, -0.04192),
    (0.0547, -0.03717),
    (0.0000, 0.00000),
];
/// Ghia et al. (1982), Table II, Re = 100: (x / L, v / U) on the horizontal centreline.
pub const GHIA_V: [(f64, f64); 17] = [
    (1.0000, 0.00000),
    (0.9688, -0.05906),
    (0.9609, -0.07391),
    (0.9531, -0.08864),
    (0.9453, -0.10313),
    (0.9063, -0.16914),
    (0.8594, -0.22445),
    (0.8047, -0.24533),
    (0.5000, 0.05454),
    (0.2344, 0.17527),
    (0.2266, 0.17507),
    (0.1563, 0.16077),
    (0.0938, 0.12317),
    (0.0781, 0.10890),
    (0.0703, 0.10091),
    (0.0625, 0.09233),
    (0.0000, 0.00000),
];
/// Ghia et al. (1982), the primary vortex at Re = 100: centre (x / L, y / L) and the
/// stream function there, psi / (U L).
pub const GHIA_VORTEX: (f64, f64, f64) = (0.6172, 0.7344, -0.103423);
/// The interior of Ghia's points that the errors are taken over: s / L in this range
/// (the points in the walls' first two spacings at 40^2 left out, as for PySPH's
/// figures in README).
pub const INTERIOR: (f64, f64) = (0.05, 0.955);
/// Simulated time, in L / U: the vortex is steady to the figures printed by then.
pub const GHIA_T_END: f64 = 10.0;
/// Target: rms error at the interior points, in u and in v, relative to the lid speed.
pub const GHIA_TARGET_RMS: f64 = 0.005;
/// Points of the dense centrelines (the figure, the extremes).
const LINE_POINTS: usize = 201;
/// Grid points per side of the stream-function grid.
const PSI_GRID: usize = 101;

/// What `sphm validate shear-cavity --re 100` measured (velocities relative to U,
/// positions to L).
#[derive(Clone, Debug)]
pub struct GhiaValidation {
    pub steps: usize,
    pub time: f64,
    pub dt: f64,
    pub wall_seconds: f64,
    pub monitor: Vec<Steadiness>,
    /// (s, SPH, Ghia) at every point of Tables I and II.
    pub u_points: Vec<LinePoint>,
    pub v_points: Vec<LinePoint>,
    /// rms and largest |SPH - Ghia| over the interior points.
    pub u_rms: f64,
    pub u_err_max: f64,
    pub v_rms: f64,
    pub v_err_max: f64,
    /// (s, value) of the dense centrelines.
    pub u_line: Vec<(f64, f64)>,
    pub v_line: Vec<(f64, f64)>,
    /// (s, value) of min u on x = L/2, max and min v on y = L/2.
    pub u_min: (f64, f64),
    pub v_max: (f64, f64),
    pub v_min: (f64, f64),
    /// The primary vortex: (x, y, psi).
    pub vortex: (f64, f64, f64),
}

/// The span (in L/U) at the end of the run over which [`spread`] gathers the monitor's
/// samples: the velocities change by a few per cent of U within an acoustic time L/c0
/// (0.1 L/U), so one snapshot's rms can be half or twice its neighbours' (docs/walls.md).
pub const SPREAD_SPAN: f64 = 2.0;

/// The monitor's rms errors over the samples of a run's last span: how far one
/// snapshot's figure can be from the next.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    pub samples: usize,
    /// (mean, largest) of the rms error of u and of v.
    pub u: (f64, f64),
    pub v: (f64, f64),
}

/// The [`Spread`] of the samples of `monitor` at t >= `t_end` - `span` (s); `None` when
/// there is none.
pub fn spread(monitor: &[Steadiness], t_end: f64, span: f64) -> Option<Spread> {
    // (The samples' t is a sum of steps: a sample at t_end - span is taken.)
    let from = t_end - span - 1e-9 * t_end.abs();
    let late: Vec<&Steadiness> = monitor.iter().filter(|m| m.t >= from).collect();
    if late.is_empty() {
        return None;
    }
    let n = late.len() as f64;
    let stats = |e: fn(&Steadiness) -> f64| {
        let mean = late.iter().map(|m| e(m)).sum::<f64>() / n;
        (mean, late.iter().map(|m| e(m)).fold(0.0, f64::max))
    };
    Some(Spread {
        samples: late.len(),
        u: stats(|m| m.u_l2),
        v: stats(|m| m.v_l2),
    })
}

impl GhiaValidation {
    /// The targets this run misses, each named with its value.
    pub fn missed_targets(&self) -> Vec<String> {
        let mut missed = Vec::new();
        for (name, e) in [("u", self.u_rms), ("v", self.v_rms)] {
            if !within(e, GHIA_TARGET_RMS) {
                missed.push(format!(
                    "rms({name}) = {e:.4} > {GHIA_TARGET_RMS} at Ghia's interior points"
                ));
            }
        }
        missed
    }
}

/// The velocity of `p` at (x, y) given in units of L, relative to U.
fn velocity_at(p: &Particles<2>, k: &SmoothingKernel, x: f64, y: f64) -> [f64; 2] {
    let v = interpolate_velocity(p, k, [x * SIDE, y * SIDE]);
    [v[0] / V_INF, v[1] / V_INF]
}

/// (s, SPH, Ghia) at each of `table`'s points on the centreline `at(s)`.
fn at_points(table: &[(f64, f64)], at: impl Fn(f64) -> f64) -> Vec<LinePoint> {
    table.iter().map(|&(s, g)| (s, at(s), g)).collect()
}

/// rms and largest |SPH - Ghia| over the points with s in [`INTERIOR`].
pub fn interior_norms(points: &[LinePoint]) -> (f64, f64) {
    let inner: Vec<f64> = points
        .iter()
        .filter(|p| p.0 >= INTERIOR.0 && p.0 <= INTERIOR.1)
        .map(|p| p.1 - p.2)
        .collect();
    let n = inner.len().max(1) as f64;
    let rms = (inner.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let max = inner.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    (rms, max)
}

/// The point of `line` where `better(a, b)` picks a over every other value.
fn extreme(line: &[(f64, f64)], better: fn(f64, f64) -> bool) -> (f64, f64) {
    line.iter().copied().fold((f64::NAN, f64::NAN), |best, q| {
        if best.1.is_nan() || better(q.1, best.1) {
            q
        } else {
            best
        }
    })
}

/// Vertex offset of the parabola through (-1, a), (0, b), (1, c), in [-1/2, 1/2].
fn parabola_offset(a: f64, b: f64, c: f64) -> f64 {
    let curv = a - 2.0 * b + c;
    if curv > 0.0 {
        (0.5 * (a - c) / curv).clamp(-0.5, 0.5)
    } else {
        0.0
    }
}

/// The primary vortex of the field `u(x, y)` (units of L and U): the minimum of
/// psi(x, y) = int_0^y u(x, s) ds (trapezoids on a [`PSI_GRID`]^2 grid), refined by a
/// parabola in each direction. Returns (x, y, psi).
pub fn vortex_centre(u: impl Fn(f64, f64) -> f64) -> (f64, f64, f64) {
    let n = PSI_GRID;
    let ds = 1.0 / (n - 1) as f64;
    let mut psi = vec![vec![0.0; n]; n];
    for (i, col) in psi.iter_mut().enumerate() {
        let x = i as f64 * ds;
        let mut prev = u(x, 0.0);
        for j in 1..n {
            let next = u(x, j as f64 * ds);
            col[j] = col[j - 1] + 0.5 * ds * (prev + next);
            prev = next;
        }
    }
    let (mut bi, mut bj) = (1, 1);
    for i in 1..n - 1 {
        for j in 1..n - 1 {
            if psi[i][j] < psi[bi][bj] {
                (bi, bj) = (i, j);
            }
        }
    }
    let dx = parabola_offset(psi[bi - 1][bj], psi[bi][bj], psi[bi + 1][bj]);
    let dy = parabola_offset(psi[bi][bj - 1], psi[bi][bj], psi[bi][bj + 1]);
    ((bi as f64 + dx) * ds, (bj as f64 + dy) * ds, psi[bi][bj])
}

/// `sphm validate shear-cavity --re 100`.
pub fn ghia_cavity(opts: &CavityOptions) -> Result<GhiaValidation> {
    if opts.re != GHIA_RE {
        bail!(
            "--re {} is not allowed: 1 or 100",
            crate::parameters::value_text(opts.re)
        );
    }
    if opts.monitor_every == 0 {
        bail!("--monitor-every 0 is not allowed: a positive number of steps");
    }
    if let Some(s) = opts
        .sets
        .iter()
        .find(|s| s.trim_start().starts_with("flp.eta"))
    {
        bail!("--set {s} is not allowed with --re 100, which sets flp.eta = 1e-5; leave it out");
    }
    refuse_step_count(
        &opts.sets,
        "validate shear-cavity --re 100 runs to t = 10 L/U (--steps sets another count)",
    )?;
    let profile = opts.profile();
    let eta = RHO0 * V_INF * SIDE / GHIA_RE;
    let mut sets = opts.sets.clone();
    sets.insert(0, format!("flp.eta={}", fmt_f64(eta)));
    let mut cfg = resolve("shear-cavity", Some(profile), &sets, None)?;
    let t_end = GHIA_T_END * SIDE / V_INF;
    cfg.tip.max_nts = match opts.steps {
        Some(n) => n,
        None => crate::scene::walls::count_of((t_end / cfg.tip.dt).round()),
    };
    cfg.validate()?;
    let kernel = SmoothingKernel::new(cfg.sph.skf);
    let errors = |p: &Particles<2>| {
        let u = at_points(&GHIA_U, |y| velocity_at(p, &kernel, 0.5, y)[0]);
        let v = at_points(&GHIA_V, |x| velocity_at(p, &kernel, x, 0.5)[1]);
        (interior_norms(&u).0, interior_norms(&v).0)
    };
    let (sim, monitor, wall_seconds) = run_monitored(&cfg, opts.monitor_every, errors)?;
    let p = &sim.parts;
    let u_points = at_points(&GHIA_U, |y| velocity_at(p, &kernel, 0.5, y)[0]);
    let v_points = at_points(&GHIA_V, |x| velocity_at(p, &kernel, x, 0.5)[1]);
    let (u_rms, u_err_max) = interior_norms(&u_points);
    let (v_rms, v_err_max) = interior_norms(&v_points);
    let s: Vec<f64> = (0..LINE_POINTS)
        .map(|k| k as f64 / (LINE_POINTS - 1) as f64)
        .collect();
    let u_line: Vec<(f64, f64)> = s
        .iter()
        .map(|&y| (y, velocity_at(p, &kernel, 0.5, y)[0]))
        .collect();
    let v_line: Vec<(f64, f64)> = s
        .iter()
        .map(|&x| (x, velocity_at(p, &kernel, x, 0.5)[1]))
        .collect();
    let res = GhiaValidation {
        steps: sim.its - cfg.tip.nstart,
        time: sim.time,
        dt: cfg.tip.dt,
        wall_seconds,
        monitor,
        u_points,
        v_points,
        u_rms,
        u_err_max,
        v_rms,
        v_err_max,
        u_min: extreme(&u_line, |a, b| a < b),
        v_max: extreme(&v_line, |a, b| a > b),
        v_min: extreme(&v_line, |a, b| a < b),
        u_line,
        v_line,
        vortex: vortex_centre(|x, y| velocity_at(p, &kernel, x, y)[0]),
    };
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    write_ghia_outputs(&opts.out, profile, &res)?;
    Ok(res)
}

fn write_ghia_outputs(out: &Path, profile: &str, r: &GhiaValidation) -> Result<()> {
    println!(
        "shear cavity at Re = 100 ({profile}, flp.eta = 1e-5), {} steps of dt = {:.4e} s to \
         t = {:.4} s = {:.2} L/U ({:.1} s wall)",
        r.steps,
        r.dt,
        r.time,
        r.time * V_INF / SIDE,
        r.wall_seconds
    );
    println!("steadiness: |dv|/(U dt) [1/s], rms and max; rms errors at Ghia's interior points:");
    let k = r.monitor.len();
    for (n, m) in r.monitor.iter().enumerate() {
        if n < 2 || n + 3 >= k || n % 8 == 7 {
            println!(
                "  t = {:.3} s: rms {:.3e}, max {:.3e}; u {:.4e}, v {:.4e}",
                m.t, m.rms_rate, m.max_rate, m.u_l2, m.v_l2
            );
        }
    }
    let span = SPREAD_SPAN * SIDE / V_INF;
    if let Some(sp) = spread(&r.monitor, r.time, span) {
        println!(
            "  the last {SPREAD_SPAN} L/U ({} samples): u mean {:.4e}, largest {:.4e}; v mean \
             {:.4e}, largest {:.4e}",
            sp.samples, sp.u.0, sp.u.1, sp.v.0, sp.v.1
        );
    }
    println!(
        "against Ghia, Ghia & Shin (1982), Tables I-II, at their points {} <= s <= {} \
         (relative to U):",
        INTERIOR.0, INTERIOR.1
    );
    println!(
        "  u on x = L/2: rms {:.4e}, max {:.4e}",
        r.u_rms, r.u_err_max
    );
    println!(
        "  v on y = L/2: rms {:.4e}, max {:.4e}",
        r.v_rms, r.v_err_max
    );
    let gu = extreme(&GHIA_U, |a, b| a < b);
    let gv = extreme(&GHIA_V, |a, b| a > b);
    let gw = extreme(&GHIA_V, |a, b| a < b);
    println!(
        "  u_min {:.4} at y = {:.3} (Ghia {:.5} at {}); v_max {:.4} at x = {:.3} (Ghia {:.5} \
         at {}); v_min {:.4} at x = {:.3} (Ghia {:.5} at {})",
        r.u_min.1,
        r.u_min.0,
        gu.1,
        gu.0,
        r.v_max.1,
        r.v_max.0,
        gv.1,
        gv.0,
        r.v_min.1,
        r.v_min.0,
        gw.1,
        gw.0
    );
    println!(
        "  primary vortex at ({:.4}, {:.4}) L, psi {:.5} U L (Ghia ({}, {}), {})",
        r.vortex.0, r.vortex.1, r.vortex.2, GHIA_VORTEX.0, GHIA_VORTEX.1, GHIA_VORTEX.2
    );
    let mut csv = String::from("line,s,sph,ghia,interior\n");
    for (name, pts) in [("u(x=L/2,y)", &r.u_points), ("v(x,y=L/2)", &r.v_points)] {
        for &(s, a, g) in pts.iter() {
            let inside = s >= INTERIOR.0 && s <= INTERIOR.1;
            let _ = writeln!(
                csv,
                "{name},{},{},{},{inside}",
                fmt_f64(s),
                fmt_f64(a),
                fmt_f64(g)
            );
        }
    }
    let csv_path = out.join("shear_cavity_re100_ghia.csv");
    crate::app::output::write_atomic(&csv_path, &csv)?;
    let mut lines = String::from("s,u(x=L/2,y),v(x,y=L/2)\n");
    for (a, b) in r.u_line.iter().zip(&r.v_line) {
        let _ = writeln!(lines, "{},{},{}", fmt_f64(a.0), fmt_f64(a.1), fmt_f64(b.1));
    }
    let lines_path = out.join("shear_cavity_re100_centrelines.csv");
    crate::app::output::write_atomic(&lines_path, &lines)?;
    if !plot::ENABLED {
        println!(
            "wrote {} and {}; {}",
            csv_path.display(),
            lines_path.display(),
            plot::DISABLED_NOTE
        );
        return Ok(());
    }
    let png = out.join("shear_cavity_re100_centrelines.png");
    let panel =
        |title: &str, xl: &str, yl: &str, line: &[(f64, f64)], table: &[(f64, f64)]| Panel {
            title: title.into(),
            xlabel: xl.into(),
            ylabel: yl.into(),
            series: vec![
                Series {
                    label: format!("SPH ({profile})"),
                    points: line.to_vec(),
                    mark: Mark::Line,
                    color: PALETTE[2],
                },
                Series {
                    label: "Ghia et al. 1982".into(),
                    points: table.to_vec(),
                    mark: Mark::Points,
                    color: PALETTE[0],
                },
            ],
            loglog: false,
        };
    plot::panels(
        &png,
        &[
            panel(
                "Re = 100: u on the vertical centreline x = L/2",
                "y / L",
                "u / U",
                &r.u_line,
                &GHIA_U,
            ),
            panel(
                "Re = 100: v on the horizontal centreline y = L/2",
                "x / L",
                "v / U",
                &r.v_line,
                &GHIA_V,
            ),
        ],
        2,
    )?;
    println!(
        "wrote {}, {} and {}",
        csv_path.display(),
        lines_path.display(),
        png.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interior_holds_twelve_u_and_thirteen_v_points() {
        let count = |t: &[(f64, f64)]| {
            t.iter()
                .filter(|p| p.0 >= INTERIOR.0 && p.0 <= INTERIOR.1)
                .count()
        };
        assert_eq!((count(&GHIA_U), count(&GHIA_V)), (12, 13));
        let pts: Vec<LinePoint> = GHIA_U.iter().map(|&(s, g)| (s, g + 0.01, g)).collect();
        let (rms, max) = interior_norms(&pts);
        assert!((rms - 0.01).abs() < 1e-15 && (max - 0.01).abs() < 1e-15);
    }

    /// The tables as Ghia et al. print them: the walls' values at both ends, the
    /// positions strictly decreasing from the lid (Table I) and the right wall (Table II),
    /// the extremes where the paper has them.
    #[test]
    fn ghias_tables_hold_their_ends_order_and_extremes() {
        for (t, top) in [(&GHIA_U, 1.0), (&GHIA_V, 0.0)] {
            assert_eq!((t[0], t[16]), ((1.0, top), (0.0, 0.0)));
            assert!(t.windows(2).all(|w| w[0].0 > w[1].0), "{t:?}");
        }
        assert_eq!(extreme(&GHIA_U, |a, b| a < b), (0.4531, -0.21090));
        assert_eq!(extreme(&GHIA_V, |a, b| a > b), (0.2344, 0.17527));
        assert_eq!(extreme(&GHIA_V, |a, b| a < b), (0.8047, -0.24533));
        // The vortex centre lies on the 129-point grid, at two of Table I's positions.
        assert!(GHIA_U.iter().any(|p| p.0 == GHIA_VORTEX.1));
        assert!(GHIA_U.iter().any(|p| p.0 == GHIA_VORTEX.0));
    }

    #[test]
    fn the_spread_gathers_the_samples_of_the_last_span_only() {
        let at = |t: f64, u: f64, v: f64| Steadiness {
            t,
            rms_rate: 0.0,
            max_rate: 0.0,
            u_l2: u,
            v_l2: v,
        };
        let m = [
            at(7.9, 1.0, 1.0),
            at(8.0, 0.01, 0.04),
            at(9.0, 0.03, 0.02),
            at(10.0, 0.02, 0.03),
        ];
        let sp = spread(&m, 10.0, 2.0).unwrap();
        assert_eq!(sp.samples, 3);
        assert!((sp.u.0 - 0.02).abs() < 1e-15 && sp.u.1 == 0.03, "{sp:?}");
        assert!((sp.v.0 - 0.03).abs() < 1e-15 && sp.v.1 == 0.04, "{sp:?}");
        assert_eq!(spread(&m[..1], 10.0, 2.0), None);
    }

    #[test]
    fn the_vortex_of_a_solid_rotation_is_its_centre() {
        // u = -(y - y0) about (x0, y0): psi = -(y - y0)^2 / 2 + const, its minimum in y
        // at y0; a weight in x puts the minimum at x0.
        let (x0, y0) = (0.6172, 0.7344);
        let u = |x: f64, y: f64| -(y - y0) * (1.0 - (x - x0).powi(2));
        let (x, y, _) = vortex_centre(|x, y| -u(x, y));
        assert!((x - x0).abs() < 2e-3 && (y - y0).abs() < 2e-3, "({x}, {y})");
    }
}
