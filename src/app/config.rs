//! Ports no original routine: run configuration: SPHM's parameter scripts
//! (`shock_tube_parameters.m`, `shear_cavity_parameters.m`, `dam_collapse_parameters.m`)
//! and Liu & Liu's `param.inc`, as one TOML document.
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

use crate::app::key_docs::annotate;
use crate::paper::body::BodySpec;
use crate::parameters::{
    coded_enum, BoundaryForceApproach, Example, Flp, FluidType, Geom, Nnps, Nsym, Parameters,
    Quirks, Sle, Sph, Tip,
};
use crate::scheme::keys::{
    Eos, Extensions, FlpExt, SceneGeom, Setup, SphExt, ViscForm, WallParams, DEFAULT_TAIT_GAMMA,
};
use anyhow::{anyhow, bail, Result};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use toml::{Table, Value};

/// The complete, resolved configuration of one run: SPHM's groups and `[quirks]`, and
/// the keys of the methods the originals lack ([`Extensions`]). Its TOML text is
/// [`ConfigFile`]'s: the extensions' keys among SPHM's, where they have always been.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(from = "ConfigFile", into = "ConfigFile")]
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
    /// `geom.column_*`, `geom.tank_*`, `sph.shifting`, ..., `[walls]`, `[[body]]`.
    pub ext: Extensions,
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
    /// SPHM's parameters of this configuration: what the literal port reads.
    pub fn parameters(&self) -> Parameters {
        Parameters {
            example: self.example,
            geom: self.geom.clone(),
            sph: self.sph.clone(),
            tip: self.tip.clone(),
            flp: self.flp.clone(),
            quirks: self.quirks.clone(),
        }
    }

    /// The configuration of the run: SPHM's parameters and the extensions' keys.
    pub fn setup(&self) -> Setup {
        Setup {
            port: self.parameters(),
            ext: self.ext.clone(),
        }
    }
}

/// The TOML text of a [`Config`], as `run.toml` has always been written: SPHM's groups
/// with the extensions' keys among them (`geom.tank_rows` after SPHM's `geom` keys,
/// `sph.shifting` before `sph.rr0`, `flp.eos` after `flp.c_art_water`), `[walls]` and
/// `[[body]]` at the end. An extension key left out is at its default.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigFile {
    example: Example,
    profile: Profile,
    engine: EngineChoice,
    geom: GeomFile,
    sph: SphFile,
    tip: Tip,
    flp: FlpFile,
    quirks: Quirks,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    walls: Option<WallParams>,
    #[serde(default, rename = "body", skip_serializing_if = "Vec::is_empty")]
    bodies: Vec<BodySpec>,
}

/// `[geom]`: SPHM's keys, then the scenes' ([`SceneGeom`]).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GeomFile {
    dim: usize,
    nsym: Nsym,
    nrp: usize,
    max_nrp: usize,
    x_mingeom: f64,
    x_maxgeom: f64,
    y_mingeom: f64,
    y_maxgeom: f64,
    z_mingeom: f64,
    z_maxgeom: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    column_width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    column_height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tank_width: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tank_height: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    column_cells: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tank_rows: Option<usize>,
}

/// `[sph]`: SPHM's keys with the wider literature's ([`SphExt`]) before `rr0`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct SphFile {
    skf: crate::parameters::Skf,
    part_approx: crate::parameters::PartApprox,
    NNPS: Nnps,
    sle: Sle,
    sle_sigma: f64,
    sum_density: bool,
    normalized_density: bool,
    avg_velocity: bool,
    epsilon: f64,
    virtual_part: bool,
    visc: bool,
    ext_force: bool,
    gravity_force: bool,
    g: f64,
    visc_artificial: bool,
    alpha: f64,
    beta: f64,
    heat_artificial: bool,
    heat_alpha: f64,
    heat_beta: f64,
    boundary_force_approach: BoundaryForceApproach,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    visc_form: Option<ViscForm>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    shifting: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    transport_velocity: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kernel_correction: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    density_diffusion: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    hsml_factor: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mirror_ends: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    conductivity: Option<f64>,
    rr0: f64,
    n_1: f64,
    n_2: f64,
    dd: f64,
    max_nia: usize,
}

/// `[flp]`: SPHM's keys, then the Tait equation's ([`FlpExt`]).
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FlpFile {
    fluid_type: FluidType,
    gamma: f64,
    c_art_water: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    eos: Option<Eos>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tait_gamma: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    p_background: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    eta: Option<f64>,
}

