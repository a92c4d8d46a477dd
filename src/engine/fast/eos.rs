//! Ports no original routine: the equation of state on the engine, in parallel tasks:
//! the extension layer's per-particle [`eos_of`] (Morris' p = c^2 rho, Tait's Eq. (20),
//! the gas's Eq. (19)), so the same bits as [`crate::beyond::tait::eos`].
//!
//! Input: rho, e and the type of the particles `rows`. Output: their p and c.

use super::parts::per_block2;
use super::plan::EosPlan;
use crate::beyond::tait::eos_of;
use crate::particles::Particles;

/// p and c of the particles `rows` of `g` from their rho (and e).
pub fn eos_rows<const D: usize>(g: &mut Particles<D>, e: &EosPlan, rows: std::ops::Range<usize>) {
    let (ty, rho, en) = (&g.part_type, &g.rho, &g.e);
    let first = rows.start;
    per_block2(&mut g.p[rows.clone()], 1, &mut g.c[rows], 1, |a, p, c| {
        for (k, (p, c)) in p.iter_mut().zip(c.iter_mut()).enumerate() {
            let n = first + a + k;
            (*p, *c) = eos_of(ty[n], rho[n], en[n], e.gamma, &e.water, e.isothermal_c);
        }
    });
}

/// [`eos_rows`] over every particle.
pub fn eos<const D: usize>(g: &mut Particles<D>, e: &EosPlan) {
    let tnp = g.tnp();
    eos_rows(g, e, 0..tnp);
}
