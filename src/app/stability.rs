//! Ports no original routine: detection of a run that has gone bad, after every step.
//!
//! Neither original checks its state: a blow-up writes garbage (Liu & Liu's shock tube
//! with `sle = 1` reaches positions of 1e13 within 40 steps). Here each step ends with
//! a check of every real particle: all fields finite (position, velocity, density,
//! pressure, sound speed, energy, smoothing length), density > 0, energy >= 0, smoothing
//! length > 0, and the position inside the allowed region of Liu & Liu's `param.inc`
//! (`geom.x_mingeom` .. `geom.x_maxgeom`, likewise y and z). The error names the step,
//! the particle (1-based, as in the originals), the quantity and its value.
//!
//! A negative energy cannot arise during a run: both originals (and this port, in
//! `time_integration`) clamp a negative e to 0 after every update, which hides an energy
//! deficit rather than reporting it; so after a step this check cannot fire (it guards
//! states checked outside the integrator, e.g. particles built by hand).
//! The virtual particles are not checked: they are regenerated from the walls at every
//! step (shear cavity) and carry no integrated state. `sph.max_nia` overflow is caught
//! by [`crate::direct_find`] and reported with the step by `Simulation::step`.
//! Cost: one pass over the real particles, negligible beside the pair sums.

use crate::parameters::Geom;
use crate::particles::Particles;
use anyhow::Result;

/// A state that a run cannot go on from: the message names the step, the particle and
/// the quantity. (`sphm` exits with 1 on it, as on a comparison beyond its tolerance.)
#[derive(Clone, Debug, PartialEq)]
pub struct Unstable(pub String);

impl std::fmt::Display for Unstable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Unstable {}

/// `return Err(Unstable(..))` with a formatted message.
macro_rules! unstable_bail {
    ($($arg:tt)*) => {
        return Err(Unstable(format!($($arg)*)).into())
    };
}
use rayon::prelude::*;

/// Fail on the first real particle whose state is unphysical. The particles are
/// checked in parallel; the one reported is the first in index order, as a serial loop
/// would find it.
pub fn check_state<const D: usize>(p: &Particles<D>, geom: &Geom, step: usize) -> Result<()> {
    let limits = [
        (geom.x_mingeom, geom.x_maxgeom),
        (geom.y_mingeom, geom.y_maxgeom),
        (geom.z_mingeom, geom.z_maxgeom),
    ];
    // A cheap test on slices first; the messages only for the particle that fails it.
    let (x, v) = (p.x.as_flattened(), p.v.as_flattened());
    let (rho, pr, c, e, h) = (&p.rho, &p.p, &p.c, &p.e, &p.hsml);
    let dim = D;
    // Every test of the particles `a..b`, without short cuts (no branch per test: the
    // loops run in SIMD registers).
    let sound = |a: usize, b: usize| {
        let scalars = (rho[a..b].iter().zip(&pr[a..b]).zip(&c[a..b]))
            .zip(e[a..b].iter().zip(&h[a..b]))
            .fold(true, |ok, (((&rho, &p), &c), (&e, &h))| {
                ok & (rho > 0.0)
                    & rho.is_finite()
                    & p.is_finite()
                    & c.is_finite()
                    & (e >= 0.0)
                    & e.is_finite()
                    & (h > 0.0)
                    & h.is_finite()
            });
        // Positions inside the region, finite, and finite velocities, D known.
        fn inside<const D: usize>(x: &[f64], v: &[f64], limits: &[(f64, f64); 3]) -> bool {
            let rows = x.chunks_exact(D).zip(v.chunks_exact(D));
            rows.fold(true, |mut ok, (x, v)| {
                for d in 0..D {
                    ok &= v[d].is_finite()
                        & (x[d] >= limits[d].0)
                        & (x[d] <= limits[d].1)
                        & x[d].is_finite();
                }
                ok
            })
        }
        let (x, v) = (&x[a * dim..b * dim], &v[a * dim..b * dim]);
        scalars
            & match dim {
                1 => inside::<1>(x, v, &limits),
                2 => inside::<2>(x, v, &limits),
                _ => inside::<3>(x, v, &limits),
            }
    };
    // Blocks of particles in parallel; the first bad block, then its first bad particle.
    let blocks = p.nrp.div_ceil(PARTICLES_PER_TASK);
    let block = |b: usize| b * PARTICLES_PER_TASK..((b + 1) * PARTICLES_PER_TASK).min(p.nrp);
    let bad_block = |b: &usize| {
        let r = block(*b);
        !sound(r.start, r.end)
    };
    let first_bad = if blocks > 1 {
        (0..blocks).into_par_iter().find_first(bad_block)
    } else {
        // (A plain loop: waking a thread costs more than checking one block.)
        (0..blocks).find(bad_block)
    }
    .and_then(|b| block(b).find(|&i| !sound(i, i + 1)));
    match first_bad {
        // (The two tests accept the same states: the detailed one then fails too.)
        Some(i) => check_particle(p, &limits, step, i),
        None => Ok(()),
    }
}

