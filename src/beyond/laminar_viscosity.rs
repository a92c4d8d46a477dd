//! Ports no original routine: Morris, Fox & Zhu (1997) laminar viscosity.
//!
//! Not in either original, whose viscous term is the deviator form of SPHM paper
//! Eqs. (23)-(24) (a second derivative taken as two first ones, [`crate::internal_force`]).
//! Morris, Fox & Zhu, "Modeling low Reynolds number incompressible flows using SPH",
//! J. Comput. Phys. 136:214-226 (1997), Eq. (8), approximate (1/rho) div(eta grad v) with
//! one derivative of the kernel:
//!
//! ```text
//! dv_i/dt += sum_j m_j (eta_i + eta_j) (x_ij . dW_ij) / (rho_i rho_j (r_ij^2 + 0.01 h_ij^2)) v_ij
//! de_i/dt -= 1/2 sum_j m_j (eta_i + eta_j) (x_ij . dW_ij) / (rho_i rho_j (r_ij^2 + 0.01 h_ij^2)) |v_ij|^2
//! ```
//!
//! with x_ij = x_i - x_j, v_ij = v_i - v_j (the energy term makes each pair conserve
//! energy: the work its forces do is heat). The same form is the viscous term of Adami,
//! Hu & Adams (2012, 2013) and of PySPH's cavity. `sph.visc_form = 2`.
//!
//! Input: the state, eta and the pairs. Output: dv/dt and de/dt of every particle.

use crate::direct_find::Pairs;
use crate::particles::{dot, sub, Particles};

/// Viscous dv/dt and de/dt of every particle (see the module doc).
pub fn laminar_viscosity<const D: usize>(
    geom: &Particles<D>,
    eta: &[f64],
    ia: &Pairs<D>,
) -> (Vec<[f64; D]>, Vec<f64>) {
    let tnp = geom.tnp();
    let mut dvdt = vec![[0.0; D]; tnp];
    let mut dedt = vec![0.0; tnp];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let x_ij = sub(geom.x[i], geom.x[j]);
        let v_ij = sub(geom.v[i], geom.v[j]);
        let h = 0.5 * (geom.hsml[i] + geom.hsml[j]);
        let r2 = dot(x_ij, x_ij);
        let f = (eta[i] + eta[j]) * dot(x_ij, ia.dwdx[k])
            / (geom.rho[i] * geom.rho[j] * (r2 + 0.01 * h * h));
        let heat = -0.5 * f * dot(v_ij, v_ij);
        for d in 0..D {
            dvdt[i][d] += geom.mass[j] * f * v_ij[d];
            dvdt[j][d] -= geom.mass[i] * f * v_ij[d];
        }
        dedt[i] += geom.mass[j] * heat;
        dedt[j] += geom.mass[i] * heat;
    }
    (dvdt, dedt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_slows_down_and_heats_up_conserving_momentum_and_energy() {
        let mut p = Particles::<2>::zeros(2, 0);
        p.x = vec![[0.0, 0.0], [1.0, 0.0]];
        p.v = vec![[0.0, 1.0], [0.0, -1.0]];
        p.mass = vec![1.0, 2.0];
        p.rho = vec![1.0, 1.0];
        p.hsml = vec![1.0, 1.0];
        let mut ia = Pairs::default();
        // dW/dx_i = W'(r) x_ij / r with W' < 0 and x_ij = (-1, 0): (+0.3, 0).
        ia.push(0, 1, 0.1, [0.3, 0.0]);
        let (dv, de) = laminar_viscosity(&p, &[1.0, 1.0], &ia);
        assert!(dv[0][1] < 0.0 && dv[1][1] > 0.0, "{dv:?}");
        let momentum = p.mass[0] * dv[0][1] + p.mass[1] * dv[1][1];
        assert!(momentum.abs() < 1e-15);
        let work = p.mass[0] * dot(p.v[0], dv[0]) + p.mass[1] * dot(p.v[1], dv[1]);
        let heat = p.mass[0] * de[0] + p.mass[1] * de[1];
        assert!(heat > 0.0 && (work + heat).abs() < 1e-14, "{work} {heat}");
    }
}
