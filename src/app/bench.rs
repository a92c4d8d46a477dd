//! Ports no original routine: `sphm bench`: run time against error, and scaling with the
//! number of particles.

use anyhow::{bail, Context, Result};

/// The most worker threads per core that `--threads` takes.
pub const THREADS_PER_CORE: usize = 4;

/// Use `threads` worker threads for all rayon work of this process (`--threads N`);
/// `None` keeps rayon's default (one per core, or `RAYON_NUM_THREADS`).
pub fn set_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        let most = THREADS_PER_CORE * cores;
        if n == 0 || n > most {
            bail!(
                "--threads {n} is not allowed: 1 to {most} ({THREADS_PER_CORE} x this \
                 machine's {cores} cores; more threads than that only share the cores, and \
                 each takes memory of its own)"
            );
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("cannot set up the thread pool")?;
    }
    Ok(())
}

use crate::app::config::{Config, EngineChoice};
use crate::app::profiles::{self, preset, PAIRS_PER_PARTICLE};
use crate::app::shock_error::l1_density_error;
use crate::app::simulation::Simulation;
use crate::examples::shear_cavity::{E0, RHO0};
use crate::parameters::Example;
use crate::particles::{Particles, WATER};
use crate::scene::walls::count_product;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The profiles of the tables.
pub const BENCH_PROFILES: [&str; 3] = ["sphm", "liu", "corrected"];
/// The shock tube's base resolution and number of steps (dt = 5e-3 to t = 0.2).
const SHOCK_N0: usize = 400;
const SHOCK_STEPS0: usize = 40;
const SHOCK_DT0: f64 = 5e-3;
/// Refinements: N = 400 * 2^k up to this.
pub const SHOCK_N_MAX: usize = 12800;
/// Steps of a scaling run.
pub const SCALING_STEPS: usize = 20;
/// Sizes of the scaling runs.
pub const SCALING_SIZES: [usize; 5] = [10_000, 31_684, 100_489, 316_969, 1_000_000];
/// Side of the scaling box in m (the cavity's).
const BOX_SIDE: f64 = 1e-3;

/// `sphm bench` options.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    pub out: PathBuf,
    pub profiles: Vec<String>,
    pub shock_n_max: usize,
    pub cavity_steps: usize,
    pub scaling: bool,
    pub scaling_max: usize,
    pub scaling_threads: Vec<usize>,
}

/// nproc, the CPU (model, family, clock, vector units) and the number of rayon threads.
pub fn machine_description() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| describe_cpu(&s))
        .unwrap_or_else(|| "unknown CPU".into());
    let nproc = std::thread::available_parallelism().map_or(1, |n| n.get());
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    format!(
        "{cpu}, nproc = {nproc}, rayon threads = {}, sphm {} ({build})",
        rayon::current_num_threads(),
        env!("CARGO_PKG_VERSION")
    )
}

/// The first processor of a `/proc/cpuinfo` text: its model name, then family, model and
/// stepping, the clock when read, and which of AVX2 and FMA it has. A VM's "model name"
/// alone (e.g. "AMD EPYC") does not say which generation the host is, and the hosts of a
/// cloud VM change between boots: the family and model do (AMD family 23 is Zen 1/2, 25 is
/// Zen 3/4), and so the tables say on what they were measured.
pub fn describe_cpu(cpuinfo: &str) -> Option<String> {
    let first = cpuinfo.split("\n\n").next()?;
    let field = |key: &str| {
        first.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == key).then(|| v.trim().to_string())
        })
    };
    let mut out = field("model name")?;
    let ids: Vec<String> = [
        ("family", "cpu family"),
        ("model", "model"),
        ("stepping", "stepping"),
    ]
    .iter()
    .filter_map(|(name, key)| field(key).map(|v| format!("{name} {v}")))
    .collect();
    if !ids.is_empty() {
        out += &format!(" ({})", ids.join(", "));
    }
    if let Some(mhz) = field("cpu MHz").and_then(|v| v.parse::<f64>().ok()) {
        out += &format!(", {mhz:.0} MHz");
    }
    if let Some(flags) = field("flags") {
        let has: Vec<&str> = ["avx2", "fma", "avx512f"]
            .into_iter()
            .filter(|f| flags.split_whitespace().any(|g| g == *f))
            .collect();
        out += &format!(
            ", {}",
            if has.is_empty() {
                "no AVX2".to_string()
            } else {
                has.join(" ")
            }
        );
    }
    Some(out)
}

