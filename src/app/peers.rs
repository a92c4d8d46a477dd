//! Ports no original routine: `sphm bench --peers`: sphm side by side with the established codes, on this machine.
//!
//! - The water column (Martin & Moyce's n^2 = 2, a = 1 m in a 4 m tank) against a user's
//!   copy of DualSPHysics 4.4 CPU and its case CaseDambreakVal2D: sphm's `dam-collapse`
//!   under [`WATER_PROFILE`] at the case's own spacing (a / dp particles across), both to
//!   the same physical time. The binaries' directory is [`DUALSPHYSICS_BIN_VAR`], the case
//!   definition [`DUALSPHYSICS_CASE_VAR`]; the case is generated once (GenCase, not timed).
//! - The shear cavity against a user's build of Liu & Liu's Fortran ([`LIU_FORTRAN_VAR`],
//!   the shipped `param.inc`: the cavity, 1600 + 320 particles): sphm's `shear-cavity`
//!   under [`CAVITY_PROFILE`], the same number of steps.
//!
//! Each comparison runs on every thread count asked (the Fortran is serial), in pairs:
//! the peer and sphm one after the other, the order alternating from pair to pair, so
//! that a neighbour's load falls on both; each time is a whole process's wall time, and
//! the table gives the medians and the median of the pairs' ratios. A code whose
//! variables are not set is skipped with a message saying what to set.
//!
//! The front of each code is then scored against Martin & Moyce as `sphm validate
//! dam-collapse` scores its own ([`crate::app::peer_front`]): sphm's is the largest x of a
//! fluid particle after every step, DualSPHysics' the free surface on its gauge line at
//! z = 0.03 m every 0.005 s ([`GAUGE_FILE`]). A 0.2 s run reaches T = 0.89 only; a longer
//! `--peers-front-time` (e.g. 1.0 s) runs each code once more for the error column.
//!
//! Output: the table on stdout, progress on stderr; in the output directory every run's
//! time (`peers_runs.csv`) and the two scored fronts Z(T) (`peers_fronts.csv`).

use crate::app::bench::machine_description;
use crate::app::output::{fmt_f64, write_atomic};
use crate::app::peer_front::{case_dp, gauge_front, parse_gauges_swl, score_front, FrontScore};
use crate::app::run::resolve;
use crate::app::validate_dam::{dam_run, DamOptions, MAX_TIME_SHIFT, T_TARGET};
use crate::app::walled_profiles::dam_time_scale;
use anyhow::{bail, Context, Result};
use std::ffi::OsString;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// The directory of the user's DualSPHysics 4.4 Linux binaries.
pub const DUALSPHYSICS_BIN_VAR: &str = "SPHM_DUALSPHYSICS_BIN";
/// The user's DualSPHysics case definition (`..._Def.xml`), CaseDambreakVal2D at its dp.
pub const DUALSPHYSICS_CASE_VAR: &str = "SPHM_DUALSPHYSICS_CASE";
/// The user's build of Liu & Liu's Fortran with the cavity's `param.inc`.
pub const LIU_FORTRAN_VAR: &str = "SPHM_LIU_FORTRAN";
/// DualSPHysics' CPU solver in [`DUALSPHYSICS_BIN_VAR`].
pub const DUALSPHYSICS_EXE: &str = "DualSPHysics4.4CPU_linux64";
/// DualSPHysics' case generator in [`DUALSPHYSICS_BIN_VAR`].
pub const GENCASE_EXE: &str = "GenCase4_linux64";
/// DualSPHysics' gauge of the surge front (CaseDambreakVal2D's `Swl_z003`).
pub const GAUGE_FILE: &str = "GaugesSWL_Swl_z003.csv";
/// The profile of sphm's water column.
pub const WATER_PROFILE: &str = "accurate";
/// The profile of sphm's cavity.
pub const CAVITY_PROFILE: &str = "corrected";
/// Default physical time of the timed water-column runs (s).
pub const PEERS_TIME: f64 = 0.2;
/// Longest physical time allowed (s): CaseDambreakVal2D's own TimeMax.
pub const MAX_PEERS_TIME: f64 = 2.0;
/// Default pairs of runs per comparison and thread count.
pub const PEERS_REPEATS: usize = 3;
/// Most pairs allowed.
pub const MAX_PEERS_REPEATS: usize = 100;
/// Default steps of the cavity runs.
pub const PEERS_CAVITY_STEPS: usize = 2000;
/// Most cavity steps allowed.
pub const MAX_PEERS_CAVITY_STEPS: usize = 1_000_000;
/// Relative slack of a / dp from a whole number of particles across the column.
const CELLS_SLACK: f64 = 1e-9;

