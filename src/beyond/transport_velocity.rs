//! Ports no original routine: the transport velocity of Adami, Hu & Adams (2013): each
//! real particle advected with a velocity that a constant background pressure corrects
//! towards even spacing.
//!
//! Not in either original. S. Adami, X. Y. Hu and N. A. Adams, "A transport-velocity
//! formulation for smoothed particle hydrodynamics", J. Comput. Phys. 241:292-307
//! (2013). A background pressure p_b that the momentum equation does not see moves the
//! particles (their Eq. (13)):
//!
//! ```text
//! a~_i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) dW_ij/dx_i,   V = m / rho,
//! ```
//!
//! and the particle is advected with v~ = v + (dt/2) a~ (their Eqs. (14)-(16)), so that
//! over one step it moves dr_i = (dt^2 / 2) a~_i further than v takes it. p_b is
//! `sph.transport_velocity` times rho0 c0^2 (1: their choice, p_b = p0). The
//! displacement scales as dt^2, so that over a fixed time it vanishes as the step
//! shrinks (the shifting of [`crate::beyond::shifting`], A fixed, does not). Their
//! momentum equation carries the artificial stress (rho v (v~ - v)); here the velocity is
//! carried to the displaced position by its gradient, v_i += (grad v)_i . dr_i, as the
//! shifting does: the same to first order in dr but for v div(v~ - v).
//!
//! Input: the state, the pairs, p_b, dt. Output: the real particles' positions; the
//! velocity change (grad v) . dr of each.

use crate::beyond::shifting::displace;
use crate::direct_find::Pairs;
use crate::particles::Particles;

/// Move the real particles of `geom` by (dt^2 / 2) a~ (see the module doc). Returns the
/// velocity change of each real particle, which the step adds to the velocity it
/// integrates.
pub fn transport_velocity<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    pb: f64,
    dt: f64,
) -> Vec<[f64; D]> {
    let (mass, rho) = (geom.mass.clone(), geom.rho.clone());
    let weights = |_: usize, i: usize, j: usize| {
        let (vi, vj) = (mass[i] / rho[i], mass[j] / rho[j]);
        let s = vi * vi + vj * vj;
        (1.0, [s, mass[i]], [s, mass[j]])
    };
    displace(geom, ia, weights, |_, sum| {
        std::array::from_fn(|d| -(0.5 * dt * dt) * pb * sum[d])
    })
}
