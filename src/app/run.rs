//! Ports the role of SPHM `Driver_SPHM.m` and Liu & Liu's main program `sph.f`.
//!
//! Driving a run from the command line: resolve the configuration, integrate, write.

use crate::app::config::Config;
use crate::app::config::{Profile, MAX_STEPS};
use crate::app::output::{Formats, RunWriter};
use crate::app::profiles::{self, preset, DEFAULT_PROFILE};
use crate::app::restart::{load_restart, save_restart, OutputSettings, RestartData};
use crate::app::restart_check::RestartPoint;
use crate::app::run_lock::RunLock;
use crate::app::simulation::Simulation;
use crate::engine::in_pool;
use crate::parameters::Example;
use anyhow::{anyhow, bail, Context, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use toml::{Table, Value};

/// The dotted keys (`geom.tank_rows`) of a TOML table, appended to `out`.
fn table_keys(table: &Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in table {
        let key = format!("{prefix}{k}");
        match v {
            Value::Table(t) => table_keys(t, &format!("{key}."), out),
            _ => out.push(key),
        }
    }
}

/// Resolve the configuration of `target` (an example name or a TOML file): preset of
/// (example, profile), then the file's keys, then each `--set`, then `--steps`.
pub fn resolve(
    target: &str,
    profile: Option<&str>,
    sets: &[String],
    steps: Option<usize>,
) -> Result<Config> {
    resolve_derived(target, profile, sets, steps).map(|(cfg, _)| cfg)
}

/// [`resolve`], with the keys derived from others the user set (`sphm params` notes
/// them).
pub fn resolve_derived(
    target: &str,
    profile: Option<&str>,
    sets: &[String],
    steps: Option<usize>,
) -> Result<(Config, Vec<crate::app::walled_profiles::Derived>)> {
    let path = Path::new(target);
    let profile = profile.map(profiles::profile).transpose()?;
    let mut file_table = Table::new();
    let mut cfg = if target.ends_with(".toml") || path.is_file() {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read configuration {target}"))?;
        let mut table: Table = text
            .parse()
            .map_err(|e| anyhow!("{target}: invalid TOML: {e}"))?;
        let example = match table.remove("example") {
            Some(Value::String(s)) => {
                profiles::example(&s).with_context(|| format!("in {target}"))?
            }
            Some(other) => bail!(
                "{target}: example = {other} is not allowed: a string, one of {}",
                Example::allowed()
            ),
            None => bail!(
                "{target}: the key `example` is missing; allowed: {}",
                Example::allowed()
            ),
        };
        let file_profile = match table.remove("profile") {
            Some(Value::String(s)) => {
                Some(profiles::profile(&s).with_context(|| format!("in {target}"))?)
            }
            Some(other) => bail!(
                "{target}: profile = {other} is not allowed: a string, one of {}",
                Profile::allowed()
            ),
            None => None,
        };
        let prof = profile.or(file_profile).unwrap_or(DEFAULT_PROFILE);
        file_table = table;
        preset(example, prof)?
            .merge_table(&file_table)
            .with_context(|| format!("in {target}"))?
    } else {
        preset(
            profiles::example(target)?,
            profile.unwrap_or(DEFAULT_PROFILE),
        )?
    };
    for s in sets {
        if s.trim_start().starts_with("example") || s.trim_start().starts_with("profile") {
            bail!("--set {s}: choose the example and profile with the arguments, not --set");
        }
        cfg = cfg.set(s)?;
    }
    // A resolution key among the user's: the keys it decides follow it, except those the
    // user set too (the file's and the --set's keys applied once more).
    let mut user_keys = Vec::new();
    table_keys(&file_table, "", &mut user_keys);
    user_keys.extend(
        sets.iter()
            .map(|s| s.split('=').next().unwrap_or("").trim().to_string()),
    );
    let (mut cfg, derived) =
        crate::app::walled_profiles::follow_resolution(cfg, &user_keys, |c| {
            let mut c = c
                .merge_table(&file_table)
                .with_context(|| format!("in {target}"))?;
            for s in sets {
                c = c.set(s)?;
            }
            Ok(c)
        })?;
    if let Some(n) = steps {
        cfg.tip.max_nts = n;
    }
    cfg.validate()?;
    let derived = derived
        .into_iter()
        .filter(|(k, _)| !(k == "tip.max_nts" && steps.is_some()))
        .collect();
    Ok((cfg, derived))
}

/// A run that began and stopped with an error at one of its steps (`sphm` exits with 1),
/// as against input it could not start from (exit 2).
#[derive(Clone, Debug)]
pub struct RunFailed(pub String);

impl std::fmt::Display for RunFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// A run whose files could not be written (a full disk, a directory it may not write):
/// `sphm` exits with 1, the message naming the path, the system's error, what the
/// directory holds and how to continue.
#[derive(Clone, Debug)]
pub struct WriteFailed(pub String);

impl std::fmt::Display for WriteFailed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Exit code of a command that ended with `e`: 1 when a run became unstable, failed at
/// a step or could not write its files, 2 for bad input or unreadable data.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    let failed = e.chain().any(|c| c.is::<crate::app::stability::Unstable>())
        || e.downcast_ref::<RunFailed>().is_some()
        || e.downcast_ref::<WriteFailed>().is_some();
    if failed {
        EXIT_FAILED
    } else {
        EXIT_BAD_INPUT
    }
}

