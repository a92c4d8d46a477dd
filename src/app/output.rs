//! Ports the role of Liu & Liu `output.f` (subroutine `output`) and SPHM
//! `utilities/save_output.m` (MAT-file output is a separate format). A run directory
//! holds:
//!
//! Output of a run, in a form anyone can diff against the originals.
//!
//! - `step_NNNNN.csv`: the real particles after step NNNNN, in the originals' order,
//!   header `x,v,rho,p,e,hsml` (1D), `x,y,vx,vy,rho,p,e,hsml` (2D) or
//!   `x,y,z,vx,vy,vz,rho,p,e,hsml` (3D);
//! - `time.csv`: `step,t,dt` of every saved step;
//! - `bodies.csv` (with `[[body]]`): `step,t,body,x,y,angle,vx,vy,omega` of each floating
//!   body at every saved step (body 1-based, the centre of mass in m, the angle in
//!   degrees, omega in rad/s; V and omega half a step behind x and the angle, as the
//!   leap-frog keeps them);
//! - `run.toml`: the resolved configuration;
//! - `restart.bin`: the restart data of the last saved step ([`restart`](crate::app::restart));
//! - with `--format mat`: SPHM's `example_<n>_max_nts_<N>.mat` and its per-step record
//!   `mat_history.bin` ([`save_output`](crate::app::save_output));
//! - with `--format vtk`: `step_NNNNN.vtu` and `run.pvd` ([`vtk_output`](crate::app::vtk_output)).
//!
//! Numbers are printed in the shortest form that reads back to the same double
//! (round trip), so the files are exact.

use crate::app::config::Config;
pub use crate::app::output_format::{fmt_f64, header, tmp_path, Shortest};
use crate::app::restart_check::{check_bodies_csv, check_time_csv, RestartPoint};
use crate::app::save_output::{mat_file_name, write_mat, History};
use crate::app::step_writer::StepWriter;
use crate::particles::Particles;
use anyhow::{Context, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The step file's text of the real particles of `p` (each number as [`fmt_f64`] writes
/// it, straight into the text: a run with a file a step writes millions of them).
pub fn step_csv<const D: usize>(p: &Particles<D>) -> String {
    let mut s = header(D).join(",");
    s.push('\n');
    s.reserve(p.nrp * (2 * D + 4) * 24);
    let mut buf = Shortest::default();
    let mut put = |s: &mut String, v: f64, last: bool| {
        if v.is_finite() {
            s.push_str(buf.format_finite(v));
        } else {
            s.push_str(&fmt_f64(v));
        }
        s.push(if last { '\n' } else { ',' });
    };
    for i in 0..p.nrp {
        for d in 0..D {
            put(&mut s, p.x[i][d], false);
        }
        for d in 0..D {
            put(&mut s, p.v[i][d], false);
        }
        put(&mut s, p.rho[i], false);
        put(&mut s, p.p[i], false);
        put(&mut s, p.e[i], false);
        put(&mut s, p.hsml[i], true);
    }
    s
}

/// Write `text` to `path` atomically: a temporary file in the same folder, then rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<()> {
    write_atomic_bytes(path, text.as_bytes())
}

/// Write `bytes` to `path` atomically: a reader (or a run killed at any moment) sees
/// either the old file or the complete new one, never a half-written file.
pub fn write_atomic_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = tmp_path(path);
    let written = fs::write(&tmp, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
        .and_then(|_| {
            fs::rename(&tmp, path).with_context(|| format!("cannot move into {}", path.display()))
        });
    if written.is_err() {
        // (A full disk leaves no half-written temporary file behind.)
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// Path of the file of step `its`.
pub fn step_path(dir: &Path, its: usize) -> PathBuf {
    dir.join(format!("step_{its:05}.csv"))
}

/// One output format of `sphm run --format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `step_NNNNN.csv` of the real particles (the default).
    Csv,
    /// SPHM's `example_<n>_max_nts_<N>.mat` ([`save_output`](crate::app::save_output)).
    Mat,
    /// `step_NNNNN.vtu` of all particles and `run.pvd` ([`vtk_output`](crate::app::vtk_output)).
    Vtk,
}

/// Names of the formats, as `--format` takes them.
pub const FORMATS: &[&str] = &["csv", "mat", "vtk"];

/// The set of formats a run writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Formats {
    pub csv: bool,
    pub mat: bool,
    pub vtk: bool,
}

