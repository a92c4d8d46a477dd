//! Ports no original routine: floating bodies made of dummy particles (`[[body]] model =
//! 2`): the body's wall of Adami, Hu & Adams (2012), J. Comput. Phys. 231:7057, Sec. 2.3,
//! moving with the rigid body of SPHM paper Sec. 8, Eqs. (31)-(33).
//!
//! Neither original has it. The body is filled with particles on the fluid's lattice
//! spacing ([`fill_points`]): the outermost layer dx/2 inside its surface, layers down to
//! the kernel's support kappa h (the whole body if it is thinner), each carrying
//! rho0 dx^2 of its own cell, as the tank's dummy walls ([`crate::scene::walls`],
//! [`crate::beyond::ghost_part`]). They move rigidly with the body, Eq. (33). At every step,
//! before the sums that read them,
//!
//! ```text
//! p_k   = ( sum_f p_f W_kf + (g - a_k) . sum_f rho_f (x_k - x_f) W_kf ) / sum_f W_kf   (Adami Eq. 27)
//! rho_k = the density of p_k under the equation of state                        (Adami Eq. 28)
//! v~_k  = sum_f v_f W_kf / sum_f W_kf                                           (Adami Eq. 22)
//! v_k   = 2 u_k - v~_k  (no-slip, Adami Eq. 23);  free-slip (`walls.slip = 2`): v~_k
//!         with its normal part (relative to u_k, along the nearest side's normal) reflected
//! ```
//!
//! over the fluid particles f in k's support, with u_k = V + Omega x (x_k - X) the body's
//! velocity at k (Eq. (33)) and a_k = A + dOmega/dt x r_k - Omega^2 r_k its acceleration
//! there, A and dOmega/dt those of the previous step (Eqs. (31)-(32) with the previous
//! step's load; zero on a run's first step). V and Omega are predicted to the step as the
//! fluid's velocity is (V^{n-1/2} + dt/2 A^{n-1}). A dummy particle with no fluid in its
//! support takes p(rho0) and u_k.
//!
//! The fluid then sums over the body's particles as over the fluid: the pressure and
//! viscous pair forces ([`crate::internal_force`], [`crate::art_visc`],
//! [`crate::beyond::laminar_viscosity`]) and the continuity density, where the body's particles
//! carry u_k ([`set_body_velocity`]: the relative velocity with the body). Those pair
//! routines give each pair's reaction to the body particle: m_k dv_k/dt = -sum_f m_f
//! (dv_f/dt)_k. The load on the body is their sum ([`dummy_loads`]): sum_k m_k dv_k/dt,
//! and sum_k (x_k - X) x m_k dv_k/dt, the exact reaction, so that fluid and body conserve
//! their momentum to round-off. The mass of Eqs. (31)-(32) stays the body's own M and I.
//! The boundary force of `external_force` (the tank's contact guard) does not act
//! between the fluid and a dummy body.
//!
//! Input: the body specifications, the state, the pairs, the previous step's loads.
//! Output: the particles of each body ([`fill_points`]), the body's motion at the step
//! ([`body_motions`]), the dummy particles' p, rho, c and v ([`dummy_body_part`]), the
//! loads ([`dummy_loads`]).

use crate::beyond::ghost_part::{fluid_sums, DummyConstants, FluidSum};
use crate::direct_find::Pairs;
use crate::paper::rigid_body::{
    body_of, body_rows, body_state, cross, inner_normal_local, rotate, BodyLoad, BodyModel,
    BodySpec, Shape,
};
use crate::particles::Particles;
use crate::scheme::keys::Slip;

/// The fewest particles of a ring of a circle (a triangle, centred on the ring's centre).
const MIN_RING_POINTS: usize = 3;

/// The dummy particles of a body in its own frame (centre at 0, unrotated), each with
/// the area of its cell: a rectangle's round(w/dx) x round(h/dx) cells (spacing w/nx,
/// h/ny, the fluid's dx when the sides are whole spacings), those within `layers` cells
/// of the surface, row by row from the lowest, each row from the left (so that the
/// first two particles lie on the lowest row, the second along the body's x axis from
/// the first); a circle's rings at R - (j + 1/2) dr, dr = R / round(R/dx), j < `layers`,
/// each of round(2 pi r_j / dr) particles (at least three), the first at angle 0.
pub fn fill_points(spec: &BodySpec, dx: f64, layers: usize) -> Vec<([f64; 2], f64)> {
    let mut pts = Vec::new();
    match spec.shape {
        Shape::Rectangle | Shape::Box => {
            let (w, h) = (spec.width, spec.height);
            let nx = ((w / dx).round() as usize).max(1);
            let ny = ((h / dx).round() as usize).max(1);
            let (sx, sy) = (w / nx as f64, h / ny as f64);
            for j in 0..ny {
                for i in 0..nx {
                    let depth = i.min(nx - 1 - i).min(j).min(ny - 1 - j);
                    if depth < layers {
                        let x = -0.5 * w + (i as f64 + 0.5) * sx;
                        let y = -0.5 * h + (j as f64 + 0.5) * sy;
                        pts.push(([x, y], sx * sy));
                    }
                }
            }
        }
        Shape::Circle | Shape::Sphere => {
            let r_out = spec.radius;
            let nr = ((r_out / dx).round() as usize).max(1);
            let dr = r_out / nr as f64;
            for j in 0..nr.min(layers) {
                let r = r_out - (j as f64 + 0.5) * dr;
                let n =
                    ((2.0 * std::f64::consts::PI * r / dr).round() as usize).max(MIN_RING_POINTS);
                let area = 2.0 * std::f64::consts::PI * r * dr / n as f64;
                for q in 0..n {
                    let phi = 2.0 * std::f64::consts::PI * q as f64 / n as f64;
                    pts.push(([r * phi.cos(), r * phi.sin()], area));
                }
            }
        }
    }
    pts
}

