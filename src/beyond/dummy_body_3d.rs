//! Ports no original routine: 3D floating bodies made of dummy particles: the body's wall
//! of Adami, Hu & Adams (2012), Sec. 2.3, moving with the rigid body of SPHM paper Sec. 8,
//! Eqs. (31)-(33), with the inertia tensor ([`crate::paper::rigid_body_3d`]).
//!
//! Neither original has it. The 3D counterpart of [`crate::beyond::dummy_body`], line for line:
//! the body filled with particles on the fluid's lattice spacing ([`body_points`]: the
//! outermost layer dx/2 inside its surface, layers down to the kernel's support), each
//! carrying rho0 of its own cell's volume; at every step, before the sums that read
//! them, each takes
//!
//! ```text
//! p_k   = ( sum_f p_f W_kf + (g - a_k) . sum_f rho_f (x_k - x_f) W_kf ) / sum_f W_kf   (Adami Eq. 27)
//! rho_k = the density of p_k under the equation of state                        (Adami Eq. 28)
//! v_k   = 2 u_k - v~_k, v~_k = sum_f v_f W_kf / sum_f W_kf   (no-slip, Adami Eqs. 22-23)
//! ```
//!
//! (free slip, `walls.slip = 2`: v~_k with its normal part relative to u_k reflected,
//! along the nearest face's normal or the sphere's radius), with u_k = V + Omega x r_k
//! (Eq. (33)) and a_k = A + dOmega/dt x r_k + Omega x (Omega x r_k), A and dOmega/dt
//! those of the previous step's load: A = F/M + g, I dOmega/dt = T - Omega x L (Euler's
//! equations in the world frame; zero on a run's first step). V and L are predicted to
//! the step as the fluid's velocity is (V^{n-1/2} + dt/2 A^{n-1}, L^{n-1/2} + dt/2
//! T^{n-1}), Omega = I^-1 L. A dummy particle with no fluid in its support takes p(rho0)
//! and u_k. The load is the exact reaction of the pair forces, sum_k m_k dv_k/dt and
//! sum_k (x_k - X) x m_k dv_k/dt ([`dummy_loads_3d`]).
//!
//! Input: the body specifications, the state, the pairs, the previous step's loads.
//! Output: the body-frame particles ([`body_points`]), the motion at the step
//! ([`body_motions_3d`]), the dummy particles' p, rho, c and v ([`dummy_body_part_3d`]),
//! the loads ([`dummy_loads_3d`]).

use crate::beyond::dummy_body::set_dummy;
use crate::beyond::ghost_part::{fluid_sums, DummyConstants, FluidSum};
use crate::direct_find::Pairs;
use crate::paper::boundary_body_3d::shell;
use crate::paper::rigid_body::{body_of, body_rows, BodyLoad, BodyModel, BodySpec, Shape};
use crate::paper::rigid_body_3d::{
    body_state_3d, cross3, dot3, inverse_inertia_times, mat_vec, of_three, three, transpose, Mat3,
};
use crate::particles::Particles;
use crate::scheme::keys::Slip;

/// The dummy particles of a 3D body in its own frame (centre at 0, unrotated), each with
/// its cell's volume: a box's round(w/dx) x round(d/dx) x round(h/dx) cells (spacings
/// w/nx, d/ny, h/nz), those within `layers` cells of a face, layer by layer from the
/// lowest (z), each row by y then x; a sphere's shells at R - (j + 1/2) dr, dr = R /
/// round(R/dx), j < `layers`, each of n_j ~ 4 pi r_j^2 / dr^2 particles (even, at least
/// six): n_j / 2 on a Fibonacci spiral over the upper half and their mirror images
/// through the centre, so that the particles' mean is the centre.
pub fn body_points(spec: &BodySpec, dx: f64, layers: usize) -> Vec<([f64; 3], f64)> {
    let mut pts = Vec::new();
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let size = [spec.width, spec.depth, spec.height];
            let n: [usize; 3] = std::array::from_fn(|d| ((size[d] / dx).round() as usize).max(1));
            let step: [f64; 3] = std::array::from_fn(|d| size[d] / n[d] as f64);
            let volume = step[0] * step[1] * step[2];
            for kz in 0..n[2] {
                for jy in 0..n[1] {
                    for ix in 0..n[0] {
                        let idx = [ix, jy, kz];
                        let mut depth = usize::MAX;
                        for d in 0..3 {
                            depth = depth.min(idx[d]).min(n[d] - 1 - idx[d]);
                        }
                        if depth < layers {
                            let x: [f64; 3] = std::array::from_fn(|d| {
                                -0.5 * size[d] + (idx[d] as f64 + 0.5) * step[d]
                            });
                            pts.push((x, volume));
                        }
                    }
                }
            }
        }
        Shape::Sphere | Shape::Circle => {
            let r_out = spec.radius;
            let nr = ((r_out / dx).round() as usize).max(1);
            let dr = r_out / nr as f64;
            for j in 0..nr.min(layers) {
                let r = r_out - (j as f64 + 0.5) * dr;
                let area = 4.0 * std::f64::consts::PI * r * r;
                let points = shell(r, (area / (dr * dr)).round() as usize);
                // The shell r +- dr/2: 4 pi (r^2 dr + dr^3 / 12).
                let volume = 4.0 * std::f64::consts::PI * (r * r * dr + dr * dr * dr / 12.0)
                    / points.len() as f64;
                pts.extend(points.into_iter().map(|x| (x, volume)));
            }
        }
    }
    pts
}

