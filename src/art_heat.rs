//! Ports SPHM `utilities/artificial_heat.m` and Liu & Liu `art_heat.f` (subroutine
//! `art_heat`, book Eq. 4.74). SPHM paper Sec. 5.2 (unnumbered): the heat H_i added to
//! de_i/dt is a sum over the pairs of q_ij / rho_ij (e_i - e_j) x_ij . dW_ij /
//! (|x_ij|^2 + 0.01 h_ij^2). (The paper prints x^{ba}, i.e. x_j - x_i, which with
//! e_i - e_j makes heat flow from cold to hot: anti-diffusive. Both codes use x_ij.)
//! The two originals differ in q (`quirks.art_heat_form`):
//!
//! Artificial heat conduction (Noh 1987; Fulk 1994; Monaghan 1995).
//!
//! - `sphm`: q_i = alpha h_i rho_i c_i |div v_i| + beta h_i^2 rho_i (div v_i)^2, and
//!   H_i = sum_j 2 q_ij / rho_ij (...), with no m_j: H_i has the wrong dimension;
//! - `liu`:  mu_i = g1 h_i c_i + g2 h_i^2 (|div v_i| - div v_i), and
//!   H_i = 2 sum_j m_j mu_ij / (rho_ij (|x_ij|^2 + 0.01 h_ij^2)) x_ij . dW_ij (e_i - e_j).
//!
//! alpha = g1 and beta = g2 are `sph.heat_alpha`, `sph.heat_beta` (0.1 and 1.0 in both
//! originals, where they are constants).
//!
//! Input: the state (with the smoothing lengths `hsml_update` has just set) and the
//! pairs. Output: `art_heat` of every particle.

use crate::art_visc::SINGULARITY_FACTOR;
use crate::direct_find::Pairs;
use crate::parameters::ArtHeatForm;
use crate::particles::{dot, sub, Particles};
use crate::velocity_divergence::velocity_divergence;

/// SPHM `art_heat = artificial_heat(geom, sph, flp, ia)`.
pub fn art_heat<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    alpha: f64,
    beta: f64,
    form: ArtHeatForm,
) -> Vec<f64> {
    let div_v = velocity_divergence(geom, ia);
    let (hsml, rho, c, e, mass) = (&geom.hsml, &geom.rho, &geom.c, &geom.e, &geom.mass);
    // SPHM's q_i, or Liu & Liu's mu_i.
    let q = |i: usize| {
        let h = hsml[i];
        match form {
            ArtHeatForm::Sphm => {
                alpha * h * rho[i] * c[i] * div_v[i].abs()
                    + beta * (h * h) * rho[i] * (div_v[i] * div_v[i])
            }
            ArtHeatForm::Liu => alpha * h * c[i] + beta * (h * h) * (div_v[i].abs() - div_v[i]),
        }
    };
    let mut art_heat = vec![0.0; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let hsml_ij = (hsml[i] + hsml[j]) / 2.0;
        let rho_ij = (rho[i] + rho[j]) / 2.0;
        let x_ij = sub(geom.x[i], geom.x[j]);
        let r_ij_sq = dot(x_ij, x_ij);
        let x_ij_dot_dw_ijdx = dot(x_ij, ia.dwdx[k]);
        let den = r_ij_sq + SINGULARITY_FACTOR * (hsml_ij * hsml_ij);
        match form {
            ArtHeatForm::Sphm => {
                let q_ij = (q(i) + q(j)) / 2.0;
                let h = 2.0 * q_ij / rho_ij * 1.0 / den * x_ij_dot_dw_ijdx;
                art_heat[i] += h * (e[i] - e[j]);
                art_heat[j] += h * (e[j] - e[i]);
            }
            ArtHeatForm::Liu => {
                let mu_ij = 0.5 * (q(i) + q(j));
                let h = mu_ij / (rho_ij * den) * x_ij_dot_dw_ijdx;
                art_heat[i] += mass[j] * h * (e[i] - e[j]);
                art_heat[j] += mass[i] * h * (e[j] - e[i]);
            }
        }
    }
    if form == ArtHeatForm::Liu {
        for a in art_heat.iter_mut() {
            *a *= 2.0;
        }
    }
    art_heat
}
