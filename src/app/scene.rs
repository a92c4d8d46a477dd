//! Ports no original routine: what a run may do in its scene: where its particles may be,
//! how fast they may move, and which energy they may not exceed.
//!
//! Neither original checks a run against its scene (Liu & Liu's `param.inc` has one
//! allowed region of +-10 m for every example, which a 1 mm cavity leaves only long after
//! it has blown up). [`Scene::of`] takes the limits from the example's own geometry and
//! fluid, [`check_scene`] tests a state against them after every step (and on the state
//! a run starts or restarts from):
//!
//! - **walls**: the shear cavity's four walls at 0 and L; a real particle beyond one has
//!   crossed it, and the error names the wall;
//! - **region**: along the axes without walls, the particles' initial extent plus
//!   [`REGION_MARGIN_H`] smoothing lengths, growing with the speed limit times the
//!   elapsed time (a particle cannot leave it without breaking the speed limit first,
//!   unless it jumps);
//! - **speed**: artificial water moves far below its sound speed c0 (Mach 0.1 in the
//!   cavity); the limit is [`WATER_SPEED_LIMIT`] c0 (SPHM's own cavity, with its adaptive
//!   time step, peaks at 1.4 c0 near step 2660 and stays bounded to step 10000; a blow-up
//!   passes 3 c0 within a few steps). A gas expanding into vacuum reaches at most the
//!   escape speed 2 c/(gamma - 1); the limit is [`SPEED_LIMIT_FACTOR`] times that of the
//!   hottest initial particle (the dam collapse's gas as the shock tube's). In an open
//!   scene (no walls) under gravity (`sph.ext_force` and `sph.gravity_force`) a particle
//!   may besides gain |g| t in free fall: the limit grows by |g| t, the region's reach by
//!   |g| t^2/2 (a walled scene's fluid cannot fall freely: its limit stays, so that
//!   artificial water collapsing faster than 3 c0 under gravity in the cavity is stopped);
//! - **energy**: a scene that nothing drives (no moving wall, no inflow) cannot gain
//!   energy; sum m (|v|^2/2 + e - g . x) (the potential energy only under gravity) above
//!   the start's by more than [`ENERGY_GROWTH`] of it is a blow-up (the cavity's lid does
//!   work, so it is not checked there).
//!
//! The dam collapse's walls (a floor of 75 m, a wall of 27.5 m) end where the gas may
//! pass them (over the wall's top, past the floor's end), so its scene has none: only
//! the region, the speed and the energy.
//!
//! - **bodies** (`[[body]]`): a floating body's boundary particle beyond a wall (the body
//!   left the tank), a fluid particle inside a body.
//!
//! Each failure is an [`Unstable`] error naming the step, the particle (1-based) and the
//! quantity.

use crate::app::config::Config;
use crate::app::stability::Unstable;
use crate::examples::shear_cavity::SIDE;
use crate::parameters::{Example, FluidType};
use crate::particles::Particles;
use anyhow::Result;

/// Smoothing lengths beyond the initial extent that a particle of an open scene may be.
pub const REGION_MARGIN_H: f64 = 4.0;
/// A gas particle may move this many times the escape speed of the hottest initial
/// particle.
pub const SPEED_LIMIT_FACTOR: f64 = 2.0;
/// The speed limit of artificial water, in units of its sound speed c0.
pub const WATER_SPEED_LIMIT: f64 = 3.0;
/// Relative growth of the total energy of an undriven scene that counts as a blow-up.
pub const ENERGY_GROWTH: f64 = 0.1;

/// One straight wall: the fluid stays on one side of `axis = position`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    pub name: String,
    pub axis: usize,
    pub position: f64,
    /// True when the fluid lies above the wall (`x[axis] >= position`).
    pub fluid_above: bool,
}

