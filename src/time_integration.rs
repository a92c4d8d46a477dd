//! Leap-frog time integration.
//!
//! Ports SPHM `utilities/time_integration.m` and Liu & Liu `time_integration.f`
//! (subroutine `time_integration`). SPHM paper Sec. 5.4 (no numbered equation): with
//! the rates f^n of [`single_step`],
//!
//! - step 1:  e, rho, v += dt/2 f(t0);  x += dt v;
//! - step n > 1: keep e0, rho0, v0; predict e, rho, v += dt/2 f^{n-1}; evaluate f^n;
//!   e = e0 + dt de/dt;  rho = rho0 + dt drho/dt;  v = v0 + dt dv/dt;  x += dt v.
//!
//! rho is integrated only with the continuity equation; a negative e is set to 0 (both
//! originals clamp it). In 1D the `nsym` terms -nsym p v/(x rho) and -nsym rho v/x are
//! added to de/dt and drho/dt. SPHM's quirk `quirks.frozen_energy` integrates a de/dt
//! that stays zero (SPHM's local `dedt`). XSPH (`sph.avg_velocity`) is added to v as the
//! originals do (`quirks.xsph_into_velocity`) or to dx/dt only.

use crate::config::Config;
use crate::input::input;
use crate::particles::Particles;
use crate::single_step::{single_step, Method, Rates};
use crate::stability::check_state;
use anyhow::{Context, Result};

/// A run: the state, the method, and the time-stepping bookkeeping (SPHM's `tip`).
#[derive(Clone, Debug)]
pub struct Simulation {
    pub method: Method,
    pub parts: Particles,
    pub rates: Rates,
    /// Number of the last completed step (SPHM `current_ts`).
    pub its: usize,
    /// Simulated time after the last completed step.
    pub time: f64,
    /// `tip.dt`: the time step of the last completed step (or the first, before any).
    pub dt: f64,
    e_min: Vec<f64>,
    rho_min: Vec<f64>,
    v_min: Vec<f64>,
}

/// What one step did.
#[derive(Clone, Copy, Debug)]
pub struct StepInfo {
    pub its: usize,
    pub time: f64,
    pub dt: f64,
}

impl Simulation {
    /// The initial state of `cfg.example` at step `tip.nstart`.
    pub fn new(cfg: &Config) -> Result<Self> {
        cfg.validate()?;
        let parts = input(cfg);
        Ok(Self::from_particles(cfg, parts))
    }

    /// A run that starts from the given particles.
    pub fn from_particles(cfg: &Config, parts: Particles) -> Self {
        Simulation {
            method: Method::new(cfg),
            parts,
            rates: Rates::default(),
            its: cfg.tip.nstart,
            time: 0.0,
            dt: cfg.tip.dt,
            e_min: Vec::new(),
            rho_min: Vec::new(),
            v_min: Vec::new(),
        }
    }

    /// The configuration of this run.
    pub fn cfg(&self) -> &Config {
        &self.method.cfg
    }

    /// One pass of the time loop; fails (and says where) when the state goes bad.
    pub fn step(&mut self) -> Result<StepInfo> {
        // One hand-over to rayon's pool per step, not one per parallel pass (callers
        // running many steps do better still with the whole loop in `in_pool`).
        crate::pair_loop::in_pool(|| self.step_checked())
    }

    fn step_checked(&mut self) -> Result<StepInfo> {
        let its = self.its + 1;
        match self.parts.dim {
            1 => self.step_dim::<1>(),
            2 => self.step_dim::<2>(),
            _ => self.step_dim::<3>(),
        }
        .with_context(|| format!("at step {its}"))?;
        check_state(&self.parts, &self.method.cfg.geom, self.its)?;
        Ok(StepInfo {
            its: self.its,
            time: self.time,
            dt: self.dt,
        })
    }

