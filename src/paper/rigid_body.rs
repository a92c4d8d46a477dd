//! Ports no original routine: floating rigid bodies: SPHM paper Sec. 8, Eqs. (31)-(33),
//! with the fluid's force on them from the normal boundary force of Sec. 6.3.1, Eq. (26).
//!
//! Neither original implements Sec. 8. A body is a rectangle or a circle (2D) described
//! by its boundary particles, "equally spaced around its boundary" (Sec. 8, after
//! Monaghan, Kos & Issa 2003). They are virtual particles (rows after the walls'), with
//! `part_type = -(BODY_TYPE + k)` for body k, and take no part in the SPH sums of the
//! fluid (Sec. 8: the fluid's equation of motion is Eq. (28), its sums over the fluid
//! particles, plus the boundary force f_a of Eq. (27)).
//!
//! - **Force**, Eq. (26), Sec. 6.3.2 choice 1: fluid particle a near body particle k
//!   gets f_ak = m_k/(m_a + m_k) B(x, y) n_k per unit mass, n_k the body's outward normal
//!   at k (at a corner the bisector of its two sides, Sec. 6.3.3's "halfway" normal),
//!   dp the body's particle spacing; k gets f_ka = -m_a/(m_a + m_k) B n_k, so that
//!   m_k f_ka = -m_a f_ak: the pair's momentum is conserved to round-off.
//! - **Centre of mass**, Eq. (31): M dV/dt = sum_k m_k f_k + M g.
//! - **Rotation**, Eq. (32), 2D: I dOmega/dt = sum_k (x_k - X) x m_k f_k, a scalar Omega
//!   (z component); I = M (w^2 + h^2)/12 for a rectangle, M r^2/2 for a disc.
//! - **Boundary particles**, Eq. (33): dx_k/dt = V + Omega x (x_k - X).
//!
//! Integrated with the fluid's leap-frog (`time_integration`, SPHM paper Sec. 5.4): V and
//! Omega live at half steps, X, the angle and x_k at whole steps; step 1 goes dt/2 from
//! rest, later steps V^{n+1/2} = V^{n-1/2} + dt A^n; then X += dt V, the body turns by
//! dt Omega about X, and each v_k = V + Omega x (x_k - X). The body's velocity does not
//! enter the force (B depends on positions only), so the body needs no predictor.
//! Its state (X, V, angle, Omega) is read back from its particles ([`body_state`]): the
//! particles are the body, and a restart needs nothing else.
//!
//! 3D bodies (a box or a sphere, Eq. (32) with the inertia tensor) are
//! [`crate::paper::rigid_body_3d`], [`crate::beyond::dummy_body_3d`] and, for their boundary particles,
//! [`crate::paper::boundary_body_3d`]; [`add_bodies`] hands a 3D state to them, [`body_force`]
//! serves both dimensions, the other routines here leave a 3D state alone.
//!
//! Two models of the body's wall (`[[body]] model`, [`BodyModel`]): `1`, the boundary
//! particles and the normal force above; `2`, dummy particles filling the body to the
//! kernel's support that take part in the fluid's SPH sums as the tank's dummy walls do
//! (Adami, Hu & Adams 2012; [`crate::beyond::dummy_body`]). Either way Eqs. (31)-(33) move it.
//!
//! Input: the body specifications (`[[body]]`), the state, the pairs. Output: the
//! boundary particles of each body ([`boundary_points`]), the force per unit mass on
//! the fluid and the force and torque on each body ([`body_force`]), the bodies moved
//! one step ([`move_bodies`]).

use crate::direct_find::Pairs;
use crate::paper::body::CORNER_TOLERANCE;
pub use crate::paper::body::{
    body_of, body_rows, body_type, cross, rotate, BodyLoad, BodyModel, BodySpec, Shape, BODY_TYPE,
};
use crate::parameters::BoundaryForceApproach;
use crate::particles::{sub, Particles};

/// The fewest boundary particles of a circle (a triangle).
const MIN_CIRCLE_POINTS: usize = 3;

