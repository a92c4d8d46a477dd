//! Ports no original routine (SPHM's driver is `Driver_SPHM.m`, here `sphm run`): the
//! `sphm` command line.

use anyhow::Result;
use clap::{Parser, Subcommand};
use sphm::app::compare::{compare, Source};
use sphm::app::output::Formats;
use sphm::app::run::{resolve, run_with, OutputOptions, RunOptions};
use sphm::app::stress::{stress, StressOptions};
use sphm::app::validate::{self, ShockOptions};
use sphm::app::validate_cavity::CavityOptions;
use sphm::app::validate_convergence::ConvergenceOptions;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "sphm",
    version,
    about = "Smoothed Particle Hydrodynamics: a faithful, fast port of SPHM and Liu & Liu"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run an example (shock-tube, shear-cavity, dam-collapse, box-3d, hydrostatic-tank,
    /// hydrostatic-tank-3d, floating-box, floating-box-3d) or a TOML configuration.
    Run {
        /// Example name or path of a .toml file (not with --restart).
        #[arg(required_unless_present = "restart", conflicts_with = "restart")]
        target: Option<String>,
        /// Profile: sphm, liu, corrected (default) or accurate.
        #[arg(long, conflicts_with = "restart")]
        profile: Option<String>,
        /// Override any key, e.g. --set sph.skf=2 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE", conflicts_with = "restart")]
        sets: Vec<String>,
        /// What steps the run: literal (the originals' arithmetic) or fast; default: the
        /// profile's (fast for corrected, literal for sphm and liu).
        #[arg(long, conflicts_with = "restart")]
        engine: Option<String>,
        /// Number of steps (overrides tip.max_nts; with --restart: steps to add).
        #[arg(long)]
        steps: Option<usize>,
        /// Output directory (default results/<example>-<profile>).
        #[arg(long, conflicts_with = "restart")]
        out: Option<PathBuf>,
        /// Save every K-th step (and the last) [default: every step of a run of up to
        /// 100 steps, else every ceil(steps/100)-th: about 100 saved steps].
        #[arg(long, conflicts_with = "restart")]
        save_every: Option<usize>,
        /// Output formats: csv (default), mat (SPHM's result file), vtk (ParaView);
        /// several as --format csv,vtk or repeated.
        #[arg(long, value_name = "FORMAT")]
        format: Vec<String>,
        /// Continue the run in DIR from its last saved step (--steps N: N more steps).
        #[arg(long, value_name = "DIR")]
        restart: Option<PathBuf>,
        /// Print nothing but errors (no progress bar).
        #[arg(long)]
        quiet: bool,
        /// Worker threads of the fast engine's parallel sums (engine = "fast"); default: all cores.
        #[arg(long)]
        threads: Option<usize>,
        /// Print where the fast engine's step time went, pass by pass, at the end.
        #[arg(long)]
        pass_times: bool,
    },
    /// Benchmarks: run time against error (shock tube refined, each profile), the shear
    /// cavity, and (--scaling) a 2D box from 10^4 to 10^6 particles; prints a table and
    /// writes CSV files into --out. --peers: side by side with the user's DualSPHysics 4.4
    /// and Liu & Liu's Fortran instead.
    Bench {
        /// Output directory of the CSV files.
        #[arg(long, default_value = "results/bench")]
        out: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Profiles, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "sphm,liu,corrected")]
        profiles: Vec<String>,
        /// Largest shock-tube refinement (400, 800, ... up to this).
        #[arg(long, default_value_t = sphm::app::bench::SHOCK_N_MAX)]
        max_n: usize,
        /// Steps of the shear cavity (0: skip it).
        #[arg(long, default_value_t = 10000)]
        cavity_steps: usize,
        /// Also run the scaling case (each size in a child process, 1 and 2 threads).
        #[arg(long)]
        scaling: bool,
        /// Largest scaling size.
        #[arg(long, default_value_t = 1_000_000)]
        scaling_max: usize,
        /// Skip the shock tube and cavity tables (with --scaling: scaling only).
        #[arg(long)]
        scaling_only: bool,
        #[command(flatten)]
        peers: sphm::app::peers::PeersOptions,
    },
    /// One scaling run (used by `sphm bench --scaling`): prints one CSV line.
    #[command(hide = true)]
    BenchOne {
        particles: usize,
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Compare a run step by step and field by field with SPHM's MAT-file (--mat) or
    /// with another run; exits with 1 when a relative difference exceeds --tol.
    Compare {
        /// Run directory (or .mat file) to check.
        a: PathBuf,
        /// Reference run directory (or .mat file); or give --mat.
        #[arg(required_unless_present = "mat", conflicts_with = "mat")]
        b: Option<PathBuf>,
        /// Reference: an SPHM result file (save_output's example_<n>_max_nts_<N>.mat).
        #[arg(long, value_name = "FILE")]
        mat: Option<PathBuf>,
        /// Largest allowed max|a-b|/max|b| of any field at any step.
        #[arg(long, default_value_t = sphm::app::compare::DEFAULT_TOL)]
        tol: f64,
    },
    /// Print the complete resolved configuration: as TOML (which `sphm run` reads back),
    /// or as SPHM's parameter script (--format matlab).
    Params {
        /// Example name or path of a .toml file.
        target: String,
        #[arg(long)]
        profile: Option<String>,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// toml (default), or matlab: SPHM's shock_tube_parameters.m /
        /// shear_cavity_parameters.m / dam_collapse_parameters.m with every switch set as
        /// SPHM names it.
        #[arg(long, default_value = "toml")]
        format: String,
    },
    /// Measure how right a run is: errors against exact and reference solutions.
    Validate {
        #[command(subcommand)]
        what: ValidateWhat,
    },
    /// Stress an example: largest stable dt vs the CFL estimate, random perturbation of
    /// the initial lattice, drift of mass, momentum and energy over a long run.
    Stress(StressOptions),
}

