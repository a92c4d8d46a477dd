//! Ports no original routine: floating rigid bodies in 3D: SPHM paper Sec. 8, Eqs.
//! (31)-(33) with the inertia tensor.
//!
//! Neither original implements Sec. 8. A 3D body is a box (`width` x `depth` x `height`
//! along its own x, y, z axes) or a sphere, filled with dummy particles
//! ([`crate::beyond::dummy_body_3d`], `model = 2`) or described by boundary particles on its
//! surface ([`crate::paper::boundary_body_3d`], `model = 1`). Its rigid motion:
//!
//! - **Centre of mass**, Eq. (31): M dV/dt = F + M g, F = sum_k m_k f_k.
//! - **Rotation**, Eq. (32) in 3D: dL/dt = T, T = sum_k (x_k - X) x m_k f_k, with the
//!   angular momentum about the centre L = I Omega, I = R I_b R^T the world-frame
//!   inertia tensor, R the body's rotation (body frame to world), I_b its diagonal
//!   tensor in the body frame: a box's M (d^2 + h^2)/12, M (w^2 + h^2)/12,
//!   M (w^2 + d^2)/12, a sphere's 2/5 M r^2 (Euler's equations: I dOmega/dt = T -
//!   Omega x L).
//! - **Particles**, Eq. (33): v_k = V + Omega x (x_k - X).
//!
//! Integrated with the fluid's leap-frog (SPHM paper Sec. 5.4) as the 2D bodies are
//! ([`crate::paper::rigid_body::move_bodies`]): V and L live at half steps, X and R at whole
//! steps; step 1 goes dt/2 from rest, later steps V^{n+1/2} = V^{n-1/2} + dt A^n and
//! L^{n+1/2} = L^{n-1/2} + dt T^n (so a torque-free body keeps L to round-off). The body
//! turns by Q = exp(dt Omega_mid x) (Rodrigues), Omega_mid = I(R_mid)^-1 L^{n+1/2} at the
//! orientation half a step on, R_mid = exp(dt/2 I(R^n)^-1 L^{n+1/2} x) R^n (the
//! midpoint rule: second order); R^{n+1} = Q R^n (Gram-Schmidt keeps it a rotation), X +=
//! dt V, x_k = X + R^{n+1} r0_k from the particle's body-frame position r0_k, and each
//! particle takes v_k = V + Omega x (x_k - X) with Omega = I(R^{n+1})^-1 L^{n+1/2}, so
//! that L reads back exactly (to a few ulps a step).
//!
//! The state is read back from the particles ([`body_state_3d`]), as in 2D: X their mean
//! (the fill is symmetric about the centre), R from their body-frame positions r0_k
//! (R = (sum_k (x_k - X) r0_k^T) (sum_k r0_k r0_k^T)^-1, exact for a rigid arrangement),
//! V their mean velocity, Omega = J^-1 sum_k (x_k - X) x (v_k - V) with J = sum_k
//! (|r_k|^2 1 - r_k r_k^T) (exact for the motion of Eq. (33)), L = I(R) Omega. A restart
//! needs nothing else.
//!
//! Input: the body specifications, the state, the loads. Output: the state
//! ([`body_state_3d`]), the bodies moved one step ([`move_bodies_3d`]), the inertia tensor
//! ([`inertia_body`]) and the rotation helpers.

use crate::paper::body::{body_rows, BodyLoad, BodySpec};
use crate::particles::Particles;

/// The first three components of `a` (a 3D state's vector; `D` is 3 wherever this is
/// called).
pub fn three<const D: usize>(a: [f64; D]) -> [f64; 3] {
    std::array::from_fn(|d| a[d])
}

/// `a` as a vector of the state's `D` (= 3) components.
pub fn of_three<const D: usize>(a: [f64; 3]) -> [f64; D] {
    std::array::from_fn(|d| a[d])
}

/// A 3 x 3 matrix, rows first.
pub type Mat3 = [[f64; 3]; 3];

/// The identity.
pub const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// a x b.
pub fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a . b.
pub fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// m v.
pub fn mat_vec(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i] += m[i][j] * v[j];
        }
    }
    out
}

/// a b.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                out[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    out
}

/// m^T.
pub fn transpose(m: &Mat3) -> Mat3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = m[j][i];
        }
    }
    out
}

