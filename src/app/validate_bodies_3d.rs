//! Ports no original routine: `sphm validate floating-box --dim 3`: the floating cube of
//! SPHM paper Sec. 8 in the 3D tank against Archimedes and the metacentric stability of a
//! cube.
//!
//! No original has the scene. A cube of side L and relative density s is released in
//! the 3D tank (10 x 10 x 10 particles, dx = 0.1 m = L/5) tilted 5 degrees about a
//! horizontal diagonal ([`crate::app::walled_profiles`]) and runs to `--t-end` (default
//! the scene's 4 s); over the last [`AVERAGE_WINDOW`] seconds the run is averaged, as the
//! 2D validation ([`crate::app::validate_bodies`]) does:
//!
//! - the tilt: the angle between the vertical and the nearest of the body's axes,
//!   arccos max_i |R_zi| (degrees, 0 to 54.7); target for s = 0.85: upright, <= 3
//!   degrees (a cube's metacentric height about a face's axis, L (1/(12 s) - (1 - s)/2),
//!   is that of the square prism: upright-stable only for s < (3 - sqrt 3)/6 or s >
//!   (3 + sqrt 3)/6); s = 0.5 has no target here (reported);
//! - the draft: the depth of the body's lowest corner (from X and R) below the free
//!   surface (the top fluid particles of the columns more than L from the body, plus
//!   dx/2), against the draft of Archimedes at the body's orientation of the same step
//!   (the submerged volume s L^3, [`submerged_volume`], by bisection); target within 2 %
//!   of L;
//! - the gap: over the body's outermost particles below the surface, the mean distance
//!   to the nearest fluid particle less their depth inside the body's surface, in dx.
//!
//! Output: the table, and `floating_box_3d.csv` in `--out`.

use crate::app::run::resolve;
use crate::app::validate::integrate;
use crate::app::validate_bodies::{BoxOptions, BoxResult, AVERAGE_WINDOW};
use crate::paper::rigid_body::{BodySpec, Shape};
use crate::paper::rigid_body_3d::{body_state_3d, mat_vec, transpose, Mat3};
use anyhow::Result;
use std::time::Instant;

/// The relative densities of the 3D validation, with the tilt each should end at
/// (degrees; None: reported only).
pub const CASES_3D: &[(f64, Option<f64>)] = &[(0.85, Some(0.0)), (0.5, None)];
/// Columns per side of the submerged volume's quadrature (each column's wet length is
/// exact).
const COLUMNS: usize = 64;
/// Bisection halvings of the draft of Archimedes.
const BISECTIONS: usize = 50;

/// The half sides of a box along its own x, y, z axes.
fn half_sides(spec: &BodySpec) -> [f64; 3] {
    [0.5 * spec.width, 0.5 * spec.depth, 0.5 * spec.height]
}

/// Height of the body's lowest point relative to its centre at the rotation `r`.
fn lowest_offset(spec: &BodySpec, r: &Mat3) -> f64 {
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let h = half_sides(spec);
            -(0..3).map(|d| (r[2][d] * h[d]).abs()).sum::<f64>()
        }
        Shape::Sphere | Shape::Circle => -spec.radius,
    }
}

/// The volume of the box at the rotation `r` below a level `d` above its lowest corner:
/// COLUMNS x COLUMNS columns along the body's z axis, each's wet length exact (the
/// height is linear along it).
pub fn submerged_volume(spec: &BodySpec, r: &Mat3, d: f64) -> f64 {
    let h = half_sides(spec);
    let level = lowest_offset(spec, r) + d;
    let (du, dv) = (2.0 * h[0] / COLUMNS as f64, 2.0 * h[1] / COLUMNS as f64);
    let slope = r[2][2];
    let mut volume = 0.0;
    for i in 0..COLUMNS {
        let u = -h[0] + (i as f64 + 0.5) * du;
        for j in 0..COLUMNS {
            let v = -h[1] + (j as f64 + 0.5) * dv;
            let z0 = r[2][0] * u + r[2][1] * v;
            // z(t) = z0 + slope t < level for t in [-h_z, h_z].
            let wet = if slope.abs() < f64::EPSILON {
                if z0 < level {
                    2.0 * h[2]
                } else {
                    0.0
                }
            } else {
                let t = (level - z0) / slope;
                let (lo, hi) = if slope > 0.0 {
                    (-h[2], t.min(h[2]))
                } else {
                    (t.max(-h[2]), h[2])
                };
                (hi - lo).max(0.0)
            };
            volume += wet * du * dv;
        }
    }
    volume
}