/// Real particles per rayon task in [`check_state`] (about as long as handing a task to
/// another thread takes, a few microseconds).
const PARTICLES_PER_TASK: usize = 1024;

/// The checks of one particle (index `i`), with the message of the first that fails.
fn check_particle<const D: usize>(
    p: &Particles<D>,
    limits: &[(f64, f64); 3],
    step: usize,
    i: usize,
) -> Result<()> {
    let axes = ["x", "y", "z"];
    let n = i + 1;
    for d in 0..D {
        let (xv, vv) = (p.x[i][d], p.v[i][d]);
        if !xv.is_finite() {
            unstable_bail!(
                "{}",
                unstable(step, n, &format!("position {}", axes[d]), xv)
            );
        }
        if !vv.is_finite() {
            unstable_bail!(
                "{}",
                unstable(step, n, &format!("velocity v{}", axes[d]), vv)
            );
        }
        let (lo, hi) = limits[d];
        if xv < lo || xv > hi {
            unstable_bail!(
                "unstable at step {step}: particle {n} left the allowed region: \
                 {} = {xv:e} outside [{lo}, {hi}] (geom.{}_mingeom .. geom.{}_maxgeom)",
                axes[d],
                axes[d],
                axes[d]
            );
        }
    }
    for (name, value, positive) in [
        ("density rho", p.rho[i], true),
        ("pressure p", p.p[i], false),
        ("sound speed c", p.c[i], false),
        ("specific internal energy e", p.e[i], false),
        ("smoothing length hsml", p.hsml[i], true),
    ] {
        if !value.is_finite() {
            unstable_bail!("{}", unstable(step, n, name, value));
        }
        if positive && value <= 0.0 {
            unstable_bail!(
                "unstable at step {step}: particle {n} has non-positive {name} = {value:e}"
            );
        }
    }
    if p.e[i] < 0.0 {
        unstable_bail!(
            "unstable at step {step}: particle {n} has negative specific internal energy \
             e = {:e} (the integrator clamps e to 0 after every update, as both originals \
             do, so this state was not made by a step)",
            p.e[i]
        );
    }
    Ok(())
}

fn unstable(step: usize, n: usize, what: &str, value: f64) -> String {
    format!("unstable at step {step}: particle {n} has non-finite {what} = {value}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::config::Profile;
    use crate::app::profiles::preset;
    use crate::parameters::Example;

    /// Over several blocks of particles, the first bad particle in index order is the one
    /// reported, whichever block is checked first.
    #[test]
    fn reports_the_first_bad_particle_across_blocks() {
        let geom = preset(Example::ShockTube, Profile::Corrected).unwrap().geom;
        let n = 3 * PARTICLES_PER_TASK + 17;
        let mut p = Particles::<1>::zeros(n, 0);
        p.rho.fill(1.0);
        p.hsml.fill(0.01);
        assert!(check_state(&p, &geom, 7).is_ok());
        p.v[n - 3][0] = f64::NAN;
        p.rho[PARTICLES_PER_TASK + 5] = -1.0;
        p.e[2 * PARTICLES_PER_TASK + 1] = f64::INFINITY;
        let e = check_state(&p, &geom, 7).unwrap_err().to_string();
        let first = PARTICLES_PER_TASK + 5 + 1;
        assert!(
            e.contains(&format!(
                "step 7: particle {first} has non-positive density"
            )),
            "{e}"
        );
    }
}
