//! Ports no original routine. Pass (B): the deviator D' of the rate of deformation (SPHM paper Eqs. (23)-(24)) with
//! div v in the same sum (its trace), or div v alone (`sle = 2`, artificial heat).
//!
//! Ports the arithmetic of the velocity gradients of [`crate::internal_force`] and of
//! [`crate::velocity_divergence`] over the engine's pairs, each pair's term once for
//! both partners, four pairs of a row at a time (`parts::run_lanes`).
//!
//! Input: x, v, m / rho, the pairs' F (or the corrected gradients), eta. Output: D' and
//! div v of every particle (`out_b`, `div_v`), the viscous entropy 2 (eta / rho) D' : D'.

use super::access::{fill_records, gradient, nt, pair_view, row, tix};
use super::parts::{fill, run, run_lanes, L};
use super::state::FastEngine;
use crate::particles::Particles;

impl<const D: usize> FastEngine<D> {
    /// (B): D' and div v when `deviator`, else div v alone when `need_div_v`.
    pub(super) fn velocity_gradients(
        &mut self,
        g: &Particles<D>,
        deviator: bool,
        need_div_v: bool,
        kc: bool,
    ) {
        let tnp = g.tnp();
        let (mass, rho) = (&g.mass[..], &g.rho[..]);
        if deviator || need_div_v {
            fill(&mut self.s.mor, tnp, |n| mass[n] / rho[n]);
        }
        if deviator {
            match (D, kc) {
                (1, false) => self.deviator::<2, false>(g, tnp),
                (2, false) => self.deviator::<4, false>(g, tnp),
                (_, false) => self.deviator::<7, false>(g, tnp),
                (1, true) => self.deviator::<2, true>(g, tnp),
                (2, true) => self.deviator::<4, true>(g, tnp),
                (_, true) => self.deviator::<7, true>(g, tnp),
            }
        } else if need_div_v {
            let (x, v) = (g.x.as_flattened(), g.v.as_flattened());
            let nb = &self.nb;
            let view = pair_view(nb, &self.s.gc, kc, D);
            let mor = &self.s.mor;
            run::<1, ([f64; D], [f64; D], f64)>(
                view,
                &nb.part,
                &mut self.bufs,
                &mut self.s.div_v,
                tnp,
                tnp,
                #[inline(always)]
                move |i| (row::<D>(x, i), row::<D>(v, i), mor[i]),
                #[inline(always)]
                move |(xi, vi, ri), j, k| {
                    let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                    let dw = gradient::<D>(&view, k, xi, &xj);
                    let mut vdw = (vj[0] - vi[0]) * dw[0];
                    for d in 1..D {
                        vdw += (vj[d] - vi[d]) * dw[d];
                    }
                    ([mor[j] * vdw], [ri * vdw])
                },
            );
        }
    }

    /// (B) with eta != 0: D' (its `nt(D)` components) and div v, `FB = nt(D) + 1` outputs.
    fn deviator<const FB: usize, const KC: bool>(&mut self, g: &Particles<D>, tnp: usize) {
        let nt = nt(D);
        debug_assert_eq!(FB, nt + 1);
        let (x, v) = (g.x.as_flattened(), g.v.as_flattened());
        let s = &mut self.s;
        // Each particle's x, v and m/rho in one record.
        let mor = &s.mor;
        let recs = fill_records::<8>(&mut s.rec, tnp, |n, r| {
            r[..D].copy_from_slice(&x[n * D..n * D + D]);
            r[D..2 * D].copy_from_slice(&v[n * D..n * D + D]);
            r[2 * D] = mor[n];
        });
        let nb = &self.nb;
        let view = pair_view(nb, &s.gc, KC, D);
        run_lanes::<FB, 8, KC, _>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut s.out_b,
            tnp,
            tnp,
            recs,
            #[inline(always)]
            move |ri: &[f64; 8], rj: &[[f64; L]; 8], fl: [f64; L], gl: &[[f64; L]; 3]| {
                let mut ci = [[0.0; L]; FB];
                let mut cj = [[0.0; L]; FB];
                for l in 0..L {
                    let f = fl[l];
                    let dw: [f64; D] =
                        std::array::from_fn(|d| if KC { gl[d][l] } else { f * (ri[d] - rj[d][l]) });
                    let vji: [f64; D] = std::array::from_fn(|d| rj[D + d][l] - ri[D + d]);
                    let mut vdw = vji[0] * dw[0];
                    for d in 1..D {
                        vdw += vji[d] * dw[d];
                    }
                    let mut h = [0.0; FB];
                    for a in 0..D {
                        for b in a..D {
                            h[tix::<D>(a, b)] = if a == b {
                                vji[a] * dw[a] - (1.0 / 3.0) * vdw
                            } else {
                                0.5 * (vji[a] * dw[b] + vji[b] * dw[a])
                            };
                        }
                    }
                    h[FB - 1] = vdw;
                    let (mi, mj) = (ri[2 * D], rj[2 * D][l]);
                    for t in 0..FB {
                        ci[t][l] = mj * h[t];
                        cj[t][l] = mi * h[t];
                    }
                }
                (ci, cj)
            },
        );
        // The viscous entropy 2 (eta / rho) D' : D', and div v.
        let (rho, eta, b) = (&g.rho, &self.eta, &s.out_b);
        fill(&mut s.entropy, tnp, |n| {
            let t = &b[n * FB..n * FB + nt];
            let mut dd = 0.0;
            for a in 0..D {
                for c in a..D {
                    let sv = t[tix::<D>(a, c)];
                    dd += if a == c { sv * sv } else { 2.0 * (sv * sv) };
                }
            }
            2.0 * (eta[n] / rho[n]) * dd
        });
        fill(&mut s.div_v, tnp, |n| b[n * FB + nt]);
    }
}
