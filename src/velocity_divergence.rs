//! Ports the velocity divergence that SPHM's `hsml_update.m` and `artificial_heat.m` (and
//! Liu & Liu's `h_upgrade`, `art_heat`) each compute inline: the SPH velocity divergence.
//!
//! Not a routine of its own in either original: SPHM computes this sum twice, in
//! `artificial_heat.m` and in `hsml_update.m` (`sle = 2`), and Liu & Liu likewise in
//! `art_heat.f` and `hsml.f`; here it is written once and called from both
//! ([`crate::art_heat`], [`crate::hsml_update`]), where the originals compute it. SPHM
//! paper Sec. 5.3 (unnumbered, below Eq. (25)) and Sec. 4.3:
//!
//! ```text
//! (div v)_i = sum_j (m_j / rho_j) (v_j - v_i) . dW_ij/dx_i
//! ```
//!
//! Input: masses, densities, velocities and the pairs. Output: div v of every particle.

use crate::direct_find::Pairs;
use crate::particles::{dot, sub, Particles};

/// (div v)_i of all particles.
pub fn velocity_divergence<const D: usize>(geom: &Particles<D>, ia: &Pairs<D>) -> Vec<f64> {
    let mut div_v = vec![0.0; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let div_v_ji = dot(sub(geom.v[j], geom.v[i]), ia.dwdx[k]);
        div_v[i] += geom.mass[j] / geom.rho[j] * div_v_ji;
        div_v[j] += geom.mass[i] / geom.rho[i] * div_v_ji;
    }
    div_v
}
