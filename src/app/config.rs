//! Run configuration: SPHM's parameter scripts (`shock_tube_parameters.m`,
//! `shear_cavity_parameters.m`, `dam_collapse_parameters.m`) and Liu & Liu's `param.inc`,
//! as one TOML document.
//!
//! Keys keep SPHM's names and groups (`geom.*`, `sph.*`, `tip.*`, `flp.*`), so that
//! `[sph] skf = 4` means what `sph.skf = 4;` means in SPHM. Every behaviour in which the
//! two originals (or SPHM and its paper) differ is one named switch in `[quirks]`; a
//! profile (`sphm`, `liu`, `corrected`) is nothing but a complete preset of all keys,
//! built in [`crate::app::profiles`].
//!
//! Loading goes: preset of (example, profile) → keys of a user TOML file → `--set`
//! overrides → [`Config::validate`]. A key that the preset does not have is an error that
//! lists the keys allowed in its section; a value of the wrong type or out of range is
//! an error that names the key, the value and what is allowed.

use crate::parameters::{
    coded_enum, value_text, BoundaryForceApproach, Example, Flp, FluidType, Geom, Nnps, Nsym,
    Parameters, Quirks, Sle, Sph, Tip, TsType,
};
use anyhow::{anyhow, bail, Result};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

/// The complete, resolved configuration of one run.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Built-in example: `shock-tube`, `shear-cavity`, `dam-collapse` or `box-3d`.
    pub example: Example,
    /// Preset the keys started from: `sphm`, `liu` or `corrected`.
    pub profile: Profile,
    /// What steps the run: `literal` (the port, the originals' arithmetic) or `fast`.
    pub engine: EngineChoice,
    pub geom: Geom,
    pub sph: Sph,
    pub tip: Tip,
    pub flp: Flp,
    pub quirks: Quirks,
    /// `[walls]`: the wall model (absent from older files: the originals' walls).
    #[serde(default)]
    pub walls: crate::walls::WallParams,
    /// `[[body]]`: floating rigid bodies (none unless given).
    #[serde(default, rename = "body", skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<crate::rigid_body::BodySpec>,
}

coded_enum! {
    /// A profile: a complete preset of every key (`crate::app::profiles`).
    pub enum Profile: "profile", String {
        /// SPHM as published.
        Sphm = "sphm".to_string() => "SPHM as published",
        /// Liu & Liu's Fortran as printed.
        Liu = "liu".to_string() => "Liu & Liu's Fortran as printed",
        /// SPHM's example parameters with every SPHM bug fixed.
        Corrected = "corrected".to_string() => "SPHM with its bugs fixed",
        /// Dummy walls and the methods that make the walled scenes accurate.
        Accurate = "accurate".to_string() => "ghost walls and accurate methods",
    }
}

coded_enum! {
    /// `engine`: what steps a run. The literal port is the reference; the fast engine
    /// (`crate::engine::fast`) is tested against it, and runs what it supports
    /// ([`crate::engine::fast::unsupported`]), the literal port the rest.
    pub enum EngineChoice: "engine", String {
        /// The literal port: the originals' arithmetic, bit for bit.
        Literal = "literal".to_string() => "the literal port, the originals' arithmetic",
        /// The fast engine: its own order of sums, fused passes, SIMD lanes.
        Fast = "fast".to_string() => "the fast engine, its own arithmetic",
    }
}

impl Config {
    /// What the SPH routines read of this configuration.
    pub fn parameters(&self) -> Parameters {
        Parameters {
            example: self.example,
            geom: self.geom.clone(),
            sph: self.sph.clone(),
            tip: self.tip.clone(),
            flp: self.flp.clone(),
            quirks: self.quirks.clone(),
            walls: self.walls.clone(),
            bodies: self.bodies.clone(),
        }
    }
}

