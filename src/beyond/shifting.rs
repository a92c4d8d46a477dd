//! Ports no original routine: particle shifting: the real particles moved a little towards
//! even spacing.
//!
//! Not in either original. Sun, Colagrossi, Marrone & Zhang (2017), "The delta-plus-SPH
//! model: simple procedures for a further improvement of the SPH scheme", Comput.
//! Methods Appl. Mech. Engrg. 315:25-49, Eq. (29): after each step every real particle
//! is moved by
//!
//! ```text
//! dr_i = - A (2h)^2 sum_j [1 + R (W_ij / W(dx))^n] dW_ij/dx_i  m_j/rho_j,   R = 0.2, n = 4
//! ```
//!
//! (their A = CFL Ma; here `sph.shifting`), which pushes a particle away from where its
//! neighbours crowd, wall particles included: a particle that the flow drives into a
//! wall or into a pair is moved back to the lattice spacing. The velocity is carried to
//! the new position by its Taylor expansion, v_i += (grad v)_i . dr_i with
//! (grad v)_i = sum_j m_j/rho_j (v_j - v_i) dW_ij/dx_i (Lind et al. 2012, J. Comput.
//! Phys. 231:1499, Sec. 3.3; Sun et al. 2017 correct likewise); without it a shifted
//! particle takes its velocity across the streamlines. The shift is capped at 0.05 h a
//! step.
//!
//! Input: the state, the pairs, A. Output: the positions of the real particles.

use crate::direct_find::Pairs;
use crate::kernel::{kernel, SmoothingKernel};
use crate::particles::Particles;

/// R and n of Sun et al. (2017).
pub const R: f64 = 0.2;
pub const N: i32 = 4;
/// The largest shift of a step, in smoothing lengths.
pub const MAX_SHIFT_H: f64 = 0.05;

/// Shift the real particles of `geom` (see the module doc); `dx` is the lattice spacing.
/// Returns the velocity change (grad v) . dr of each real particle, which the step adds
/// to the velocity it integrates.
pub fn shifting<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    k: &SmoothingKernel,
    a: f64,
    dx: f64,
) -> Vec<[f64; D]> {
    let (hsml, mass, rho) = (geom.hsml.clone(), geom.mass.clone(), geom.rho.clone());
    let weights = |n: usize, i: usize, j: usize| {
        let h = 0.5 * (hsml[i] + hsml[j]);
        let mut at_dx = [0.0; D];
        at_dx[0] = dx;
        let w_dx = kernel::<D>(dx, at_dx, h, k).0;
        let f = 1.0 + R * (ia.w[n] / w_dx).powi(N);
        (f, [mass[j], rho[j]], [mass[i], rho[i]])
    };
    displace(geom, ia, weights, |i, sum| shift_of(hsml[i], a, sum))
}

/// Move each real particle i by `step(i, s_i)`, where s_i = sum_j f_ij (a_ij / b_ij)
/// dW_ij/dx_i over its pairs, `weights(n, i, j) = (f_ij, [a_ij, b_ij], [a_ji, b_ji])`
/// of pair n (a quotient, so that the shifting's sums keep their rounding); returns
/// (grad v)_i . dr_i, with (grad v)_i = sum_j m_j/rho_j (v_j - v_i) dW_ij/dx_i. The
/// shifting above and the transport velocity of [`crate::beyond::transport_velocity`].
pub fn displace<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    weights: impl Fn(usize, usize, usize) -> (f64, [f64; 2], [f64; 2]),
    step: impl Fn(usize, [f64; D]) -> [f64; D],
) -> Vec<[f64; D]> {
    let nrp = geom.nrp;
    let mut sum = vec![[0.0; D]; nrp];
    // grad_v[i][a][b] = d v_a / d x_b at particle i.
    let mut grad_v = vec![[[0.0; D]; D]; nrp];
    let mut dv = vec![[0.0; D]; nrp];
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        let (f, w_ij, w_ji) = weights(n, i, j);
        for a in 0..D {
            let v_ji = geom.v[j][a] - geom.v[i][a];
            for b in 0..D {
                if i < nrp {
                    grad_v[i][a][b] += geom.mass[j] / geom.rho[j] * v_ji * ia.dwdx[n][b];
                }
                if j < nrp {
                    // dW_ji/dx_j = -dW_ij/dx_i and v_i - v_j = -v_ji.
                    grad_v[j][a][b] += geom.mass[i] / geom.rho[i] * v_ji * ia.dwdx[n][b];
                }
            }
        }
        for d in 0..D {
            let g = f * ia.dwdx[n][d];
            if i < nrp {
                sum[i][d] += g * w_ij[0] / w_ij[1];
            }
            if j < nrp {
                sum[j][d] -= g * w_ji[0] / w_ji[1];
            }
        }
    }
    for i in 0..nrp {
        let dr = step(i, sum[i]);
        for d in 0..D {
            geom.x[i][d] += dr[d];
        }
        dv[i] = carried(&grad_v[i], dr);
    }
    dv
}

/// A particle's shift dr = -A (2h)^2 `sum` (`sum` its sum over the pairs), capped at
/// [`MAX_SHIFT_H`] h.
pub fn shift_of<const D: usize>(h: f64, a: f64, sum: [f64; D]) -> [f64; D] {
    let mut dr: [f64; D] = std::array::from_fn(|d| -a * 4.0 * h * h * sum[d]);
    let len = dr.iter().map(|v| v * v).sum::<f64>().sqrt();
    if len > MAX_SHIFT_H * h {
        for v in dr.iter_mut() {
            *v *= MAX_SHIFT_H * h / len;
        }
    }
    dr
}

/// The velocity the shift `dr` carries: (grad v) . dr, `grad_v[a][b]` = d v_a / d x_b.
pub fn carried<const D: usize>(grad_v: &[[f64; D]; D], dr: [f64; D]) -> [f64; D] {
    let mut dv = [0.0; D];
    for a in 0..D {
        for b in 0..D {
            dv[a] += grad_v[a][b] * dr[b];
        }
    }
    dv
}