/// Options of `sphm bench --peers`.
#[derive(Clone, Debug, clap::Args)]
pub struct PeersOptions {
    /// Run sphm beside the user's DualSPHysics 4.4 (water column) and Liu & Liu's Fortran
    /// (shear cavity), named by SPHM_DUALSPHYSICS_BIN, SPHM_DUALSPHYSICS_CASE and
    /// SPHM_LIU_FORTRAN (docs/performance.md); a code not given is skipped.
    #[arg(long)]
    pub peers: bool,
    /// Physical time of the timed water-column runs (s).
    #[arg(long, default_value_t = PEERS_TIME)]
    pub peers_time: f64,
    /// Physical time of the runs whose front is scored (s) [default: --peers-time];
    /// longer (e.g. 1.0) scores Martin & Moyce's points up to T = 3: one more run each.
    #[arg(long)]
    pub peers_front_time: Option<f64>,
    /// Pairs of runs per comparison and thread count.
    #[arg(long, default_value_t = PEERS_REPEATS)]
    pub peers_repeats: usize,
    /// Steps of the cavity runs.
    #[arg(long, default_value_t = PEERS_CAVITY_STEPS)]
    pub peers_cavity_steps: usize,
}

impl PeersOptions {
    /// Refuse values outside what the comparison can run.
    pub fn check(&self) -> Result<()> {
        let time_ok = |t: f64| t > 0.0 && t <= MAX_PEERS_TIME;
        if !time_ok(self.peers_time) {
            bail!(
                "--peers-time {} is not allowed: a time in (0, {MAX_PEERS_TIME}] s",
                shown(self.peers_time)
            );
        }
        if let Some(t) = self.peers_front_time.filter(|&t| !time_ok(t)) {
            bail!(
                "--peers-front-time {} is not allowed: a time in (0, {MAX_PEERS_TIME}] s",
                shown(t)
            );
        }
        if !(1..=MAX_PEERS_REPEATS).contains(&self.peers_repeats) {
            bail!(
                "--peers-repeats {} is not allowed: 1 to {MAX_PEERS_REPEATS} pairs",
                self.peers_repeats
            );
        }
        if !(1..=MAX_PEERS_CAVITY_STEPS).contains(&self.peers_cavity_steps) {
            bail!(
                "--peers-cavity-steps {} is not allowed: 1 to {MAX_PEERS_CAVITY_STEPS} steps",
                self.peers_cavity_steps
            );
        }
        Ok(())
    }

    /// The physical time of the scored fronts (s).
    pub fn front_time(&self) -> f64 {
        self.peers_front_time.unwrap_or(self.peers_time)
    }
}

