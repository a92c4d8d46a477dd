//! Ports SPHM `utilities/avg_velocity.m` and Liu & Liu `av_vel.f` (subroutine `av_vel`,
//! book Sec. 4.4.4, p. 138). Not in the SPHM paper:
//!
//! XSPH average velocity (Monaghan 1989, 1992).
//!
//! ```text
//! avg_v_i = -epsilon sum_j (m_j / rho_ij) v_ij W_ij,   rho_ij = (rho_i + rho_j)/2
//! ```
//!
//! epsilon is `sph.epsilon` (0.3 in both originals, where it is a constant). Both
//! originals add avg_v (without a dt factor) to the velocity itself
//! (`quirks.xsph_into_velocity`; see [`crate::time_integration`]).
//!
//! Input: masses, densities, velocities and the pairs. Output: `avg_v` of every particle.

use crate::direct_find::Pairs;
use crate::particles::{sub, Particles};

/// SPHM `avg_v = avg_velocity(geom, sph, flp, ia)`.
pub fn av_vel<const D: usize>(geom: &Particles<D>, ia: &Pairs<D>, epsilon: f64) -> Vec<[f64; D]> {
    let mut avg_v = vec![[0.0; D]; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let rho_ij = (geom.rho[i] + geom.rho[j]) / 2.0;
        let v_ij = sub(geom.v[i], geom.v[j]);
        for d in 0..D {
            avg_v[i][d] -= geom.mass[j] / rho_ij * v_ij[d] * ia.w[k];
            avg_v[j][d] += geom.mass[i] / rho_ij * v_ij[d] * ia.w[k];
        }
    }
    for a in avg_v.iter_mut().flatten() {
        *a *= epsilon;
    }
    avg_v
}
