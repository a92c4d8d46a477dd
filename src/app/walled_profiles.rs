//! Ports no original routine: the presets of the walled scenes and of the `accurate`
//! profile.
//!
//! - `hydrostatic-tank` (2D) and `hydrostatic-tank-3d` under every profile: water of
//!   depth H = 1 m at rest in a closed tank ([`crate::scene::walls`]), gravity, the continuity
//!   density (a free surface: summation density would thin it), the Tait equation of
//!   state of Sec. 3.5.2, B of Eq. (20) (a free surface needs p = 0 at rho0), c0 = 10 sqrt(g H) rounded up
//!   (paper Sec. 3.5.2: Mach 0.1, |d rho|/rho ~ 1 %), Monaghan's artificial viscosity
//!   alpha = 0.24 to damp the start (PySPH's hydrostatic-tank example), h = 1.2 dx, a
//!   fixed dt = 0.2 h/c0. The walls: virtual particles with the Lennard-Jones force
//!   (D = 5 g H, x0 = dx/2, Sec. 6.2) except under `accurate`, which has dummy walls.
//! - `dam-collapse` under `corrected` and `accurate` (not `sphm`, which runs SPHM's gas
//!   column): the classical water column of Martin & Moyce (1952), n^2 = 2, as
//!   Koshizuka & Oka (1996) and PySPH's `dam_break_2d.py` set it: a = 1 m, H = 2a, a tank
//!   4a x 4a, water at rest and hydrostatic, gravity, the continuity density, Tait with
//!   gamma = 7, B = rho0 c0^2/gamma, c0 = 10 sqrt(2 g H) (Mach 0.1 of the largest speed
//!   sqrt(2 g H)), the cubic spline with h = 1.3 dx, artificial viscosity alpha = 0.1,
//!   beta = 0, a fixed dt = 0.2 h/c0, [`DAM_CELLS`] particles across the column, to
//!   T = t sqrt(2g/a) = [`DAM_T_END`]; the walls as the tank's (virtual particles and
//!   the Lennard-Jones force, D = 5 g H, x0 = dx/2; dummy particles under `accurate`,
//!   with the same force at x0 = dx as a contact guard).
//!   [`dam_resolution`] sets a resolution with the dt and the steps it needs.
//! - `accurate`: the corrected profile with dummy walls, Adami, Hu & Adams (2012), for
//!   every walled scene, and the methods chosen by measurement (README, "Walls and
//!   accuracy"): in the cavity and the tanks the kernel-gradient correction (Bonet & Lok
//!   1999; not in the dam's column, where it moves the front by < 1 %, nor in the shock
//!   tube, where it raises the L1 density error 0.0162 -> 0.0177 at N = 400).

use crate::app::config::{Config, Profile};
use crate::parameters::{Example, Sph, Tip, TsType};
use crate::scene::walls::{count_of, count_product, TANK_DEPTH, TANK_H_OVER_DX, TANK_ROWS_2D};
use crate::scheme::keys::{Eos, ViscForm, WallModel};

/// Room in the pair list per real particle (`sph.max_nia` = this x `geom.max_nrp`).
pub const PAIRS_PER_PARTICLE: usize = 100;

/// Gravity of the tank (SPHM's sph.g).
const G: f64 = 9.81;
/// Sound speed of the tank's water: 10 sqrt(g H) = 31.3 m/s, rounded up.
pub const TANK_C0: f64 = 40.0;
/// The tank's simulated time (s): some 30 sound crossings of the depth.
pub const TANK_T_END: f64 = 1.0;
/// Monaghan's alpha of the `accurate` tanks (the corrected ones: PySPH's 0.24).
pub const TANK_ALPHA_ACCURATE: f64 = 1.0;