/// m^-1 by cofactors (None when singular).
pub fn inverse(m: &Mat3) -> Option<Mat3> {
    let c = |i: usize, j: usize| {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
        m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = c(j, i) / det;
        }
    }
    Some(out)
}

/// The rotation by the angle |w| about w (Rodrigues' formula): exp(w x), w x the cross product with w.
pub fn rotation(w: [f64; 3]) -> Mat3 {
    let angle = dot3(w, w).sqrt();
    if angle == 0.0 {
        return IDENTITY;
    }
    let k = [w[0] / angle, w[1] / angle, w[2] / angle];
    let (s, c) = angle.sin_cos();
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = (1.0 - c) * k[i] * k[j] + if i == j { c } else { 0.0 };
        }
    }
    // + sin [k]x.
    out[0][1] -= s * k[2];
    out[0][2] += s * k[1];
    out[1][0] += s * k[2];
    out[1][2] -= s * k[0];
    out[2][0] -= s * k[1];
    out[2][1] += s * k[0];
    out
}

/// The rotation nearest `m` by Gram-Schmidt on its columns (the body's axes in the world
/// frame): a product of rotations stays a rotation to round-off, without its error
/// adding up over the steps.
pub fn orthonormal(m: &Mat3) -> Mat3 {
    let col = |c: usize| [m[0][c], m[1][c], m[2][c]];
    let unit = |v: [f64; 3]| {
        let n = dot3(v, v).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    let e0 = unit(col(0));
    let c1 = col(1);
    let d01 = dot3(e0, c1);
    let e1 = unit([
        c1[0] - d01 * e0[0],
        c1[1] - d01 * e0[1],
        c1[2] - d01 * e0[2],
    ]);
    let e2 = cross3(e0, e1);
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        out[i] = [e0[i], e1[i], e2[i]];
    }
    out
}

/// The unit quaternion (w, x, y, z) of the rotation `r`, w >= 0 (Shepperd's method:
/// the largest of the four squares first).
pub fn quaternion(r: &Mat3) -> [f64; 4] {
    let t = r[0][0] + r[1][1] + r[2][2];
    let q = if t > r[0][0].max(r[1][1]).max(r[2][2]) {
        let w = 0.5 * (1.0 + t).sqrt();
        let f = 0.25 / w;
        [
            w,
            (r[2][1] - r[1][2]) * f,
            (r[0][2] - r[2][0]) * f,
            (r[1][0] - r[0][1]) * f,
        ]
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let x = 0.5 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt();
        let f = 0.25 / x;
        [
            (r[2][1] - r[1][2]) * f,
            x,
            (r[0][1] + r[1][0]) * f,
            (r[0][2] + r[2][0]) * f,
        ]
    } else if r[1][1] >= r[2][2] {
        let y = 0.5 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt();
        let f = 0.25 / y;
        [
            (r[0][2] - r[2][0]) * f,
            (r[0][1] + r[1][0]) * f,
            y,
            (r[1][2] + r[2][1]) * f,
        ]
    } else {
        let z = 0.5 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt();
        let f = 0.25 / z;
        [
            (r[1][0] - r[0][1]) * f,
            (r[0][2] + r[2][0]) * f,
            (r[1][2] + r[2][1]) * f,
            z,
        ]
    };
    if q[0] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// The body's initial rotation: `angle` degrees about `axis` (empty: the y axis). The
/// axis is scaled by its largest component before its length is taken, so that an axis
/// of huge or subnormal components (1e308, 1e-320) keeps its direction.
pub fn initial_rotation(spec: &BodySpec) -> Mat3 {
    let axis = if spec.axis.len() == 3 {
        [spec.axis[0], spec.axis[1], spec.axis[2]]
    } else {
        [0.0, 1.0, 0.0]
    };
    let largest = axis.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest == 0.0 || !largest.is_finite() {
        return IDENTITY;
    }
    let axis = axis.map(|v| v / largest);
    let n = dot3(axis, axis).sqrt();
    if n == 0.0 {
        return IDENTITY;
    }
    let a = spec.angle.to_radians() / n;
    rotation([a * axis[0], a * axis[1], a * axis[2]])
}

/// The diagonal of the inertia tensor I_b in the body frame (Eq. (32)): a box's
/// M (d^2 + h^2)/12, M (w^2 + h^2)/12, M (w^2 + d^2)/12 (w, d, h along x, y, z), a
/// sphere's 2/5 M r^2.
pub fn inertia_body(spec: &BodySpec) -> [f64; 3] {
    spec.inertia_tensor()
}

/// I^-1 v with I = R I_b R^T: R (I_b^-1 (R^T v)).
pub fn inverse_inertia_times(spec: &BodySpec, r: &Mat3, v: [f64; 3]) -> [f64; 3] {
    let ib = inertia_body(spec);
    let b = mat_vec(&transpose(r), v);
    mat_vec(r, [b[0] / ib[0], b[1] / ib[1], b[2] / ib[2]])
}

/// I v with I = R I_b R^T.
pub fn inertia_times(spec: &BodySpec, r: &Mat3, v: [f64; 3]) -> [f64; 3] {
    let ib = inertia_body(spec);
    let b = mat_vec(&transpose(r), v);
    mat_vec(r, [b[0] * ib[0], b[1] * ib[1], b[2] * ib[2]])
}

/// A 3D body's rigid motion, read from its particles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyState3 {
    /// X: the centre of mass.
    pub x: [f64; 3],
    /// V (a half step behind X during a run).
    pub v: [f64; 3],
    /// R: body frame to world.
    pub r: Mat3,
    /// Omega (world frame).
    pub omega: [f64; 3],
    /// L = I Omega about X (world frame; a half step behind X during a run).
    pub l: [f64; 3],
}

