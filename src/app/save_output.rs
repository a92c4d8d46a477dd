//! Ports SPHM `utilities/save_output.m` and the history arrays that
//! `utilities/time_integration.m` fills for it (Liu & Liu have no counterpart: their
//! `output.f` writes text, see [`output`](crate::app::output)). No paper equation; SPHM paper
//! Sec. 1.2 lists `save_output` in the function hierarchy.
//!
//! SPHM's MAT-file of results: written as SPHM's `save_output` writes it, and read back.
//!
//! Inputs: the state after every step of a run (recorded as the run goes, in
//! [`HISTORY_FILE`] of the run directory). Output: `example_<sph.example>_max_nts_<N>.mat`
//! (MATLAB v7 format, elements not compressed: matrw's zlib pass costs 30 times the
//! write, e.g. 4.1 s instead of 0.14 s for 300 cavity steps, for half the size; MATLAB
//! and Octave load both alike), with SPHM's variables, shapes and column layout, for `nrp`
//! real particles, `dim` dimensions and steps 1..N:
//!
//! - `x_hist`, `v_hist`: `nrp x dim*N`; columns `dim*(k-1)+1 .. dim*k` hold step k;
//! - `p_hist`, `e_hist`, `rho_hist`: `nrp x N`; column k holds step k;
//! - `t_hist`: `N x 1`, the time after step k;
//! - `geom`: struct of the final state: `dim, nsym, nrp, nvp, tnp, part_type, x, v` (all
//!   `tnp` particles, as SPHM's `geom`), `part_spac` (shock tube), `rps, vps, x_bp, y_bp`
//!   (`z_bp` in 3D) when there are virtual particles.
//!
//! SPHM's `Driver_shocktube_profiles` and `Driver_shear_cavity_steady_state` load these
//! names. The reader [`SphmResults::read`] takes SPHM's own files (MATLAB R2022a,
//! compressed elements) and the files written here.

use crate::app::config::Config;
use crate::app::mat_reader::{read_mat, MatValue};
use crate::app::output_format::tmp_path;
use crate::parameters::Example;
use crate::particles::Particles;
use anyhow::{anyhow, bail, Context, Result};
use indexmap::IndexMap;
use matrw::{save_matfile_v7, MatFile, MatVariable, MatlabType, NumericArray};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The run directory's record of every step for the MAT-file (raw little-endian
/// doubles, one fixed-size record per step, appended as the run goes).
pub const HISTORY_FILE: &str = "mat_history.bin";

/// Whether the MAT-file's elements are zlib-compressed (see the module doc).
const COMPRESS: bool = false;

/// The history variables of SPHM's result file, in `save_output`'s order.
pub const HIST_VARS: [&str; 6] = ["x_hist", "v_hist", "p_hist", "e_hist", "rho_hist", "t_hist"];

/// SPHM's file name `example_<n>_max_nts_<N>.mat`.
pub fn mat_file_name(example_number: usize, max_nts: usize) -> String {
    format!("example_{example_number}_max_nts_{max_nts}.mat")
}

/// The contents of an SPHM result file; matrices column-major as in MATLAB.
#[derive(Clone, Debug, PartialEq)]
pub struct SphmResults {
    /// `geom.dim`.
    pub dim: usize,
    /// Rows of every history matrix: the real particles.
    pub nrp: usize,
    /// `nrp x dim*N`.
    pub x_hist: Vec<f64>,
    /// `nrp x dim*N`.
    pub v_hist: Vec<f64>,
    /// `nrp x N`.
    pub p_hist: Vec<f64>,
    /// `nrp x N`.
    pub e_hist: Vec<f64>,
    /// `nrp x N`.
    pub rho_hist: Vec<f64>,
    /// `N`.
    pub t_hist: Vec<f64>,
    /// The field names of `geom` (empty if the file has none).
    pub geom_fields: Vec<String>,
}

impl SphmResults {
    /// Number of steps N.
    pub fn steps(&self) -> usize {
        self.t_hist.len()
    }

    /// The fields of step `k` (1-based), named as the columns of the step CSV files
    /// (`x, v` in 1D; `x, y, vx, vy` in 2D; then `rho, p, e`).
    pub fn step_fields(&self, k: usize) -> Vec<(String, Vec<f64>)> {
        let n = self.nrp;
        let d = self.dim;
        let names = crate::app::output_format::header(d);
        let mut out = Vec::new();
        let col = |a: &[f64], c: usize| a[c * n..(c + 1) * n].to_vec();
        for a in 0..d {
            out.push((names[a].clone(), col(&self.x_hist, d * (k - 1) + a)));
        }
        for a in 0..d {
            out.push((names[d + a].clone(), col(&self.v_hist, d * (k - 1) + a)));
        }
        out.push(("rho".into(), col(&self.rho_hist, k - 1)));
        out.push(("p".into(), col(&self.p_hist, k - 1)));
        out.push(("e".into(), col(&self.e_hist, k - 1)));
        out
    }

