//! Ports no original routine. The adaptive time step (SPHM paper Sec. 5.4.1, `tip.ts_type` 2 and 3) on the engine.
//!
//! Ports no routine of its own: max phi_ij over the engine's pairs as
//! [`crate::art_visc`] computes it, then the literal port's
//! [`adaptive_dt_monaghan_1992`] and [`adaptive_dt_monaghan_kos_1999`] themselves.
//!
//! Input: x, v, h, c, the pairs, |f| of the external force. Output: dt.

use super::access::row;
use super::plan::TimeStepPlan;
use super::state::FastEngine;
use crate::parameters::TsType;
use crate::particles::{dot, sub, Particles};
use crate::single_step::{adaptive_dt_monaghan_1992, adaptive_dt_monaghan_kos_1999};

impl<const D: usize> FastEngine<D> {
    /// max phi_ij over every pair (the adaptive time step), as the literal port.
    pub(super) fn max_phi(&self, g: &Particles<D>) -> f64 {
        let nb = &self.nb;
        let (x, v, h) = (g.x.as_flattened(), g.v.as_flattened(), &g.hsml);
        let mut m = f64::NEG_INFINITY;
        for i in 0..g.tnp() {
            let k0 = nb.start[i];
            for k in k0..k0 + nb.len[i] as usize {
                let j = nb.j[k] as usize;
                let x_ij = sub(row::<D>(x, i), row::<D>(x, j));
                let v_ij = sub(row::<D>(v, i), row::<D>(v, j));
                let vx = dot(v_ij, x_ij);
                let hij = (h[i] + h[j]) / 2.0;
                let r2 = dot(x_ij, x_ij);
                m = m.max((hij * vx) / (r2 + crate::art_visc::SINGULARITY_FACTOR * (hij * hij)));
            }
        }
        if nb.niap == 0 {
            0.0
        } else {
            m
        }
    }

    /// dt of the step (`dt` unchanged when fixed): `max_phi` of the pairs (0 without
    /// artificial viscosity), the external force's magnitudes from `ext`.
    pub(super) fn time_step(
        &mut self,
        g: &Particles<D>,
        c: TimeStepPlan,
        max_phi: f64,
        dt: &mut f64,
    ) {
        match c.ts_type {
            TsType::Fixed => {}
            TsType::Monaghan1992 => {
                let ext = &self.s.ext;
                self.s.ext_mag.clear();
                self.s
                    .ext_mag
                    .extend((0..g.tnp()).map(|n| crate::particles::norm::<D>(row::<D>(ext, n))));
                *dt = adaptive_dt_monaghan_1992(g, c.alpha, c.beta, max_phi, &self.s.ext_mag);
            }
            TsType::MonaghanKos1999 => *dt = adaptive_dt_monaghan_kos_1999(g, max_phi),
        }
    }
}
