//! Ports SPHM `utilities/viscosity.m` and Liu & Liu `viscosity.f` (subroutine
//! `viscosity`). SPHM paper Secs. 3.2-3.3 (the paper's mu in Eqs. (7)-(15) is `eta`
//! here, as in both codes); Sec. 7.2 gives nu = 1e-6 m^2/s and rho = 1000 kg/m^3 for
//! water, hence eta = 1e-3 kg/(m s).
//!
//! Dynamic viscosity eta of each particle.
//!
//! Input: the particle types. Output: `sph.eta` of every particle.

use crate::particles::{Particles, WATER};

/// Dynamic viscosity of water (kg/(m s)).
pub const WATER_DYNAMIC_VISCOSITY: f64 = 1.0e-3;

/// `sph.eta`: 1e-3 for water particles (|type| = 2), 0 for gas.
pub fn viscosity<const D: usize>(geom: &Particles<D>) -> Vec<f64> {
    geom.part_type
        .iter()
        .map(|&t| {
            if t.abs() == WATER {
                WATER_DYNAMIC_VISCOSITY
            } else {
                0.0
            }
        })
        .collect()
}
