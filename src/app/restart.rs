//! Ports what SPHM offers with `tip.nstart` (`Driver_SPHM.m`, `time_integration.m`) and
//! Liu & Liu's "run more time steps?" prompt (`sph.f`, `time_integration.f`'s `nstart`).
//! SPHM's quirk: `time_integration.m` starts from `time = tip.nstart`, a step count, not
//! a time; the restart here resumes the true simulated time. No paper equation.
//!
//! Restart data: everything the next step reads, saved with every saved step, so that a
//! run continued from a directory equals the uninterrupted run bit for bit.
//!
//! Input: a [`Simulation`] after a step. Output: `restart.bin` in the run directory,
//! written atomically: a magic line naming the format's version, a checksum of the rest,
//! then one [`RestartData`] in `postcard`'s encoding (serde): every particle (real and virtual) at
//! full precision, the rates of the last step that the next step's half-step predictor
//! reads (`tip.dvdt`, `tip.dedt`, `tip.drhodt`, `tip.avg_v`, the floating bodies' loads), `its`, `time`, `dt`, the
//! output settings (formats, save interval) and the configuration the run was made with.
//!
//! Reading trusts nothing: the file is decoded by serde (a damaged length cannot make it
//! allocate what it claims), every array's length is checked against the counts, and the
//! counts, dimension, example and profile against the directory's `run.toml`, whose keys
//! must be those the run was made with (but `tip.max_nts`, which a restart extends).

use crate::app::config::Config;
use crate::app::output::write_atomic_bytes;
use crate::app::simulation::{SavedRates, Simulation};
use crate::particles::Particles;
use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File name of the restart data in a run directory.
pub const RESTART_FILE: &str = "restart.bin";

/// First bytes of a restart file: its format, version 3 (postcard, with the bodies'
/// loads). Version 1 was a hand-written little-endian layout, version 2 the same
/// postcard data without the bodies' loads.
const MAGIC: &[u8; 16] = b"sphm restart v3\n";
const MAGIC_V1: &[u8; 16] = b"sphm restart v1\n";
const MAGIC_V2: &[u8; 16] = b"sphm restart v2\n";

/// Output settings a restart continues with.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputSettings {
    /// Bit set of [`crate::app::output::Format`]s.
    pub formats: u64,
    pub save_every: usize,
}

/// Every field of the particles, vectors as flat rows of `dim` numbers.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FlatParticles {
    pub nrp: usize,
    pub nvp: usize,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub mass: Vec<f64>,
    pub rho: Vec<f64>,
    pub p: Vec<f64>,
    pub c: Vec<f64>,
    pub e: Vec<f64>,
    pub hsml: Vec<f64>,
    pub part_type: Vec<i32>,
    pub unit_normal: Vec<f64>,
    pub virt_part_spac: f64,
}

/// Rows of D numbers from a flat array.
fn rows<const D: usize>(flat: &[f64]) -> Vec<[f64; D]> {
    flat.chunks_exact(D)
        .map(|c| std::array::from_fn(|d| c[d]))
        .collect()
}

/// What a restart file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RestartData {
    pub its: usize,
    pub time: f64,
    pub dt: f64,
    /// `geom.dim`.
    pub dim: usize,
    /// The particles, vectors flat (row by row).
    pub parts: FlatParticles,
    pub rates: SavedRates,
    pub output: OutputSettings,
    /// The configuration the run was made with, as `run.toml` holds it.
    pub config: String,
}

