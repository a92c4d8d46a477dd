//! What a hostile but ordinary user does, through the command line: each case gives a
//! clear error naming what is wrong and what is allowed, with the documented exit code
//! (0 ok, 1 a comparison beyond tolerance or an unstable run, 2 bad input or unreadable
//! data), never a panic, and nothing already written is lost.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sphm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(args)
        .output()
        .expect("runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-robust-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `args` exit with `code` and an error on stderr that mentions every one of `needles`,
/// without a panic.
fn expect(args: &[&str], code: i32, needles: &[&str]) -> String {
    let o = sphm(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{args:?} panicked:\n{err}");
    assert_eq!(o.status.code(), Some(code), "{args:?}:\n{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {n:?} missing in:\n{err}");
    }
    err
}

/// A run of `steps` steps of `example` into `dir`, which must succeed.
fn run(example: &str, steps: &str, dir: &Path, extra: &[&str]) {
    let mut args = vec!["run", example, "--steps", steps, "--out", s(dir), "--quiet"];
    args.extend_from_slice(extra);
    let o = sphm(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn configuration_values_out_of_range_are_named() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "shock-tube", "--set", "tip.nstart=3", "--steps", "2"],
            &["tip.nstart = 3 is not allowed", "--restart"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.skf=-1"],
            &[
                "sph.skf = -1 is not allowed",
                "1 (cubic spline)",
                "4 (quartic)",
            ],
        ),
        (
            &["params", "shock-tube", "--set", "tip.dt=1e-400"],
            &["tip.dt = 1e-400 is not allowed", "underflows to 0"],
        ),
        (
            &["params", "shock-tube", "--set", "tip.dt=1e400"],
            &["tip.dt = 1e400 is not allowed", "overflows"],
        ),
        (
            &["params", "shock-tube", "--set", "geom.nrp=-5"],
            &["geom.nrp = -5 is not allowed", "a whole number >= 0"],
        ),
        (
            &["params", "shock-tube", "--set", "sph.NNPS=3"],
            &["sph.NNPS = 3 is not allowed", "tree"],
        ),
        (
            &["params", "shear-cavity", "--set", "flp.eta=-0.5"],
            &["flp.eta = -0.5 is not allowed", "a finite number > 0"],
        ),
        (
            &["params", "shear-cavity", "--set", "flp.eta=inf"],
            &["flp.eta = inf is not allowed", "a finite number > 0"],
        ),
        (
            &["params", "shear-cavity", "--set", "flp.eta=\"thin\""],
            &["flp.eta", "thin"],
        ),
        (
            &["run", "shock-tube", "--steps", "9223372036854775808"],
            &[
                "tip.max_nts = 9223372036854775808 is not allowed",
                "at most",
            ],
        ),
    ];
    for (args, needles) in cases {
        expect(args, 2, needles);
    }
}

