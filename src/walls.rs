//! Straight walls as scene geometry, and the wall particles made from them.
//!
//! Neither original describes its walls other than by the particles on them (SPHM
//! `shear_cavity_virtual_part.m`, Liu & Liu `virt_part.f` place the cavity's virtual
//! particles and, in SPHM, give each a `geom.unit_normal` that no example fills). Here a
//! scene's walls are data: each [`Wall`] is a plane `x[axis] = position` with the fluid on
//! one side, a unit normal pointing into the fluid and a prescribed velocity (the cavity's
//! lid moves). From them come
//!
//! - the normals and the spacing that the normal boundary force of SPHM paper
//!   Secs. 6.3.1-6.3.2 (Eqs. (26)-(28)) reads of each boundary particle;
//! - one layer of virtual particles of type I on each wall (Sec. 6.1, Fig. 6: "right on
//!   the solid boundary"), at spacing Delta p = `walls.spacing` Delta x, for the force
//!   models (`walls.model = 1`: Lennard-Jones, Sec. 6.2, normal force, Sec. 6.3.1, radial
//!   force, Sec. 6.3.4);
//! - dummy (ghost) particles filling the wall to the kernel's support, on the continued
//!   fluid lattice (`walls.model = 2`; Sec. 6.1's type II particles as Adami, Hu & Adams
//!   2012, J. Comput. Phys. 231:7057, Sec. 2.3, fix them: they do not move and take their
//!   pressure and velocity from the fluid at every step, [`crate::ghost_part`]);
//! - the walls of the stability check (a real particle behind a wall has crossed it).
//!
//! Scenes ([`scene_walls`], [`initial_state`]): the shear cavity of Sec. 7.2 with any
//! n x n fluid lattice under the dummy model, the hydrostatic tank in 2D and 3D, the
//! floating box (the 2D tank with the fluid left out where its `[[body]]` sits,
//! [`crate::rigid_body`]), and the classical dam break of the `dam-collapse` example when
//! `geom.column_width > 0` ([`water_column`]): a column of water a wide and
//! `geom.column_height` high (2a: Martin & Moyce's 1952 n^2 = 2) at rest against the left
//! wall of a closed tank `geom.tank_width` x `geom.tank_height`, hydrostatic at the start,
//! on a lattice of `geom.column_cells` particles across the column (SPHM's own example 3,
//! a gas column with its virtual particles, is [`crate::examples::dam_collapse`]).
//!
//! Input: the parameters. Output: the walls, and the initial particles of a walled scene.

use crate::examples::shear_cavity::{E0, RHO0, SIDE, V_INF};
use crate::kernel::scale_k;
use crate::parameters::{coded_enum, value_text, Example, Geom, Parameters};
use crate::particles::{Particles, WATER};
use crate::rigid_body::{BodySpec, Shape};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

coded_enum! {
    /// `walls.model`: how a scene's walls act on the fluid.
    pub enum WallModel: "walls.model", i64 {
        /// One layer of virtual particles on each wall (Sec. 6.1, type I), in the SPH
        /// sums as the originals have them, with the force of
        /// `sph.boundary_force_approach` (Secs. 6.2-6.3).
        VirtualForce = 1 => "virtual particles and sph.boundary_force_approach",
        /// Dummy particles filling each wall to the kernel's support, pressure
        /// extrapolated from the fluid and velocity mirrored (Adami, Hu & Adams 2012).
        Dummy = 2 => "dummy (ghost) particles, Adami, Hu & Adams 2012",
    }
}

coded_enum! {
    /// `walls.slip`: the velocity the dummy particles take (Adami et al. 2012, Sec. 2.3).
    pub enum Slip: "walls.slip", i64 {
        /// v_w = 2 v_wall - v~_w: the fluid velocity reflected through the wall's.
        NoSlip = 1 => "no-slip",
        /// Only the normal component reflected: no shear at the wall.
        FreeSlip = 2 => "free-slip",
    }
}

/// `[walls]`: the wall model of a scene and its parameters.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct WallParams {
    /// `walls.model`.
    pub model: WallModel,
    /// `walls.slip` (dummy particles only).
    pub slip: Slip,
    /// `walls.layers`: layers of dummy particles; 0 takes the fewest that cover the
    /// kernel's support kappa h.
    pub layers: usize,
    /// `walls.spacing`: spacing of the wall particles in fluid spacings Delta x; 0 takes
    /// the model's own: 1/2 for virtual particles (Delta p / Delta x, Sec. 6.3.2
    /// footnote), 1 for dummy particles (the fluid's lattice continued). The shear
    /// cavity's virtual particles keep the originals' 1/2.
    pub spacing: f64,
    /// `walls.K`: K of the radial force, Eq. (29) (m^2/s^2); 0 takes K = g D of the
    /// scene (D the water depth, Sec. 6.3.4), or 0.01 c^2 without gravity (Monaghan &
    /// Kajtar 2009, Sec. 4).
    pub K: f64,
}

impl Default for WallParams {
    /// The originals' walls: virtual particles with a force.
    fn default() -> Self {
        WallParams {
            model: WallModel::VirtualForce,
            slip: Slip::NoSlip,
            layers: 0,
            spacing: 0.0,
            K: 0.0,
        }
    }
}

/// One straight wall: the plane `x[axis] = position`, the fluid on the side of `normal`.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall<const D: usize> {
    /// How errors name it, e.g. "the lid y = L".
    pub name: String,
    pub axis: usize,
    pub position: f64,
    /// True when the fluid lies at `x[axis] >= position` (the normal is +e_axis).
    pub fluid_above: bool,
    /// The prescribed velocity of the wall.
    pub velocity: [f64; D],
}

impl<const D: usize> Wall<D> {
    /// The unit normal pointing into the fluid.
    pub fn normal(&self) -> [f64; D] {
        let mut n = [0.0; D];
        n[self.axis] = if self.fluid_above { 1.0 } else { -1.0 };
        n
    }

