//! Ports no original routine. Particle shifting (Sun et al. 2017) and the transport
//! velocity (Adami et al. 2013) on the engine's pairs: the arithmetic of
//! [`crate::beyond::shifting`] and [`crate::beyond::transport_velocity`], the weighted
//! kernel gradient and grad v in one pass, each particle then moved by its per-particle
//! routines ([`crate::beyond::shifting::shift_of`], [`crate::beyond::shifting::carried`]).
//!
//! Input: x, v, m, rho, h, the pairs' W and gradients, the law (A, or p_b), dt. Output:
//! the real particles moved, the velocity the move carries, (grad v) . dr, added to
//! dv/dt as a rate over the step.

use super::access::{gradient, pair_view, row};
use super::parts::{fill, run};
use super::plan::Displacement;
use super::state::FastEngine;
use crate::particles::Particles;

impl<const D: usize> FastEngine<D> {
    /// The move of `law` over the rows `0..rows`; `F = D + D^2` sums a particle.
    pub(super) fn shifting<const F: usize>(
        &mut self,
        g: &mut Particles<D>,
        rows: usize,
        law: Displacement,
        kc: bool,
        dt: f64,
    ) {
        use crate::beyond::shifting::{carried, shift_of, N, R};
        debug_assert_eq!(F, D + D * D);
        let tnp = g.tnp();
        let dx = (g.mass[0] / crate::beyond::tait::TAIT_RHO0).powf(1.0 / D as f64);
        let s = &mut self.s;
        let (mass, rho, h) = (&g.mass[..], &g.rho[..], &g.hsml[..]);
        fill(&mut s.mor, tnp, |n| mass[n] / rho[n]);
        let (x, v, mor) = (g.x.as_flattened(), g.v.as_flattened(), &s.mor);
        let kernel = self.plan.kernel;
        let nb = &self.nb;
        let view = pair_view(nb, &s.gc, kc, D);
        run::<F, ([f64; D], [f64; D], f64, f64, f64)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut s.shift,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), row::<D>(v, i), mor[i], h[i], mass[i]),
            #[inline(always)]
            move |(xi, vi, ri, hi, mi), j, k| {
                let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                // f_ij and the weights of i's and j's sums.
                let (fac, wi, wj) = match law {
                    Displacement::Shifting { .. } => {
                        let w = view.w[k];
                        let hij = 0.5 * (hi + h[j]);
                        let w_dx = kernel.one::<D>(dx * dx, 1.0 / hij).0;
                        (1.0 + R * (w / w_dx).powi(N), mor[j], *ri)
                    }
                    Displacement::Transport { .. } => {
                        let s = ri * ri + mor[j] * mor[j];
                        (1.0, s / mi, s / mass[j])
                    }
                };
                let dw = gradient::<D>(&view, k, xi, &xj);
                let mut ci = [0.0; F];
                let mut cj = [0.0; F];
                for d in 0..D {
                    let t = fac * dw[d];
                    ci[d] = t * wi;
                    cj[d] = -t * wj;
                }
                for p in 0..D {
                    let vji = vj[p] - vi[p];
                    for b in 0..D {
                        let t = vji * dw[b];
                        ci[D + p * D + b] = mor[j] * t;
                        cj[D + p * D + b] = ri * t;
                    }
                }
                (ci, cj)
            },
        );
        let sh = &s.shift;
        for i in 0..g.nrp {
            let si = &sh[i * F..(i + 1) * F];
            let sum: [f64; D] = std::array::from_fn(|d| si[d]);
            let dr = match law {
                Displacement::Shifting { a } => shift_of::<D>(g.hsml[i], a, sum),
                Displacement::Transport { pb } => {
                    std::array::from_fn(|d| -(0.5 * dt * dt) * pb * sum[d])
                }
            };
            for d in 0..D {
                g.x[i][d] += dr[d];
            }
            let grad_v = std::array::from_fn(|p| std::array::from_fn(|b| si[D + p * D + b]));
            let dv = carried::<D>(&grad_v, dr);
            for p in 0..D {
                self.rates.dvdt[i * D + p] += dv[p] / dt;
            }
        }
    }
}