/// The 64-bit FNV-1a hash of `bytes` (Fowler, Noll & Vo): the checksum after the magic
/// line, which any damage to the data changes (with probability 1 - 2^-64).
fn fnv1a(bytes: &[u8]) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// Write the restart data of `sim` into `dir` (atomically).
pub fn save_restart<const D: usize>(
    dir: &Path,
    sim: &Simulation<D>,
    output: &OutputSettings,
) -> Result<()> {
    let p = &sim.parts;
    let data = RestartData {
        its: sim.its,
        time: sim.time,
        dt: sim.dt,
        dim: D,
        parts: FlatParticles {
            nrp: p.nrp,
            nvp: p.nvp,
            x: p.x.as_flattened().to_vec(),
            v: p.v.as_flattened().to_vec(),
            mass: p.mass.clone(),
            rho: p.rho.clone(),
            p: p.p.clone(),
            c: p.c.clone(),
            e: p.e.clone(),
            hsml: p.hsml.clone(),
            part_type: p.part_type.clone(),
            unit_normal: p.unit_normal.as_flattened().to_vec(),
            virt_part_spac: p.virt_part_spac,
        },
        rates: sim.saved_rates(),
        output: output.clone(),
        config: sim.config_toml().to_string(),
    };
    let body = postcard::to_stdvec(&data).context("cannot encode the restart data")?;
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(&fnv1a(&body).to_le_bytes());
    bytes.extend(body);
    write_atomic_bytes(&dir.join(RESTART_FILE), &bytes)
}

/// Read the restart data of `dir`.
pub fn load_restart(dir: &Path) -> Result<RestartData> {
    let path = dir.join(RESTART_FILE);
    let bytes = std::fs::read(&path).with_context(|| {
        format!(
            "cannot read {}: {} is not a run directory of this version (no restart data)",
            path.display(),
            dir.display()
        )
    })?;
    decode(&bytes).with_context(|| format!("{} is not valid restart data", path.display()))
}

fn decode(bytes: &[u8]) -> Result<RestartData> {
    for (old, version) in [(MAGIC_V1, 1), (MAGIC_V2, 2)] {
        if bytes.starts_with(old) {
            bail!(
                "it is in the format of an older sphm (version {version}), which this one does \
                 not read; run the case again"
            );
        }
    }
    let Some(rest) = bytes.strip_prefix(MAGIC) else {
        bail!(
            "it does not start with {:?}",
            String::from_utf8_lossy(MAGIC).trim_end()
        );
    };
    let Some((sum, body)) = rest.split_first_chunk::<8>() else {
        bail!("it ends after its first line");
    };
    if u64::from_le_bytes(*sum) != fnv1a(body) {
        bail!("it is damaged: its checksum does not match its contents");
    }
    let (data, rest): (RestartData, &[u8]) =
        postcard::take_from_bytes(body).map_err(|e| anyhow!("it cannot be decoded ({e})"))?;
    if !rest.is_empty() {
        bail!("{} bytes follow the end of the data", rest.len());
    }
    data.check_lengths()?;
    Ok(data)
}

impl RestartData {
    /// Every array as long as the counts say.
    fn check_lengths(&self) -> Result<()> {
        let (dim, p) = (self.dim, &self.parts);
        if !(1..=3).contains(&dim) {
            bail!("its dimension is {dim}, not 1, 2 or 3");
        }
        let tnp = p
            .nrp
            .checked_add(p.nvp)
            .ok_or_else(|| anyhow!("its particle counts overflow"))?;
        let vectors = [
            ("x", &p.x, tnp),
            ("v", &p.v, tnp),
            ("unit_normal", &p.unit_normal, p.nvp),
        ];
        for (name, a, rows) in vectors {
            if Some(a.len()) != rows.checked_mul(dim) {
                bail!(
                    "{name} has {} numbers, {rows} particles x {dim} need {}",
                    a.len(),
                    rows * dim
                );
            }
        }
        let scalars = [
            ("mass", &p.mass),
            ("rho", &p.rho),
            ("p", &p.p),
            ("c", &p.c),
            ("e", &p.e),
            ("hsml", &p.hsml),
        ];
        for (name, a) in scalars {
            if a.len() != tnp {
                bail!(
                    "{name} has {} values, {tnp} particles need as many",
                    a.len()
                );
            }
        }
        if p.part_type.len() != tnp {
            bail!(
                "part_type has {} values for {tnp} particles",
                p.part_type.len()
            );
        }
        let r = &self.rates;
        // (The state before step 1, saved by a run of no steps, has no rates yet: step 1
        // does not read them.)
        let before_any_step = self.its == 0 && r.dvdt.is_empty() && r.dedt.is_empty();
        if !before_any_step && (r.dvdt.len() != p.nrp * dim || r.dedt.len() != p.nrp) {
            bail!(
                "the rates tip.dvdt, tip.dedt have {} and {} values, {} real particles in {dim}D \
                 need {} and {}",
                r.dvdt.len(),
                r.dedt.len(),
                p.nrp,
                p.nrp * dim,
                p.nrp
            );
        }
        Ok(())
    }