    /// Read a MAT-file written by SPHM's `save_output` (or by [`write_mat`]).
    pub fn read(path: &Path) -> Result<SphmResults> {
        let bytes = fs::read(path)
            .with_context(|| format!("cannot read the MAT-file {}", path.display()))?;
        let mat = read_mat(&bytes)
            .with_context(|| format!("{} is not a readable MAT-file", path.display()))?;
        let get = |var: &str| -> Result<(Vec<usize>, Vec<f64>)> {
            match mat.get(var) {
                Some(MatValue::Numeric { dims, values }) => Ok((dims.clone(), values.clone())),
                None => bail!(
                    "{}: variable {var} is missing; an SPHM result file has {HIST_VARS:?} and geom",
                    path.display()
                ),
                Some(_) => bail!("{}: variable {var} is not a numeric matrix", path.display()),
            }
        };
        let (xd, x_hist) = get("x_hist")?;
        let (vd, v_hist) = get("v_hist")?;
        let (pd, p_hist) = get("p_hist")?;
        let (ed, e_hist) = get("e_hist")?;
        let (rd, rho_hist) = get("rho_hist")?;
        let (_, t_hist) = get("t_hist")?;
        let steps = t_hist.len();
        let (geom_fields, geom_dim) = match mat.get("geom") {
            Some(MatValue::Struct(fields)) => (
                fields.iter().map(|(f, _)| f.clone()).collect(),
                fields
                    .iter()
                    .find(|(f, _)| f == "dim")
                    .and_then(|(_, v)| v.scalar()),
            ),
            _ => (Vec::new(), None),
        };
        let nrp = pd.first().copied().unwrap_or(0);
        let dim = match geom_dim {
            Some(d) if [1.0, 2.0, 3.0].contains(&d) => d as usize,
            Some(d) => bail!("{}: geom.dim = {d}, not 1, 2 or 3", path.display()),
            None if steps > 0 => xd.get(1).copied().unwrap_or(0) / steps,
            None => 1,
        };
        let expect = |var: &str, got: &[usize], cols: usize| -> Result<()> {
            if got != [nrp, cols] {
                bail!(
                    "{}: {var} is {got:?}, expected [{nrp}, {cols}] for {steps} steps \
                     (t_hist) in {dim} dimensions",
                    path.display()
                );
            }
            Ok(())
        };
        expect("x_hist", &xd, dim * steps)?;
        expect("v_hist", &vd, dim * steps)?;
        expect("p_hist", &pd, steps)?;
        expect("e_hist", &ed, steps)?;
        expect("rho_hist", &rd, steps)?;
        Ok(SphmResults {
            dim,
            nrp,
            x_hist,
            v_hist,
            p_hist,
            e_hist,
            rho_hist,
            t_hist,
            geom_fields,
        })
    }
}

/// Length in doubles of one history record: step, t, x, v, p, e, rho.
fn record_len(dim: usize, nrp: usize) -> usize {
    2 + 2 * dim * nrp + 3 * nrp
}

/// The per-step record behind the MAT-file (see [`HISTORY_FILE`]).
pub struct History {
    path: PathBuf,
    dim: usize,
    nrp: usize,
    file: fs::File,
    buf: Vec<u8>,
}

impl History {
    /// Start an empty history in `dir`.
    pub fn create(dir: &Path, dim: usize, nrp: usize) -> Result<History> {
        let path = dir.join(HISTORY_FILE);
        let file =
            fs::File::create(&path).with_context(|| format!("cannot create {}", path.display()))?;
        Ok(History {
            path,
            dim,
            nrp,
            file,
            buf: Vec::new(),
        })
    }