    /// How far `x` lies behind the wall (> 0 inside the wall, < 0 on the fluid side).
    pub fn depth(&self, x: &[f64; D]) -> f64 {
        let s = x[self.axis] - self.position;
        if self.fluid_above {
            -s
        } else {
            s
        }
    }
}

/// The wall a wall particle at `x` belongs to: the one it lies deepest behind, except
/// that in a corner (behind two walls or more) a wall at rest owns it, so that a moving
/// lid ends where the resting walls begin (the corners of the cavity's lid stay still;
/// a lid that moved past the corner would drag the fluid into the side walls).
pub fn owner<const D: usize>(walls: &[Wall<D>], x: &[f64; D]) -> usize {
    let behind = walls.iter().filter(|w| w.depth(x) > 0.0).count();
    let resting = |w: &Wall<D>| w.velocity.iter().all(|&v| v == 0.0);
    let mut best: Option<usize> = None;
    for (k, w) in walls.iter().enumerate() {
        if behind > 1 && !resting(w) {
            continue;
        }
        if best.is_none_or(|b| w.depth(x) > walls[b].depth(x) + 1e-12 * SIDE.min(TANK_DEPTH)) {
            best = Some(k);
        }
    }
    best.unwrap_or(0)
}

/// Water depth H of the hydrostatic tank (m).
pub const TANK_DEPTH: f64 = 1.0;
/// Columns of fluid per depth: the tank is this many depths wide (2D; the 3D tank is
/// one depth wide and deep).
pub const TANK_ASPECT_2D: usize = 2;
/// The default fluid rows (`geom.tank_rows`) of the 2D tank (Delta x = H / rows) and of
/// the 3D tank.
pub const TANK_ROWS_2D: usize = 20;
pub const TANK_ROWS_3D: usize = 10;
/// Fewest fluid rows of a tank (`geom.tank_rows`): the kernel's support (2h = 2.4 dx)
/// and the dummy walls' layers need a few rows of fluid to mean anything.
pub const TANK_MIN_ROWS: usize = 4;
/// Height of the tank's lid above the bottom, in depths (the tank is closed, with air
/// between the water and the lid).
pub const TANK_LID: f64 = 1.5;
/// h / Delta x of the tank (PySPH's hydrostatic tank and Adami et al. 2012: 1.2).
pub const TANK_H_OVER_DX: f64 = 1.2;
/// h / Delta x of the water column (PySPH's `dam_break_2d.py`: 1.3).
pub const DAM_H_OVER_DX: f64 = 1.3;
/// Fewest particles across the water column (`geom.column_cells`).
pub const DAM_MIN_CELLS: usize = 4;

/// Whether `p` is the dam collapse's water column (`geom.column_width > 0`), not SPHM's
/// gas column.
pub fn water_column(p: &Parameters) -> bool {
    p.example == Example::DamCollapse && p.geom.column_width > 0.0
}

/// Fluid rows of the water column: column_height / dx.
pub fn dam_rows(p: &Parameters) -> usize {
    let dx = p.geom.column_width / p.geom.column_cells as f64;
    count_of((p.geom.column_height / dx).round())
}

/// `geom.nrp` of the water column: column_cells x rows.
pub fn dam_nrp(p: &Parameters) -> usize {
    count_product(p.geom.column_cells, dam_rows(p))
}

/// Depth of the water at rest (m): the tank's H, or the water column's height.
pub fn fluid_depth(p: &Parameters) -> f64 {
    if water_column(p) {
        p.geom.column_height
    } else {
        TANK_DEPTH
    }
}

/// Fluid particles per side of a cavity of `nrp` particles (n^2 = nrp).
pub fn cavity_side(nrp: usize) -> usize {
    (nrp as f64).sqrt().round() as usize
}

/// The default `geom.tank_rows` of a tank in `dim` dimensions.
pub fn default_tank_rows(dim: usize) -> usize {
    if dim == 3 {
        TANK_ROWS_3D
    } else {
        TANK_ROWS_2D
    }
}

/// The tank's fluid rows: `geom.tank_rows`, or the default where it is 0.
pub fn tank_rows(geom: &Geom, dim: usize) -> usize {
    match geom.tank_rows {
        0 => default_tank_rows(dim),
        n => n,
    }
}

/// Fluid lattice (cells per axis) and spacing of the tank of `geom.tank_rows` rows in
/// `dim` dimensions.
pub fn tank_lattice(geom: &Geom, dim: usize) -> (Vec<usize>, f64) {
    lattice_of_rows(tank_rows(geom, dim), dim)
}

/// The largest count a configuration holds (TOML's largest integer).
pub const COUNT_LIMIT: usize = i64::MAX as usize;

/// `a b`, held at [`COUNT_LIMIT`]: a resolution too large for any memory gives a count
/// that a configuration can still hold, and the memory check refuses it by its key.
pub fn count_product(a: usize, b: usize) -> usize {
    a.saturating_mul(b).min(COUNT_LIMIT)
}

/// A whole count `x >= 0`, held at [`COUNT_LIMIT`] (whose nearest double, 2^63, is
/// beyond it).
pub fn count_of(x: f64) -> usize {
    if x >= COUNT_LIMIT as f64 {
        COUNT_LIMIT
    } else {
        x as usize
    }
}

/// Fluid lattice and spacing of a tank of `rows` fluid rows in `dim` dimensions.
pub fn lattice_of_rows(rows: usize, dim: usize) -> (Vec<usize>, f64) {
    let dx = TANK_DEPTH / rows as f64;
    let mut cells = vec![rows; dim];
    if dim == 2 {
        cells[0] = count_product(TANK_ASPECT_2D, rows);
    }
    (cells, dx)
}

/// The number of real particles of a tank of `rows` fluid rows.
pub fn tank_nrp(rows: usize, dim: usize) -> usize {
    lattice_of_rows(rows, dim)
        .0
        .iter()
        .fold(1, |n, &c| count_product(n, c))
}

