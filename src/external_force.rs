//! External forces: gravity and the forces of the virtual (boundary) particles.
//!
//! Ports SPHM `utilities/external_force.m` and Liu & Liu `external_force.f` (subroutine
//! `ext_force`). SPHM paper:
//!
//! - gravity: the body force b of Eq. (11) (Sec. 3.3), g along the last axis;
//! - `boundary_force_approach = 1`, Sec. 6.2 (unnumbered, Monaghan 1994), a
//!   Lennard-Jones repulsion of a real particle i from a virtual particle k:
//!   f_i = dd [(rr0/r)^n_1 - (rr0/r)^n_2] x_ik / r^2   for r < rr0;
//! - `= 2`, Sec. 6.3.2 choice 2 (Monaghan & Kos 1999), Eq. (26) form:
//!   f = m_k/(m_i+m_k) R(y) P(x) / r x_ik, R = A (1 - q)/sqrt(q) for q = y/(2h) < 1,
//!   A = 0.01 c^2 / h, P = (1 + cos(pi x / dp))/2 for x < 3 dp;
//! - `= 3`, Secs. 6.3.1-6.3.2 choice 1, Eqs. (26)-(28) (Monaghan 2003):
//!   f = m_k/(m_i+m_k) Gamma(y) chi(x) / r x_ik, q = y/h, beta = 0.02 c^2 / y,
//!   chi = 1 - x/dp for x < dp;
//!
//! where y = |x_ik . n_k| and x = sqrt(r^2 - y^2) are the distances normal to and along
//! the wall, n_k the wall normal of the virtual particle and dp the virtual spacing.
//! Options 2 and 3 are SPHM's formulas with its indexing bugs repaired (SPHM maps the
//! boundary index with `- tnp` in option 2, takes h of a real particle with that index,
//! and uses `mass(1)`, `mass(end)`); SPHM itself cannot run them (`quirks.sphm_errors`).
//! SPHM's constant c^2 = 3500 is kept as [`BOUNDARY_C2`].

use crate::direct_find::Pairs;
use crate::pair_loop::{zeroed, PairLoop};
use crate::particles::{dot, row, sub, Particles};
use std::f64::consts::PI;

/// The squared sound speed that SPHM writes into boundary options 2 and 3.
pub const BOUNDARY_C2: f64 = 3500.0;

/// Boundary-force parameters (`sph.*`).
#[derive(Clone, Copy, Debug)]
pub struct BoundaryForce {
    /// `sph.boundary_force_approach`.
    pub approach: u8,
    pub rr0: f64,
    pub n_1: f64,
    pub n_2: f64,
    pub dd: f64,
}

/// Outputs of [`external_force`] (SPHM `ext_dvdt`, `magnitude_ext_dvdt`).
#[derive(Clone, Debug, Default)]
pub struct ExternalForce {
    /// `ext_dvdt`, flat `(tnp, dim)`.
    pub dvdt: Vec<f64>,
    /// |ext_dvdt| of each particle.
    pub magnitude: Vec<f64>,
}

/// External accelerations of all particles.
pub fn external_force<const D: usize>(
    parts: &Particles,
    pairs: &Pairs,
    pl: PairLoop,
    gravity: Option<f64>,
    bf: &BoundaryForce,
    out: &mut ExternalForce,
) {
    let tnp = parts.tnp();
    let x = parts.xs();
    let ptype = parts.part_type.as_slice().expect("contiguous");
    zeroed(&mut out.dvdt, tnp * D);
    if let Some(g) = gravity {
        for i in 0..tnp {
            out.dvdt[i * D + D - 1] = g;
        }
    }
    if parts.nvp > 0 {
        pl.accumulate::<D, _>(
            pairs,
            &mut out.dvdt,
            #[inline(always)]
            move |_, i, j| {
                // The real particle feels the force of the virtual one.
                let (f, b) = match (ptype[i] > 0, ptype[j] > 0) {
                    (true, false) => (i, j),
                    (false, true) => (j, i),
                    _ => return None,
                };
                let x_fb = sub(row::<D>(x, f), row::<D>(x, b));
                let r = dot(x_fb, x_fb).sqrt();
                let scale = match bf.approach {
                    1 => lennard_jones(r, bf),
                    a => normal_force::<D>(parts, a, f, b, x_fb, r),
                };
                if scale == 0.0 {
                    return None;
                }
                let mut a = [0.0; D];
                for d in 0..D {
                    a[d] = scale * x_fb[d];
                }
                // The virtual particle gets nothing (+0 leaves its value unchanged).
                Some(if f == i { (a, [0.0; D]) } else { ([0.0; D], a) })
            },
        );
    }
    out.magnitude.clear();
    out.magnitude
        .extend((0..tnp).map(|i| dot(row::<D>(&out.dvdt, i), row::<D>(&out.dvdt, i)).sqrt()));
}

/// dd [(rr0/r)^n_1 - (rr0/r)^n_2] / r^2 for r < rr0, else 0.
#[inline(always)]
fn lennard_jones(r: f64, bf: &BoundaryForce) -> f64 {
    if r < bf.rr0 {
        let f = ((bf.rr0 / r).powf(bf.n_1) - (bf.rr0 / r).powf(bf.n_2)) / (r * r);
        bf.dd * f
    } else {
        0.0
    }
}

/// Options 2 and 3: m_f/(m_f + m_b) B(x, y) / r.
fn normal_force<const D: usize>(
    parts: &Particles,
    approach: u8,
    f: usize,
    b: usize,
    x_fb: [f64; D],
    r: f64,
) -> f64 {
    let n = row::<D>(
        parts.unit_normal.as_slice().expect("standard layout"),
        b - parts.nrp,
    );
    let dp = parts.virt_part_spac;
    let h = parts.hsml[b];
    let y = dot(x_fb, n).abs();
    let xl = (r * r - y * y).max(0.0).sqrt();
    let big_b = if approach == 2 {
        let a = 1.0 / h * 0.01 * BOUNDARY_C2;
        let q = y / (2.0 * h);
        let rr = if q < 1.0 {
            a / q.sqrt() * (1.0 - q)
        } else {
            0.0
        };
        let p = if xl < 3.0 * dp {
            0.5 * (1.0 + (PI * xl / dp).cos())
        } else {
            0.0
        };
        rr * p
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
        let chi = if xl < dp { 1.0 - xl / dp } else { 0.0 };
        gamma * chi
    };
    parts.mass[f] / (parts.mass[f] + parts.mass[b]) * big_b / r
}
