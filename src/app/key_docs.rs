//! Ports no original routine: the comment of each key that `run.toml` and `sphm params`
//! write beside it.

/// Short descriptions appended as comments by `Config::to_toml`.
const KEY_DOCS: &[(&str, &str)] = &[
    (
        "example",
        "shock-tube | shear-cavity | dam-collapse | box-3d | hydrostatic-tank | hydrostatic-tank-3d | floating-box | floating-box-3d",
    ),
    (
        "profile",
        "sphm | liu | corrected | accurate (the preset these values came from)",
    ),
    (
        "engine",
        "literal (the originals' arithmetic) | fast (its own, tested against literal)",
    ),
    ("dim", "dimension (fixed by the example)"),
    ("nsym", "1D symmetry: 0 none, 1 axial, 2 central"),
    (
        "nrp",
        "number of real particles (shock tube: any multiple of 5)",
    ),
    ("max_nrp", "maximum number of real particles"),
    (
        "x_mingeom",
        "allowed region: a particle outside stops the run",
    ),
    ("x_maxgeom", "allowed region"),
    ("y_mingeom", "allowed region"),
    ("y_maxgeom", "allowed region"),
    ("z_mingeom", "allowed region"),
    ("z_maxgeom", "allowed region"),
    (
        "column_width",
        "dam-collapse: water column width a (m); 0 is SPHM's gas column",
    ),
    ("column_height", "dam-collapse: water column height (m), 2a"),
    ("tank_width", "dam-collapse: tank width (m)"),
    ("tank_height", "dam-collapse: tank height, the lid (m)"),
    (
        "column_cells",
        "dam-collapse: particles across the column (dx = column_width / column_cells)",
    ),
    (
        "tank_rows",
        "tanks and floating boxes: fluid rows (dx = H / tank_rows; 0 the scene's)",
    ),
    (
        "skf",
        "kernel: 1 cubic spline, 2 Gauss, 3 quintic, 4 quartic",
    ),
    (
        "part_approx",
        "1: (p_i+p_j)/(rho_i rho_j), 2: p_i/rho_i^2 + p_j/rho_j^2",
    ),
    (
        "NNPS",
        "neighbour search: 1 direct (originals' order), 2 cell linked list (the same pairs)",
    ),
    (
        "sle",
        "smoothing length: 0 fixed, 1 sigma (m/rho)^(1/d), 2 dh/dt = h/d div v",
    ),
    ("sle_sigma", "sigma of sle = 1"),
    (
        "sum_density",
        "true: summation density, false: continuity equation",
    ),
    (
        "normalized_density",
        "CSPM normalisation of the summation density",
    ),
    ("avg_velocity", "XSPH average velocity"),
    ("epsilon", "XSPH factor"),
    ("virtual_part", "virtual boundary particles"),
    ("visc", "physical viscosity"),
    ("ext_force", "external forces (gravity, boundary force)"),
    ("gravity_force", "gravity"),
    ("g", "gravitational acceleration"),
    ("visc_artificial", "Monaghan artificial viscosity"),
    ("alpha", "artificial viscosity, linear term"),
    ("beta", "artificial viscosity, quadratic term"),
    ("heat_artificial", "artificial heat conduction"),
    ("heat_alpha", "artificial heat, linear term (g1)"),
    ("heat_beta", "artificial heat, quadratic term (g2)"),
    (
        "boundary_force_approach",
        "1 Lennard-Jones, 2 Monaghan & Kos, 3 Monaghan 2003, 4 radial (Monaghan & Kajtar 2009)",
    ),
    (
        "visc_form",
        "viscous term: 1 Eqs. (23)-(24) deviator, 2 Morris, Fox & Zhu 1997",
    ),
    (
        "eos",
        "water: 1 p = c^2 rho (Morris), 2 Tait (Sec. 3.5.2) p = B((rho/rho0)^gamma - 1) + p_b, B of Eq. (20)",
    ),
    ("tait_gamma", "gamma of the Tait equation (1: linear)"),
    (
        "shifting",
        "particle shifting A of Sun et al. 2017 (0: off)",
    ),
    (
        "transport_velocity",
        "background pressure of the transport velocity (Adami et al. 2013), in rho0 c0^2 (0: off, 1 theirs)",
    ),
    (
        "kernel_correction",
        "true: kernel gradients corrected for linear fields (Bonet & Lok 1999)",
    ),
    (
        "density_diffusion",
        "delta of the density diffusion (Molteni & Colagrossi 2009; 0: off, 0.1 usual)",
    ),
    (
        "mirror_ends",
        "true: the shock tube's ends closed by mirror particles (Sec. 6.1; Libersky et al. 1993)",
    ),
    (
        "conductivity",
        "alpha_u of the artificial conductivity (Price 2008; 0: off, 1 usual)",
    ),
    (
        "hsml_factor",
        "h / dx of a scene built by walls.rs or of the shock tube at t = 0 (0: the scene's own)",
    ),
    (
        "p_background",
        "background pressure p_b of the Tait equation (Pa)",
    ),
    (
        "boundary_force_form",
        "boundary options 2, 3: sphm (external_force.m) | paper (Eqs. (26)-(28))",
    ),
    (
        "model",
        "walls: 1 virtual particles + boundary force, 2 dummy particles (Adami 2012)",
    ),
    ("slip", "dummy walls: 1 no-slip, 2 free-slip"),
    (
        "layers",
        "dummy layers (0: enough for the kernel's support)",
    ),
    (
        "spacing",
        "wall particle spacing in fluid spacings (0: virtual 0.5, dummy 1)",
    ),
    (
        "K",
        "radial force K of Eq. (29), m^2/s^2 (0: g D, or 0.01 c^2)",
    ),
    ("rr0", "Lennard-Jones cut-off distance"),
    ("n_1", "Lennard-Jones repulsive exponent"),
    ("n_2", "Lennard-Jones attractive exponent"),
    ("dd", "Lennard-Jones strength"),
    ("max_nia", "maximum number of interacting pairs"),
    ("nstart", "step number before the first step"),
    (
        "ts_type",
        "time step: 1 fixed, 2 Monaghan 1989/1992, 3 Monaghan & Kos 1999",
    ),
    ("dt", "time step (first step when adaptive)"),
    ("max_nts", "number of time steps"),
    ("fluid_type", "1 ideal gas, 2 water (fixed by the example)"),
    ("gamma", "ratio of specific heats (p_gas)"),
    ("c_art_water", "sound speed of p_art_water"),
    (
        "eta",
        "water's dynamic viscosity, Pa s (1e-3: the cavity at Re = 1; 1e-5: Re = 100)",
    ),
    ("frozen_energy", "SPHM: e is never integrated"),
    (
        "discard_hsml_update",
        "SPHM: updated h dropped at the end of each step",
    ),
    (
        "continuity_sign_flipped",
        "SPHM: continuity_density sums (v_j - v_i).dW",
    ),
    ("layout", "example particle layout: sphm | liu"),
    ("art_heat_form", "artificial heat: sphm | liu"),
    (
        "quintic_gradient_bug",
        "originals: wrong quintic dW/dx for R < 1",
    ),
    ("isothermal_sound_speed", "originals: c = sqrt((gamma-1) e)"),
    (
        "xsph_into_velocity",
        "originals: XSPH added to v, not to dx/dt",
    ),
    (
        "quintic_3d_norm",
        "3D quintic normalisation: sphm 3/(359 pi) | liu 1/(120 pi)",
    ),
    ("sphm_errors", "stop where SPHM's code cannot run"),
];