/// Peak resident memory of this process (VmHWM) in KiB, if the kernel says.
pub fn peak_memory_kib() -> Option<u64> {
    status_kib("VmHWM:")
}

/// Current resident memory (VmRSS) in KiB.
pub fn resident_memory_kib() -> Option<u64> {
    status_kib("VmRSS:")
}

fn status_kib(key: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(key))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// One timed run.
#[derive(Clone, Debug)]
pub struct Timed<const D: usize> {
    pub particles: usize,
    pub steps: usize,
    pub wall: f64,
    pub sim: Simulation<D>,
}

impl<const D: usize> Timed<D> {
    /// Wall time per particle and step (s).
    pub fn per_particle_step(&self) -> f64 {
        self.wall / (self.particles as f64 * self.steps as f64)
    }
}

/// Run `cfg` for `cfg.tip.max_nts` steps, timing only the steps.
pub fn timed_run<const D: usize>(cfg: &Config) -> Result<Timed<D>> {
    let sim = Simulation::<D>::new(cfg)?;
    timed_steps(sim, cfg.tip.max_nts)
}

fn timed_steps<const D: usize>(mut sim: Simulation<D>, steps: usize) -> Result<Timed<D>> {
    let start = Instant::now();
    crate::engine::in_pool(|| (0..steps).try_for_each(|_| sim.step().map(|_| ())))?;
    Ok(Timed {
        particles: sim.parts.tnp(),
        steps,
        wall: start.elapsed().as_secs_f64(),
        sim,
    })
}

/// The shock tube's sizes up to `max_n`: N = 400, 800, 1600, ...
pub fn shock_sizes(max_n: usize) -> Vec<usize> {
    std::iter::successors(Some(SHOCK_N0), |n| n.checked_mul(2))
        .take_while(|&n| n <= max_n)
        .collect()
}

/// The shock tube of `profile` refined to `n` particles: same initial states, same 4:1
/// spacing, dt scaled with the spacing, to t = 0.2.
pub fn shock_tube_refined(profile: &str, n: usize) -> Result<Config> {
    let refine = n / SHOCK_N0;
    if refine * SHOCK_N0 != n || refine == 0 {
        bail!("shock-tube refinement: {n} particles is not a multiple of {SHOCK_N0}");
    }
    let mut cfg = preset(Example::ShockTube, profiles::profile(profile)?)?;
    cfg.geom.nrp = n;
    cfg.geom.max_nrp = cfg.geom.max_nrp.max(n);
    // (The presets' pairs per particle of geom.max_nrp, for the refined runs too.)
    cfg.sph.max_nia = cfg.sph.max_nia.max(count_product(PAIRS_PER_PARTICLE, n));
    cfg.tip.dt = SHOCK_DT0 / refine as f64;
    cfg.tip.max_nts = count_product(SHOCK_STEPS0, refine);
    cfg.validate()?;
    Ok(cfg)
}

