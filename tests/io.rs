//! The I/O a SPHM or ParaView user needs: MAT-files (SPHM's own and ours),
//! `sphm compare`, VTK, restart (bit for bit), Ctrl-C, kill -9 and atomic writes.
//!
//! Tolerances: the author's MATLAB files must match the `sphm` profile to 1e-10
//! (max|port - SPHM| / max|SPHM| of each field at each step, the golden tests' bound);
//! everything this port writes and reads back, and every split run, must be exact.
//!
//! Data and tools from outside the repository: the author's MAT-files in
//! `../shared/reference/sphm-matlab/` (a test that finds them absent says so and passes,
//! but fails when the environment variable `CI` is set), and GNU Octave (the checks that
//! need it are `#[ignore]`d: `cargo test --release --test io -- --ignored` runs them, and
//! they fail when `octave-cli` is missing).

mod common;

use common::{in_ci, preset, signal};
use sphm::app::compare::{compare, Source};
use sphm::app::output::{step_path, Formats};
use sphm::app::restart::RESTART_FILE;
use sphm::app::run::{restart, run_with, OutputOptions, RunOptions, RunSummary};
use sphm::app::save_output::{SphmResults, HISTORY_FILE};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The tolerance the issue states for the author's MATLAB files.
const TOL_MATLAB: f64 = 1e-10;

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-io-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    d
}

/// The author's MATLAB result files: `../shared/reference/sphm-matlab` next to the
/// repository (as CI clones it), or /work/shared/... on the development machine.
fn sphm_matlab_dir() -> Option<PathBuf> {
    let rel = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/reference/sphm-matlab");
    let abs = PathBuf::from("/work/shared/reference/sphm-matlab");
    [rel, abs].into_iter().find(|p| p.is_dir())
}

fn all_formats() -> Formats {
    Formats::parse(&["csv,mat,vtk".to_string()]).unwrap()
}

/// Run `example` under `profile` for `steps` steps into `out`.
fn run_to(example: &str, profile: &str, steps: usize, out: &Path, f: Formats) -> RunSummary {
    let mut cfg = preset(example, profile).unwrap();
    cfg.tip.max_nts = steps;
    let opts = RunOptions {
        out: out.to_path_buf(),
        save_every: 1,
        quiet: true,
    };
    let oo = OutputOptions {
        formats: Some(f),
        ..Default::default()
    };
    run_with(&cfg, &opts, &oo).unwrap()
}

/// Names of the files in `dir`, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Two run directories hold the same files with the same bytes; MAT-files (whose
/// header carries the creation time) must hold the same values.
fn assert_same_run(a: &Path, b: &Path) {
    assert_eq!(files(a), files(b), "{} vs {}", a.display(), b.display());
    for name in files(a) {
        if name.ends_with(".mat") {
            let (ra, rb) = (
                SphmResults::read(&a.join(&name)).unwrap(),
                SphmResults::read(&b.join(&name)).unwrap(),
            );
            assert!(ra == rb, "{name}: MAT-file contents differ");
        } else {
            let (fa, fb) = (
                fs::read(a.join(&name)).unwrap(),
                fs::read(b.join(&name)).unwrap(),
            );
            assert!(
                fa == fb,
                "{name} differs between {} and {}",
                a.display(),
                b.display()
            );
        }
    }
}

/// The `sphm` profile's shock tube (the literal port) against the author's own MATLAB
/// result files. Without them the test is skipped, unless `CI` is set: then it fails.
#[test]
fn sphm_profile_matches_the_authors_matlab_files() {
    let Some(dir) = sphm_matlab_dir() else {
        let why = "../shared/reference/sphm-matlab is absent (the author's MAT-files)";
        assert!(!in_ci(), "CI is set and {why}");
        eprintln!("SKIPPED: {why}");
        return;
    };
    for steps in [40, 100] {
        let mat = dir.join(format!("example_1_max_nts_{steps}.mat"));
        let out = scratch(&format!("matlab{steps}"));
        let s = run_to("shock-tube", "sphm", steps, &out, Formats::default());
        assert_eq!(s.last_step, steps, "the run must reach {steps} steps");
        let c = compare(&Source::run_dir(&out).unwrap(), &Source::mat(&mat).unwrap()).unwrap();
        assert_eq!(c.steps.len(), steps);
        assert!(c.only_a.is_empty() && c.only_b.is_empty());
        let names: Vec<&str> = c.steps[0].fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["t", "x", "v", "rho", "p", "e"]);
        let worst = c.worst_rel();
        eprintln!("{}: worst relative difference {worst:e}", mat.display());
        assert!(worst <= TOL_MATLAB, "{}", c.report(TOL_MATLAB));
        fs::remove_dir_all(&out).unwrap();
    }
}

