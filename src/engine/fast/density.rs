//! Ports no original routine. Pass (A): the density, by summation (SPHM paper Eq. (22), with the CSPM normalisation
//! when asked) or its rate by the continuity equation (Sec. 4.1.2).
//!
//! Ports the arithmetic of [`crate::summation_density`] and
//! [`crate::continuity_density`] over the engine's pairs: each pair's term once for both
//! partners (symmetric sums), the self-contribution m_i W(0, h_i) added per particle.
//!
//! Input: the pairs' W (summation) or F (continuity), m, rho, x, v. Output: rho of every
//! particle (summation), or `rates.drhodt` (continuity).

use super::access::row;
use super::kernel::KernelSpec;
use super::parts::{fill, per_row, run};
use super::plan::DensityPlan;
use super::plan::Diffusion;
use super::state::FastEngine;
use super::tait_near::Near;
use crate::beyond::density_diffusion::pair_terms_by;
use crate::particles::{Particles, GAS};

impl<const D: usize> FastEngine<D> {
    /// (A) on the state `g`: rows `0..real_rows` for the continuity equation (the
    /// virtual particles' rates no update reads), with the density diffusion when
    /// `diffusion` (`p_ready`: g.p is the equation of state's of this rho).
    pub(super) fn density(
        &mut self,
        g: &mut Particles<D>,
        form: DensityPlan,
        diffusion: Option<&Diffusion>,
        kernel: &KernelSpec,
        real_rows: usize,
        p_ready: bool,
    ) {
        let tnp = g.tnp();
        let view = self.nb.view();
        let part = &self.nb.part;
        let s = &mut self.s;
        let mass = &g.mass[..];
        match form {
            DensityPlan::Summation { normalized } => {
                let h = &g.hsml[..];
                let sd = |n: usize| kernel.self_value::<D>(h[n]) * mass[n];
                if normalized {
                    let rho = &g.rho[..];
                    fill(&mut s.mor, tnp, |n| mass[n] / rho[n]);
                    let mor = &s.mor;
                    run::<2, (f64, f64)>(
                        view,
                        part,
                        &mut self.bufs,
                        &mut s.out_a,
                        tnp,
                        tnp,
                        #[inline(always)]
                        move |i| (mass[i], mor[i]),
                        #[inline(always)]
                        move |&(mi, ri), j, k| {
                            let w = view.w[k];
                            ([mass[j] * w, mor[j] * w], [mi * w, ri * w])
                        },
                    );
                    let a = &s.out_a;
                    fill(&mut s.q, tnp, |n| {
                        let sn = sd(n);
                        (sn + a[2 * n]) / (sn / rho[n] + a[2 * n + 1])
                    });
                } else {
                    run::<1, f64>(
                        view,
                        part,
                        &mut self.bufs,
                        &mut s.out_a,
                        tnp,
                        tnp,
                        #[inline(always)]
                        move |i| mass[i],
                        #[inline(always)]
                        move |&mi, j, k| {
                            let w = view.w[k];
                            ([mass[j] * w], [mi * w])
                        },
                    );
                    let a = &s.out_a;
                    fill(&mut s.q, tnp, |n| sd(n) + a[n]);
                }
                g.rho.copy_from_slice(&s.q);
                self.rates.drhodt.clear();
            }
            DensityPlan::Continuity { sign } => match diffusion {
                None => self.continuity::<false>(g, sign, None, real_rows, p_ready),
                Some(c) => self.continuity::<true>(g, sign, Some(c), real_rows, p_ready),
            },
        }
    }

    /// The continuity equation's drho/dt, and (`DIFF`) the density diffusion's D_i of
    /// the fluid pairs ([`pair_terms_by`], the inverse of the equation of state near each
    /// particle by [`super::tait_near`]) in the same sum.
    fn continuity<const DIFF: bool>(
        &mut self,
        g: &Particles<D>,
        sign: f64,
        diffusion: Option<&Diffusion>,
        real_rows: usize,
        p_ready: bool,
    ) {
        let (tnp, nrp) = (g.tnp(), g.nrp);
        let view = self.nb.view();
        let (x, v, mass, rho, h) = (
            g.x.as_flattened(),
            g.v.as_flattened(),
            &g.mass[..],
            &g.rho[..],
            &g.hsml[..],
        );
        let s = &mut self.s;
        let gz = diffusion.map_or(0.0, |c| c.g);
        let gravity: [f64; D] = std::array::from_fn(|d| if d == D - 1 { gz } else { 0.0 });
        if let Some(c) = diffusion {
            // p(rho_i) of the fluid particles (g.p when `p_ready`, but a gas particle's)
            // and rho(p) near it, once each.
            let (p, ty) = (&g.p, &g.part_type);
            s.near.resize(nrp, Near::default());
            per_row(&mut s.near, |n, near| {
                let pn = if p_ready && ty[n].abs() != GAS {
                    p[n]
                } else {
                    c.water.water(rho[n]).0
                };
                *near = c.near.near(pn);
            });
        }
        let nr = &s.near;

        run::<1, ([f64; D], [f64; D], f64, usize, Near)>(
            view,
            &self.nb.part,
            &mut self.bufs,
            &mut self.rates.drhodt,
            tnp,
            real_rows,
            #[inline(always)]
            move |i| {
                let ni = if DIFF { nr[i] } else { Near::default() };
                (row::<D>(x, i), row::<D>(v, i), mass[i], i, ni)
            },
            #[inline(always)]
            move |&(xi, vi, mi, i, ni), j, k| {
                let f = view.f[k];
                let (xj, vj) = (row::<D>(x, j), row::<D>(v, j));
                let dx: [f64; D] = std::array::from_fn(|d| xi[d] - xj[d]);
                let mut vcc = 0.0;
                for d in 0..D {
                    vcc += (vi[d] - vj[d]) * (f * dx[d]);
                }
                let vcc = sign * vcc;
                let (mut ci, mut cj) = (mass[j] * vcc, mi * vcc);
                if DIFF && j < nrp {
                    if let Some(c) = diffusion {
                        let dw = std::array::from_fn(|d| f * dx[d]);
                        let hij = 0.5 * (h[i] + h[j]);
                        let tn = &c.near;
                        let (di, dj) = pair_terms_by(
                            c.delta,
                            c.water.c0,
                            gravity,
                            dx,
                            dw,
                            hij,
                            (rho[i], mi),
                            (rho[j], mass[j]),
                            |dp| tn.density(&ni, dp),
                            |dp| tn.density(&nr[j], dp),
                        );
                        ci += di;
                        cj += dj;
                    }
                }
                ([ci], [cj])
            },
        );
    }
}