/// `v` as a message shows it: plainly, or in exponent form far from 1.
fn shown(v: f64) -> String {
    const PLAIN: std::ops::Range<f64> = 1e-3..1e6;
    if v == 0.0 || PLAIN.contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The user's DualSPHysics: binaries, the case (its path without `.xml`, as GenCase
/// takes it) and its spacing.
#[derive(Clone, Debug)]
pub struct DualSph {
    pub bin: PathBuf,
    pub case: PathBuf,
    pub dp: f64,
}

/// The user's DualSPHysics from the variables `var` reads: None and why when a variable is
/// not set; an error naming the variable when one is set but unusable.
pub fn dualsphysics(var: impl Fn(&str) -> Option<OsString>) -> Result<Result<DualSph, String>> {
    let (Some(bin), Some(case)) = (var(DUALSPHYSICS_BIN_VAR), var(DUALSPHYSICS_CASE_VAR)) else {
        return Ok(Err(format!(
            "the water column against DualSPHysics 4.4 is skipped: set {DUALSPHYSICS_BIN_VAR} \
             (the directory of {DUALSPHYSICS_EXE} and {GENCASE_EXE}) and \
             {DUALSPHYSICS_CASE_VAR} (CaseDambreakVal2D's definition at its dp, e.g. \
             CaseDb02_Def.xml); docs/performance.md says how to get them"
        )));
    };
    let bin = PathBuf::from(bin);
    for exe in [DUALSPHYSICS_EXE, GENCASE_EXE] {
        if !bin.join(exe).is_file() {
            bail!(
                "{DUALSPHYSICS_BIN_VAR} = {} is not allowed: it holds no {exe} (the directory \
                 of DualSPHysics 4.4's Linux binaries)",
                bin.display()
            );
        }
    }
    let case = PathBuf::from(case);
    let xml = if case.extension().is_some_and(|e| e == "xml") {
        case.clone()
    } else {
        case.with_extension("xml")
    };
    let text = std::fs::read_to_string(&xml).with_context(|| {
        format!(
            "{DUALSPHYSICS_CASE_VAR} = {} is not allowed: cannot read {} (a case definition, \
             e.g. CaseDb02_Def.xml)",
            case.display(),
            xml.display()
        )
    })?;
    let dp = case_dp(
        &text,
        &format!("{DUALSPHYSICS_CASE_VAR} = {}", xml.display()),
    )?;
    Ok(Ok(DualSph {
        bin,
        case: xml.with_extension(""),
        dp,
    }))
}

/// The user's Liu & Liu executable from [`LIU_FORTRAN_VAR`]: None and why when not set.
pub fn liu_fortran(var: impl Fn(&str) -> Option<OsString>) -> Result<Result<PathBuf, String>> {
    let Some(exe) = var(LIU_FORTRAN_VAR) else {
        return Ok(Err(format!(
            "the shear cavity against Liu & Liu's Fortran is skipped: set {LIU_FORTRAN_VAR} \
             (its executable, built with the shipped param.inc); docs/performance.md says how"
        )));
    };
    let exe = PathBuf::from(exe);
    if !exe.is_file() {
        bail!(
            "{LIU_FORTRAN_VAR} = {} is not allowed: no such file (the executable of Liu & \
             Liu's Fortran built for the cavity)",
            exe.display()
        );
    }
    Ok(Ok(std::fs::canonicalize(&exe).unwrap_or(exe)))
}

/// A scratch directory removed when dropped.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run `cmd` (its output into `log`), `what` naming it in messages; its wall time (s).
fn timed(cmd: &mut Command, what: &str, log: &Path, stdin: Option<&str>) -> Result<f64> {
    let out =
        std::fs::File::create(log).with_context(|| format!("cannot create {}", log.display()))?;
    cmd.stdout(out.try_clone()?).stderr(out);
    cmd.stdin(if stdin.is_some() {
        Stdio::piped()
    } else {
        Stdio::null()
    });
    let start = Instant::now();
    let mut child = cmd
        .spawn()
        .with_context(|| format!("cannot start {what}"))?;
    if let (Some(text), Some(mut pipe)) = (stdin, child.stdin.take()) {
        pipe.write_all(text.as_bytes())
            .with_context(|| format!("cannot write to {what}"))?;
    }
    let status = child
        .wait()
        .with_context(|| format!("{what} did not finish"))?;
    let wall = start.elapsed().as_secs_f64();
    if !status.success() {
        bail!(
            "{what} failed ({status}); its output is in {}",
            log.display()
        );
    }
    Ok(wall)
}

/// The `sphm run` of `example` under `profile` with `sets`, `steps` steps on `threads`,
/// into `dir` (the last step saved only); its wall time.
fn sphm_run(
    exe: &Path,
    example: &str,
    profile: &str,
    sets: &[String],
    steps: usize,
    threads: usize,
    dir: &Path,
) -> Result<f64> {
    let _ = std::fs::remove_dir_all(dir);
    let mut cmd = Command::new(exe);
    cmd.args(["run", example, "--quiet", "--profile", profile]);
    for s in sets {
        cmd.args(["--set", s]);
    }
    cmd.args(["--steps", &steps.to_string()])
        .args(["--save-every", &(steps + 1).to_string()])
        .args(["--threads", &threads.to_string()])
        .arg("--out")
        .arg(dir);
    let log = dir.with_extension("log");
    let wall = timed(&mut cmd, &format!("sphm run {example}"), &log, None)?;
    let _ = std::fs::remove_dir_all(dir);
    Ok(wall)
}

/// DualSPHysics' generated case and where its runs go.
struct DualSphRuns<'a> {
    ds: &'a DualSph,
    generated: PathBuf,
    work: PathBuf,
}

