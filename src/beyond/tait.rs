//! Ports no original routine: the Tait equation of state of artificial water, which the
//! SPHM paper gives in Sec. 3.5.2 (after Monaghan 2005, Eq. (10.1)) and both originals
//! keep only as a comment (their `p_art_water` is Morris' p = c^2 rho,
//! [`crate::eos::p_art_water`]).
//!
//! ```text
//! p = B [(rho/rho0)^gamma - 1] + p_b,   B = rho0 c0^2 / gamma   (Eq. (20)),   c = c0
//! ```
//!
//! with gamma = 7 (Sec. 3.5.2; 1 gives p = c0^2 (rho - rho0)), a background pressure p_b
//! (`flp.p_background`), and c0 the weakly compressible sound speed of Eq. (21)
//! (`flp.c_art_water`). `flp.eos` picks Morris' form or this one.
//!
//! Input: rho (or p) and the constants of [`WaterEos`]. Output: p and c (or rho).

use crate::eos::{p_art_water, p_gas};
use crate::parameters::coded_enum;
use crate::particles::{Particles, GAS};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

coded_enum! {
    /// `flp.eos`: the equation of state of artificial water (paper Sec. 3.5.2).
    pub enum Eos: "flp.eos", i64 {
        /// p = c^2 rho (Morris 1997; both originals' `p_art_water`).
        Morris = 1 => "p = c^2 rho (Morris 1997)",
        /// p = B [(rho/rho0)^gamma - 1] + p_b with B = rho0 c^2 / gamma of Eq. (20)
        /// (Sec. 3.5.2, after Monaghan 2005, Eq. (10.1)), a background pressure p_b.
        Tait = 2 => "Tait, Sec. 3.5.2 (B of Eq. (20))",
    }
}

// (coded_enum! derives no Default.)
#[allow(clippy::derivable_impls)]
impl Default for Eos {
    fn default() -> Self {
        Eos::Morris
    }
}

/// Reference density rho0 of the Tait equation (the examples' water, kg/m^3).
pub const TAIT_RHO0: f64 = 1000.0;

/// The Tait equation (see the module doc): (p, c) from rho.
pub fn p_tait(rho: f64, c0: f64, gamma: f64, p_background: f64) -> (f64, f64) {
    let b = TAIT_RHO0 * c0 * c0 / gamma;
    (b * ((rho / TAIT_RHO0).powf(gamma) - 1.0) + p_background, c0)
}

/// The equation of state of water of a run and its constants (`flp.eos`,
/// `flp.c_art_water`, `flp.tait_gamma`, `flp.p_background`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterEos {
    pub eos: Eos,
    /// c0 (`flp.c_art_water`).
    pub c0: f64,
    /// gamma of the Tait equation.
    pub gamma: f64,
    /// p_b of the Tait equation (Pa).
    pub p_background: f64,
}

impl WaterEos {
    /// (p, c) of water at density `rho`.
    pub fn water(&self, rho: f64) -> (f64, f64) {
        match self.eos {
            Eos::Morris => p_art_water(rho, self.c0),
            Eos::Tait => p_tait(rho, self.c0, self.gamma, self.p_background),
        }
    }

    /// The density of water at pressure `p` (the inverse of [`WaterEos::water`]; the
    /// dummy wall particles of Adami et al. 2012 take theirs so). Below the Tait
    /// equation's vacuum, p_b - B, the density is 0.
    pub fn density_of_pressure(&self, p: f64) -> f64 {
        let c0 = self.c0;
        match self.eos {
            Eos::Morris => p / (c0 * c0),
            Eos::Tait => {
                let gamma = self.gamma;
                let b = TAIT_RHO0 * c0 * c0 / gamma;
                TAIT_RHO0
                    * ((p - self.p_background) / b + 1.0)
                        .max(0.0)
                        .powf(1.0 / gamma)
            }
        }
    }
}

/// (p, c) of every particle from its type (|type| 1 gas, [`p_gas`]; else water under
/// `water`): [`crate::eos::eos`] with the water of `flp.eos`.
pub fn eos<const D: usize>(
    geom: &mut Particles<D>,
    gamma: f64,
    water: &WaterEos,
    isothermal_c: bool,
) {
    for i in 0..geom.tnp() {
        (geom.p[i], geom.c[i]) = eos_of(
            geom.part_type[i],
            geom.rho[i],
            geom.e[i],
            gamma,
            water,
            isothermal_c,
        );
    }
}

/// (p, c) of one particle of type `part_type`, density `rho` and energy `e`, as [`eos`].
#[inline]
pub fn eos_of(
    part_type: i32,
    rho: f64,
    e: f64,
    gamma: f64,
    water: &WaterEos,
    isothermal_c: bool,
) -> (f64, f64) {
    if part_type.abs() == GAS {
        p_gas(rho, e, gamma, isothermal_c)
    } else {
        water.water(rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tait_is_b_of_eq_20_and_inverts() {
        let mut w = WaterEos {
            eos: Eos::Tait,
            c0: 40.0,
            gamma: 7.0,
            p_background: 0.0,
        };
        // p(rho0) = p_b; B = rho0 c^2 / 7.
        assert_eq!(w.water(1000.0).0, 0.0);
        let b = 1000.0 * 1600.0 / 7.0;
        let (p, c) = w.water(1010.0);
        assert!((p - b * (1.01f64.powi(7) - 1.0)).abs() < 1e-9 * b);
        assert_eq!(c, 40.0);
        for pb in [0.0, 250.0] {
            w.p_background = pb;
            for p in [-1000.0, 0.0, 9810.0] {
                let rho = w.density_of_pressure(p);
                assert!((w.water(rho).0 - p).abs() < 1e-9 * b, "p = {p}");
            }
        }
        w.eos = Eos::Morris;
        w.c0 = 0.01;
        assert!((w.density_of_pressure(0.1) - 1000.0).abs() < 1e-9);
    }
}
