//! Ports no original routine: straight walls as scene geometry, and the wall particles made
//! from them.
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
//!   pressure and velocity from the fluid at every step, [`crate::beyond::ghost_part`]);
//! - the walls of the stability check (a real particle behind a wall has crossed it).
//!
//! Scenes ([`scene_walls`], [`initial_state`]): the shear cavity of Sec. 7.2 with any
//! n x n fluid lattice under the dummy model, the hydrostatic tank in 2D and 3D, the
//! floating box (the 2D tank with the fluid left out where its `[[body]]` sits,
//! [`crate::paper::rigid_body`]), and the classical dam break of the `dam-collapse` example when
//! `geom.column_width > 0` ([`water_column`]): a column of water a wide and
//! `geom.column_height` high (2a: Martin & Moyce's 1952 n^2 = 2) at rest against the left
//! wall of a closed tank `geom.tank_width` x `geom.tank_height`, hydrostatic at the start,
//! on a lattice of `geom.column_cells` particles across the column (SPHM's own example 3,
//! a gas column with its virtual particles, is [`crate::examples::dam_collapse`]).
//!
//! Input: the parameters. Output: the walls, and the initial particles of a walled scene.

use crate::examples::shear_cavity::{E0, RHO0, SIDE, V_INF};
use crate::kernel::scale_k;
use crate::paper::rigid_body::{BodySpec, Shape};
use crate::parameters::Example;
use crate::particles::{Particles, WATER};
pub use crate::scene::wall::{owner, Wall, TANK_DEPTH};
use crate::scheme::keys::{SceneGeom, Setup, WallModel};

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
pub fn water_column(p: &Setup) -> bool {
    p.example == Example::DamCollapse && p.ext.geom.column_width > 0.0
}

/// Fluid rows of the water column: column_height / dx.
pub fn dam_rows(p: &Setup) -> usize {
    let dx = p.ext.geom.column_width / p.ext.geom.column_cells as f64;
    count_of((p.ext.geom.column_height / dx).round())
}

/// `geom.nrp` of the water column: column_cells x rows.
pub fn dam_nrp(p: &Setup) -> usize {
    count_product(p.ext.geom.column_cells, dam_rows(p))
}

