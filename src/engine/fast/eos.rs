//! Ports no original routine: the equation of state on the engine, in parallel tasks:
//! the extension layer's per-particle [`eos_of`] (Morris' p = c^2 rho, Tait's Eq. (20),
//! the gas's Eq. (19)), so the same bits as [`crate::beyond::tait::eos`].
//!
//! Input: rho, e and the type of each particle. Output: its p and c.

use super::parts::per_block2;
use super::plan::EosPlan;
use crate::beyond::tait::eos_of;
use crate::particles::Particles;

/// p and c of every particle of `g` from its rho (and e).
pub fn eos<const D: usize>(g: &mut Particles<D>, e: &EosPlan) {
    let (ty, rho, en) = (&g.part_type, &g.rho, &g.e);
    per_block2(&mut g.p, 1, &mut g.c, 1, |a, p, c| {
        for (k, (p, c)) in p.iter_mut().zip(c.iter_mut()).enumerate() {
            let n = a + k;
            (*p, *c) = eos_of(ty[n], rho[n], en[n], e.gamma, &e.water, e.isothermal_c);
        }
    });
}
