//! Ports no original routine: one particle of a floating body (SPHM paper Sec. 8)
//! appended to a scene's particles as a virtual particle, the step shared by the 2D and
//! 3D bodies' builders ([`crate::scene::bodies`], [`crate::scene::bodies_3d`]).
//!
//! Inputs: the particles, the body's index, the particle's place, mass and normal, and
//! the fluid's state every body particle starts with. Output: one more virtual row.

use crate::paper::rigid_body::body_type;
use crate::particles::Particles;

/// The state a body particle starts in: at rest, with the fluid's density `rho`,
/// specific internal energy `e` and smoothing length `h`.
#[derive(Clone, Copy, Debug)]
pub struct AtRest {
    pub rho: f64,
    pub e: f64,
    pub h: f64,
}

/// Appends a particle of body `k` at `x` with mass `m` and unit normal `n` (pointing
/// into the fluid for a dummy body, outward for a normal-force body) to `geom`'s
/// virtual particles, with zero velocity, pressure and sound speed.
pub fn push_body_particle<const D: usize>(
    geom: &mut Particles<D>,
    k: usize,
    x: [f64; D],
    m: f64,
    n: [f64; D],
    at: AtRest,
) {
    geom.x.push(x);
    geom.v.push([0.0; D]);
    geom.mass.push(m);
    geom.rho.push(at.rho);
    geom.p.push(0.0);
    geom.c.push(0.0);
    geom.e.push(at.e);
    geom.hsml.push(at.h);
    geom.part_type.push(body_type(k));
    geom.unit_normal.push(n);
    geom.nvp += 1;
}