/// A square of `n` (rounded down to a square number) particles of artificial water at
/// rest on a lattice, without walls: the cavity's fluid and method (corrected profile),
/// refined. Returns the configuration and the particles.
pub fn resting_box(n: usize) -> Result<(Config, Particles<2>)> {
    let side = (n as f64).sqrt().floor() as usize;
    if side < 2 {
        bail!("scaling box: {n} particles is too few (at least 4)");
    }
    let mut cfg = preset(Example::ShearCavity, crate::app::config::Profile::Corrected)?;
    cfg.sph.virtual_part = false;
    cfg.sph.ext_force = false;
    let nrp = count_product(side, side);
    cfg.geom.nrp = nrp;
    cfg.geom.max_nrp = nrp;
    cfg.sph.max_nia = count_product(PAIRS_PER_PARTICLE, nrp);
    crate::app::memory::check(&cfg)?;
    let dx = BOX_SIDE / side as f64;
    // The cavity's dt at its spacing, scaled with the viscous limit dt ~ h^2 / nu.
    let cavity_dx = BOX_SIDE / crate::examples::shear_cavity::MP as f64;
    cfg.tip.dt *= (dx / cavity_dx).powi(2);
    let mut p = Particles::<2>::zeros(nrp, 0);
    for a in 0..side {
        for b in 0..side {
            let k = a * side + b;
            p.x[k][0] = (a as f64 + 0.5) * dx;
            p.x[k][1] = (b as f64 + 0.5) * dx;
            p.rho[k] = RHO0;
            p.mass[k] = dx * dx * RHO0;
            p.e[k] = E0;
            p.hsml[k] = dx;
            p.part_type[k] = WATER;
        }
    }
    Ok((cfg, p))
}

/// One scaling run in this process, as a CSV line: particles, threads, steps, wall of
/// the [`SCALING_STEPS`] steps after the first, s per particle-step of those, peak KiB,
/// KiB resident before the particles were made, wall of the first step. The first step
/// is timed on its own: it allocates every buffer (page faults) and builds the first
/// neighbour lists, once per run (at 10^5 particles ~1.8 ordinary steps on one thread,
/// ~2.4 on two), so the steps after it are what a run's length multiplies.
pub fn scaling_one(n: usize) -> Result<String> {
    let before = resident_memory_kib().unwrap_or(0);
    let (cfg, parts) = resting_box(n).with_context(|| format!("bench-one {n}"))?;
    let sim = Simulation::from_particles(&cfg, parts);
    let first = timed_steps(sim, 1)?;
    let t = timed_steps(first.sim, SCALING_STEPS)?;
    let peak = peak_memory_kib().unwrap_or(0);
    Ok(format!(
        "{},{},{},{:.6},{:.4e},{},{},{:.6}",
        t.particles,
        rayon::current_num_threads(),
        t.steps,
        t.wall,
        t.per_particle_step(),
        peak,
        before,
        first.wall
    ))
}

fn write_file(dir: &Path, name: &str, text: &str) -> Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// `sphm bench`: the tables of run time against error; with `scaling`, the scaling runs
/// (each in a child process `exe bench-one N --threads T`, for its own peak memory).
pub fn bench(opts: &BenchOptions, exe: &Path) -> Result<String> {
    for p in &opts.profiles {
        if !BENCH_PROFILES.contains(&p.as_str()) {
            bail!("--profiles {p}: not allowed: one of {BENCH_PROFILES:?}");
        }
        profiles::profile(p)?;
    }
    if !opts.profiles.is_empty() && opts.shock_n_max < SHOCK_N0 {
        bail!(
            "--max-n {} is not allowed: the shock tube's tables start at N = {SHOCK_N0}; at \
             least {SHOCK_N0}",
            opts.shock_n_max
        );
    }
    // The finest run of each profile is checked first (its memory above all), so that
    // a --max-n too large is refused before the coarser runs, not after them.
    if let Some(&finest) = shock_sizes(opts.shock_n_max).last() {
        for p in &opts.profiles {
            shock_tube_refined(p, finest)
                .with_context(|| format!("--max-n {}", opts.shock_n_max))?;
        }
    }
    if opts.scaling && opts.scaling_max < SCALING_SIZES[0] {
        bail!(
            "--scaling-max {} is not allowed: the smallest scaling size is {}; at least that",
            opts.scaling_max,
            SCALING_SIZES[0]
        );
    }
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    let machine = machine_description();
    let mut report = format!("machine: {machine}\n\n");
    write_file(&opts.out, "machine.txt", &format!("{machine}\n"))?;

    if !opts.profiles.is_empty() {
        time_against_error(opts, &mut report)?;
    }
    if opts.scaling {
        scaling(opts, exe, &mut report)?;
    }
    write_file(&opts.out, "report.md", &report)?;
    Ok(report)
}

