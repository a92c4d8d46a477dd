//! The command line and the configuration: resolved parameters, output files, and the
//! errors a user sees for bad input (named key, value, what is allowed; no panic).

mod common;

use common::preset;
use sphm::app::config::{Config, Profile};
use sphm::parameters::Skf;
use std::path::PathBuf;
use std::process::{Command, Output};

fn sphm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(args)
        .output()
        .expect("runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn params_prints_the_complete_preset_that_reads_back() {
    for example in ["shock-tube", "shear-cavity", "dam-collapse", "box-3d"] {
        for profile in ["sphm", "liu", "corrected"] {
            if (example, profile) == ("dam-collapse", "liu") {
                continue; // refused: dam_collapse_runs_as_sphm_ships_it
            }
            let o = sphm(&["params", example, "--profile", profile]);
            assert!(o.status.success(), "{}", stderr(&o));
            let text = String::from_utf8(o.stdout).unwrap();
            let cfg = Config::from_toml_str(&text).unwrap();
            assert_eq!(cfg, preset(example, profile).unwrap());
        }
    }
    let text = String::from_utf8(sphm(&["params", "shock-tube"]).stdout).unwrap();
    assert!(text.contains("skf = 4"), "SPHM's quartic kernel:\n{text}");
    assert!(text.contains("profile = \"corrected\""));
    assert!(
        text.contains("# kernel: 1 cubic spline"),
        "keys are documented"
    );
}