/// A body's rigid motion at the time of a step's sums.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyMotion {
    /// X, the centre of mass.
    pub x: [f64; 2],
    /// V and Omega at the step (see the module doc).
    pub v: [f64; 2],
    pub omega: f64,
    /// A (gravity included) and dOmega/dt of the previous step.
    pub a: [f64; 2],
    pub alpha: f64,
    /// The body's angle (radians).
    pub angle: f64,
}

impl BodyMotion {
    /// u = V + Omega x (x - X), Eq. (33).
    pub fn velocity_at(&self, x: [f64; 2]) -> [f64; 2] {
        let r = [x[0] - self.x[0], x[1] - self.x[1]];
        [self.v[0] - self.omega * r[1], self.v[1] + self.omega * r[0]]
    }

    /// a = A + dOmega/dt x (x - X) - Omega^2 (x - X), the acceleration of the body's
    /// point x.
    pub fn acceleration_at(&self, x: [f64; 2]) -> [f64; 2] {
        let r = [x[0] - self.x[0], x[1] - self.x[1]];
        let w2 = self.omega * self.omega;
        [
            self.a[0] - self.alpha * r[1] - w2 * r[0],
            self.a[1] + self.alpha * r[0] - w2 * r[1],
        ]
    }
}

/// The motion of every body at the step that starts from `geom` (see the module doc):
/// `previous` the last step's loads (empty on a run's first step: no predictor, A = 0),
/// `g` gravity along the last axis, `dt` the last step's.
pub fn body_motions<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    previous: &[BodyLoad],
    g: f64,
    dt: f64,
) -> Vec<BodyMotion> {
    let mut out = Vec::new();
    body_motions_into(geom, bodies, previous, g, dt, &mut out);
    out
}

/// [`body_motions`] into `out` (its allocation kept).
pub fn body_motions_into<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    previous: &[BodyLoad],
    g: f64,
    dt: f64,
    out: &mut Vec<BodyMotion>,
) {
    out.clear();
    out.extend(bodies.iter().enumerate().map(|(k, spec)| {
        let s = body_state(geom, spec, k);
        match previous.get(k) {
            Some(load) => {
                let m = spec.total_mass();
                // Eqs. (31), (32).
                let a = [load.force[0] / m, load.force[1] / m + g];
                let alpha = load.torque[2] / spec.inertia();
                BodyMotion {
                    x: s.x,
                    v: [s.v[0] + 0.5 * dt * a[0], s.v[1] + 0.5 * dt * a[1]],
                    omega: s.omega + 0.5 * dt * alpha,
                    a,
                    alpha,
                    angle: s.angle,
                }
            }
            None => BodyMotion {
                x: s.x,
                v: s.v,
                omega: s.omega,
                a: [0.0; 2],
                alpha: 0.0,
                angle: s.angle,
            },
        }
    }));
}

/// Whether row `i` is a particle of a dummy-particle body, and of which.
fn dummy_body<const D: usize>(geom: &Particles<D>, bodies: &[BodySpec], i: usize) -> Option<usize> {
    body_of(geom.part_type[i])
        .filter(|&k| bodies.get(k).is_some_and(|b| b.model == BodyModel::Dummy))
}

/// Give every dummy-body particle the body's velocity u_k at the step (for the
/// continuity density); returns the velocities it had (the body's at the half step,
/// which [`restore_velocity`] puts back for Eqs. (31)-(33)).
pub fn set_body_velocity<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion],
) -> Vec<(usize, [f64; D])> {
    let mut saved = Vec::new();
    set_body_velocity_into(geom, bodies, motions, &mut saved);
    saved
}

/// [`set_body_velocity`], the velocities into `saved` (its allocation kept).
pub fn set_body_velocity_into<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion],
    saved: &mut Vec<(usize, [f64; D])>,
) {
    saved.clear();
    if D != 2 {
        return;
    }
    for (k, spec) in bodies.iter().enumerate() {
        if spec.model != BodyModel::Dummy {
            continue;
        }
        for i in body_rows(geom, k) {
            saved.push((i, geom.v[i]));
            let u = motions[k].velocity_at([geom.x[i][0], geom.x[i][1]]);
            geom.v[i] = std::array::from_fn(|d| u[d]);
        }
    }
}