/// Runs shorter than this are repeated and their median wall time reported: one run of a
/// few milliseconds varies by +-20 % here (the 400-particle shock tube: 8.5 to 10.1 ms).
const SHORT_RUN_S: f64 = 0.1;

/// Short runs are repeated until they have taken this long together, at most
/// [`MAX_RUNS`] times.
const REPEAT_BUDGET_S: f64 = 1.0;

/// At most this many runs of one short case (odd: the median is one of them).
const MAX_RUNS: usize = 51;

/// [`timed_run`], repeated when short (see [`SHORT_RUN_S`]): the last run, with the median
/// wall time of all, and the number of runs. The runs are deterministic: only the time
/// differs.
fn timed_run_median(cfg: &Config) -> Result<(Timed<1>, usize)> {
    let mut t = timed_run(cfg)?;
    let mut walls = vec![t.wall];
    let mut spent = t.wall;
    while t.wall < SHORT_RUN_S && spent < REPEAT_BUDGET_S && walls.len() < MAX_RUNS {
        t = timed_run(cfg)?;
        walls.push(t.wall);
        spent += t.wall;
    }
    let runs = walls.len();
    t.wall = median(walls);
    Ok((t, runs))
}

/// The engines of the tables, side by side: the literal port and the fast engine.
const ENGINES: [EngineChoice; 2] = [EngineChoice::Literal, EngineChoice::Fast];

/// `cfg` stepped by `engine`; the fast engine first, for the pairs (the literal port finds
/// the same ones).
fn with_engine(cfg: &Config, engine: EngineChoice) -> Config {
    let mut c = cfg.clone();
    c.engine = engine;
    c
}

/// ns per pair and step of a run of `wall` s over `pair_steps` pairs.
fn ns_per_pair(wall: f64, pair_steps: Option<u64>) -> String {
    match pair_steps {
        Some(n) if n > 0 => format!("{:.1}", wall * 1e9 / n as f64),
        _ => "-".into(),
    }
}