#[test]
fn set_overrides_any_key_and_a_file_overrides_the_preset() {
    let o = sphm(&[
        "params",
        "shock-tube",
        "--profile",
        "liu",
        "--set",
        "sph.skf=2",
        "--set",
        "tip.dt=1e-3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cfg = Config::from_toml_str(&String::from_utf8(o.stdout).unwrap()).unwrap();
    assert_eq!(
        (cfg.sph.skf, cfg.tip.dt, cfg.profile),
        (Skf::Gauss, 1e-3, Profile::Liu)
    );

    let dir = tmp("file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("my.toml");
    std::fs::write(
        &file,
        "example = \"shock-tube\"\nprofile = \"sphm\"\n[sph]\nskf = 1\n[tip]\nmax_nts = 3\n",
    )
    .unwrap();
    let o = sphm(&["params", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let cfg = Config::from_toml_str(&String::from_utf8(o.stdout).unwrap()).unwrap();
    assert_eq!(
        (cfg.sph.skf, cfg.tip.max_nts, cfg.profile),
        (Skf::CubicSpline, 3, Profile::Sphm)
    );
    // --profile wins over the file's profile.
    let o = sphm(&["params", file.to_str().unwrap(), "--profile", "liu"]);
    let cfg = Config::from_toml_str(&String::from_utf8(o.stdout).unwrap()).unwrap();
    assert_eq!(
        (cfg.profile, cfg.sph.skf, cfg.sph.sle_sigma),
        (Profile::Liu, Skf::CubicSpline, 2.0)
    );
}

/// Without `--save-every` a short run saves every step and a long one about a hundred
/// (every ceil(steps/100)-th and the last): `time.csv` lists exactly the steps saved.
#[test]
fn default_save_interval_keeps_short_runs_whole_and_long_ones_near_a_hundred_steps() {
    let saved = |steps: usize| -> Vec<usize> {
        let out = tmp(&format!("default-save-{steps}"));
        let o = sphm(&[
            "run",
            "shear-cavity",
            "--steps",
            &steps.to_string(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let time = std::fs::read_to_string(out.join("time.csv")).unwrap();
        let listed: Vec<usize> = time
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap().parse().unwrap())
            .collect();
        for &s in &listed {
            assert!(out.join(format!("step_{s:05}.csv")).exists(), "step {s}");
        }
        let files = std::fs::read_dir(&out)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with("step_")
            })
            .count();
        assert_eq!(files, listed.len());
        listed
    };
    assert_eq!(saved(7), (1..=7).collect::<Vec<_>>());
    let long = saved(250);
    let mut expected: Vec<usize> = (3..=249).step_by(3).collect();
    expected.push(250);
    assert_eq!(long, expected);
}

#[test]
fn run_writes_step_files_time_and_resolved_config() {
    let out = tmp("run");
    let o = sphm(&[
        "run",
        "shock-tube",
        "--profile",
        "sphm",
        "--steps",
        "4",
        "--save-every",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "restart.bin",
            "run.toml",
            "step_00002.csv",
            "step_00004.csv",
            "time.csv"
        ]
    );
    let step = std::fs::read_to_string(out.join("step_00004.csv")).unwrap();
    assert!(step.starts_with("x,v,rho,p,e,hsml\n"));
    assert_eq!(step.lines().count(), 401);
    let time = std::fs::read_to_string(out.join("time.csv")).unwrap();
    assert_eq!(time, "step,t,dt\n2,0.01,0.005\n4,0.02,0.005\n");
    let cfg =
        Config::from_toml_str(&std::fs::read_to_string(out.join("run.toml")).unwrap()).unwrap();
    assert_eq!(cfg.tip.max_nts, 4);
    // Numbers round-trip: the file holds the exact doubles of the run.
    let first: Vec<f64> = step
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 6);

    let out2 = tmp("run2d");
    let o = sphm(&[
        "run",
        "shear-cavity",
        "--steps",
        "1",
        "--out",
        out2.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let step = std::fs::read_to_string(out2.join("step_00001.csv")).unwrap();
    assert!(step.starts_with("x,y,vx,vy,rho,p,e,hsml\n"));
    assert_eq!(step.lines().count(), 1601, "real particles only");
    let out3 = tmp("run3d");
    let o = sphm(&[
        "run",
        "box-3d",
        "--steps",
        "1",
        "--out",
        out3.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let step = std::fs::read_to_string(out3.join("step_00001.csv")).unwrap();
    assert!(step.starts_with("x,y,z,vx,vy,vz,rho,p,e,hsml\n"));
}

/// SPHM's example 3 from the command line: its parameter script as SPHM's, a run under
/// the `sphm` profile (literal port) and the default one (the water column, on the fast
/// engine), the output of a 2D example, and the `liu`
/// profile refused.
#[test]
fn dam_collapse_runs_as_sphm_ships_it() {
    let o = sphm(&[
        "params",
        "dam-collapse",
        "--profile",
        "sphm",
        "--format",
        "matlab",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = String::from_utf8(o.stdout).unwrap();
    for line in [
        "% dam_collapse_parameters.m:",
        "set sph.example = 3",
        "% SPHM runs exactly this configuration.",
        "tip.dt = 0.001;",
        "tip.max_nts = 10000;",
        "flp.fluid_type = 1;",
        "sph.sle = 1;",
        "sph.skf = 4;",
        "sph.avg_velocity = true;",
        "sph.normalized_density = true;",
        "sph.gravity_force = true;",
        "sph.virtual_part = true;",
    ] {
        assert!(script.contains(line), "{line:?} missing:\n{script}");
    }

    let out = tmp("dam-sphm");
    let o = sphm(&[
        "run",
        "dam-collapse",
        "--profile",
        "sphm",
        "--steps",
        "3",
        "--format",
        "csv,mat",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let step = std::fs::read_to_string(out.join("step_00003.csv")).unwrap();
    assert!(step.starts_with("x,y,vx,vy,rho,p,e,hsml\n"), "{step:.80}");
    assert_eq!(step.lines().count(), 401, "the 400 real particles");
    assert!(out.join("example_3_max_nts_3.mat").exists());
    let time = std::fs::read_to_string(out.join("time.csv")).unwrap();
    assert_eq!(
        time,
        "step,t,dt\n1,0.001,0.001\n2,0.002,0.001\n3,0.003,0.001\n"
    );

    let out = tmp("dam-corrected");
    let o = sphm(&[
        "run",
        "dam-collapse",
        "--steps",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stderr(&o).contains("does not support"),
        "the water column steps on the fast engine: {}",
        stderr(&o)
    );
    let step = std::fs::read_to_string(out.join("step_00002.csv")).unwrap();
    assert_eq!(
        step.lines().count(),
        3201,
        "the water column's 40 x 80 particles"
    );

    let o = sphm(&["run", "dam-collapse", "--profile", "liu", "--steps", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("profile liu has no example dam-collapse")
            && err.contains("sphm or corrected"),
        "{err}"
    );
}

/// Each bad input: exit code 1, no panic, and a message naming what is wrong.
#[test]
fn bad_input_gets_a_clear_error() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["params", "shock-tube", "--set", "sph.skf=7"],
            &["sph.skf = 7", "1 (cubic spline)", "4 (quartic)"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.skff=1"],
            &["unknown key `sph.skff`", "\"skf\""],
        ),
        (
            &["params", "shock-tube", "--set", "sph.skf=\"x\""],
            &["sph.skf", "expected an integer"],
        ),
        (
            &["params", "shock-tube", "--set", "tip.dt=-1"],
            &["tip.dt = -1", "> 0"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.epsilon=1e308"],
            &["sph.epsilon = 1e308 is not allowed", "0 <= epsilon <= 1"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.dd=-3e-300"],
            &["sph.dd = -3e-300 is not allowed", ">= 0"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.part_approx=3"],
            &["sph.part_approx = 3"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.sle=3"],
            &["sph.sle = 3"],
        ),
        (
            &["params", "shock-tube", "--set", "tip.ts_type=4"],
            &["tip.ts_type = 4"],
        ),
        (
            &["params", "shock-tube", "--set", "geom.nsym=3"],
            &["geom.nsym = 3"],
        ),
        (
            &["params", "shock-tube", "--set", "geom.dim=2"],
            &["geom.dim = 2", "1-dimensional"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.virtual_part=true"],
            &["sph.virtual_part", "shear-cavity"],
        ),
        (
            &["params", "shock-tube", "--set", "quirks.layout=\"matlab\""],
            &[
                "quirks.layout",
                "\"sphm\" (SPHM's setup scripts)",
                "\"liu\" (Liu & Liu's input.f and virt_part.f)",
            ],
        ),
        (
            &["params", "shock-tube", "--profile", "fortran"],
            &["profile \"fortran\"", "sphm"],
        ),
        (
            &["params", "dam-break"],
            &["example \"dam-break\"", "shock-tube"],
        ),
        (
            &["params", "shock-tube", "--set", "skf"],
            &["expected key=value"],
        ),
        (
            &[
                "params",
                "shock-tube",
                "--profile",
                "sphm",
                "--set",
                "tip.ts_type=2",
            ],
            &["tip.ts_type = 2", "sph.ext_force"],
        ),
        (
            &[
                "params",
                "shear-cavity",
                "--profile",
                "sphm",
                "--set",
                "sph.boundary_force_approach=2",
            ],
            &["boundary_force_approach = 2", "unit_normal"],
        ),
        (
            &["params", "/nonexistent/x.toml"],
            &["cannot read configuration"],
        ),
        (
            &[
                "run",
                "shock-tube",
                "--save-every",
                "0",
                "--out",
                "/tmp/sphm-never",
            ],
            &["--save-every 0"],
        ),
    ];
    for (args, needles) in cases {
        let o = sphm(args);
        let err = stderr(&o);
        // Exit code 2: bad input (1 is a failed run or comparison).
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        for n in *needles {
            assert!(
                err.contains(n),
                "{args:?}: error should mention {n:?}:\n{err}"
            );
        }
    }
}

#[test]
fn a_blow_up_stops_at_its_step_and_keeps_what_was_written() {
    let out = tmp("blowup");
    let o = sphm(&[
        "run",
        "shock-tube",
        "--profile",
        "liu",
        "--set",
        "sph.sle=1",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    // Exit code 1: the run became unstable. Liu & Liu's h = 2 (m/rho) sets a particle
    // beyond the gas's speed limit (twice its escape speed) at step 4, a step before the
    // first particle leaves the tube's scene.
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("unstable at step 4") && err.contains("particle 316 moves at |v|"),
        "{err}"
    );
    assert!(out.join("step_00003.csv").exists());
    assert!(!out.join("step_00004.csv").exists());
}

/// `sphm bench --scaling`: each size's thread counts in turns, the table and the CSV with
/// the paired speedup over one thread (1 for one thread itself), and the machine named.
#[test]
fn bench_scaling_writes_the_table_with_the_paired_speedup() {
    let out = tmp("bench");
    let o = sphm(&[
        "bench",
        "--scaling-only",
        "--scaling-max",
        "10000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("scaling.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "particles,threads,steps,wall_s,s_per_particle_step,peak_kib,start_kib,first_step_s,runs,speedup"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2, "one size, 1 and 2 threads: {csv}");
    for (row, threads) in rows.iter().zip(["1", "2"]) {
        assert_eq!((row[0], row[1], row[2]), ("10000", threads, "20"), "{csv}");
        assert_eq!(row[8], "3", "three rounds: {csv}");
        let speedup: f64 = row[9].parse().unwrap();
        assert!(speedup > 0.0 && speedup.is_finite(), "{csv}");
    }
    assert_eq!(rows[0][9], "1.0000", "one thread against itself");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.starts_with("machine: "), "{report}");
    assert!(report.contains("| 10000 | 2 |"), "{report}");
    assert!(out.join("machine.txt").exists());
}

/// A resolution no memory holds is refused by its key before anything is built or
/// written (it aborted in an allocation); one past what a usize or TOML counts too.
#[test]
fn a_resolution_too_large_for_memory_is_refused_by_its_key() {
    for (example, set) in [
        ("hydrostatic-tank", "geom.tank_rows=100000000"),
        ("floating-box-3d", "geom.tank_rows=9000000000000000000"),
        ("dam-collapse", "geom.column_cells=100000000"),
    ] {
        let out = tmp("too-large");
        let key = set.split('=').next().unwrap();
        let o = sphm(
            &["run", example, "--steps", "1", "--set", set, "--out"]
                .iter()
                .copied()
                .chain([out.to_str().unwrap()])
                .collect::<Vec<_>>(),
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{example} {set}: {err}");
        assert!(
            err.contains(&format!("{key} = ")) && err.contains("is too large: its "),
            "{example} {set}: {err}"
        );
        assert!(!out.exists(), "{example} {set}: wrote {}", out.display());
    }
    let o = sphm(&[
        "run",
        "shock-tube",
        "--set",
        "geom.max_nrp=100000000000000",
        "--set",
        "geom.nrp=10000000000000",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("geom.nrp = 10000000000000 is too large"));
}

/// `--pass-times`: the fast engine's table, a row a pass and the step's total, the same
/// files as without it; a literal run says its passes are not timed.
#[test]
fn pass_times_tables_the_engine_step_and_changes_no_number() {
    let (timed, plain, literal) = (tmp("pass-timed"), tmp("pass-plain"), tmp("pass-literal"));
    let run = |dir: &PathBuf, extra: &[&str]| {
        let mut args = vec!["run", "shear-cavity", "--steps", "20", "--quiet", "--out"];
        args.push(dir.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = sphm(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let table = run(&timed, &["--pass-times"]);
    for row in [
        "| pairs",
        "| density |",
        "| momentum |",
        "| step |",
        "20 steps on",
    ] {
        assert!(table.contains(row), "{row} missing from:\n{table}");
    }
    assert!(run(&plain, &[]).is_empty());
    let a = std::fs::read(timed.join("step_00020.csv")).unwrap();
    assert_eq!(a, std::fs::read(plain.join("step_00020.csv")).unwrap());
    let note = run(&literal, &["--pass-times", "--engine", "literal"]);
    assert!(note.contains("not timed"), "{note}");
}