/// The boundary particles of a body in its own frame (centre at 0, unrotated), equally
/// spaced at about `dp` (each side of a rectangle split into whole intervals; corners
/// once; a circle into round(2 pi r / dp) arcs), starting at the corner (-w/2, -h/2) or
/// at (r, 0), anticlockwise.
pub fn boundary_points(spec: &BodySpec, dp: f64) -> Vec<[f64; 2]> {
    let mut pts = Vec::new();
    match spec.shape {
        Shape::Rectangle | Shape::Box => {
            let (w, h) = (spec.width, spec.height);
            let nx = ((w / dp).round() as usize).max(1);
            let ny = ((h / dp).round() as usize).max(1);
            let (a, b) = (0.5 * w, 0.5 * h);
            for i in 0..nx {
                pts.push([-a + w * i as f64 / nx as f64, -b]);
            }
            for j in 0..ny {
                pts.push([a, -b + h * j as f64 / ny as f64]);
            }
            for i in 0..nx {
                pts.push([a - w * i as f64 / nx as f64, b]);
            }
            for j in 0..ny {
                pts.push([-a, b - h * j as f64 / ny as f64]);
            }
        }
        Shape::Circle | Shape::Sphere => {
            let n = ((spec.perimeter() / dp).round() as usize).max(MIN_CIRCLE_POINTS);
            for k in 0..n {
                let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                pts.push([spec.radius * phi.cos(), spec.radius * phi.sin()]);
            }
        }
    }
    pts
}

/// The outward unit normal of the side nearest the point `local` inside the body (body
/// frame): a rectangle's nearer side (the bisector where two are as near), a circle's
/// radius.
pub fn inner_normal_local(spec: &BodySpec, local: [f64; 2]) -> [f64; 2] {
    match spec.shape {
        Shape::Rectangle | Shape::Box => {
            let gap_x = 0.5 * spec.width - local[0].abs();
            let gap_y = 0.5 * spec.height - local[1].abs();
            let (sx, sy) = (local[0].signum(), local[1].signum());
            let tie = CORNER_TOLERANCE * spec.width.min(spec.height);
            if (gap_x - gap_y).abs() <= tie {
                let s = std::f64::consts::FRAC_1_SQRT_2;
                [s * sx, s * sy]
            } else if gap_x < gap_y {
                [sx, 0.0]
            } else {
                [0.0, sy]
            }
        }
        Shape::Circle | Shape::Sphere => {
            let r = local[0].hypot(local[1]);
            if r > 0.0 {
                [local[0] / r, local[1] / r]
            } else {
                [1.0, 0.0]
            }
        }
    }
}

/// The first boundary point in the body frame (the angle is read from it).
fn first_point(spec: &BodySpec) -> [f64; 2] {
    match spec.shape {
        Shape::Rectangle | Shape::Box => [-0.5 * spec.width, -0.5 * spec.height],
        Shape::Circle | Shape::Sphere => [spec.radius, 0.0],
    }
}

/// A body's rigid motion, read from its particles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyState {
    /// X: the centre of mass (the mean of the boundary particles, which are placed
    /// symmetrically about it).
    pub x: [f64; 2],
    /// V (a half step behind X during a run).
    pub v: [f64; 2],
    /// The angle (radians) of the body's own x axis.
    pub angle: f64,
    /// Omega (z component).
    pub omega: f64,
}