/// Exit code of a comparison beyond its tolerance, or of a run that became unstable.
pub const EXIT_FAILED: u8 = 1;
/// Exit code of bad input (configuration, arguments) or unreadable data.
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code of a run stopped by Ctrl-C, SIGTERM or SIGHUP (128 + SIGINT, the shell's
/// convention for Ctrl-C).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Options of `sphm run`.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub out: PathBuf,
    pub save_every: usize,
    pub quiet: bool,
}

/// The output side of a run: formats, the progress bar, the Ctrl-C flag.
#[derive(Clone, Debug, Default)]
pub struct OutputOptions {
    /// Formats to write; `None`: CSV for a new run, the run's own for a restart.
    pub formats: Option<Formats>,
    /// Set (by a Ctrl-C handler) to stop after the current step.
    pub stop: Option<Arc<AtomicBool>>,
    /// Show the progress bar (it is drawn only on a terminal).
    pub progress: bool,
    /// Time each pass of the fast engine's step and print the table at the end
    /// (`--pass-times`).
    pub pass_times: bool,
}

/// What a finished run reports.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Steps done by this call.
    pub steps: usize,
    /// Number of the last completed step.
    pub last_step: usize,
    pub time: f64,
    pub wall_seconds: f64,
    /// True when the stop flag ended the run early (Ctrl-C); the directory is complete
    /// and `--restart` continues it.
    pub stopped: bool,
    /// The MAT-file written, if any.
    pub mat_file: Option<PathBuf>,
}

/// Saved steps of a run when `--save-every` is not given: every step of a short run (the
/// shock tube's 40, SPHM's history), about this many of a long one (the cavity's 10000
/// steps saved every step would be 2.4 GB of step files and three quarters of its run
/// time). The MAT history (`--format mat`) records every step whatever this is.
pub const DEFAULT_SAVED_STEPS: usize = 100;

/// `--save-every`'s default for a run of `steps` steps: 1 up to [`DEFAULT_SAVED_STEPS`]
/// steps, else ceil(steps / DEFAULT_SAVED_STEPS).
pub fn default_save_every(steps: usize) -> usize {
    steps.div_ceil(DEFAULT_SAVED_STEPS).max(1)
}

/// Integrate `cfg.tip.max_nts` steps, writing every `save_every`-th step (and the last).
/// On a failure the files written so far stay and the error says where it happened.
pub fn run(cfg: &Config, opts: &RunOptions) -> Result<RunSummary> {
    run_with(cfg, opts, &OutputOptions::default())
}

/// [`run`] with a choice of formats, a progress bar and a stop flag.
pub fn run_with(cfg: &Config, opts: &RunOptions, oo: &OutputOptions) -> Result<RunSummary> {
    if opts.save_every == 0 {
        bail!("--save-every 0 is not allowed: a positive number of steps");
    }
    match cfg.example.dim() {
        1 => run_dim::<1>(cfg, opts, oo),
        2 => run_dim::<2>(cfg, opts, oo),
        _ => run_dim::<3>(cfg, opts, oo),
    }
}

