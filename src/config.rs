//! Run configuration: SPHM's parameter scripts (`shock_tube_parameters.m`,
//! `shear_cavity_parameters.m`) and Liu & Liu's `param.inc`, as one TOML document.
//!
//! Keys keep SPHM's names and groups (`geom.*`, `sph.*`, `tip.*`, `flp.*`), so that
//! `[sph] skf = 4` means what `sph.skf = 4;` means in SPHM. Every behaviour in which the
//! two originals (or SPHM and its paper) differ is one named switch in `[quirks]`; a
//! profile (`sphm`, `liu`, `corrected`) is nothing but a complete preset of all keys,
//! built in [`crate::profiles`].
//!
//! Loading goes: preset of (example, profile) → keys of a user TOML file → `--set`
//! overrides → [`Config::validate`]. A key that the preset does not have is an error that
//! lists the keys allowed in its section; a value of the wrong type or out of range is
//! an error that names the key, the value and what is allowed.

use anyhow::{anyhow, bail, Result};
use serde::{Deserialize, Serialize};
use toml::{Table, Value};

/// The complete, resolved configuration of one run.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Built-in example: `shock-tube`, `shear-cavity` or `box-3d`.
    pub example: String,
    /// Preset the keys started from: `sphm`, `liu` or `corrected`.
    pub profile: String,
    pub geom: Geom,
    pub sph: Sph,
    pub tip: Tip,
    pub flp: Flp,
    pub quirks: Quirks,
}

/// `geom.*`: dimension and symmetry of the problem.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Geom {
    /// `geom.dim`: dimension of the problem (fixed by the example).
    pub dim: usize,
    /// `geom.nsym` (Liu & Liu `nsym`): 0 no symmetry, 1 axial, 2 central (1D only).
    pub nsym: u8,
    /// `geom.nrp`: number of real particles. Fixed for the cavity (40 x 40) and the 3D box;
    /// the shock tube takes any multiple of 5 (4/5 of them on the dense side, spacings
    /// 4:1, h = 2 dx_right), so that it can be refined.
    pub nrp: usize,
    /// `geom.max_nrp` (Liu & Liu `maxn`): maximum number of real particles.
    pub max_nrp: usize,
    /// Liu & Liu `x_mingeom`: lower x limit of the allowed region (stability check).
    pub x_mingeom: f64,
    /// Liu & Liu `x_maxgeom`: upper x limit of the allowed region.
    pub x_maxgeom: f64,
    /// Liu & Liu `y_mingeom`.
    pub y_mingeom: f64,
    /// Liu & Liu `y_maxgeom`.
    pub y_maxgeom: f64,
    /// Liu & Liu `z_mingeom`.
    pub z_mingeom: f64,
    /// Liu & Liu `z_maxgeom`.
    pub z_maxgeom: f64,
}

