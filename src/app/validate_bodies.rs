//! Ports no original routine: `sphm validate floating-box`: the floating box of SPHM paper
//! Sec. 8 against Archimedes and the metacentric stability of a square prism.
//!
//! No original has the scene. A square box of side L and relative density s is
//! released in the 2D tank with a 5 degree tilt ([`crate::app::walled_profiles`]) and
//! runs to `--t-end`; over the last [`AVERAGE_WINDOW`] seconds the run is averaged:
//!
//! - the tilt a: the body's angle folded into [-45, 45) degrees (a square looks the same
//!   every 90 degrees); targets: s = 0.85 returns upright, |a| <= 3; s = 0.5 turns until
//!   a diagonal is vertical, |a| = 45 +- 3 (a square prism floats upright only for
//!   s < (3 - sqrt 3)/6 or s > (3 + sqrt 3)/6);
//! - the draft: the depth of the body's lowest corner (from its centre and angle) below
//!   the free surface
//!   (the top fluid particles more than L away from the box, plus dx/2), against the draft
//!   of Archimedes at the measured tilt (the square's area below the waterline equal to
//!   s L^2, by bisection); target |draft - Archimedes| <= 2 % of L;
//! - the gap: over the body's outermost particles below the free surface, the mean
//!   distance to the nearest fluid particle less their depth inside the body's surface
//!   (0 for boundary particles, dx/2 for the outer dummy layer), in fluid spacings (a
//!   fluid lattice touching a wall has 1/2):
//!   where the normal force holds the fluid off the body, the water it displaces grows
//!   by that layer.
//!
//! Output: the table, and `floating_box.csv` in `--out`.

use crate::app::output::{fmt_f64, write_atomic};
use crate::app::run::resolve;
use crate::app::validate::integrate;
use crate::paper::rigid_body::{body_rows, body_state, rotate};
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Seconds at the end of a run over which the tilt and the draft are averaged.
pub const AVERAGE_WINDOW: f64 = 1.0;
/// The relative densities of the validation, with the tilt each should end at
/// (degrees, folded into [0, 45]).
pub const CASES: &[(f64, f64)] = &[(0.85, 0.0), (0.5, 45.0)];
/// Tolerance of the final tilt (degrees).
pub const TILT_TOLERANCE: f64 = 3.0;
/// Tolerance of the draft, relative to the side.
pub const DRAFT_TOLERANCE: f64 = 0.02;
/// Bisection halvings of the draft of Archimedes.
const BISECTIONS: usize = 60;
/// Simulated seconds between two points of a run's history (the CSV and the figure).
pub const HISTORY_INTERVAL: f64 = 0.05;

/// A run's tilt and draft against time, sampled every [`HISTORY_INTERVAL`] s: rows of
/// [t (s), tilt (degrees, as the table's), (draft - Archimedes at that tilt) / L].
#[derive(Clone, Debug, Default)]
pub struct History {
    next: f64,
    pub points: Vec<[f64; 3]>,
}

impl History {
    /// Whether a point is due at time `t`.
    pub fn due(&self, t: f64) -> bool {
        t >= self.next
    }

    /// Record the point of time `t`; the next is due at the next multiple of the interval.
    pub fn push(&mut self, t: f64, tilt: f64, draft_error: f64) {
        self.points.push([t, tilt, draft_error]);
        self.next = ((t / HISTORY_INTERVAL).floor() + 1.0) * HISTORY_INTERVAL;
    }
}

/// Options of `sphm validate floating-box`.
#[derive(Clone, Debug, clap::Args)]
pub struct BoxOptions {
    /// Simulated time of each run (s); default the scene's own.
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Relative density (repeatable; default 0.85 and 0.5).
    #[arg(long = "relative-density")]
    pub relative_density: Vec<f64>,
    /// Profile the runs start from.
    #[arg(long, default_value = "corrected")]
    pub profile: String,
    /// Override any key of every run (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "results/validate")]
    pub out: PathBuf,
}