/// X, V, angle and Omega of body `k` from its particles: X and V their means, Omega =
/// sum r_k x v_k / sum |r_k|^2 (exact for the rigid motion of Eq. (33)), the angle that
/// of the first particle about X less its angle in the body frame (of a dummy-particle
/// rectangle, that of the line from its first particle to its second).
pub fn body_state<const D: usize>(geom: &Particles<D>, spec: &BodySpec, k: usize) -> BodyState {
    let rows = body_rows(geom, k);
    let n = rows.len().max(1) as f64;
    let mut x = [0.0; 2];
    let mut v = [0.0; 2];
    for i in rows.clone() {
        for d in 0..2 {
            x[d] += geom.x[i][d];
            v[d] += geom.v[i][d];
        }
    }
    for d in 0..2 {
        x[d] /= n;
        v[d] /= n;
    }
    let (mut l, mut r2) = (0.0, 0.0);
    for i in rows.clone() {
        let r = [geom.x[i][0] - x[0], geom.x[i][1] - x[1]];
        let u = [geom.v[i][0] - v[0], geom.v[i][1] - v[1]];
        l += cross(r, u);
        r2 += r[0] * r[0] + r[1] * r[1];
    }
    let omega = if r2 > 0.0 { l / r2 } else { 0.0 };
    let dummy_rectangle = spec.model == BodyModel::Dummy && spec.shape == Shape::Rectangle;
    let angle = match rows.clone().next() {
        // Dummy particles of a rectangle: the first two sit on its lowest row, the second
        // along the body's own x axis from the first ([`crate::beyond::dummy_body::fill_points`]).
        Some(i) if dummy_rectangle && rows.len() > 1 => {
            let d = [
                geom.x[i + 1][0] - geom.x[i][0],
                geom.x[i + 1][1] - geom.x[i][1],
            ];
            d[1].atan2(d[0])
        }
        Some(i) => {
            let r = [geom.x[i][0] - x[0], geom.x[i][1] - x[1]];
            let r0 = first_point(spec);
            let a = r[1].atan2(r[0]) - r0[1].atan2(r0[0]);
            // In (-pi, pi].
            (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
        }
        None => 0.0,
    };
    BodyState { x, v, angle, omega }
}

/// The pairs with a particle of a normal-force body (`model = 1`) split off `ia` (each
/// list in `ia`'s order): the first list for the SPH sums of the fluid, the second for
/// [`body_force`]. A dummy-particle body (`model = 2`) stays in the sums with the fluid;
/// its pairs with a wall or a body particle are dropped (a body striking a wall is not
/// modelled, and its own particles' pressure and velocity come from the fluid alone).
pub fn split_pairs<const D: usize>(
    geom: &Particles<D>,
    ia: Pairs<D>,
    bodies: &[BodySpec],
) -> (Pairs<D>, Pairs<D>) {
    let mut fluid = Pairs::default();
    let mut body = Pairs::default();
    let model =
        |t: i32| body_of(t).map(|k| bodies.get(k).map_or(BodyModel::NormalForce, |b| b.model));
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        let (ti, tj) = (geom.part_type[i], geom.part_type[j]);
        let (mi, mj) = (model(ti), model(tj));
        let to = match (mi, mj) {
            (None, None) => &mut fluid,
            (Some(BodyModel::NormalForce), _) | (_, Some(BodyModel::NormalForce)) => &mut body,
            // A dummy body with a fluid particle: in the sums; with anything else: dropped.
            (Some(_), None) if tj > 0 => &mut fluid,
            (None, Some(_)) if ti > 0 => &mut fluid,
            _ => continue,
        };
        to.push(i, j, ia.w[n], ia.dwdx[n]);
    }
    (fluid, body)
}

/// A normal-force body's boundary particles as Eq. (26) reads them: its centre of mass
/// X (padded to three components), each particle's outward normal n_k (its rows' order),
/// and the mean spacing dp.
struct Boundary<const D: usize> {
    centre: [f64; 3],
    normals: Vec<[f64; D]>,
    spacing: f64,
}

/// The boundary of body `k` at its state read from its particles: in 2D the rotated
/// normal of [`BodySpec::normal_local`] and dp = perimeter / N; in 3D R n(r0_k) of
/// [`crate::paper::boundary_body_3d::surface_normal`] at the particle's body-frame position
/// r0_k (`points`, [`crate::beyond::dummy_body_3d::all_points`]) and dp = sqrt(area / N).
fn boundary<const D: usize>(
    geom: &Particles<D>,
    spec: &BodySpec,
    k: usize,
    points: &[[f64; 3]],
) -> Boundary<D> {
    let rows = body_rows(geom, k);
    let n = rows.len();
    if D == 3 {
        let s = crate::paper::rigid_body_3d::body_state_3d(geom, spec, k, points);
        let normals = points
            .iter()
            .map(|r0| {
                let nk = crate::paper::rigid_body_3d::mat_vec(
                    &s.r,
                    crate::paper::boundary_body_3d::surface_normal(spec, *r0),
                );
                std::array::from_fn(|d| nk[d])
            })
            .collect();
        return Boundary {
            centre: s.x,
            normals,
            spacing: crate::paper::boundary_body_3d::mean_spacing(spec, n),
        };
    }
    let s = body_state(geom, spec, k);
    let normals = rows
        .map(|i| {
            let r_k = [geom.x[i][0] - s.x[0], geom.x[i][1] - s.x[1]];
            let nk = rotate(spec.normal_local(rotate(r_k, -s.angle)), s.angle);
            std::array::from_fn(|d| nk[d])
        })
        .collect();
    Boundary {
        centre: [s.x[0], s.x[1], 0.0],
        normals,
        spacing: spec.perimeter() / n.max(1) as f64,
    }
}