/// The tank's `sph` changes and `tip` (see the module doc).
pub fn tank_tip(sph: &mut Sph) -> Tip {
    sph.virtual_part = true;
    sph.ext_force = true;
    sph.gravity_force = true;
    sph.g = -G;
    sph.sum_density = false;
    sph.visc = false;
    sph.visc_artificial = true;
    sph.alpha = 0.24;
    sph.beta = 0.0;
    // Lennard-Jones, Sec. 6.2: D = 5 g H.
    sph.dd = 5.0 * G * TANK_DEPTH;
    let dt =
        0.2 * TANK_H_OVER_DX * crate::scene::walls::lattice_of_rows(TANK_ROWS_2D, 2).1 / TANK_C0;
    Tip {
        nstart: 0,
        ts_type: TsType::Fixed,
        dt,
        max_nts: (TANK_T_END / dt).round() as usize,
    }
}

/// h / (m/rho) of the accurate shock tube: at h = dx the cubic spline sums a uniform
/// lattice to one exactly (a B-spline's partition of unity).
pub const TUBE_H_OVER_SPACING: f64 = 1.0;

/// Width a of the water column (m).
pub const DAM_A: f64 = 1.0;
/// Height of the column over its width: Martin & Moyce's n^2 = 2.
pub const DAM_N2: f64 = 2.0;
/// Width and height of the tank, in column widths (Koshizuka & Oka 1996: 4a).
pub const DAM_TANK: f64 = 4.0;
/// Particles across the column of the presets (dx = a/40).
pub const DAM_CELLS: usize = 40;
/// c0 = this times sqrt(2 g H), the speed of a fall from the column's top (Mach 0.1).
pub const DAM_MACH_FACTOR: f64 = 10.0;
/// Artificial viscosity of the water column (PySPH's `dam_break_2d.py`: 0.1, beta 0).
pub const DAM_ALPHA: f64 = 0.1;
/// End of the water column's run in T = t sqrt(2 g / a) (the surge front reaches the
/// far wall, Z = 4, near T = 3.2).
pub const DAM_T_END: f64 = 3.5;
/// Courant number of the fixed step dt = CFL h / c0 (as the tank's).
pub const DAM_CFL: f64 = 0.2;

/// T = t sqrt(2 g / a) per second of the water column of `cfg`.
pub fn dam_time_scale(cfg: &Config) -> f64 {
    (2.0 * cfg.sph.g.abs() / cfg.ext.geom.column_width).sqrt()
}

/// The water column of the module doc on `cfg` (a `dam-collapse` preset).
fn dam_water_column(cfg: &mut Config) {
    let g = &mut cfg.ext.geom;
    g.column_width = DAM_A;
    g.column_height = DAM_N2 * DAM_A;
    g.tank_width = DAM_TANK * DAM_A;
    g.tank_height = DAM_TANK * DAM_A;
    let s = &mut cfg.sph;
    s.skf = crate::parameters::Skf::CubicSpline;
    s.sle = crate::parameters::Sle::Fixed;
    s.sum_density = false;
    s.normalized_density = false;
    s.avg_velocity = false;
    s.virtual_part = true;
    s.visc = false;
    s.ext_force = true;
    s.gravity_force = true;
    s.g = -G;
    s.visc_artificial = true;
    s.alpha = DAM_ALPHA;
    s.beta = 0.0;
    s.boundary_force_approach = crate::parameters::BoundaryForceApproach::LennardJones;
    cfg.flp.fluid_type = crate::parameters::FluidType::Water;
    let t = &mut cfg.ext.flp;
    t.eos = Eos::Tait;
    t.tait_gamma = 7.0;
    t.p_background = 0.0;
    cfg.tip.ts_type = TsType::Fixed;
    cfg.ext.geom.column_cells = DAM_CELLS;
    dam_column(cfg);
}