/// `sph.*`: the SPH method and its switches.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct Sph {
    /// `sph.skf`: 1 cubic spline, 2 Gauss, 3 quintic, 4 quartic (Liu, Liu & Lam).
    pub skf: u8,
    /// `sph.part_approx` (`pa_sph`): 1 (p_i+p_j)/(rho_i rho_j), 2 p_i/rho_i^2 + p_j/rho_j^2.
    pub part_approx: u8,
    /// `sph.NNPS` (`nnps`): 1 direct search (all pairs).
    pub NNPS: u8,
    /// `sph.sle`: smoothing-length evolution, 0 fixed, 1 h = sigma (m/rho)^(1/d), 2 dh/dt = h/d div v.
    pub sle: u8,
    /// `sigma` of `hsml_update` for `sle = 1` (SPHM 1.3, Liu & Liu `fac` 2.0).
    pub sle_sigma: f64,
    /// `sph.sum_density` (`summation_density`): summation density, else continuity equation.
    pub sum_density: bool,
    /// `sph.normalized_density` (`nor_density`): CSPM normalisation of the summation density.
    pub normalized_density: bool,
    /// `sph.avg_velocity` (`average_velocity`): XSPH velocity correction.
    pub avg_velocity: bool,
    /// `epsilon` of `avg_velocity` (XSPH factor, 0 <= epsilon <= 1).
    pub epsilon: f64,
    /// `sph.virtual_part`: use virtual (boundary) particles.
    pub virtual_part: bool,
    /// `sph.visc`: physical viscosity.
    pub visc: bool,
    /// `sph.ext_force` (`ex_force`): external forces (gravity, boundary force).
    pub ext_force: bool,
    /// `sph.gravity_force` (`self_gravity`): gravity in the last coordinate direction.
    pub gravity_force: bool,
    /// `sph.g`: gravitational acceleration (SPHM -9.81, Liu & Liu -9.8).
    pub g: f64,
    /// `sph.visc_artificial`: Monaghan artificial viscosity.
    pub visc_artificial: bool,
    /// `sph.alpha`: artificial-viscosity coefficient of the bulk (linear) term.
    pub alpha: f64,
    /// `sph.beta`: artificial-viscosity coefficient of the quadratic term.
    pub beta: f64,
    /// `sph.heat_artificial`: artificial heat conduction.
    pub heat_artificial: bool,
    /// `alpha` (Liu & Liu `g1`) of `artificial_heat`.
    pub heat_alpha: f64,
    /// `beta` (Liu & Liu `g2`) of `artificial_heat`.
    pub heat_beta: f64,
    /// `sph.boundary_force_approach`: 1 Lennard-Jones (Monaghan 1994), 2 Monaghan & Kos (1999), 3 Monaghan (2003).
    pub boundary_force_approach: u8,
    /// `sph.rr0`: cut-off distance of the Lennard-Jones boundary force.
    pub rr0: f64,
    /// `sph.n_1`: repulsive exponent of the Lennard-Jones force.
    pub n_1: f64,
    /// `sph.n_2`: attractive exponent of the Lennard-Jones force.
    pub n_2: f64,
    /// `sph.dd`: strength of the Lennard-Jones force.
    pub dd: f64,
    /// `sph.max_nia` (`max_interaction`): maximum number of interacting pairs.
    pub max_nia: usize,
}

/// `tip.*`: time-integration parameters.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tip {
    /// `tip.nstart`: number of the step before the first step of this run.
    pub nstart: usize,
    /// `tip.ts_type`: 1 fixed, 2 adaptive (Monaghan 1994), 3 adaptive (Monaghan & Kos 1999).
    pub ts_type: u8,
    /// `tip.dt`: the time step (the first one when adaptive).
    pub dt: f64,
    /// `tip.max_nts` (`maxtimestep`): number of time steps.
    pub max_nts: usize,
}

/// `flp.*`: fluid properties.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Flp {
    /// `flp.fluid_type`: 1 ideal gas, 2 (artificial) water; fixed by the example.
    pub fluid_type: u8,
    /// Ratio of specific heats of `p_gas`.
    pub gamma: f64,
    /// Sound speed of `p_art_water` (Morris 1997 form, p = c^2 rho).
    pub c_art_water: f64,
}

