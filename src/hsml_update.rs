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
                geom.hsml[i] = h_of_density::<D>(sigma, geom.mass[i], geom.rho[i]);
            }
        }
        Sle::Evolved => {
            let div_v = velocity_divergence(geom, ia);
            for i in 0..nrp {
                geom.hsml[i] = h_evolved::<D>(geom.hsml[i], div_v[i], dt);
            }
        }
    }
}

/// `sle = 1`: h = sigma (m / rho)^(1/d).
pub fn h_of_density<const D: usize>(sigma: f64, mass: f64, rho: f64) -> f64 {
    sigma * (mass / rho).powf(1.0 / D as f64)
}

/// `sle = 2`, Eq. (25): h one step on at dh/dt = (h / d) div v (unchanged where that
/// would make it <= 0, as both originals: they subtract dt dh/dt again).
pub fn h_evolved<const D: usize>(h: f64, div_v: f64, dt: f64) -> f64 {
    let dhsml_dt = (h / D as f64) * div_v;
    let mut h = h;
    h += dt * dhsml_dt;
    if h <= 0.0 {
        h -= dt * dhsml_dt;
    }
    h
}
