//! Ports no original routine. The fast engine's time step: SPHM's leap-frog (Sec. 5.4) around the engine's rates.
//!
//! Ports no routine of its own: the loop of [`crate::time_integration::time_step`] over
//! flat arrays, with the literal port's per-particle updates ([`energy_rate`],
//! [`density_rate`], [`half_step`], [`leap_frog`], [`advance`], [`clamp_energy`]): the
//! same operations per particle, so the same bits from the same rates.

use super::state::FastEngine;
use crate::particles::Particles;
use crate::time_integration::{
    advance, clamp_energy, density_rate, energy_rate, half_step, leap_frog, need_rates, XsphInto,
};
use anyhow::{Context, Result};

impl<const D: usize> FastEngine<D> {
    /// One pass of the time loop: step `its + 1`, advancing `its`, `time` and (adaptive)
    /// `dt`.
    pub fn step(
        &mut self,
        parts: &mut Particles<D>,
        its: &mut usize,
        time: &mut f64,
        dt: &mut f64,
    ) -> Result<()> {
        let next = *its + 1;
        crate::engine::in_pool(|| self.step_in_pool(parts, next, dt))
            .with_context(|| format!("at step {next}"))?;
        *time += *dt;
        *its = next;
        Ok(())
    }

    fn step_in_pool(&mut self, g: &mut Particles<D>, its: usize, dt_step: &mut f64) -> Result<()> {
        let nrp = g.nrp;
        let first = its == 1;
        let continuity = matches!(
            self.plan.density,
            super::plan::DensityPlan::Continuity { .. }
        );
        need_rates(its, self.rates.dvdt.len() == nrp * D)?;
        let (nsym, frozen) = (self.plan.nsym, self.plan.frozen_energy);
        let s = &mut self.s;
        if !first {
            // Keep e0, rho0, v0 and predict e, rho, v to the half step.
            let dt = *dt_step;
            let r = &self.rates;
            s.e0.clear();
            s.e0.extend_from_slice(&g.e[..nrp]);
            for i in 0..nrp {
                let de = energy_rate(g, r.dedt[i], i, nsym, frozen);
                g.e[i] = clamp_energy(half_step(g.e[i], de, dt));
            }
            if continuity {
                s.rho0.clear();
                s.rho0.extend_from_slice(&g.rho[..nrp]);
                for i in 0..nrp {
                    let drho = density_rate(g, r.drhodt[i], i, nsym);
                    g.rho[i] = half_step(g.rho[i], drho, dt);
                }
            }
            s.v0.clear();
            s.v0.extend_from_slice(&g.v.as_flattened()[..nrp * D]);
            let dvdt = &r.dvdt;
            super::parts::per_block(&mut g.v.as_flattened_mut()[..nrp * D], 1, |a, v| {
                for (n, v) in v.iter_mut().enumerate() {
                    *v = half_step(*v, dvdt[a + n], dt);
                }
            });
        }

        self.single_step(g, dt_step)?;

        let dt = *dt_step;
        let (r, s) = (&self.rates, &self.s);
        for i in 0..nrp {
            let de = energy_rate(g, r.dedt[i], i, nsym, frozen);
            let e0 = if first { 0.0 } else { s.e0[i] };
            g.e[i] = clamp_energy(leap_frog(first, g.e[i], e0, de, dt));
        }
        if continuity {
            for i in 0..nrp {
                let drho = density_rate(g, r.drhodt[i], i, nsym);
                let rho0 = if first { 0.0 } else { s.rho0[i] };
                g.rho[i] = leap_frog(first, g.rho[i], rho0, drho, dt);
            }
        }
        let xsph = XsphInto::of(self.plan.xsph.is_some(), self.plan.xsph_into_v);
        let (v0, dvdt, avg) = (&s.v0, &r.dvdt, &r.avg_v);
        let x = g.x.as_flattened_mut();
        let v = g.v.as_flattened_mut();
        for (n, (x, v)) in x[..nrp * D].iter_mut().zip(&mut v[..nrp * D]).enumerate() {
            let v_start = if first { 0.0 } else { v0[n] };
            advance(first, x, v, v_start, dvdt[n], avg[n], dt, xsph);
        }
        // Sec. 8, Eqs. (31)-(33): the bodies by the same leap-frog.
        self.move_bodies(g, dt, first);
        Ok(())
    }
}