#[derive(Subcommand)]
enum ValidateWhat {
    /// Error norms against the exact Sod solution at t = 0.2, table, CSV and PNG (Fig. 11).
    ShockTube(ShockOptions),
    /// Shock-tube refinement sweep N = 400 2^k: L1 error, wall time, observed order.
    Convergence(ConvergenceOptions),
    /// The SPH cavity at steady state against a finite-difference reference (Re = 1), or
    /// with --re 100 against Ghia, Ghia & Shin (1982).
    ShearCavity(CavityOptions),
    /// Water at rest in a closed tank: pressure against depth per wall model.
    HydrostaticTank(sphm::app::validate_tank::TankOptions),
    /// A square box floating in the tank (Sec. 8): draft against Archimedes, tilt against
    /// the metacentric stability of a square prism (--dim 3: a cube in the 3D tank).
    FloatingBox {
        /// Dimension: 2 (floating-box) or 3 (floating-box-3d).
        #[arg(long, default_value_t = 2)]
        dim: usize,
        #[command(flatten)]
        opts: sphm::app::validate_bodies::BoxOptions,
    },
    /// The water column's surge front against Martin & Moyce (1952), three resolutions.
    DamCollapse(sphm::app::validate_dam::DamOptions),
}

use sphm::app::run::{exit_code, EXIT_FAILED, EXIT_INTERRUPTED};

/// The flag the Ctrl-C handler sets; a second Ctrl-C quits at once (every output file is
/// written atomically, so nothing is left half-written). Without the `ctrlc` feature the
/// flag is never set and Ctrl-C ends the process as the shell does.
#[cfg(not(feature = "ctrlc"))]
fn stop_flag() -> Arc<AtomicBool> {
    Arc::new(AtomicBool::new(false))
}

/// The flag the handler of Ctrl-C, SIGTERM and SIGHUP sets; a second signal quits at once
/// (every output file is written atomically, so nothing is left half-written).
#[cfg(feature = "ctrlc")]
fn stop_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    let installed = ctrlc::set_handler(move || {
        if f.swap(true, Ordering::SeqCst) {
            std::process::exit(EXIT_INTERRUPTED.into());
        }
        eprintln!(
            "\nstop signal (Ctrl-C, SIGTERM or SIGHUP): stopping after the current step \
             (Ctrl-C again to quit now)"
        );
    });
    if let Err(e) = installed {
        eprintln!("warning: Ctrl-C, SIGTERM and SIGHUP will not stop cleanly: {e}");
    }
    flag
}

fn main() -> ExitCode {
    match real_main() {
        Ok(code) => code,
        Err(e) => {
            eprintln!(
                "error: {}",
                sphm::app::messages::shortened(&format!("{e:#}"))
            );
            ExitCode::from(exit_code(&e))
        }
    }
}

