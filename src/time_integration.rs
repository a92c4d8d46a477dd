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
use crate::pair_loop::per_block;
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

        if its != 1 {
            // Predict e, rho, v to the half step, keeping e0, rho0, v0.
            let dt = self.dt;
            let (p, r) = (&mut self.parts, &self.rates);
            let keep = |kept: &mut Vec<f64>, y: &[f64]| {
                kept.resize(y.len(), 0.0);
                per_block(kept, 1, |first, block| {
                    block.copy_from_slice(&y[first..first + block.len()])
                });
            };
            keep(&mut self.e_min, &p.e.as_slice().expect("contiguous")[..nrp]);
            if !sum_density {
                keep(
                    &mut self.rho_min,
                    &p.rho.as_slice().expect("contiguous")[..nrp],
                );
            }
            keep(
                &mut self.v_min,
                &p.v.as_slice().expect("standard layout")[..nrp * D],
            );
            kick_e_rho::<D>(p, r, dt, None, (nsym, frozen, sum_density));
            let v = p.v.as_slice_mut().expect("standard layout");
            kick(&mut v[..nrp * D], D, None, dt, |n, _| r.dvdt[n], |_, v| v);
        }

        single_step::<D>(&mut self.parts, &self.method, &mut self.dt, &mut self.rates)?;
        let dt = self.dt;
        let (p, r) = (&mut self.parts, &self.rates);
        // Step 1 goes dt/2 from the current state; later steps dt from the step's start.
        let later = its != 1;
        let from = later.then_some((&self.e_min[..], &self.rho_min[..]));
        kick_e_rho::<D>(p, r, dt, from, (nsym, frozen, sum_density));
        // v, then x with the new v (as the originals' one loop does, element by element).
        let v = p.v.as_slice_mut().expect("standard layout");
        let xsph_v = xsph && xsph_into_v;
        kick(
            &mut v[..nrp * D],
            D,
            later.then_some(&self.v_min[..]),
            dt,
            |n, _| r.dvdt[n],
            |n, v| {
                if xsph_v {
                    v + r.avg_v[n]
                } else {
                    v
                }
            },
        );
        let v = p.v.as_slice().expect("standard layout");
        let x = p.x.as_slice_mut().expect("standard layout");
        per_block(&mut x[..nrp * D], D, |first, x| {
            for (k, x) in x.iter_mut().enumerate() {
                let n = first * D + k;
                *x += dt * v[n];
                if xsph && !xsph_into_v {
                    *x += dt * r.avg_v[n];
                }
            }
        });
        self.time += dt;
        self.its = its;
        Ok(())
    }
}

/// The leap-frog kicks of e and, with the continuity density, rho of the real particles
/// (e first: its 1D symmetry term uses rho before the kick), from the current state
/// (`from` None: the predictor, and step 1) or from (e0, rho0) kept at the step's start.
/// `(nsym, frozen, sum_density)`: `geom.nsym`, `quirks.frozen_energy`, `sph.sum_density`.
fn kick_e_rho<const D: usize>(
    p: &mut Particles,
    r: &Rates,
    dt: f64,
    from: Option<(&[f64], &[f64])>,
    (nsym, frozen, sum_density): (f64, bool, bool),
) {
    let nrp = p.nrp;
    let rho = p.rho.as_slice().expect("contiguous");
    let rates = RateInputs::<D>::new(&p.p, &p.v, &p.x, r, nsym, frozen);
    let e = p.e.as_slice_mut().expect("contiguous");
    kick(
        &mut e[..nrp],
        1,
        from.map(|f| f.0),
        dt,
        |i, _| rates.energy(i, rho[i]),
        |_, e| clamp_energy(e),
    );
    if !sum_density {
        let rho = p.rho.as_slice_mut().expect("contiguous");
        kick(
            &mut rho[..nrp],
            1,
            from.map(|f| f.1),
            dt,
            |i, rho| rates.density(i, rho),
            |_, rho| rho,
        );
    }
}

/// One leap-frog kick of `y` (rows of `width` numbers, in parallel blocks): element n
/// becomes `then(n, y_n + dt/2 f)` when `from` is `None` (the predictor, and step 1) and
/// `then(n, from_n + dt f)` otherwise, with its rate f = `rate(n, y_n)` (n: the element;
/// with `width` 1, the particle).
fn kick(
    y: &mut [f64],
    width: usize,
    from: Option<&[f64]>,
    dt: f64,
    rate: impl Fn(usize, f64) -> f64 + Sync,
    then: impl Fn(usize, f64) -> f64 + Sync,
) {
    per_block(y, width, |first, y| {
        for (k, y) in y.iter_mut().enumerate() {
            let n = first * width + k;
            let f = rate(n, *y);
            let next = match from {
                None => *y + (dt / 2.0) * f,
                Some(y0) => y0[n] + dt * f,
            };
            *y = then(n, next);
        }
    });
}

/// What de/dt and drho/dt need besides e and rho themselves: the rates of
/// [`single_step`] and, for the 1D symmetry terms, p, v, x.
struct RateInputs<'a, const D: usize> {
    dedt: &'a [f64],
    drhodt: &'a [f64],
    p: &'a [f64],
    v: &'a [f64],
    x: &'a [f64],
    nsym: f64,
    frozen: bool,
}

impl<'a, const D: usize> RateInputs<'a, D> {
    fn new(
        p: &'a ndarray::Array1<f64>,
        v: &'a ndarray::Array2<f64>,
        x: &'a ndarray::Array2<f64>,
        r: &'a Rates,
        nsym: f64,
        frozen: bool,
    ) -> Self {
        RateInputs {
            dedt: &r.dedt,
            drhodt: &r.drhodt,
            p: p.as_slice().expect("contiguous"),
            v: v.as_slice().expect("standard layout"),
            x: x.as_slice().expect("standard layout"),
            nsym,
            frozen,
        }
    }

    /// de_i/dt as the integrator uses it: SPHM's frozen zero or `tip.dedt`, plus the 1D
    /// symmetry term -nsym p v / (x rho) (`rho`: rho_i).
    #[inline(always)]
    fn energy(&self, i: usize, rho: f64) -> f64 {
        let de = if self.frozen { 0.0 } else { self.dedt[i] };
        if self.nsym != 0.0 {
            de + -self.nsym * self.p[i] * self.v[i * D] / (self.x[i * D] * rho)
        } else {
            de
        }
    }

    /// drho_i/dt plus the 1D symmetry term -nsym rho v / x (`rho`: rho_i).
    #[inline(always)]
    fn density(&self, i: usize, rho: f64) -> f64 {
        if self.nsym != 0.0 {
            self.drhodt[i] + -self.nsym * rho * self.v[i * D] / self.x[i * D]
        } else {
            self.drhodt[i]
        }
    }
}

/// Both originals: "If the energy so computed is negative, then set it to zero".
#[inline(always)]
fn clamp_energy(e: f64) -> f64 {
    if e < 0.0 {
        0.0
    } else {
        e
    }
}