impl Default for Formats {
    /// CSV only.
    fn default() -> Self {
        Formats {
            csv: true,
            mat: false,
            vtk: false,
        }
    }
}

impl Formats {
    /// Parse `--format` values: each a comma-separated list of [`FORMATS`].
    pub fn parse(values: &[String]) -> Result<Formats> {
        let mut f = Formats {
            csv: false,
            mat: false,
            vtk: false,
        };
        for name in values.iter().flat_map(|v| v.split(',')) {
            match name.trim() {
                "csv" => f.csv = true,
                "mat" => f.mat = true,
                "vtk" => f.vtk = true,
                other => anyhow::bail!(
                    "--format {other:?} is not allowed: one or more of {FORMATS:?}, \
                     e.g. --format csv,vtk"
                ),
            }
        }
        if !(f.csv || f.mat || f.vtk) {
            return Ok(Formats::default());
        }
        Ok(f)
    }

    /// As a bit set (csv 1, mat 2, vtk 4), for the restart data.
    pub fn bits(&self) -> u64 {
        u64::from(self.csv) | u64::from(self.mat) << 1 | u64::from(self.vtk) << 2
    }

    /// From [`Formats::bits`].
    pub fn from_bits(b: u64) -> Formats {
        Formats {
            csv: b & 1 != 0,
            mat: b & 2 != 0,
            vtk: b & 4 != 0,
        }
    }

    /// The names of the formats in the set.
    pub fn names(&self) -> Vec<&'static str> {
        [(self.csv, "csv"), (self.mat, "mat"), (self.vtk, "vtk")]
            .iter()
            .filter(|(on, _)| *on)
            .map(|(_, n)| *n)
            .collect()
    }
}

/// Remove from `dir` what a run writes after step `after` (0: every file of a run, as a
/// new run into the directory of an older one does, so that none of the older run's
/// steps is left beside the new one's), and temporary files of unfinished writes. Files
/// that no run writes are left alone.
pub fn remove_run_files(dir: &Path, after: usize) -> Result<()> {
    for entry in fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))? {
        let name = entry?.file_name();
        let name = name.to_string_lossy();
        let step = name
            .strip_prefix("step_")
            .and_then(|r| r.strip_suffix(".csv").or_else(|| r.strip_suffix(".vtu")))
            .and_then(|n| n.parse::<usize>().ok());
        let whole_run = after == 0
            && (matches!(
                name.as_ref(),
                "run.pvd" | "restart.bin" | "mat_history.bin" | TIME_FILE | BODIES_FILE
            ) || (name.starts_with("example_") && name.ends_with(".mat")));
        if step.is_some_and(|n| n > after) || whole_run || name.ends_with(".tmp~") {
            let path = dir.join(name.as_ref());
            fs::remove_file(&path).with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(())
}

/// Name of the floating bodies' record of a run directory.
pub const BODIES_FILE: &str = "bodies.csv";
const BODIES_HEADER: &str = "step,t,body,x,y,angle,vx,vy,omega";
/// `bodies.csv` in 3D: the orientation as the unit quaternion (qw, qx, qy, qz), qw >= 0,
/// of the rotation from the body frame to the world, and Omega's world components.
const BODIES_HEADER_3D: &str = "step,t,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,omega_x,omega_y,omega_z";

/// The header of `bodies.csv` in `dim` dimensions.
pub fn bodies_header(dim: usize) -> &'static str {
    if dim == 3 {
        BODIES_HEADER_3D
    } else {
        BODIES_HEADER
    }
}

