//! Ports no original routine: 3D floating bodies of boundary particles (`[[body]] model =
//! 1`): the particles on the body's surface and their normals, for the normal force of SPHM
//! paper Sec. 6.3.1, Eq. (26), on the fluid (Sec. 8 after Monaghan, Kos & Issa 2003).
//!
//! Neither original has it. The 3D counterpart of the 2D body's ring of boundary
//! particles ([`crate::paper::rigid_body::boundary_points`]): one layer of particles "equally
//! spaced" on the surface, out of the fluid's SPH sums, each pushing a fluid particle
//! near it along its outward normal n_k with Eq. (26), choice 1 (B = Gamma(y) chi(x),
//! x the distance along the surface, y along n_k; [`crate::paper::rigid_body::body_force`]).
//!
//! - **A box** (`width` x `depth` x `height` along its own x, y, z): each side split
//!   into whole intervals, n_d = round(size_d / dp), the lattice points of the box's
//!   faces, edges and corners once each; n_k the face's normal, on an edge the bisector
//!   of its two faces and at a corner the diagonal (the sum of the faces' normals,
//!   normalised: Sec. 6.3.3's "halfway" normal).
//! - **A sphere**: round(4 pi R^2 / dp^2) particles (even, at least six) on the sphere
//!   of radius R, half on a Fibonacci spiral over the upper half and their mirror images
//!   ([`shell`]), so that their mean is the centre; n_k the radius.
//!
//! Each carries M / N, M the body's mass (Eq. (26)'s m_k; Eqs. (31)-(32) read the body's
//! own M and inertia tensor). The spacing dp is `spacing`, or the fluid's.
//!
//! Input: the body, the spacing. Output: the body-frame particles ([`surface_points`]),
//! the outward normal at one of them ([`surface_normal`]), the mean spacing
//! ([`mean_spacing`]).

use crate::paper::body::{BodySpec, Shape};

/// A point is on a box's face when its coordinate is at the half side, up to this
/// fraction of the side.
const FACE_TOLERANCE: f64 = 1e-9;

/// The sides (w, d, h) of a box along its own x, y, z.
fn sides(spec: &BodySpec) -> [f64; 3] {
    [spec.width, spec.depth, spec.height]
}

/// The boundary particles of a 3D body in its own frame (centre at 0, unrotated), at
/// about `dp` apart (see the module doc): a box's surface lattice by z, then y, then x; a
/// sphere's spiral.
pub fn surface_points(spec: &BodySpec, dp: f64) -> Vec<[f64; 3]> {
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let size = sides(spec);
            let n: [usize; 3] = std::array::from_fn(|d| ((size[d] / dp).round() as usize).max(1));
            let mut pts = Vec::new();
            for kz in 0..=n[2] {
                for jy in 0..=n[1] {
                    for ix in 0..=n[0] {
                        let idx = [ix, jy, kz];
                        if (0..3).any(|d| idx[d] == 0 || idx[d] == n[d]) {
                            pts.push(std::array::from_fn(|d| {
                                -0.5 * size[d] + size[d] * idx[d] as f64 / n[d] as f64
                            }));
                        }
                    }
                }
            }
            pts
        }
        Shape::Sphere | Shape::Circle => {
            let count = (surface_area(spec) / (dp * dp)).round() as usize;
            shell(spec.radius, count)
        }
    }
}