#[test]
fn compare_fails_beyond_tol_from_the_cli() {
    let (a, b) = (scratch("cmp-a"), scratch("cmp-b"));
    run_to("shock-tube", "sphm", 5, &a, Formats::default());
    run_to("shock-tube", "corrected", 5, &b, Formats::default());
    let bin = env!("CARGO_BIN_EXE_sphm");
    let same = Command::new(bin)
        .arg("compare")
        .arg(&a)
        .arg(&a)
        .output()
        .unwrap();
    assert!(same.status.success());
    assert!(String::from_utf8_lossy(&same.stdout).contains("OK: worst relative difference 0.000e0"));
    let diff = Command::new(bin)
        .arg("compare")
        .arg(&a)
        .arg(&b)
        .output()
        .unwrap();
    assert_eq!(diff.status.code(), Some(1), "different profiles must fail");
    let text = String::from_utf8_lossy(&diff.stdout);
    assert!(text.contains("FAIL"), "{text}");
    // One table row per step.
    let rows = text
        .lines()
        .filter(|l| l.contains(" | ") && l.trim_start().starts_with(char::is_numeric));
    assert_eq!(rows.count(), 5, "{text}");
    let missing = Command::new(bin)
        .args(["compare"])
        .arg(&a)
        .arg("--mat")
        .arg(a.join("nope.mat"))
        .output()
        .unwrap();
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nope.mat"));
    fs::remove_dir_all(&a).unwrap();
    fs::remove_dir_all(&b).unwrap();
}

/// The MAT-file we write reads back exactly, in SPHM's layout, for 1D and 2D.
#[test]
fn written_mat_file_reads_back_exactly_in_sphm_layout() {
    for (example, steps, example_number) in [("shock-tube", 12, 1), ("shear-cavity", 3, 2)] {
        let out = scratch(&format!("mat-{example}"));
        let s = run_to(example, "sphm", steps, &out, all_formats());
        let path = out.join(format!("example_{example_number}_max_nts_{steps}.mat"));
        assert_eq!(s.mat_file.as_deref(), Some(path.as_path()));
        let r = SphmResults::read(&path).unwrap();
        let dim = sphm::app::profiles::example(example).unwrap().dim();
        assert_eq!((r.dim, r.steps()), (dim, steps));
        assert_eq!(r.x_hist.len(), r.nrp * dim * steps);
        assert_eq!(r.p_hist.len(), r.nrp * steps);
        for f in ["dim", "nsym", "nrp", "nvp", "tnp", "part_type", "x", "v"] {
            assert!(r.geom_fields.iter().any(|g| g == f), "geom.{f} missing");
        }
        if example == "shear-cavity" {
            for f in ["x_bp", "y_bp", "vps", "rps"] {
                assert!(r.geom_fields.iter().any(|g| g == f), "geom.{f} missing");
            }
        }
        // Step k of the MAT-file equals step_k.csv, value for value (bit for bit).
        for k in 1..=steps {
            let csv = Source::run_dir(&out).unwrap().fields(k).unwrap();
            for (name, values) in r.step_fields(k) {
                let (_, c) = csv.iter().find(|(n, _)| *n == name).unwrap();
                assert!(c == &values, "{example} step {k} field {name} differs");
            }
        }
        let c = compare(
            &Source::run_dir(&out).unwrap(),
            &Source::mat(&path).unwrap(),
        )
        .unwrap();
        assert_eq!(c.worst_rel(), 0.0);
        fs::remove_dir_all(&out).unwrap();
    }
}

