//! A run directory under what happens to running programs: a second run or a restart
//! into it while a run goes on, the signals that end a run, a disk that refuses a write,
//! and files damaged between a run and its restart. Each is refused or survived with the
//! documented exit code and a message true to what the directory holds.

mod common;

use common::{cli as sphm, signal};
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-safety-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `o` ended with `code`, without a panic, its stderr naming every one of `needles`.
fn check(o: &Output, code: i32, needles: &[&str]) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "panicked:\n{err}");
    assert_eq!(o.status.code(), Some(code), "{err}");
    for n in needles {
        assert!(err.contains(n), "{n:?} missing in:\n{err}");
    }
    err
}

/// Saved steps listed in `dir`'s time.csv.
fn saved(dir: &Path) -> usize {
    fs::read_to_string(dir.join("time.csv"))
        .map(|t| t.lines().count().saturating_sub(1))
        .unwrap_or(0)
}

/// A long cavity run into `dir`, once it has saved `min_saved` steps.
#[allow(clippy::zombie_processes)]
fn long_run(dir: &Path, min_saved: usize) -> Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args([
            "run",
            "shear-cavity",
            "--steps",
            "1000000",
            "--save-every",
            "20",
        ])
        .args(["--out", s(dir)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while saved(dir) < min_saved {
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the run did not save {min_saved} steps within 120 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

#[test]
fn a_busy_directory_is_refused_to_a_second_run_and_a_restart_then_sigterm_saves() {
    let dir = tmp("busy");
    let child = long_run(&dir, 2);
    let pid = format!("process {}", child.id());
    let second = sphm(&["run", "shock-tube", "--steps", "3", "--out", s(&dir)]);
    check(
        &second,
        2,
        &["is in use", &pid, "shear-cavity", "another --out"],
    );
    let again = sphm(&["run", "--restart", s(&dir), "--steps", "2"]);
    check(&again, 2, &["is in use", &pid]);
    // Nothing of the second run reached the directory: run.toml is still the cavity's.
    let toml = fs::read_to_string(dir.join("run.toml")).unwrap();
    assert!(toml.contains("example = \"shear-cavity\""), "{toml}");
    let first = fs::read_to_string(dir.join("step_00020.csv")).unwrap();
    assert_eq!(
        first.lines().count(),
        1 + 1600,
        "the cavity's first saved step"
    );
    // SIGTERM saves the step reached, as Ctrl-C does, and the run continues from it.
    signal(&child, "-TERM");
    let o = child.wait_with_output().unwrap();
    check(&o, 130, &["interrupted after step", "--restart"]);
    assert!(!dir.join("run.lock").exists(), "the lock goes with the run");
    let o = sphm(&["run", "--restart", s(&dir), "--steps", "2", "--quiet"]);
    check(&o, 0, &[]);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn sighup_saves_like_ctrl_c() {
    let dir = tmp("hup");
    let child = long_run(&dir, 2);
    signal(&child, "-HUP");
    let o = child.wait_with_output().unwrap();
    check(&o, 130, &["interrupted after step"]);
    let o = sphm(&["run", "--restart", s(&dir), "--steps", "1", "--quiet"]);
    check(&o, 0, &[]);
    let _ = fs::remove_dir_all(&dir);
}

/// A disk that refuses a write (the restart data's temporary file made a link to
/// /dev/full, which fails every write with "no space left on device"): exit 1, the path,
/// the system's error and the restart command; no temporary file left; the directory
/// continues.
#[test]
fn a_failed_write_stops_with_exit_1_naming_the_file_and_the_restart() {
    let full = Path::new("/dev/full");
    assert!(full.exists(), "/dev/full is part of every Linux system");
    let dir = tmp("full");
    let child = long_run(&dir, 2);
    std::os::unix::fs::symlink(full, dir.join("restart.bin.tmp~")).unwrap();
    let o = child.wait_with_output().unwrap();
    check(
        &o,
        1,
        &[
            "a file could not be written",
            "restart.bin",
            "No space left on device",
            "its last restart point",
            "sphm run --restart",
        ],
    );
    let left: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp~") || n == "run.lock")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let o = sphm(&["run", "--restart", s(&dir), "--steps", "2", "--quiet"]);
    check(&o, 0, &[]);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn restart_refuses_records_it_cannot_rebuild_and_rebuilds_the_last_step() {
    let dir = tmp("records");
    let o = sphm(&[
        "run",
        "floating-box",
        "--steps",
        "6",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    check(&o, 0, &[]);
    let bodies = fs::read_to_string(dir.join("bodies.csv")).unwrap();
    let restart = ["run", "--restart", s(&dir), "--steps", "1", "--quiet"];
    // Rows of steps 2-6 cut off, or the whole file gone: refused, not silently lost.
    fs::write(
        dir.join("bodies.csv"),
        &bodies[..bodies.find("\n2,").unwrap() + 1],
    )
    .unwrap();
    check(
        &sphm(&restart),
        2,
        &["bodies.csv lacks lines", "steps 2, 3, 4, 5"],
    );
    fs::remove_file(dir.join("bodies.csv")).unwrap();
    check(
        &sphm(&restart),
        2,
        &["bodies.csv lacks lines", "steps 1, 2"],
    );
    fs::write(dir.join("bodies.csv"), &bodies).unwrap();
    // time.csv cut: refused naming the steps it lacks.
    let time = fs::read_to_string(dir.join("time.csv")).unwrap();
    let cut: String = time.lines().take(3).map(|l| format!("{l}\n")).collect();
    fs::write(dir.join("time.csv"), &cut).unwrap();
    check(
        &sphm(&restart),
        2,
        &["time.csv lacks 3 of the saved steps", "3, 4, 5"],
    );
    fs::write(dir.join("time.csv"), &time).unwrap();
    // The last step file cut short: rebuilt from the restart data, exactly.
    let step = dir.join("step_00006.csv");
    let whole = fs::read(&step).unwrap();
    fs::write(&step, &whole[..whole.len() / 3]).unwrap();
    check(&sphm(&restart), 0, &[]);
    assert_eq!(fs::read(&step).unwrap(), whole);
    assert!(dir.join("step_00007.csv").exists());
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn quiet_prints_nothing_but_errors_and_messages_say_what_was_saved() {
    let dir = tmp("quiet");
    let o = sphm(&[
        "run",
        "floating-box",
        "--steps",
        "1",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    check(&o, 0, &[]);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A run unstable before its first saved step says that none was saved.
    let o = sphm(&[
        "run",
        "box-3d",
        "--set",
        "tip.dt=1",
        "--steps",
        "5",
        "--save-every",
        "5",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    let err = check(&o, 1, &["before its first saved step", "holds none"]);
    assert!(!err.contains("up to the last saved one"), "{err}");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn stress_that_fails_every_run_exits_1_and_threads_are_bounded() {
    let o = sphm(&[
        "stress",
        "shock-tube",
        "--profile",
        "corrected",
        "--test",
        "perturb",
        "--amplitude",
        "1e9",
        "--samples",
        "2",
    ]);
    check(&o, 1, &["every perturbed run of corrected failed"]);
    for cmd in [&["run", "shock-tube", "--steps", "1"][..], &["bench"][..]] {
        let mut args = cmd.to_vec();
        args.extend(["--threads", "100000"]);
        check(
            &sphm(&args),
            2,
            &["--threads 100000 is not allowed", "cores"],
        );
    }
}