/// X, V, R, Omega and L of body `k` from its particles (see the module doc); `r0` its
/// particles' body-frame positions ([`crate::beyond::dummy_body_3d::body_points`]).
pub fn body_state_3d<const D: usize>(
    geom: &Particles<D>,
    spec: &BodySpec,
    k: usize,
    r0: &[[f64; 3]],
) -> BodyState3 {
    let rows = body_rows(geom, k);
    let n = rows.len().max(1) as f64;
    let (mut x, mut v) = ([0.0; 3], [0.0; 3]);
    for i in rows.clone() {
        for d in 0..3 {
            x[d] += geom.x[i][d];
            v[d] += geom.v[i][d];
        }
    }
    for d in 0..3 {
        x[d] /= n;
        v[d] /= n;
    }
    let mut a = [[0.0; 3]; 3];
    let mut s = [[0.0; 3]; 3];
    let mut j = [[0.0; 3]; 3];
    let mut h = [0.0; 3];
    for (q, i) in rows.enumerate() {
        let r = [
            geom.x[i][0] - x[0],
            geom.x[i][1] - x[1],
            geom.x[i][2] - x[2],
        ];
        let u = [
            geom.v[i][0] - v[0],
            geom.v[i][1] - v[1],
            geom.v[i][2] - v[2],
        ];
        let b = r0.get(q).copied().unwrap_or([0.0; 3]);
        let r2 = dot3(r, r);
        for p in 0..3 {
            for c in 0..3 {
                a[p][c] += r[p] * b[c];
                s[p][c] += b[p] * b[c];
                j[p][c] -= r[p] * r[c];
            }
            j[p][p] += r2;
        }
        let ru = cross3(r, u);
        for d in 0..3 {
            h[d] += ru[d];
        }
    }
    let rot = inverse(&s).map_or(IDENTITY, |si| mat_mul(&a, &si));
    let omega = inverse(&j).map_or([0.0; 3], |ji| mat_vec(&ji, h));
    let l = inertia_times(spec, &rot, omega);
    BodyState3 {
        x,
        v,
        r: rot,
        omega,
        l,
    }
}

