//! 3D floating bodies in the scene: their particles placed in the tank, the fluid they
//! displace, and the checks of `[[body]]` in a 3D tank (SPHM paper Sec. 8; the motion is
//! [`crate::rigid_body_3d`], the wall [`crate::dummy_body_3d`]).
//!
//! Neither original has it. A 3D body is a box or a sphere of dummy particles (`model =
//! 2`) or of boundary particles on its surface (`model = 1`,
//! [`crate::boundary_body_3d`]), placed at `position`
//! (default: the tank's middle at the draft of Archimedes, [`crate::walls::placed_bodies`])
//! and turned by `angle` degrees about `axis` (default y).
//!
//! Input: the bodies, the scene's spacing. Output: the particles appended to the state
//! ([`add_bodies_3d`]), whether a point lies in a body ([`covers`]), why a configuration
//! cannot run ([`check_bodies_3d`]).

use crate::parameters::{value_text, Parameters};
use crate::particles::Particles;
use crate::rigid_body::{body_type, BodyModel, BodySpec, Shape};
use crate::rigid_body_3d::{initial_rotation, mat_vec, transpose};

/// The fewest fluid spacings across a 3D body (two cells of the fill, as in 2D).
pub const MIN_CELLS_ACROSS: f64 = 1.5;

/// The centre of a placed body.
fn centre(b: &BodySpec) -> [f64; 3] {
    std::array::from_fn(|d| b.position.get(d).copied().unwrap_or(0.0))
}

/// Whether the body-frame point `local` lies in the body grown by `margin`.
pub fn contains_local_3d(b: &BodySpec, local: [f64; 3], margin: f64) -> bool {
    match b.shape {
        Shape::Box | Shape::Rectangle => {
            let half = [0.5 * b.width, 0.5 * b.depth, 0.5 * b.height];
            (0..3).all(|d| local[d].abs() < half[d] + margin)
        }
        Shape::Sphere | Shape::Circle => {
            (local[0] * local[0] + local[1] * local[1] + local[2] * local[2]).sqrt()
                < b.radius + margin
        }
    }
}

/// Whether the world point `x` lies in the placed body `b` (at its initial orientation)
/// grown by `margin`.
pub fn covers(b: &BodySpec, x: [f64; 3], margin: f64) -> bool {
    let c = centre(b);
    let r = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    let local = mat_vec(&transpose(&initial_rotation(b)), r);
    contains_local_3d(b, local, margin)
}

/// The particles of every 3D body appended to `geom` as virtual particles, at rest with
/// density `rho`, smoothing length `h`: a dummy body's fill, each of mass rho times its
/// cell's volume ([`crate::dummy_body_3d::body_points`]; `dx` the fluid's spacing,
/// `layers` the fill's depth), its `unit_normal` the nearest face's; a normal-force
/// body's boundary particles, M / N each, with their outward normals
/// ([`crate::boundary_body_3d`]). Called for D = 3 only.
pub fn add_bodies_3d<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    dx: f64,
    layers: usize,
    rho: f64,
    e: f64,
    h: f64,
) {
    use crate::boundary_body_3d::{surface_normal, surface_points};
    for (k, spec) in bodies.iter().enumerate() {
        let rot = initial_rotation(spec);
        let c = centre(spec);
        let pts: Vec<([f64; 3], f64, [f64; 3])> = match spec.model {
            BodyModel::Dummy => crate::dummy_body_3d::body_points(spec, dx, layers)
                .into_iter()
                .map(|(r0, volume)| {
                    let n = crate::dummy_body_3d::inner_normal_3d(spec, r0);
                    (r0, rho * volume, n)
                })
                .collect(),
            BodyModel::NormalForce => {
                let dp = spec.boundary_spacing(dx);
                let pts = surface_points(spec, dp);
                let m_k = spec.total_mass() / pts.len() as f64;
                pts.into_iter()
                    .map(|r0| (r0, m_k, surface_normal(spec, r0)))
                    .collect()
            }
        };
        for (r0, m, n0) in pts {
            let r = mat_vec(&rot, r0);
            let n = mat_vec(&rot, n0);
            geom.x.push(std::array::from_fn(|d| c[d] + r[d]));
            geom.v.push([0.0; D]);
            geom.mass.push(m);
            geom.rho.push(rho);
            geom.p.push(0.0);
            geom.c.push(0.0);
            geom.e.push(e);
            geom.hsml.push(h);
            geom.part_type.push(body_type(k));
            geom.unit_normal.push(std::array::from_fn(|d| n[d]));
            geom.nvp += 1;
        }
    }
}

