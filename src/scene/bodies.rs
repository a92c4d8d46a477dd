//! Ports no original routine: the floating bodies' particles added to a scene (SPHM
//! paper Sec. 8): a normal-force body's boundary particles, a dummy body's fill.

use crate::beyond::dummy_body::fill_points;
use crate::paper::rigid_body::{boundary_points, inner_normal_local, rotate};
use crate::paper::rigid_body::{BodyModel, BodySpec};
use crate::particles::Particles;
use crate::scene::bodies_3d::add_bodies_3d;
use crate::scene::body_particle::{push_body_particle, AtRest};

/// The particles of every body appended to `geom` as virtual particles, at rest with
/// density `rho`, smoothing length `h`: the scene builder's last step. `dx` is the
/// fluid's spacing (the default `spacing`), `layers` the dummy layers of `model = 2`.
/// A normal-force body's boundary particles carry M/N each (Eq. (26) reads them); a
/// dummy body's particles rho dx^2 of their own cell, as the tank's dummy walls (the SPH
/// sums read them; Eqs. (31)-(32) read the body's own M and I).
pub fn add_bodies<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    dx: f64,
    layers: usize,
    rho: f64,
    e: f64,
    h: f64,
) {
    if D == 3 {
        add_bodies_3d(geom, bodies, dx, layers, rho, e, h);
        return;
    }
    if D != 2 {
        return;
    }
    let at = AtRest { rho, e, h };
    for (k, spec) in bodies.iter().enumerate() {
        let pts: Vec<([f64; 2], f64, [f64; 2])> = match spec.model {
            BodyModel::NormalForce => {
                let pts = boundary_points(spec, spec.boundary_spacing(dx));
                let m_k = spec.total_mass() / pts.len() as f64;
                pts.into_iter()
                    .map(|r0| (r0, m_k, spec.normal_local(r0)))
                    .collect()
            }
            BodyModel::Dummy => fill_points(spec, dx, layers)
                .into_iter()
                .map(|(r0, area)| (r0, rho * area, inner_normal_local(spec, r0)))
                .collect(),
        };
        let angle = spec.angle.to_radians();
        for (r0, m, n0) in pts {
            let r = rotate(r0, angle);
            let n = rotate(n0, angle);
            let x = std::array::from_fn(|d| spec.position[d] + r[d]);
            push_body_particle(geom, k, x, m, std::array::from_fn(|d| n[d]), at);
        }
    }
}