/// Set what the water column's keys of `cfg` decide (`geom.column_height` H,
/// `geom.column_width`, `geom.column_cells`, `walls.model`): D = 5 g H of the
/// Lennard-Jones force (Sec. 6.2), c0 = [`DAM_MACH_FACTOR`] sqrt(2 g H), and
/// [`dam_resolution`]'s.
pub fn dam_column(cfg: &mut Config) {
    let depth = cfg.ext.geom.column_height;
    cfg.sph.dd = 5.0 * G * depth;
    cfg.flp.c_art_water = DAM_MACH_FACTOR * (2.0 * G * depth).sqrt();
    dam_resolution(cfg, cfg.ext.geom.column_cells);
}

/// Set the water column of `cfg` to `cells` particles across its width, with what
/// follows from it: `geom.nrp` (and `geom.max_nrp`, `sph.max_nia` where they are too
/// small), x0 = dx/2 of the Lennard-Jones force, dt = 0.2 h/c0 and the steps to
/// [`DAM_T_END`].
pub fn dam_resolution(cfg: &mut Config, cells: usize) {
    cfg.ext.geom.column_cells = cells;
    let p = cfg.setup();
    let nrp = crate::scene::walls::dam_nrp(&p);
    cfg.geom.nrp = nrp;
    cfg.geom.max_nrp = cfg.geom.max_nrp.max(nrp);
    cfg.sph.max_nia = cfg.sph.max_nia.max(count_product(PAIRS_PER_PARTICLE, nrp));
    let dx = cfg.ext.geom.column_width / cells as f64;
    // Virtual particles on the wall: x0 = dx/2 (the tank's). Dummy particles, the first
    // row dx/2 behind the wall: x0 = dx, a guard that acts only on a fluid particle
    // nearer a dummy than the lattice spacing (without it, the film left on the left
    // wall touches it: a particle crosses x = 0 at T = 2.4 with 20 across).
    cfg.sph.rr0 = if crate::scene::walls::uses_dummy(&p) {
        dx
    } else {
        0.5 * dx
    };
    let h = crate::scene::walls::h_over_dx(&p) * dx;
    cfg.tip.dt = DAM_CFL * h / cfg.flp.c_art_water;
    let t_end = DAM_T_END / dam_time_scale(cfg);
    cfg.tip.max_nts = count_of((t_end / cfg.tip.dt).ceil());
}

/// The simulated time of a tank scene (s).
fn tank_end_time(example: Example) -> f64 {
    match example {
        Example::FloatingBox => BOX_T_END,
        Example::FloatingBox3d => BOX_T_END_3D,
        _ => TANK_T_END,
    }
}

/// Set what a tank scene's resolution `geom.tank_rows` decides: `geom.nrp` (and
/// `geom.max_nrp`, `sph.max_nia` where they are too small), the Lennard-Jones
/// x0 = dx/2, the fixed dt = 0.2 h/c0 and the steps to the scene's end.
pub fn tank_resolution(cfg: &mut Config) {
    let dim = cfg.example.dim();
    let rows = crate::scene::walls::tank_rows(&cfg.ext.geom, dim);
    let dx = crate::scene::walls::lattice_of_rows(rows, dim).1;
    cfg.sph.rr0 = 0.5 * dx;
    cfg.tip.dt = 0.2 * TANK_H_OVER_DX * dx / TANK_C0;
    cfg.tip.max_nts = count_of((tank_end_time(cfg.example) / cfg.tip.dt).round());
    let nrp = crate::scene::walls::tank_nrp(rows, dim);
    cfg.geom.nrp = nrp;
    cfg.geom.max_nrp = cfg.geom.max_nrp.max(nrp);
    cfg.sph.max_nia = cfg.sph.max_nia.max(count_product(PAIRS_PER_PARTICLE, nrp));
}

