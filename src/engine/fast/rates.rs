//! Ports no original routine. All the rates of one step on the engine (SPHM `single_step`): the passes in their
//! order, each with its constants from the [`Plan`](super::plan::Plan).
//!
//! Ports no routine of its own; the order is [`crate::single_step`]'s: the virtual
//! particles, the pairs, (A) the density, the dummy walls and bodies, the kernel correction, (B)
//! the velocity gradients, the equation of state ([`crate::beyond::tait::eos`] itself), (C)
//! momentum and energy, the external forces, the adaptive time step, the smoothing
//! length ([`h_of_density`], [`h_evolved`]), artificial heat, XSPH, the totals, shifting.
//! The passes whose contributions to virtual particles no rate reads skip the rows of
//! virtual particles (only pairs of two virtual particles).
//!
//! Input: the state. Output: `rates` and the state's new rho (summation density), p, c,
//! h and dummy particles, and dt when adaptive.

use super::bodies::Kind;
use super::momentum::Viscous;
use super::parts::fill;
use super::plan::DensityPlan;
use super::state::FastEngine;
use crate::hsml_update::{h_evolved, h_of_density};
use crate::parameters::{Sle, TsType};
use crate::particles::Particles;
use anyhow::{bail, Result};

impl<const D: usize> FastEngine<D> {
    /// The particles' constants of the run, at its first step: eta, and each dummy
    /// particle's wall.
    fn first_step(&mut self, g: &Particles<D>) -> Result<()> {
        let (tnp, nrp) = (g.tnp(), g.nrp);
        // The particle types do not change during a run.
        if let Some(n) = (0..tnp).find(|&n| (g.part_type[n] > 0) != (n < nrp)) {
            bail!(
                "particle {}: type {} among the {} {} particles (the fast engine needs the \
                 real particles first, then the virtual ones)",
                n + 1,
                g.part_type[n],
                if n < nrp { nrp } else { tnp - nrp },
                if n < nrp { "real" } else { "virtual" }
            );
        }
        self.eta = crate::beyond::water_viscosity::water_viscosity(g, self.plan.water_eta);
        // The dummy particles do not move: each keeps its wall.
        self.s.wall_v.clear();
        self.s.wall_n.clear();
        if self.plan.dummy.is_some() {
            let walls = crate::scene::walls::scene_walls::<D>(&self.plan.p);
            for x in &g.x[nrp..] {
                let w = &walls[crate::scene::walls::owner(&walls, x)];
                self.s.wall_v.extend_from_slice(&w.velocity);
                self.s.wall_n.extend_from_slice(&w.normal());
            }
        }
        self.viscous = self.plan.visc && self.eta.iter().any(|&e| e != 0.0);
        self.kind = match &self.plan.bodies {
            Some(b) => super::bodies::kinds(g, &b.specs),
            None => Vec::new(),
        };
        Ok(())
    }