/// The walls of a scene (none for an open one).
pub fn scene_walls<const D: usize>(p: &Parameters) -> Vec<Wall<D>> {
    let wall = |name: String, axis: usize, position: f64, fluid_above: bool, v: [f64; D]| Wall {
        name,
        axis,
        position,
        fluid_above,
        velocity: v,
    };
    let zero = [0.0; D];
    match p.example {
        Example::ShearCavity if D == 2 => {
            let mut lid = [0.0; D];
            lid[0] = V_INF;
            vec![
                wall("the lid y = L".into(), 1, SIDE, false, lid),
                wall("the bottom wall y = 0".into(), 1, 0.0, true, zero),
                wall("the left wall x = 0".into(), 0, 0.0, true, zero),
                wall("the right wall x = L".into(), 0, SIDE, false, zero),
            ]
        }
        Example::DamCollapse if D == 2 && water_column(p) => {
            let (w, h) = (p.geom.tank_width, p.geom.tank_height);
            vec![
                wall("the floor y = 0".into(), 1, 0.0, true, zero),
                wall("the left wall x = 0".into(), 0, 0.0, true, zero),
                wall(format!("the right wall x = {w}"), 0, w, false, zero),
                wall(format!("the lid y = {h}"), 1, h, false, zero),
            ]
        }
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => {
            let (cells, dx) = tank_lattice(&p.geom, D);
            let axes = ["x", "y", "z"];
            let up = D - 1;
            let mut walls = vec![wall(
                format!("the bottom {} = 0", axes[up]),
                up,
                0.0,
                true,
                zero,
            )];
            for d in 0..up {
                let width = cells[d] as f64 * dx;
                walls.push(wall(
                    format!("the wall {} = 0", axes[d]),
                    d,
                    0.0,
                    true,
                    zero,
                ));
                walls.push(wall(
                    format!("the wall {} = {width}", axes[d]),
                    d,
                    width,
                    false,
                    zero,
                ));
            }
            walls.push(wall(
                format!("the lid {} = {}", axes[up], TANK_LID * TANK_DEPTH),
                up,
                TANK_LID * TANK_DEPTH,
                false,
                zero,
            ));
            walls
        }
        _ => Vec::new(),
    }
}

/// h / Delta x of a walled scene: `sph.hsml_factor`, or the scene's own.
pub fn h_over_dx(p: &Parameters) -> f64 {
    if p.sph.hsml_factor > 0.0 {
        return p.sph.hsml_factor;
    }
    match p.example {
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => TANK_H_OVER_DX,
        Example::DamCollapse => DAM_H_OVER_DX,
        _ => 1.0,
    }
}

/// The spacing of the wall particles in fluid spacings: `walls.spacing`, or the model's
/// own (see [`WallParams::spacing`]).
pub fn spacing(p: &Parameters) -> f64 {
    match (p.walls.spacing, p.walls.model) {
        (s, _) if s > 0.0 => s,
        (_, WallModel::VirtualForce) => 0.5,
        (_, WallModel::Dummy) => 1.0,
    }
}

/// Layers of dummy particles a run uses: `walls.layers`, or the fewest that reach the
/// kernel's support kappa h.
pub fn dummy_layers(p: &Parameters) -> usize {
    if p.walls.layers > 0 {
        p.walls.layers
    } else {
        let support = scale_k(p.sph.skf) * h_over_dx(p);
        (support / spacing(p) - 1e-9).ceil().max(1.0) as usize
    }
}

/// Whether a run needs the dummy-particle pass (and the scene builder of this module).
pub fn uses_dummy(p: &Parameters) -> bool {
    p.walls.model == WallModel::Dummy
}

/// Whether `example` is one of the tank scenes (the hydrostatic tanks and the floating
/// boxes, 2D and 3D).
pub fn tank_scene(example: Example) -> bool {
    matches!(
        example,
        Example::HydrostaticTank
            | Example::HydrostaticTank3d
            | Example::FloatingBox
            | Example::FloatingBox3d
    )
}

/// Whether this module builds the initial particles of `p`.
pub fn builds_scene(p: &Parameters) -> bool {
    tank_scene(p.example) || (p.example == Example::ShearCavity && uses_dummy(p)) || water_column(p)
}

/// The fluid lattice of a walled scene: cells per axis and spacing.
fn fluid_lattice(p: &Parameters, dim: usize) -> (Vec<usize>, f64) {
    match p.example {
        Example::ShearCavity => {
            let n = cavity_side(p.geom.nrp);
            (vec![n; dim], SIDE / n as f64)
        }
        Example::DamCollapse => {
            let n = p.geom.column_cells;
            (vec![n, dam_rows(p)], p.geom.column_width / n as f64)
        }
        _ => tank_lattice(&p.geom, dim),
    }
}

/// The number of fluid particles a scene built here starts with, as a float (no
/// overflow, whatever the resolution asked for).
pub fn fluid_count(p: &Parameters) -> f64 {
    fluid_lattice(p, p.example.dim())
        .0
        .iter()
        .map(|&c| c as f64)
        .product()
}

/// Initial hydrostatic state of the fluid at height `y` (the tank's, the water
/// column's): the density whose pressure (from the run's equation of state) is
/// rho0 g (H - y), H = [`fluid_depth`].
fn hydrostatic_density(p: &Parameters, y: f64) -> f64 {
    let g = if p.sph.ext_force && p.sph.gravity_force {
        -p.sph.g
    } else {
        0.0
    };
    let pressure = RHO0 * g * (fluid_depth(p) - y).max(0.0);
    crate::eos::density_of_pressure(pressure, &p.flp)
}