/// The shock-tube and cavity tables, each configuration under both engines.
fn time_against_error(opts: &BenchOptions, report: &mut String) -> Result<()> {
    // Shock tube: time against L1 density error.
    let mut csv = String::from(
        "profile,engine,nnps,particles,steps,dt,wall_s,s_per_particle_step,ns_per_pair_step,l1_density_error,runs\n",
    );
    report.push_str(
        "shock tube to t = 0.2 (L1 = volume-weighted mean |rho - rho_exact|, |x| <= 0.4; runs \
         shorter than 0.1 s repeated, median wall time; the steps alone)\n\n\
         | profile | engine | NNPS | N | steps | wall [s] | per particle-step [ns] | per pair-step [ns] | L1 density error | runs |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    for profile in &opts.profiles {
        for n in shock_sizes(opts.shock_n_max) {
            let base = shock_tube_refined(profile, n)?;
            let mut pairs = None;
            for engine in ENGINES.iter().rev() {
                let cfg = with_engine(&base, *engine);
                let line = match timed_run_median(&cfg) {
                    Ok((t, runs)) => {
                        let l1 = l1_density_error(&t.sim.parts, t.sim.time);
                        pairs = t.sim.pair_steps().or(pairs);
                        let per_pair = ns_per_pair(t.wall, pairs);
                        let _ = writeln!(
                            csv,
                            "{profile},{engine},{},{n},{},{:e},{:.6},{:.4e},{per_pair},{:.6},{runs}",
                            cfg.sph.NNPS.code(),
                            t.steps,
                            cfg.tip.dt,
                            t.wall,
                            t.per_particle_step(),
                            l1
                        );
                        format!(
                            "| {profile} | {engine} | {} | {n} | {} | {:.4} | {:.0} | {per_pair} | {:.4} | {runs} |",
                            cfg.sph.NNPS.code(),
                            t.steps,
                            t.wall,
                            t.per_particle_step() * 1e9,
                            l1
                        )
                    }
                    Err(e) => {
                        let msg = format!("{e:#}").replace(',', ";");
                        let _ = writeln!(
                            csv,
                            "{profile},{engine},{},{n},,,,,,failed: {msg},",
                            cfg.sph.NNPS
                        );
                        format!(
                            "| {profile} | {engine} | {} | {n} | failed: {msg} | | | | | |",
                            cfg.sph.NNPS
                        )
                    }
                };
                eprintln!("{line}");
                report.push_str(&line);
                report.push('\n');
            }
        }
    }
    write_file(&opts.out, "shock_tube.csv", &csv)?;

    // Shear cavity.
    if opts.cavity_steps > 0 {
        let mut csv = String::from(
            "profile,engine,nnps,particles,steps,wall_s,s_per_particle_step,ns_per_pair_step\n",
        );
        let _ = write!(
            report,
            "\nshear cavity, {} steps\n\n| profile | engine | NNPS | N | wall [s] | per particle-step [ns] | per pair-step [ns] |\n|---|---|---|---|---|---|---|\n",
            opts.cavity_steps
        );
        for profile in &opts.profiles {
            let mut base = preset(Example::ShearCavity, profiles::profile(profile)?)?;
            base.tip.max_nts = opts.cavity_steps;
            let mut pairs = None;
            for engine in ENGINES.iter().rev() {
                let cfg = with_engine(&base, *engine);
                let t = timed_run::<2>(&cfg)?;
                pairs = t.sim.pair_steps().or(pairs);
                let per_pair = ns_per_pair(t.wall, pairs);
                let _ = writeln!(
                    csv,
                    "{profile},{engine},{},{},{},{:.6},{:.4e},{per_pair}",
                    cfg.sph.NNPS.code(),
                    t.particles,
                    t.steps,
                    t.wall,
                    t.per_particle_step()
                );
                let line = format!(
                    "| {profile} | {engine} | {} | {} | {:.3} | {:.0} | {per_pair} |",
                    cfg.sph.NNPS.code(),
                    t.particles,
                    t.wall,
                    t.per_particle_step() * 1e9
                );
                eprintln!("{line}");
                report.push_str(&line);
                report.push('\n');
            }
        }
        write_file(&opts.out, "cavity.csv", &csv)?;
    }

    Ok(())
}

/// Rounds of each scaling size (odd: the median is one of them). Every size runs them all,
/// the largest too (~40 s at 10^6 on this VM), since the speedup of two threads, the
/// issue's 1.7x target at 10^5 and up, is a ratio of two runs, and one pair of runs on a
/// shared machine gave 1.48x at 10^6 where three gave 1.7-1.8x.
const SCALING_RUNS: usize = 3;