/// The keys of a water column from which others follow ([`dam_column`]).
pub const DAM_KEYS: [&str; 4] = [
    "geom.column_cells",
    "geom.column_width",
    "geom.column_height",
    "walls.model",
];
/// The keys that follow from [`DAM_KEYS`].
pub const DAM_DERIVED: [&str; 8] = [
    "geom.nrp",
    "geom.max_nrp",
    "sph.max_nia",
    "sph.rr0",
    "sph.dd",
    "flp.c_art_water",
    "tip.dt",
    "tip.max_nts",
];
/// The key of a tank's resolution, from which others follow ([`tank_resolution`]).
pub const TANK_KEYS: [&str; 1] = ["geom.tank_rows"];
/// The keys that follow from [`TANK_KEYS`].
pub const TANK_DERIVED: [&str; 6] = [
    "geom.nrp",
    "geom.max_nrp",
    "sph.max_nia",
    "sph.rr0",
    "tip.dt",
    "tip.max_nts",
];

/// The keys that follow from the accurate cavity's
/// [`crate::app::cavity_step::FOLLOWED_KEYS`].
pub const CAVITY_DERIVED: [&str; 6] = [
    "tip.dt",
    "tip.max_nts",
    "sph.shifting",
    "sph.transport_velocity",
    "sph.skf",
    "sph.kernel_correction",
];

/// A key whose value was derived from others the user set: (the key, the keys it
/// follows from, as "geom.column_width, geom.column_height").
pub type Derived = (String, String);

/// After the user's keys: if they set a key of a scene from which others follow (the
/// accurate cavity's [`crate::app::cavity_step::FOLLOWED_KEYS`], a tank's
/// `geom.tank_rows`, [`DAM_KEYS`] of the water column), what it decides
/// ([`crate::app::cavity_step::set_cavity_step`], [`tank_resolution`], [`dam_column`]), except what the user set as well, which
/// `reapply` puts back; and the keys so derived.
pub fn follow_resolution(
    cfg: Config,
    user_keys: &[String],
    reapply: impl Fn(Config) -> anyhow::Result<Config>,
) -> anyhow::Result<(Config, Vec<Derived>)> {
    let set = |k: &str| user_keys.iter().any(|u| u == k);
    let before = cfg.clone();
    let mut cfg = cfg;
    let tank = crate::scene::walls::tank_scene(cfg.example);
    let cavity = crate::app::cavity_step::derives_step(&cfg);
    // (Too few rows or cells are refused by the validation that follows, naming the key.)
    let (from, derived): (Vec<&str>, &[&str]) = if cavity
        && crate::app::cavity_step::FOLLOWED_KEYS
            .iter()
            .any(|k| set(k))
    {
        crate::app::cavity_step::set_cavity_step(&mut cfg, crate::app::cavity_step::CAVITY_T_END);
        (
            crate::app::cavity_step::FOLLOWED_KEYS
                .iter()
                .copied()
                .filter(|k| set(k))
                .collect(),
            &CAVITY_DERIVED,
        )
    } else if tank && set("geom.tank_rows") {
        tank_resolution(&mut cfg);
        (TANK_KEYS.to_vec(), &TANK_DERIVED)
    } else if cfg.example == Example::DamCollapse
        && DAM_KEYS.iter().any(|k| set(k))
        && crate::scene::walls::water_column(&cfg.setup())
        && cfg.ext.geom.column_cells > 0
    {
        dam_column(&mut cfg);
        (
            DAM_KEYS.iter().copied().filter(|k| set(k)).collect(),
            &DAM_DERIVED,
        )
    } else {
        let mut cfg = cfg;
        if cavity {
            crate::app::cavity_step::keep_users_law(&mut cfg, set);
        }
        return Ok((cfg, Vec::new()));
    };
    let mut cfg = reapply(cfg)?;
    if cavity {
        crate::app::cavity_step::keep_users_law(&mut cfg, set);
    }
    // (A key the derivation left at the preset's value, such as a geom.max_nrp already
    // large enough, is not noted.)
    let (before, after) = (
        toml::Value::try_from(&before)?,
        toml::Value::try_from(&cfg)?,
    );
    let at = |v: &toml::Value, key: &str| {
        let (section, name) = key.split_once('.')?;
        v.get(section)?.get(name).cloned()
    };
    let from = from.join(", ");
    let derived = derived
        .iter()
        .filter(|k| !set(k) && at(&before, k) != at(&after, k))
        .map(|k| (k.to_string(), from.clone()))
        .collect();
    Ok((cfg, derived))
}