/// `[quirks]`: each behaviour in which SPHM, Liu & Liu and the corrected port differ.
/// See README, "Where SPHM and Liu & Liu differ".
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Quirks {
    /// SPHM: `time_integration` integrates a local `dedt` that is never set, so `e` only
    /// changes through the `nsym` term. false integrates `tip.dedt`.
    pub frozen_energy: bool,
    /// SPHM: `single_step` does not return `sph`, so the smoothing lengths that
    /// `hsml_update` computes are used within the step and then dropped.
    pub discard_hsml_update: bool,
    /// SPHM: `continuity_density` sums `m_j (v_j - v_i) . dW_ij` (wrong sign); Liu & Liu
    /// and the corrected port sum `m_j (v_i - v_j) . dW_ij`.
    pub continuity_sign_flipped: bool,
    /// Particle layout of the examples: `sphm` (SPHM's setup scripts: 80 virtual particles
    /// per cavity side with a duplicate at (0, L) and none at (L, 0); shock-tube h = 2 dx)
    /// or `liu` (Liu & Liu: 81 + 81 + 79 + 79 virtual particles; h = 0.015 literal).
    pub layout: String,
    /// Artificial-heat formula: `sphm` (SPHM's `artificial_heat`, with
    /// q_i = alpha h rho c |div v| plus beta h^2 rho (div v)^2 and no m_j factor, so H_i
    /// has the wrong dimension) or `liu` (Liu & Liu's `art_heat`, with the diffusivity
    /// mu_i = g1 h c plus g2 h^2 (|div v| - div v), and m_j: dimensionally consistent).
    pub art_heat_form: String,
    /// Both originals: the quintic kernel's gradient for R < 1 is written
    /// (-120 + 120 R - 50 R^2) x/h^2; the derivative of W is (-120 + 120 R^2 - 50 R^3) x/h^2.
    pub quintic_gradient_bug: bool,
    /// Both originals: `p_gas` returns c = sqrt((gamma-1) e), the isothermal sound speed;
    /// false gives the adiabatic c = sqrt(gamma (gamma-1) e) = sqrt(gamma p/rho) (paper 3.5.1).
    pub isothermal_sound_speed: bool,
    /// Both originals add the XSPH correction (no dt factor) to the velocity itself:
    /// v = v_min + dt dvdt + avg_v. false moves the particles with v + avg_v and leaves
    /// the velocity (momentum) alone, as XSPH is defined (Monaghan 1989).
    pub xsph_into_velocity: bool,
    /// 3D quintic kernel normalisation: `sphm` 3/(359 pi h^3) (SPHM, and Liu & Liu's
    /// book text; it integrates to 360/359) or `liu` 1/(120 pi h^3) (Liu & Liu's
    /// `kernel.f`; the kernel integrates to 1).
    pub quintic_3d_norm: String,
    /// SPHM stops with an error where its code cannot run: adaptive time step without
    /// artificial viscosity and external force (undefined `max_phi_ij`,
    /// `magnitude_ext_dvdt`), boundary-force options 2 and 3 (undefined
    /// `geom.unit_normal`), artificial heat with virtual particles (size mismatch).
    pub sphm_errors: bool,
}

/// Names of the allowed top-level string values.
pub const EXAMPLES: &[&str] = &["shock-tube", "shear-cavity", "box-3d"];
/// Names of the profiles.
pub const PROFILES: &[&str] = &["sphm", "liu", "corrected"];

/// Why `sph.NNPS = 3` (a tree search) is refused: measured, see the README.
pub const NNPS_3_NOT_BUILT: &str = "1 (direct search) or 2 (cell linked list); 3 (tree \
     search) is not built: measured on the shock tube with sle = 2 after 10 steps (h varies 7x), \
     the cell list sized by the largest h, rebuilt at every step as h changes, costs more than \
     the direct search (370 vs 200 us per search, 400 particles), so a tree may win there, but \
     none is implemented yet; use sph.NNPS = 2 or 1";

impl Config {
    /// The resolved configuration as TOML text, each key followed by a comment.
    pub fn to_toml(&self) -> String {
        let text = toml::to_string(self).expect("a Config always serialises");
        annotate(&text)
    }