    /// Continue the history in `dir` after step `its`: records after `its` (and a
    /// partial last record of a killed run) are dropped. Fails when the history does not
    /// hold every step `first..=its`.
    pub fn resume(dir: &Path, dim: usize, nrp: usize, first: usize, its: usize) -> Result<History> {
        let path = dir.join(HISTORY_FILE);
        let bytes = fs::read(&path).with_context(|| {
            format!(
                "cannot read {}: the MAT-file history of this run is missing \
                 (was it run with --format mat?)",
                path.display()
            )
        })?;
        let rec = 8 * record_len(dim, nrp);
        let keep = its + 1 - first;
        let have = bytes.len() / rec;
        if have < keep {
            bail!(
                "{} holds {have} steps, the restart needs steps {first}..={its}",
                path.display()
            );
        }
        for k in 0..keep {
            let step = f64::from_le_bytes(bytes[k * rec..k * rec + 8].try_into().expect("8"));
            if step as usize != first + k {
                bail!(
                    "{}: record {k} is step {step}, expected {}",
                    path.display(),
                    first + k
                );
            }
        }
        let file = fs::OpenOptions::new()
            .write(true)
            .open(&path)
            .with_context(|| format!("cannot open {}", path.display()))?;
        file.set_len((keep * rec) as u64)?;
        let mut h = History {
            path,
            dim,
            nrp,
            file,
            buf: Vec::new(),
        };
        use std::io::Seek;
        h.file.seek(std::io::SeekFrom::End(0))?;
        Ok(h)
    }

    /// Append the real particles after step `its` (one write of one whole record).
    pub fn append<const D: usize>(&mut self, p: &Particles<D>, its: usize, t: f64) -> Result<()> {
        let n = self.nrp;
        self.buf.clear();
        let mut put = |v: f64| self.buf.extend_from_slice(&v.to_le_bytes());
        put(its as f64);
        put(t);
        for a in [&p.x, &p.v] {
            for d in 0..self.dim {
                for i in 0..n {
                    put(a[i][d]);
                }
            }
        }
        for a in [&p.p, &p.e, &p.rho] {
            for i in 0..n {
                put(a[i]);
            }
        }
        self.file
            .write_all(&self.buf)
            .with_context(|| format!("cannot write {}", self.path.display()))?;
        Ok(())
    }

    /// Push the appended records to the file system.
    pub fn flush(&mut self) -> Result<()> {
        self.file.flush()?;
        Ok(())
    }

    /// The recorded steps as SPHM's history matrices.
    pub fn read(dir: &Path, dim: usize, nrp: usize) -> Result<SphmResults> {
        let path = dir.join(HISTORY_FILE);
        let bytes = fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let len = record_len(dim, nrp);
        let vals: Vec<f64> = bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        let steps = vals.len() / len;
        let mut r = SphmResults {
            dim,
            nrp,
            x_hist: Vec::with_capacity(steps * dim * nrp),
            v_hist: Vec::with_capacity(steps * dim * nrp),
            p_hist: Vec::with_capacity(steps * nrp),
            e_hist: Vec::with_capacity(steps * nrp),
            rho_hist: Vec::with_capacity(steps * nrp),
            t_hist: Vec::with_capacity(steps),
            geom_fields: Vec::new(),
        };
        for rec in vals.chunks_exact(len) {
            r.t_hist.push(rec[1]);
            let mut o = 2;
            let dn = dim * nrp;
            r.x_hist.extend_from_slice(&rec[o..o + dn]);
            o += dn;
            r.v_hist.extend_from_slice(&rec[o..o + dn]);
            o += dn;
            r.p_hist.extend_from_slice(&rec[o..o + nrp]);
            o += nrp;
            r.e_hist.extend_from_slice(&rec[o..o + nrp]);
            o += nrp;
            r.rho_hist.extend_from_slice(&rec[o..o + nrp]);
        }
        Ok(r)
    }
}

/// A `rows x cols` double matrix from column-major values.
fn matrix(rows: usize, cols: usize, values: Vec<f64>) -> Result<MatVariable> {
    let a = NumericArray::new(vec![rows, cols], MatlabType::F64(values), None)
        .map_err(|e| anyhow!("cannot build a {rows}x{cols} matrix: {e:?}"))?;
    Ok(MatVariable::NumericArray(a))
}

/// Column `d` of rows of D numbers.
fn column<const D: usize>(a: &[[f64; D]], d: usize) -> Vec<f64> {
    a.iter().map(|r| r[d]).collect()
}