/// What depends on the example's dimension or on the `accurate` profile.
pub fn adjust(cfg: &mut Config) {
    if cfg.example == Example::DamCollapse && cfg.profile != Profile::Sphm {
        dam_water_column(cfg);
    }
    let tank = crate::scene::walls::tank_scene(cfg.example);
    if tank {
        cfg.ext.flp.eos = Eos::Tait;
        cfg.ext.flp.tait_gamma = 7.0;
        cfg.flp.c_art_water = TANK_C0;
        cfg.ext.geom.tank_rows = crate::scene::walls::default_tank_rows(cfg.example.dim());
    }
    if matches!(cfg.example, Example::FloatingBox | Example::FloatingBox3d) {
        floating_box(cfg, cfg.example.dim());
    }
    if tank {
        tank_resolution(cfg);
    }
    if cfg.profile != Profile::Accurate {
        return;
    }
    match cfg.example {
        Example::ShearCavity => {
            // Measured one change at a time (README, "Walls and accuracy").
            cfg.ext.walls.model = WallModel::Dummy;
            cfg.sph.virtual_part = true;
            // The dummy walls hold the fluid: no boundary force, no artificial viscosity
            // (alpha = 1 adds a few per cent of viscosity where particles approach).
            cfg.sph.ext_force = false;
            cfg.sph.visc_artificial = false;
            // Morris, Fox & Zhu (1997): one kernel derivative for the Laplacian.
            cfg.ext.sph.visc_form = ViscForm::Morris;
            // Tait with gamma = 1 and no background pressure, p = c^2 (rho - rho0): the
            // 0.1 Pa of p = c^2 rho times the kernel's gradient error on a disordered
            // lattice is noise 100 times the flow's 1e-3 Pa.
            cfg.ext.flp.eos = Eos::Tait;
            cfg.ext.flp.tait_gamma = 1.0;
            // Sun et al. (2017) shifting, A = CFL Ma = 0.02 x 0.1 ~ 0.002: keeps the
            // particles off the walls (without it the lid drives the corner particle
            // into the right wall by step ~600-1200); set_cavity_step below picks it or
            // the transport velocity from the time step's limit.
            cfg.ext.sph.shifting = crate::app::cavity_step::SHIFTING_A;
            // Bonet & Lok (1999): gradients exact for linear fields (docs/walls.md: L2(v)
            // 0.015 -> 0.010 of the lid speed at t = 0.5 s, u_min 4.8 -> 3.0 % strong).
            cfg.ext.sph.kernel_correction = true;
            // dt from the viscosity, the sound speed and h (5e-5 for water at 40^2).
            crate::app::cavity_step::set_cavity_step(cfg, crate::app::cavity_step::CAVITY_T_END);
        }
        Example::HydrostaticTank | Example::HydrostaticTank3d => {
            cfg.ext.walls.model = WallModel::Dummy;
            // Bonet & Lok (1999): the lattice sum's 0.9 % at depth removed (docs/walls.md:
            // p rms 9.3e-3 -> 4.6e-3 in 2D, 1.9e-2 -> 7.1e-3 in 3D).
            cfg.ext.sph.kernel_correction = true;
            // Monaghan's alpha = 1 (docs/walls.md): at 0.24 and 0.5 the 3D tank's motion
            // grows again after t ~ 0.5-1 s (kinetic energy x 400 from 0.5 to 2 s at
            // 0.24); at 1 it decays in 2D and 3D.
            cfg.sph.alpha = TANK_ALPHA_ACCURATE;
        }
        Example::FloatingBox | Example::FloatingBox3d => {
            // (Without the correction: the bodies step in the literal port.)
            cfg.ext.walls.model = WallModel::Dummy;
        }
        Example::DamCollapse => {
            cfg.ext.walls.model = WallModel::Dummy;
            dam_resolution(cfg, cfg.ext.geom.column_cells);
        }
        Example::ShockTube => {
            // validate convergence: the cubic spline is on the error-against-run-time
            // front at every N (README).
            cfg.sph.skf = crate::parameters::Skf::CubicSpline;
            // docs/shock_tube.md, one change at a time at N = 400, t = 0.2: L1(rho)
            // 0.0162 -> 0.0093 with h = sigma m/rho at every step (Sec. 5.3, sle = 1,
            // sigma 1.3) and the adaptive dt it needs; -> 0.0061 with the ends closed by
            // mirror particles (Sec. 6.1); -> 0.0038 with sigma = 1 (the cubic spline's
            // h = dx sums a uniform lattice to 1 exactly) and h so from the start.
            cfg.sph.sle = crate::parameters::Sle::FromDensity;
            cfg.sph.sle_sigma = TUBE_H_OVER_SPACING;
            cfg.ext.sph.hsml_factor = TUBE_H_OVER_SPACING;
            cfg.ext.sph.mirror_ends = true;
            cfg.tip.ts_type = TsType::Monaghan1992;
            // The engine has no mirror pass; the 1D tube's 515 steps take some 0.25 s in
            // the literal port.
            cfg.engine = crate::app::config::EngineChoice::Literal;
        }
        _ => {}
    }
}

