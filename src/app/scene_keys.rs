//! Ports no original routine: the checks of a configuration's wall, scene and body keys
//! (`[walls]`, `geom.column_*`, `geom.tank_rows`, `sph.hsml_factor`, `[[body]]`, 2D and
//! 3D) against the scenes the code builds ([`crate::scene::walls`], [`crate::paper::rigid_body`]):
//! each refusal names the key (for a body, the body, 1-based), the value and what is
//! allowed.

use crate::kernel::scale_k;
use crate::paper::rigid_body::{boundary_points, rotate, BodyModel, BodySpec, Shape};
use crate::paper::rigid_body_3d::{initial_rotation, mat_vec};
use crate::parameters::{value_text, Example};
use crate::scene::bodies_3d::{centre, covers, MIN_CELLS_ACROSS};
use crate::scene::walls::{
    body_covers, builds_scene, cavity_side, dam_nrp, dam_rows, default_tank_rows, dummy_layers,
    fluid_lattice, h_over_dx, placed_bodies, scene_walls, spacing, tank_lattice, tank_scene,
    uses_dummy, DAM_MIN_CELLS, TANK_MIN_ROWS,
};
use crate::scheme::keys::{Setup, WallModel};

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

/// What is wrong with a body `given` without a position (`body.position = []`: the
/// scene's own, at the draft of Archimedes) that is denser than the water: it has no
/// draft, it sinks. The key (`density`, or `mass` where the mass is given), its value and
/// what is allowed.
pub fn sinking_problem(given: &BodySpec, dim: usize) -> Option<(&'static str, String, String)> {
    let rho0 = crate::beyond::tait::TAIT_RHO0;
    let density = given.total_mass() / given.area();
    if !given.position.is_empty() || density <= rho0 {
        return None;
    }
    let (key, value) = if given.mass > 0.0 {
        ("mass", value_text(given.mass))
    } else {
        ("density", value_text(given.density))
    };
    let axes = if dim == 3 { "[x, y, z]" } else { "[x, y]" };
    Some((
        key,
        value,
        format!(
            "at most the water's density, {rho0} kg/m^3, with body.position = [] (the scene's \
             own: afloat at the draft of Archimedes): the body's density {} kg/m^3 is larger, \
             it sinks and has no draft; give a density (or mass) below the water's, or a \
             position {axes} to release it from",
            value_text(density)
        ),
    ))
}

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
    if b.model == BodyModel::Dummy && b.spacing != 0.0 {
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

/// The refusal of body `n`'s (1-based) key `key` of value `value`.
fn refuse(n: usize, key: &str, value: String, allowed: &str) -> Result<(), String> {
    Err(format!(
        "body {n}: body.{key} = {value} is not allowed: {allowed}"
    ))
}

/// Whether a length is finite and positive.
fn finite_positive(v: f64) -> bool {
    v > 0.0 && v.is_finite()
}

/// Why the bodies of a configuration cannot run, naming the body (1-based), the key,
/// the value and what is allowed.
pub fn check_bodies(p: &Setup) -> Result<(), String> {
    let floating = matches!(p.example, Example::FloatingBox | Example::FloatingBox3d);
    if p.ext.bodies.is_empty() && floating {
        return Err(format!(
            "body = [] is not allowed in {}: at least one [[body]] (a file without [[body]] \
             tables keeps the scene's own body; the tank without a body is {})",
            p.example,
            if p.example.dim() == 3 {
                "hydrostatic-tank-3d"
            } else {
                "hydrostatic-tank"
            }
        ));
    }
    if p.ext.bodies.is_empty() {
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
        return check_bodies_3d(p);
    }
    let (_, dx) = fluid_lattice(p, 2);
    let walls = scene_walls::<2>(p);
    let placed = placed_bodies(p);
    for (k, b) in placed.iter().enumerate() {
        let bad = |key: &str, value: String, allowed: &str| refuse(k + 1, key, value, allowed);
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
                    if !finite_positive(v) {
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
                if !finite_positive(b.radius) {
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
        let (cells, _) = tank_lattice(&p.ext.geom, 2);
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
        if let Some((key, value, allowed)) =
            body_value_problem(b, 2).or_else(|| sinking_problem(&p.ext.bodies[k], 2))
        {
            return bad(key, value, &allowed);
        }
        if let Some((key, value, allowed)) = body_spacing_problem(b, dx) {
            return bad(key, value, &allowed);
        }
        let dummy = b.model == BodyModel::Dummy;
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
        let pts = boundary_points(b, b.boundary_spacing(dx));
        let angle = b.angle.to_radians();
        let world = |r0: [f64; 2]| {
            let r = rotate(r0, angle);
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

/// Why a configuration's walls cannot run, naming the key, the value and what is allowed.
pub fn check(p: &Setup) -> Result<(), String> {
    let w = &p.ext.walls;
    let bad = |key: &str, value: String, allowed: String| {
        Err(format!("{key} = {value} is not allowed: {allowed}"))
    };
    let f = p.ext.sph.hsml_factor;
    let tube = p.example == crate::parameters::Example::ShockTube;
    if !(f >= 0.0 && f.is_finite()) || (f > 0.0 && !builds_scene(p) && !tube) {
        return bad(
            "sph.hsml_factor",
            value_text(f),
            "0 (the example's own h), or h / dx > 0 for a scene built by walls.rs (the \
             hydrostatic tanks, the cavity with walls.model = 2) or the shock tube (h / \
             (m/rho) at t = 0)"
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
    // (Wall particles farther apart than the kernel's support let a fluid particle
    // between two of them see neither.)
    let support = scale_k(p.sph.skf) * h_over_dx(p);
    if w.spacing > support {
        return bad(
            "walls.spacing",
            value_text(w.spacing),
            format!(
                "at most the kernel's support kappa h = {support} fluid spacings (sph.skf = {}), \
                 so that no fluid particle passes between two wall particles unseen",
                p.sph.skf.code()
            ),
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
fn check_tank_rows(p: &Setup) -> Result<(), String> {
    let rows = p.ext.geom.tank_rows;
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

fn check_water_column(p: &Setup) -> Result<(), String> {
    let g = &p.ext.geom;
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
    if p.port.geom.dim != 2 {
        return bad(
            "geom.dim",
            p.port.geom.dim.to_string(),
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
    if p.port.geom.nrp != dam_nrp(p) {
        return bad(
            "geom.nrp",
            p.port.geom.nrp.to_string(),
            format!(
                "{} = geom.column_cells x geom.column_height/dx = {} x {} for this column",
                dam_nrp(p),
                g.column_cells,
                dam_rows(p)
            ),
        );
    }
    if uses_dummy(p) && p.ext.walls.spacing > 0.0 && p.ext.walls.spacing != 1.0 {
        return bad(
            "walls.spacing",
            value_text(p.ext.walls.spacing),
            "0 or 1: the dummy particles continue the column's lattice to the tank's walls".into(),
        );
    }
    Ok(())
}

/// The points of a placed body that come nearest the tank's walls: a box's eight
/// corners, a sphere's six extreme points along the axes.
fn extreme_points(b: &BodySpec) -> Vec<[f64; 3]> {
    let c = centre(b);
    let mut out = Vec::new();
    match b.shape {
        Shape::Box | Shape::Rectangle => {
            let rot = initial_rotation(b);
            let half = [0.5 * b.width, 0.5 * b.depth, 0.5 * b.height];
            for corner in 0..8 {
                let local: [f64; 3] = std::array::from_fn(|d| {
                    if corner >> d & 1 == 1 {
                        half[d]
                    } else {
                        -half[d]
                    }
                });
                let r = mat_vec(&rot, local);
                out.push([c[0] + r[0], c[1] + r[1], c[2] + r[2]]);
            }
        }
        Shape::Sphere | Shape::Circle => {
            for d in 0..3 {
                for s in [-1.0, 1.0] {
                    let mut x = c;
                    x[d] += s * b.radius;
                    out.push(x);
                }
            }
        }
    }
    out
}

/// Why the 3D bodies of a configuration cannot run, naming the body (1-based), the key,
/// the value and what is allowed.
pub fn check_bodies_3d(p: &Setup) -> Result<(), String> {
    let (cells, dx) = crate::scene::walls::tank_lattice(&p.ext.geom, 3);
    let walls = scene_walls::<3>(p);
    let placed = placed_bodies(p);
    let tank_width = cells[0] as f64 * dx;
    for (k, b) in placed.iter().enumerate() {
        let bad = |key: &str, value: String, allowed: &str| refuse(k + 1, key, value, allowed);
        if !b.is_3d() {
            return bad(
                "shape",
                b.shape.code(),
                "box (width, height, depth) or sphere (radius) in 3D: the shapes whose \
                 inertia tensor (Eq. (32)) is built",
            );
        }
        if let Some((key, value, allowed)) = body_spacing_problem(b, dx) {
            return bad(key, value, &allowed);
        }
        let min_size = MIN_CELLS_ACROSS * dx;
        let sizes: Vec<(&str, f64)> = match b.shape {
            Shape::Box => vec![("width", b.width), ("height", b.height), ("depth", b.depth)],
            _ => vec![("radius", b.radius)],
        };
        let zeros: Vec<(&str, f64)> = match b.shape {
            Shape::Box => vec![("radius", b.radius)],
            _ => vec![("width", b.width), ("height", b.height), ("depth", b.depth)],
        };
        for (key, v) in sizes {
            let across = if key == "radius" { 2.0 * v } else { v };
            let dummy = b.model == BodyModel::Dummy;
            if !finite_positive(v) || (dummy && across < min_size) {
                let allowed = if dummy {
                    format!(
                        "a finite length, the body at least {min_size} m ({MIN_CELLS_ACROSS} \
                         fluid spacings) across with body.model = 2: the dummy particles fill \
                         it two cells across at least"
                    )
                } else {
                    "a finite length > 0 (m)".to_string()
                };
                return bad(key, value_text(v), &allowed);
            }
            if across > tank_width {
                return bad(
                    key,
                    value_text(v),
                    &format!("the body at most the tank's width, {tank_width} m, across"),
                );
            }
        }
        for (key, v) in zeros {
            if v != 0.0 {
                return bad(
                    key,
                    value_text(v),
                    &format!("0 for a {}", b.shape.describe()),
                );
            }
        }
        if let Some((key, value, allowed)) =
            body_value_problem(b, 3).or_else(|| sinking_problem(&p.ext.bodies[k], 3))
        {
            return bad(key, value, &allowed);
        }
        let axis_ok = b.axis.is_empty()
            || (b.axis.len() == 3
                && b.axis.iter().all(|v| v.is_finite())
                && b.axis.iter().any(|v| *v != 0.0));
        if !axis_ok {
            return bad(
                "axis",
                format!("{:?}", b.axis),
                "[ax, ay, az], finite and not zero (the rotation's axis), or [] for y",
            );
        }
        for x in extreme_points(b) {
            if let Some(w) = walls.iter().find(|w| w.depth(&x) > -dx) {
                return bad(
                    "position",
                    format!("{:?}", b.position),
                    &format!(
                        "the body ({} turned {} degrees about {:?}) overlaps {}: its surface \
                         must stay at least one fluid spacing ({dx} m) inside every wall \
                         (contact of a body with a wall is not modelled)",
                        b.shape,
                        b.angle,
                        if b.axis.is_empty() {
                            vec![0.0, 1.0, 0.0]
                        } else {
                            b.axis.clone()
                        },
                        w.name
                    ),
                );
            }
        }
        let layer = crate::beyond::dummy_body_3d::body_points(b, dx, 1);
        let rot = initial_rotation(b);
        let c = centre(b);
        for (j, other) in placed.iter().enumerate().filter(|(j, _)| *j != k) {
            // The outer layer lies dx/2 inside the surface.
            let near = layer.iter().any(|(r0, _)| {
                let r = mat_vec(&rot, *r0);
                covers(other, [c[0] + r[0], c[1] + r[1], c[2] + r[2]], 1.5 * dx)
            });
            if near {
                return bad(
                    "position",
                    format!("{:?}", b.position),
                    &format!(
                        "the body overlaps body {} (or comes within one fluid spacing, {dx} \
                         m, of it)",
                        j + 1
                    ),
                );
            }
        }
    }
    Ok(())
}
