//! Ports no original routine. The fast engine's time step: SPHM's leap-frog (Sec. 5.4) around the engine's rates.
//!
//! Ports no routine of its own: the loop of [`crate::time_integration::time_step`] over
//! flat arrays, with the literal port's per-particle updates ([`energy_rate`],
//! [`density_rate`], [`half_step`], [`leap_frog`], [`advance`], [`clamp_energy`]): the
//! same operations per particle, so the same bits from the same rates.

use super::parts::{fill, per_block2, per_row};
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
        self.clock.start();
        let s = &mut self.s;
        let (r, dt) = (&self.rates, *dt_step);
        if !first {
            // Keep e0, rho0, v0 and predict e, rho, v to the half step.
            s.e0.clear();
            s.e0.extend_from_slice(&g.e[..nrp]);
            fill(&mut s.rate, nrp, |i| {
                energy_rate(g, r.dedt[i], i, nsym, frozen)
            });
            let rate = &s.rate;
            per_row(&mut g.e[..nrp], |i, e| {
                *e = clamp_energy(half_step(*e, rate[i], dt))
            });
            if continuity {
                s.rho0.clear();
                s.rho0.extend_from_slice(&g.rho[..nrp]);
                fill(&mut s.rate, nrp, |i| density_rate(g, r.drhodt[i], i, nsym));
                let rate = &s.rate;
                per_row(&mut g.rho[..nrp], |i, rho| {
                    *rho = half_step(*rho, rate[i], dt)
                });
            }
            s.v0.clear();
            s.v0.extend_from_slice(&g.v.as_flattened()[..nrp * D]);
            let dvdt = &r.dvdt;
            per_row(&mut g.v.as_flattened_mut()[..nrp * D], |n, v| {
                *v = half_step(*v, dvdt[n], dt)
            });
        }
        self.clock.lap("predict");

        self.single_step(g, dt_step)?;

        let dt = *dt_step;
        let (r, s) = (&self.rates, &mut self.s);
        fill(&mut s.rate, nrp, |i| {
            energy_rate(g, r.dedt[i], i, nsym, frozen)
        });
        let (rate, e0) = (&s.rate, &s.e0);
        per_row(&mut g.e[..nrp], |i, e| {
            let start = if first { 0.0 } else { e0[i] };
            *e = clamp_energy(leap_frog(first, *e, start, rate[i], dt));
        });
        if continuity {
            fill(&mut s.rate, nrp, |i| density_rate(g, r.drhodt[i], i, nsym));
            let (rate, rho0) = (&s.rate, &s.rho0);
            per_row(&mut g.rho[..nrp], |i, rho| {
                let start = if first { 0.0 } else { rho0[i] };
                *rho = leap_frog(first, *rho, start, rate[i], dt);
            });
        }
        let xsph = XsphInto::of(self.plan.xsph.is_some(), self.plan.xsph_into_v);
        let (v0, dvdt, avg) = (&s.v0, &r.dvdt, &r.avg_v);
        let x = &mut g.x.as_flattened_mut()[..nrp * D];
        let v = &mut g.v.as_flattened_mut()[..nrp * D];
        per_block2(x, 1, v, 1, |a, x, v| {
            for (k, (x, v)) in x.iter_mut().zip(v.iter_mut()).enumerate() {
                let n = a + k;
                let v_start = if first { 0.0 } else { v0[n] };
                advance(first, x, v, v_start, dvdt[n], avg[n], dt, xsph);
            }
        });
        self.clock.lap("correct");
        // Sec. 8, Eqs. (31)-(33): the bodies by the same leap-frog.
        self.move_bodies(g, dt, first);
        self.clock.lap("bodies");
        Ok(())
    }
}