    /// Parse a complete configuration (as written by [`Config::to_toml`], e.g. `run.toml`).
    pub fn from_toml_str(text: &str) -> Result<Config> {
        let table: Table = text.parse().map_err(|e| anyhow!("invalid TOML: {e}"))?;
        let cfg: Config = Value::Table(table)
            .try_into()
            .map_err(|e| anyhow!("invalid configuration: {e}"))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Apply the keys of a user table over this configuration (see module doc).
    pub fn merge_table(&self, user: &Table) -> Result<Config> {
        let mut base = Value::try_from(self)?;
        merge_into(&mut base, user, "")?;
        let cfg: Config = base
            .try_into()
            .map_err(|e| anyhow!("invalid configuration: {e}"))?;
        Ok(cfg)
    }

    /// Apply one `key=value` override (`--set sph.skf=2`).
    pub fn set(&self, assignment: &str) -> Result<Config> {
        let (key, value) = assignment.split_once('=').ok_or_else(|| {
            anyhow!("--set {assignment:?}: expected key=value, e.g. --set sph.skf=2")
        })?;
        let key = key.trim();
        let value = value.trim();
        let parsed: Value = match format!("v = {value}").parse::<Table>() {
            Ok(t) => t["v"].clone(),
            Err(_) => Value::String(value.to_string()),
        };
        let mut table = Table::new();
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut cursor = &mut table;
        for part in parts {
            cursor = cursor
                .entry(part.to_string())
                .or_insert_with(|| Value::Table(Table::new()))
                .as_table_mut()
                .expect("just inserted a table");
        }
        cursor.insert(last.to_string(), parsed);
        self.merge_table(&table)
    }

    /// Check every value against what the code can run; the error names key, value and
    /// the allowed values.
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, value: String, allowed: &str| -> Result<()> {
            bail!("{key} = {value} is not allowed: {allowed}")
        };
        if !EXAMPLES.contains(&self.example.as_str()) {
            bad(
                "example",
                format!("{:?}", self.example),
                &format!("one of {EXAMPLES:?}"),
            )?;
        }
        if !PROFILES.contains(&self.profile.as_str()) {
            bad(
                "profile",
                format!("{:?}", self.profile),
                &format!("one of {PROFILES:?}"),
            )?;
        }
        let dim = crate::input::example_dim(&self.example);
        if self.geom.dim != dim {
            bad(
                "geom.dim",
                self.geom.dim.to_string(),
                &format!("the example {} is {dim}-dimensional", self.example),
            )?;
        }
        if self.geom.nsym > 2 || (self.geom.nsym != 0 && self.geom.dim != 1) {
            bad(
                "geom.nsym",
                self.geom.nsym.to_string(),
                "0 (none), 1 (axial) or 2 (central); non-zero only in 1D",
            )?;
        }
        let g = &self.geom;
        let nrp_ok = match self.example.as_str() {
            "shock-tube" => g.nrp >= 5 && g.nrp.is_multiple_of(5),
            other => g.nrp == crate::input::example_nrp(other),
        };
        if !nrp_ok {
            let allowed = match self.example.as_str() {
                "shock-tube" => "a positive multiple of 5".to_string(),
                other => format!("{} (fixed for {other})", crate::input::example_nrp(other)),
            };
            bad("geom.nrp", g.nrp.to_string(), &allowed)?;
        }
        if g.nrp > g.max_nrp {
            bad(
                "geom.nrp",
                g.nrp.to_string(),
                &format!("at most geom.max_nrp = {}", g.max_nrp),
            )?;
        }
        for (lo, hi, name) in [
            (g.x_mingeom, g.x_maxgeom, "x"),
            (g.y_mingeom, g.y_maxgeom, "y"),
            (g.z_mingeom, g.z_maxgeom, "z"),
        ] {
            if lo >= hi || !lo.is_finite() || !hi.is_finite() {
                bad(
                    &format!("geom.{name}_maxgeom"),
                    hi.to_string(),
                    &format!("finite and larger than geom.{name}_mingeom = {lo}"),
                )?;
            }
        }
        let s = &self.sph;
        if !(1..=4).contains(&s.skf) {
            bad(
                "sph.skf",
                s.skf.to_string(),
                "1 (cubic spline), 2 (Gauss), 3 (quintic), 4 (quartic)",
            )?;
        }
        if !(1..=2).contains(&s.part_approx) {
            bad(
                "sph.part_approx",
                s.part_approx.to_string(),
                "1 ((p_i+p_j)/(rho_i rho_j)) or 2 (p_i/rho_i^2 + p_j/rho_j^2)",
            )?;
        }
        if s.NNPS == 3 {
            bad("sph.NNPS", s.NNPS.to_string(), NNPS_3_NOT_BUILT)?;
        }
        if !(1..=2).contains(&s.NNPS) {
            bad(
                "sph.NNPS",
                s.NNPS.to_string(),
                "1 (direct search, the originals' order) or 2 (cell linked list, parallel)",
            )?;
        }
        if s.sle > 2 {
            bad(
                "sph.sle",
                s.sle.to_string(),
                "0 (fixed), 1 (h = sigma (m/rho)^(1/d)), 2 (dh/dt = h/d div v)",
            )?;
        }
        positive("sph.sle_sigma", s.sle_sigma)?;
        if !(0.0..=1.0).contains(&s.epsilon) {
            bad("sph.epsilon", num(s.epsilon), "0 <= epsilon <= 1")?;
        }
        finite("sph.g", s.g)?;
        nonneg("sph.alpha", s.alpha)?;
        nonneg("sph.beta", s.beta)?;
        nonneg("sph.heat_alpha", s.heat_alpha)?;
        nonneg("sph.heat_beta", s.heat_beta)?;
        if !(1..=3).contains(&s.boundary_force_approach) {
            bad(
                "sph.boundary_force_approach",
                s.boundary_force_approach.to_string(),
                "1 (Lennard-Jones), 2 (Monaghan & Kos 1999), 3 (Monaghan 2003)",
            )?;
        }
        positive("sph.rr0", s.rr0)?;
        positive("sph.n_1", s.n_1)?;
        positive("sph.n_2", s.n_2)?;
        if s.n_1 <= s.n_2 {
            bad(
                "sph.n_1",
                num(s.n_1),
                &format!("n_1 must be larger than sph.n_2 = {}", num(s.n_2)),
            )?;
        }
        nonneg("sph.dd", s.dd)?;
        if s.max_nia == 0 {
            bad("sph.max_nia", "0".into(), "a positive number of pairs")?;
        }
        if s.virtual_part && self.example != "shear-cavity" {
            bad(
                "sph.virtual_part",
                "true".into(),
                &format!(
                    "only the shear-cavity example has virtual particles, not {}",
                    self.example
                ),
            )?;
        }
        let t = &self.tip;
        if !(1..=3).contains(&t.ts_type) {
            bad(
                "tip.ts_type",
                t.ts_type.to_string(),
                "1 (fixed), 2 (Monaghan 1994), 3 (Monaghan & Kos 1999)",
            )?;
        }
        positive("tip.dt", t.dt)?;
        let f = &self.flp;
        let fluid = crate::input::example_fluid_type(&self.example);
        if f.fluid_type != fluid {
            bad(
                "flp.fluid_type",
                f.fluid_type.to_string(),
                &format!("the example {} uses fluid type {fluid}", self.example),
            )?;
        }
        if f.gamma <= 1.0 || !f.gamma.is_finite() {
            bad("flp.gamma", num(f.gamma), "a ratio of specific heats > 1")?;
        }
        positive("flp.c_art_water", f.c_art_water)?;
        let q = &self.quirks;
        one_of("quirks.layout", &q.layout, &["sphm", "liu"])?;
        one_of("quirks.art_heat_form", &q.art_heat_form, &["sphm", "liu"])?;
        one_of(
            "quirks.quintic_3d_norm",
            &q.quintic_3d_norm,
            &["sphm", "liu"],
        )?;
        if q.sphm_errors {
            if t.ts_type == 2 && !(s.visc_artificial && s.ext_force) {
                bail!(
                    "tip.ts_type = 2 needs sph.visc_artificial = true and sph.ext_force = true \
                     under quirks.sphm_errors (SPHM's single_step reads max_phi_ij and \
                     magnitude_ext_dvdt, which only those passes define); set \
                     quirks.sphm_errors = false to run it with the corrected code"
                );
            }
            if t.ts_type == 3 && !s.visc_artificial {
                bail!(
                    "tip.ts_type = 3 needs sph.visc_artificial = true under quirks.sphm_errors \
                     (SPHM reads an undefined max_phi_ij otherwise)"
                );
            }
            if s.ext_force && s.boundary_force_approach != 1 {
                bail!(
                    "sph.boundary_force_approach = {} cannot run under quirks.sphm_errors: \
                     SPHM's options 2 and 3 read geom.unit_normal and geom.virt_part_spac, \
                     which no SPHM example defines (and option 2 indexes with index_bp - tnp); \
                     allowed: 1, or quirks.sphm_errors = false for the repaired options",
                    s.boundary_force_approach
                );
            }
            if s.heat_artificial && s.virtual_part {
                bail!(
                    "sph.heat_artificial = true with sph.virtual_part = true cannot run under \
                     quirks.sphm_errors: SPHM's single_step adds art_heat (all particles) to \
                     int_dedt(irp) (real particles only), a size mismatch"
                );
            }
        }
        Ok(())
    }
}