/// One scaling run in a child process (`exe bench-one N --threads T`): its CSV line.
fn scaling_child(exe: &Path, n: usize, threads: usize) -> Result<String> {
    let out = std::process::Command::new(exe)
        .args([
            "bench-one",
            &n.to_string(),
            "--threads",
            &threads.to_string(),
        ])
        .output()
        .with_context(|| format!("cannot run {}", exe.display()))?;
    if !out.status.success() {
        bail!(
            "scaling run N = {n}, {threads} threads failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Field `k` of a [`scaling_one`] CSV line as a number (NaN if absent).
fn csv_field(line: &str, k: usize) -> f64 {
    line.split(',')
        .nth(k)
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(f64::NAN)
}

/// Wall time of the timed steps of a [`scaling_one`] line.
fn scaling_wall(line: &str) -> f64 {
    csv_field(line, 3)
}

/// The median of `x` (the upper one of an even count; NaN when empty).
fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    x.get(x.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The scaling runs, each in a child process. For each size the thread counts take turns,
/// [`SCALING_RUNS`] rounds (1, 2, 1, 2, ...), so that a slow stretch of a shared machine
/// falls on both; each thread count's row is its median run, and the speedup over one thread is the
/// median of the rounds' ratios, each of two runs side by side in time.
fn scaling(opts: &BenchOptions, exe: &Path, report: &mut String) -> Result<()> {
    let mut csv = String::from(
        "particles,threads,steps,wall_s,s_per_particle_step,peak_kib,start_kib,first_step_s,runs,speedup\n",
    );
    let _ = write!(
        report,
        "\nscaling: 2D water at rest (cavity method, corrected profile, fast engine), {SCALING_STEPS} steps \
         timed after the first (timed on its own); the thread counts run in turns, \
         {SCALING_RUNS} rounds, the median run shown; speedup: the median over the rounds of (one thread's wall) / (this one's)\n\n\
         | N | threads | wall [s] | per particle-step [ns] | first step [s] | peak memory [MiB] | bytes per particle (peak - start) / N | runs | speedup |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    let threads = &opts.scaling_threads;
    for &n in SCALING_SIZES.iter().filter(|&&n| n <= opts.scaling_max) {
        // rounds[r][t]: round r's run with threads[t].
        let rounds = (0..SCALING_RUNS)
            .map(|_| {
                threads
                    .iter()
                    .map(|&t| scaling_child(exe, n, t))
                    .collect::<Result<Vec<_>>>()
            })
            .collect::<Result<Vec<_>>>()?;
        let one = threads.iter().position(|&t| t == 1);
        for (t, &nt) in threads.iter().enumerate() {
            let mut lines: Vec<&String> = rounds.iter().map(|r| &r[t]).collect();
            lines.sort_by(|a, b| scaling_wall(a).total_cmp(&scaling_wall(b)));
            let runs = lines.len();
            let line = lines[runs / 2];
            let speedup = one.map_or(f64::NAN, |o| {
                median(
                    rounds
                        .iter()
                        .map(|r| scaling_wall(&r[o]) / scaling_wall(&r[t]))
                        .collect(),
                )
            });
            let _ = writeln!(csv, "{line},{runs},{speedup:.4}");
            let num = |k: usize| csv_field(line, k);
            let (np, peak, start) = (num(0), num(5), num(6));
            let row = format!(
                "| {np} | {nt} | {:.3} | {:.0} | {:.3} | {:.1} | {:.0} | {runs} | {} |",
                num(3),
                num(4) * 1e9,
                num(7),
                peak / 1024.0,
                (peak - start) * 1024.0 / np,
                if speedup.is_nan() {
                    "-".to_string()
                } else {
                    format!("{speedup:.2}")
                }
            );
            eprintln!("{row}");
            report.push_str(&row);
            report.push('\n');
        }
    }
    write_file(&opts.out, "scaling.csv", &csv)
}

#[cfg(test)]
mod tests {
    use super::{describe_cpu, median};

    #[test]
    fn median_is_the_middle_run() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![1.0, 4.0]), 4.0);
        assert!(median(vec![]).is_nan());
    }

    #[test]
    fn cpu_described_by_model_family_clock_and_vector_units() {
        let text = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\n\
                    model name\t: AMD EPYC\nstepping\t: 1\ncpu MHz\t\t: 2445.406\n\
                    flags\t\t: fpu sse2 fma avx avx2 bmi2\n\nprocessor\t: 1\ncpu family\t: 99\n";
        assert_eq!(
            describe_cpu(text).unwrap(),
            "AMD EPYC (family 25, model 1, stepping 1), 2445 MHz, avx2 fma"
        );
        assert_eq!(
            describe_cpu("model name : Old\nflags : sse2\n").unwrap(),
            "Old, no AVX2"
        );
        assert_eq!(describe_cpu("processor : 0\n"), None);
    }
}