/// The body-frame positions of every body's particles, in their rows' order: a dummy
/// body's fill ([`body_points`], `dx` the fluid's spacing, `layers` its depth), a
/// normal-force body's boundary particles ([`crate::paper::boundary_body_3d::surface_points`] at
/// its `spacing`, or `dx`).
pub fn all_points(bodies: &[BodySpec], dx: f64, layers: usize) -> Vec<Vec<[f64; 3]>> {
    bodies
        .iter()
        .map(|b| match b.model {
            BodyModel::Dummy => body_points(b, dx, layers)
                .into_iter()
                .map(|(x, _)| x)
                .collect(),
            BodyModel::NormalForce => {
                crate::paper::boundary_body_3d::surface_points(b, b.boundary_spacing(dx))
            }
        })
        .collect()
}

/// The outward unit normal of the face nearest the body-frame point `local` inside the
/// body (a box's nearest face, a sphere's radius).
pub fn inner_normal_3d(spec: &BodySpec, local: [f64; 3]) -> [f64; 3] {
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let half = [0.5 * spec.width, 0.5 * spec.depth, 0.5 * spec.height];
            let mut best = 0;
            for d in 1..3 {
                if half[d] - local[d].abs() < half[best] - local[best].abs() {
                    best = d;
                }
            }
            let mut n = [0.0; 3];
            n[best] = if local[best] < 0.0 { -1.0 } else { 1.0 };
            n
        }
        Shape::Sphere | Shape::Circle => {
            let r = dot3(local, local).sqrt();
            if r > 0.0 {
                [local[0] / r, local[1] / r, local[2] / r]
            } else {
                [0.0, 0.0, 1.0]
            }
        }
    }
}

/// A 3D body's rigid motion at the time of a step's sums.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyMotion3 {
    /// X, the centre of mass.
    pub x: [f64; 3],
    /// V and Omega at the step (see the module doc).
    pub v: [f64; 3],
    pub omega: [f64; 3],
    /// A (gravity included) and dOmega/dt of the previous step.
    pub a: [f64; 3],
    pub alpha: [f64; 3],
    /// R, body frame to world.
    pub r: Mat3,
}

impl BodyMotion3 {
    /// u = V + Omega x (x - X), Eq. (33).
    pub fn velocity_at(&self, x: [f64; 3]) -> [f64; 3] {
        let r = [x[0] - self.x[0], x[1] - self.x[1], x[2] - self.x[2]];
        let w = cross3(self.omega, r);
        [self.v[0] + w[0], self.v[1] + w[1], self.v[2] + w[2]]
    }

    /// a = A + dOmega/dt x r + Omega x (Omega x r), r = x - X.
    pub fn acceleration_at(&self, x: [f64; 3]) -> [f64; 3] {
        let r = [x[0] - self.x[0], x[1] - self.x[1], x[2] - self.x[2]];
        let t = cross3(self.alpha, r);
        let c = cross3(self.omega, cross3(self.omega, r));
        [
            self.a[0] + t[0] + c[0],
            self.a[1] + t[1] + c[1],
            self.a[2] + t[2] + c[2],
        ]
    }
}