impl Wall {
    /// Whether a point whose coordinate along the wall's axis is `x` lies behind the wall.
    #[inline]
    pub fn crossed_by(&self, x: f64) -> bool {
        if self.fluid_above {
            x < self.position
        } else {
            x > self.position
        }
    }
}

/// The limits of a run's scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The example's walls.
    pub walls: Vec<Wall>,
    /// Initial extent of the particles per axis, widened by the margin.
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// Largest allowed speed of a particle at the start (m/s).
    pub speed_limit: f64,
    /// |g| when gravity acts in an open scene, else 0: the speed limit grows by
    /// `gravity` t (m/s^2).
    pub gravity: f64,
    /// The signed gravity along the last axis (`sph.g`) when it acts, else 0: the
    /// potential energy of a particle is -m g x_last.
    pub g_last_axis: f64,
    /// Energy m (|v|^2/2 + e) of each real particle at the start, where the scene cannot
    /// gain energy.
    pub energy_start: Option<Vec<f64>>,
    /// The floating bodies (`[[body]]`): none may leave the tank, no fluid particle may
    /// enter one.
    pub bodies: Vec<crate::paper::rigid_body::BodySpec>,
    /// Each 3D body's particles in its own frame
    /// ([`crate::beyond::dummy_body_3d::all_points`] of the fluid's spacing and dummy
    /// layers, [`crate::scene::walls::body_fill`]; its state is read from them; empty in
    /// 2D).
    pub body_points: Vec<Vec<[f64; 3]>>,
}

/// m_i (|v_i|^2/2 + e_i - g x_i,last) of real particle i, with `g` the gravity along
/// the last axis (0 without gravity).
fn particle_energy<const D: usize>(p: &Particles<D>, i: usize, g: f64) -> f64 {
    let v2: f64 = p.v[i].iter().map(|v| v * v).sum();
    p.mass[i] * (0.5 * v2 + p.e[i] - g * p.x[i][D - 1])
}

/// m_i (|v_i|^2/2 + e_i - g x_i,last) of each real particle.
pub fn particle_energies<const D: usize>(p: &Particles<D>, g: f64) -> Vec<f64> {
    (0..p.nrp).map(|i| particle_energy(p, i, g)).collect()
}

/// sum over the real particles of m (|v|^2/2 + e - g x_last).
pub fn total_energy<const D: usize>(p: &Particles<D>, g: f64) -> f64 {
    particle_energies(p, g).iter().sum()
}

impl Scene {
    /// The scene of `cfg`'s example, from the state `p` the run starts from.
    pub fn of<const D: usize>(cfg: &Config, p: &Particles<D>) -> Scene {
        let walls = match cfg.example {
            Example::ShearCavity => cavity_walls(),
            _ => crate::scene::walls::scene_walls::<D>(&cfg.setup())
                .into_iter()
                .map(|w| Wall {
                    name: w.name,
                    axis: w.axis,
                    position: w.position,
                    fluid_above: w.fluid_above,
                })
                .collect(),
        };
        let max_h = p.hsml[..p.nrp].iter().fold(0.0f64, |a, &h| a.max(h));
        let margin = REGION_MARGIN_H * max_h;
        let mut lower = vec![f64::INFINITY; D];
        let mut upper = vec![f64::NEG_INFINITY; D];
        for x in &p.x[..p.nrp] {
            for d in 0..D {
                lower[d] = lower[d].min(x[d] - margin);
                upper[d] = upper[d].max(x[d] + margin);
            }
        }
        let speed_limit = match cfg.flp.fluid_type {
            FluidType::Water => WATER_SPEED_LIMIT * cfg.flp.c_art_water,
            FluidType::Gas => {
                let g = cfg.flp.gamma;
                let c_max = (0..p.nrp)
                    .map(|i| (g * (g - 1.0) * p.e[i]).sqrt())
                    .fold(0.0f64, f64::max);
                SPEED_LIMIT_FACTOR * 2.0 / (g - 1.0) * c_max
            }
        };
        let g = if cfg.sph.ext_force && cfg.sph.gravity_force {
            cfg.sph.g
        } else {
            0.0
        };
        let gravity = if walls.is_empty() { g.abs() } else { 0.0 };
        let driven = cfg.example == Example::ShearCavity;
        // (SPHM's frozen energy does not conserve energy: nothing to check there.)
        let conserving = !cfg.quirks.frozen_energy;
        Scene {
            walls,
            lower,
            upper,
            speed_limit,
            gravity,
            g_last_axis: g,
            energy_start: (!driven && conserving).then(|| particle_energies(p, g)),
            bodies: cfg.ext.bodies.clone(),
            body_points: if D == 3 {
                let (dx, layers) = crate::scene::walls::body_fill(&cfg.setup());
                crate::beyond::dummy_body_3d::all_points(&cfg.ext.bodies, dx, layers)
            } else {
                Vec::new()
            },
        }
    }
}