    /// All the rates of one step on the state `g` (SPHM `single_step`).
    pub(super) fn single_step(&mut self, g: &mut Particles<D>, dt: &mut f64) -> Result<()> {
        let plan = self.plan.clone();
        let (tnp, nrp) = (g.tnp(), g.nrp);
        if !crate::scene::walls::builds_scene(&plan.p) && plan.p.sph.virtual_part {
            crate::single_step::virtual_particles(g, plan.p.example, plan.p.quirks.layout);
        }
        if self.eta.len() != tnp {
            self.first_step(g)?;
        }
        let kernel = plan.kernel;
        self.clock.lap("virtual particles");
        let builds = self.nb.builds;
        self.nb
            .update::<D>(g.x.as_flattened(), &g.hsml, &kernel, plan.p.sph.max_nia)?;
        self.clock.lap(if self.nb.builds == builds {
            "pairs"
        } else {
            "pairs, new candidates"
        });
        // The floating bodies' pairs and motion.
        self.bodies_before_density(g, *dt);
        self.clock.lap("bodies");
        self.pair_steps += self.nb.niap as u64;
        let real_rows = if g.nvp > 0 { nrp } else { tnp };

        // The dummy wall and body particles' p, rho and v from the fluid (Adami et al.
        // 2012) come after (A), with the fluid's p from the new density. Nothing changes
        // rho or e after that equation of state, and the dummy particles take p and c of
        // their new rho: it is then the step's equation of state. The continuity density
        // leaves rho as it is: the equation of state then comes before (A), whose density
        // diffusion reads its p.
        let e = &plan.eos;
        let dummy_bodies = plan.bodies.as_ref().is_some_and(|b| b.dummy);
        let eos_done = plan.dummy.is_some() || dummy_bodies;
        let eos_first = eos_done && matches!(plan.density, DensityPlan::Continuity { .. });
        if eos_first {
            super::eos::eos(g, e);
            self.clock.lap("equation of state");
        }

        // (A) Density.
        let diffusion = plan.diffusion.as_ref();
        self.density(g, plan.density, diffusion, &kernel, real_rows, eos_first);
        self.clock.lap("density");
        if eos_done {
            if !eos_first {
                super::eos::eos(g, e);
                self.clock.lap("equation of state");
            }
            super::dummy_walls::ghost_sums(&self.nb, g, &mut self.s.ghost);
            self.clock.lap("dummy particles' sums");
        }
        if let Some(c) = &plan.dummy {
            let s = &self.s;
            super::dummy_walls::dummy_walls(c, g, &s.wall_v, &s.wall_n, &s.ghost, |w| {
                self.kind.get(w).is_some_and(|k| *k != Kind::Wall)
            });
        }
        self.dummy_bodies(g);
        self.clock.lap("dummy particles");
        // The kernel-gradient correction (Bonet & Lok 1999) on the new density and the
        // dummy particles' state: every pass from here on reads the corrected gradients
        // (as the literal port's), the density above the plain.
        if plan.kc {
            match D {
                1 => self.kernel_correction::<1>(g, real_rows),
                2 => self.kernel_correction::<4>(g, real_rows),
                _ => self.kernel_correction::<9>(g, real_rows),
            }
            self.clock.lap("kernel correction");
        }

        // (B) The deviator of the rate of deformation and div v, with the new density.
        let deviator = self.viscous && !plan.morris;
        self.velocity_gradients(g, deviator, plan.need_div_v, plan.kc);
        self.clock.lap("velocity gradients");

        // The equation of state (the literal layer's, per particle), unless done above.
        if !eos_done {
            super::eos::eos(g, e);
            self.clock.lap("equation of state");
        }

        // (C) Momentum and energy: pressure, viscous stress, artificial viscosity.
        let viscous = match (self.viscous, plan.morris) {
            (false, _) => Viscous::None,
            (true, false) => Viscous::Deviator,
            (true, true) => Viscous::Morris,
        };
        self.momentum(g, real_rows, plan.pa2, viscous, plan.art_visc, plan.kc);
        self.clock.lap("momentum");
        let max_phi = if plan.art_visc.is_some() && plan.time_step.ts_type != TsType::Fixed {
            self.max_phi(g)
        } else {
            0.0
        };

        // External forces: gravity, and the boundary force from the fluid particles' rows.
        let kind = std::mem::take(&mut self.kind);
        let wall = |b: usize| kind.get(b).is_none_or(|k| *k == Kind::Wall);
        self.external_force(g, plan.gravity, plan.boundary, wall);
        self.kind = kind;
        self.time_step(g, plan.time_step, max_phi, dt);
        // The bodies' loads and the normal force of Eq. (26) on the fluid.
        self.body_loads(g);
        self.clock.lap("forces, dt, loads");

        // The smoothing length (real particles), as the literal port.
        let hs = plan.hsml;
        if hs.sle != Sle::Fixed {
            if hs.discard {
                self.s.hsml_saved.clear();
                self.s.hsml_saved.extend_from_slice(&g.hsml[..nrp]);
            }
            for n in 0..nrp {
                g.hsml[n] = match hs.sle {
                    Sle::FromDensity => h_of_density::<D>(hs.sigma, g.mass[n], g.rho[n]),
                    _ => h_evolved::<D>(g.hsml[n], self.s.div_v[n], *dt),
                };
            }
        }
        self.clock.lap("smoothing length");
        if let Some(c) = plan.heat {
            self.art_heat(g, real_rows, c, plan.kc);
            self.clock.lap("artificial heat");
        }
        self.rates.avg_v.clear();
        self.rates.avg_v.resize(tnp * D, 0.0);
        if let Some(eps) = plan.xsph {
            self.xsph(g, real_rows, eps);
            self.clock.lap("xsph");
        }

        // Totals, real particles.
        let s = &self.s;
        let (c, ext) = (&s.out_c, &s.ext);
        fill(&mut self.rates.dvdt, nrp * D, |n| {
            let (i, d) = (n / D, n % D);
            c[i * (D + 1) + d] + ext[n]
        });
        let (ent, heat) = (&s.entropy, &s.heat);
        let heated = plan.heat.is_some();
        fill(&mut self.rates.dedt, nrp, |i| {
            let mut de = c[i * (D + 1) + D];
            if deviator {
                de += ent[i];
            }
            if heated {
                de += heat[i];
            }
            de
        });
        if hs.sle != Sle::Fixed && hs.discard {
            g.hsml[..nrp].copy_from_slice(&self.s.hsml_saved);
        }
        self.clock.lap("totals");
        if let Some(law) = plan.shifting {
            match D {
                1 => self.shifting::<2>(g, real_rows, law, plan.kc, *dt),
                2 => self.shifting::<6>(g, real_rows, law, plan.kc, *dt),
                _ => self.shifting::<12>(g, real_rows, law, plan.kc, *dt),
            }
            self.clock.lap("shifting");
        }
        self.bodies_after_rates(g);
        self.clock.lap("bodies");
        Ok(())
    }
}
