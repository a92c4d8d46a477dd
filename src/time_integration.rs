//! Ports SPHM `utilities/time_integration.m` and Liu & Liu `time_integration.f`
//! (subroutine `time_integration`). SPHM paper Sec. 5.4 (no numbered equation): with
//! the rates f^n of [`single_step`],
//!
//! Leap-frog time integration.
//!
//! ```text
//! step 1:      e, rho, v += dt/2 f(t0);                             x += dt v
//! step n > 1:  e0, rho0, v0 kept;  e, rho, v += dt/2 f^{n-1};  f^n = single_step;
//!              e = e0 + dt de/dt;  rho = rho0 + dt drho/dt;  v = v0 + dt dv/dt;  x += dt v
//! ```
//!
//! rho is integrated only with the continuity equation; a negative e is set to 0 (both
//! originals clamp it). In 1D the `geom.nsym` terms -nsym p v/(x rho) and -nsym rho v/x
//! are added to de/dt and drho/dt. SPHM integrates a local `dedt` that stays zero
//! (`quirks.frozen_energy`). XSPH (`sph.avg_velocity`) is added to v as the originals do
//! (`quirks.xsph_into_velocity`), or to dx/dt only. A step is [`predictor`],
//! [`single_step`], [`corrector`].
//!
//! Input: the state, the parameters and the last step's rates. Output: the state one
//! step later ([`time_step`]), or `tip.max_nts` steps later ([`time_integration`]).

use crate::input::input;
use crate::parameters::Parameters;
use crate::particles::Particles;
use crate::single_step::{single_step, Rates};
use anyhow::{bail, Context, Result};
use std::ops::ControlFlow;

/// SPHM's `tip` while a run goes: the step counter, the time and the last rates.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeState<const D: usize> {
    /// Number of the last completed step (SPHM `current_ts`).
    pub its: usize,
    /// Simulated time after the last completed step.
    pub time: f64,
    /// `tip.dt`: the time step of the last completed step (or the first, before any).
    pub dt: f64,
    /// The rates of the last step, which the next step's predictor reads.
    pub rates: Rates<D>,
}

impl<const D: usize> TimeState<D> {
    /// Before the first step of a run that starts at step `tip.nstart`.
    pub fn start(p: &Parameters) -> Self {
        TimeState {
            its: p.tip.nstart,
            time: 0.0,
            dt: p.tip.dt,
            rates: Rates::default(),
        }
    }
}

/// The state before step 1 (`step_00000` of a run; the paper's Fig. 12 for the cavity):
/// the example's particles from [`input`], virtual ones placed.
pub fn initial_state<const D: usize>(p: &Parameters) -> Particles<D> {
    input(p)
}

/// SPHM `time_integration`: `tip.max_nts` steps from `ts`, calling `after_step` after
/// each (where SPHM records its histories); it may stop the loop.
pub fn time_integration<const D: usize>(
    geom: &mut Particles<D>,
    p: &Parameters,
    ts: &mut TimeState<D>,
    mut after_step: impl FnMut(&Particles<D>, &TimeState<D>) -> Result<ControlFlow<()>>,
) -> Result<()> {
    let last = ts.its + p.tip.max_nts;
    while ts.its < last {
        time_step(geom, p, ts)?;
        if after_step(geom, ts)?.is_break() {
            break;
        }
    }
    Ok(())
}

/// One pass of SPHM's time loop: step `ts.its + 1`.
pub fn time_step<const D: usize>(
    geom: &mut Particles<D>,
    p: &Parameters,
    ts: &mut TimeState<D>,
) -> Result<()> {
    let its = ts.its + 1;
    let start = predictor(geom, p, ts)?;
    ts.rates = single_step(geom, p, &mut ts.dt).with_context(|| format!("at step {its}"))?;
    corrector(geom, p, ts, &start);
    ts.time += ts.dt;
    ts.its = its;
    Ok(())
}

/// e, rho and v at the start of a step (`e_min`, `rho_min`, `v_min` of the originals;
/// empty at step 1).
#[derive(Clone, Debug, Default)]
pub struct StepStart<const D: usize> {
    pub e: Vec<f64>,
    pub rho: Vec<f64>,
    pub v: Vec<[f64; D]>,
    /// Whether this is step 1 (which goes dt/2 from the current state).
    pub first: bool,
}

/// The first half of step `ts.its + 1` before `single_step`: at step n > 1, keep e0,
/// rho0, v0 and predict e, rho, v to the half step with the last step's rates.
pub fn predictor<const D: usize>(
    geom: &mut Particles<D>,
    p: &Parameters,
    ts: &TimeState<D>,
) -> Result<StepStart<D>> {
    let its = ts.its + 1;
    let (sph, q) = (&p.sph, &p.quirks);
    let nrp = geom.nrp;
    let nsym = p.geom.nsym.code() as f64;
    let mut start = StepStart {
        first: its == 1,
        ..StepStart::default()
    };
    if start.first {
        return Ok(start);
    }
    need_rates(its, ts.rates.dvdt.len() == nrp)?;
    let dt = ts.dt;
    start.e = geom.e[..nrp].to_vec();
    for i in 0..nrp {
        let de = energy_rate(geom, ts.rates.dedt[i], i, nsym, q.frozen_energy);
        geom.e[i] = clamp_energy(half_step(geom.e[i], de, dt));
    }
    if !sph.sum_density {
        start.rho = geom.rho[..nrp].to_vec();
        for i in 0..nrp {
            let drho = density_rate(geom, ts.rates.drhodt[i], i, nsym);
            geom.rho[i] = half_step(geom.rho[i], drho, dt);
        }
    }
    start.v = geom.v[..nrp].to_vec();
    for i in 0..nrp {
        for d in 0..D {
            geom.v[i][d] = half_step(geom.v[i][d], ts.rates.dvdt[i][d], dt);
        }
    }
    Ok(start)
}