fn real_main() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run {
            target,
            profile,
            mut sets,
            engine,
            steps,
            out,
            save_every,
            format,
            restart,
            quiet,
            threads,
            pass_times,
        } => {
            sphm::app::bench::set_threads(threads)?;
            sphm::app::simulation::QUIET.store(quiet, Ordering::Relaxed);
            let oo = OutputOptions {
                formats: if format.is_empty() {
                    None
                } else {
                    Some(Formats::parse(&format)?)
                },
                stop: Some(stop_flag()),
                progress: !quiet,
                pass_times,
            };
            let summary = if let Some(dir) = restart {
                sphm::app::run::restart(&dir, steps, quiet, &oo)?
            } else {
                let target = target.expect("clap requires a target without --restart");
                if let Some(e) = engine {
                    sets.push(format!("engine={e}"));
                }
                let cfg = resolve(&target, profile.as_deref(), &sets, steps)?;
                let out = out.unwrap_or_else(|| {
                    PathBuf::from("results").join(format!("{}-{}", cfg.example, cfg.profile))
                });
                let opts = RunOptions {
                    out,
                    save_every: save_every
                        .unwrap_or_else(|| sphm::app::run::default_save_every(cfg.tip.max_nts)),
                    quiet,
                };
                run_with(&cfg, &opts, &oo)?
            };
            if summary.stopped {
                return Ok(ExitCode::from(EXIT_INTERRUPTED));
            }
        }
        Command::Compare { a, b, mat, tol } => {
            if !(tol.is_finite() && tol >= 0.0) {
                anyhow::bail!("--tol {tol} is not allowed: a number >= 0, e.g. --tol 1e-10");
            }
            let reference = match (b, mat) {
                (_, Some(m)) => Source::mat(&m)?,
                (Some(b), None) => Source::open(&b)?,
                (None, None) => unreachable!("clap requires b or --mat"),
            };
            let result = compare(&Source::open(&a)?, &reference)?;
            print!("{}", result.report(tol));
            let worst = result.worst_rel();
            if worst.is_nan() || worst > tol {
                return Ok(ExitCode::from(EXIT_FAILED));
            }
        }
        Command::Bench {
            out,
            threads,
            profiles,
            max_n,
            cavity_steps,
            scaling,
            scaling_max,
            scaling_only,
            peers,
        } => {
            sphm::app::bench::set_threads(threads)?;
            if peers.peers {
                let counts = threads.map_or(vec![1, 2], |t| vec![t]);
                let exe = std::env::current_exe()?;
                print!("{}", sphm::app::peers::peers(&peers, &counts, &out, &exe)?);
                return Ok(ExitCode::SUCCESS);
            }
            let opts = sphm::app::bench::BenchOptions {
                out,
                profiles: if scaling_only { vec![] } else { profiles },
                shock_n_max: max_n,
                cavity_steps: if scaling_only { 0 } else { cavity_steps },
                scaling: scaling || scaling_only,
                scaling_max,
                scaling_threads: match threads {
                    Some(t) => vec![t],
                    None => vec![1, 2],
                },
            };
            let exe = std::env::current_exe()?;
            print!("{}", sphm::app::bench::bench(&opts, &exe)?);
        }
        Command::BenchOne { particles, threads } => {
            sphm::app::bench::set_threads(threads)?;
            println!("{}", sphm::app::bench::scaling_one(particles)?);
        }
        Command::Params {
            target,
            profile,
            sets,
            format,
        } => {
            let (cfg, derived) =
                sphm::app::run::resolve_derived(&target, profile.as_deref(), &sets, None)?;
            match format.as_str() {
                "toml" => print!(
                    "{}",
                    sphm::app::key_docs::note_derived(&cfg.to_toml(), &derived)
                ),
                "matlab" => {
                    let (script, cannot) = sphm::app::matlab::parameter_script(&cfg)?;
                    for c in &cannot {
                        eprintln!("warning: SPHM cannot be told {c}");
                    }
                    print!("{script}");
                }
                other => {
                    anyhow::bail!("--format {other} is not allowed with params: toml or matlab")
                }
            }
        }
        Command::Validate { what } => {
            // Each validation prints its table; the ones with targets exit 1 when a run
            // misses one, naming the runs, so a script sees the verdict.
            let missed: Vec<String> = match what {
                ValidateWhat::ShockTube(opts) => validate::shock_tube(&opts)?
                    .iter()
                    .flat_map(|r| r.missed_targets())
                    .collect(),
                ValidateWhat::Convergence(opts) => {
                    sphm::app::validate_convergence::convergence(&opts)?;
                    Vec::new()
                }
                ValidateWhat::ShearCavity(opts) if opts.re != 1.0 => {
                    let r = sphm::app::validate_ghia::ghia_cavity(&opts)?;
                    let missed = r.missed_targets();
                    if missed.is_empty() {
                        println!("the cavity at Re = 100 meets its targets");
                    }
                    missed
                }
                ValidateWhat::ShearCavity(opts) => {
                    // The targets are the accurate profile's (Sec. 6's walls at work).
                    let r = sphm::app::validate_cavity::shear_cavity(&opts)?;
                    if opts.profile() == "accurate" {
                        let missed = r.missed_targets();
                        if missed.is_empty() {
                            println!("the accurate cavity meets its targets");
                        }
                        missed
                    } else {
                        Vec::new()
                    }
                }
                ValidateWhat::HydrostaticTank(opts) => {
                    sphm::app::validate_tank::hydrostatic_tank(&opts)?
                        .iter()
                        .filter(|r| !r.passes())
                        .map(|r| format!("wall model {}", r.model))
                        .collect()
                }
                ValidateWhat::FloatingBox { dim, opts } => match dim {
                    2 => sphm::app::validate_bodies::floating_box(&opts)?,
                    3 => sphm::app::validate_bodies_3d::floating_box_3d(&opts)?,
                    _ => anyhow::bail!("--dim {dim} is not allowed: 2 or 3"),
                }
                .iter()
                .filter(|r| !r.passes())
                .map(|r| format!("relative density {}", r.relative_density))
                .collect(),
                ValidateWhat::DamCollapse(opts) => sphm::app::validate_dam::dam_collapse(&opts)?
                    .iter()
                    .filter(|r| !r.passes())
                    .map(|r| format!("{} at {} across", r.profile, r.cells))
                    .collect(),
            };
            if !missed.is_empty() {
                eprintln!("targets missed: {}", missed.join("; "));
                return Ok(ExitCode::from(EXIT_FAILED));
            }
        }
        Command::Stress(opts) => {
            stress(&opts)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