fn run_dim<const D: usize>(
    cfg: &Config,
    opts: &RunOptions,
    oo: &OutputOptions,
) -> Result<RunSummary> {
    let sim = Simulation::<D>::new(cfg)?;
    // A state the configuration starts from that the checks of a step refuse is bad
    // input (exit 2), refused before anything is written.
    sim.check().map_err(|e| {
        anyhow!("the configuration's initial state cannot be run (nothing was written): {e:#}")
    })?;
    let formats = oo.formats.unwrap_or_default();
    let out = &opts.out;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create {}", out.display()))
        .map_err(|e| e.context(WriteFailed("the run cannot start".into())))?;
    // (Before anything in the directory changes: a run going on there keeps it whole.)
    let _lock = RunLock::acquire(out)?;
    let writer = RunWriter::create_with(out, cfg, formats, &sim.parts).map_err(|e| {
        e.context(WriteFailed(format!(
            "the run cannot start: {} cannot be written",
            out.display()
        )))
    })?;
    let last = cfg.tip.nstart + cfg.tip.max_nts;
    in_pool(|| drive(sim, writer, opts, oo, last))
}

/// `sphm run --restart DIR [--steps N]`: continue the run in `dir` from its last saved
/// step, for `steps` more steps (default: up to the run's own `tip.max_nts`), writing
/// into `dir`. The result equals the uninterrupted run bit for bit.
pub fn restart(
    dir: &Path,
    steps: Option<usize>,
    quiet: bool,
    oo: &OutputOptions,
) -> Result<RunSummary> {
    let toml_path = dir.join("run.toml");
    let text = std::fs::read_to_string(&toml_path).with_context(|| {
        format!(
            "--restart {}: cannot read {}",
            dir.display(),
            toml_path.display()
        )
    })?;
    // (Before anything is read that a run going on in `dir` may be writing.)
    let lock = RunLock::acquire(dir)?;
    let mut cfg =
        Config::from_toml_str(&text).with_context(|| format!("in {}", toml_path.display()))?;
    let data = load_restart(dir).with_context(|| format!("--restart {}", dir.display()))?;
    let its = data.its;
    let planned = cfg.tip.nstart + cfg.tip.max_nts;
    let last = match steps {
        Some(0) => bail!("--steps 0 is not allowed with --restart: a positive number of steps"),
        Some(n) => its
            .checked_add(n)
            .filter(|&l| l - cfg.tip.nstart <= MAX_STEPS)
            .ok_or_else(|| {
                anyhow!(
                    "--steps {n} is not allowed with --restart at step {its}: the run may end \
                     at step {MAX_STEPS} at most"
                )
            })?,
        None if its < planned => planned,
        None => bail!(
            "the run in {} is complete at step {its} (tip.max_nts = {}); \
             add --steps N to run N more steps",
            dir.display(),
            cfg.tip.max_nts
        ),
    };
    cfg.tip.max_nts = last - cfg.tip.nstart;
    let made_with = Formats::from_bits(data.output.formats);
    let formats = oo.formats.unwrap_or(made_with);
    if formats != made_with {
        bail!(
            "--format {} is not allowed with --restart: the run in {} writes {}, and a restart \
             goes on with the same formats (time.csv lists the saved steps of all of them)",
            formats.names().join(","),
            dir.display(),
            made_with.names().join(",")
        );
    }
    let save_every = data.output.save_every.max(1);
    let opts = RunOptions {
        out: dir.to_path_buf(),
        save_every,
        quiet,
    };
    crate::app::memory::check(&cfg)?;
    let summary = match cfg.example.dim() {
        1 => resume_dim::<1>(data, &cfg, formats, &opts, oo, last),
        2 => resume_dim::<2>(data, &cfg, formats, &opts, oo, last),
        _ => resume_dim::<3>(data, &cfg, formats, &opts, oo, last),
    };
    drop(lock);
    summary
}