/// The points of a placed body that come nearest the tank's walls: a box's eight
/// corners, a sphere's six extreme points along the axes.
fn extreme_points(b: &BodySpec) -> Vec<[f64; 3]> {
    let c = centre(b);
    let mut out = Vec::new();
    match b.shape {
        Shape::Box | Shape::Rectangle => {
            let rot = initial_rotation(b);
            let half = [0.5 * b.width, 0.5 * b.depth, 0.5 * b.height];
            for corner in 0..8 {
                let local: [f64; 3] = std::array::from_fn(|d| {
                    if corner >> d & 1 == 1 {
                        half[d]
                    } else {
                        -half[d]
                    }
                });
                let r = mat_vec(&rot, local);
                out.push([c[0] + r[0], c[1] + r[1], c[2] + r[2]]);
            }
        }
        Shape::Sphere | Shape::Circle => {
            for d in 0..3 {
                for s in [-1.0, 1.0] {
                    let mut x = c;
                    x[d] += s * b.radius;
                    out.push(x);
                }
            }
        }
    }
    out
}

/// Why the 3D bodies of a configuration cannot run, naming the body (1-based), the key,
/// the value and what is allowed.
pub fn check_bodies_3d(p: &Parameters) -> Result<(), String> {
    let (cells, dx) = crate::walls::tank_lattice(&p.geom, 3);
    let walls = crate::walls::scene_walls::<3>(p);
    let placed = crate::walls::placed_bodies(p);
    let tank_width = cells[0] as f64 * dx;
    for (k, b) in placed.iter().enumerate() {
        let n = k + 1;
        let bad = |key: &str, value: String, allowed: &str| {
            Err(format!(
                "body {n}: body.{key} = {value} is not allowed: {allowed}"
            ))
        };
        let finite_pos = |v: f64| v > 0.0 && v.is_finite();
        if !b.is_3d() {
            return bad(
                "shape",
                b.shape.code(),
                "box (width, height, depth) or sphere (radius) in 3D: the shapes whose \
                 inertia tensor (Eq. (32)) is built",
            );
        }
        if let Some((key, value, allowed)) = crate::walls::body_spacing_problem(b, dx) {
            return bad(key, value, &allowed);
        }
        let min_size = MIN_CELLS_ACROSS * dx;
        let sizes: Vec<(&str, f64)> = match b.shape {
            Shape::Box => vec![("width", b.width), ("height", b.height), ("depth", b.depth)],
            _ => vec![("radius", b.radius)],
        };
        let zeros: Vec<(&str, f64)> = match b.shape {
            Shape::Box => vec![("radius", b.radius)],
            _ => vec![("width", b.width), ("height", b.height), ("depth", b.depth)],
        };
        for (key, v) in sizes {
            let across = if key == "radius" { 2.0 * v } else { v };
            let dummy = b.model == BodyModel::Dummy;
            if !finite_pos(v) || (dummy && across < min_size) {
                let allowed = if dummy {
                    format!(
                        "a finite length, the body at least {min_size} m ({MIN_CELLS_ACROSS} \
                         fluid spacings) across with body.model = 2: the dummy particles fill \
                         it two cells across at least"
                    )
                } else {
                    "a finite length > 0 (m)".to_string()
                };
                return bad(key, value_text(v), &allowed);
            }
            if across > tank_width {
                return bad(
                    key,
                    value_text(v),
                    &format!("the body at most the tank's width, {tank_width} m, across"),
                );
            }
        }
        for (key, v) in zeros {
            if v != 0.0 {
                return bad(
                    key,
                    value_text(v),
                    &format!("0 for a {}", b.shape.describe()),
                );
            }
        }
        if let Some((key, value, allowed)) = crate::walls::body_value_problem(b, 3) {
            return bad(key, value, &allowed);
        }
        let axis_ok = b.axis.is_empty()
            || (b.axis.len() == 3
                && b.axis.iter().all(|v| v.is_finite())
                && b.axis.iter().any(|v| *v != 0.0));
        if !axis_ok {
            return bad(
                "axis",
                format!("{:?}", b.axis),
                "[ax, ay, az], finite and not zero (the rotation's axis), or [] for y",
            );
        }
        for x in extreme_points(b) {
            if let Some(w) = walls.iter().find(|w| w.depth(&x) > -dx) {
                return bad(
                    "position",
                    format!("{:?}", b.position),
                    &format!(
                        "the body ({} turned {} degrees about {:?}) overlaps {}: its surface \
                         must stay at least one fluid spacing ({dx} m) inside every wall \
                         (contact of a body with a wall is not modelled)",
                        b.shape,
                        b.angle,
                        if b.axis.is_empty() {
                            vec![0.0, 1.0, 0.0]
                        } else {
                            b.axis.clone()
                        },
                        w.name
                    ),
                );
            }
        }
        let layer = crate::dummy_body_3d::body_points(b, dx, 1);
        let rot = initial_rotation(b);
        let c = centre(b);
        for (j, other) in placed.iter().enumerate().filter(|(j, _)| *j != k) {
            // The outer layer lies dx/2 inside the surface.
            let near = layer.iter().any(|(r0, _)| {
                let r = mat_vec(&rot, *r0);
                covers(other, [c[0] + r[0], c[1] + r[1], c[2] + r[2]], 1.5 * dx)
            });
            if near {
                return bad(
                    "position",
                    format!("{:?}", b.position),
                    &format!(
                        "the body overlaps body {} (or comes within one fluid spacing, {dx} \
                         m, of it)",
                        j + 1
                    ),
                );
            }
        }
    }
    Ok(())
}
