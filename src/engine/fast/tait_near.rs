//! Ports no original routine. The inverse of the Tait equation of state near a known
//! state, without a power a pair: what the density diffusion reads twice a pair
//! ([`crate::beyond::density_diffusion`]: rho(p_i + dp), dp the hydrostatic difference
//! across the pair).
//!
//! With p = B [(rho/rho0)^gamma - 1] + p_b ([`crate::beyond::tait`]), rho(p) = rho0 a^(1/gamma),
//! a = (p - p_b)/B + 1. Near particle i's own pressure p_i, a = a_i (1 + eps) with
//! eps = dp / (B a_i), so
//!
//! ```text
//! rho(p_i + dp) = rho(p_i) (1 + eps)^(1/gamma) = rho(p_i) sum_n C(1/gamma, n) eps^n
//! ```
//!
//! rho(p_i) once a particle (the literal routine, [`WaterEos::density_of_pressure`]), the
//! binomial series by Horner's rule a pair. For 0 < 1/gamma <= 1, |C(1/gamma, n)| <= 1/n,
//! so [`TERMS`] terms at |eps| <= [`EPS_MAX`] leave a remainder below 2^-56 of the sum: a
//! few ulps from the power, as the engine's other arithmetic. Elsewhere (|eps| larger, a
//! state at or below the Tait vacuum a_i <= 0, gamma < 1, or Morris' linear equation) it
//! is the literal routine itself.
//!
//! Input: the equation of state, each particle's p(rho_i). Output: rho(p_i + dp).

use crate::beyond::tait::{Eos, WaterEos, TAIT_RHO0};

/// Terms of the series after the first (n = 1..=TERMS).
pub const TERMS: usize = 8;
/// The largest |eps| the series serves: (1/64)^9 / 9 < 2^-56. (A pair's hydrostatic
/// difference rho0 g 2h against B = rho0 c0^2 / gamma: 0.005 in the floating box.)
pub const EPS_MAX: f64 = 1.0 / 64.0;

/// The inverse of a run's equation of state near a particle's state.
#[derive(Clone, Copy, Debug)]
pub struct TaitNear {
    water: WaterEos,
    /// The series' coefficients C(1/gamma, n), n = 1..=TERMS (none: the literal routine).
    coef: Option<[f64; TERMS]>,
    /// 1 / B.
    inv_b: f64,
}

/// What a particle's pairs read of its state: rho(p_i) and 1 / (B a_i) (NaN where the
/// series does not serve: the literal routine is then used).
#[derive(Clone, Copy, Debug, Default)]
pub struct Near {
    /// p_i.
    pub p: f64,
    /// rho(p_i).
    pub rho: f64,
    /// 1 / (B a_i).
    pub scale: f64,
}

impl TaitNear {
    /// The series of `water`'s inverse.
    pub fn new(water: &WaterEos) -> Self {
        let a = 1.0 / water.gamma;
        let b = TAIT_RHO0 * water.c0 * water.c0 / water.gamma;
        let series = water.eos == Eos::Tait && a > 0.0 && a <= 1.0 && b.is_finite() && b > 0.0;
        let coef = series.then(|| {
            let mut c = [0.0; TERMS];
            let mut t = 1.0;
            for (n, cn) in c.iter_mut().enumerate() {
                t *= (a - n as f64) / (n + 1) as f64;
                *cn = t;
            }
            c
        });
        TaitNear {
            water: *water,
            coef,
            inv_b: 1.0 / b,
        }
    }

    /// Particle state at pressure `p`.
    pub fn near(&self, p: f64) -> Near {
        let w = &self.water;
        let a = (p - w.p_background) * self.inv_b + 1.0;
        let scale = if self.coef.is_some() && a > 0.0 {
            self.inv_b / a
        } else {
            f64::NAN
        };
        Near {
            p,
            rho: w.density_of_pressure(p),
            scale,
        }
    }

    /// rho(p_i + dp) of the particle `n` ([`TaitNear::near`]).
    #[inline(always)]
    pub fn density(&self, n: &Near, dp: f64) -> f64 {
        let eps = dp * n.scale;
        match &self.coef {
            // (NaN fails the test.)
            Some(c) if eps.abs() <= EPS_MAX => {
                let mut s = c[TERMS - 1];
                for k in (0..TERMS - 1).rev() {
                    s = s * eps + c[k];
                }
                n.rho + n.rho * (s * eps)
            }
            _ => self.water.density_of_pressure(n.p + dp),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_is_the_inverse_to_a_few_ulps_and_falls_back_elsewhere() {
        for (gamma, c0, pb) in [(7.0, 40.0, 0.0), (7.0, 12.0, 250.0), (1.0, 30.0, 0.0)] {
            let w = WaterEos {
                eos: Eos::Tait,
                c0,
                gamma,
                p_background: pb,
            };
            let t = TaitNear::new(&w);
            let b = TAIT_RHO0 * c0 * c0 / gamma;
            for p in [-0.5 * b, -1000.0, 0.0, 9810.0, 3.0 * b] {
                let n = t.near(p);
                for f in [-0.2, -0.015, -1e-3, 0.0, 1e-5, 0.01, 0.0156, 0.0625, 0.2] {
                    let dp = f * b;
                    let want = w.density_of_pressure(p + dp);
                    let got = t.density(&n, dp);
                    assert!(
                        (got - want).abs() <= 8.0 * f64::EPSILON * want.abs(),
                        "gamma {gamma} p {p} dp {dp}: {got} vs {want}"
                    );
                }
            }
        }
        // Below the vacuum (a_i <= 0) and Morris' equation: the literal routine.
        let w = WaterEos {
            eos: Eos::Tait,
            c0: 10.0,
            gamma: 7.0,
            p_background: 0.0,
        };
        let t = TaitNear::new(&w);
        let b = TAIT_RHO0 * 100.0 / 7.0;
        let n = t.near(-2.0 * b);
        assert_eq!(t.density(&n, 10.0), w.density_of_pressure(-2.0 * b + 10.0));
        let m = WaterEos {
            eos: Eos::Morris,
            ..w
        };
        let t = TaitNear::new(&m);
        let n = t.near(500.0);
        assert_eq!(t.density(&n, 7.0), m.density_of_pressure(507.0));
    }
}
