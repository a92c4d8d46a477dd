//! Ports SPHM `utilities/internal_force.m` and Liu & Liu `internal_force.f` (subroutine
//! `int_force`). SPHM paper:
//!
//! Internal forces: pressure gradient, viscous stress, and the energy they produce.
//!
//! - Sec. 4.3, **Eq. (24)** (with Eq. (6)): the deviator of the rate of deformation;
//! - Sec. 4.2, **Eq. (23)** (`part_approx = 2`) and its unnumbered second form
//!   (`part_approx = 1`, pressure factor (p_i + p_j)/(rho_i rho_j));
//! - Sec. 4.4 (the unnumbered SPH form of Eq. (18)): the energy equation, whose last term
//!   is the viscous entropy production:
//!
//! ```text
//! D'_ab,i   = 1/2 sum_j (m_j/rho_j) (v_a^ji dW_ij/dx_b + v_b^ji dW_ij/dx_a)
//!           - 1/3 delta_ab sum_j (m_j/rho_j) v^ji . dW_ij,          v^ji = v_j - v_i
//! dv_a,i/dt = - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) dW_ij/dx_a
//!             + 2 sum_j m_j (eta_i D'_ab,i/rho_i^2 + eta_j D'_ab,j/rho_j^2) dW_ij/dx_b
//! de_i/dt   = 1/2 sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) v^ij . dW_ij + 2 (eta_i/rho_i) D'_i : D'_i
//! ```
//!
//! (The paper's particle indices a, b are i, j here and its component indices i, j are
//! a, b; its mu is `eta`.) Between the deviator and the momentum equation the pressure
//! and sound speed are set from the equation of state ([`crate::eos`]), as SPHM does.
//!
//! Input: the state, eta and the pairs. Output: `int_dvdt`, `int_dedt`, and `p`, `c`.

use crate::direct_find::Pairs;
use crate::eos::eos;
use crate::parameters::{Flp, PartApprox, Sph};
use crate::particles::Particles;

/// What `internal_force` returns besides `flp` (SPHM `int_dvdt`, `int_dedt`).
#[derive(Clone, Debug, PartialEq)]
pub struct InternalForce<const D: usize> {
    /// `int_dvdt`: acceleration by the internal forces.
    pub dvdt: Vec<[f64; D]>,
    /// `int_dedt`: pressure work plus viscous entropy.
    pub dedt: Vec<f64>,
}

/// SPHM `[flp, sph, int_dedt, int_dvdt] = internal_force(geom, sph, flp, ia)`: sets
/// `geom.p`, `geom.c` from the EOS and returns the internal accelerations and de/dt.
pub fn internal_force<const D: usize>(
    geom: &mut Particles<D>,
    eta: &[f64],
    ia: &Pairs<D>,
    sph: &Sph,
    flp: &Flp,
    isothermal_sound_speed: bool,
) -> InternalForce<D> {
    let deformation = rate_of_deformation(geom, eta, ia, sph.visc);
    eos(geom, flp, isothermal_sound_speed);
    pressure_and_viscous_forces(geom, eta, ia, sph.part_approx, sph.visc, &deformation)
}

/// The deviator D' of the rate of deformation of every particle, Eq. (24), and the
/// viscous entropy 2 (eta_i/rho_i) D'_i : D'_i of Sec. 4.4 (zero without `visc`): the
/// first part of [`internal_force`].
#[derive(Clone, Debug, PartialEq)]
pub struct Deformation<const D: usize> {
    pub dev_d: Vec<[[f64; D]; D]>,
    pub viscous_entropy: Vec<f64>,
}

/// The first part of [`internal_force`]: the deviator of Eq. (24) when `visc`.
pub fn rate_of_deformation<const D: usize>(
    geom: &Particles<D>,
    eta: &[f64],
    ia: &Pairs<D>,
    visc: bool,
) -> Deformation<D> {
    let tnp = geom.tnp();
    // The deviator of the rate of deformation, Eq. (24), and the viscous entropy.
    let mut dev_d = vec![[[0.0; D]; D]; tnp];
    let mut viscous_entropy = vec![0.0; tnp];
    if visc {
        for k in 0..ia.niap() {
            let (i, j) = (ia.i[k], ia.j[k]);
            let dw = ia.dwdx[k];
            let v_ji: [f64; D] = std::array::from_fn(|d| geom.v[j][d] - geom.v[i][d]);
            let factor_i = geom.mass[i] / geom.rho[i];
            let factor_j = geom.mass[j] / geom.rho[j];
            for a in 0..D {
                for b in a..D {
                    let h_ab = if a != b {
                        1.0 / 2.0 * (v_ji[a] * dw[b] + v_ji[b] * dw[a])
                    } else {
                        // 2/3 v_a dW_a - 1/3 (the other components' v_c dW_c), grouped as
                        // SPHM writes each dimension.
                        let own = 2.0 / 3.0 * v_ji[a] * dw[a];
                        match D {
                            1 => own,
                            2 => own - 1.0 / 3.0 * v_ji[1 - a] * dw[1 - a],
                            _ => {
                                let (c1, c2) = ((a + 1) % 3, (a + 2) % 3);
                                let (c1, c2) = (c1.min(c2), c1.max(c2));
                                own - 1.0 / 3.0 * (v_ji[c1] * dw[c1] + v_ji[c2] * dw[c2])
                            }
                        }
                    };
                    dev_d[i][a][b] += factor_j * h_ab;
                    dev_d[j][a][b] += factor_i * h_ab;
                }
            }
        }
        for i in 0..tnp {
            for a in 0..D {
                for b in 0..a {
                    dev_d[i][a][b] = dev_d[i][b][a];
                }
            }
            viscous_entropy[i] = 2.0 * (eta[i] / geom.rho[i]) * double_dot(&dev_d[i]);
        }
    }
    Deformation {
        dev_d,
        viscous_entropy,
    }
}

