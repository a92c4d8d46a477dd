//! Ports SPHM `eos/p_gas.m`, `eos/p_art_water.m` and Liu & Liu `eos.f` (subroutines
//! `p_gas`, `p_art_water`).
//!
//! Equations of state: pressure and sound speed.
//!
//! - [`p_gas`]: SPHM paper Sec. 3.5.1, **Eq. (19)**, p = (gamma - 1) rho e (Liu & Liu
//!   Eq. 3.82). Both originals return c = sqrt((gamma - 1) e), the isothermal sound
//!   speed; the paper's c = sqrt(gamma p / rho) = sqrt(gamma (gamma - 1) e), printed in
//!   Sec. 3.5.2 after Eq. (21), is `quirks.isothermal_sound_speed = false`.
//! - [`p_art_water`]: artificial water in Morris' (1997) form p = c^2 rho with a fixed c
//!   (Liu & Liu Eq. 4.89). The paper's Sec. 3.5.2 gives the Tait form (B of Eq. (20), c
//!   of Eq. (21)), which both codes keep only as a comment ([`crate::beyond::tait`]).
//!
//! Input: rho, e (and the particle type). Output: p, c.

use crate::parameters::Flp;
use crate::particles::{Particles, GAS};

/// Ideal gas: (p, c) from rho and e.
pub fn p_gas(rho: f64, e: f64, gamma: f64, isothermal_c: bool) -> (f64, f64) {
    let p = (gamma - 1.0) * rho * e;
    let c = if isothermal_c {
        ((gamma - 1.0) * e).sqrt()
    } else {
        (gamma * (gamma - 1.0) * e).sqrt()
    };
    (p, c)
}

/// Artificial water (Morris 1997): (p, c) from rho and the fixed sound speed `c0`.
pub fn p_art_water(rho: f64, c0: f64) -> (f64, f64) {
    (c0 * c0 * rho, c0)
}

/// Pressure and sound speed of every particle from its type (|type| 1 gas, 2 water), as
/// SPHM's `internal_force` calls `p_gas` or `p_art_water`.
pub fn eos<const D: usize>(geom: &mut Particles<D>, flp: &Flp, isothermal_c: bool) {
    for i in 0..geom.tnp() {
        (geom.p[i], geom.c[i]) = if geom.part_type[i].abs() == GAS {
            p_gas(geom.rho[i], geom.e[i], flp.gamma, isothermal_c)
        } else {
            p_art_water(geom.rho[i], flp.c_art_water)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gas_pressure_and_sound_speeds() {
        // The shock tube's left state: rho = 1, e = 2.5, gamma = 1.4 -> p = 1 (paper Sec. 7.1).
        let (p, c) = p_gas(1.0, 2.5, 1.4, true);
        assert!((p - 1.0).abs() < 1e-15);
        assert!(
            (c - 1.0).abs() < 1e-15,
            "isothermal c = sqrt(0.4 * 2.5) = 1"
        );
        let (p, c) = p_gas(1.0, 2.5, 1.4, false);
        assert!((p - 1.0).abs() < 1e-15);
        assert!(
            (c - (1.4f64 * p / 1.0).sqrt()).abs() < 1e-15,
            "adiabatic c = sqrt(gamma p / rho)"
        );
        // Right state: rho = 0.25, e = 1.795 -> p = 0.1795.
        assert!((p_gas(0.25, 1.795, 1.4, true).0 - 0.1795).abs() < 1e-15);
    }

    #[test]
    fn artificial_water_is_linear_in_density() {
        assert_eq!(p_art_water(1000.0, 0.01), (0.1, 0.01));
        assert!((p_art_water(2000.0, 0.01).0 - 0.2).abs() < 1e-15);
    }
}