/// One leap-frog step of every 3D body (see the module doc): `loads` of this step,
/// gravity `g` along z (0 without), `first` the run's first step, `points` each body's
/// body-frame particle positions.
pub fn move_bodies_3d<const D: usize>(
    geom: &mut Particles<D>,
    bodies: &[BodySpec],
    points: &[Vec<[f64; 3]>],
    loads: &[BodyLoad],
    g: f64,
    dt: f64,
    first: bool,
) {
    let kick = if first { 0.5 * dt } else { dt };
    for (k, spec) in bodies.iter().enumerate() {
        let s = body_state_3d(geom, spec, k, &points[k]);
        let load = loads.get(k).copied().unwrap_or_default();
        let m = spec.total_mass();
        // Eq. (31) and Eq. (32) as dL/dt = T.
        let a = [load.force[0] / m, load.force[1] / m, load.force[2] / m + g];
        let mut v = [0.0; 3];
        let mut l = [0.0; 3];
        for d in 0..3 {
            v[d] = s.v[d] + kick * a[d];
            l[d] = s.l[d] + kick * load.torque[d];
        }
        // The midpoint rule for dR/dt = [I(R)^-1 L]x R.
        let w0 = inverse_inertia_times(spec, &s.r, l);
        let r_mid = mat_mul(
            &rotation([0.5 * dt * w0[0], 0.5 * dt * w0[1], 0.5 * dt * w0[2]]),
            &s.r,
        );
        let w_mid = inverse_inertia_times(spec, &r_mid, l);
        let q = rotation([dt * w_mid[0], dt * w_mid[1], dt * w_mid[2]]);
        let r_new = orthonormal(&mat_mul(&q, &s.r));
        let omega = inverse_inertia_times(spec, &r_new, l);
        let x_new = [s.x[0] + dt * v[0], s.x[1] + dt * v[1], s.x[2] + dt * v[2]];
        // Eq. (33): the particles follow the rigid motion, placed from their body-frame
        // positions (turning the previous positions by Q instead lets the round-off of
        // every step add up in the body's shape: its angular momentum then drifted as
        // the square of the steps, 2.4e-10 of L after 8000 torque-free steps).
        for (n, i) in body_rows(geom, k).enumerate() {
            let r = mat_vec(&r_new, points[k].get(n).copied().unwrap_or([0.0; 3]));
            let u = cross3(omega, r);
            for d in 0..3 {
                geom.x[i][d] = x_new[d] + r[d];
                geom.v[i][d] = v[d] + u[d];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_axis_of_huge_or_subnormal_components_keeps_its_direction() {
        let turned = |axis: Vec<f64>| {
            let spec = BodySpec {
                angle: 30.0,
                axis,
                ..BodySpec::new(crate::paper::rigid_body::Shape::Box)
            };
            initial_rotation(&spec)
        };
        for (odd, plain) in [
            (vec![1e308, 1e308, 1e308], vec![1.0, 1.0, 1.0]),
            (vec![1e-320, 0.0, 0.0], vec![1.0, 0.0, 0.0]),
            (vec![0.0, -5e-324, 5e-324], vec![0.0, -1.0, 1.0]),
        ] {
            let (a, b) = (turned(odd.clone()), turned(plain));
            assert_ne!(a, IDENTITY, "{odd:?} lost the tilt");
            for i in 0..3 {
                for j in 0..3 {
                    assert!((a[i][j] - b[i][j]).abs() < 1e-15, "{odd:?}: {a:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn orthonormal_keeps_a_rotation_and_mends_a_perturbed_one() {
        let r = rotation([0.3, -0.2, 0.5]);
        let mut bent = r;
        bent[0][1] += 1e-9;
        bent[2][2] *= 1.0 + 1e-9;
        for (m, tol) in [(r, 1e-15), (bent, 2e-9)] {
            let o = orthonormal(&m);
            let id = mat_mul(&o, &transpose(&o));
            for i in 0..3 {
                for j in 0..3 {
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((id[i][j] - want).abs() < 1e-15, "{id:?}");
                    assert!((o[i][j] - r[i][j]).abs() < tol, "{o:?}");
                }
            }
        }
    }

    #[test]
    fn rotations_quaternions_and_inverses_agree() {
        let r = rotation([0.3, -0.2, 0.5]);
        let rt = transpose(&r);
        let id = mat_mul(&r, &rt);
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((id[i][j] - want).abs() < 1e-15);
            }
        }
        let inv = inverse(&r).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert!((inv[i][j] - rt[i][j]).abs() < 1e-15);
            }
        }
        // The quaternion of a rotation by a about n: (cos a/2, sin a/2 n).
        let (a, n) = (0.7f64, [0.0, 0.6, 0.8]);
        let q = quaternion(&rotation([a * n[0], a * n[1], a * n[2]]));
        let want = [
            (0.5 * a).cos(),
            0.0,
            0.6 * (0.5 * a).sin(),
            0.8 * (0.5 * a).sin(),
        ];
        for d in 0..4 {
            assert!((q[d] - want[d]).abs() < 1e-15, "{q:?} {want:?}");
        }
        // A half turn about x: trace -1.
        let q = quaternion(&rotation([std::f64::consts::PI, 0.0, 0.0]));
        assert!((q[1].abs() - 1.0).abs() < 1e-15 && q[0].abs() < 1e-15);
    }
}