/// The shear cavity's walls (paper Sec. 7.2): x = 0, x = L, y = 0 and the lid y = L.
fn cavity_walls() -> Vec<Wall> {
    let wall = |name: &str, axis, position, fluid_above| Wall {
        name: name.to_string(),
        axis,
        position,
        fluid_above,
    };
    vec![
        wall("the left wall x = 0", 0, 0.0, true),
        wall("the right wall x = L", 0, SIDE, false),
        wall("the bottom wall y = 0", 1, 0.0, true),
        wall("the lid y = L", 1, SIDE, false),
    ]
}

/// Fail with [`Unstable`] on the first real particle (in index order) that breaks a limit
/// of `scene` at `step`, `elapsed` seconds after the state the scene was made from.
pub fn check_scene<const D: usize>(
    p: &Particles<D>,
    scene: &Scene,
    step: usize,
    elapsed: f64,
) -> Result<()> {
    let axes = ["x", "y", "z"];
    let fail = |msg: String| -> Result<()> {
        Err(Unstable(format!("unstable at step {step}: {msg}")).into())
    };
    let t = elapsed.max(0.0);
    let reach = scene.speed_limit * t + 0.5 * scene.gravity * t * t;
    let speed_limit = scene.speed_limit + scene.gravity * t;
    // A cheap test of every particle first, without a branch per particle (a run checks
    // every step); the messages below only when it fails. It is looser than those (the
    // speed against the limit with a margin of 1e-12), never stricter.
    let walled: [bool; D] = std::array::from_fn(|d| scene.walls.iter().any(|w| w.axis == d));
    let bounds: [(f64, f64); D] =
        std::array::from_fn(|d| (scene.lower[d] - reach, scene.upper[d] + reach));
    let v2_limit = speed_limit * speed_limit * (1.0 - 1e-12);
    let fine = p.x[..p.nrp]
        .iter()
        .zip(&p.v[..p.nrp])
        .fold(true, |ok, (x, v)| {
            let mut ok = ok;
            for w in &scene.walls {
                ok &= !w.crossed_by(x[w.axis]);
            }
            let mut v2 = 0.0;
            for d in 0..D {
                ok &= walled[d] | ((x[d] >= bounds[d].0) & (x[d] <= bounds[d].1));
                v2 += v[d] * v[d];
            }
            // (NaN passes here, as in the detailed test; `check_state` refuses it.)
            ok & !matches!(v2.partial_cmp(&v2_limit), Some(std::cmp::Ordering::Greater))
        });
    for i in (0..p.nrp).filter(|_| !fine) {
        let n = i + 1;
        for w in &scene.walls {
            let x = p.x[i][w.axis];
            if w.crossed_by(x) {
                return fail(format!(
                    "particle {n} crossed {} ({} = {x:e})",
                    w.name, axes[w.axis]
                ));
            }
        }
        for d in 0..D {
            if scene.walls.iter().any(|w| w.axis == d) {
                continue;
            }
            let (lo, hi) = (scene.lower[d] - reach, scene.upper[d] + reach);
            let x = p.x[i][d];
            if !(lo..=hi).contains(&x) {
                return fail(format!(
                    "particle {n} left the scene: {} = {x:e} outside [{lo:e}, {hi:e}] (the \
                     initial extent plus {REGION_MARGIN_H} smoothing lengths and the speed \
                     limit times the time{})",
                    axes[d],
                    if scene.gravity > 0.0 {
                        ", plus |g| t^2/2"
                    } else {
                        ""
                    }
                ));
            }
        }
        let speed = p.v[i].iter().map(|v| v * v).sum::<f64>().sqrt();
        if speed > speed_limit {
            return fail(format!(
                "particle {n} moves at |v| = {speed:e} m/s, beyond the scene's speed limit \
                 {speed_limit:e} m/s"
            ));
        }
    }
    if D == 2 || D == 3 {
        check_bodies(p, scene, step)?;
    }
    if let Some(start) = &scene.energy_start {
        // (No allocation: this runs after every step.)
        let energy = |i: usize| particle_energy(p, i, scene.g_last_axis);
        let n = start.len().min(p.nrp);
        let e0: f64 = start.iter().sum();
        let e: f64 = (0..n).map(energy).sum();
        if e > e0 + ENERGY_GROWTH * e0.abs() {
            // The particle that gained the most.
            let k = (0..n)
                .max_by(|&a, &b| (energy(a) - start[a]).total_cmp(&(energy(b) - start[b])))
                .unwrap_or(0);
            return fail(format!(
                "the total energy sum m (|v|^2/2 + e{}) grew from {e0:e} to {e:e} in a scene \
                 that nothing drives (more than {} %); particle {} gained the most, its \
                 energy from {:e} to {:e}",
                if scene.g_last_axis != 0.0 {
                    " - g . x"
                } else {
                    ""
                },
                100.0 * ENERGY_GROWTH,
                k + 1,
                start[k],
                energy(k)
            ));
        }
    }
    Ok(())
}