/// Put back the velocities [`set_body_velocity`] returned.
pub fn restore_velocity<const D: usize>(geom: &mut Particles<D>, saved: &[(usize, [f64; D])]) {
    for &(i, v) in saved {
        geom.v[i] = v;
    }
}

/// Set p, rho, c and v of every dummy-body particle (Adami Eqs. 22, 23, 27, 28, see the
/// module doc); the fluid's p and c are set from the equation of state on the way.
pub fn dummy_body_part<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    bodies: &[BodySpec],
    c: &DummyConstants<D>,
    motions: &[BodyMotion],
) {
    if D != 2 {
        return;
    }
    let (nrp, tnp) = (geom.nrp, geom.tnp());
    crate::beyond::tait::eos(geom, c.gamma, &c.water, c.isothermal_sound_speed);
    let sums = fluid_sums(geom, ia);
    let rest = c.water.water(crate::beyond::tait::TAIT_RHO0).0;
    for i in nrp..tnp {
        let Some(b) = dummy_body(geom, bodies, i) else {
            continue;
        };
        let x = [geom.x[i][0], geom.x[i][1]];
        let (pressure, v) = body_particle(&bodies[b], &motions[b], x, &sums.at(i - nrp), c, rest);
        set_dummy(geom, i, pressure, std::array::from_fn(|d| v[d]), &c.water);
    }
}

/// Adami's pressure and velocity of the dummy particle at `x` of the body `spec` moving
/// as `m`, from its fluid sums `s` (see the module doc): with no fluid in its support
/// (sum_f W = 0), the pressure `rest` (p(rho0)) and the body's velocity there.
pub fn body_particle<const D: usize>(
    spec: &BodySpec,
    m: &BodyMotion,
    x: [f64; 2],
    s: &FluidSum<D>,
    c: &DummyConstants<D>,
    rest: f64,
) -> (f64, [f64; 2]) {
    let u = m.velocity_at(x);
    if s.w > 0.0 {
        let a = m.acceleration_at(x);
        let g = c.gravity;
        let pk = s.pressure(std::array::from_fn(|d| g[d] - a[d]));
        let vt = s.velocity();
        let v = match c.slip {
            Slip::NoSlip => [2.0 * u[0] - vt[0], 2.0 * u[1] - vt[1]],
            Slip::FreeSlip => {
                let local = rotate([x[0] - m.x[0], x[1] - m.x[1]], -m.angle);
                let nrm = rotate(inner_normal_local(spec, local), m.angle);
                let vn = (vt[0] - u[0]) * nrm[0] + (vt[1] - u[1]) * nrm[1];
                [vt[0] - 2.0 * vn * nrm[0], vt[1] - 2.0 * vn * nrm[1]]
            }
        };
        (pk, v)
    } else {
        (rest, u)
    }
}

/// Dummy particle `i` takes the density of `pressure` (Adami Eq. 28), its p and c, and
/// the velocity `v`.
pub fn set_dummy<const D: usize>(
    geom: &mut Particles<D>,
    i: usize,
    pressure: f64,
    v: [f64; D],
    water: &crate::beyond::tait::WaterEos,
) {
    geom.rho[i] = water.density_of_pressure(pressure);
    (geom.p[i], geom.c[i]) = water.water(geom.rho[i]);
    geom.v[i] = v;
}

/// The load on each dummy-particle body from the pair routines' rates of its particles
/// (`dvdt`, every particle's): sum_k m_k dv_k/dt and sum_k (x_k - X) x m_k dv_k/dt, X
/// from `motions` (see the module doc). Normal-force bodies get zero here.
pub fn dummy_loads<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion],
    dvdt: &[[f64; D]],
) -> Vec<BodyLoad> {
    let mut loads = vec![BodyLoad::default(); bodies.len()];
    add_dummy_loads(geom, bodies, motions, dvdt, &mut loads);
    loads
}

/// [`dummy_loads`] added into `loads` (one a body).
pub fn add_dummy_loads<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion],
    dvdt: &[[f64; D]],
    loads: &mut [BodyLoad],
) {
    if D != 2 {
        return;
    }
    for (k, spec) in bodies.iter().enumerate() {
        if spec.model != BodyModel::Dummy {
            continue;
        }
        let x0 = motions[k].x;
        for i in body_rows(geom, k) {
            let f = [geom.mass[i] * dvdt[i][0], geom.mass[i] * dvdt[i][1]];
            let r = [geom.x[i][0] - x0[0], geom.x[i][1] - x0[1]];
            loads[k].force[0] += f[0];
            loads[k].force[1] += f[1];
            loads[k].torque[2] += cross(r, f);
        }
    }
}