/// The `bodies.csv` lines of the state `p` after step `its`.
pub fn bodies_lines<const D: usize>(cfg: &Config, p: &Particles<D>, its: usize, t: f64) -> String {
    let mut out = String::new();
    if D == 3 {
        let (dx, layers) = crate::scene::walls::body_fill(&cfg.setup());
        let points = crate::beyond::dummy_body_3d::all_points(&cfg.ext.bodies, dx, layers);
        for (k, spec) in cfg.ext.bodies.iter().enumerate() {
            let s = crate::paper::rigid_body_3d::body_state_3d(p, spec, k, &points[k]);
            let q = crate::paper::rigid_body_3d::quaternion(&s.r);
            let mut line = format!("{its},{},{}", fmt_f64(t), k + 1);
            for v in s.x.iter().chain(&q).chain(&s.v).chain(&s.omega) {
                line.push(',');
                line.push_str(&fmt_f64(*v));
            }
            out.push_str(&line);
            out.push('\n');
        }
        return out;
    }
    for (k, spec) in cfg.ext.bodies.iter().enumerate() {
        let s = crate::paper::rigid_body::body_state(p, spec, k);
        out.push_str(&format!(
            "{its},{},{},{},{},{},{},{},{}\n",
            fmt_f64(t),
            k + 1,
            fmt_f64(s.x[0]),
            fmt_f64(s.x[1]),
            fmt_f64(s.angle.to_degrees()),
            fmt_f64(s.v[0]),
            fmt_f64(s.v[1]),
            fmt_f64(s.omega)
        ));
    }
    out
}

/// Name of the saved-steps index of a run directory.
pub const TIME_FILE: &str = "time.csv";
const TIME_HEADER: &str = "step,t,dt";

/// Writer of one run directory.
///
/// Every file is replaced atomically ([`write_atomic`]), except `time.csv`, which grows
/// by one whole line (one `write` call) per saved step, and the MAT history, which grows
/// by one whole record per step; a restart rewrites both (atomically) up to its step,
/// dropping anything after it, including a line or record cut short by a kill. The saved
/// steps' files are written by a thread of their own ([`StepWriter`]), in order;
/// [`RunWriter::flush`] waits for them.
pub struct RunWriter {
    pub dir: PathBuf,
    formats: Formats,
    history: Option<History>,
    cfg: Config,
    files: StepWriter<StepFiles>,
}

/// The files of the saved steps of one run directory: the step files, `time.csv`,
/// `bodies.csv` and the VTK collection (what [`StepWriter`]'s thread owns).
pub struct StepFiles {
    dir: PathBuf,
    time_csv: fs::File,
    formats: Formats,
    pvd: Vec<(f64, String)>,
    cfg: Config,
}

/// Which saved step: its number, its time and the step size that reached it.
#[derive(Clone, Copy, Debug)]
pub struct StepTime {
    pub its: usize,
    pub t: f64,
    pub dt: f64,
}

impl StepFiles {
    /// Write the state `p` after a step: step files, then the `time.csv` line.
    pub fn write<const D: usize>(&mut self, p: &Particles<D>, at: StepTime) -> Result<()> {
        let StepTime { its, t, dt } = at;
        if self.formats.csv {
            write_atomic(&step_path(&self.dir, its), &step_csv(p))?;
        }
        if self.formats.vtk {
            let bytes = crate::app::vtk_output::step_vtu(p)?;
            write_atomic_bytes(&crate::app::vtk_output::vtu_path(&self.dir, its), &bytes)?;
            self.pvd.push((t, crate::app::vtk_output::vtu_name(its)));
            self.write_pvd()?;
        }
        if !self.cfg.ext.bodies.is_empty() {
            let lines = bodies_lines(&self.cfg, p, its, t);
            let path = self.dir.join(BODIES_FILE);
            fs::OpenOptions::new()
                .append(true)
                .open(&path)
                .and_then(|mut f| f.write_all(lines.as_bytes()))
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        let line = format!("{its},{},{}\n", fmt_f64(t), fmt_f64(dt));
        self.time_csv
            .write_all(line.as_bytes())
            .with_context(|| format!("cannot write {}/{TIME_FILE}", self.dir.display()))?;
        Ok(())
    }

    fn write_pvd(&self) -> Result<()> {
        write_atomic(
            &self.dir.join(crate::app::vtk_output::PVD_FILE),
            &crate::app::vtk_output::pvd_text(&self.pvd),
        )
    }
}

impl RunWriter {
    /// Create `dir` for a run of `cfg` from the particles `p`, writing `formats`.
    pub fn create_with<const D: usize>(
        dir: &Path,
        cfg: &Config,
        formats: Formats,
        p: &Particles<D>,
    ) -> Result<Self> {
        fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        remove_run_files(dir, 0)?;
        write_atomic(&dir.join("run.toml"), &cfg.to_toml())?;
        write_atomic(&dir.join(TIME_FILE), &format!("{TIME_HEADER}\n"))?;
        if !cfg.ext.bodies.is_empty() {
            write_atomic(&dir.join(BODIES_FILE), &format!("{}\n", bodies_header(D)))?;
        }
        let history = if formats.mat {
            Some(History::create(dir, D, p.nrp)?)
        } else {
            None
        };
        Self::open(dir, cfg, formats, Vec::new(), history)
    }