/// Comments of the keys of a `[[body]]` table.
const BODY_KEY_DOCS: &[(&str, &str)] = &[
    ("shape", "rectangle | circle (2D); box | sphere (3D)"),
    (
        "width",
        "rectangle, box: side along the body's own x axis (m)",
    ),
    (
        "height",
        "rectangle: the other side; box: along its z axis (m)",
    ),
    ("depth", "box: side along its own y axis (m)"),
    ("radius", "circle, sphere: radius (m)"),
    ("density", "kg/m^3 (or mass; 0: the other is given)"),
    ("mass", "kg per metre of depth in 2D, kg in 3D (or density)"),
    (
        "position",
        "centre [x, y] or [x, y, z] (m); []: the scene's own (tank middle, draft of Archimedes, faces between lattice lines)",
    ),
    (
        "angle",
        "degrees, anticlockwise (3D: right-handed about axis)",
    ),
    ("axis", "3D: the rotation's axis [ax, ay, az]; []: y"),
    (
        "spacing",
        "boundary particle spacing (m; 0: the fluid's, allowed 0.25-1 of it)",
    ),
];

/// `text` (a configuration as TOML) with each known key followed by its comment.
pub fn annotate(text: &str) -> String {
    let mut out = String::new();
    let mut in_body = false;
    for line in text.lines() {
        if line.trim_start().starts_with('[') {
            in_body = line.trim() == "[[body]]";
        }
        let key = line.split('=').next().unwrap_or("").trim();
        let docs = if in_body { BODY_KEY_DOCS } else { KEY_DOCS };
        match docs.iter().find(|(k, _)| *k == key) {
            Some((_, doc)) if line.contains('=') => {
                out.push_str(&format!("{line:<40} # {doc}\n"));
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}

/// `text` (a configuration as [`annotate`] wrote it) with each key of `derived` (its
/// dotted name, e.g. `tip.dt`, and the keys it follows from) noting so in its comment:
/// `# derived from geom.column_cells; ...`.
pub fn note_derived(text: &str, derived: &[(String, String)]) -> String {
    let mut out = String::new();
    let mut section = String::new();
    for line in text.lines() {
        let trimmed = line.trim();
        if let Some(name) = trimmed.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = format!("{}.", name.trim_matches(['[', ']']));
        }
        let key = format!("{section}{}", line.split('=').next().unwrap_or("").trim());
        match derived.iter().find(|(k, _)| *k == key) {
            Some((_, from)) if line.contains('=') => {
                let (setting, doc) = match line.split_once(" # ") {
                    Some((setting, doc)) => (setting.to_string(), format!("; {doc}")),
                    None => (format!("{line:<40}"), String::new()),
                };
                out.push_str(&format!("{setting} # derived from {from}{doc}\n"));
            }
            _ => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    out
}