/// The initial particles of a walled scene (see the module doc): fluid on the lattice,
/// then the wall particles of `walls.model`.
pub fn initial_state<const D: usize>(p: &Parameters) -> Particles<D> {
    let (cells, dx) = fluid_lattice(p, D);
    let walls = scene_walls::<D>(p);
    let h = h_over_dx(p) * dx;
    let tank = p.example != Example::ShearCavity;
    // Fluid: cell centres, the first axis slowest (the cavity's order, k = j + i mp).
    let mut fluid: Vec<[f64; D]> = Vec::new();
    lattice_points(&cells, 0, &mut [0; D], &mut |idx| {
        fluid.push(std::array::from_fn(|d| (idx[d] as f64 + 0.5) * dx));
    });
    let mut wall: Vec<([f64; D], usize)> = Vec::new();
    match p.walls.model {
        WallModel::Dummy => {
            // The fluid lattice continued `layers` cells beyond every wall.
            let layers = dummy_layers(p) as i64;
            let ds = spacing(p) * dx;
            let lo: [f64; D] = std::array::from_fn(|d| lowest_wall(&walls, d));
            let hi: [f64; D] = std::array::from_fn(|d| highest_wall(&walls, d, &cells, dx));
            let n: [i64; D] = std::array::from_fn(|d| ((hi[d] - lo[d]) / ds).round() as i64);
            let ext: Vec<usize> = (0..D).map(|d| (n[d] + 2 * layers) as usize).collect();
            lattice_points(&ext, 0, &mut [0; D], &mut |idx| {
                let x: [f64; D] =
                    std::array::from_fn(|d| lo[d] + (idx[d] as f64 - layers as f64 + 0.5) * ds);
                if walls.iter().any(|w| w.depth(&x) > 0.0) {
                    wall.push((x, owner(&walls, &x)));
                }
            });
        }
        WallModel::VirtualForce => {
            // One layer on each wall's plane, spacing Delta p, spanning the wall.
            let dp = spacing(p) * dx;
            for (k, w) in walls.iter().enumerate() {
                let ranges: Vec<(f64, f64)> = (0..D)
                    .map(|d| (lowest_wall(&walls, d), highest_wall(&walls, d, &cells, dx)))
                    .collect();
                let counts: Vec<usize> = (0..D)
                    .map(|d| {
                        if d == w.axis {
                            1
                        } else {
                            ((ranges[d].1 - ranges[d].0) / dp).round() as usize + 1
                        }
                    })
                    .collect();
                lattice_points(&counts, 0, &mut [0; D], &mut |idx| {
                    let x: [f64; D] = std::array::from_fn(|d| {
                        if d == w.axis {
                            w.position
                        } else {
                            ranges[d].0 + idx[d] as f64 * dp
                        }
                    });
                    // A point on an edge belongs to the first wall that has it.
                    let first = walls.iter().position(|v| v.depth(&x).abs() < 1e-9 * dx);
                    if first == Some(k) {
                        wall.push((x, k));
                    }
                });
            }
        }
    }
    // Fluid particles where a body sits (within BODY_CLEARANCE spacings of it) are left out.
    let bodies = placed_bodies(p);
    fluid.retain(|x| {
        !bodies
            .iter()
            .any(|b| body_covers(b, x, BODY_CLEARANCE * dx))
    });
    let (nrp, nvp) = (fluid.len(), wall.len());
    let mut parts = Particles::<D>::zeros(nrp, nvp);
    let vol = dx.powi(D as i32);
    for (i, x) in fluid.iter().enumerate() {
        parts.x[i] = *x;
        parts.rho[i] = if tank {
            hydrostatic_density(p, x[D - 1])
        } else {
            RHO0
        };
        parts.mass[i] = RHO0 * vol;
        parts.e[i] = E0;
        parts.part_type[i] = WATER;
        parts.hsml[i] = h;
    }
    for (n, (x, k)) in wall.iter().enumerate() {
        let i = nrp + n;
        parts.x[i] = *x;
        parts.v[i] = walls[*k].velocity;
        parts.rho[i] = RHO0;
        // Dummy particles carry the mass of their own cell (they are fluid to the sums);
        // virtual ones the fluid's, as the originals' m = rho dx^2.
        parts.mass[i] = match p.walls.model {
            WallModel::Dummy => RHO0 * (spacing(p) * dx).powi(D as i32),
            WallModel::VirtualForce => RHO0 * vol,
        };
        parts.e[i] = E0;
        parts.part_type[i] = -WATER;
        parts.hsml[i] = h;
        parts.unit_normal[n] = walls[*k].normal();
    }
    parts.virt_part_spac = spacing(p) * dx;
    crate::rigid_body::add_bodies(&mut parts, &bodies, dx, body_layers(p), RHO0, E0, h);
    parts
}

/// The fluid's spacing and the dummy layers of the bodies of `p`'s scene (what
/// [`crate::dummy_body_3d::body_points`] fills a 3D body with).
pub fn body_fill(p: &Parameters) -> (f64, usize) {
    (fluid_lattice(p, p.example.dim()).1, body_layers(p))
}

/// Layers of a dummy-particle body (`body.model = 2`): the fewest on the fluid's spacing
/// that reach the kernel's support kappa h (Adami et al. 2012, as the tank's walls).
pub fn body_layers(p: &Parameters) -> usize {
    let support = scale_k(p.sph.skf) * h_over_dx(p);
    (support - 1e-9).ceil().max(1.0) as usize
}

/// Whether the point `x` lies in body `b` grown by `margin` (2D, or a 3D body in 3D:
/// [`crate::body_scene_3d::covers`]; false otherwise).
pub fn body_covers<const D: usize>(b: &BodySpec, x: &[f64; D], margin: f64) -> bool {
    if D == 3 && b.position.len() == 3 {
        return crate::body_scene_3d::covers(b, std::array::from_fn(|d| x[d]), margin);
    }
    if D != 2 || b.position.len() != 2 {
        return false;
    }
    let r = [x[0] - b.position[0], x[1] - b.position[1]];
    b.contains_local(crate::rigid_body::rotate(r, -b.angle.to_radians()), margin)
}