fn resume_dim<const D: usize>(
    data: RestartData,
    cfg: &Config,
    formats: Formats,
    opts: &RunOptions,
    oo: &OutputOptions,
    last: usize,
) -> Result<RunSummary> {
    let at = RestartPoint {
        its: data.its,
        t: data.time,
        save_every: opts.save_every,
        nstart: cfg.tip.nstart,
    };
    let dt = data.dt;
    let sim = data.into_simulation::<D>(cfg)?;
    let writer = RunWriter::resume(&opts.out, cfg, formats, &sim.parts, at, dt)?;
    in_pool(|| drive(sim, writer, opts, oo, last))
}

/// The progress bar of steps `from..to` (hidden unless `show` and on a terminal; with
/// the `progress` feature only).
#[cfg(feature = "progress")]
fn progress_bar(show: bool, from: usize, to: usize) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressStyle};
    use std::io::IsTerminal;
    if !show || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(to as u64);
    let style = ProgressStyle::with_template("{bar:30} step {pos}/{len}  {msg}  ETA {eta}")
        .expect("a valid template");
    pb.set_style(style);
    pb.set_position(from as u64);
    pb.reset_eta();
    pb
}

/// Without the `progress` feature: a bar that draws nothing.
#[cfg(not(feature = "progress"))]
fn progress_bar(_show: bool, _from: usize, _to: usize) -> NoProgress {
    NoProgress
}

/// The progress bar of a build without the `progress` feature.
#[cfg(not(feature = "progress"))]
struct NoProgress;

#[cfg(not(feature = "progress"))]
impl NoProgress {
    fn abandon(&self) {}
    fn set_position(&self, _: u64) {}
    fn is_hidden(&self) -> bool {
        true
    }
    fn set_message(&self, _: String) {}
    fn finish_and_clear(&self) {}
}

/// Wall-clock seconds between two writes of the restart data at saved steps. The restart
/// data is written at the first saved step of a process, then at a saved step once this
/// long has passed, and always at the run's last step and when Ctrl-C stops it: a run
/// killed in between restarts from the last restart data and drops the steps saved after
/// it (`restart`). A short run that saves every step writes it twice, not once a step.
pub const CHECKPOINT_SECONDS: f64 = 1.0;