/// Depth of the water at rest (m): the tank's H, or the water column's height.
pub fn fluid_depth(p: &Setup) -> f64 {
    if water_column(p) {
        p.ext.geom.column_height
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
pub fn tank_rows(geom: &SceneGeom, dim: usize) -> usize {
    match geom.tank_rows {
        0 => default_tank_rows(dim),
        n => n,
    }
}

/// Fluid lattice (cells per axis) and spacing of the tank of `geom.tank_rows` rows in
/// `dim` dimensions.
pub fn tank_lattice(geom: &SceneGeom, dim: usize) -> (Vec<usize>, f64) {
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
pub fn scene_walls<const D: usize>(p: &Setup) -> Vec<Wall<D>> {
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
            let (w, h) = (p.ext.geom.tank_width, p.ext.geom.tank_height);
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
            let (cells, dx) = tank_lattice(&p.ext.geom, D);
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
pub fn h_over_dx(p: &Setup) -> f64 {
    if p.ext.sph.hsml_factor > 0.0 {
        return p.ext.sph.hsml_factor;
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
pub fn spacing(p: &Setup) -> f64 {
    match (p.ext.walls.spacing, p.ext.walls.model) {
        (s, _) if s > 0.0 => s,
        (_, WallModel::VirtualForce) => 0.5,
        (_, WallModel::Dummy) => 1.0,
    }
}

/// Layers of dummy particles a run uses: `walls.layers`, or the fewest that reach the
/// kernel's support kappa h.
pub fn dummy_layers(p: &Setup) -> usize {
    if p.ext.walls.layers > 0 {
        p.ext.walls.layers
    } else {
        let support = scale_k(p.sph.skf) * h_over_dx(p);
        (support / spacing(p) - 1e-9).ceil().max(1.0) as usize
    }
}

/// Whether a run needs the dummy-particle pass (and the scene builder of this module).
pub fn uses_dummy(p: &Setup) -> bool {
    p.ext.walls.model == WallModel::Dummy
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
pub fn builds_scene(p: &Setup) -> bool {
    tank_scene(p.example) || (p.example == Example::ShearCavity && uses_dummy(p)) || water_column(p)
}

/// The fluid lattice of a walled scene: cells per axis and spacing.
pub fn fluid_lattice(p: &Setup, dim: usize) -> (Vec<usize>, f64) {
    match p.example {
        Example::ShearCavity => {
            let n = cavity_side(p.geom.nrp);
            (vec![n; dim], SIDE / n as f64)
        }
        Example::DamCollapse => {
            let n = p.ext.geom.column_cells;
            (vec![n, dam_rows(p)], p.ext.geom.column_width / n as f64)
        }
        _ => tank_lattice(&p.ext.geom, dim),
    }
}

/// The number of fluid particles a scene built here starts with, as a float (no
/// overflow, whatever the resolution asked for).
pub fn fluid_count(p: &Setup) -> f64 {
    fluid_lattice(p, p.example.dim())
        .0
        .iter()
        .map(|&c| c as f64)
        .product()
}

/// Initial hydrostatic state of the fluid at height `y` (the tank's, the water
/// column's): the density whose pressure (from the run's equation of state) is
/// rho0 g (H - y), H = [`fluid_depth`].
fn hydrostatic_density(p: &Setup, y: f64) -> f64 {
    let g = if p.sph.ext_force && p.sph.gravity_force {
        -p.sph.g
    } else {
        0.0
    };
    let pressure = RHO0 * g * (fluid_depth(p) - y).max(0.0);
    p.water_eos().density_of_pressure(pressure)
}

/// The initial particles of a walled scene (see the module doc): fluid on the lattice,
/// then the wall particles of `walls.model`.
pub fn initial_state<const D: usize>(p: &Setup) -> Particles<D> {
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
    match p.ext.walls.model {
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
        parts.mass[i] = match p.ext.walls.model {
            WallModel::Dummy => RHO0 * (spacing(p) * dx).powi(D as i32),
            WallModel::VirtualForce => RHO0 * vol,
        };
        parts.e[i] = E0;
        parts.part_type[i] = -WATER;
        parts.hsml[i] = h;
        parts.unit_normal[n] = walls[*k].normal();
    }
    parts.virt_part_spac = spacing(p) * dx;
    crate::scene::bodies::add_bodies(&mut parts, &bodies, dx, body_layers(p), RHO0, E0, h);
    parts
}

/// The fluid's spacing and the dummy layers of the bodies of `p`'s scene (what
/// [`crate::beyond::dummy_body_3d::body_points`] fills a 3D body with).
pub fn body_fill(p: &Setup) -> (f64, usize) {
    (fluid_lattice(p, p.example.dim()).1, body_layers(p))
}

/// Layers of a dummy-particle body (`body.model = 2`): the fewest on the fluid's spacing
/// that reach the kernel's support kappa h (Adami et al. 2012, as the tank's walls).
pub fn body_layers(p: &Setup) -> usize {
    let support = scale_k(p.sph.skf) * h_over_dx(p);
    (support - 1e-9).ceil().max(1.0) as usize
}

/// Whether the point `x` lies in body `b` grown by `margin` (2D, or a 3D body in 3D:
/// [`crate::scene::bodies_3d::covers`]; false otherwise).
pub fn body_covers<const D: usize>(b: &BodySpec, x: &[f64; D], margin: f64) -> bool {
    if D == 3 && b.position.len() == 3 {
        return crate::scene::bodies_3d::covers(b, std::array::from_fn(|d| x[d]), margin);
    }
    if D != 2 || b.position.len() != 2 {
        return false;
    }
    let r = [x[0] - b.position[0], x[1] - b.position[1]];
    b.contains_local(
        crate::paper::rigid_body::rotate(r, -b.angle.to_radians()),
        margin,
    )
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

/// Halvings of the bisection of [`archimedes_draft`] (the draft to 2^-60 of 2 r).
const ARCHIMEDES_BISECTIONS: usize = 60;

/// The bodies of `p` with their positions: a body without one sits in the middle of
/// the tank at the draft of Archimedes for its mass ([`archimedes_draft`]), raised or
/// lowered by at most half a fluid spacing so that its bottom and top faces lie midway
/// between the fluid's lattice rows ([`between_lattice_lines`]). Horizontally it stays
/// in the middle: the 2D box's sides are between the lattice's columns there, and the
/// 3D cube (5 dx across a 10-cell tank) cannot be both; moved there by dx/2 in x and y
/// it let a fluid particle in (docs/bodies.md).
pub fn placed_bodies(p: &Setup) -> Vec<BodySpec> {
    let dim = p.example.dim();
    let (cells, dx) = tank_lattice(&p.ext.geom, dim);
    p.ext
        .bodies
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