/// SPHM's scripts `load` the file in MATLAB/Octave: check it there. Needs GNU Octave
/// (`octave-cli`), so it is ignored by default; run it with
///
/// ```sh
/// cargo test --release --test io -- --ignored
/// ```
///
/// Once asked for, it fails when `octave-cli` is not installed.
#[test]
#[ignore = "needs GNU Octave: cargo test --release --test io -- --ignored"]
fn octave_loads_the_written_mat_file() {
    let version = Command::new("octave-cli").arg("--version").output();
    assert!(
        version.as_ref().is_ok_and(|o| o.status.success()),
        "octave-cli is not installed (or does not run): {version:?}"
    );
    let out = scratch("octave");
    run_to("shear-cavity", "sphm", 2, &out, all_formats());
    let file = out.join("example_2_max_nts_2.mat");
    // SPHM's layout: step 2 of particle 5 is x_hist(5, 3:4); the velocity likewise.
    let script = format!(
        "load('{}'); printf('%.17g %.17g %.17g %d %d\\n', x_hist(5,3), x_hist(5,4), \
         rho_hist(5,2), geom.nrp, numel(geom.x_bp));",
        file.display()
    );
    let o = Command::new("octave-cli")
        .args(["--eval", &script])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    let got: Vec<f64> = text
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    let step2 = Source::run_dir(&out).unwrap().fields(2).unwrap();
    let col = |n: &str| step2.iter().find(|(m, _)| m == n).unwrap().1[4];
    assert_eq!(got, vec![col("x"), col("y"), col("rho"), 1600.0, 320.0]);
    fs::remove_dir_all(&out).unwrap();
}

/// The data arrays of a VTK XML file in `format="binary"` (base64 of a UInt64 byte count
/// and the values): (Name, type, bytes), in file order; the Points array is named
/// "Points". A reader of its own, so that the test checks the file's format and not
/// another program's reading of it.
fn vtu_arrays(text: &str) -> Vec<(String, String, Vec<u8>)> {
    fn base64(s: &str) -> Vec<u8> {
        let val = |c: u8| match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("not base64: {c}"),
        } as u32;
        let mut out = Vec::new();
        for chunk in s.as_bytes().chunks(4) {
            let pad = chunk.iter().filter(|&&c| c == b'=').count();
            let n = chunk
                .iter()
                .map(|&c| if c == b'=' { 0 } else { val(c) })
                .fold(0u32, |acc, v| (acc << 6) | v);
            let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            out.extend_from_slice(&bytes[..3 - pad]);
        }
        out
    }
    let attr = |tag: &str, key: &str| -> Option<String> {
        let k = tag.find(&format!(" {key}=\""))? + key.len() + 3;
        Some(tag[k..k + tag[k..].find('"')?].to_string())
    };
    let mut arrays = Vec::new();
    let mut rest = text;
    let mut in_points = false;
    while let Some(start) = rest.find("<DataArray") {
        in_points |= rest[..start].contains("<Points>");
        let tag_end = start + rest[start..].find('>').unwrap();
        let tag = &rest[start..tag_end];
        let body_end = tag_end + rest[tag_end..].find("</DataArray>").unwrap();
        let raw = base64(&rest[tag_end + 1..body_end]);
        let len = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
        assert_eq!(raw.len(), 8 + len, "the byte count of {tag}");
        let name = attr(tag, "Name").unwrap_or_else(|| {
            if in_points {
                "Points".into()
            } else {
                String::new()
            }
        });
        arrays.push((name, attr(tag, "type").unwrap(), raw[8..].to_vec()));
        in_points = false;
        rest = &rest[body_end..];
    }
    arrays
}