/// The draft of Archimedes of the body at the rotation `r`: the depth of its lowest
/// point where M / rho0 of it lies below the water.
pub fn archimedes_draft_3d(spec: &BodySpec, r: &Mat3) -> f64 {
    if spec.shape != Shape::Box {
        return crate::scene::walls::archimedes_draft(spec);
    }
    let target = spec.total_mass() / crate::examples::shear_cavity::RHO0;
    let h = half_sides(spec);
    let (mut lo, mut hi) = (0.0, 2.0 * (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt());
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if submerged_volume(spec, r, mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The tilt (degrees): the angle between the vertical and the nearest body axis.
pub fn tilt_3d(r: &Mat3) -> f64 {
    let c = r[2][0].abs().max(r[2][1].abs()).max(r[2][2].abs());
    c.min(1.0).acos().to_degrees()
}

/// How deep the body-frame point `local` lies inside the body's surface.
fn depth_inside_3d(spec: &BodySpec, local: [f64; 3]) -> f64 {
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let h = half_sides(spec);
            (0..3)
                .map(|d| h[d] - local[d].abs())
                .fold(f64::INFINITY, f64::min)
        }
        Shape::Sphere | Shape::Circle => {
            spec.radius - (local[0] * local[0] + local[1] * local[1] + local[2] * local[2]).sqrt()
        }
    }
}

fn run_one_3d(s: f64, expected: Option<f64>, opts: &BoxOptions) -> Result<BoxResult> {
    let mut sets = vec![format!(
        "body.density={}",
        s * crate::examples::shear_cavity::RHO0
    )];
    sets.extend(opts.sets.iter().cloned());
    let cfg = resolve("floating-box-3d", Some(&opts.profile), &sets, None)?;
    let spec = cfg.ext.bodies[0].clone();
    let side = if spec.shape == Shape::Box {
        spec.width
    } else {
        2.0 * spec.radius
    };
    let (dx, layers) = crate::scene::walls::body_fill(&cfg.setup());
    let points = crate::beyond::dummy_body_3d::all_points(std::slice::from_ref(&spec), dx, layers);
    let t_end = opts.t_end.unwrap_or(cfg.tip.max_nts as f64 * cfg.tip.dt);
    crate::app::memory::check_until(&cfg, t_end, "--t-end")?;
    let start = Instant::now();
    let (mut n, mut tilt_sum, mut draft_sum, mut arch_sum, mut last_time) =
        (0usize, 0.0, 0.0, 0.0, 0.0);
    let mut gap_sum = 0.0;
    let mut history = crate::app::validate_bodies::History::default();
    let mut measure = |p: &crate::particles::Particles<3>, t: f64| {
        let window = t >= t_end - AVERAGE_WINDOW;
        if !window && !history.due(t) {
            return;
        }
        let st = body_state_3d(p, &spec, 0, &points[0]);
        let low = st.x[2] + lowest_offset(&spec, &st.r);
        let surface = crate::app::validate_bodies::free_surface(p, &st.x[..2], side, dx);
        let (tilt, archimedes) = (tilt_3d(&st.r), archimedes_draft_3d(&spec, &st.r));
        if history.due(t) {
            history.push(t, tilt, (surface - low - archimedes) / side);
        }
        if !window {
            return;
        }
        tilt_sum += tilt;
        draft_sum += surface - low;
        arch_sum += archimedes;
        let rt = transpose(&st.r);
        gap_sum += crate::app::validate_bodies::mean_gap(p, surface, dx, |x| {
            let r = [x[0] - st.x[0], x[1] - st.x[1], x[2] - st.x[2]];
            depth_inside_3d(&spec, mat_vec(&rt, r))
        });
        n += 1;
        last_time = t;
    };
    let outcome = integrate::<3>(&cfg, None, Some(t_end), |sim| {
        measure(&sim.parts, sim.time);
        Ok(())
    });
    let failure = outcome.err().map(|e| format!("{e:#}"));
    let n = n.max(1) as f64;
    Ok(BoxResult {
        relative_density: s,
        expected_tilt: expected,
        failure,
        time: last_time,
        tilt: tilt_sum / n,
        draft: draft_sum / n,
        draft_archimedes: arch_sum / n,
        gap: gap_sum / n,
        side,
        wall_seconds: start.elapsed().as_secs_f64(),
        history,
    })
}

/// `sphm validate floating-box --dim 3`: a run per relative density, the table and its
/// CSV.
pub fn floating_box_3d(opts: &BoxOptions) -> Result<Vec<BoxResult>> {
    let cases: Vec<(f64, Option<f64>)> = if opts.relative_density.is_empty() {
        CASES_3D.to_vec()
    } else {
        opts.relative_density
            .iter()
            .map(|&s| (s, CASES_3D.iter().find(|c| c.0 == s).and_then(|c| c.1)))
            .collect()
    };
    crate::app::validate_bodies::box_table(3, cases, opts, "floating_box_3d.csv", run_one_3d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::rigid_body_3d::{rotation, IDENTITY};

    fn cube(s: f64) -> BodySpec {
        BodySpec {
            width: 0.5,
            height: 0.5,
            depth: 0.5,
            density: 1000.0 * s,
            position: vec![0.5, 0.5, 0.8],
            ..BodySpec::new(Shape::Box)
        }
    }

    #[test]
    fn archimedes_of_a_cube_upright_and_on_an_edge() {
        // Upright: the draft is s L.
        assert!((archimedes_draft_3d(&cube(0.85), &IDENTITY) - 0.425).abs() < 1e-12);
        // On an edge (45 degrees about x), s = 1/2: the waterline through the centre,
        // L / sqrt 2 below it.
        let r = rotation([std::f64::consts::FRAC_PI_4, 0.0, 0.0]);
        let d = archimedes_draft_3d(&cube(0.5), &r);
        assert!(
            (d - 0.5 * std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9,
            "{d}"
        );
        assert!((tilt_3d(&r) - 45.0).abs() < 1e-9);
        assert!((submerged_volume(&cube(0.5), &r, 2.0) - 0.125).abs() < 1e-12);
    }
}
