//! Ports SPHM `utilities/artificial_viscosity.m` and Liu & Liu `art_visc.f` (subroutine
//! `art_visc`, book Eqs. 4.62 and 4.66). SPHM paper Sec. 5.1 (unnumbered):
//!
//! Monaghan's artificial viscosity.
//!
//! ```text
//! Pi_ij  = (-alpha c_ij phi_ij + beta phi_ij^2) / rho_ij   if v_ij . x_ij < 0, else 0
//! phi_ij = h_ij v_ij . x_ij / (|x_ij|^2 + (0.1 h_ij)^2)
//! ```
//!
//! with c_ij, rho_ij, h_ij the pair means; dv_i/dt -= m_j Pi_ij dW_ij/dx_i (and += m_i
//! Pi_ij dW_ij/dx_i for j), de_i/dt += 1/2 m_j Pi_ij v_ij . dW_ij (not in the paper).
//!
//! Input: the state and the pairs. Output: `art_dvdt`, `art_visc` (the energy term) and
//! `max_phi_ij`, the largest phi_ij of all pairs, which the adaptive time step reads
//! (Sec. 5.4.1).

use crate::direct_find::Pairs;
use crate::particles::{dot, sub, Particles};

/// (0.1 h_ij)^2 / h_ij^2 in phi_ij: keeps it finite when two particles meet.
pub const SINGULARITY_FACTOR: f64 = 0.01;

/// What `artificial_viscosity` returns (SPHM `art_dvdt`, `art_visc`, `max_phi_ij`).
#[derive(Clone, Debug, PartialEq)]
pub struct ArtVisc<const D: usize> {
    /// `art_dvdt`.
    pub dvdt: Vec<[f64; D]>,
    /// `art_visc`: the energy term.
    pub dedt: Vec<f64>,
    /// `max_phi_ij` (0 without pairs).
    pub max_phi: f64,
}

/// SPHM `[art_dvdt, art_visc, max_phi_ij] = artificial_viscosity(geom, sph, flp, ia)`.
pub fn art_visc<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    alpha: f64,
    beta: f64,
) -> ArtVisc<D> {
    let tnp = geom.tnp();
    let mut art_dvdt = vec![[0.0; D]; tnp];
    let mut art_visc = vec![0.0; tnp];
    let mut max_phi_ij = f64::NEG_INFINITY;
    let mass = &geom.mass;
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let x_ij = sub(geom.x[i], geom.x[j]);
        let v_ij = sub(geom.v[i], geom.v[j]);
        let v_ij_dot_x_ij = dot(v_ij, x_ij);
        let hsml_ij = (geom.hsml[i] + geom.hsml[j]) / 2.0;
        let r_ij_sq = dot(x_ij, x_ij); // norm(x_ij)^2
        let phi_ij =
            (hsml_ij * v_ij_dot_x_ij) / (r_ij_sq + SINGULARITY_FACTOR * (hsml_ij * hsml_ij));
        max_phi_ij = max_phi_ij.max(phi_ij);
        if v_ij_dot_x_ij < 0.0 {
            let c_ij = (geom.c[i] + geom.c[j]) / 2.0;
            let rho_ij = (geom.rho[i] + geom.rho[j]) / 2.0;
            let pi_ij = (-alpha * c_ij * phi_ij + beta * (phi_ij * phi_ij)) / rho_ij;
            let dw = ia.dwdx[k];
            for d in 0..D {
                art_dvdt[i][d] -= pi_ij * mass[j] * dw[d];
                art_dvdt[j][d] += pi_ij * mass[i] * dw[d];
            }
            let v_ij_dot_dw_ijdx = dot(v_ij, dw);
            art_visc[i] += 0.5 * pi_ij * mass[j] * v_ij_dot_dw_ijdx;
            art_visc[j] += 0.5 * pi_ij * mass[i] * v_ij_dot_dw_ijdx;
        }
    }
    ArtVisc {
        dvdt: art_dvdt,
        dedt: art_visc,
        max_phi: if ia.niap() == 0 { 0.0 } else { max_phi_ij },
    }
}
