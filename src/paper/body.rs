//! Ports no original routine: the floating bodies of SPHM paper Sec. 8, as the keys of a
//! `[[body]]` table give them: shape, size, mass, placement, and the wall model of each.
//!
//! Neither original implements Sec. 8. A 2D body is a rectangle or a circle, a 3D one a
//! box or a sphere; its mass M is `mass` or `density` times its area (volume), its
//! moment of inertia that of a uniform body (Eq. (32)): a rectangle's
//! M (w^2 + h^2)/12, a disc's M r^2/2, the diagonal tensor of a box and a sphere.
//!
//! Input: the keys of one `[[body]]`. Output: [`BodySpec`] and its geometry (area, mass,
//! inertia, perimeter, the outward normal of a boundary point).

use crate::parameters::coded_enum;
use crate::particles::Particles;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A sphere's moment of inertia is this times M r^2.
const SPHERE_INERTIA: f64 = 0.4;
/// A box's moments are M (a^2 + b^2) over this.
const BOX_INERTIA_DIVISOR: f64 = 12.0;

/// A corner's two sides meet where both local coordinates are at the half sides, up to
/// this fraction of the side.
pub const CORNER_TOLERANCE: f64 = 1e-9;

coded_enum! {
    /// `body.shape`.
    pub enum Shape: "body.shape", String {
        /// `width` x `height`, sides along the body's axes.
        Rectangle = "rectangle".to_string() => "rectangle (width, height)",
        /// A disc of `radius`.
        Circle = "circle".to_string() => "circle (radius)",
        /// 3D: `width` x `depth` x `height` along the body's own x, y, z axes
        /// ([`crate::paper::rigid_body_3d`]).
        Box = "box".to_string() => "box (width, height, depth; 3D)",
        /// 3D: a ball of `radius`.
        Sphere = "sphere".to_string() => "sphere (radius; 3D)",
    }
}

coded_enum! {
    /// `body.model`: how the body's wall acts on the fluid.
    pub enum BodyModel: "body.model", i64 {
        /// One ring of boundary particles, out of the SPH sums, with the normal force of
        /// Eq. (26) (Sec. 8 after Monaghan, Kos & Issa 2003).
        NormalForce = 1 => "boundary particles with the normal force of Eq. (26)",
        /// Dummy particles on the fluid's lattice spacing filling the body to the
        /// kernel's support, in the SPH sums (Adami, Hu & Adams 2012; crate::beyond::dummy_body).
        Dummy = 2 => "dummy particles in the SPH sums, Adami, Hu & Adams 2012",
    }
}

impl Default for BodyModel {
    /// The dummy particles: the fluid meets them as it meets the tank's dummy walls.
    fn default() -> Self {
        BodyModel::Dummy
    }
}

/// One `[[body]]`: a rigid body's shape, mass and initial placement.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// `shape`: "rectangle" or "circle".
    pub shape: Shape,
    /// `width` of a rectangle (m), along its own x axis.
    #[serde(default)]
    pub width: f64,
    /// `height` of a rectangle (m).
    #[serde(default)]
    pub height: f64,
    /// `radius` of a circle or a sphere (m).
    #[serde(default)]
    pub radius: f64,
    /// `depth` of a box (m), along its own y axis (3D; 0 in 2D).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub depth: f64,
    /// `density` (kg/m^3); 0 when `mass` is given.
    #[serde(default)]
    pub density: f64,
    /// `mass` (kg per metre of depth in 2D, kg in 3D); 0 when `density` is given.
    #[serde(default)]
    pub mass: f64,
    /// `position` of the centre [x, y] (2D) or [x, y, z] (3D) (m); empty: the scene's
    /// own (floating-box: the tank's middle at the draft of Archimedes, its faces moved
    /// by at most dx/2 to lie midway between the fluid's lattice lines).
    #[serde(default)]
    pub position: Vec<f64>,
    /// `angle` (degrees, anticlockwise; in 3D right-handed about `axis`).
    #[serde(default)]
    pub angle: f64,
    /// `axis` of the 3D rotation by `angle` (any length > 0); empty: the y axis (the
    /// horizontal axis across the x-z plane, so that `angle` tilts a 3D body as it tilts
    /// a 2D one). 2D: empty only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub axis: Vec<f64>,
    /// `spacing` of the boundary particles (m); 0: the fluid's particle spacing (the
    /// only value of `model = 2`, whose particles continue the fluid's lattice).
    #[serde(default)]
    pub spacing: f64,
    /// `model`: 1 boundary particles with the normal force, 2 dummy particles.
    #[serde(default)]
    pub model: BodyModel,
}

/// Whether `v` is 0 (the 3D keys are not written for a 2D body).
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// A sphere's volume is this times r^3 (4 pi / 3).
const SPHERE_VOLUME: f64 = 4.0 * std::f64::consts::PI / 3.0;

impl BodySpec {
    /// A body of `shape` with every other key at its TOML default (sizes, density, mass
    /// and angle 0, position and axis empty, dummy particles): the base of a struct
    /// update, `BodySpec { width: 0.5, height: 0.5, ..BodySpec::new(Shape::Rectangle) }`.
    pub fn new(shape: Shape) -> Self {
        BodySpec {
            shape,
            width: 0.0,
            height: 0.0,
            radius: 0.0,
            depth: 0.0,
            density: 0.0,
            mass: 0.0,
            position: Vec::new(),
            angle: 0.0,
            axis: Vec::new(),
            spacing: 0.0,
            model: BodyModel::default(),
        }
    }

    /// A normal-force body's boundary particle spacing: its `spacing`, or the fluid's `dx`
    /// where that is 0.
    pub fn boundary_spacing(&self, dx: f64) -> f64 {
        if self.spacing > 0.0 {
            self.spacing
        } else {
            dx
        }
    }

