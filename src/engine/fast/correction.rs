//! Ports no original routine. The kernel-gradient correction (Bonet & Lok 1999) on the engine's pairs: the
//! engine's form of [`crate::beyond::kernel_correction`].
//!
//! Ports no routine of the originals. M_i = sum_j V_j dW_ij (x) (x_j - x_i) over the
//! rows `0..rows` (`DD = D * D` sums a particle, V = m / rho), L_i = M_i^-1 blended to I
//! ([`inverse_or_identity`](crate::beyond::kernel_correction::inverse_or_identity)), and each
//! pair's gradient into `gc`: (L_i + L_j)/2 dW_ij for two real particles, L_i dW_ij for
//! a real i and a virtual j, dW_ij for two virtual ones (j > i: the virtual come last).
//!
//! Input: x, m, rho, the pairs' F. Output: each pair's corrected gradient (`D` a pair,
//! indexed as the pairs), which the passes after it read in place of F (x_i - x_j).

use super::access::row;
use super::parts::{fill, per_block, per_pair_rows, run};
use super::state::FastEngine;
use crate::particles::Particles;

impl<const D: usize> FastEngine<D> {
    /// The correction's M_i, L_i and corrected gradients (see the module doc).
    pub(super) fn kernel_correction<const DD: usize>(&mut self, g: &Particles<D>, rows: usize) {
        debug_assert_eq!(DD, D * D);
        let (tnp, nrp) = (g.tnp(), g.nrp);
        let s = &mut self.s;
        let (mass, rho) = (&g.mass[..], &g.rho[..]);
        fill(&mut s.mor, tnp, |n| mass[n] / rho[n]);
        let (x, mor) = (g.x.as_flattened(), &s.mor);
        let nb = &self.nb;
        let view = nb.view();
        run::<DD, ([f64; D], f64)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut s.moment,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), mor[i]),
            #[inline(always)]
            move |(xi, vi), j, k| {
                let f = view.f[k];
                let xj = row::<D>(x, j);
                let mut ci = [0.0; DD];
                let mut cj = [0.0; DD];
                for a in 0..D {
                    let dw = f * (xi[a] - xj[a]);
                    for b in 0..D {
                        let t = dw * (xj[b] - xi[b]);
                        ci[a * D + b] = mor[j] * t;
                        cj[a * D + b] = vi * t;
                    }
                }
                (ci, cj)
            },
        );
        let m = &s.moment;
        s.lmat.resize(tnp * DD, 0.0);
        per_block(&mut s.lmat, DD, |first, block| {
            for (r, l) in block.chunks_exact_mut(DD).enumerate() {
                let n = first + r;
                let inv = if n < nrp {
                    let mn: [[f64; D]; D] =
                        std::array::from_fn(|a| std::array::from_fn(|b| m[n * DD + a * D + b]));
                    crate::beyond::kernel_correction::inverse_or_identity(&mn)
                } else {
                    std::array::from_fn(|a| std::array::from_fn(|b| f64::from(u8::from(a == b))))
                };
                for a in 0..D {
                    l[a * D..a * D + D].copy_from_slice(&inv[a]);
                }
            }
        });
        let lm = &s.lmat;
        s.gc.resize(nb.start[tnp] * D, 0.0);
        per_pair_rows(&nb.part, &nb.start, &mut s.gc, D, &|r0, r1, k0, out| {
            for i in r0..r1 {
                let ks = nb.start[i];
                let xi = row::<D>(x, i);
                let li = &lm[i * DD..i * DD + DD];
                for k in ks..ks + nb.len[i] as usize {
                    let j = nb.j[k] as usize;
                    let xj = row::<D>(x, j);
                    let f = nb.f[k];
                    let dw: [f64; D] = std::array::from_fn(|d| f * (xi[d] - xj[d]));
                    let o = &mut out[(k - k0) * D..(k - k0 + 1) * D];
                    if i >= nrp {
                        o.copy_from_slice(&dw);
                        continue;
                    }
                    let lj = &lm[j * DD..j * DD + DD];
                    for a in 0..D {
                        let mut t = 0.0;
                        for b in 0..D {
                            let c = if j < nrp {
                                0.5 * (li[a * D + b] + lj[a * D + b])
                            } else {
                                li[a * D + b]
                            };
                            t += c * dw[b];
                        }
                        o[a] = t;
                    }
                }
            }
        });
    }
}
