//! Ports SPHM `utilities/continuity_density.m` and Liu & Liu `density.f` (subroutine
//! `con_density`, book Eq. 4.34). SPHM paper Sec. 4.1.2 (the unnumbered SPH form of
//! Eq. (3)):
//!
//! Rate of change of density from the continuity equation.
//!
//! ```text
//! drho_i/dt = sum_j m_j (v_i - v_j) . dW_ij/dx_i
//! ```
//!
//! SPHM sums m_j (v_j - v_i) . dW_ij, the opposite sign (`quirks.continuity_sign_flipped`).
//!
//! Input: masses, velocities and the pairs. Output: `drhodt` of every particle.

use crate::direct_find::Pairs;
use crate::particles::{dot, sub, Particles};

/// `tip.drhodt` of all particles (SPHM `drhodt = continuity_density(geom, sph, ia)`).
pub fn continuity_density<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    sign_flipped: bool,
) -> Vec<f64> {
    let mut drhodt = vec![0.0; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let dv = if sign_flipped {
            sub(geom.v[j], geom.v[i])
        } else {
            sub(geom.v[i], geom.v[j])
        };
        let vcc = dot(dv, ia.dwdx[k]);
        drhodt[i] += geom.mass[j] * vcc;
        drhodt[j] += geom.mass[i] * vcc;
    }
    drhodt
}
