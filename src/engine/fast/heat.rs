//! Ports no original routine. Artificial heat (SPHM paper Sec. 5.2) on the engine's pairs, with the new smoothing
//! lengths: the arithmetic of [`crate::art_heat`] in either form (`quirks.art_heat_form`),
//! each pair's term once for both partners.
//!
//! Input: h, rho, c, e, m, div v, x, the pairs' gradients. Output: de/dt of every
//! particle (`heat`).

use super::access::{gradient, pair_view, row};
use super::parts::{fill, run};
use super::plan::HeatPlan;
use super::state::FastEngine;
use crate::particles::Particles;

impl<const D: usize> FastEngine<D> {
    /// Artificial heat over the rows `0..rows` into `heat`.
    pub(super) fn art_heat(&mut self, g: &Particles<D>, rows: usize, c: HeatPlan, kc: bool) {
        let HeatPlan { alpha, beta, liu } = c;
        let tnp = g.tnp();
        let (h, rho, cs, e, mass) = (&g.hsml[..], &g.rho[..], &g.c[..], &g.e[..], &g.mass[..]);
        let s = &mut self.s;
        let dv = &s.div_v;
        fill(&mut s.q, tnp, |n| {
            let hn = h[n];
            if liu {
                alpha * hn * cs[n] + beta * (hn * hn) * (dv[n].abs() - dv[n])
            } else {
                alpha * hn * rho[n] * cs[n] * dv[n].abs()
                    + beta * (hn * hn) * rho[n] * (dv[n] * dv[n])
            }
        });
        let qv = &s.q;
        let nb = &self.nb;
        let view = pair_view(nb, &s.gc, kc, D);
        let x = g.x.as_flattened();
        run::<1, ([f64; D], usize)>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut s.heat,
            tnp,
            rows,
            #[inline(always)]
            move |i| (row::<D>(x, i), i),
            #[inline(always)]
            move |(xi, i), j, k| {
                let i = *i;
                let xj = row::<D>(x, j);
                let dw = gradient::<D>(&view, k, xi, &xj);
                let mut r2 = 0.0;
                let mut xdw = 0.0;
                for d in 0..D {
                    let t = xi[d] - xj[d];
                    r2 += t * t;
                    xdw += t * dw[d];
                }
                let hij = 0.5 * (h[i] + h[j]);
                let rij = 0.5 * (rho[i] + rho[j]);
                let den = r2 + 0.01 * (hij * hij);
                let qij = 0.5 * (qv[i] + qv[j]);
                let de = e[i] - e[j];
                let t = 2.0 * qij / (rij * den) * xdw * de;
                if liu {
                    ([mass[j] * t], [-mass[i] * t])
                } else {
                    ([t], [-t])
                }
            },
        );
    }
}