    /// Continue the run in `dir` after the restart's step `at.its` (see
    /// [`crate::app::run::restart`]), whose state is `p`: check the saved-steps records
    /// against it ([`crate::app::restart_check`]) before anything is changed, rebuild the
    /// last saved step's files where they are not whole, and drop the saved steps after
    /// it from `time.csv`, `bodies.csv`, the step files and the MAT history.
    pub fn resume<const D: usize>(
        dir: &Path,
        cfg: &Config,
        formats: Formats,
        p: &Particles<D>,
        at: RestartPoint,
        dt: f64,
    ) -> Result<Self> {
        let its = at.its;
        // First what can fail for want of data, before anything is changed.
        let history = if formats.mat {
            Some(History::resume(dir, D, p.nrp, cfg.tip.nstart + 1, its)?)
        } else {
            None
        };
        let path = dir.join(TIME_FILE);
        let text =
            fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let last_line = format!("{its},{},{}\n", fmt_f64(at.t), fmt_f64(dt));
        let index = check_time_csv(&text, TIME_HEADER, at, &last_line)
            .with_context(|| format!("{} cannot be continued", dir.display()))?;
        let bodies = if cfg.ext.bodies.is_empty() {
            None
        } else {
            let text = fs::read_to_string(dir.join(BODIES_FILE)).unwrap_or_default();
            let last = bodies_lines(cfg, p, its, at.t);
            Some(
                check_bodies_csv(&text, bodies_header(D), &index, cfg.ext.bodies.len(), &last)
                    .with_context(|| format!("{} cannot be continued", dir.display()))?,
            )
        };
        write_atomic(&dir.join("run.toml"), &cfg.to_toml())?;
        write_atomic(&path, &index.text)?;
        if let Some(kept) = bodies {
            write_atomic(&dir.join(BODIES_FILE), &kept)?;
        }
        // The restart's step files, as the restart data holds that state.
        if formats.csv {
            let step = step_path(dir, its);
            let want = step_csv(p);
            if fs::read(&step).ok().as_deref() != Some(want.as_bytes()) {
                write_atomic(&step, &want)?;
            }
        }
        let mut pvd = Vec::new();
        if formats.vtk {
            let vtu = crate::app::vtk_output::vtu_path(dir, its);
            let want = crate::app::vtk_output::step_vtu(p)?;
            if fs::read(&vtu).ok().as_deref() != Some(want.as_slice()) {
                write_atomic_bytes(&vtu, &want)?;
            }
            for &(step, t) in &index.steps {
                if crate::app::vtk_output::vtu_path(dir, step).exists() {
                    pvd.push((t, crate::app::vtk_output::vtu_name(step)));
                }
            }
        }
        // The steps after `its`, and temporary files of a killed run's unfinished writes.
        remove_run_files(dir, its.max(1))?;
        Self::open(dir, cfg, formats, pvd, history)
    }