/// The most steps of a run: the largest whole number TOML holds, so that `run.toml`
/// reads back (`tip.max_nts`, and a restart's last step).
pub const MAX_STEPS: usize = i64::MAX as usize;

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
        check_literals(text)?;
        let table: Table = text.parse().map_err(|e| anyhow!("invalid TOML: {e}"))?;
        let cfg: Config = Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| anyhow!(explain(&e.to_string())))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Apply the keys of a user table over this configuration (see module doc).
    pub fn merge_table(&self, user: &Table) -> Result<Config> {
        let mut base = Value::try_from(self)?;
        merge_into(&mut base, user, "")?;
        let cfg: Config = base
            .try_into()
            .map_err(|e: toml::de::Error| anyhow!(explain(&e.to_string())))?;
        Ok(cfg)
    }

    /// Apply one `key=value` override (`--set sph.skf=2`).
    pub fn set(&self, assignment: &str) -> Result<Config> {
        let (key, value) = assignment.split_once('=').ok_or_else(|| {
            anyhow!("--set {assignment:?}: expected key=value, e.g. --set sph.skf=2")
        })?;
        let key = key.trim();
        let value = value.trim();
        if let Some(problem) = literal_problem(value) {
            bail!("{key} = {value} is not allowed: {problem}");
        }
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
    /// the allowed values. (Unknown codes of a switch are refused when the configuration
    /// is read; see [`crate::parameters`].)
    pub fn validate(&self) -> Result<()> {
        let bad = |key: &str, value: String, allowed: &str| -> Result<()> {
            bail!("{key} = {value} is not allowed: {allowed}")
        };
        let dim = self.example.dim();
        if self.geom.dim != dim {
            bad(
                "geom.dim",
                self.geom.dim.to_string(),
                &format!("the example {} is {dim}-dimensional", self.example),
            )?;
        }
        if self.geom.nsym != Nsym::None && self.geom.dim != 1 {
            bad(
                "geom.nsym",
                self.geom.nsym.code().to_string(),
                "0 (none) beyond 1D; 1 (axial) and 2 (central) only in 1D",
            )?;
        }
        let g = &self.geom;
        let default_nrp = crate::examples::default_nrp(self.example);
        let tank_nrp = crate::walls::tank_nrp(crate::walls::tank_rows(g, dim), dim);
        let nrp_ok = match self.example {
            Example::ShockTube => g.nrp >= 5 && g.nrp.is_multiple_of(5),
            // (the cavity with dummy walls takes any n x n: crate::walls::check)
            Example::ShearCavity if crate::walls::uses_dummy(&self.parameters()) => true,
            // (the bodies take the fluid's place: the scene counts its particles)
            _ if !self.bodies.is_empty() => true,
            // (the water column's n x m, and a column_width that is not one: walls::check)
            Example::DamCollapse if self.geom.column_width != 0.0 => true,
            Example::HydrostaticTank | Example::HydrostaticTank3d => g.nrp == tank_nrp,
            _ => g.nrp == default_nrp,
        };
        if !nrp_ok {
            let allowed = match self.example {
                Example::ShockTube => "a positive multiple of 5".to_string(),
                Example::HydrostaticTank | Example::HydrostaticTank3d => format!(
                    "{tank_nrp}, the tank of geom.tank_rows = {} rows",
                    crate::walls::tank_rows(g, dim)
                ),
                other => format!("{default_nrp} (fixed for {other})"),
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
        crate::app::memory::check(self)?;
        for (lo, hi, name) in [
            (g.x_mingeom, g.x_maxgeom, "x"),
            (g.y_mingeom, g.y_maxgeom, "y"),
            (g.z_mingeom, g.z_maxgeom, "z"),
        ] {
            if lo >= hi || !lo.is_finite() || !hi.is_finite() {
                bad(
                    &format!("geom.{name}_maxgeom"),
                    value_text(hi),
                    &format!(
                        "finite and larger than geom.{name}_mingeom = {}",
                        value_text(lo)
                    ),
                )?;
            }
        }
        let s = &self.sph;
        positive("sph.sle_sigma", s.sle_sigma)?;
        if !(0.0..=1.0).contains(&s.epsilon) {
            bad("sph.epsilon", value_text(s.epsilon), "0 <= epsilon <= 1")?;
        }
        finite("sph.g", s.g)?;
        nonneg("sph.alpha", s.alpha)?;
        nonneg("sph.beta", s.beta)?;
        nonneg("sph.heat_alpha", s.heat_alpha)?;
        nonneg("sph.heat_beta", s.heat_beta)?;
        positive("sph.rr0", s.rr0)?;
        positive("sph.n_1", s.n_1)?;
        positive("sph.n_2", s.n_2)?;
        if s.n_1 <= s.n_2 {
            bad(
                "sph.n_1",
                value_text(s.n_1),
                &format!("n_1 must be larger than sph.n_2 = {}", value_text(s.n_2)),
            )?;
        }
        nonneg("sph.dd", s.dd)?;
        nonneg("sph.shifting", s.shifting)?;
        nonneg("sph.density_diffusion", s.density_diffusion)?;
        if s.density_diffusion > 0.0 && s.sum_density {
            bad(
                "sph.density_diffusion",
                value_text(s.density_diffusion),
                "0 with sph.sum_density = true: the diffusion is a term of the continuity \
                 equation (sph.sum_density = false)",
            )?;
        }
        if s.max_nia == 0 {
            bad("sph.max_nia", "0".into(), "a positive number of pairs")?;
        }
        crate::walls::check(&self.parameters()).map_err(|e| anyhow!(e))?;
        crate::walls::check_bodies(&self.parameters()).map_err(|e| anyhow!(e))?;
        let walled = crate::walls::builds_scene(&self.parameters());
        if s.virtual_part
            && !matches!(self.example, Example::ShearCavity | Example::DamCollapse)
            && !walled
        {
            bad(
                "sph.virtual_part",
                "true".into(),
                &format!(
                    "only the shear-cavity and dam-collapse examples have virtual particles, \
                     not {}",
                    self.example
                ),
            )?;
        }
        let t = &self.tip;
        if t.nstart != 0 {
            bad(
                "tip.nstart",
                t.nstart.to_string(),
                "0: a run starts at step 1 (SPHM's tip.nstart continued a run; here \
                 `sphm run --restart DIR` continues one, from its last saved step)",
            )?;
        }
        if t.max_nts > MAX_STEPS {
            bad(
                "tip.max_nts",
                t.max_nts.to_string(),
                &format!("at most {MAX_STEPS} steps"),
            )?;
        }
        positive("tip.dt", t.dt)?;
        let f = &self.flp;
        // (The dam collapse's water column is water; SPHM's own column a gas.)
        let fluid = if crate::walls::water_column(&self.parameters()) {
            FluidType::Water
        } else {
            self.example.fluid_type()
        };
        if f.fluid_type != fluid {
            bad(
                "flp.fluid_type",
                f.fluid_type.code().to_string(),
                &format!(
                    "the example {} uses fluid type {} ({})",
                    self.example,
                    fluid.code(),
                    fluid.describe()
                ),
            )?;
        }
        if f.gamma <= 1.0 || !f.gamma.is_finite() {
            bad(
                "flp.gamma",
                value_text(f.gamma),
                "a ratio of specific heats > 1",
            )?;
        }
        positive("flp.c_art_water", f.c_art_water)?;
        let q = &self.quirks;
        if q.sphm_errors {
            if t.ts_type == TsType::Monaghan1994 && !(s.visc_artificial && s.ext_force) {
                bail!(
                    "tip.ts_type = 2 needs sph.visc_artificial = true and sph.ext_force = true \
                     under quirks.sphm_errors (SPHM's single_step reads max_phi_ij and \
                     magnitude_ext_dvdt, which only those passes define); set \
                     quirks.sphm_errors = false to run it with the corrected code"
                );
            }
            if t.ts_type == TsType::MonaghanKos1999 && !s.visc_artificial {
                bail!(
                    "tip.ts_type = 3 needs sph.visc_artificial = true under quirks.sphm_errors \
                     (SPHM reads an undefined max_phi_ij otherwise)"
                );
            }
            if s.ext_force && s.boundary_force_approach != BoundaryForceApproach::LennardJones {
                bail!(
                    "sph.boundary_force_approach = {} cannot run under quirks.sphm_errors: \
                     SPHM's options 2 and 3 read geom.unit_normal and geom.virt_part_spac, \
                     which no SPHM example defines (and option 2 indexes with index_bp - tnp); \
                     allowed: 1, or quirks.sphm_errors = false for the repaired options",
                    s.boundary_force_approach.code()
                );
            }
            if s.sle == Sle::Evolved && s.virtual_part {
                bail!(
                    "sph.sle = 2 with sph.virtual_part = true cannot run under \
                     quirks.sphm_errors: SPHM's hsml_update allocates div_v for the real \
                     particles only and fails at the first pair with a virtual particle \
                     (Octave: div_v(1681): out of bound 1600)"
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
        let _ = Nnps::Direct;
        Ok(())
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if !(v > 0.0 && v.is_finite()) {
        bail!(
            "{key} = {} is not allowed: a finite number > 0",
            value_text(v)
        );
    }
    Ok(())
}

fn nonneg(key: &str, v: f64) -> Result<()> {
    if !(v >= 0.0 && v.is_finite()) {
        bail!(
            "{key} = {} is not allowed: a finite number >= 0",
            value_text(v)
        );
    }
    Ok(())
}

fn finite(key: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        bail!("{key} = {} is not allowed: a finite number", value_text(v));
    }
    Ok(())
}

/// What is wrong with a number as written, if anything: TOML reads 1e-400 as 0 and cannot
/// read 1e400 or 9223372036854775808 at all, so those are refused before it sees them.
pub fn literal_problem(literal: &str) -> Option<String> {
    let t = literal.trim().replace('_', "");
    let x = t.parse::<f64>().ok()?;
    let body = t.trim_start_matches(['+', '-']);
    let mantissa = body.split(['e', 'E']).next().unwrap_or("");
    if !mantissa.chars().all(|c| c.is_ascii_digit() || c == '.') {
        return None; // inf, nan: not numbers as written
    }
    let integer = body.chars().all(|c| c.is_ascii_digit());
    if integer && t.parse::<i64>().is_err() {
        return Some(format!(
            "a whole number of at most {} (the largest TOML holds)",
            i64::MAX
        ));
    }
    if x == 0.0 && mantissa.chars().any(|c| ('1'..='9').contains(&c)) {
        return Some(format!(
            "it underflows to 0 (the smallest positive double is {:e})",
            f64::from_bits(1)
        ));
    }
    if x.is_infinite() {
        return Some(format!(
            "it overflows (the largest finite double is {:e})",
            f64::MAX
        ));
    }
    None
}

/// [`literal_problem`] for every `key = value` line of a TOML text.
pub fn check_literals(text: &str) -> Result<()> {
    let mut section = String::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            section = format!("{}.", name.trim());
            continue;
        }
        if let Some((key, value)) = line.split_once('=') {
            if let Some(problem) = literal_problem(value) {
                bail!(
                    "{section}{} = {} is not allowed: {problem}",
                    key.trim(),
                    value.trim()
                );
            }
        }
    }
    Ok(())
}

/// A deserialisation error of the configuration in this program's words: "KEY = VALUE
/// is not allowed: WHAT IS", rather than serde's "invalid value: integer `-1`, expected
/// usize".
fn explain(serde_message: &str) -> String {
    let mut lines = serde_message.lines();
    let reason = lines.next().unwrap_or_default().trim();
    let key = serde_message
        .lines()
        .find_map(|l| l.trim().strip_prefix("in `")?.strip_suffix('`'))
        .unwrap_or("the configuration");
    if reason.contains("is not allowed") {
        return reason.to_string();
    }
    if let Some(v) = reason
        .strip_prefix("invalid value: integer `")
        .and_then(|r| r.split('`').next())
    {
        return format!("{key} = {v} is not allowed: a whole number >= 0");
    }
    format!("{key}: {reason}")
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
        if prefix.is_empty() && key == BODY_KEY {
            merge_bodies(base_table, uval)?;
            continue;
        }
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
        if path == "sph.NNPS" && uval.as_integer() == Some(3) {
            bail!("sph.NNPS = 3 is not allowed: {NNPS_3_NOT_BUILT}");
        }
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

/// The top-level key of the floating bodies, `[[body]]`.
const BODY_KEY: &str = "body";

/// `side = s` of a body: `width = height = s` (a square), and `depth = s` for a box
/// (a cube), the shape `table`'s or else `base`'s (the body it changes).
fn expand_side(table: &mut Table, base: Option<&Value>) -> Result<()> {
    if let Some(side) = table.remove("side") {
        if !matches!(side, Value::Float(_) | Value::Integer(_)) {
            bail!("body.side = {side} is not allowed: a number (m), the side of a square");
        }
        let shape = table
            .get("shape")
            .or_else(|| base.and_then(|b| b.get("shape")))
            .and_then(Value::as_str);
        if shape == Some("box") {
            table.insert("depth".into(), side.clone());
        }
        table.insert("width".into(), side.clone());
        table.insert("height".into(), side);
    }
    Ok(())
}

/// `[[body]]` of a user table: an array replaces the bodies; a table (`--set
/// body.density=500`) changes the first body's keys.
fn merge_bodies(base: &mut Table, uval: &Value) -> Result<()> {
    match uval {
        Value::Array(items) => {
            let mut bodies = Vec::new();
            for (k, item) in items.iter().enumerate() {
                let Value::Table(t) = item else {
                    bail!("body[{k}] = {item} is not allowed: a table ([[body]])");
                };
                let mut t = t.clone();
                expand_side(&mut t, None)?;
                bodies.push(Value::Table(t));
            }
            base.insert(BODY_KEY.into(), Value::Array(bodies));
        }
        Value::Table(t) => {
            let mut t = t.clone();
            let first = base
                .get_mut(BODY_KEY)
                .and_then(|b| b.as_array_mut())
                .and_then(|a| a.first_mut());
            expand_side(&mut t, first.as_deref())?;
            let Some(first) = first else {
                bail!(
                    "body.{} is not allowed: this configuration has no [[body]] (the \
                     floating-box example has one; add [[body]] tables in a TOML file)",
                    t.keys().next().map(String::as_str).unwrap_or("")
                );
            };
            merge_into(first, &t, "body")?;
        }
        other => bail!("body = {other} is not allowed: [[body]] tables"),
    }
    Ok(())
}

/// Short descriptions appended as comments by [`Config::to_toml`].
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
        "1 Lennard-Jones, 2 Monaghan & Kos, 3 Monaghan 2003, 4 radial (Monaghan & Kajtar 2009)",
    ),
    (
        "visc_form",
        "viscous term: 1 Eqs. (23)-(24) deviator, 2 Morris, Fox & Zhu 1997",
    ),
    (
        "eos",
        "water: 1 p = c^2 rho (Morris), 2 Tait Eq. (20) p = B((rho/rho0)^gamma - 1) + p_b",
    ),
    ("tait_gamma", "gamma of the Tait equation (1: linear)"),
    (
        "shifting",
        "particle shifting A of Sun et al. 2017 (0: off)",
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
        "hsml_factor",
        "h / dx of a scene built by walls.rs (0: the scene's own)",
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

fn annotate(text: &str) -> String {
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