/// The outward unit normal at the body-frame boundary point `local`: a box's face
/// normal, the normalised sum of the faces' normals on an edge or at a corner; a
/// sphere's radius.
pub fn surface_normal(spec: &BodySpec, local: [f64; 3]) -> [f64; 3] {
    let n = match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let size = sides(spec);
            std::array::from_fn(|d| {
                let on_face = (local[d].abs() - 0.5 * size[d]).abs() <= FACE_TOLERANCE * size[d];
                if on_face {
                    local[d].signum()
                } else {
                    0.0
                }
            })
        }
        Shape::Sphere | Shape::Circle => local,
    };
    let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if norm > 0.0 {
        [n[0] / norm, n[1] / norm, n[2] / norm]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// The surface area of a box or a sphere.
pub fn surface_area(spec: &BodySpec) -> f64 {
    match spec.shape {
        Shape::Box | Shape::Rectangle => {
            let [w, d, h] = sides(spec);
            2.0 * (w * d + w * h + d * h)
        }
        Shape::Sphere | Shape::Circle => 4.0 * std::f64::consts::PI * spec.radius * spec.radius,
    }
}

/// The boundary particles' mean spacing, sqrt(area / N) for `count` of them (chi(x)'s
/// dp of Eq. (26); the 2D body's perimeter / N).
pub fn mean_spacing(spec: &BodySpec, count: usize) -> f64 {
    (surface_area(spec) / count.max(1) as f64).sqrt()
}

/// The fewest particles of a sphere's shell (three antipodal pairs).
const MIN_SHELL_POINTS: usize = 6;
/// The golden angle pi (3 - sqrt 5) of the Fibonacci spiral (radians).
const GOLDEN_ANGLE: f64 = 2.399_963_229_728_653;

/// About `count` points on the sphere of radius `r` (even, at least six): half on a
/// Fibonacci spiral over the upper half, each followed by its mirror image through the
/// centre, so that their mean is the centre.
pub fn shell(r: f64, count: usize) -> Vec<[f64; 3]> {
    let half = count.max(MIN_SHELL_POINTS).div_ceil(2);
    let n = 2 * half;
    let mut pts = Vec::with_capacity(n);
    for q in 0..half {
        let z = 1.0 - (2 * q + 1) as f64 / n as f64;
        let rho = (1.0 - z * z).max(0.0).sqrt();
        let phi = GOLDEN_ANGLE * q as f64;
        let u = [rho * phi.cos(), rho * phi.sin(), z];
        pts.push([r * u[0], r * u[1], r * u[2]]);
        pts.push([-r * u[0], -r * u[1], -r * u[2]]);
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::rigid_body::BodyModel;

    fn spec(shape: Shape, size: [f64; 3], radius: f64) -> BodySpec {
        BodySpec {
            width: size[0],
            depth: size[1],
            height: size[2],
            radius,
            density: 500.0,
            position: vec![0.0; 3],
            model: BodyModel::NormalForce,
            ..BodySpec::new(shape)
        }
    }

    #[test]
    fn a_box_s_surface_lattice_is_centred_with_face_edge_and_corner_normals() {
        let b = spec(Shape::Box, [0.4, 0.2, 0.3], 0.0);
        let pts = surface_points(&b, 0.1);
        // (4+1)(2+1)(3+1) lattice points less the (4-1)(2-1)(3-1) inside.
        assert_eq!(pts.len(), 60 - 6);
        let mut c = [0.0; 3];
        for x in &pts {
            for d in 0..3 {
                c[d] += x[d];
            }
        }
        assert!(c.iter().all(|v| v.abs() < 1e-14), "{c:?}");
        assert_eq!(surface_normal(&b, [0.0, 0.0, -0.15]), [0.0, 0.0, -1.0]);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let edge = surface_normal(&b, [0.2, 0.0, 0.15]);
        assert!((edge[0] - s).abs() < 1e-15 && edge[1] == 0.0 && (edge[2] - s).abs() < 1e-15);
        let corner = surface_normal(&b, [-0.2, 0.1, 0.15]);
        let t = 1.0 / 3f64.sqrt();
        assert!((corner[0] + t).abs() < 1e-15 && (corner[1] - t).abs() < 1e-15);
        // Every point is on the surface with a unit normal.
        for x in &pts {
            let n = surface_normal(&b, *x);
            assert!(((n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) - 1.0).abs() < 1e-15);
        }
        assert!((mean_spacing(&b, pts.len()) - (0.52f64 / 54.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn a_sphere_s_particles_sit_on_it_centred_with_radial_normals() {
        let b = spec(Shape::Sphere, [0.0; 3], 0.25);
        let pts = surface_points(&b, 0.05);
        let want = (4.0 * std::f64::consts::PI * 0.0625 / 0.0025).round() as usize;
        assert!(pts.len() == want || pts.len() == want + 1, "{}", pts.len());
        let mut c = [0.0; 3];
        for x in &pts {
            let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
            assert!((r - 0.25).abs() < 1e-14);
            let n = surface_normal(&b, *x);
            for d in 0..3 {
                assert!((n[d] - x[d] / r).abs() < 1e-15);
                c[d] += x[d];
            }
        }
        assert!(c.iter().all(|v| v.abs() < 1e-13), "{c:?}");
    }
}