#[test]
fn runs_that_blow_up_stop_at_their_first_bad_step() {
    // The 1 mm box at dt = 1 s: it leaves its scene in the first step.
    let dir = tmp("box");
    expect(
        &[
            "run",
            "box-3d",
            "--set",
            "tip.dt=1",
            "--steps",
            "5",
            "--out",
            s(&dir),
            "--quiet",
        ],
        1,
        &["unstable at step 1", "particle", "left the scene"],
    );
    // The cavity at dt = 5e-4 (ten times its step): stopped where a particle first
    // crosses a wall or outruns the sound speed, not three steps later.
    let dir = tmp("cavity");
    let err = expect(
        &[
            "run",
            "shear-cavity",
            "--set",
            "tip.dt=5e-4",
            "--steps",
            "40",
            "--out",
            s(&dir),
            "--quiet",
        ],
        1,
        &["unstable at step", "particle"],
    );
    let step: usize = err
        .split("unstable at step ")
        .nth(1)
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.parse().ok())
        .expect("the step");
    assert!(step <= 34, "stopped at step {step}: {err}");
    // The steps before stay, the step that went bad is not written.
    assert!(dir.join(format!("step_{:05}.csv", step - 1)).exists());
    assert!(!dir.join(format!("step_{step:05}.csv")).exists());
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn compare_of_damaged_or_diverging_data_fails_with_the_right_code() {
    let a = tmp("cmp-a");
    run("shock-tube", "4", &a, &[]);
    // An infinity in one run is no agreement (exit 1, a comparison beyond tolerance).
    let b = tmp("cmp-b");
    run("shock-tube", "4", &b, &[]);
    let file = b.join("step_00002.csv");
    let text = fs::read_to_string(&file).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let rest = lines[5].split_once(',').unwrap().1.to_string();
    lines[5] = format!("inf,{rest}");
    fs::write(&file, lines.join("\n") + "\n").unwrap();
    let o = sphm(&["compare", s(&a), s(&b)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("FAIL: worst relative difference inf"));
    // A step file without one of its columns: a damaged file (exit 2).
    let cut: Vec<String> = text
        .lines()
        .map(|l| l.split(',').take(4).collect::<Vec<_>>().join(","))
        .collect();
    fs::write(&file, cut.join("\n") + "\n").unwrap();
    expect(&["compare", s(&a), s(&b)], 2, &["step 2 has the fields"]);
    // MAT-files that are not: empty, text, a directory, truncated.
    let mat = b.join("x.mat");
    fs::write(&mat, b"").unwrap();
    expect(
        &["compare", s(&a), "--mat", s(&mat)],
        2,
        &["not a readable MAT-file"],
    );
    fs::write(&mat, b"hello\n").unwrap();
    expect(
        &["compare", s(&a), "--mat", s(&mat)],
        2,
        &["not a readable MAT-file"],
    );
    expect(
        &["compare", s(&a), "--mat", s(&b)],
        2,
        &["cannot read the MAT-file"],
    );
    let c = tmp("cmp-c");
    run("shock-tube", "4", &c, &["--format", "csv,mat"]);
    let full = fs::read(c.join("example_1_max_nts_4.mat")).unwrap();
    fs::write(&mat, &full[..full.len() / 2]).unwrap();
    expect(
        &["compare", s(&a), "--mat", s(&mat)],
        2,
        &["not a readable MAT-file"],
    );
    for d in [a, b, c] {
        let _ = fs::remove_dir_all(d);
    }
}

#[test]
fn restart_trusts_nothing_it_reads() {
    let dir = tmp("restart");
    run("shock-tube", "4", &dir, &[]);
    let toml = dir.join("run.toml");
    let good = fs::read_to_string(&toml).unwrap();
    // An edited dt: the run is not the one the data belongs to.
    fs::write(&toml, good.replace("dt = 0.005", "dt = 0.004")).unwrap();
    expect(
        &["run", "--restart", s(&dir), "--steps", "2", "--quiet"],
        2,
        &["run.toml differs", "tip.dt"],
    );
    // A particle count that run.toml does not make (405 particles for 400).
    fs::write(&toml, good.replace("nrp = 400", "nrp = 405")).unwrap();
    expect(
        &["run", "--restart", s(&dir), "--steps", "2", "--quiet"],
        2,
        &["geom.nrp"],
    );
    fs::write(&toml, &good).unwrap();
    // Other formats than the run's: refused, the CSV steps go on.
    expect(
        &[
            "run",
            "--restart",
            s(&dir),
            "--steps",
            "2",
            "--format",
            "vtk",
            "--quiet",
        ],
        2,
        &["--format vtk is not allowed with --restart", "writes csv"],
    );
    // A step count that would end beyond what run.toml can hold.
    expect(
        &[
            "run",
            "--restart",
            s(&dir),
            "--steps",
            "18446744073709551615",
            "--quiet",
        ],
        2,
        &["--steps 18446744073709551615 is not allowed"],
    );
    // A particle count in restart.bin overwritten by 2^40: damaged data, no allocation.
    let bin = dir.join("restart.bin");
    let mut data = fs::read(&bin).unwrap();
    let n = data.len();
    data[n / 2..n / 2 + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    fs::write(&bin, &data).unwrap();
    expect(
        &["run", "--restart", s(&dir), "--steps", "2", "--quiet"],
        2,
        &["not valid restart data"],
    );
    // Nothing was lost: the four saved steps are still there.
    for k in 1..=4 {
        assert!(dir.join(format!("step_{k:05}.csv")).exists(), "step {k}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_new_run_into_an_older_runs_directory_replaces_it() {
    let dir = tmp("older");
    run("shock-tube", "12", &dir, &["--format", "csv,vtk"]);
    run("shock-tube", "5", &dir, &[]);
    for k in 6..=12 {
        assert!(
            !dir.join(format!("step_{k:05}.csv")).exists(),
            "step {k} left"
        );
        assert!(
            !dir.join(format!("step_{k:05}.vtu")).exists(),
            "vtu {k} left"
        );
    }
    assert!(!dir.join("run.pvd").exists());
    let time = fs::read_to_string(dir.join("time.csv")).unwrap();
    assert_eq!(time.lines().count(), 1 + 5, "{time}");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn validate_stress_and_bench_refuse_meaningless_settings() {
    expect(
        &["validate", "shock-tube", "--set", "tip.dt=0.4"],
        2,
        &["tip.dt = 0.4 is not allowed here", "fewer than 10 steps"],
    );
    expect(
        &["validate", "shock-tube", "--set", "tip.max_nts=3"],
        2,
        &["--set tip.max_nts=3 is not allowed", "t = 0.2"],
    );
    expect(
        &["validate", "shear-cavity", "--re", "7"],
        2,
        &["--re 7 is not allowed: 1 or 100"],
    );
    expect(
        &[
            "validate",
            "shear-cavity",
            "--re",
            "100",
            "--set",
            "flp.eta=1e-4",
        ],
        2,
        &["--set flp.eta=1e-4 is not allowed with --re 100"],
    );
    expect(
        &["stress", "shock-tube", "--steps", "0"],
        2,
        &["--steps 0 is not allowed"],
    );
    expect(
        &["bench", "--max-n", "0", "--cavity-steps", "0"],
        2,
        &["--max-n 0 is not allowed", "400"],
    );
    // More doublings than a meaningful trial allows: the sweep stops where a trial would
    // take fewer than ten steps, and says that the limit lies beyond.
    let o = sphm(&[
        "stress",
        "box-3d",
        "--test",
        "dt",
        "--max-doublings",
        "12",
        "--profile",
        "corrected",
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !out.contains("largest stable dt 2.048"),
        "a one-step trial counted: {out}"
    );
}

#[test]
fn steps_zero_writes_the_initial_state() {
    let dir = tmp("zero");
    run("shear-cavity", "0", &dir, &["--format", "csv,vtk"]);
    let text = fs::read_to_string(dir.join("step_00000.csv")).unwrap();
    assert_eq!(text.lines().count(), 1 + 1600);
    assert!(dir.join("step_00000.vtu").exists());
    assert_eq!(
        fs::read_to_string(dir.join("time.csv")).unwrap(),
        "step,t,dt\n0,0.0,0.00005\n"
    );
    // ... and a run continues from it.
    let o = sphm(&["run", "--restart", s(&dir), "--steps", "1", "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("step_00001.csv").exists());
    let _ = fs::remove_dir_all(&dir);
}

/// `args` under an address-space limit of 4 GB (`ulimit -v 4000000`), as a user's shell
/// would run them.
fn limited(args: &[&str]) -> Output {
    let line = std::iter::once(env!("CARGO_BIN_EXE_sphm").to_string())
        .chain(args.iter().map(|a| format!("'{a}'")))
        .collect::<Vec<_>>()
        .join(" ");
    Command::new("sh")
        .args(["-c", &format!("ulimit -v 4000000 && exec {line}")])
        .output()
        .expect("runs")
}

#[test]
fn sizes_past_memory_or_time_are_refused_by_their_key_within_seconds() {
    let dir = tmp("sizes");
    let out = ["--out", s(&dir)];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "hydrostatic-tank", "--set", "sph.hsml_factor=1e-20"],
            &["sph.hsml_factor = 1e-20 is not allowed", "at least 1/kappa"],
        ),
        (
            &[
                "run",
                "shear-cavity",
                "--set",
                "walls.model=2",
                "--set",
                "sph.hsml_factor=1e-300",
            ],
            &["sph.hsml_factor = 1e-300 is not allowed"],
        ),
        (
            &[
                "run",
                "hydrostatic-tank",
                "--profile",
                "accurate",
                "--set",
                "sph.hsml_factor=100",
            ],
            &["sph.hsml_factor = 100 is too large", "GB"],
        ),
        (
            &[
                "run",
                "hydrostatic-tank",
                "--profile",
                "accurate",
                "--set",
                "walls.layers=99999999",
            ],
            &["walls.layers = 99999999 is too large"],
        ),
        (
            &["run", "hydrostatic-tank", "--set", "walls.spacing=0.001"],
            &["walls.spacing = 0.001 is too small"],
        ),
        (
            &[
                "run",
                "hydrostatic-tank",
                "--profile",
                "accurate",
                "--set",
                "walls.spacing=1e-300",
            ],
            &["walls.spacing = 1e-300 is too small"],
        ),
        (
            &[
                "run",
                "shock-tube",
                "--set",
                "tip.max_nts=9223372036854775807",
            ],
            &["tip.max_nts", "pair-steps", "at most"],
        ),
    ];
    for (args, needles) in cases {
        let mut a = args.to_vec();
        a.extend_from_slice(&out);
        // (`--steps` would replace a tip.max_nts that the case sets.)
        if !a.iter().any(|x| x.starts_with("tip.max_nts=")) {
            a.extend_from_slice(&["--steps", "3"]);
        }
        let start = std::time::Instant::now();
        let o = limited(&a);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            !err.contains("panicked") && !err.contains("memory allocation"),
            "{a:?}: {err}"
        );
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        for n in *needles {
            assert!(err.contains(n), "{a:?}: {n:?} missing in {err}");
        }
        assert!(err.len() < 1000, "{a:?}: a message of {} bytes", err.len());
        assert!(
            start.elapsed().as_secs() < 30,
            "{a:?} took {:?}",
            start.elapsed()
        );
    }
    let commands: &[(&[&str], &str)] = &[
        (
            &["validate", "shear-cavity", "--grid", "100000"],
            "--grid 100000 is not allowed",
        ),
        (
            &["validate", "shear-cavity", "--grid", "4294967296"],
            "--grid 4294967296 is not allowed",
        ),
        (
            &["validate", "floating-box", "--t-end", "1e300"],
            "--t-end 1e300 is not allowed",
        ),
        (
            &["validate", "hydrostatic-tank", "--t-end", "1e300"],
            "--t-end 1e300 is not allowed",
        ),
        (
            &[
                "stress",
                "shock-tube",
                "--profile",
                "corrected",
                "--test",
                "drift",
                "--long-factor",
                "99999999999999",
            ],
            "--long-factor 99999999999999 is not allowed",
        ),
        (
            &["bench", "--threads", "1000"],
            "--threads 1000 is not allowed",
        ),
    ];
    for (args, needle) in commands {
        let mut a = args.to_vec();
        a.extend(["--out", s(&dir)]);
        let o = limited(&a);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    // A large h in a tank of virtual walls is a legitimate run: every pair, 3 steps.
    let o = limited(&[
        "run",
        "hydrostatic-tank",
        "--set",
        "sph.hsml_factor=100",
        "--out",
        s(&dir),
        "--steps",
        "3",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(dir.join("step_00003.csv").exists());
    let _ = fs::remove_dir_all(&dir);
}

/// `args` (a `run` into a fresh directory) refused with exit 2, an error that mentions
/// every one of `needles`, at most `longest` bytes, and nothing written.
fn refused_before_writing(args: &[&str], needles: &[&str], longest: usize) {
    let dir = tmp("refused");
    let mut a = args.to_vec();
    a.extend_from_slice(&["--out", s(&dir), "--steps", "3", "--quiet"]);
    let err = expect(&a, 2, needles);
    assert!(
        err.len() <= longest,
        "{a:?}: a message of {} bytes",
        err.len()
    );
    assert!(!dir.exists(), "{a:?} wrote {}", dir.display());
}

#[test]
fn every_key_is_checked_at_load_before_anything_is_written() {
    let tait: Vec<(String, String)> = ["nan", "inf", "0", "-7"]
        .iter()
        .flat_map(|v| {
            [
                (format!("flp.tait_gamma={v}"), "flp.tait_gamma = "),
                (format!("flp.p_background={v}"), "flp.p_background = "),
            ]
        })
        .filter(|(set, _)| set != "flp.p_background=0")
        .map(|(set, key)| (set, key.to_string()))
        .collect();
    for (set, key) in &tait {
        refused_before_writing(
            &["run", "hydrostatic-tank", "--set", set],
            &[key, "is not allowed", "from"],
            400,
        );
    }
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "shock-tube", "--set", "geom.x_mingeom=5"],
            &["geom.x_mingeom = 5 is not allowed: at most -0.6"],
        ),
        (
            &["run", "shock-tube", "--set", "geom.x_mingeom=-inf"],
            &["geom.x_mingeom = -inf is not allowed: a finite number"],
        ),
        (
            &["run", "shock-tube", "--set", "geom.x_maxgeom=-20"],
            &["geom.x_mingeom = -10 is not allowed with geom.x_maxgeom = -20"],
        ),
        (
            &[
                "run",
                "shear-cavity",
                "--profile",
                "accurate",
                "--set",
                "sph.shifting=1e9",
            ],
            &["sph.shifting = 1000000000 is not allowed: 0 (off) to 0.1"],
        ),
        (
            &["run", "floating-box", "--set", "body.density=2000"],
            &[
                "body 1: body.density = 2000 is not allowed",
                "sinks",
                "below the water's",
            ],
        ),
        (
            &["run", "floating-box", "--set", "body=[]"],
            &[
                "body = [] is not allowed in floating-box",
                "hydrostatic-tank",
            ],
        ),
        (
            &["run", "hydrostatic-tank", "--set", "walls.spacing=1e-300"],
            &["walls.spacing = 1e-300 is too small", "past any count"],
        ),
    ];
    for (args, needles) in cases {
        refused_before_writing(args, needles, 400);
    }
    let err = expect(
        &[
            "params",
            "hydrostatic-tank",
            "--set",
            "walls.spacing=1e-300",
        ],
        2,
        &[],
    );
    assert!(!err.contains("walls.layers"), "{err}");
    // A value of 10 MB is echoed by its head and length.
    let dir = tmp("long");
    fs::create_dir_all(&dir).unwrap();
    let file = dir.join("long.toml");
    let long = "x".repeat(10_000_000);
    fs::write(
        &file,
        format!("example = \"shock-tube\"\nengine = \"{long}\"\n"),
    )
    .unwrap();
    refused_before_writing(
        &["run", s(&file)],
        &["engine = \"xxxxxxxxxx", "... (10000000 characters)\""],
        400,
    );
    let _ = fs::remove_dir_all(&dir);
}

/// The body's quaternion of step 0 of `floating-box-3d` turned `angle = 30` degrees
/// about `axis`.
fn tilt_of(axis: &str) -> String {
    let dir = tmp("axis");
    fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fb.toml");
    let text = String::from_utf8(sphm(&["params", "floating-box-3d"]).stdout).unwrap();
    let text = text
        .lines()
        .map(|l| match l.split('=').next().unwrap().trim() {
            "axis" => format!("axis = {axis}"),
            "angle" => "angle = 30.0".to_string(),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n");
    fs::write(&file, text).unwrap();
    let out = dir.join("out");
    run(s(&file), "0", &out, &[]);
    let rows = fs::read_to_string(out.join("bodies.csv")).unwrap();
    let _ = fs::remove_dir_all(&dir);
    // (qw, qx, qy, qz: the 7th to 10th columns, to 12 digits.)
    let row: Vec<&str> = rows.lines().nth(1).unwrap().split(',').collect();
    row[6..10]
        .iter()
        .map(|v| format!("{:.12}", v.parse::<f64>().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn a_body_axis_of_huge_or_subnormal_components_keeps_the_tilt() {
    let diagonal = tilt_of("[1.0, 1.0, 1.0]");
    assert_ne!(diagonal, tilt_of("[]"));
    assert_eq!(tilt_of("[1e308, 1e308, 1e308]"), diagonal);
    assert_eq!(tilt_of("[1e-320, 0, 0]"), tilt_of("[1.0, 0, 0]"));
    assert!(!tilt_of("[1e-320, 0, 0]").starts_with("1.000000000000,"));
}

/// The `sphm params` lines of `args` that name `key` (as `key = `).
fn param_line(args: &[&str], key: &str) -> String {
    let o = sphm(args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    text.lines()
        .find(|l| l.starts_with(&format!("{key} = ")))
        .unwrap_or_else(|| panic!("{key} missing in {text}"))
        .to_string()
}

#[test]
fn keys_that_follow_from_a_column_or_a_wall_model_are_derived_and_noted() {
    let column = [
        "params",
        "dam-collapse",
        "--set",
        "geom.column_width=0.5",
        "--set",
        "geom.column_height=1",
    ];
    // dx = 0.5 / 40; c0 = 10 sqrt(2 g H); rr0 = dx/2; dt = 0.2 x 1.3 dx / c0.
    let (dx, c0) = (0.5 / 40.0, 10.0 * (2.0f64 * 9.81).sqrt());
    for (key, value) in [
        ("c_art_water", c0),
        ("rr0", 0.5 * dx),
        ("dt", 0.2 * 1.3 * dx / c0),
        ("dd", 5.0 * 9.81),
    ] {
        let line = param_line(&column, key);
        let v: f64 = line
            .split('=')
            .nth(1)
            .unwrap()
            .split('#')
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap();
        assert!((v / value - 1.0).abs() < 1e-12, "{line}: {value}");
        assert!(
            line.contains("# derived from geom.column_width, geom.column_height"),
            "{line}"
        );
    }
    // A key the user sets too is theirs.
    let mut own = column.to_vec();
    own.extend(["--set", "tip.dt=1e-5"]);
    let line = param_line(&own, "dt");
    assert!(
        line.starts_with("dt = 0.00001 ") && !line.contains("derived"),
        "{line}"
    );
    // The accurate column with virtual walls: the Lennard-Jones cut-off dx/2, not the
    // dummy walls' guard dx.
    let line = param_line(
        &[
            "params",
            "dam-collapse",
            "--profile",
            "accurate",
            "--set",
            "walls.model=1",
        ],
        "rr0",
    );
    assert!(
        line.starts_with("rr0 = 0.0125 ") && line.contains("derived from walls.model"),
        "{line}"
    );
    // Both run.
    let dir = tmp("derived");
    for extra in [
        &column[2..],
        &["--profile", "accurate", "--set", "walls.model=1"][..],
    ] {
        run("dam-collapse", "300", &dir, extra);
    }
    let _ = fs::remove_dir_all(&dir);
}