/// The second half of the step after `single_step`: e, rho, v a whole step on from
/// `start` with the new rates `ts.rates` (step 1: dt/2 from the current state), and x.
pub fn corrector<const D: usize>(
    geom: &mut Particles<D>,
    p: &Parameters,
    ts: &TimeState<D>,
    start: &StepStart<D>,
) {
    let (sph, q) = (&p.sph, &p.quirks);
    let nrp = geom.nrp;
    let nsym = p.geom.nsym.code() as f64;
    let first = start.first;
    let (dt, r) = (ts.dt, &ts.rates);
    // Step 1 goes dt/2 from the current state; later steps dt from the step's start.
    for i in 0..nrp {
        let de = energy_rate(geom, r.dedt[i], i, nsym, q.frozen_energy);
        let e0 = if first { 0.0 } else { start.e[i] };
        geom.e[i] = clamp_energy(leap_frog(first, geom.e[i], e0, de, dt));
    }
    if !sph.sum_density {
        for i in 0..nrp {
            let drho = density_rate(geom, r.drhodt[i], i, nsym);
            let rho0 = if first { 0.0 } else { start.rho[i] };
            geom.rho[i] = leap_frog(first, geom.rho[i], rho0, drho, dt);
        }
    }
    let xsph = XsphInto::of(sph.avg_velocity, q.xsph_into_velocity);
    for i in 0..nrp {
        for d in 0..D {
            let v0 = if first { 0.0 } else { start.v[i][d] };
            let (x, v) = (&mut geom.x[i][d], &mut geom.v[i][d]);
            advance(first, x, v, v0, r.dvdt[i][d], r.avg_v[i][d], dt, xsph);
        }
    }
}

/// Fails unless the rates of the last step are there (`have`): step `its` > 1 reads them.
pub fn need_rates(its: usize, have: bool) -> Result<()> {
    if its > 1 && !have {
        bail!(
            "step {its} needs the rates of step {} (SPHM's tip.dvdt), which this state does \
             not have: a run starts at step 1 (tip.nstart = 0) or continues with --restart",
            its - 1
        );
    }
    Ok(())
}

/// de_i/dt as the integrator uses it: SPHM's frozen zero or `tip.dedt(i)` (`dedt_i`),
/// plus the 1D symmetry term -nsym p v / (x rho).
pub fn energy_rate<const D: usize>(
    geom: &Particles<D>,
    dedt_i: f64,
    i: usize,
    nsym: f64,
    frozen: bool,
) -> f64 {
    let de = if frozen { 0.0 } else { dedt_i };
    if nsym != 0.0 {
        de + -nsym * geom.p[i] * geom.v[i][0] / (geom.x[i][0] * geom.rho[i])
    } else {
        de
    }
}

/// drho_i/dt (`drhodt_i`) plus the 1D symmetry term -nsym rho v / x.
pub fn density_rate<const D: usize>(
    geom: &Particles<D>,
    drhodt_i: f64,
    i: usize,
    nsym: f64,
) -> f64 {
    if nsym != 0.0 {
        drhodt_i + -nsym * geom.rho[i] * geom.v[i][0] / geom.x[i][0]
    } else {
        drhodt_i
    }
}

/// The predictor of a step n > 1: `value` half a step on at `rate`.
pub fn half_step(value: f64, rate: f64, dt: f64) -> f64 {
    value + (dt / 2.0) * rate
}

/// The leap-frog's update of a value at `rate`: step 1 goes dt/2 from the value `now`,
/// later steps dt from `start`, the value at the step's start.
pub fn leap_frog(first: bool, now: f64, start: f64, rate: f64, dt: f64) -> f64 {
    if first {
        now + (dt / 2.0) * rate
    } else {
        start + dt * rate
    }
}

/// Where XSPH's correction goes (`sph.avg_velocity`, `quirks.xsph_into_velocity`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum XsphInto {
    Nowhere,
    /// Into v, as both originals.
    Velocity,
    /// Into dx/dt only.
    Position,
}

impl XsphInto {
    /// Of the switches: XSPH on, and into v.
    pub fn of(on: bool, into_velocity: bool) -> Self {
        match (on, into_velocity) {
            (false, _) => XsphInto::Nowhere,
            (true, true) => XsphInto::Velocity,
            (true, false) => XsphInto::Position,
        }
    }
}

/// One component of a particle's v and x over the step: v by [`leap_frog`] from `v0`
/// at `dvdt`, XSPH's `avg_v` added to v or to dx/dt, x += dt v.
#[allow(clippy::too_many_arguments)]
pub fn advance(
    first: bool,
    x: &mut f64,
    v: &mut f64,
    v0: f64,
    dvdt: f64,
    avg_v: f64,
    dt: f64,
    xsph: XsphInto,
) {
    let nv = leap_frog(first, *v, v0, dvdt, dt);
    *v = if xsph == XsphInto::Velocity {
        nv + avg_v
    } else {
        nv
    };
    *x += dt * *v;
    if xsph == XsphInto::Position {
        *x += dt * avg_v;
    }
}

/// Both originals: "If the energy so computed is negative, then set it to zero".
pub fn clamp_energy(e: f64) -> f64 {
    if e < 0.0 {
        0.0
    } else {
        e
    }
}
