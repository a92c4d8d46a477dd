//! Ports SPHM `utilities/summation_density.m` and Liu & Liu `density.f` (subroutine
//! `sum_density`, book Eq. 4.35). SPHM paper Sec. 4.1.1, **Eq. (22)**:
//!
//! Density by kernel summation, optionally normalised (CSPM).
//!
//! ```text
//! rho_i = sum_j m_j W_ij          (the sum includes j = i: m_i W(0, h_i))
//! ```
//!
//! With `sph.normalized_density` the result is divided by the kernel's own SPH integral
//! W_i = sum_j (m_j / rho_j) W_ij, with the densities of the previous step (Randles &
//! Libersky 1996, CSPM; not in the paper; Liu & Liu `nor_density`).
//!
//! Input: masses, smoothing lengths, the previous densities (CSPM only) and the pairs.
//! Output: `rho` of every particle, virtual ones included (both originals reset those).

use crate::direct_find::Pairs;
use crate::kernel::{kernel, SmoothingKernel};
use crate::particles::Particles;

/// Overwrite `flp.rho` of all particles (SPHM `flp = summation_density(geom, sph, flp, ia)`).
pub fn summation_density<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    k: &SmoothingKernel,
    normalized_density: bool,
) {
    let tnp = geom.tnp();
    // Self density of each particle, W(0, h_i) (SPHM's `sd`).
    let sd: Vec<f64> = (0..tnp)
        .map(|i| kernel::<D>(0.0, [0.0; D], geom.hsml[i], k).0)
        .collect();
    let mass = &geom.mass;
    // CSPM's denominator, from the densities the last step left.
    let mut w_i = vec![0.0; tnp];
    if normalized_density {
        for i in 0..tnp {
            w_i[i] = sd[i] * mass[i] / geom.rho[i];
        }
        for n in 0..ia.niap() {
            let (i, j) = (ia.i[n], ia.j[n]);
            w_i[i] += mass[j] / geom.rho[j] * ia.w[n];
            w_i[j] += mass[i] / geom.rho[i] * ia.w[n];
        }
    }
    let rho = &mut geom.rho;
    for i in 0..tnp {
        rho[i] = sd[i] * mass[i];
    }
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        rho[i] += mass[j] * ia.w[n];
        rho[j] += mass[i] * ia.w[n];
    }
    if normalized_density {
        for i in 0..tnp {
            rho[i] /= w_i[i];
        }
    }
}