/// The motion of every 3D body at the step that starts from `geom` (see the module
/// doc): `previous` the last step's loads (empty on a run's first step), `g` gravity
/// along z, `dt` the last step's, `points` the bodies' body-frame positions.
pub fn body_motions_3d<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    points: &[Vec<[f64; 3]>],
    previous: &[BodyLoad],
    g: f64,
    dt: f64,
) -> Vec<BodyMotion3> {
    let mut out = Vec::new();
    body_motions_3d_into(geom, bodies, points, previous, g, dt, &mut out);
    out
}

/// [`body_motions_3d`] into `out` (its allocation kept).
pub fn body_motions_3d_into<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    points: &[Vec<[f64; 3]>],
    previous: &[BodyLoad],
    g: f64,
    dt: f64,
    out: &mut Vec<BodyMotion3>,
) {
    out.clear();
    out.extend(bodies.iter().enumerate().map(|(k, spec)| {
        let s = body_state_3d(geom, spec, k, &points[k]);
        match previous.get(k) {
            Some(load) => {
                let m = spec.total_mass();
                // Eqs. (31), (32).
                let a = [load.force[0] / m, load.force[1] / m, load.force[2] / m + g];
                let mut v = [0.0; 3];
                let mut l = [0.0; 3];
                for d in 0..3 {
                    v[d] = s.v[d] + 0.5 * dt * a[d];
                    l[d] = s.l[d] + 0.5 * dt * load.torque[d];
                }
                let omega = inverse_inertia_times(spec, &s.r, l);
                // I dOmega/dt = T - Omega x L.
                let wl = cross3(omega, l);
                let rhs = [
                    load.torque[0] - wl[0],
                    load.torque[1] - wl[1],
                    load.torque[2] - wl[2],
                ];
                BodyMotion3 {
                    x: s.x,
                    v,
                    omega,
                    a,
                    alpha: inverse_inertia_times(spec, &s.r, rhs),
                    r: s.r,
                }
            }
            None => BodyMotion3 {
                x: s.x,
                v: s.v,
                omega: s.omega,
                a: [0.0; 3],
                alpha: [0.0; 3],
                r: s.r,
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
/// continuity density); returns the velocities it had (put back by
/// [`crate::beyond::dummy_body::restore_velocity`]).
pub fn set_body_velocity_3d<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion3],
) -> Vec<(usize, [f64; D])> {
    let mut saved = Vec::new();
    set_body_velocity_3d_into(geom, bodies, motions, &mut saved);
    saved
}

/// [`set_body_velocity_3d`], the velocities into `saved` (its allocation kept).
pub fn set_body_velocity_3d_into<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion3],
    saved: &mut Vec<(usize, [f64; D])>,
) {
    saved.clear();
    for (k, spec) in bodies.iter().enumerate() {
        if spec.model != BodyModel::Dummy {
            continue;
        }
        for i in body_rows(geom, k) {
            saved.push((i, geom.v[i]));
            geom.v[i] = of_three(motions[k].velocity_at(three(geom.x[i])));
        }
    }
}

/// Set p, rho, c and v of every dummy-body particle (Adami Eqs. 22, 23, 27, 28, see the
/// module doc); the fluid's p and c are set from the equation of state on the way.
pub fn dummy_body_part_3d<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    bodies: &[BodySpec],
    c: &DummyConstants<D>,
    motions: &[BodyMotion3],
) {
    let (nrp, tnp) = (geom.nrp, geom.tnp());
    crate::beyond::tait::eos(geom, c.gamma, &c.water, c.isothermal_sound_speed);
    let sums = fluid_sums(geom, ia);
    let rest = c.water.water(crate::beyond::tait::TAIT_RHO0).0;
    for i in nrp..tnp {
        let Some(b) = dummy_body(geom, bodies, i) else {
            continue;
        };
        let x = three(geom.x[i]);
        let (pressure, v) =
            body_particle_3d(&bodies[b], &motions[b], x, &sums.at(i - nrp), c, rest);
        set_dummy(geom, i, pressure, of_three(v), &c.water);
    }
}

/// Adami's pressure and velocity of the dummy particle at `x` of the 3D body `spec`
/// moving as `m`, from its fluid sums `s` (see the module doc): with no fluid in its
/// support (sum_f W = 0), the pressure `rest` (p(rho0)) and the body's velocity there.
pub fn body_particle_3d<const D: usize>(
    spec: &BodySpec,
    m: &BodyMotion3,
    x: [f64; 3],
    s: &FluidSum<D>,
    c: &DummyConstants<D>,
    rest: f64,
) -> (f64, [f64; 3]) {
    let u = m.velocity_at(x);
    if s.w > 0.0 {
        let a = m.acceleration_at(x);
        let g = c.gravity;
        let pk = s.pressure(std::array::from_fn(|d| g[d] - a[d]));
        let vt = s.velocity();
        let v = match c.slip {
            Slip::NoSlip => [2.0 * u[0] - vt[0], 2.0 * u[1] - vt[1], 2.0 * u[2] - vt[2]],
            Slip::FreeSlip => {
                let r = [x[0] - m.x[0], x[1] - m.x[1], x[2] - m.x[2]];
                let local = mat_vec(&transpose(&m.r), r);
                let nrm = mat_vec(&m.r, inner_normal_3d(spec, local));
                let rel = [vt[0] - u[0], vt[1] - u[1], vt[2] - u[2]];
                let vn = dot3(rel, nrm);
                [
                    vt[0] - 2.0 * vn * nrm[0],
                    vt[1] - 2.0 * vn * nrm[1],
                    vt[2] - 2.0 * vn * nrm[2],
                ]
            }
        };
        (pk, v)
    } else {
        (rest, u)
    }
}

/// The load on each dummy-particle body from the pair routines' rates of its particles
/// (`dvdt`, every particle's): sum_k m_k dv_k/dt and sum_k (x_k - X) x m_k dv_k/dt, X
/// from `motions`.
pub fn dummy_loads_3d<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion3],
    dvdt: &[[f64; D]],
) -> Vec<BodyLoad> {
    let mut loads = vec![BodyLoad::default(); bodies.len()];
    add_dummy_loads_3d(geom, bodies, motions, dvdt, &mut loads);
    loads
}