/// What one run measured.
#[derive(Clone, Debug)]
pub struct BoxResult {
    pub relative_density: f64,
    /// The tilt the metacentric theory expects (degrees, 0 or 45).
    pub expected_tilt: Option<f64>,
    /// None when the run completed; the stability check's message otherwise.
    pub failure: Option<String>,
    pub time: f64,
    /// Mean folded tilt |a| (degrees) over the window.
    pub tilt: f64,
    /// Mean draft (m) and the draft of Archimedes at the mean tilt.
    pub draft: f64,
    pub draft_archimedes: f64,
    /// Mean gap between the submerged boundary and the fluid, in fluid spacings.
    pub gap: f64,
    pub side: f64,
    pub wall_seconds: f64,
    /// The tilt and draft against time.
    pub history: History,
}

impl BoxResult {
    /// |draft - Archimedes| / L.
    pub fn draft_error(&self) -> f64 {
        (self.draft - self.draft_archimedes).abs() / self.side
    }

    /// Whether the tilt meets its target (None: no target for this density).
    pub fn tilt_ok(&self) -> Option<bool> {
        self.expected_tilt
            .map(|t| (self.tilt - t).abs() <= TILT_TOLERANCE)
    }

    /// Whether the draft meets its target.
    pub fn draft_ok(&self) -> bool {
        self.draft_error() <= DRAFT_TOLERANCE
    }

    /// Whether the run completed and meets every target it has.
    pub fn passes(&self) -> bool {
        self.failure.is_none() && self.tilt_ok() != Some(false) && self.draft_ok()
    }
}

/// The tilt of a square folded into [-45, 45) degrees.
pub fn fold_tilt(degrees: f64) -> f64 {
    (degrees + 45.0).rem_euclid(90.0) - 45.0
}

/// Area of the square of side `l` tilted by `tilt` (radians) below a waterline `d`
/// above its lowest vertex (the polygon clipped by the line, shoelace formula).
pub fn submerged_area(l: f64, tilt: f64, d: f64) -> f64 {
    let corners: Vec<[f64; 2]> = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
        .iter()
        .map(|c| rotate([c[0] * l, c[1] * l], tilt))
        .collect();
    let low = corners.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min);
    let level = low + d;
    let mut poly: Vec<[f64; 2]> = Vec::new();
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        if a[1] <= level {
            poly.push(a);
        }
        if (a[1] - level) * (b[1] - level) < 0.0 {
            let t = (level - a[1]) / (b[1] - a[1]);
            poly.push([a[0] + t * (b[0] - a[0]), level]);
        }
    }
    let mut area = 0.0;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        area += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * area.abs()
}