/// The bodies' checks of [`check_scene`] (2D and 3D): a body particle beyond a wall (the body
/// left the tank), a fluid particle inside a body.
fn check_bodies<const D: usize>(p: &Particles<D>, scene: &Scene, step: usize) -> Result<()> {
    use crate::paper::rigid_body::{body_rows, body_state, rotate};
    let axes = ["x", "y", "z"];
    for (k, spec) in scene.bodies.iter().enumerate() {
        for i in body_rows(p, k) {
            for w in &scene.walls {
                let x = p.x[i][w.axis];
                if w.crossed_by(x) {
                    return Err(Unstable(format!(
                        "unstable at step {step}: body {} left the tank: its boundary \
                         particle {} crossed {} ({} = {x:e})",
                        k + 1,
                        i + 1,
                        w.name,
                        axes[w.axis]
                    ))
                    .into());
                }
            }
        }
        if D == 3 {
            check_body_3d(p, scene, spec, k, step)?;
            continue;
        }
        let s = body_state(p, spec, k);
        for i in 0..p.nrp {
            let r = [p.x[i][0] - s.x[0], p.x[i][1] - s.x[1]];
            if spec.contains_local(rotate(r, -s.angle), 0.0) {
                return Err(Unstable(format!(
                    "unstable at step {step}: fluid particle {} entered body {} (at x = \
                     {:e}, y = {:e}; the body's centre at x = {:e}, y = {:e})",
                    i + 1,
                    k + 1,
                    p.x[i][0],
                    p.x[i][1],
                    s.x[0],
                    s.x[1]
                ))
                .into());
            }
        }
    }
    Ok(())
}

