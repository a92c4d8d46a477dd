//! Ports no original routine: the artificial conductivity of Price (2008).
//!
//! Not in either original (both have the artificial heat of Sec. 5.2, `crate::art_heat`,
//! which is driven by the velocity divergence and so stays off at a contact, where the
//! velocity is uniform). D. J. Price (2008), "Modelling discontinuities and
//! Kelvin-Helmholtz instabilities in SPH", J. Comput. Phys. 227:10040-10057, Sec. 3.1,
//! Eqs. (28) and (33): a dissipative term in the energy equation that smooths the jump of
//! the specific internal energy at a contact discontinuity, where the pressure must stay
//! continuous,
//!
//! ```text
//! (de_i/dt)_cond = sum_j m_j / rho_ij  alpha_u v_sig,ij (e_i - e_j)  e_ij . dW_ij/dx_i
//! v_sig,ij = sqrt(|p_i - p_j| / rho_ij),   rho_ij = (rho_i + rho_j)/2,   e_ij = x_ij/|x_ij|
//! ```
//!
//! (e_ij . dW_ij/dx_i = dW/dr < 0: heat flows from the hotter particle to the colder;
//! the pair's two terms are equal and opposite in m de/dt, so the total energy is
//! kept). alpha_u = `sph.conductivity` (Price: 1).
//!
//! Input: the state (rho, p, e after the internal force) and the pairs. Output: the
//! conduction's de/dt of every particle.

use crate::direct_find::Pairs;
use crate::particles::{dot, norm, sub, Particles};

/// The conduction's de/dt of every particle (see the module doc).
pub fn artificial_conductivity<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    alpha_u: f64,
) -> Vec<f64> {
    let (rho, p, e, mass) = (&geom.rho, &geom.p, &geom.e, &geom.mass);
    let mut dedt = vec![0.0; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let x_ij = sub(geom.x[i], geom.x[j]);
        let r = norm(x_ij);
        if r == 0.0 {
            continue;
        }
        let rho_ij = 0.5 * (rho[i] + rho[j]);
        let v_sig = ((p[i] - p[j]).abs() / rho_ij).sqrt();
        let dw_dr = dot(x_ij, ia.dwdx[k]) / r;
        let f = alpha_u * v_sig * (e[i] - e[j]) * dw_dr / rho_ij;
        dedt[i] += mass[j] * f;
        dedt[j] -= mass[i] * f;
    }
    dedt
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two particles at different pressures and energies: heat flows from the hot one to
    /// the cold one, m de/dt sums to zero; at equal pressures nothing flows.
    #[test]
    fn heat_flows_downhill_and_energy_is_kept() {
        let mut p = Particles::<1>::zeros(2, 0);
        p.x = vec![[0.0], [0.01]];
        p.mass = vec![1.0, 2.0];
        p.rho = vec![1.0, 0.5];
        p.p = vec![1.0, 0.5];
        p.e = vec![2.5, 1.0];
        let mut ia = Pairs::default();
        // dW/dx_i for x_ij = -0.01: dW/dr < 0 times x_ij / r = -1.
        ia.push(0, 1, 1.0, [3.0]);
        let d = artificial_conductivity(&p, &ia, 1.0);
        assert!(d[0] < 0.0 && d[1] > 0.0, "{d:?}");
        assert!((p.mass[0] * d[0] + p.mass[1] * d[1]).abs() < 1e-14);
        let v_sig = (0.5f64 / 0.75).sqrt();
        assert!((d[0] - 2.0 * v_sig * 1.5 * -3.0 / 0.75).abs() < 1e-12);
        p.p = vec![1.0, 1.0];
        assert_eq!(artificial_conductivity(&p, &ia, 1.0), vec![0.0, 0.0]);
    }
}