/// The last part of [`internal_force`], after the equation of state: Eq. (23) with the
/// viscous stress of `deformation` when `visc`, and de/dt of Sec. 4.4.
pub fn pressure_and_viscous_forces<const D: usize>(
    geom: &Particles<D>,
    eta: &[f64],
    ia: &Pairs<D>,
    part_approx: PartApprox,
    visc: bool,
    deformation: &Deformation<D>,
) -> InternalForce<D> {
    let tnp = geom.tnp();
    let (dev_d, viscous_entropy) = (&deformation.dev_d, &deformation.viscous_entropy);
    // Eq. (23): pressure and viscous forces, and the pressure work of Sec. 4.4.
    let mut int_dvdt = vec![[0.0; D]; tnp];
    let mut p_work = vec![0.0; tnp];
    let (p, rho, mass) = (&geom.p, &geom.rho, &geom.mass);
    // eta D'_ab of a particle, over rho^2 in Eq. (23) (part_approx = 2).
    let stress = |i: usize, a: usize, b: usize| match part_approx {
        PartApprox::SumOverProduct => eta[i] * dev_d[i][a][b],
        PartApprox::SumOfRatios => eta[i] * dev_d[i][a][b] / (rho[i] * rho[i]),
    };
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let dw = ia.dwdx[k];
        // The pressure factor, and 1/(rho_i rho_j) of the second form (part_approx = 1).
        let (p_ij, rho_ij) = match part_approx {
            PartApprox::SumOverProduct => (p[i] + p[j], 1.0 / (rho[i] * rho[j])),
            PartApprox::SumOfRatios => (p[i] / (rho[i] * rho[i]) + p[j] / (rho[j] * rho[j]), 1.0),
        };
        let mut p_work_part = 0.0;
        for d in 0..D {
            let mut eom_forces = -p_ij * dw[d];
            p_work_part += (geom.v[j][d] - geom.v[i][d]) * eom_forces;
            if visc {
                for b in 0..D {
                    eom_forces += 2.0 * (stress(i, d, b) + stress(j, d, b)) * dw[b];
                }
            }
            match part_approx {
                PartApprox::SumOverProduct => {
                    int_dvdt[i][d] += mass[j] * rho_ij * eom_forces;
                    int_dvdt[j][d] -= mass[i] * rho_ij * eom_forces;
                }
                PartApprox::SumOfRatios => {
                    int_dvdt[i][d] += mass[j] * eom_forces;
                    int_dvdt[j][d] -= mass[i] * eom_forces;
                }
            }
        }
        match part_approx {
            PartApprox::SumOverProduct => {
                p_work[i] += 0.5 * mass[j] * rho_ij * p_work_part;
                p_work[j] += 0.5 * mass[i] * rho_ij * p_work_part;
            }
            PartApprox::SumOfRatios => {
                p_work[i] += 0.5 * mass[j] * p_work_part;
                p_work[j] += 0.5 * mass[i] * p_work_part;
            }
        }
    }
    let int_dedt = (0..tnp).map(|i| p_work[i] + viscous_entropy[i]).collect();
    InternalForce {
        dvdt: int_dvdt,
        dedt: int_dedt,
    }
}

/// D' : D' = sum_ab D'_ab^2, summed as SPHM sums it: 2D xx^2 + 2 xy^2 + yy^2, 3D
/// xx^2 + yy^2 + zz^2 + 2 (xy^2 + xz^2 + yz^2).
fn double_dot<const D: usize>(t: &[[f64; D]; D]) -> f64 {
    let sq = |a: usize, b: usize| t[a][b] * t[a][b];
    match D {
        1 => sq(0, 0),
        2 => sq(0, 0) + 2.0 * sq(0, 1) + sq(1, 1),
        _ => sq(0, 0) + sq(1, 1) + sq(2, 2) + 2.0 * (sq(0, 1) + sq(0, 2) + sq(1, 2)),
    }
}