    /// Area (2D: volume per metre of depth); a 3D shape's volume.
    pub fn area(&self) -> f64 {
        match self.shape {
            Shape::Rectangle => self.width * self.height,
            Shape::Circle => std::f64::consts::PI * self.radius * self.radius,
            Shape::Box => self.width * self.height * self.depth,
            Shape::Sphere => SPHERE_VOLUME * self.radius.powi(3),
        }
    }

    /// Whether the shape is a 3D one (box, sphere).
    pub fn is_3d(&self) -> bool {
        matches!(self.shape, Shape::Box | Shape::Sphere)
    }

    /// M: `mass`, or `density` times the area.
    pub fn total_mass(&self) -> f64 {
        if self.mass > 0.0 {
            self.mass
        } else {
            self.density * self.area()
        }
    }

    /// I about the centre of mass of a uniform body (Eq. (32)).
    pub fn inertia(&self) -> f64 {
        let m = self.total_mass();
        match self.shape {
            Shape::Rectangle => m * (self.width * self.width + self.height * self.height) / 12.0,
            Shape::Circle => 0.5 * m * self.radius * self.radius,
            // 3D shapes: the tensor of crate::paper::rigid_body_3d; here its zz component.
            Shape::Box | Shape::Sphere => self.inertia_tensor()[2],
        }
    }

    /// The diagonal inertia tensor in the body frame (Eq. (32) in 3D): a box's
    /// M (d^2 + h^2)/12, M (w^2 + h^2)/12, M (w^2 + d^2)/12, a sphere's 2/5 M r^2.
    pub fn inertia_tensor(&self) -> [f64; 3] {
        let m = self.total_mass();
        match self.shape {
            Shape::Box | Shape::Rectangle => {
                let (w, d, h) = (self.width, self.depth, self.height);
                [
                    m * (d * d + h * h) / BOX_INERTIA_DIVISOR,
                    m * (w * w + h * h) / BOX_INERTIA_DIVISOR,
                    m * (w * w + d * d) / BOX_INERTIA_DIVISOR,
                ]
            }
            Shape::Sphere | Shape::Circle => {
                let i = SPHERE_INERTIA * m * self.radius * self.radius;
                [i; 3]
            }
        }
    }

    /// The perimeter.
    pub fn perimeter(&self) -> f64 {
        match self.shape {
            Shape::Rectangle | Shape::Box => 2.0 * (self.width + self.height),
            Shape::Circle | Shape::Sphere => 2.0 * std::f64::consts::PI * self.radius,
        }
    }

    /// Whether the point `local` (body frame: centre at 0, unrotated) is inside the
    /// body grown by `margin` on every side (a 3D shape: its section z = 0).
    pub fn contains_local(&self, local: [f64; 2], margin: f64) -> bool {
        match self.shape {
            Shape::Rectangle | Shape::Box => {
                local[0].abs() < 0.5 * self.width + margin
                    && local[1].abs() < 0.5 * self.height + margin
            }
            Shape::Circle | Shape::Sphere => local[0].hypot(local[1]) < self.radius + margin,
        }
    }

    /// The outward unit normal at the boundary point `local` (body frame; 2D).
    pub fn normal_local(&self, local: [f64; 2]) -> [f64; 2] {
        match self.shape {
            Shape::Rectangle | Shape::Box => {
                let (a, b) = (0.5 * self.width, 0.5 * self.height);
                let on_x = (local[0].abs() - a).abs() <= CORNER_TOLERANCE * self.width;
                let on_y = (local[1].abs() - b).abs() <= CORNER_TOLERANCE * self.height;
                let (sx, sy) = (local[0].signum(), local[1].signum());
                if on_x && on_y {
                    let s = std::f64::consts::FRAC_1_SQRT_2;
                    [s * sx, s * sy]
                } else if on_x {
                    [sx, 0.0]
                } else {
                    [0.0, sy]
                }
            }
            Shape::Circle | Shape::Sphere => {
                let r = local[0].hypot(local[1]);
                [local[0] / r, local[1] / r]
            }
        }
    }
}

/// Body k's particles carry `part_type = -(BODY_TYPE + k)` (walls' virtual particles
/// carry -2, `particles::WATER`).
pub const BODY_TYPE: i32 = 10;

/// Rotate `r` by `angle` (radians) anticlockwise.
pub fn rotate(r: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * r[0] - s * r[1], s * r[0] + c * r[1]]
}

/// The z component of a x b.
pub fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// `part_type` of body k's particles.
pub fn body_type(k: usize) -> i32 {
    -(BODY_TYPE + k as i32)
}

/// The body a particle of type `part_type` belongs to, if any.
pub fn body_of(part_type: i32) -> Option<usize> {
    (part_type <= -BODY_TYPE).then(|| (-part_type - BODY_TYPE) as usize)
}

/// The rows of body k's particles (they are contiguous).
pub fn body_rows<const D: usize>(geom: &Particles<D>, k: usize) -> std::ops::Range<usize> {
    let t = body_type(k);
    let start = (geom.nrp..geom.tnp())
        .find(|&i| geom.part_type[i] == t)
        .unwrap_or(geom.tnp());
    let end = (start..geom.tnp())
        .find(|&i| geom.part_type[i] != t)
        .unwrap_or(geom.tnp());
    start..end
}

/// The force and torque on one body from the fluid (Eqs. (31), (32) right-hand sides,
/// without gravity). 2D uses `force[0..2]` and `torque[2]` (the z component) alone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyLoad {
    /// sum_k m_k f_k.
    pub force: [f64; 3],
    /// sum_k (x_k - X) x m_k f_k.
    pub torque: [f64; 3],
}
