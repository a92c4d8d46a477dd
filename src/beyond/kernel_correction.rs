//! Ports no original routine: kernel-gradient correction: the pairs' kernel gradients made
//! exact for linear fields.
//!
//! Not in either original, nor in the SPHM paper (its Sec. 4.2 has the CSPM density, the
//! same idea for W itself). Bonet & Lok (1999), "Variational and momentum preservation
//! aspects of Smooth Particle Hydrodynamic formulations", Comput. Methods Appl. Mech.
//! Engrg. 180:97-115, Sec. 3.2 (and Randles & Libersky 1996): on a lattice the SPH
//! gradient of a linear field is off by the factor of the lattice sum (the cubic spline
//! at h = 1.2 dx in 2D: 0.991), which is what makes a column of water at rest carry
//! about 1 % too much pressure at depth. With
//!
//! ```text
//! M_i = sum_j V_j  dW_ij/dx_i (x) (x_j - x_i),   V_j = m_j / rho_j,   L_i = M_i^-1
//! ```
//!
//! the corrected gradient L_i dW_ij/dx_i gives sum_j V_j (f_j - f_i) L_i dW_ij/dx_i =
//! grad f for every linear f. The pair's gradient is replaced by
//!
//! ```text
//! dW~_ij = (L_i + L_j) / 2  dW_ij      (both real)
//! dW~_ij = L_r dW_ij                   (r the real one of a real-virtual pair)
//! ```
//!
//! so it stays antisymmetric in i and j (dW~_ji = -dW~_ij) and the pair forces built on
//! it conserve linear momentum (Bonet & Lok, Sec. 3.3). A particle whose M_i is not
//! far from the identity (a particle on a free surface, or alone) takes L_i blended towards
//! I ([`inverse_or_identity`]): there the sum's deficit is the surface's, not the
//! lattice's, and its inverse would amplify it.
//!
//! Input: the state (m, rho after the density pass and the dummy walls), the pairs.
//! Output: the pairs' `dwdx` corrected in place; their W unchanged.

use crate::direct_find::Pairs;
use crate::particles::Particles;

/// det(M)^(1/D) at and below which a particle keeps L = I (see [`inverse_or_identity`]).
pub const G_NONE: f64 = 0.7;
/// det(M)^(1/D) from which on a particle takes L = M^-1.
pub const G_FULL: f64 = 0.95;

/// Correct the kernel gradients of `ia` on the state `geom` (see the module doc).
pub fn kernel_correction<const D: usize>(geom: &Particles<D>, ia: &mut Pairs<D>) {
    let nrp = geom.nrp;
    let l = correction_matrices(geom, ia);
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let c = match (i < nrp, j < nrp) {
            (true, true) => {
                let mut c = [[0.0; D]; D];
                for a in 0..D {
                    for b in 0..D {
                        c[a][b] = 0.5 * (l[i][a][b] + l[j][a][b]);
                    }
                }
                c
            }
            (true, false) => l[i],
            (false, true) => l[j],
            (false, false) => continue,
        };
        let g = ia.dwdx[k];
        for a in 0..D {
            ia.dwdx[k][a] = (0..D).map(|b| c[a][b] * g[b]).sum();
        }
    }
}

/// L_i of every particle (rows of `geom`): M_i of the module doc, inverted by
/// [`inverse_or_identity`].
pub fn correction_matrices<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
) -> Vec<[[f64; D]; D]> {
    let mut m = vec![[[0.0; D]; D]; geom.tnp()];
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let (v_i, v_j) = (geom.mass[i] / geom.rho[i], geom.mass[j] / geom.rho[j]);
        // dW_ji/dx_j = -dW_ij/dx_i and x_i - x_j = -(x_j - x_i): both particles add
        // V_other dW_ij (x) (x_j - x_i).
        for a in 0..D {
            for b in 0..D {
                let t = ia.dwdx[k][a] * (geom.x[j][b] - geom.x[i][b]);
                m[i][a][b] += v_j * t;
                m[j][a][b] += v_i * t;
            }
        }
    }
    m.iter().map(inverse_or_identity).collect()
}

/// M^-1 of a 1x1, 2x2 or 3x3 matrix (by its adjugate), blended towards I where the
/// particle's support is incomplete: with g = det(M)^(1/D) (1 on a full lattice, about
/// 0.7 on a flat free surface in 2D), L = I + s (M^-1 - I), s = 0 for g <= [`G_NONE`]
/// rising linearly to 1 at g >= [`G_FULL`].
pub fn inverse_or_identity<const D: usize>(m: &[[f64; D]; D]) -> [[f64; D]; D] {
    let mut identity = [[0.0; D]; D];
    for (a, row) in identity.iter_mut().enumerate() {
        row[a] = 1.0;
    }
    // Cofactor C_ab of the 3x3 (or 2x2, 1x1) matrix, read with wrapped indices.
    let at = |a: usize, b: usize| m[a % D][b % D];
    let cof = |a: usize, b: usize| match D {
        1 => 1.0,
        2 => {
            let sign = if (a + b).is_multiple_of(2) { 1.0 } else { -1.0 };
            sign * at(1 - a, 1 - b)
        }
        _ => at(a + 1, b + 1) * at(a + 2, b + 2) - at(a + 1, b + 2) * at(a + 2, b + 1),
    };
    let det: f64 = (0..D).map(|b| m[0][b] * cof(0, b)).sum();
    let g = if det > 0.0 {
        det.powf(1.0 / D as f64)
    } else {
        0.0
    };
    let s = ((g - G_NONE) / (G_FULL - G_NONE)).clamp(0.0, 1.0);
    if s.is_nan() || s <= 0.0 {
        return identity;
    }
    let mut inv = identity;
    for (a, row) in inv.iter_mut().enumerate() {
        for (b, x) in row.iter_mut().enumerate() {
            *x += s * (cof(b, a) / det - *x);
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverses_of_small_matrices() {
        let m2 = [[2.0, 1.0], [1.0, 3.0]];
        let i2 = inverse_or_identity(&m2);
        let m3 = [[2.0, 0.5, 0.1], [0.5, 3.0, 0.2], [0.1, 0.2, 1.5]];
        let i3 = inverse_or_identity(&m3);
        for a in 0..2 {
            for b in 0..2 {
                let p: f64 = (0..2).map(|c| m2[a][c] * i2[c][b]).sum();
                assert!((p - f64::from(u8::from(a == b))).abs() < 1e-15, "{p}");
            }
        }
        for a in 0..3 {
            for b in 0..3 {
                let p: f64 = (0..3).map(|c| m3[a][c] * i3[c][b]).sum();
                assert!((p - f64::from(u8::from(a == b))).abs() < 1e-15, "{p}");
            }
        }
        assert_eq!(inverse_or_identity(&[[4.0]]), [[0.25]]);
        assert_eq!(
            inverse_or_identity(&[[0.1, 0.0], [0.0, 0.1]]),
            [[1.0, 0.0], [0.0, 1.0]]
        );
        // Halfway between G_NONE and G_FULL: halfway between I and M^-1.
        let g = 0.5 * (G_NONE + G_FULL);
        let half = inverse_or_identity(&[[g]]);
        assert!((half[0][0] - (1.0 + 0.5 * (1.0 / g - 1.0))).abs() < 1e-15);
    }
}