/// Depth below the free surface of the lowest point of an upright body floating by
/// Archimedes: its area (3D: volume) below the waterline M / rho0 (bisection for a
/// circle and a sphere).
pub fn archimedes_draft(b: &BodySpec) -> f64 {
    let submerged = b.total_mass() / RHO0;
    match b.shape {
        Shape::Rectangle => submerged / b.width,
        Shape::Box => submerged / (b.width * b.depth),
        Shape::Sphere => {
            let r = b.radius;
            // Volume of the ball's cap of height d: pi d^2 (3 r - d) / 3.
            let cap = |d: f64| std::f64::consts::PI * d * d * (3.0 * r - d) / 3.0;
            let (mut lo, mut hi) = (0.0, 2.0 * r);
            for _ in 0..ARCHIMEDES_BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if cap(mid) < submerged {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
        Shape::Circle => {
            let r = b.radius;
            // Area of the disc below a line d above its lowest point.
            let segment = |d: f64| {
                let c = (r - d).clamp(-r, r);
                r * r * (c / r).acos() - c * (r * r - c * c).max(0.0).sqrt()
            };
            let (mut lo, mut hi) = (0.0, 2.0 * r);
            for _ in 0..ARCHIMEDES_BISECTIONS {
                let mid = 0.5 * (lo + hi);
                if segment(mid) < submerged {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
    }
}

/// The density, mass, position and angle of body `b` in `dim` dimensions: the key, the
/// value and what is allowed where one is wrong (density or mass, one of the two, finite
/// and positive; a finite position of `dim` numbers; a finite angle).
pub fn body_value_problem(b: &BodySpec, dim: usize) -> Option<(&'static str, String, String)> {
    let (dens, mass) = (b.density, b.mass);
    let problem = |key, value: String, allowed: &str| Some((key, value, allowed.to_string()));
    if !(dens >= 0.0 && dens.is_finite()) || (dens == 0.0 && mass == 0.0) {
        return problem(
            "density",
            value_text(dens),
            "a finite density > 0 (kg/m^3), or 0 with body.mass > 0",
        );
    }
    if !(mass >= 0.0 && mass.is_finite()) {
        let unit = if dim == 3 {
            "kg"
        } else {
            "kg per metre of depth"
        };
        return problem(
            "mass",
            value_text(mass),
            &format!("a finite mass > 0 ({unit}), or 0 with body.density > 0"),
        );
    }
    if dens > 0.0 && mass > 0.0 {
        return problem(
            "mass",
            value_text(mass),
            "0 when body.density is given (one of the two)",
        );
    }
    if b.position.len() != dim || b.position.iter().any(|v| !v.is_finite()) {
        let axes = if dim == 3 { "[x, y, z]" } else { "[x, y]" };
        return problem(
            "position",
            format!("{:?}", b.position),
            &format!("{axes}, finite (m), or [] for the scene's own"),
        );
    }
    if !b.angle.is_finite() {
        return problem("angle", value_text(b.angle), "a finite angle (degrees)");
    }
    None
}

/// Halvings of the bisection of [`archimedes_draft`] (the draft to 2^-60 of 2 r).
const ARCHIMEDES_BISECTIONS: usize = 60;

/// The bodies of `p` with their positions: a body without one sits in the middle of
/// the tank at the draft of Archimedes for its mass ([`archimedes_draft`]), raised or
/// lowered by at most half a fluid spacing so that its bottom and top faces lie midway
/// between the fluid's lattice rows ([`between_lattice_lines`]). Horizontally it stays
/// in the middle: the 2D box's sides are between the lattice's columns there, and the
/// 3D cube (5 dx across a 10-cell tank) cannot be both; moved there by dx/2 in x and y
/// it let a fluid particle in (docs/bodies.md).
pub fn placed_bodies(p: &Parameters) -> Vec<BodySpec> {
    let dim = p.example.dim();
    let (cells, dx) = tank_lattice(&p.geom, dim);
    p.bodies
        .iter()
        .map(|b| {
            let mut b = b.clone();
            if b.position.is_empty() {
                let half = match b.shape {
                    Shape::Rectangle | Shape::Box => 0.5 * b.height,
                    Shape::Circle | Shape::Sphere => b.radius,
                };
                let mut centre: Vec<f64> = cells.iter().map(|&n| 0.5 * n as f64 * dx).collect();
                let archimedes = TANK_DEPTH - archimedes_draft(&b) + half;
                centre[dim - 1] = between_lattice_lines(archimedes, half, dx);
                b.position = centre;
            }
            b
        })
        .collect()
}

/// Relative tolerance of [`between_lattice_lines`]' tie, in spacings (round-off of
/// `target / dx`).
const LATTICE_TIE: f64 = 1e-9;

/// The centre nearest `target` of a body `half` wide either side along one axis whose
/// faces lie on multiples of the fluid spacing `dx`, midway between the fluid's lattice
/// lines ((j + 1/2) dx): the lattice then meets those faces half a spacing off, as it
/// meets a wall ([`BODY_CLEARANCE`] leaves out the particles inside), and a
/// dummy body's particles, dx/2 and more inside its faces, continue the fluid's lattice
/// as a dummy wall's do. A tie goes to the lower multiple (a floating body starts deeper
/// than Archimedes' draft, not above it: docs/bodies.md measures both).
pub fn between_lattice_lines(target: f64, half: f64, dx: f64) -> f64 {
    half + dx * ((target - half) / dx - 0.5 - LATTICE_TIE).ceil()
}

/// A floating body's scene leaves out the fluid within this many fluid spacings of the
/// body: the lattice then meets the body as it meets a wall, half a spacing off.
pub const BODY_CLEARANCE: f64 = 0.5;

/// Lower bound of a body's boundary spacing, in fluid spacings.
pub const BODY_SPACING_MIN: f64 = 0.25;
/// Upper bound of a body's boundary spacing, in fluid spacings.
pub const BODY_SPACING_MAX: f64 = 1.0;

/// What is wrong with a body's `spacing` on a fluid of spacing `dx` (2D and 3D), as
/// (key, value, what is allowed): a dummy body's is 0 only (its particles continue the
/// fluid's lattice), a normal-force body's 0 or `BODY_SPACING_MIN` to `BODY_SPACING_MAX`
/// fluid spacings.
pub fn body_spacing_problem(b: &BodySpec, dx: f64) -> Option<(&'static str, String, String)> {
    let (lo, hi) = (BODY_SPACING_MIN * dx, BODY_SPACING_MAX * dx);
    if b.model == crate::rigid_body::BodyModel::Dummy && b.spacing != 0.0 {
        return Some((
            "spacing",
            value_text(b.spacing),
            format!(
                "0 with body.model = 2: the dummy particles continue the fluid's lattice \
                 spacing ({dx} m); body.spacing sets the boundary particles of body.model = 1"
            ),
        ));
    }
    if b.spacing != 0.0 && !(b.spacing >= lo && b.spacing <= hi) {
        return Some((
            "spacing",
            value_text(b.spacing),
            format!(
                "0 (the fluid's spacing {dx} m) or {lo} to {hi} m ({BODY_SPACING_MIN} to \
                 {BODY_SPACING_MAX} fluid spacings): chi(x) of Eq. (26) spreads each \
                 particle's force over dp along the boundary, so a coarser boundary than \
                 the fluid lets a fluid particle meet it between two forces' peaks, and \
                 Monaghan, Kos & Issa's dp = dx/2 (Sec. 6.3.2) is well inside"
            ),
        ));
    }
    None
}

/// Why the bodies of a configuration cannot run, naming the body (1-based), the key,
/// the value and what is allowed.
pub fn check_bodies(p: &Parameters) -> Result<(), String> {
    if p.bodies.is_empty() {
        return Ok(());
    }
    if !tank_scene(p.example) {
        return Err(format!(
            "[[body]] is not allowed in {} ({}D): floating bodies are built for the tanks \
             of walls.rs (floating-box, hydrostatic-tank, in 2D and 3D)",
            p.example,
            p.example.dim()
        ));
    }
    if p.example.dim() == 3 {
        return crate::body_scene_3d::check_bodies_3d(p);
    }
    let (_, dx) = fluid_lattice(p, 2);
    let walls = scene_walls::<2>(p);
    let placed = placed_bodies(p);
    for (k, b) in placed.iter().enumerate() {
        let n = k + 1;
        let bad = |key: &str, value: String, allowed: &str| {
            Err(format!(
                "body {n}: body.{key} = {value} is not allowed: {allowed}"
            ))
        };
        let finite_pos = |v: f64| v > 0.0 && v.is_finite();
        if b.is_3d() {
            return bad(
                "shape",
                b.shape.code(),
                "rectangle or circle in 2D (box and sphere are the 3D shapes)",
            );
        }
        if b.depth != 0.0 {
            return bad("depth", value_text(b.depth), "0 in 2D (a box's depth, 3D)");
        }
        if !b.axis.is_empty() {
            return bad(
                "axis",
                format!("{:?}", b.axis),
                "[] in 2D (the angle turns about z; axis is the 3D rotation's)",
            );
        }
        match b.shape {
            Shape::Box | Shape::Sphere => {}
            Shape::Rectangle => {
                for (key, v) in [("width", b.width), ("height", b.height)] {
                    if !finite_pos(v) {
                        return bad(
                            key,
                            value_text(v),
                            "a finite length > 0 (m) for a rectangle",
                        );
                    }
                }
                if b.radius != 0.0 {
                    return bad(
                        "radius",
                        value_text(b.radius),
                        "0 for a rectangle (width, height)",
                    );
                }
            }
            Shape::Circle => {
                if !finite_pos(b.radius) {
                    return bad(
                        "radius",
                        value_text(b.radius),
                        "a finite length > 0 (m) for a circle",
                    );
                }
                for (key, v) in [("width", b.width), ("height", b.height)] {
                    if v != 0.0 {
                        return bad(key, value_text(v), "0 for a circle (radius)");
                    }
                }
            }
        }
        let (cells, _) = tank_lattice(&p.geom, 2);
        let tank_width = cells[0] as f64 * dx;
        for (key, v) in [
            ("width", b.width),
            ("height", b.height),
            ("radius", b.radius),
        ] {
            if v > tank_width {
                return bad(
                    key,
                    value_text(v),
                    &format!("at most the tank's width, {tank_width} m"),
                );
            }
        }
        if let Some((key, value, allowed)) = body_value_problem(b, 2) {
            return bad(key, value, &allowed);
        }
        if let Some((key, value, allowed)) = body_spacing_problem(b, dx) {
            return bad(key, value, &allowed);
        }
        let dummy = b.model == crate::rigid_body::BodyModel::Dummy;
        if dummy && b.shape == Shape::Rectangle {
            for (key, v) in [("width", b.width), ("height", b.height)] {
                if (v / dx).round() < 2.0 {
                    return bad(
                        key,
                        value_text(v),
                        &format!(
                            "at least 1.5 fluid spacings ({} m) with body.model = 2: the dummy \
                             particles fill the body two cells across at least",
                            1.5 * dx
                        ),
                    );
                }
            }
        }
        let pts = crate::rigid_body::boundary_points(b, b.boundary_spacing(dx));
        let angle = b.angle.to_radians();
        let world = |r0: [f64; 2]| {
            let r = crate::rigid_body::rotate(r0, angle);
            [b.position[0] + r[0], b.position[1] + r[1]]
        };
        for r0 in &pts {
            let x = world(*r0);
            if let Some(w) = walls.iter().find(|w| w.depth(&x) > -dx) {
                return bad(
                    "position",
                    format!("{:?}", b.position),
                    &format!(
                        "the body ({} at angle {} degrees) overlaps {}: its boundary must stay \
                         at least one fluid spacing ({dx} m) inside every wall (contact of a \
                         body with a wall is not modelled)",
                        b.shape, b.angle, w.name
                    ),
                );
            }
            for (j, other) in placed.iter().enumerate().filter(|(j, _)| *j != k) {
                if body_covers(other, &x, dx) {
                    return bad(
                        "position",
                        format!("{:?}", b.position),
                        &format!(
                            "the body overlaps body {} (or comes within one fluid spacing, \
                             {dx} m, of it)",
                            j + 1
                        ),
                    );
                }
            }
        }
    }
    Ok(())
}

/// The lowest wall position along `d` (0 for every scene here).
fn lowest_wall<const D: usize>(walls: &[Wall<D>], d: usize) -> f64 {
    walls
        .iter()
        .filter(|w| w.axis == d && w.fluid_above)
        .map(|w| w.position)
        .fold(0.0, f64::min)
}

/// The highest wall position along `d` (the fluid's extent where there is none).
fn highest_wall<const D: usize>(walls: &[Wall<D>], d: usize, cells: &[usize], dx: f64) -> f64 {
    walls
        .iter()
        .filter(|w| w.axis == d && !w.fluid_above)
        .map(|w| w.position)
        .fold(cells[d] as f64 * dx, f64::max)
}

/// Call `f` on every index of the lattice `counts` (the first axis slowest).
fn lattice_points<const D: usize>(
    counts: &[usize],
    d: usize,
    idx: &mut [usize; D],
    f: &mut impl FnMut(&[usize; D]),
) {
    if d == D {
        f(idx);
        return;
    }
    for k in 0..counts[d] {
        idx[d] = k;
        lattice_points(counts, d + 1, idx, f);
    }
}

/// Why a configuration's walls cannot run, naming the key, the value and what is allowed.
pub fn check(p: &Parameters) -> Result<(), String> {
    let w = &p.walls;
    let bad = |key: &str, value: String, allowed: String| {
        Err(format!("{key} = {value} is not allowed: {allowed}"))
    };
    let f = p.sph.hsml_factor;
    if !(f >= 0.0 && f.is_finite()) || (f > 0.0 && !builds_scene(p)) {
        return bad(
            "sph.hsml_factor",
            value_text(f),
            "0 (the example's own h), or h / dx > 0 for a scene built by walls.rs (the \
             hydrostatic tanks, the cavity with walls.model = 2)"
                .into(),
        );
    }
    if !(w.spacing >= 0.0 && w.spacing.is_finite()) {
        return bad(
            "walls.spacing",
            value_text(w.spacing),
            "a finite number >= 0 (the wall particles' spacing in fluid spacings; 0: the \
             model's own, 1/2 for virtual and 1 for dummy particles)"
                .into(),
        );
    }
    if !(w.K >= 0.0 && w.K.is_finite()) {
        return bad(
            "walls.K",
            value_text(w.K),
            "a finite number >= 0 (m^2/s^2; 0 takes g D of the scene)".into(),
        );
    }
    check_water_column(p)?;
    check_tank_rows(p)?;
    let walled = builds_scene(p) || p.example == Example::ShearCavity;
    if w.model == WallModel::Dummy {
        if !walled {
            return bad(
                "walls.model",
                w.model.code().to_string(),
                format!(
                    "1 for {} (it has no walls); 2 only for shear-cavity and the \
                     hydrostatic tanks",
                    p.example
                ),
            );
        }
        let support = scale_k(p.sph.skf) * h_over_dx(p);
        let depth = dummy_layers(p) as f64 * spacing(p);
        if depth < support - 1e-9 {
            return bad(
                "walls.layers",
                w.layers.to_string(),
                format!(
                    "layers x walls.spacing must reach the kernel's support kappa h = {support} \
                     fluid spacings (sph.skf = {}); at least {} layers, or 0 for that many",
                    p.sph.skf.code(),
                    (support / spacing(p) - 1e-9).ceil()
                ),
            );
        }
        if p.example == Example::ShearCavity {
            let n = cavity_side(p.geom.nrp);
            if n * n != p.geom.nrp || n < 4 {
                return bad(
                    "geom.nrp",
                    p.geom.nrp.to_string(),
                    "n^2 with n >= 4 for the cavity with dummy walls (walls.model = 2)".into(),
                );
            }
        }
    }
    Ok(())
}

/// Why the dam collapse's water-column keys cannot run (see [`check`]).
/// `geom.tank_rows`: 0 or at least [`TANK_MIN_ROWS`] in a tank scene, 0 elsewhere.
fn check_tank_rows(p: &Parameters) -> Result<(), String> {
    let rows = p.geom.tank_rows;
    let tank = tank_scene(p.example);
    if rows != 0 && !tank {
        return Err(format!(
            "geom.tank_rows = {rows} is not allowed: 0: only the hydrostatic tanks and the \
             floating boxes have a tank of fluid rows, not {}",
            p.example
        ));
    }
    if tank && rows != 0 && rows < TANK_MIN_ROWS {
        return Err(format!(
            "geom.tank_rows = {rows} is not allowed: at least {TANK_MIN_ROWS} fluid rows \
             (dx = H / tank_rows), or 0 for the scene's {}",
            default_tank_rows(p.example.dim())
        ));
    }
    Ok(())
}

fn check_water_column(p: &Parameters) -> Result<(), String> {
    let g = &p.geom;
    let bad = |key: &str, value: String, allowed: String| {
        Err(format!("{key} = {value} is not allowed: {allowed}"))
    };
    let keys = [
        ("geom.column_width", g.column_width),
        ("geom.column_height", g.column_height),
        ("geom.tank_width", g.tank_width),
        ("geom.tank_height", g.tank_height),
    ];
    if p.example != Example::DamCollapse {
        for (key, v) in keys {
            if v != 0.0 {
                return bad(
                    key,
                    value_text(v),
                    format!("0: only dam-collapse has a water column, not {}", p.example),
                );
            }
        }
        if g.column_cells != 0 {
            return bad(
                "geom.column_cells",
                g.column_cells.to_string(),
                format!("0: only dam-collapse has a water column, not {}", p.example),
            );
        }
        return Ok(());
    }
    if g.column_width == 0.0 {
        // SPHM's gas column: the water column's keys are unused and must say so.
        for (key, v) in keys.into_iter().skip(1) {
            if v != 0.0 {
                return bad(key, value_text(v), "0 while geom.column_width = 0 (SPHM's gas column of dam_collapse.m); a water column needs geom.column_width > 0".into());
            }
        }
        if g.column_cells != 0 {
            return bad(
                "geom.column_cells",
                g.column_cells.to_string(),
                "0 while geom.column_width = 0 (SPHM's gas column)".into(),
            );
        }
        return Ok(());
    }
    for (key, v) in keys {
        if !(v > 0.0 && v.is_finite()) {
            return bad(
                key,
                value_text(v),
                "a finite length > 0 (m) for the water column".into(),
            );
        }
    }
    if g.column_cells < DAM_MIN_CELLS {
        return bad(
            "geom.column_cells",
            g.column_cells.to_string(),
            format!("at least {DAM_MIN_CELLS} particles across the column"),
        );
    }
    if p.geom.dim != 2 {
        return bad(
            "geom.dim",
            p.geom.dim.to_string(),
            "2 for the water column".into(),
        );
    }
    let dx = g.column_width / g.column_cells as f64;
    // The lattice continued must meet the tank's walls: every length a whole number of dx.
    let whole = |v: f64| ((v / dx) - (v / dx).round()).abs() < 1e-9 * (v / dx).max(1.0);
    for (key, v) in keys.into_iter().skip(1) {
        if !whole(v) {
            return bad(key, value_text(v), format!("a whole number of particle spacings dx = geom.column_width / geom.column_cells = {dx}"));
        }
    }
    if g.tank_width < g.column_width {
        return bad(
            "geom.tank_width",
            value_text(g.tank_width),
            format!("at least geom.column_width = {}", g.column_width),
        );
    }
    if g.tank_height < g.column_height {
        return bad(
            "geom.tank_height",
            value_text(g.tank_height),
            format!("at least geom.column_height = {}", g.column_height),
        );
    }
    if g.nrp != dam_nrp(p) {
        return bad(
            "geom.nrp",
            g.nrp.to_string(),
            format!(
                "{} = geom.column_cells x geom.column_height/dx = {} x {} for this column",
                dam_nrp(p),
                g.column_cells,
                dam_rows(p)
            ),
        );
    }
    if uses_dummy(p) && p.walls.spacing > 0.0 && p.walls.spacing != 1.0 {
        return bad(
            "walls.spacing",
            value_text(p.walls.spacing),
            "0 or 1: the dummy particles continue the column's lattice to the tank's walls".into(),
        );
    }
    Ok(())
}

/// The methods of this module and of the literal port's extensions that the fast engine
/// does not compute: runs that use one are stepped by the literal port. The reason (for
/// the run log) or None. (The walled scenes, their dummy and virtual wall particles,
/// gravity, the Tait equation, Morris' viscosity, shifting and the kernel-gradient
/// correction the fast engine has.)
pub fn literal_only(p: &Parameters) -> Option<&'static str> {
    use crate::parameters::{BoundaryForceApproach, BoundaryForceForm};
    if !p.bodies.is_empty() {
        return Some("floating rigid bodies ([[body]])");
    }
    let force = p.sph.ext_force && p.sph.virtual_part;
    let approach = p.sph.boundary_force_approach;
    if force
        && (approach == BoundaryForceApproach::Radial
            || (approach != BoundaryForceApproach::LennardJones
                && p.quirks.boundary_force_form == BoundaryForceForm::Paper))
    {
        return Some("the paper's boundary forces (Eqs. (26)-(30))");
    }
    if p.sph.density_diffusion > 0.0 {
        return Some("the density diffusion (sph.density_diffusion)");
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_body_s_faces_go_midway_between_the_lattice_lines() {
        let dx = 0.05;
        // Faces already on multiples of dx: unmoved, whatever the round-off of 0.75 / 0.05.
        assert!((between_lattice_lines(1.0, 0.25, dx) - 1.0).abs() < 1e-12);
        // The 0.85 box's 0.825 (bottom 0.575, on a lattice line): a tie, to 0.8.
        assert!((between_lattice_lines(0.825, 0.25, dx) - 0.8).abs() < 1e-12);
        // Nearer one multiple than the other: the nearer.
        assert!((between_lattice_lines(0.835, 0.25, dx) - 0.85).abs() < 1e-12);
        assert!((between_lattice_lines(0.815, 0.25, dx) - 0.8).abs() < 1e-12);
        // The 3D cube (dx = 0.1, 5 dx across) in the middle of a 10-cell tank: a tie.
        assert!((between_lattice_lines(0.5, 0.25, 0.1) - 0.45).abs() < 1e-12);
    }

    #[test]
    fn normals_point_into_the_fluid_and_depth_is_positive_behind() {
        let w = Wall::<2> {
            name: "lid".into(),
            axis: 1,
            position: 1.0,
            fluid_above: false,
            velocity: [0.0; 2],
        };
        assert_eq!(w.normal(), [0.0, -1.0]);
        assert!(w.depth(&[0.3, 1.2]) > 0.0);
        assert!(w.depth(&[0.3, 0.8]) < 0.0);
    }

    #[test]
    fn the_lattice_visits_every_index_first_axis_slowest() {
        let mut seen = Vec::new();
        lattice_points::<2>(&[2, 3], 0, &mut [0; 2], &mut |i| seen.push(*i));
        assert_eq!(seen.len(), 6);
        assert_eq!(seen[1], [0, 1]);
        assert_eq!(seen[3], [1, 0]);
    }
}