/// The draft of Archimedes of a square of side `l`, relative density `s`, tilted by
/// `tilt` (radians): the depth of its lowest vertex where s l^2 lies below the water.
pub fn archimedes_draft(l: f64, s: f64, tilt: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, l * std::f64::consts::SQRT_2);
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if submerged_area(l, tilt, mid) < s * l * l {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The free surface of the state: the mean, over the columns of the fluid's lattice
/// (cells dx wide along the D - 1 horizontal axes) lying wholly more than `away` from
/// the vertical line through `centre` (its horizontal coordinates), of each column's
/// highest fluid particle, plus dx/2. Whole columns only: a column that the distance
/// `away` cuts holds the particles of its far part alone, and their top may lie deep
/// (beside or below the body) when the body has drifted by a fraction of dx.
pub fn free_surface<const D: usize>(
    p: &crate::particles::Particles<D>,
    centre: &[f64],
    away: f64,
    dx: f64,
) -> f64 {
    let mut tops: std::collections::BTreeMap<[i64; 2], f64> = Default::default();
    for i in 0..p.nrp {
        let (mut col, mut dist2) = ([0i64; 2], 0.0);
        for d in 0..D - 1 {
            let c = (p.x[i][d] / dx).floor();
            col[d] = c as i64;
            // The column's nearest point to the line along axis d.
            let off = (c * dx - centre[d])
                .max(centre[d] - (c + 1.0) * dx)
                .max(0.0);
            dist2 += off * off;
        }
        if dist2.sqrt() > away {
            let top = tops.entry(col).or_insert(f64::NEG_INFINITY);
            *top = top.max(p.x[i][D - 1]);
        }
    }
    let n = tops.len().max(1) as f64;
    tops.values().sum::<f64>() / n + 0.5 * dx
}

/// The height of the body's lowest point (a rectangle's lowest corner, a circle's
/// bottom) in the state `st`.
pub fn lowest_point(
    spec: &crate::paper::rigid_body::BodySpec,
    st: &crate::paper::rigid_body::BodyState,
) -> f64 {
    match spec.shape {
        crate::paper::rigid_body::Shape::Rectangle | crate::paper::rigid_body::Shape::Box => {
            let (a, b) = (0.5 * spec.width, 0.5 * spec.height);
            [[-a, -b], [a, -b], [a, b], [-a, b]]
                .iter()
                .map(|&c| st.x[1] + rotate(c, st.angle)[1])
                .fold(f64::INFINITY, f64::min)
        }
        crate::paper::rigid_body::Shape::Circle | crate::paper::rigid_body::Shape::Sphere => {
            st.x[1] - spec.radius
        }
    }
}

/// How deep the body-frame point `local` lies inside the body's surface.
fn depth_inside(spec: &crate::paper::rigid_body::BodySpec, local: [f64; 2]) -> f64 {
    match spec.shape {
        crate::paper::rigid_body::Shape::Rectangle | crate::paper::rigid_body::Shape::Box => {
            (0.5 * spec.width - local[0].abs()).min(0.5 * spec.height - local[1].abs())
        }
        crate::paper::rigid_body::Shape::Circle | crate::paper::rigid_body::Shape::Sphere => {
            spec.radius - local[0].hypot(local[1])
        }
    }
}

/// The gap between the first body's wall and the water, in fluid spacings `dx`: over
/// the body's outermost particles below the free surface `surface` (within a spacing of
/// the body's surface, `depth` giving their depth inside it), the distance to the nearest
/// fluid particle less their own depth, averaged (2D and 3D).
pub fn mean_gap<const D: usize>(
    p: &crate::particles::Particles<D>,
    surface: f64,
    dx: f64,
    depth: impl Fn(&[f64; D]) -> f64,
) -> f64 {
    let distance =
        |a: &[f64; D], b: &[f64; D]| (0..D).map(|d| (a[d] - b[d]).powi(2)).sum::<f64>().sqrt();
    let (mut gaps, mut count) = (0.0, 0usize);
    for k in body_rows(p, 0).filter(|&k| p.x[k][D - 1] < surface) {
        let inside = depth(&p.x[k]);
        if inside > dx {
            continue;
        }
        let nearest = (0..p.nrp)
            .map(|i| distance(&p.x[i], &p.x[k]))
            .fold(f64::INFINITY, f64::min);
        gaps += nearest - inside;
        count += 1;
    }
    gaps / count.max(1) as f64 / dx
}

fn run_one(s: f64, expected: Option<f64>, opts: &BoxOptions) -> Result<BoxResult> {
    let mut sets = vec![format!(
        "body.density={}",
        s * crate::examples::shear_cavity::RHO0
    )];
    sets.extend(opts.sets.iter().cloned());
    let cfg = resolve("floating-box", Some(&opts.profile), &sets, None)?;
    let spec = cfg.ext.bodies[0].clone();
    let side = spec.width;
    let dx = crate::scene::walls::tank_lattice(&cfg.ext.geom, 2).1;
    let t_end = opts.t_end.unwrap_or(cfg.tip.max_nts as f64 * cfg.tip.dt);
    crate::app::memory::check_until(&cfg, t_end, "--t-end")?;
    let start = Instant::now();
    let (mut n, mut tilt_sum, mut draft_sum, mut last_time) = (0usize, 0.0, 0.0, 0.0);
    let mut gap_sum = 0.0;
    let mut history = History::default();
    let mut measure = |p: &crate::particles::Particles<2>, t: f64| {
        let window = t >= t_end - AVERAGE_WINDOW;
        if !window && !history.due(t) {
            return;
        }
        let st = body_state(p, &spec, 0);
        let low = lowest_point(&spec, &st);
        let surface = free_surface(p, &st.x[..1], side, dx);
        let tilt = fold_tilt(st.angle.to_degrees()).abs();
        if history.due(t) {
            let archimedes = archimedes_draft(side, s, tilt.to_radians());
            history.push(t, tilt, (surface - low - archimedes) / side);
        }
        if !window {
            return;
        }
        tilt_sum += tilt;
        draft_sum += surface - low;
        gap_sum += mean_gap(p, surface, dx, |x| {
            depth_inside(&spec, rotate([x[0] - st.x[0], x[1] - st.x[1]], -st.angle))
        });
        n += 1;
        last_time = t;
    };
    let outcome = integrate::<2>(&cfg, None, Some(t_end), |sim| {
        measure(&sim.parts, sim.time);
        Ok(())
    });
    let failure = outcome.err().map(|e| format!("{e:#}"));
    let n = n.max(1) as f64;
    let tilt = tilt_sum / n;
    Ok(BoxResult {
        relative_density: s,
        expected_tilt: expected,
        failure,
        time: last_time,
        tilt,
        draft: draft_sum / n,
        draft_archimedes: archimedes_draft(side, s, tilt.to_radians()),
        gap: gap_sum / n,
        side,
        wall_seconds: start.elapsed().as_secs_f64(),
        history,
    })
}

/// `sphm validate floating-box`: a run per relative density, the table and its CSV.
pub fn floating_box(opts: &BoxOptions) -> Result<Vec<BoxResult>> {
    let cases: Vec<(f64, Option<f64>)> = if opts.relative_density.is_empty() {
        CASES.iter().map(|&(s, t)| (s, Some(t))).collect()
    } else {
        opts.relative_density
            .iter()
            .map(|&s| {
                let t = CASES.iter().find(|c| c.0 == s).map(|c| c.1);
                (s, t)
            })
            .collect()
    };
    box_table(2, cases, opts, "floating_box.csv", run_one)
}

/// Run each (relative density, expected tilt) of `cases` with `run_one`, print the table
/// of the `dim`-dimensional box and write it to `file` in `opts.out` after each run.
pub fn box_table(
    dim: usize,
    cases: Vec<(f64, Option<f64>)>,
    opts: &BoxOptions,
    file: &str,
    run_one: impl Fn(f64, Option<f64>, &BoxOptions) -> Result<BoxResult>,
) -> Result<Vec<BoxResult>> {
    for &(s, _) in &cases {
        if !(s > 0.0 && s < 1.0) {
            anyhow::bail!("--relative-density {s} is not allowed: 0 < s < 1 (a floating body)");
        }
    }
    if let Some(t) = opts.t_end {
        if !(t > 0.0 && t.is_finite()) {
            anyhow::bail!("--t-end {t} is not allowed: a finite time > 0 (s)");
        }
    }
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    println!(
        "floating box ({dim}D, profile {}), averaged over the last {AVERAGE_WINDOW} s:",
        opts.profile
    );
    println!(
        "{:>5} {:>7} {:>8} {:>8} {:>9} {:>9} {:>8} {:>7} {:>7}  result",
        "s", "t", "tilt", "target", "draft", "Archim.", "err/L", "gap/dx", "wall s"
    );
    let mut csv = String::from(
        "relative_density,t,tilt_deg,expected_tilt_deg,draft,draft_archimedes,draft_error_over_side,gap_over_dx,wall_s,tilt_ok,draft_ok,failure\n",
    );
    let path = opts.out.join(file);
    let mut results = Vec::new();
    for (s, expected) in cases {
        let r = run_one(s, expected, opts)?;
        let draft_ok = r.draft_ok();
        let verdict = match (&r.failure, r.tilt_ok(), draft_ok) {
            (Some(f), _, _) => format!("FAILS: {f}"),
            (None, Some(false), _) => "fails the tilt".to_string(),
            (None, _, false) => "fails the draft".to_string(),
            (None, _, true) => "passes".to_string(),
        };
        let target = r
            .expected_tilt
            .map(|t| format!("{t}+-{TILT_TOLERANCE}"))
            .unwrap_or_else(|| "-".into());
        println!(
            "{:>5} {:>7.3} {:>8.2} {:>8} {:>9.4} {:>9.4} {:>8.4} {:>7.2} {:>7.1}  {verdict}",
            r.relative_density,
            r.time,
            r.tilt,
            target,
            r.draft,
            r.draft_archimedes,
            r.draft_error(),
            r.gap,
            r.wall_seconds
        );
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},\"{}\"",
            r.relative_density,
            fmt_f64(r.time),
            fmt_f64(r.tilt),
            r.expected_tilt.map(fmt_f64).unwrap_or_default(),
            fmt_f64(r.draft),
            fmt_f64(r.draft_archimedes),
            fmt_f64(r.draft_error()),
            fmt_f64(r.gap),
            fmt_f64(r.wall_seconds),
            r.tilt_ok().map(|b| b.to_string()).unwrap_or_default(),
            draft_ok,
            r.failure.clone().unwrap_or_default().replace('"', "'")
        );
        write_atomic(&path, &csv)?;
        results.push(r);
    }
    println!("wrote {}", path.display());
    let stem = file.trim_end_matches(".csv");
    let mut rows = String::from("relative_density,t,tilt_deg,draft_error_over_side\n");
    for r in &results {
        for [t, tilt, err] in &r.history.points {
            let _ = writeln!(
                rows,
                "{},{},{},{}",
                r.relative_density,
                fmt_f64(*t),
                fmt_f64(*tilt),
                fmt_f64(*err)
            );
        }
    }
    let history_path = opts.out.join(format!("{stem}_history.csv"));
    write_atomic(&history_path, &rows)?;
    println!("wrote {}", history_path.display());
    if !crate::app::plot::ENABLED {
        println!("{}", crate::app::plot::DISABLED_NOTE);
        return Ok(results);
    }
    let figure = opts.out.join(format!("{stem}.png"));
    crate::app::plot::panels(&figure, &history_panels(dim, &results), 2)?;
    println!("wrote {}", figure.display());
    Ok(results)
}