/// A number as an error message shows it: as Rust prints it, except very large or very
/// small magnitudes, in exponent form (`1e308`, not 309 digits).
fn num(v: f64) -> String {
    let a = v.abs();
    if a.is_finite() && (a >= 1e16 || (a != 0.0 && a < 1e-5)) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if !(v > 0.0 && v.is_finite()) {
        bail!("{key} = {} is not allowed: a finite number > 0", num(v));
    }
    Ok(())
}

fn nonneg(key: &str, v: f64) -> Result<()> {
    if !(v >= 0.0 && v.is_finite()) {
        bail!("{key} = {} is not allowed: a finite number >= 0", num(v));
    }
    Ok(())
}

fn finite(key: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        bail!("{key} = {} is not allowed: a finite number", num(v));
    }
    Ok(())
}

fn one_of(key: &str, v: &str, allowed: &[&str]) -> Result<()> {
    if !allowed.contains(&v) {
        bail!("{key} = {v:?} is not allowed: one of {allowed:?}");
    }
    Ok(())
}

fn type_name(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a number",
        Value::Boolean(_) => "true or false",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// Merge `user` into `base`, refusing keys that `base` lacks and values of another type.
fn merge_into(base: &mut Value, user: &Table, prefix: &str) -> Result<()> {
    let base_table = base.as_table_mut().expect("merge_into takes a table");
    for (key, uval) in user {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        let Some(bval) = base_table.get_mut(key) else {
            let mut allowed: Vec<&String> = base_table.keys().collect();
            allowed.sort();
            let section = if prefix.is_empty() {
                "at the top level".to_string()
            } else {
                format!("in [{prefix}]")
            };
            bail!("unknown key `{path}`; allowed {section}: {allowed:?}");
        };
        match (bval, uval) {
            (Value::Table(_), Value::Table(ut)) => {
                let bval = base_table.get_mut(key).expect("present");
                merge_into(bval, ut, &path)?;
            }
            (Value::Table(_), other) => {
                bail!("`{path}` is a section; got {} ({other})", type_name(other));
            }
            (Value::Float(b), Value::Integer(i)) => *b = *i as f64,
            (b, u) if std::mem::discriminant(b) == std::mem::discriminant(u) => {
                *b = u.clone();
            }
            (b, u) => bail!("{path} = {u} is not allowed: expected {}", type_name(b)),
        }
    }
    Ok(())
}

/// Short descriptions appended as comments by [`Config::to_toml`].
const KEY_DOCS: &[(&str, &str)] = &[
    ("example", "shock-tube | shear-cavity | box-3d"),
    (
        "profile",
        "sphm | liu | corrected (the preset these values came from)",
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
        "skf",
        "kernel: 1 cubic spline, 2 Gauss, 3 quintic, 4 quartic",
    ),
    (
        "part_approx",
        "1: (p_i+p_j)/(rho_i rho_j), 2: p_i/rho_i^2 + p_j/rho_j^2",
    ),
    (
        "NNPS",
        "neighbour search: 1 direct (originals' order), 2 cell linked list (parallel)",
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
        "1 Lennard-Jones, 2 Monaghan & Kos, 3 Monaghan 2003",
    ),
    ("rr0", "Lennard-Jones cut-off distance"),
    ("n_1", "Lennard-Jones repulsive exponent"),
    ("n_2", "Lennard-Jones attractive exponent"),
    ("dd", "Lennard-Jones strength"),
    ("max_nia", "maximum number of interacting pairs"),
    ("nstart", "step number before the first step"),
    (
        "ts_type",
        "time step: 1 fixed, 2 Monaghan 1994, 3 Monaghan & Kos 1999",
    ),
    ("dt", "time step (first step when adaptive)"),
    ("max_nts", "number of time steps"),
    ("fluid_type", "1 ideal gas, 2 water (fixed by the example)"),
    ("gamma", "ratio of specific heats (p_gas)"),
    ("c_art_water", "sound speed of p_art_water"),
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

fn annotate(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        match KEY_DOCS.iter().find(|(k, _)| *k == key) {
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