/// The time loop of a run: step, record, save, show progress, stop on the flag.
fn drive<const D: usize>(
    mut sim: Simulation<D>,
    mut writer: RunWriter,
    opts: &RunOptions,
    oo: &OutputOptions,
    last: usize,
) -> Result<RunSummary> {
    let cfg = sim.cfg.clone();
    let first = sim.its;
    let settings = OutputSettings {
        formats: writer.formats().bits(),
        save_every: opts.save_every,
    };
    // The state the run starts (or restarts) from must pass the checks of a step.
    sim.check().map_err(|e| {
        e.context(RunFailed(format!(
            "the state at step {first} in {} cannot be run",
            opts.out.display()
        )))
    })?;
    if oo.pass_times {
        match sim.engine_mut() {
            Some(e) => e.time_passes(true),
            None => eprintln!(
                "--pass-times: this run steps with the literal port (engine = \"literal\" or \
                 a scene the fast engine does not support), whose passes are not timed"
            ),
        }
    }
    let pb = progress_bar(oo.progress && !opts.quiet, first, last);
    let start = Instant::now();
    let dir = opts.out.display().to_string();
    // The last step whose files were handed to the writer, and the last whose restart
    // data was written (a restart's own step has both).
    let restarted = (first > cfg.tip.nstart).then_some(first);
    let mut last_saved = restarted;
    let mut last_restart = restarted;
    // An error writing a file, in words true to what the directory holds.
    let write_failed = |e: anyhow::Error, at: usize, restart: Option<usize>| {
        let what = match restart {
            Some(r) => format!(
                "{dir} holds the run up to step {r}, its last restart point: remove the cause \
                 and continue with `sphm run --restart {dir}`"
            ),
            None => {
                format!("no step of the run was saved in {dir}: remove the cause and run it again")
            }
        };
        e.context(WriteFailed(format!(
            "the run stopped at step {at}: a file could not be written; {what}"
        )))
    };
    // When the restart data was last written (None: not yet by this process).
    let mut last_checkpoint: Option<Instant> = None;
    let mut stopped = false;
    if first == last && first == cfg.tip.nstart {
        // No step to run (`--steps 0`): the initial state is the run's one saved step,
        // `step_00000` (the paper's Fig. 12 for the cavity).
        writer
            .save(&sim.parts, sim.its, sim.time, sim.dt)
            .and_then(|_| writer.flush())
            .and_then(|_| save_restart(&opts.out, &sim, &settings))
            .map_err(|e| write_failed(e, first, None))?;
        last_saved = Some(first);
        last_restart = Some(first);
    }
    while sim.its < last {
        let info = match sim.step() {
            Ok(info) => info,
            Err(e) => {
                pb.abandon();
                let saved = match last_saved {
                    Some(k) => {
                        format!("the run stopped; its saved steps, up to step {k}, are in {dir}")
                    }
                    None => {
                        format!("the run stopped before its first saved step ({dir} holds none)")
                    }
                };
                return Err(e.context(RunFailed(saved)));
            }
        };
        writer
            .record(&sim.parts, info.its, info.time)
            .map_err(|e| write_failed(e, info.its, last_restart))?;
        let stop_now = oo.stop.as_ref().is_some_and(|s| s.load(Ordering::SeqCst));
        if info.its % opts.save_every == 0 || info.its == last || stop_now {
            writer
                .save(&sim.parts, info.its, info.time, info.dt)
                .map_err(|e| write_failed(e, info.its, last_restart))?;
            last_saved = Some(info.its);
            let due = last_checkpoint
                .is_none_or(|t: Instant| t.elapsed().as_secs_f64() >= CHECKPOINT_SECONDS);
            if due || info.its == last || stop_now {
                // The restart data names only a step whose files are complete.
                writer
                    .flush()
                    .and_then(|_| save_restart(&opts.out, &sim, &settings))
                    .map_err(|e| write_failed(e, info.its, last_restart))?;
                last_restart = Some(info.its);
                last_checkpoint = Some(Instant::now());
            }
        }
        pb.set_position(info.its as u64);
        if !pb.is_hidden() {
            let rate = (info.its - first) as f64 / start.elapsed().as_secs_f64();
            pb.set_message(format!("t = {:.6e}  {rate:.1} steps/s", info.time));
        }
        if stop_now && info.its < last {
            stopped = true;
            break;
        }
    }
    pb.finish_and_clear();
    let mat_file = writer
        .finish(&sim.parts)
        .map_err(|e| write_failed(e, sim.its, last_restart))?;
    let wall = start.elapsed().as_secs_f64();
    let done = sim.its - first;
    if let Some(e) = sim.engine_mut().filter(|_| oo.pass_times) {
        eprintln!(
            "{} {}: the fast engine's passes, {} steps on {} threads (wall {wall:.3} s; the \
             pairs' candidate list built {} times)\n{}",
            cfg.example,
            cfg.profile,
            done,
            rayon::current_num_threads(),
            e.candidate_builds(),
            crate::engine::fast::clock::pass_table(e.pass_times(), done)
        );
    }
    if !opts.quiet {
        let from = if first > cfg.tip.nstart {
            format!(" (continued from step {first})")
        } else {
            String::new()
        };
        eprintln!(
            "{} {} ({}D): {} steps{from} to t = {}, {:.3} s; output in {}",
            cfg.example,
            cfg.profile,
            D,
            sim.its - first,
            sim.time,
            wall,
            opts.out.display()
        );
        if let Some(m) = &mat_file {
            eprintln!("SPHM results: {}", m.display());
        }
    }
    if stopped {
        eprintln!(
            "interrupted after step {} (t = {}): {} is complete; continue with \
             `sphm run --restart {}`",
            sim.its,
            sim.time,
            opts.out.display(),
            opts.out.display()
        );
    }
    Ok(RunSummary {
        steps: sim.its - first,
        last_step: sim.its,
        time: sim.time,
        wall_seconds: wall,
        stopped,
        mat_file,
    })
}