/// SPHM's `geom` struct of the state `p`.
fn geom_struct<const D: usize>(cfg: &Config, p: &Particles<D>) -> Result<MatVariable> {
    let tnp = p.tnp();
    let dim = D;
    let mut g: IndexMap<String, MatVariable> = IndexMap::new();
    g.insert("dim".into(), MatVariable::from(dim as f64));
    g.insert(
        "nsym".into(),
        MatVariable::from(cfg.geom.nsym.code() as f64),
    );
    g.insert("nrp".into(), MatVariable::from(p.nrp as f64));
    g.insert("nvp".into(), MatVariable::from(p.nvp as f64));
    g.insert("tnp".into(), MatVariable::from(tnp as f64));
    if cfg.example == Example::ShockTube {
        // SPHM shock_tube.m: geom.part_spac = tube_length/80 (the right-side spacing).
        let n_right = p.nrp * crate::examples::shock_tube::N_RIGHT
            / (crate::examples::shock_tube::N_LEFT + crate::examples::shock_tube::N_RIGHT);
        g.insert(
            "part_spac".into(),
            MatVariable::from(crate::examples::shock_tube::TUBE_LENGTH / n_right as f64),
        );
    }
    let part_type: Vec<f64> = p.part_type.iter().map(|&t| t as f64).collect();
    g.insert("part_type".into(), matrix(tnp, 1, part_type)?);
    let flat = |a: &[[f64; D]]| -> Vec<f64> { (0..dim).flat_map(|d| column(a, d)).collect() };
    g.insert("x".into(), matrix(tnp, dim, flat(&p.x))?);
    g.insert("v".into(), matrix(tnp, dim, flat(&p.v))?);
    if p.nvp > 0 {
        g.insert("vps".into(), MatVariable::from(p.virt_part_spac));
        // SPHM shear_cavity_virtual_part.m: geom.vps = geom.rps/2;
        // dam_collapse_virtual_part.m: geom.vps = geom.rps/4.
        // The water column (walls.rs): rps = dx.
        let rps = match cfg.example {
            Example::DamCollapse if cfg.ext.geom.column_width > 0.0 => {
                cfg.ext.geom.column_width / cfg.ext.geom.column_cells as f64
            }
            Example::DamCollapse => {
                crate::dam_collapse_virtual_part::RPS_OVER_VPS * p.virt_part_spac
            }
            _ => 2.0 * p.virt_part_spac,
        };
        g.insert("rps".into(), MatVariable::from(rps));
        for (d, name) in ["x_bp", "y_bp", "z_bp"].iter().enumerate().take(dim) {
            let bp: Vec<f64> = (p.nrp..tnp).map(|i| p.x[i][d]).collect();
            g.insert(name.to_string(), matrix(p.nvp, 1, bp)?);
        }
    }
    Ok(MatVariable::Structure(matrw::Structure::new(g)))
}

/// Write `r` and the final state `p` to `path` as SPHM's `save_output` does
/// (MATLAB v7 format, uncompressed), atomically; the file is read back before it replaces
/// anything.
pub fn write_mat<const D: usize>(
    path: &Path,
    cfg: &Config,
    r: &SphmResults,
    p: &Particles<D>,
) -> Result<()> {
    let n = r.steps();
    let mut mf = MatFile::new();
    mf.insert("x_hist", matrix(r.nrp, r.dim * n, r.x_hist.clone())?);
    mf.insert("v_hist", matrix(r.nrp, r.dim * n, r.v_hist.clone())?);
    mf.insert("p_hist", matrix(r.nrp, n, r.p_hist.clone())?);
    mf.insert("e_hist", matrix(r.nrp, n, r.e_hist.clone())?);
    mf.insert("rho_hist", matrix(r.nrp, n, r.rho_hist.clone())?);
    mf.insert("t_hist", matrix(n, 1, r.t_hist.clone())?);
    mf.insert("geom", geom_struct(cfg, p)?);
    // matrw writes to a path and does not report write errors: write the temporary file,
    // read it back, and only then rename it into place.
    let tmp = tmp_path(path);
    let name = tmp
        .to_str()
        .ok_or_else(|| anyhow!("{}: the path is not valid UTF-8", tmp.display()))?;
    save_matfile_v7(name, mf, COMPRESS)
        .map_err(|e| anyhow!("cannot write {}: {e:?}", tmp.display()))?;
    let back = SphmResults::read(&tmp);
    let exact = matches!(&back, Ok(b) if b.t_hist == r.t_hist && b.x_hist == r.x_hist
        && b.v_hist == r.v_hist && b.rho_hist == r.rho_hist);
    if !exact {
        let _ = fs::remove_file(&tmp);
        bail!(
            "{}: the MAT-file did not read back exactly ({:?}); nothing was replaced",
            path.display(),
            back.err()
        );
    }
    fs::rename(&tmp, path).with_context(|| format!("cannot move into {}", path.display()))?;
    Ok(())
}