/// `v` with three components (a 2D vector in the plane z = 0).
fn padded<const D: usize>(v: [f64; D]) -> [f64; 3] {
    std::array::from_fn(|d| if d < D { v[d] } else { 0.0 })
}

/// The normal force of Eq. (26), choice 1, between the fluid and the normal-force
/// bodies (2D and 3D): the force per unit mass on each particle (zero but on fluid
/// particles near a body) and the load on each body (its torque about X, in 2D the z
/// component alone). `body_pairs` from [`split_pairs`]; `points` the 3D bodies'
/// body-frame particles (empty in 2D); body-body and body-wall pairs are skipped (a body
/// striking a wall is neglected, Sec. 6.3).
pub fn body_force<const D: usize>(
    geom: &Particles<D>,
    body_pairs: &Pairs<D>,
    bodies: &[BodySpec],
    points: &[Vec<[f64; 3]>],
) -> (Vec<[f64; D]>, Vec<BodyLoad>) {
    let mut dvdt = vec![[0.0; D]; geom.tnp()];
    let mut loads = vec![BodyLoad::default(); bodies.len()];
    if D != 2 && D != 3 {
        return (dvdt, loads);
    }
    let boundaries: Vec<Option<(usize, Boundary<D>)>> = (0..bodies.len())
        .map(|k| {
            (bodies[k].model == BodyModel::NormalForce).then(|| {
                let r0 = points.get(k).map_or(&[][..], |p| &p[..]);
                (body_rows(geom, k).start, boundary(geom, &bodies[k], k, r0))
            })
        })
        .collect();
    for n in 0..body_pairs.niap() {
        let (i, j) = (body_pairs.i[n], body_pairs.j[n]);
        let (a, k, b) = match (body_of(geom.part_type[i]), body_of(geom.part_type[j])) {
            (None, Some(b)) if geom.part_type[i] > 0 => (i, j, b),
            (Some(b), None) if geom.part_type[j] > 0 => (j, i, b),
            _ => continue,
        };
        let Some((start, bd)) = boundaries.get(b).and_then(|x| x.as_ref()) else {
            continue;
        };
        let n_k = bd.normals[k - start];
        let x_ak = sub(geom.x[a], geom.x[k]);
        let h = 0.5 * (geom.hsml[a] + geom.hsml[k]);
        let (m_a, m_k) = (geom.mass[a], geom.mass[k]);
        let f = crate::paper::boundary_force::normal_force(
            BoundaryForceApproach::Monaghan2003,
            x_ak,
            n_k,
            m_a,
            m_k,
            h,
            bd.spacing,
            geom.c[a],
        );
        // f_ak on a; m_k f_ka = -m_a f_ak on k.
        let on_k: [f64; D] = std::array::from_fn(|d| -m_a * f[d]);
        for d in 0..D {
            dvdt[a][d] += f[d];
            loads[b].force[d] += on_k[d];
        }
        let r_k: [f64; 3] = std::array::from_fn(|d| padded(geom.x[k])[d] - bd.centre[d]);
        let t = crate::paper::rigid_body_3d::cross3(r_k, padded(on_k));
        for d in 0..3 {
            loads[b].torque[d] += t[d];
        }
    }
    (dvdt, loads)
}