impl ConfigFile {
    /// The text of `cfg`; `brief`: without the extensions' keys.
    pub fn of(cfg: &Config, brief: bool) -> Self {
        let some = |v| (!brief).then_some(v);
        let (g, s, f, x) = (&cfg.geom, &cfg.sph, &cfg.flp, &cfg.ext);
        ConfigFile {
            example: cfg.example,
            profile: cfg.profile,
            engine: cfg.engine,
            geom: GeomFile {
                dim: g.dim,
                nsym: g.nsym,
                nrp: g.nrp,
                max_nrp: g.max_nrp,
                x_mingeom: g.x_mingeom,
                x_maxgeom: g.x_maxgeom,
                y_mingeom: g.y_mingeom,
                y_maxgeom: g.y_maxgeom,
                z_mingeom: g.z_mingeom,
                z_maxgeom: g.z_maxgeom,
                column_width: some(x.geom.column_width),
                column_height: some(x.geom.column_height),
                tank_width: some(x.geom.tank_width),
                tank_height: some(x.geom.tank_height),
                column_cells: (!brief).then_some(x.geom.column_cells),
                tank_rows: (!brief).then_some(x.geom.tank_rows),
            },
            sph: SphFile {
                skf: s.skf,
                part_approx: s.part_approx,
                NNPS: s.NNPS,
                sle: s.sle,
                sle_sigma: s.sle_sigma,
                sum_density: s.sum_density,
                normalized_density: s.normalized_density,
                avg_velocity: s.avg_velocity,
                epsilon: s.epsilon,
                virtual_part: s.virtual_part,
                visc: s.visc,
                ext_force: s.ext_force,
                gravity_force: s.gravity_force,
                g: s.g,
                visc_artificial: s.visc_artificial,
                alpha: s.alpha,
                beta: s.beta,
                heat_artificial: s.heat_artificial,
                heat_alpha: s.heat_alpha,
                heat_beta: s.heat_beta,
                boundary_force_approach: s.boundary_force_approach,
                visc_form: (!brief).then_some(x.sph.visc_form),
                shifting: some(x.sph.shifting),
                transport_velocity: some(x.sph.transport_velocity),
                kernel_correction: (!brief).then_some(x.sph.kernel_correction),
                density_diffusion: some(x.sph.density_diffusion),
                hsml_factor: some(x.sph.hsml_factor),
                mirror_ends: (!brief).then_some(x.sph.mirror_ends),
                conductivity: some(x.sph.conductivity),
                rr0: s.rr0,
                n_1: s.n_1,
                n_2: s.n_2,
                dd: s.dd,
                max_nia: s.max_nia,
            },
            tip: cfg.tip.clone(),
            flp: FlpFile {
                fluid_type: f.fluid_type,
                gamma: f.gamma,
                c_art_water: f.c_art_water,
                eos: (!brief).then_some(x.flp.eos),
                tait_gamma: some(x.flp.tait_gamma),
                p_background: some(x.flp.p_background),
                eta: some(x.flp.eta),
            },
            quirks: cfg.quirks.clone(),
            walls: (!brief).then(|| x.walls.clone()),
            bodies: x.bodies.clone(),
        }
    }
}

impl From<Config> for ConfigFile {
    /// Every key.
    fn from(cfg: Config) -> Self {
        ConfigFile::of(&cfg, false)
    }
}

impl From<ConfigFile> for Config {
    fn from(c: ConfigFile) -> Self {
        let (g, s, f) = (c.geom, c.sph, c.flp);
        Config {
            example: c.example,
            profile: c.profile,
            engine: c.engine,
            geom: Geom {
                dim: g.dim,
                nsym: g.nsym,
                nrp: g.nrp,
                max_nrp: g.max_nrp,
                x_mingeom: g.x_mingeom,
                x_maxgeom: g.x_maxgeom,
                y_mingeom: g.y_mingeom,
                y_maxgeom: g.y_maxgeom,
                z_mingeom: g.z_mingeom,
                z_maxgeom: g.z_maxgeom,
            },
            sph: Sph {
                skf: s.skf,
                part_approx: s.part_approx,
                NNPS: s.NNPS,
                sle: s.sle,
                sle_sigma: s.sle_sigma,
                sum_density: s.sum_density,
                normalized_density: s.normalized_density,
                avg_velocity: s.avg_velocity,
                epsilon: s.epsilon,
                virtual_part: s.virtual_part,
                visc: s.visc,
                ext_force: s.ext_force,
                gravity_force: s.gravity_force,
                g: s.g,
                visc_artificial: s.visc_artificial,
                alpha: s.alpha,
                beta: s.beta,
                heat_artificial: s.heat_artificial,
                heat_alpha: s.heat_alpha,
                heat_beta: s.heat_beta,
                boundary_force_approach: s.boundary_force_approach,
                rr0: s.rr0,
                n_1: s.n_1,
                n_2: s.n_2,
                dd: s.dd,
                max_nia: s.max_nia,
            },
            tip: c.tip,
            flp: Flp {
                fluid_type: f.fluid_type,
                gamma: f.gamma,
                c_art_water: f.c_art_water,
            },
            quirks: c.quirks,
            ext: Extensions {
                geom: SceneGeom {
                    column_width: g.column_width.unwrap_or_default(),
                    column_height: g.column_height.unwrap_or_default(),
                    tank_width: g.tank_width.unwrap_or_default(),
                    tank_height: g.tank_height.unwrap_or_default(),
                    column_cells: g.column_cells.unwrap_or_default(),
                    tank_rows: g.tank_rows.unwrap_or_default(),
                },
                sph: SphExt {
                    visc_form: s.visc_form.unwrap_or_default(),
                    shifting: s.shifting.unwrap_or_default(),
                    transport_velocity: s.transport_velocity.unwrap_or_default(),
                    kernel_correction: s.kernel_correction.unwrap_or_default(),
                    density_diffusion: s.density_diffusion.unwrap_or_default(),
                    hsml_factor: s.hsml_factor.unwrap_or_default(),
                    mirror_ends: s.mirror_ends.unwrap_or_default(),
                    conductivity: s.conductivity.unwrap_or_default(),
                },
                flp: FlpExt {
                    eos: f.eos.unwrap_or_default(),
                    tait_gamma: f.tait_gamma.unwrap_or(DEFAULT_TAIT_GAMMA),
                    p_background: f.p_background.unwrap_or_default(),
                    eta: f.eta.unwrap_or(crate::viscosity::WATER_DYNAMIC_VISCOSITY),
                },
                walls: c.walls.unwrap_or_default(),
                bodies: c.bodies,
            },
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
    /// The resolved configuration as TOML text (`run.toml`, `sphm params`), each key
    /// followed by a comment; without the extensions' keys when the run uses none of them
    /// (then SPHM's groups and `[quirks]` alone).
    pub fn to_toml(&self) -> String {
        let file = ConfigFile::of(self, self.ext.is_unused());
        let text = toml::to_string(&file).expect("a Config always serialises");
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
