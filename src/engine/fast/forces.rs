//! Ports no original routine. External forces on the engine: gravity, and the boundary force of the virtual
//! particles on the fluid (SPHM paper Secs. 6.2-6.3, `sph.boundary_force_approach` 1-3
//! in SPHM's repaired form).
//!
//! Ports the arithmetic of [`crate::external_force`] over the engine's pairs: each
//! fluid particle's virtual partners are the tail of its row (the virtual particles come
//! last); options 2 and 3 call the literal port's own pair term
//! ([`normal_force`](crate::external_force::normal_force)).
//!
//! Input: x, the pairs, the boundary force's constants. Output: the external force per
//! unit mass of every particle (`ext`, `D` a particle).

use super::access::{row, virtual_tail};
use super::parts::per_block;
use super::plan::BoundaryPlan;
use super::state::FastEngine;
use crate::external_force::normal_force;
use crate::parameters::BoundaryForceApproach;
use crate::particles::{norm, sub, Particles};

impl<const D: usize> FastEngine<D> {
    /// `ext`: gravity `g` along the last axis, and (with virtual particles) the boundary
    /// force `b` of the virtual partners that `wall(b)` names wall particles.
    pub(super) fn external_force(
        &mut self,
        g: &Particles<D>,
        gravity: Option<f64>,
        boundary: Option<BoundaryPlan>,
        wall: impl Fn(usize) -> bool + Sync,
    ) {
        let tnp = g.tnp();
        let ext = &mut self.s.ext;
        ext.clear();
        ext.resize(tnp * D, 0.0);
        let gz = gravity.unwrap_or(0.0);
        let nb = &self.nb;
        let nrp = g.nrp;
        let x = g.x.as_flattened();
        let boundary = boundary.filter(|_| g.nvp > 0);
        // Each particle's row of `ext` on its own: parallel tasks of rows.
        per_block(ext, D, |first, block| {
            for (k, e) in block.chunks_exact_mut(D).enumerate() {
                let i = first + k;
                if gravity.is_some() {
                    e[D - 1] = gz;
                }
                let Some(c) = boundary.filter(|_| i < nrp) else {
                    continue;
                };
                for (_, b) in virtual_tail(nb, i, nrp) {
                    if !wall(b) {
                        continue;
                    }
                    let x_fb = sub(row::<D>(x, i), row::<D>(x, b));
                    let r = norm(x_fb);
                    let scale = match c.approach {
                        BoundaryForceApproach::LennardJones => {
                            if r < c.rr0 {
                                let f =
                                    ((c.rr0 / r).powf(c.n_1) - (c.rr0 / r).powf(c.n_2)) / (r * r);
                                c.dd * f
                            } else {
                                continue;
                            }
                        }
                        normal => normal_force(g, normal, i, b, x_fb, r),
                    };
                    if scale == 0.0 {
                        continue;
                    }
                    for d in 0..D {
                        e[d] += scale * x_fb[d];
                    }
                }
            }
        });
    }
}