impl<'a> DualSphRuns<'a> {
    /// Generate the case once into `work` (GenCase).
    fn new(ds: &'a DualSph, work: &Path) -> Result<Self> {
        let generated = work.join("case").join("Case");
        let mut cmd = Command::new(ds.bin.join(GENCASE_EXE));
        cmd.arg(&ds.case).arg(&generated).current_dir(work);
        Self::environment(ds, &mut cmd);
        timed(&mut cmd, GENCASE_EXE, &work.join("gencase.log"), None)?;
        Ok(Self {
            ds,
            generated,
            work: work.to_path_buf(),
        })
    }

    /// Its libraries' directory on the loader's path; OpenMP's threads asleep when idle.
    fn environment(ds: &DualSph, cmd: &mut Command) {
        let mut path = OsString::from(&ds.bin);
        if let Some(old) = std::env::var_os("LD_LIBRARY_PATH") {
            path.push(":");
            path.push(old);
        }
        cmd.env("LD_LIBRARY_PATH", path)
            .env("OMP_WAIT_POLICY", "passive");
    }

    /// One run to `tmax` s on `threads`: its wall time and its gauge's rows (t, x).
    fn run(&self, threads: usize, tmax: f64) -> Result<(f64, Vec<(f64, f64)>)> {
        let dir = self.work.join("run");
        let _ = std::fs::remove_dir_all(&dir);
        let mut cmd = Command::new(self.ds.bin.join(DUALSPHYSICS_EXE));
        cmd.arg(&self.generated)
            .arg(&dir)
            .args(["-dirdataout", "data", "-svres", "-svtimers:0"])
            .arg(format!("-ompthreads:{threads}"))
            .arg(format!("-tmax:{tmax}"))
            .current_dir(&self.work);
        Self::environment(self.ds, &mut cmd);
        let wall = timed(
            &mut cmd,
            DUALSPHYSICS_EXE,
            &self.work.join("dualsphysics.log"),
            None,
        )?;
        let gauge = dir.join(GAUGE_FILE);
        let text = std::fs::read_to_string(&gauge).with_context(|| {
            format!(
                "{DUALSPHYSICS_EXE} wrote no {} (the case's Swl_z003 gauge: is {} \
                 CaseDambreakVal2D?)",
                gauge.display(),
                self.ds.case.display()
            )
        })?;
        Ok((wall, parse_gauges_swl(&text, &gauge.display().to_string())?))
    }
}