    fn open(
        dir: &Path,
        cfg: &Config,
        formats: Formats,
        pvd: Vec<(f64, String)>,
        history: Option<History>,
    ) -> Result<Self> {
        let time_csv = fs::OpenOptions::new()
            .append(true)
            .open(dir.join(TIME_FILE))
            .with_context(|| format!("cannot open {}/{TIME_FILE}", dir.display()))?;
        let files = StepFiles {
            dir: dir.to_path_buf(),
            time_csv,
            formats,
            pvd,
            cfg: cfg.clone(),
        };
        if formats.vtk && !files.pvd.is_empty() {
            files.write_pvd()?;
        }
        Ok(RunWriter {
            dir: dir.to_path_buf(),
            formats,
            history,
            cfg: cfg.clone(),
            files: StepWriter::spawn(files)?,
        })
    }

    /// The formats this writer writes.
    pub fn formats(&self) -> Formats {
        self.formats
    }

    /// Record the state after step `its` for the MAT-file (every step, as SPHM does).
    pub fn record<const D: usize>(&mut self, p: &Particles<D>, its: usize, t: f64) -> Result<()> {
        match &mut self.history {
            Some(h) => h.append(p, its, t),
            None => Ok(()),
        }
    }

    /// Save the state after step `its` (step files, then the `time.csv` line): a copy
    /// of `p` goes to the writing thread. An error of an earlier save comes back here.
    pub fn save<const D: usize>(
        &mut self,
        p: &Particles<D>,
        its: usize,
        t: f64,
        dt: f64,
    ) -> Result<()> {
        let state = p.clone();
        let at = StepTime { its, t, dt };
        self.files
            .submit(Box::new(move |f: &mut StepFiles| f.write(&state, at)))
    }

    /// Wait until every saved step's files are written; the first error of any.
    pub fn flush(&mut self) -> Result<()> {
        self.files.flush()
    }

    /// End of the run (or of its part): write SPHM's MAT-file of every recorded step with
    /// the final state `p` as `geom`. Returns its path.
    pub fn finish<const D: usize>(&mut self, p: &Particles<D>) -> Result<Option<PathBuf>> {
        self.flush()?;
        let Some(h) = &mut self.history else {
            return Ok(None);
        };
        h.flush()?;
        let r = History::read(&self.dir, D, p.nrp)?;
        let n = self.cfg.example.number();
        let name = mat_file_name(n, r.steps());
        let path = self.dir.join(&name);
        write_mat(&path, &self.cfg, &r, p)?;
        // The MAT-file of the run's earlier part (before a restart) holds a part of this
        // one's steps: this one replaces it.
        let prefix = format!("example_{n}_max_nts_");
        for entry in fs::read_dir(&self.dir)
            .with_context(|| format!("cannot read {}", self.dir.display()))?
        {
            let old = entry?.file_name();
            let old = old.to_string_lossy();
            if old.starts_with(&prefix) && old.ends_with(".mat") && old != name.as_str() {
                let stale = self.dir.join(old.as_ref());
                fs::remove_file(&stale)
                    .with_context(|| format!("cannot remove {}", stale.display()))?;
            }
        }
        Ok(Some(path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_parse_lists_and_round_trip_as_bits() {
        let f = Formats::parse(&["csv,vtk".into(), "mat".into()]).unwrap();
        assert!(f.csv && f.mat && f.vtk);
        assert_eq!(Formats::from_bits(f.bits()), f);
        let v = Formats::parse(&["vtk".into()]).unwrap();
        assert_eq!(v.names(), ["vtk"]);
        assert_eq!(Formats::parse(&[]).unwrap(), Formats::default());
        assert!(Formats::parse(&["csv,".into(), "pdf".into()]).is_err());
    }

    #[test]
    fn temporary_names_differ_per_file() {
        let d = Path::new("/r");
        assert_ne!(
            tmp_path(&d.join("step_00001.csv")),
            tmp_path(&d.join("step_00001.vtu"))
        );
    }
}