    /// The simulation this data continues, under `cfg` (the directory's `run.toml`).
    pub fn into_simulation<const D: usize>(self, cfg: &Config) -> Result<Simulation<D>> {
        if self.dim != cfg.geom.dim || self.dim != D {
            bail!(
                "the restart data is {}-dimensional, run.toml says geom.dim = {}",
                self.dim,
                cfg.geom.dim
            );
        }
        let made = Config::from_toml_str(&self.config)
            .context("the configuration kept in the restart data")?;
        let changed = changed_keys(&made, cfg);
        if !changed.is_empty() {
            bail!(
                "run.toml differs from the configuration the run was made with in {}: a restart \
                 continues the same run (only tip.max_nts, which --steps sets, may change); \
                 start a new run for other values",
                changed.join(", ")
            );
        }
        let nrp = self.parts.nrp;
        // (Floating bodies take the place of fluid: their scene counts its particles.)
        let want = if cfg.ext.bodies.is_empty() {
            cfg.geom.nrp
        } else {
            crate::scheme::step::initial_state::<D>(&cfg.setup()).nrp
        };
        if nrp != want {
            bail!(
                "the restart data has {nrp} real particles, run.toml says geom.nrp = {}",
                cfg.geom.nrp
            );
        }
        let expect_nvp = Simulation::<D>::new(cfg)?.parts.nvp;
        if self.parts.nvp != expect_nvp {
            bail!(
                "the restart data has {} virtual particles, the configuration makes {expect_nvp}",
                self.parts.nvp
            );
        }
        if self.its > 0 && !cfg.sph.sum_density && self.rates.drhodt.len() < nrp {
            bail!(
                "the restart data's tip.drhodt has {} values, the next step reads {nrp}",
                self.rates.drhodt.len()
            );
        }
        let loads = self.rates.bodies.len();
        let width = crate::app::simulation::body_load_width::<D>();
        if loads != 0 && loads != width * cfg.ext.bodies.len() {
            bail!(
                "the restart data has {loads} numbers of the bodies' loads, the {} bodies of \
                 run.toml need {} ({})",
                cfg.ext.bodies.len(),
                width * cfg.ext.bodies.len(),
                if D == 3 {
                    "force x, y, z and torque x, y, z each"
                } else {
                    "force x, y and torque each"
                }
            );
        }
        let f = self.parts;
        let parts = Particles::<D> {
            nrp: f.nrp,
            nvp: f.nvp,
            x: rows(&f.x),
            v: rows(&f.v),
            mass: f.mass,
            rho: f.rho,
            p: f.p,
            c: f.c,
            e: f.e,
            hsml: f.hsml,
            part_type: f.part_type,
            unit_normal: rows(&f.unit_normal),
            virt_part_spac: f.virt_part_spac,
        };
        let mut sim = Simulation::from_particles(cfg, parts);
        sim.its = self.its;
        sim.time = self.time;
        sim.dt = self.dt;
        sim.restore_rates(self.rates);
        sim.rebase_scene();
        Ok(sim)
    }
}

/// The keys in which `b` differs from `a` (but `tip.max_nts`), as `section.key`.
fn changed_keys(a: &Config, b: &Config) -> Vec<String> {
    let (Ok(ta), Ok(tb)) = (toml::Table::try_from(a), toml::Table::try_from(b)) else {
        return vec!["(the configuration)".into()];
    };
    let mut out = Vec::new();
    for (section, va) in &ta {
        let vb = tb.get(section);
        match (va, vb) {
            (toml::Value::Table(sa), Some(toml::Value::Table(sb))) => {
                for (key, x) in sa {
                    if section == "tip" && key == "max_nts" {
                        continue;
                    }
                    if sb.get(key) != Some(x) {
                        out.push(format!("{section}.{key}"));
                    }
                }
            }
            (x, Some(y)) if x == y => {}
            _ => out.push(section.clone()),
        }
    }
    out
}