/// A fluid particle inside the 3D body `k` (at its state read from its particles).
fn check_body_3d<const D: usize>(
    p: &Particles<D>,
    scene: &Scene,
    spec: &crate::paper::rigid_body::BodySpec,
    k: usize,
    step: usize,
) -> Result<()> {
    use crate::paper::rigid_body_3d::{body_state_3d, mat_vec, transpose};
    let points = scene.body_points.get(k).map_or(&[][..], |v| &v[..]);
    let s = body_state_3d(p, spec, k, points);
    let rt = transpose(&s.r);
    for i in 0..p.nrp {
        let r = [p.x[i][0] - s.x[0], p.x[i][1] - s.x[1], p.x[i][2] - s.x[2]];
        if crate::scene::bodies_3d::contains_local_3d(spec, mat_vec(&rt, r), 0.0) {
            return Err(Unstable(format!(
                "unstable at step {step}: fluid particle {} entered body {} (at x = {:e}, \
                 y = {:e}, z = {:e}; the body's centre at x = {:e}, y = {:e}, z = {:e})",
                i + 1,
                k + 1,
                p.x[i][0],
                p.x[i][1],
                p.x[i][2],
                s.x[0],
                s.x[1],
                s.x[2]
            ))
            .into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::config::Profile;
    use crate::app::profiles::preset;
    use crate::input::input;

    /// SPHM's gas column of the dam collapse under gravity (its energy integrated): no
    /// walls, the gas's speed limit growing by |g| t, and the energy counted with the
    /// potential -g y.
    #[test]
    fn gravity_widens_the_speed_limit_and_counts_potential_energy() {
        let mut cfg = preset(Example::DamCollapse, Profile::Sphm).unwrap();
        cfg.quirks.frozen_energy = false;
        cfg.quirks.isothermal_sound_speed = false;
        let p = input::<2>(&cfg.setup());
        let scene = Scene::of(&cfg, &p);
        assert!(scene.walls.is_empty());
        assert_eq!((scene.gravity, scene.g_last_axis), (9.81, -9.81));
        // The hottest particle's escape speed, twice: 2 * 2 c/(gamma - 1).
        let c = (1.4f64 * 0.4 * 357.1).sqrt();
        assert!((scene.speed_limit - SPEED_LIMIT_FACTOR * 2.0 * c / 0.4).abs() < 1e-12);
        assert!(check_scene(&p, &scene, 0, 0.0).is_ok());

        // After t = 2 s a particle may move at the limit plus |g| t, not faster.
        let t = 2.0;
        let allowed = scene.speed_limit + 9.81 * t;
        let mut q = p.clone();
        q.v[7] = [0.0, -0.999 * allowed];
        // (Every particle falls by the height that pays for particle 8's speed, so
        // that the energy stays what it was.)
        let drop = 0.5 * (0.999 * allowed).powi(2) / 9.81 / q.nrp as f64;
        for x in &mut q.x[..q.nrp] {
            x[1] -= drop;
        }
        check_scene(&q, &scene, 9, t).unwrap();
        q.v[7] = [0.0, -1.001 * allowed];
        let e = format!("{:#}", check_scene(&q, &scene, 9, t).unwrap_err());
        assert!(e.contains("particle 8 moves at"), "{e}");

        // Speed without the fall that pays for it: the energy grows beyond 10 %.
        let mut q = p.clone();
        let e0 = total_energy(&p, -9.81);
        let boost = (2.0 * 0.2 * e0 / q.mass[0]).sqrt();
        q.v[0] = [boost.min(0.9 * scene.speed_limit), 0.0];
        let rest = 0.2 * e0 - 0.5 * q.mass[0] * q.v[0][0].powi(2);
        for k in 1..q.nrp {
            q.e[k] += rest / (q.mass[k] * (q.nrp - 1) as f64);
        }
        let e = format!("{:#}", check_scene(&q, &scene, 3, 0.0).unwrap_err());
        assert!(
            e.contains("the total energy sum m (|v|^2/2 + e - g . x)"),
            "{e}"
        );
    }
}
