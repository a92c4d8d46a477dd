//! Ports SPHM `utilities/external_force.m` and Liu & Liu `external_force.f` (subroutine
//! `ext_force`). SPHM paper:
//!
//! External forces: gravity and the forces of the virtual (boundary) particles.
//!
//! - gravity: the body force b of Eq. (11) (Sec. 3.3), g along the last axis;
//! - `boundary_force_approach = 1`, Sec. 6.2 (unnumbered, Monaghan 1994), a
//!   Lennard-Jones repulsion of a fluid particle f from a virtual particle b:
//!   f_f = dd [(rr0/r)^n_1 - (rr0/r)^n_2] x_fb / r^2   for r < rr0;
//! - `= 2`, Sec. 6.3.2 choice 2 (Monaghan & Kos 1999), the form of Eq. (26):
//!   f_f = m_f/(m_f+m_b) R(y) P(x) / r x_fb, R = A (1 - q)/sqrt(q) for q = y/(2h) < 1,
//!   A = 0.01 c^2 / h, P = (1 + cos(pi x / dp))/2 for x < 3 dp;
//! - `= 3`, Secs. 6.3.1-6.3.2 choice 1, Eqs. (26)-(28) (Monaghan 2003):
//!   f_f = m_f/(m_f+m_b) Gamma(y) chi(x) / r x_fb, q = y/h, beta = 0.02 c^2 / y,
//!   chi = 1 - x/dp for x < dp;
//!
//! where y = |x_fb . n_b| and x = sqrt(r^2 - y^2) are the distances normal to and along
//! the wall, n_b the wall normal of the virtual particle, h its smoothing length and dp
//! the virtual spacing. Options 2 and 3 are SPHM's formulas with its indexing bugs
//! repaired (SPHM maps the boundary index with `- tnp` in option 2, takes h of a real
//! particle with that index, and uses `mass(1)`, `mass(end)`); SPHM itself cannot run
//! them (`quirks.sphm_errors`). SPHM's constant c^2 = 3500 is [`BOUNDARY_C2`].
//!
//! SPHM applies the force of a pair of a real and a virtual particle to i, Liu & Liu to
//! i when `itype(i) > 0 > itype(j)`: the same for both originals' ordering (virtual
//! particles last). Here whichever of the two is real receives it.
//!
//! Input: the state, the pairs, gravity and the boundary-force parameters. Output:
//! `ext_dvdt` and its magnitude (the adaptive time step reads it).

use crate::direct_find::Pairs;
use crate::parameters::{BoundaryForceApproach, Sph};
use crate::particles::{dot, norm, sub, Particles};
use std::f64::consts::PI;

/// The squared sound speed that SPHM writes into boundary options 2 and 3.
pub const BOUNDARY_C2: f64 = 3500.0;

/// What `external_force` returns (SPHM `ext_dvdt`, `magnitude_ext_dvdt`).
#[derive(Clone, Debug, PartialEq)]
pub struct ExternalForce<const D: usize> {
    /// `ext_dvdt`.
    pub dvdt: Vec<[f64; D]>,
    /// |ext_dvdt| of each particle.
    pub magnitude: Vec<f64>,
}

/// SPHM `[ext_dvdt, magnitude_ext_dvdt] = external_force(geom, sph, ia)`.
pub fn external_force<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    sph: &Sph,
) -> ExternalForce<D> {
    let mut ext_dvdt = gravity(geom.tnp(), sph);
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        // The fluid particle f and the boundary particle b of a mixed pair.
        let Some((f, b)) = fluid_and_boundary(&geom.part_type, i, j) else {
            continue;
        };
        let x_fb = sub(geom.x[f], geom.x[b]);
        let r = norm(x_fb);
        let scale = match sph.boundary_force_approach {
            BoundaryForceApproach::LennardJones if r < sph.rr0 => {
                let f = ((sph.rr0 / r).powf(sph.n_1) - (sph.rr0 / r).powf(sph.n_2)) / (r * r);
                sph.dd * f
            }
            BoundaryForceApproach::LennardJones => continue,
            normal => normal_force(geom, normal, f, b, x_fb, r),
        };
        if scale == 0.0 {
            continue;
        }
        for d in 0..D {
            ext_dvdt[f][d] += scale * x_fb[d];
        }
    }
    ExternalForce::of(ext_dvdt)
}

impl<const D: usize> ExternalForce<D> {
    /// The accelerations `dvdt` with their magnitudes.
    pub fn of(dvdt: Vec<[f64; D]>) -> Self {
        let magnitude = dvdt.iter().map(|&a| norm(a)).collect();
        ExternalForce { dvdt, magnitude }
    }
}

/// The body force of gravity, Eq. (11)'s b: `sph.g` along the last axis for each of
/// `tnp` particles, zero without `sph.gravity_force`.
pub fn gravity<const D: usize>(tnp: usize, sph: &Sph) -> Vec<[f64; D]> {
    let mut ext_dvdt = vec![[0.0; D]; tnp];
    if sph.gravity_force {
        for a in ext_dvdt.iter_mut() {
            a[D - 1] = sph.g;
        }
    }
    ext_dvdt
}

/// The real (fluid) particle and the virtual (boundary) particle of the pair (i, j), in
/// that order; `None` when both are of one kind.
pub fn fluid_and_boundary(part_type: &[i32], i: usize, j: usize) -> Option<(usize, usize)> {
    match (part_type[i] > 0, part_type[j] > 0) {
        (true, false) => Some((i, j)),
        (false, true) => Some((j, i)),
        _ => None,
    }
}

/// Options 2 and 3: m_f/(m_f + m_b) B(x, y) / r (the fast engine calls it too: a
/// boundary pair's term, with nothing to reorder).
pub fn normal_force<const D: usize>(
    geom: &Particles<D>,
    approach: BoundaryForceApproach,
    f: usize,
    b: usize,
    x_fb: [f64; D],
    r: f64,
) -> f64 {
    let n = geom.unit_normal[b - geom.nrp];
    let dp = geom.virt_part_spac;
    let h = geom.hsml[b];
    let y = dot(x_fb, n).abs();
    let x = (r * r - y * y).max(0.0).sqrt();
    let big_b = if approach == BoundaryForceApproach::MonaghanKos1999 {
        let a = 1.0 / h * 0.01 * BOUNDARY_C2;
        let q = y / (2.0 * h);
        let big_r = if q < 1.0 {
            a / q.sqrt() * (1.0 - q)
        } else {
            0.0
        };
        let p = if x < 3.0 * dp {
            0.5 * (1.0 + (PI * x / dp).cos())
        } else {
            0.0
        };
        big_r * p
    } else {
        let beta = 0.02 * BOUNDARY_C2 / y;
        let q = y / h;
        let gamma = if (0.0..=0.66).contains(&q) {
            0.66 * beta
        } else if q > 0.66 && q < 1.0 {
            beta * (2.0 * q - 1.5 * q * q)
        } else if (1.0..=2.0).contains(&q) {
            0.5 * beta * (2.0 - q) * (2.0 - q)
        } else {
            0.0
        };
        let chi = if x < dp { 1.0 - x / dp } else { 0.0 };
        gamma * chi
    };
    geom.mass[f] / (geom.mass[f] + geom.mass[b]) * big_b / r
}
