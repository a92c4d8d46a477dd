//! Ports no original routine: 3D floating bodies in the scene: their particles placed in
//! the tank, the fluid they displace, and the checks of `[[body]]` in a 3D tank (SPHM paper
//! Sec. 8; the motion is [`crate::paper::rigid_body_3d`], the wall
//! [`crate::beyond::dummy_body_3d`]).
//!
//! Neither original has it. A 3D body is a box or a sphere of dummy particles (`model =
//! 2`) or of boundary particles on its surface (`model = 1`,
//! [`crate::paper::boundary_body_3d`]), placed at `position`
//! (default: the tank's middle at the draft of Archimedes, [`crate::scene::walls::placed_bodies`])
//! and turned by `angle` degrees about `axis` (default y).
//!
//! Input: the bodies, the scene's spacing. Output: the particles appended to the state
//! ([`add_bodies_3d`]), whether a point lies in a body ([`covers`]), why a configuration
//! cannot run ([`check_bodies_3d`]).

use crate::paper::rigid_body::{BodyModel, BodySpec, Shape};
use crate::paper::rigid_body_3d::{initial_rotation, mat_vec, transpose};
use crate::particles::Particles;
use crate::scene::body_particle::{push_body_particle, AtRest};

/// The fewest fluid spacings across a 3D body (two cells of the fill, as in 2D).
pub const MIN_CELLS_ACROSS: f64 = 1.5;

/// The centre of a placed body.
pub fn centre(b: &BodySpec) -> [f64; 3] {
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
/// cell's volume ([`crate::beyond::dummy_body_3d::body_points`]; `dx` the fluid's spacing,
/// `layers` the fill's depth), its `unit_normal` the nearest face's; a normal-force
/// body's boundary particles, M / N each, with their outward normals
/// ([`crate::paper::boundary_body_3d`]). Called for D = 3 only.
pub fn add_bodies_3d<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    dx: f64,
    layers: usize,
    rho: f64,
    e: f64,
    h: f64,
) {
    use crate::paper::boundary_body_3d::{surface_normal, surface_points};
    let at = AtRest { rho, e, h };
    for (k, spec) in bodies.iter().enumerate() {
        let rot = initial_rotation(spec);
        let c = centre(spec);
        let pts: Vec<([f64; 3], f64, [f64; 3])> = match spec.model {
            BodyModel::Dummy => crate::beyond::dummy_body_3d::body_points(spec, dx, layers)
                .into_iter()
                .map(|(r0, volume)| {
                    let n = crate::beyond::dummy_body_3d::inner_normal_3d(spec, r0);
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
            let x = std::array::from_fn(|d| c[d] + r[d]);
            push_body_particle(geom, k, x, m, std::array::from_fn(|d| n[d]), at);
        }
    }
}
