//! Ports no original routine: the cavity's momentum pass (2D, p_i/rho_i^2 + p_j/rho_j^2,
//! viscous, artificial viscosity) in explicit 256-bit lanes, for CPUs with AVX2: four
//! partners' records transposed into registers, the pair term four pairs to an instruction.
//! The same operations in the same order as the generic lanes of
//! [`super::parts::run_lanes`] (no multiply-add), so the same bits.

use super::parts::PairView;
use std::arch::x86_64::*;

/// Rows `r0..r1` of the momentum pass into `buf` (particles `base..`, 3 numbers each),
/// with each particle's record of 16 numbers: x, v, p/rho^2, 1/rho, rho, c, h, m,
/// 2 eta D'/rho^2 (xx, xy, yy).
///
/// # Safety
/// The CPU must have AVX2 (the caller checks `is_x86_feature_detected!`).
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
pub unsafe fn momentum_rows_2d(
    v: PairView,
    r0: usize,
    r1: usize,
    base: usize,
    buf: &mut [f64],
    recs: &[[f64; 16]],
    alpha: f64,
    beta: f64,
) {
    let half = _mm256_set1_pd(0.5);
    let tiny = _mm256_set1_pd(0.01);
    let va = _mm256_set1_pd(alpha);
    let vb = _mm256_set1_pd(beta);
    let zero = _mm256_setzero_pd();
    let sign = _mm256_set1_pd(-0.0);
    for i in r0..r1 {
        let ri = &recs[i];
        let (xi0, xi1) = (_mm256_set1_pd(ri[0]), _mm256_set1_pd(ri[1]));
        let (vi0, vi1) = (_mm256_set1_pd(ri[2]), _mm256_set1_pd(ri[3]));
        let (pfi, rhoi, ci) = (
            _mm256_set1_pd(ri[4]),
            _mm256_set1_pd(ri[6]),
            _mm256_set1_pd(ri[7]),
        );
        let (hi, mi) = (_mm256_set1_pd(ri[8]), _mm256_set1_pd(ri[9]));
        let (sxx, sxy, syy) = (
            _mm256_set1_pd(ri[10]),
            _mm256_set1_pd(ri[11]),
            _mm256_set1_pd(ri[12]),
        );
        let mut acc = [zero; 3];
        let k0 = v.start[i];
        let n = v.len[i] as usize;
        let (js, fs) = (&v.j[k0..k0 + n], &v.f[k0..k0 + n]);
        let mut k = 0;
        while k < n {
            let m = (n - k).min(4);
            let mut jl = [i; 4];
            let mut fl = [0.0; 4];
            for l in 0..m {
                jl[l] = js[k + l] as usize;
                fl[l] = fs[k + l];
            }
            let rec = jl.map(|j| &recs[j]);
            let [xj0, xj1, vj0, vj1] = transposed(&rec, 0);
            let [pfj, _irj, rhoj, cj_] = transposed(&rec, 1);
            let [hj, mj, sjxx, sjxy] = transposed(&rec, 2);
            let sjyy = _mm256_set_pd(rec[3][12], rec[2][12], rec[1][12], rec[0][12]);
            let f = _mm256_loadu_pd(fl.as_ptr());
            let dx0 = _mm256_sub_pd(xi0, xj0);
            let dx1 = _mm256_sub_pd(xi1, xj1);
            let dw0 = _mm256_mul_pd(f, dx0);
            let dw1 = _mm256_mul_pd(f, dx1);
            let vij0 = _mm256_sub_pd(vi0, vj0);
            let vij1 = _mm256_sub_pd(vi1, vj1);
            let vdw = _mm256_add_pd(_mm256_mul_pd(vij0, dw0), _mm256_mul_pd(vij1, dw1));
            let mut gp = _mm256_add_pd(pfi, pfj);
            // Artificial viscosity.
            let vx = _mm256_add_pd(_mm256_mul_pd(vij0, dx0), _mm256_mul_pd(vij1, dx1));
            let r2 = _mm256_add_pd(_mm256_mul_pd(dx0, dx0), _mm256_mul_pd(dx1, dx1));
            let hij = _mm256_mul_pd(half, _mm256_add_pd(hi, hj));
            let den = _mm256_add_pd(r2, _mm256_mul_pd(tiny, _mm256_mul_pd(hij, hij)));
            let phi = _mm256_div_pd(_mm256_mul_pd(hij, vx), den);
            let cij = _mm256_mul_pd(half, _mm256_add_pd(ci, cj_));
            let rhoij = _mm256_mul_pd(half, _mm256_add_pd(rhoi, rhoj));
            let pi = _mm256_div_pd(
                _mm256_mul_pd(
                    _mm256_sub_pd(_mm256_mul_pd(vb, phi), _mm256_mul_pd(va, cij)),
                    phi,
                ),
                rhoij,
            );
            let approaching = _mm256_cmp_pd(vx, zero, _CMP_LT_OQ);
            gp = _mm256_add_pd(gp, _mm256_blendv_pd(zero, pi, approaching));
            let ngp = _mm256_xor_pd(gp, sign);
            let mut f0 = _mm256_mul_pd(ngp, dw0);
            let mut f1 = _mm256_mul_pd(ngp, dw1);
            // Viscous stress: t_a = 0 + (s_i + s_j)_a0 dw0 + (s_i + s_j)_a1 dw1.
            let txx = _mm256_add_pd(sxx, sjxx);
            let txy = _mm256_add_pd(sxy, sjxy);
            let tyy = _mm256_add_pd(syy, sjyy);
            let t0 = _mm256_add_pd(
                _mm256_add_pd(zero, _mm256_mul_pd(txx, dw0)),
                _mm256_mul_pd(txy, dw1),
            );
            let t1 = _mm256_add_pd(
                _mm256_add_pd(zero, _mm256_mul_pd(txy, dw0)),
                _mm256_mul_pd(tyy, dw1),
            );
            f0 = _mm256_add_pd(f0, t0);
            f1 = _mm256_add_pd(f1, t1);
            let de = _mm256_mul_pd(_mm256_mul_pd(half, gp), vdw);
            let nmi = _mm256_xor_pd(mi, sign);
            acc[0] = _mm256_add_pd(acc[0], _mm256_mul_pd(mj, f0));
            acc[1] = _mm256_add_pd(acc[1], _mm256_mul_pd(mj, f1));
            acc[2] = _mm256_add_pd(acc[2], _mm256_mul_pd(mj, de));
            let mut c = [[0.0; 4]; 3];
            _mm256_storeu_pd(c[0].as_mut_ptr(), _mm256_mul_pd(nmi, f0));
            _mm256_storeu_pd(c[1].as_mut_ptr(), _mm256_mul_pd(nmi, f1));
            _mm256_storeu_pd(c[2].as_mut_ptr(), _mm256_mul_pd(mi, de));
            for l in 0..m {
                let o = &mut buf[(jl[l] - base) * 3..(jl[l] - base + 1) * 3];
                for q in 0..3 {
                    o[q] += c[q][l];
                }
            }
            k += 4;
        }
        let o = &mut buf[(i - base) * 3..(i - base + 1) * 3];
        for q in 0..3 {
            let mut a = [0.0; 4];
            _mm256_storeu_pd(a.as_mut_ptr(), acc[q]);
            o[q] += (a[0] + a[1]) + (a[2] + a[3]);
        }
    }
}

/// Fields `4c..4c + 4` of four records, transposed: element o holds field 4c + o of the
/// four records, lane by lane.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn transposed(rec: &[&[f64; 16]; 4], c: usize) -> [__m256d; 4] {
    let p = |l: usize| rec[l][4 * c..4 * c + 4].as_ptr();
    let (a, b, c2, d) = (
        _mm256_loadu_pd(p(0)),
        _mm256_loadu_pd(p(1)),
        _mm256_loadu_pd(p(2)),
        _mm256_loadu_pd(p(3)),
    );
    let lo0 = _mm256_unpacklo_pd(a, b);
    let hi0 = _mm256_unpackhi_pd(a, b);
    let lo1 = _mm256_unpacklo_pd(c2, d);
    let hi1 = _mm256_unpackhi_pd(c2, d);
    [
        _mm256_permute2f128_pd(lo0, lo1, 0x20),
        _mm256_permute2f128_pd(hi0, hi1, 0x20),
        _mm256_permute2f128_pd(lo0, lo1, 0x31),
        _mm256_permute2f128_pd(hi0, hi1, 0x31),
    ]
}