    fn step_dim<const D: usize>(&mut self) -> Result<()> {
        let its = self.its + 1;
        let cfg = &self.method.cfg;
        let nrp = self.parts.nrp;
        let nsym = cfg.geom.nsym as f64;
        let sum_density = cfg.sph.sum_density;
        let frozen = cfg.quirks.frozen_energy;
        let xsph = cfg.sph.avg_velocity;
        let xsph_into_v = cfg.quirks.xsph_into_velocity;
        let p = &mut self.parts;
        let r = &mut self.rates;

        if its != 1 {
            let dt = self.dt;
            self.e_min.clear();
            self.e_min
                .extend_from_slice(&p.e.as_slice().expect("contiguous")[..nrp]);
            for i in 0..nrp {
                let de = energy_rate(p, r, i, nsym, frozen);
                p.e[i] += (dt / 2.0) * de;
                clamp_energy(p, i);
            }
            if !sum_density {
                self.rho_min.clear();
                self.rho_min
                    .extend_from_slice(&p.rho.as_slice().expect("contiguous")[..nrp]);
                for i in 0..nrp {
                    let drho = density_rate(p, r, i, nsym);
                    p.rho[i] += (dt / 2.0) * drho;
                }
            }
            let v = p.v.as_slice_mut().expect("standard layout");
            self.v_min.clear();
            self.v_min.extend_from_slice(&v[..nrp * D]);
            for n in 0..nrp * D {
                v[n] += (dt / 2.0) * r.dvdt[n];
            }
        }

        single_step::<D>(p, &self.method, &mut self.dt, r)?;
        let dt = self.dt;

        for i in 0..nrp {
            let de = energy_rate(p, r, i, nsym, frozen);
            p.e[i] = if its == 1 {
                p.e[i] + (dt / 2.0) * de
            } else {
                self.e_min[i] + dt * de
            };
            clamp_energy(p, i);
        }
        if !sum_density {
            for i in 0..nrp {
                let drho = density_rate(p, r, i, nsym);
                p.rho[i] = if its == 1 {
                    p.rho[i] + (dt / 2.0) * drho
                } else {
                    self.rho_min[i] + dt * drho
                };
            }
        }
        let v = p.v.as_slice_mut().expect("standard layout");
        let x = p.x.as_slice_mut().expect("standard layout");
        for n in 0..nrp * D {
            let mut vn = if its == 1 {
                v[n] + (dt / 2.0) * r.dvdt[n]
            } else {
                self.v_min[n] + dt * r.dvdt[n]
            };
            if xsph && xsph_into_v {
                vn += r.avg_v[n];
            }
            v[n] = vn;
            x[n] += dt * vn;
            if xsph && !xsph_into_v {
                x[n] += dt * r.avg_v[n];
            }
        }
        self.time += dt;
        self.its = its;
        Ok(())
    }
}

/// de_i/dt as the integrator uses it: SPHM's frozen zero or `tip.dedt`, plus the 1D
/// symmetry term -nsym p v / (x rho).
#[inline]
fn energy_rate(p: &Particles, r: &Rates, i: usize, nsym: f64, frozen: bool) -> f64 {
    let de = if frozen { 0.0 } else { r.dedt[i] };
    if nsym != 0.0 {
        de + -nsym * p.p[i] * p.v[[i, 0]] / (p.x[[i, 0]] * p.rho[i])
    } else {
        de
    }
}

/// drho_i/dt plus the 1D symmetry term -nsym rho v / x.
#[inline]
fn density_rate(p: &Particles, r: &Rates, i: usize, nsym: f64) -> f64 {
    if nsym != 0.0 {
        r.drhodt[i] + -nsym * p.rho[i] * p.v[[i, 0]] / p.x[[i, 0]]
    } else {
        r.drhodt[i]
    }
}

/// Both originals: "If the energy so computed is negative, then set it to zero".
#[inline]
fn clamp_energy(p: &mut Particles, i: usize) {
    if p.e[i] < 0.0 {
        p.e[i] = 0.0;
    }
}