/// One run of Liu & Liu's cavity for `steps` steps in `dir` (it writes into
/// `./TEST/data` and `./test/data`, and reads its steps from stdin); its wall time.
fn liu_run(exe: &Path, steps: usize, dir: &Path) -> Result<f64> {
    let _ = std::fs::remove_dir_all(dir);
    for d in ["TEST/data", "test/data"] {
        std::fs::create_dir_all(dir.join(d))
            .with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut cmd = Command::new(exe);
    cmd.current_dir(dir);
    // The steps, then 0: "Are you going to run more time steps?"
    let answers = format!("{steps}\n0\n");
    timed(
        &mut cmd,
        "Liu & Liu's Fortran",
        &dir.with_extension("log"),
        Some(&answers),
    )
}

/// The wall times of paired runs of a peer and of sphm.
#[derive(Clone, Debug, Default)]
pub struct Paired {
    pub threads: usize,
    pub peer: Vec<f64>,
    pub sphm: Vec<f64>,
}

impl Paired {
    pub fn peer_median(&self) -> f64 {
        median(&self.peer)
    }
    pub fn sphm_median(&self) -> f64 {
        median(&self.sphm)
    }
    /// The median of the pairs' sphm / peer.
    pub fn ratio(&self) -> f64 {
        let r: Vec<f64> = self
            .sphm
            .iter()
            .zip(&self.peer)
            .map(|(s, p)| s / p)
            .collect();
        median(&r)
    }
}

/// The median of `v` (NaN when empty).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// `repeats` pairs of `peer` and `ours` on `threads`, the order alternating; progress on
/// stderr and each run into `log` (case, code, threads, pair, s).
fn paired(
    case: &str,
    names: [&str; 2],
    threads: usize,
    repeats: usize,
    log: &mut String,
    mut peer: impl FnMut() -> Result<f64>,
    mut ours: impl FnMut() -> Result<f64>,
) -> Result<Paired> {
    let mut p = Paired {
        threads,
        ..Paired::default()
    };
    for k in 0..repeats {
        let (a, b) = if k % 2 == 0 {
            let a = peer()?;
            (a, ours()?)
        } else {
            let b = ours()?;
            (peer()?, b)
        };
        eprintln!(
            "  {case}, {threads} thread(s), pair {}: {} {a:.3} s, {} {b:.3} s",
            k + 1,
            names[0],
            names[1]
        );
        for (name, t) in [(names[0], a), (names[1], b)] {
            let _ = writeln!(log, "{case},{name},{threads},{},{}", k + 1, fmt_f64(t));
        }
        p.peer.push(a);
        p.sphm.push(b);
    }
    Ok(p)
}

/// A scored front and the wall time of its run.
struct Scored {
    score: FrontScore,
    /// The front Z(T).
    front: Vec<(f64, f64)>,
    wall: f64,
    threads: usize,
}

/// What the water column measured.
struct WaterResult {
    ds: DualSph,
    cells: usize,
    particles: usize,
    pairs: Vec<Paired>,
    fronts: [Scored; 2],
}

/// The water-column comparison (see the module doc).
fn water_column(
    ds: DualSph,
    opts: &PeersOptions,
    threads: &[usize],
    exe: &Path,
    work: &Path,
    log: &mut String,
) -> Result<WaterResult> {
    let runs = DualSphRuns::new(&ds, work)?;
    let cfg0 = resolve("dam-collapse", Some(WATER_PROFILE), &[], None)?;
    let a = cfg0.ext.geom.column_width;
    let cells_f = a / ds.dp;
    let cells = cells_f.round() as usize;
    if cells < crate::scene::walls::DAM_MIN_CELLS
        || (cells_f - cells as f64).abs() > CELLS_SLACK * cells_f
    {
        bail!(
            "{DUALSPHYSICS_CASE_VAR}: dp = {} is not allowed: the column's width {a} m over dp \
             must be a whole number of particles, at least {}",
            ds.dp,
            crate::scene::walls::DAM_MIN_CELLS
        );
    }
    let sets = vec![format!("geom.column_cells={cells}")];
    let cfg = resolve("dam-collapse", Some(WATER_PROFILE), &sets, None)?;
    let steps_to = |t: f64| (t / cfg.tip.dt).ceil() as usize;
    let steps = steps_to(opts.peers_time);
    let sphm_dir = work.join("sphm-water");
    let mut last_rows = None;
    let mut pairs = Vec::new();
    for &t in threads {
        let p = paired(
            "water column",
            ["DualSPHysics", "sphm"],
            t,
            opts.peers_repeats,
            log,
            || {
                let (wall, rows) = runs.run(t, opts.peers_time)?;
                last_rows.get_or_insert(rows);
                Ok(wall)
            },
            || {
                sphm_run(
                    exe,
                    "dam-collapse",
                    WATER_PROFILE,
                    &sets,
                    steps,
                    t,
                    &sphm_dir,
                )
            },
        )?;
        pairs.push(p);
    }
    // The fronts: DualSPHysics' of a timed run, or of one more to the front's time.
    let scale = dam_time_scale(&cfg);
    let dx = a / cells as f64;
    let wall_z = (cfg.ext.geom.tank_width - dx) / a;
    let front_time = opts.front_time();
    let ds_threads = *threads.last().unwrap_or(&1);
    let (ds_wall, rows) = match last_rows {
        Some(rows) if front_time == opts.peers_time => (pairs[0].peer_median(), rows),
        _ => {
            eprintln!("  water column front: DualSPHysics to t = {front_time} s");
            runs.run(ds_threads, front_time)?
        }
    };
    let ds_front = gauge_front(&rows, a, scale);
    let ds_score = score_front(&ds_front, wall_z);
    eprintln!("  water column front: sphm to t = {front_time} s");
    let dam = DamOptions {
        profiles: vec![],
        cells: vec![],
        t_end: front_time * scale,
        sets: vec![],
        out: work.join("dam"),
    };
    let run = dam_run(WATER_PROFILE, cells, &dam)?;
    if let Some(f) = &run.failure {
        bail!("sphm's water column at {cells} across failed: {f}");
    }
    let sphm_score = score_front(&run.front, wall_z);
    Ok(WaterResult {
        ds,
        cells,
        particles: cfg.geom.nrp,
        pairs,
        fronts: [
            Scored {
                score: ds_score,
                front: ds_front,
                wall: ds_wall,
                threads: if front_time == opts.peers_time {
                    threads[0]
                } else {
                    ds_threads
                },
            },
            Scored {
                score: sphm_score,
                front: run.front,
                wall: run.wall_seconds,
                threads: rayon::current_num_threads(),
            },
        ],
    })
}

/// The cavity comparison (see the module doc).
fn cavity(
    liu: &Path,
    opts: &PeersOptions,
    threads: &[usize],
    exe: &Path,
    work: &Path,
    log: &mut String,
) -> Result<Vec<Paired>> {
    let steps = opts.peers_cavity_steps;
    let (liu_dir, sphm_dir) = (work.join("liu"), work.join("sphm-cavity"));
    threads
        .iter()
        .map(|&t| {
            paired(
                "shear cavity",
                ["Liu & Liu", "sphm"],
                t,
                opts.peers_repeats,
                log,
                || liu_run(liu, steps, &liu_dir),
                || {
                    sphm_run(
                        exe,
                        "shear-cavity",
                        CAVITY_PROFILE,
                        &[],
                        steps,
                        t,
                        &sphm_dir,
                    )
                },
            )
        })
        .collect()
}

/// The machine's load averages (1, 5, 15 min), as /proc/loadavg says.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}

/// A percentage of a fraction, or "-" for NaN.
fn pct(v: f64) -> String {
    if v.is_nan() {
        "-".into()
    } else {
        format!("{:.1}%", 100.0 * v)
    }
}

/// `sphm bench --peers` on `threads` (see the module doc): the report.
pub fn peers(opts: &PeersOptions, threads: &[usize], out: &Path, exe: &Path) -> Result<String> {
    opts.check()?;
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    let ds = dualsphysics(var)?;
    let liu = liu_fortran(var)?;
    let mut report = String::new();
    let _ = writeln!(report, "peers: sphm beside the established codes");
    for skipped in [ds.as_ref().err(), liu.as_ref().err()]
        .into_iter()
        .flatten()
    {
        let _ = writeln!(report, "{skipped}");
    }
    if ds.is_err() && liu.is_err() {
        return Ok(report);
    }
    let _ = writeln!(report, "machine: {}", machine_description());
    let _ = writeln!(
        report,
        "load average (1, 5, 15 min) at the start: {}",
        load_average()
    );
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let work = Scratch(std::env::temp_dir().join(format!("sphm-peers-{}", std::process::id())));
    std::fs::create_dir_all(&work.0)
        .with_context(|| format!("cannot create {}", work.0.display()))?;
    let mut log = String::from("case,code,threads,pair,wall_s\n");
    let water = match ds {
        Ok(ds) => Some(water_column(ds, opts, threads, exe, &work.0, &mut log)?),
        Err(_) => None,
    };
    let cav = match &liu {
        Ok(liu) => Some(cavity(liu, opts, threads, exe, &work.0, &mut log)?),
        Err(_) => None,
    };
    write_atomic(&out.join("peers_runs.csv"), &log)?;
    if let Some(w) = &water {
        let mut csv = String::from("code,T,Z\n");
        for (code, f) in ["DualSPHysics", "sphm"].iter().zip(&w.fronts) {
            for &(t, z) in &f.front {
                let _ = writeln!(csv, "{code},{},{}", fmt_f64(t), fmt_f64(z));
            }
        }
        write_atomic(&out.join("peers_fronts.csv"), &csv)?;
    }
    let _ = writeln!(report, "load average at the end: {}", load_average());
    let _ = writeln!(
        report,
        "each time: a whole process's wall time, the median of {} pairs (the peer and sphm \
         one after the other, the order alternating); sphm/peer: the median of the pairs' \
         ratios",
        opts.peers_repeats
    );
    let head = |report: &mut String| {
        let _ = write!(report, "{:<24}", "code");
        for t in threads {
            let _ = write!(report, " {:>18}", format!("{t} thread(s)"));
        }
        let _ = writeln!(
            report,
            "  {:>6} {:>8} {:>8}  {:>6} {:>8} {:>8}",
            "points", "mean|e|", "max|e|", "dT", "mean|e|", "max|e|"
        );
    };
    if let Some(w) = &water {
        let _ = writeln!(
            report,
            "water column, Martin & Moyce's n^2 = 2, a = 1 m, dp = dx = {} ({} across, {} \
             fluid particles), {} s; the case {}; front error against Martin & Moyce over \
             T <= {T_TARGET} to t = {} s, as is and with one fitted delay dT in [0, \
             {MAX_TIME_SHIFT}]:",
            w.ds.dp,
            w.cells,
            w.particles,
            opts.peers_time,
            w.ds.case.display(),
            opts.front_time()
        );
        head(&mut report);
        for (k, name) in [
            "DualSPHysics 4.4 CPU".to_string(),
            format!("sphm {WATER_PROFILE}"),
        ]
        .iter()
        .enumerate()
        {
            let _ = write!(report, "{name:<24}");
            for p in &w.pairs {
                let cell = if k == 0 {
                    format!("{:.2} s", p.peer_median())
                } else {
                    format!("{:.2} s ({:.2}x)", p.sphm_median(), p.ratio())
                };
                let _ = write!(report, " {cell:>18}");
            }
            let s = w.fronts[k].score;
            let (dt, sm, sx) = s.shift.map_or(("-".into(), f64::NAN, f64::NAN), |f| {
                (format!("{:.3}", f.dt), f.mean, f.max)
            });
            let _ = writeln!(
                report,
                "  {:>6} {:>8} {:>8}  {dt:>6} {:>8} {:>8}",
                s.points,
                pct(s.mean),
                pct(s.max),
                pct(sm),
                pct(sx)
            );
        }
        for (name, f) in ["DualSPHysics", "sphm"].iter().zip(&w.fronts) {
            let _ = writeln!(
                report,
                "  {name}'s front to T = {:.3}{}, its run {:.2} s on {} thread(s)",
                f.score.t_end,
                f.score
                    .t_wall
                    .map_or(String::new(), |t| format!(" (the far wall at T = {t:.3})")),
                f.wall,
                f.threads
            );
        }
    }
    if let Some(c) = &cav {
        let _ = writeln!(
            report,
            "shear cavity, 1600 + 320 particles, {} steps: Liu & Liu's Fortran (serial) and \
             sphm {CAVITY_PROFILE}:",
            opts.peers_cavity_steps
        );
        let _ = write!(report, "{:<24}", "code");
        for t in threads {
            let _ = write!(report, " {:>18}", format!("{t} thread(s)"));
        }
        let _ = writeln!(report);
        for k in 0..2 {
            let name = if k == 0 {
                "Liu & Liu Fortran".to_string()
            } else {
                format!("sphm {CAVITY_PROFILE}")
            };
            let _ = write!(report, "{name:<24}");
            for p in c {
                let cell = if k == 0 {
                    format!("{:.2} s", p.peer_median())
                } else {
                    format!("{:.3} s ({:.3}x)", p.sphm_median(), p.ratio())
                };
                let _ = write!(report, " {cell:>18}");
            }
            let _ = writeln!(report);
        }
    }
    let _ = writeln!(
        report,
        "every run: {}",
        out.join("peers_runs.csv").display()
    );
    Ok(report)
}