/// [`dummy_loads_3d`] added into `loads` (one a body).
pub fn add_dummy_loads_3d<const D: usize>(
    geom: &Particles<D>,
    bodies: &[BodySpec],
    motions: &[BodyMotion3],
    dvdt: &[[f64; D]],
    loads: &mut [BodyLoad],
) {
    for (k, spec) in bodies.iter().enumerate() {
        if spec.model != BodyModel::Dummy {
            continue;
        }
        let x0 = motions[k].x;
        for i in body_rows(geom, k) {
            let f = [
                geom.mass[i] * dvdt[i][0],
                geom.mass[i] * dvdt[i][1],
                geom.mass[i] * dvdt[i][2],
            ];
            let r = [
                geom.x[i][0] - x0[0],
                geom.x[i][1] - x0[1],
                geom.x[i][2] - x0[2],
            ];
            let t = cross3(r, f);
            for d in 0..3 {
                loads[k].force[d] += f[d];
                loads[k].torque[d] += t[d];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(shape: Shape, size: f64) -> BodySpec {
        let of_box = if shape == Shape::Box { size } else { 0.0 };
        BodySpec {
            width: of_box,
            height: of_box,
            depth: of_box,
            radius: if shape == Shape::Sphere { size } else { 0.0 },
            density: 500.0,
            position: vec![0.0; 3],
            model: BodyModel::Dummy,
            ..BodySpec::new(shape)
        }
    }

    #[test]
    fn the_fill_is_centred_and_fills_the_shell_to_the_support() {
        // A cube of 6 cells, 2 layers: 6^3 - 2^3 cells.
        let b = body_points(&spec(Shape::Box, 0.6), 0.1, 2);
        assert_eq!(b.len(), 216 - 8);
        let s = body_points(&spec(Shape::Sphere, 0.3), 0.1, 3);
        for pts in [&b, &s] {
            let mut c = [0.0; 3];
            for (x, _) in pts.iter() {
                for d in 0..3 {
                    c[d] += x[d];
                }
            }
            assert!(c.iter().all(|v| v.abs() < 1e-13), "{c:?}");
        }
        // The sphere's three shells fill its volume.
        let vol: f64 = s.iter().map(|(_, v)| v).sum();
        let want = 4.0 / 3.0 * std::f64::consts::PI * 0.027;
        assert!((vol - want).abs() < 1e-12 * want, "{vol} {want}");
        // The outermost shell dx/2 inside the surface.
        let r_max = s
            .iter()
            .map(|(x, _)| dot3(*x, *x).sqrt())
            .fold(0.0, f64::max);
        assert!((r_max - 0.25).abs() < 1e-12);
    }
}