/// VTK: every particle (virtual ones marked), exact values, and a .pvd with the times.
#[test]
fn vtk_files_hold_every_particle_and_the_pvd_the_times() {
    let out = scratch("vtk");
    run_to("shear-cavity", "sphm", 2, &out, all_formats());
    let csv = Source::run_dir(&out).unwrap();
    for k in 1..=2 {
        let text = fs::read_to_string(out.join(format!("step_{k:05}.vtu"))).unwrap();
        assert!(text.starts_with("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\""));
        assert!(text.contains("NumberOfPoints=\"1920\" NumberOfCells=\"1920\""));
        let arrays = vtu_arrays(&text);
        let arr = |name: &str, ty: &str| -> Vec<u8> {
            let (_, t, bytes) = arrays
                .iter()
                .find(|(n, _, _)| n == name)
                .unwrap_or_else(|| panic!("no data array {name}"));
            assert_eq!(t, ty, "type of {name}");
            bytes.clone()
        };
        let f64s = |b: Vec<u8>| -> Vec<f64> {
            b.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect()
        };
        let rho = f64s(arr("density", "Float64"));
        let types: Vec<i32> = arr("part_type", "Int32")
            .chunks_exact(4)
            .map(|c| i32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let virt = arr("is_virtual", "UInt8");
        let points = f64s(arr("Points", "Float64"));
        assert_eq!(
            (rho.len(), types.len(), virt.len(), points.len()),
            (1920, 1920, 1920, 5760)
        );
        let fields = csv.fields(k).unwrap();
        let col = |n: &str| fields.iter().find(|(m, _)| m == n).unwrap().1.clone();
        assert_eq!(&rho[..1600], &col("rho")[..]);
        let xs: Vec<f64> = (0..1600).map(|i| points[3 * i]).collect();
        assert_eq!(xs, col("x"));
        assert_eq!(virt.iter().filter(|&&v| v == 1).count(), 320);
        assert!((0..1920).all(|i| (virt[i] == 1) == (types[i] < 0)));
        assert_eq!(f64s(arr("velocity", "Float64")).len(), 5760);
        for name in ["pressure", "energy", "smoothing_length", "mass"] {
            assert_eq!(f64s(arr(name, "Float64")).len(), 1920);
        }
        assert_eq!(arr("connectivity", "UInt64").len(), 8 * 1920);
        assert_eq!(arr("types", "UInt8"), vec![1u8; 1920]);
    }
    let pvd = fs::read_to_string(out.join("run.pvd")).unwrap();
    let times = csv.times();
    for (k, t) in times {
        let entry = format!(
            "timestep=\"{}\" group=\"\" part=\"0\" file=\"step_{k:05}.vtu\"",
            t
        );
        assert!(pvd.contains(&entry), "{entry} not in\n{pvd}");
    }
    fs::remove_dir_all(&out).unwrap();
}

/// A run split in two equals the uninterrupted run bit for bit, every output file.
#[test]
fn restart_split_run_equals_uninterrupted_run() {
    for (example, profile, half) in [
        ("shock-tube", "sphm", 20),
        ("shear-cavity", "sphm", 10),
        ("shear-cavity", "liu", 10),
        ("shock-tube", "corrected", 20),
    ] {
        let whole = scratch(&format!("whole-{example}-{profile}"));
        let split = scratch(&format!("split-{example}-{profile}"));
        run_to(example, profile, 2 * half, &whole, all_formats());
        run_to(example, profile, half, &split, all_formats());
        let s = restart(&split, Some(half), true, &OutputOptions::default()).unwrap();
        assert_eq!((s.steps, s.last_step), (half, 2 * half));
        // The second part's MAT-file (all the steps) replaced the first part's, and
        // equals the whole run's.
        let n = sphm::app::profiles::example(example).unwrap().number();
        assert!(!split
            .join(format!("example_{n}_max_nts_{half}.mat"))
            .exists());
        assert_same_run(&whole, &split);
        fs::remove_dir_all(&whole).unwrap();
        fs::remove_dir_all(&split).unwrap();
    }
}

/// A run killed between two saved steps, with a torn `time.csv` line and MAT record:
/// the restart drops everything after its step and still equals the whole run.
#[test]
fn restart_drops_what_a_killed_run_left_after_the_restart_step() {
    let whole = scratch("kill-whole");
    let ten = scratch("kill-ten");
    let dir = scratch("kill-dir");
    run_to("shock-tube", "sphm", 20, &whole, all_formats());
    run_to("shock-tube", "sphm", 10, &ten, all_formats());
    run_to("shock-tube", "sphm", 16, &dir, all_formats());
    // As if killed after step 16 with the restart data of step 10 (save interval 10).
    fs::copy(ten.join(RESTART_FILE), dir.join(RESTART_FILE)).unwrap();
    let mut t = fs::read_to_string(dir.join("time.csv")).unwrap();
    t.push_str("17,0.08");
    fs::write(dir.join("time.csv"), t).unwrap();
    let mut h = fs::read(dir.join(HISTORY_FILE)).unwrap();
    h.extend_from_slice(&[0u8; 100]);
    fs::write(dir.join(HISTORY_FILE), h).unwrap();
    fs::write(dir.join("step_00017.csv.tmp~"), "x,v\n1,").unwrap();
    fs::remove_file(dir.join("example_1_max_nts_16.mat")).unwrap();
    // --steps omitted: run.toml of this directory says 16 steps; continue to 20.
    let err = restart(&dir, None, true, &OutputOptions::default());
    assert!(err.is_ok(), "{err:?}");
    restart(&dir, Some(4), true, &OutputOptions::default()).unwrap();
    // The MAT-file of the 20 steps replaced that of the first 16.
    assert!(!dir.join("example_1_max_nts_16.mat").exists());
    assert_same_run(&whole, &dir);
    // The run is complete now: without --steps there is nothing to do.
    let done = restart(&dir, None, true, &OutputOptions::default());
    let msg = format!("{:#}", done.expect_err("a complete run cannot continue"));
    assert!(
        msg.contains("complete at step 20") && msg.contains("--steps"),
        "{msg}"
    );
    for d in [whole, ten, dir] {
        fs::remove_dir_all(d).unwrap();
    }
}

/// Start the CLI on a long cavity run and wait until it has saved `min_saved` steps.
/// The caller signals and waits for the child.
#[allow(clippy::zombie_processes)]
fn start_long_run(out: &Path, min_saved: usize) -> std::process::Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args([
            "run",
            "shear-cavity",
            "--profile",
            "sphm",
            "--steps",
            "100000",
            "--save-every",
            "1",
        ])
        .arg("--out")
        .arg(out)
        .args(["--format", "csv,mat,vtk"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let rows = fs::read_to_string(out.join("time.csv"))
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0);
        if rows >= min_saved {
            return child;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the run did not save {min_saved} steps within 120 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Ctrl-C (SIGINT) stops after the current step with exit code 130 and a complete
/// directory; `--restart` continues it and the result equals an uninterrupted run.
#[test]
fn ctrl_c_stops_after_the_step_and_the_run_continues_exactly() {
    let dir = scratch("ctrlc");
    let child = start_long_run(&dir, 3);
    signal(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted after step") && err.contains("--restart"),
        "{err}"
    );
    let stopped = Source::run_dir(&dir).unwrap().times();
    let k = *stopped.keys().last().unwrap();
    let n = sphm::app::profiles::example("shear-cavity")
        .unwrap()
        .number();
    assert!(
        dir.join(format!("example_{n}_max_nts_{k}.mat")).exists(),
        "{err}"
    );
    // Continue 3 steps from the CLI.
    let o = Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(["run", "--restart"])
        .arg(&dir)
        .args(["--steps", "3", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let whole = scratch("ctrlc-whole");
    run_to("shear-cavity", "sphm", k + 3, &whole, all_formats());
    // The continued run's MAT-file replaced the interrupted one's.
    assert!(!dir.join(format!("example_{n}_max_nts_{k}.mat")).exists());
    // The interrupted run's run.toml said 100000 steps; the continued one k + 3.
    assert_same_run(&whole, &dir);
    fs::remove_dir_all(&dir).unwrap();
    fs::remove_dir_all(&whole).unwrap();
}

/// kill -9 at a random moment: every step file present is complete (atomic writes), and
/// the directory restarts to the uninterrupted result.
#[test]
fn killed_run_leaves_only_complete_step_files() {
    let dir = scratch("kill9");
    let child = start_long_run(&dir, 4);
    signal(&child, "-KILL");
    let _ = child.wait_with_output().unwrap();
    for name in files(&dir) {
        if name.starts_with("step_") && name.ends_with(".csv") {
            let k: usize = name[5..10].parse().unwrap();
            let fields = Source::run_dir(&dir).unwrap().fields(k).unwrap();
            assert_eq!(fields.len(), 8, "{name}");
            assert!(
                fields.iter().all(|(_, v)| v.len() == 1600),
                "{name} is incomplete"
            );
        }
    }
    let o = Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(["run", "--restart"])
        .arg(&dir)
        .args(["--steps", "2", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let last = *Source::run_dir(&dir)
        .unwrap()
        .times()
        .keys()
        .last()
        .unwrap();
    let whole = scratch("kill9-whole");
    run_to("shear-cavity", "sphm", last, &whole, all_formats());
    for name in files(&dir) {
        if name.ends_with(".mat") && !name.ends_with(&format!("_{last}.mat")) {
            fs::remove_file(dir.join(name)).unwrap();
        }
    }
    assert_same_run(&whole, &dir);
    fs::remove_dir_all(&dir).unwrap();
    fs::remove_dir_all(&whole).unwrap();
}

/// Without a terminal the progress bar draws nothing: stderr holds the summary only.
#[test]
fn no_progress_output_without_a_terminal_or_with_quiet() {
    let dir = scratch("quiet");
    let bin = env!("CARGO_BIN_EXE_sphm");
    let o = Command::new(bin)
        .args(["run", "shock-tube", "--steps", "5", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("5 steps"), "{err}");
    let o = Command::new(bin)
        .args(["run", "shock-tube", "--steps", "5", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success() && o.stderr.is_empty() && o.stdout.is_empty());
    assert!(files(&dir).iter().all(|f| !f.ends_with(".tmp~")));
    assert!(step_path(&dir, 5).exists());
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_format_and_restart_arguments_are_clear_errors() {
    let e = Formats::parse(&["csv,hdf5".to_string()])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("\"hdf5\"") && e.contains("csv") && e.contains("vtk"),
        "{e}"
    );
    let dir = scratch("badrestart");
    let e = restart(&dir, Some(1), true, &OutputOptions::default()).unwrap_err();
    assert!(format!("{e:#}").contains("run.toml"), "{e:#}");
    // A restart goes on with the run's formats: a run without --format mat cannot add
    // the MAT-file, nor a CSV run switch to VTK alone (time.csv lists the saved steps).
    run_to("shock-tube", "sphm", 2, &dir, Formats::default());
    for formats in [all_formats(), Formats::parse(&["vtk".to_string()]).unwrap()] {
        let oo = OutputOptions {
            formats: Some(formats),
            ..Default::default()
        };
        let e = format!("{:#}", restart(&dir, Some(1), true, &oo).unwrap_err());
        assert!(
            e.contains("is not allowed with --restart") && e.contains("writes csv"),
            "{e}"
        );
    }
    // Nothing was lost: the two saved steps are still there.
    assert!(step_path(&dir, 2).exists());
    // A restart takes its configuration from the directory, not from a target.
    let o = Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args(["run", "shock-tube", "--restart"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be used with '--restart"));
    fs::remove_dir_all(&dir).unwrap();
}

/// The step files' numbers are Ryu's shortest round-trip text, character for character
/// (the form every run file has had), and parse back to the same double: random bit
/// patterns over the whole range, decimal-looking values of every exponent the files
/// hold, and the edges (zeros, subnormals, the largest double, the switch to exponent
/// form at 1e-5 and 1e16).
#[test]
fn numbers_are_written_as_ryu_writes_them_and_read_back_exactly() {
    use sphm::app::output::Shortest;
    let edges = [
        0.0,
        -0.0,
        1.0,
        0.1,
        2.5,
        1e-5,
        1.5e-5,
        1e-6,
        1e15,
        9_999_999_999_999_998.0,
        1e16,
        1.2345678901234568e17,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
    ];
    let mut ours = Shortest::default();
    let mut ryu = ryu::Buffer::new();
    let mut check = |v: f64| {
        let a = ours.format_finite(v).to_string();
        assert_eq!(a, ryu.format_finite(v), "the text of {v:e}");
        assert_eq!(
            a.parse::<f64>().unwrap().to_bits(),
            v.to_bits(),
            "{a} reads back"
        );
    };
    edges.iter().for_each(|&v| {
        check(v);
        check(-v);
    });
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in 0..400_000u64 {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        let bits = f64::from_bits(s);
        if bits.is_finite() {
            check(bits);
        }
        let mantissa = (s >> 11) as f64 / (1u64 << 53) as f64;
        check((mantissa - 0.3) * 10f64.powi((i % 44) as i32 - 22));
    }
}