/// Side of the floating box (m): ten fluid spacings.
pub const BOX_SIDE: f64 = 0.5;
/// Density of the floating box (kg/m^3): relative density 0.85, upright-stable (a square
/// prism floats upright only below (3 - sqrt 3)/6 or above (3 + sqrt 3)/6).
pub const BOX_DENSITY: f64 = 850.0;
/// The box's tilt when released (degrees).
pub const BOX_TILT: f64 = 5.0;
/// delta of the floating boxes' density diffusion (Antuono et al. 2010's 0.1).
pub const BOX_DENSITY_DIFFUSION: f64 = 0.1;
/// The floating box's simulated time (s): a dozen periods of its heave (2 pi
/// sqrt(draft / g) ~ 1.3 s), and the s = 0.85 box's roll back to upright, which its small
/// metacentric height (0.23 dx) slows to some 10 s (docs/bodies.md).
pub const BOX_T_END: f64 = 16.0;

/// The floating box of `dim` dimensions: the tank with dummy walls (they hold the
/// hydrostatic pressure to 1.5 %, the force models not at all: docs/walls.md) under every
/// profile, and one box of side [`BOX_SIDE`] at the draft of Archimedes, tilted by
/// [`BOX_TILT`]: in 2D a square in the 2D tank, in 3D a cube (5 dx) in the 3D tank
/// (10 x 10 x 10 particles, dx = 0.1 m) tilted about [`BOX_TILT_AXIS_3D`].
fn floating_box(cfg: &mut Config, dim: usize) {
    use crate::paper::rigid_body::{BodyModel, BodySpec, Shape};
    cfg.ext.walls.model = WallModel::Dummy;
    // Density diffusion (Molteni & Colagrossi 2009; docs/bodies.md): at 10 dx across the
    // box the s = 0.85 box settles at 8 degrees instead of 21 and the draft errors fall
    // from 4.8 / 6.4 % to 3.7 / 2.4 % of the side (the cube's draft error 21.6 -> 10.3 %).
    cfg.ext.sph.density_diffusion = BOX_DENSITY_DIFFUSION;
    let (shape, depth, axis) = if dim == 3 {
        (Shape::Box, BOX_SIDE, BOX_TILT_AXIS_3D.to_vec())
    } else {
        (Shape::Rectangle, 0.0, Vec::new())
    };
    cfg.ext.bodies = vec![BodySpec {
        width: BOX_SIDE,
        height: BOX_SIDE,
        depth,
        density: BOX_DENSITY,
        angle: BOX_TILT,
        axis,
        model: BodyModel::Dummy,
        ..BodySpec::new(shape)
    }];
}