/// The figure of `sphm validate floating-box`: the tilt and the draft error of each run
/// against time, with the targets' bands.
fn history_panels(dim: usize, results: &[BoxResult]) -> Vec<crate::app::plot::Panel> {
    use crate::app::plot::{Mark, Panel, Series, PALETTE};
    let t_max = results
        .iter()
        .filter_map(|r| r.history.points.last().map(|p| p[0]))
        .fold(0.0, f64::max);
    let level = |label: String, y: f64, k: usize| Series {
        label,
        points: vec![(0.0, y), (t_max, y)],
        mark: Mark::Line,
        color: PALETTE[k % PALETTE.len()],
    };
    let curve = |r: &BoxResult, k: usize, column: usize, scale: f64| Series {
        label: format!("s = {}", r.relative_density),
        points: r
            .history
            .points
            .iter()
            .map(|p| (p[0], scale * p[column]))
            .collect(),
        mark: Mark::Line,
        color: PALETTE[(1 + k) % PALETTE.len()],
    };
    let mut tilt: Vec<Series> = Vec::new();
    let mut draft: Vec<Series> = Vec::new();
    for (k, r) in results.iter().enumerate() {
        tilt.push(curve(r, k, 1, 1.0));
        draft.push(curve(r, k, 2, 100.0));
    }
    for (k, t) in results.iter().filter_map(|r| r.expected_tilt).enumerate() {
        let lo = (t - TILT_TOLERANCE).max(0.0);
        tilt.push(level(
            format!("target {t} - {TILT_TOLERANCE}"),
            lo,
            4 + 2 * k,
        ));
        tilt.push(level(
            format!("target {t} + {TILT_TOLERANCE}"),
            t + TILT_TOLERANCE,
            4 + 2 * k,
        ));
    }
    let band = 100.0 * DRAFT_TOLERANCE;
    draft.push(level(format!("target +{band} %"), band, 0));
    draft.push(level(format!("target -{band} %"), -band, 0));
    let shape = if dim == 3 { "cube" } else { "box" };
    vec![
        Panel {
            title: format!("floating {shape} ({dim}D): tilt"),
            xlabel: "t (s)".into(),
            ylabel: "tilt (degrees)".into(),
            series: tilt,
            loglog: false,
        },
        Panel {
            title: format!("floating {shape} ({dim}D): draft - Archimedes"),
            xlabel: "t (s)".into(),
            ylabel: "(draft - Archimedes) / side (%)".into(),
            series: draft,
            loglog: false,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn archimedes_of_a_square_upright_and_on_its_diagonal() {
        // Upright: the draft is s L.
        assert!((archimedes_draft(0.5, 0.85, 0.0) - 0.425).abs() < 1e-12);
        // On a diagonal, s = 1/2: the waterline through the centre, L / sqrt 2 deep.
        let d = archimedes_draft(0.5, 0.5, std::f64::consts::FRAC_PI_4);
        assert!((d - 0.5 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!((submerged_area(1.0, 0.3, 2.0) - 1.0).abs() < 1e-12);
        assert_eq!(fold_tilt(50.0), -40.0);
        assert_eq!(fold_tilt(-5.0), -5.0);
        assert_eq!(fold_tilt(95.0), 5.0);
    }

    /// A tank's lattice (rows at (j + 1/2) dx, top row at 0.975) less the box of side
    /// 0.5 centred at `centre` (depth 0.25 to 0.75 at the middle): fluid particles only.
    fn lattice_around(centre: [f64; 2], dx: f64) -> crate::particles::Particles<2> {
        let mut x = Vec::new();
        for i in 0..40 {
            for j in 0..20 {
                let q = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                let inside = (q[0] - centre[0]).abs() < 0.25 + 0.5 * dx
                    && (q[1] - centre[1]).abs() < 0.25 + 0.5 * dx;
                if !inside {
                    x.push(q);
                }
            }
        }
        let mut p = crate::particles::Particles::<2>::zeros(x.len(), 0);
        p.x.copy_from_slice(&x);
        p
    }

    #[test]
    fn the_free_surface_counts_whole_columns_when_the_body_drifts() {
        let dx = 0.05;
        for xb in [1.0, 1.0032, 1.024] {
            let mut p = lattice_around([xb, 0.5], dx);
            // The particles beside the box's left side in the column [0.5, 0.55), drifted
            // to its left edge: more than 0.5 m from a body at 1.0032, its column's top row
            // not.
            for x in
                p.x.iter_mut()
                    .filter(|x| (x[0] - 0.525).abs() < 1e-9 && x[1] < 0.75)
            {
                x[0] = 0.502;
            }
            // The top row at 0.975 plus dx/2: a column that the 0.5 m cuts (its particles
            // beside the box alone, top 0.725) would lower it by 0.25 / 21 columns.
            let s = free_surface(&p, &[xb], 0.5, dx);
            assert!((s - 1.0).abs() < 1e-12, "body at {xb}: surface {s}");
        }
    }
}
