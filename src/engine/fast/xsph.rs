//! Ports no original routine. XSPH (Monaghan 1989; SPHM `av_vel`) on the engine's pairs: avg_v = -epsilon
//! sum_j m_j / rho_ij v_ij W_ij, the arithmetic of [`crate::av_vel`], each pair's term
//! once for both partners.
//!
//! Input: v, m, rho, the pairs' W. Output: `rates.avg_v` of every particle.

use super::neighbours::Neighbours;
use super::parts::{run, Buffers, PairView};
use super::state::FastEngine;
use crate::particles::Particles;

impl<const D: usize> FastEngine<D> {
    /// XSPH over the rows `0..rows` with `epsilon`, into `rates.avg_v`.
    pub(super) fn xsph(&mut self, g: &Particles<D>, rows: usize, epsilon: f64) {
        let tnp = g.tnp();
        let (v, mass, rho) = (g.v.as_flattened(), &g.mass[..], &g.rho[..]);
        let nb = &self.nb;
        let view = nb.view();
        // The output's width is the dimension itself.
        xsph_f::<D, D>(
            view,
            nb,
            &mut self.bufs,
            &mut self.s.out_x,
            tnp,
            rows,
            v,
            mass,
            rho,
        );
        for (a, o) in self.rates.avg_v.iter_mut().zip(&self.s.out_x) {
            *a = epsilon * o;
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn xsph_f<const D: usize, const F: usize>(
    view: PairView,
    nb: &Neighbours,
    bufs: &mut Buffers,
    out: &mut Vec<f64>,
    tnp: usize,
    rows: usize,
    v: &[f64],
    mass: &[f64],
    rho: &[f64],
) {
    run::<F, ([f64; D], f64, f64)>(
        view,
        &nb.part,
        bufs,
        out,
        tnp,
        rows,
        #[inline(always)]
        move |i| (super::access::row::<D>(v, i), mass[i], rho[i]),
        #[inline(always)]
        move |(vi, mi, ri), j, k| {
            let w = view.w[k];
            let vj = super::access::row::<D>(v, j);
            let rij = 0.5 * (ri + rho[j]);
            let (a, b) = (mass[j] / rij * w, mi / rij * w);
            let mut ci = [0.0; F];
            let mut cj = [0.0; F];
            for d in 0..D.min(F) {
                let t = vi[d] - vj[d];
                ci[d] = -a * t;
                cj[d] = b * t;
            }
            (ci, cj)
        },
    );
}
