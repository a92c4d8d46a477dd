//! Ports SPHM `utilities/hsml_update.m` and Liu & Liu `hsml.f` (subroutine `h_upgrade`).
//! SPHM paper Sec. 5.3:
//!
//! Evolution of the smoothing length.
//!
//! - `sle = 1` (unnumbered, Monaghan 2005): h_i = sigma (m_i / rho_i)^(1/d), with
//!   sigma = `sph.sle_sigma` (SPHM 1.3, Liu & Liu `fac = 2.0`);
//! - `sle = 2`, **Eq. (25)** with the continuity equation: dh_i/dt = (h_i / d) (div v)_i,
//!   integrated as h_i += dt dh_i/dt; where that makes h_i <= 0 both originals subtract
//!   dt dh_i/dt again ("subtract instead of adding"), which leaves h_i unchanged.
//!
//! Input: `sph.sle`, dt, the state and the pairs. Output: `hsml` of the real particles
//! (the virtual ones are regenerated at every step).

use crate::direct_find::Pairs;
use crate::parameters::Sle;
use crate::particles::Particles;
use crate::velocity_divergence::velocity_divergence;

/// SPHM `sph = hsml_update(geom, sph, flp, tip, ia)`.
pub fn hsml_update<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    sle: Sle,
    sigma: f64,
    dt: f64,
) {
    let nrp = geom.nrp;
    match sle {
        Sle::Fixed => {}
        Sle::FromDensity => {
            for i in 0..nrp {
                geom.hsml[i] = sigma * (geom.mass[i] / geom.rho[i]).powf(1.0 / D as f64);
            }
        }
        Sle::Evolved => {
            let div_v = velocity_divergence(geom, ia);
            for i in 0..nrp {
                let dhsml_dt = (geom.hsml[i] / D as f64) * div_v[i];
                geom.hsml[i] += dt * dhsml_dt;
                if geom.hsml[i] <= 0.0 {
                    geom.hsml[i] -= dt * dhsml_dt;
                }
            }
        }
    }
}