/// The 3D floating box's simulated time (s): three periods of its heave (2 pi
/// sqrt(draft / g) ~ 1.3 s). Shorter than the 2D box's 16 s: a 3D step of the literal
/// port costs about 40 ms here (1000 fluid, 4000 wall and 125 body particles), 16 s would
/// be 18 minutes a run.
pub const BOX_T_END_3D: f64 = 4.0;
/// The horizontal axis the 3D box is tilted about when released: a diagonal of the
/// tank's floor, so that it rolls and pitches at once.
pub const BOX_TILT_AXIS_3D: [f64; 3] = [1.0, 1.0, 0.0];

/// The keys of walls, equations of state and methods that SPHM has no counterpart of,
/// each a sentence for `sphm params --format matlab` (empty for SPHM's own settings).
pub fn beyond_sphm(cfg: &Config) -> Vec<String> {
    let mut out = Vec::new();
    let (s, w) = (&cfg.sph, &cfg.ext.walls);
    if cfg.ext.geom.column_width > 0.0 {
        out.push(format!(
            "geom.column_width = {} here (the classical water column in a tank); SPHM's \
             dam_collapse.m builds its 25 m gas column",
            cfg.ext.geom.column_width
        ));
    }
    if w.model != WallModel::VirtualForce {
        out.push(format!(
            "walls.model = {} here (dummy wall particles, Adami et al. 2012); SPHM has only \
             its virtual particles with a boundary force",
            w.model
        ));
    }
    if s.boundary_force_approach == crate::parameters::BoundaryForceApproach::Radial {
        out.push("sph.boundary_force_approach = 4 here (the radial force); SPHM has 1-3".into());
    }
    if cfg.quirks.boundary_force_form == crate::parameters::BoundaryForceForm::Paper
        && s.ext_force
        && s.boundary_force_approach != crate::parameters::BoundaryForceApproach::LennardJones
    {
        out.push(
            "quirks.boundary_force_form = \"paper\" here; SPHM's external_force.m has its own \
             form of options 2 and 3"
                .into(),
        );
    }
    if cfg.ext.sph.visc_form != ViscForm::Deviator {
        out.push(format!(
            "sph.visc_form = {} here (Morris et al. 1997); SPHM has Eqs. (23)-(24) only",
            cfg.ext.sph.visc_form
        ));
    }
    if cfg.ext.sph.kernel_correction {
        out.push("sph.kernel_correction = true here (Bonet & Lok 1999); SPHM has none".into());
    }
    if cfg.ext.sph.density_diffusion > 0.0 {
        out.push(format!(
            "sph.density_diffusion = {} here (Molteni & Colagrossi 2009); SPHM has none",
            cfg.ext.sph.density_diffusion
        ));
    }
    if cfg.ext.sph.mirror_ends {
        out.push(
            "sph.mirror_ends = true here (the tube's ends closed by mirror particles); SPHM's \
             ends are free"
                .into(),
        );
    }
    if cfg.ext.sph.conductivity > 0.0 {
        out.push(format!(
            "sph.conductivity = {} here (Price 2008); SPHM has none",
            cfg.ext.sph.conductivity
        ));
    }
    if cfg.ext.sph.shifting > 0.0 {
        out.push(format!(
            "sph.shifting = {} here (particle shifting); SPHM has none",
            cfg.ext.sph.shifting
        ));
    }
    if cfg.ext.sph.transport_velocity > 0.0 {
        out.push(format!(
            "sph.transport_velocity = {} here (Adami et al. 2013); SPHM has none",
            cfg.ext.sph.transport_velocity
        ));
    }
    if cfg.ext.flp.eos != Eos::Morris {
        out.push(format!(
            "flp.eos = {} here (Tait, Sec. 3.5.2); SPHM's p_art_water is p = c^2 rho",
            cfg.ext.flp.eos
        ));
    }
    out
}