/// One leap-frog step of every body (see the module doc): `loads` of this step,
/// gravity `g` (the last axis; 0 without), `first` the run's first step.
pub fn move_bodies<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    loads: &[BodyLoad],
    g: f64,
    dt: f64,
    first: bool,
) {
    if D != 2 {
        return;
    }
    let kick = if first { 0.5 * dt } else { dt };
    for (k, spec) in bodies.iter().enumerate() {
        let s = body_state(geom, spec, k);
        let load = loads.get(k).copied().unwrap_or_default();
        let m = spec.total_mass();
        // Eq. (31) and (32).
        let a = [load.force[0] / m, load.force[1] / m + g];
        let alpha = load.torque[2] / spec.inertia();
        let v = [s.v[0] + kick * a[0], s.v[1] + kick * a[1]];
        let omega = s.omega + kick * alpha;
        let x_new = [s.x[0] + dt * v[0], s.x[1] + dt * v[1]];
        let turn = dt * omega;
        // Eq. (33): the particles follow the rigid motion.
        for i in body_rows(geom, k) {
            let r = rotate([geom.x[i][0] - s.x[0], geom.x[i][1] - s.x[1]], turn);
            geom.x[i][0] = x_new[0] + r[0];
            geom.x[i][1] = x_new[1] + r[1];
            geom.v[i][0] = v[0] - omega * r[1];
            geom.v[i][1] = v[1] + omega * r[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(side: f64, density: f64) -> BodySpec {
        BodySpec {
            width: side,
            height: side,
            density,
            position: vec![1.0, 2.0],
            model: BodyModel::NormalForce,
            ..BodySpec::new(Shape::Rectangle)
        }
    }

    fn body_alone(spec: &BodySpec, dp: f64) -> Particles<2> {
        let mut p = Particles::<2>::zeros(0, 0);
        crate::scene::bodies::add_bodies(
            &mut p,
            std::slice::from_ref(spec),
            dp,
            3,
            1000.0,
            0.0,
            dp,
        );
        p
    }

    #[test]
    fn boundary_points_are_equally_spaced_and_centred() {
        let s = square(0.4, 500.0);
        let pts = boundary_points(&s, 0.05);
        assert_eq!(pts.len(), 32);
        for k in 0..pts.len() {
            let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
            assert!(((a[0] - b[0]).hypot(a[1] - b[1]) - 0.05).abs() < 1e-12);
        }
        let p = body_alone(&s, 0.05);
        let st = body_state(&p, &s, 0);
        assert!((st.x[0] - 1.0).abs() < 1e-14 && (st.x[1] - 2.0).abs() < 1e-14);
        assert_eq!(
            s.normal_local([-0.2, -0.2])[0],
            -std::f64::consts::FRAC_1_SQRT_2
        );
        assert_eq!(s.normal_local([0.2, 0.05]), [1.0, 0.0]);
    }

    #[test]
    fn a_free_body_under_a_constant_force_moves_as_the_leap_frog_says() {
        // The leap-frog integrates a constant acceleration exactly: X = X0 + a t^2 / 2.
        let mut s = square(0.4, 500.0);
        s.angle = 30.0;
        let mut p = body_alone(&s, 0.05);
        let m = s.total_mass();
        let load = BodyLoad {
            force: [3.0 * m, -m, 0.0],
            torque: [0.0; 3],
        };
        let (g, dt, n) = (-9.81, 1e-3, 400);
        for step in 1..=n {
            move_bodies(&mut p, std::slice::from_ref(&s), &[load], g, dt, step == 1);
        }
        let st = body_state(&p, &s, 0);
        let t = n as f64 * dt;
        let want = [1.0 + 1.5 * t * t, 2.0 + 0.5 * (g - 1.0) * t * t];
        assert!((st.x[0] - want[0]).abs() < 1e-12, "{:?} {want:?}", st.x);
        assert!((st.x[1] - want[1]).abs() < 1e-12, "{:?} {want:?}", st.x);
        // V half a step behind: a (t - dt/2).
        assert!((st.v[0] - 3.0 * (t - 0.5 * dt)).abs() < 1e-12);
        assert!((st.angle - 30f64.to_radians()).abs() < 1e-12);
        assert!(st.omega.abs() < 1e-12);
    }

    #[test]
    fn a_torque_couple_turns_the_body_about_its_centre() {
        let s = square(0.4, 500.0);
        let mut p = body_alone(&s, 0.05);
        let i = s.inertia();
        let torque = 2.0 * i; // alpha = 2 rad/s^2
        let load = BodyLoad {
            force: [0.0; 3],
            torque: [0.0, 0.0, torque],
        };
        let (dt, n) = (1e-3, 500);
        for step in 1..=n {
            move_bodies(
                &mut p,
                std::slice::from_ref(&s),
                &[load],
                0.0,
                dt,
                step == 1,
            );
        }
        let st = body_state(&p, &s, 0);
        let t = n as f64 * dt;
        assert!(
            (st.angle - t * t).abs() < 1e-10,
            "{} vs {}",
            st.angle,
            t * t
        );
        assert!((st.omega - 2.0 * (t - 0.5 * dt)).abs() < 1e-10);
        assert!((st.x[0] - 1.0).abs() < 1e-12 && (st.x[1] - 2.0).abs() < 1e-12);
        // Still rigid: the particles keep their distances from the centre.
        let r0 = boundary_points(&s, 0.05);
        for (q, r) in body_rows(&p, 0).zip(&r0) {
            let d = (p.x[q][0] - st.x[0]).hypot(p.x[q][1] - st.x[1]);
            assert!((d - r[0].hypot(r[1])).abs() < 1e-12);
        }
    }

    #[test]
    fn the_normal_force_conserves_the_momentum_of_body_and_fluid() {
        // Fluid particles around a tilted body, some close enough to be pushed.
        let mut s = square(0.4, 500.0);
        s.angle = 5.0;
        s.position = vec![0.0, 0.0];
        let dx = 0.05;
        let body = body_alone(&s, dx);
        let mut p = Particles::<2>::zeros(0, 0);
        let mut n = 0;
        for i in -8..=8 {
            for j in -8..=8 {
                let x = [(i as f64 + 0.3) * dx, (j as f64 + 0.1) * dx];
                let local = rotate(x, -s.angle.to_radians());
                if !s.contains_local(local, 0.2 * dx) {
                    p.x.push(x);
                    n += 1;
                }
            }
        }
        p.nrp = n;
        p.v = vec![[0.0; 2]; n];
        p.mass = vec![2.5; n];
        p.rho = vec![1000.0; n];
        p.p = vec![0.0; n];
        p.c = vec![40.0; n];
        p.e = vec![0.0; n];
        p.hsml = vec![1.2 * dx; n];
        p.part_type = vec![crate::particles::WATER; n];
        p.x.extend(&body.x);
        p.v.extend(&body.v);
        p.mass.extend(&body.mass);
        p.rho.extend(&body.rho);
        p.p.extend(&body.p);
        p.c.extend(&body.c);
        p.e.extend(&body.e);
        p.hsml.extend(&body.hsml);
        p.part_type.extend(&body.part_type);
        p.unit_normal = body.unit_normal.clone();
        p.nvp = body.nvp;
        let kernel = crate::kernel::SmoothingKernel {
            skf: crate::parameters::Skf::CubicSpline,
            quintic_3d_norm: crate::parameters::QuinticNorm::Liu,
            quintic_gradient_bug: false,
        };
        let ia = crate::direct_find::direct_find(&p, &kernel, 1_000_000).unwrap();
        let (_, bp) = split_pairs(&p, ia, std::slice::from_ref(&s));
        let (dvdt, loads) = body_force(&p, &bp, std::slice::from_ref(&s), &[]);
        let mut total = loads[0].force;
        let mut scale = 0.0f64;
        for a in 0..p.nrp {
            for d in 0..2 {
                total[d] += p.mass[a] * dvdt[a][d];
                scale = scale.max((p.mass[a] * dvdt[a][d]).abs());
            }
        }
        assert!(scale > 1.0, "the fluid is pushed: {scale}");
        assert!(total[0].abs() < 1e-12 * scale && total[1].abs() < 1e-12 * scale);
        assert!(loads[0].torque[2].abs() > 0.0);
    }
}
