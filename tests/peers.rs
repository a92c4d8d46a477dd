//! `sphm bench --peers`: skipped with a message when the user's copies of DualSPHysics and
//! Liu & Liu's Fortran are not named, refused when named wrongly, DualSPHysics' gauge file
//! read and scored (a fixture written for the test), and the whole comparison run end to
//! end with stand-ins for the two codes (shell scripts the test writes).

use sphm::app::peer_front::{gauge_front, parse_gauges_swl, score_front};
use sphm::app::peers::{
    DUALSPHYSICS_BIN_VAR, DUALSPHYSICS_CASE_VAR, DUALSPHYSICS_EXE, GAUGE_FILE, GENCASE_EXE,
    LIU_FORTRAN_VAR,
};
use sphm::app::validate_dam::MARTIN_MOYCE;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const VARS: [&str; 3] = [DUALSPHYSICS_BIN_VAR, DUALSPHYSICS_CASE_VAR, LIU_FORTRAN_VAR];

/// `sphm bench --peers ARGS` with the peers' variables `vars` (the others removed).
fn peers(args: &[&str], vars: &[(&str, &Path)]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sphm"));
    cmd.args(["bench", "--peers"]).args(args);
    for v in VARS {
        cmd.env_remove(v);
    }
    for (k, v) in vars {
        cmd.env(k, v);
    }
    cmd.output().expect("runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-peers-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/dualsphysics_gauges_swl.csv")
}

#[test]
fn without_the_peers_it_skips_each_with_a_message_and_runs_nothing() {
    let dir = tmp("skip");
    let out = dir.join("bench");
    let o = peers(&["--out", out.to_str().unwrap()], &[]);
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    for v in VARS {
        assert!(stdout.contains(v), "{v} not named: {stdout}");
    }
    assert_eq!(stdout.matches("is skipped").count(), 2, "{stdout}");
    assert!(stdout.contains("docs/performance.md"), "{stdout}");
    // Nothing ran and nothing was written.
    assert!(!stdout.contains("machine:"), "{stdout}");
    assert!(!out.exists());
    // Half of DualSPHysics' pair named is still a skip, naming the other.
    let o = peers(
        &["--out", out.to_str().unwrap()],
        &[(DUALSPHYSICS_BIN_VAR, &dir)],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains(DUALSPHYSICS_CASE_VAR));
    assert!(!out.exists());
}

#[test]
fn peers_named_wrongly_are_refused_naming_the_variable() {
    let dir = tmp("wrong");
    let missing = dir.join("no-such-file");
    let o = peers(&[], &[(LIU_FORTRAN_VAR, &missing)]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(LIU_FORTRAN_VAR) && err.contains("no-such-file"),
        "{err}"
    );
    // A directory without DualSPHysics' binaries.
    let o = peers(
        &[],
        &[
            (DUALSPHYSICS_BIN_VAR, &dir),
            (DUALSPHYSICS_CASE_VAR, &missing),
        ],
    );
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(DUALSPHYSICS_BIN_VAR) && err.contains(DUALSPHYSICS_EXE),
        "{err}"
    );
    // Options out of range, before anything runs.
    for (flag, value) in [
        ("--peers-time", "0"),
        ("--peers-time", "inf"),
        ("--peers-front-time", "1e300"),
        ("--peers-repeats", "0"),
        ("--peers-cavity-steps", "0"),
    ] {
        let o = peers(&[flag, value], &[]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {err}");
        assert!(err.contains(flag) && err.contains(value), "{err}");
    }
}

#[test]
fn dualsphysics_gauge_rows_are_read_and_scored_against_martin_and_moyce() {
    let t = std::fs::read_to_string(fixture()).unwrap();
    let rows = parse_gauges_swl(&t, "fixture").unwrap();
    assert_eq!(rows, vec![(0.0, 1.01), (0.18, 1.15), (0.2, 1.25)]);
    // T = t sqrt(2 g / a), Z = x / a: a = 1 m, g = 9.81 m/s^2.
    let scale = (2.0_f64 * 9.81).sqrt();
    let front = gauge_front(&rows, 1.0, scale);
    let s = score_front(&front, 3.9);
    // Martin & Moyce's points between T = 0.18 and 0.2 s (0.797 < T < 0.886): one per
    // series, Z interpolated between the rows by hand.
    let (t0, t1) = (0.18 * scale, 0.2 * scale);
    let errs: Vec<f64> = MARTIN_MOYCE
        .iter()
        .flat_map(|(_, pts)| pts.iter())
        .filter(|(t, _)| *t > t0 && *t < t1)
        .map(|&(t, z)| ((1.15 + 0.1 * (t - t0) / (t1 - t0)) - z) / z)
        .collect();
    assert_eq!(errs.len(), 2);
    assert_eq!(s.points, 2);
    let mean = (errs[0].abs() + errs[1].abs()) / 2.0;
    assert!((s.mean - mean).abs() < 1e-12, "{s:?} {errs:?}");
    assert!((s.max - errs[0].abs().max(errs[1].abs())).abs() < 1e-12);
    assert_eq!(s.t_wall, None);
    assert!((s.t_end - t1).abs() < 1e-12);
    // The front is behind both points: a delay only makes it worse, so none is fitted.
    assert!(errs.iter().all(|e| *e < 0.0));
    assert_eq!(s.shift.map(|f| f.dt), Some(0.0));
}

#[test]
fn damaged_gauge_files_are_refused_naming_the_line() {
    let header = "time [s];swlx [m];swly [m]";
    for (body, says) in [
        ("", "empty"),
        ("time [s];swly [m]\n0;1;0", "no column `swlx [m]`"),
        (&format!("{header}\n"), "no rows"),
        (&format!("{header}\n0;1;0\n0.1"), "line 3"),
        (&format!("{header}\n0;1;0\n0.1;nan;0"), "line 3"),
        (&format!("{header}\n0;1;0\n0.1;x;0"), "`x`"),
        (&format!("{header}\n0.1;1;0\n0.1;1.1;0"), "forward in time"),
    ] {
        let err = parse_gauges_swl(body, "g.csv").unwrap_err();
        let msg = format!("{err:#}");
        assert!(
            msg.contains("g.csv") && msg.contains(says),
            "{body:?}: {msg}"
        );
    }
}

/// Write an executable shell script.
fn script(path: &Path, body: &str) {
    std::fs::write(path, format!("#!/bin/sh\n{body}\n")).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn the_comparison_runs_end_to_end_with_stand_ins_for_the_peers() {
    let dir = tmp("stand-ins");
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    // GenCase: CASE OUT; DualSPHysics: CASE RUNDIR options (its gauge, the fixture);
    // the Fortran reads its steps and the "more steps?" answer.
    script(
        &bin.join(GENCASE_EXE),
        "mkdir -p \"$(dirname \"$2\")\" && touch \"$2.xml\"",
    );
    script(
        &bin.join(DUALSPHYSICS_EXE),
        &format!(
            "mkdir -p \"$2\" && cp '{}' \"$2/{GAUGE_FILE}\"",
            fixture().display()
        ),
    );
    let liu = dir.join("liu.sh");
    script(
        &liu,
        "read steps; read more; test \"$steps\" = 3 && test -d TEST/data",
    );
    // CaseDambreakVal2D's definition at dp = 0.1: the column 10 across.
    let case = dir.join("Case_Def.xml");
    std::fs::write(
        &case,
        "<case><definition dp=\"0.1\" units=\"m\"></definition></case>",
    )
    .unwrap();
    let out = dir.join("bench");
    let o = peers(
        &[
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "1",
            "--peers-repeats",
            "2",
            "--peers-time",
            "0.002",
            "--peers-cavity-steps",
            "3",
        ],
        &[
            (DUALSPHYSICS_BIN_VAR, &bin),
            (DUALSPHYSICS_CASE_VAR, &case),
            (LIU_FORTRAN_VAR, &liu),
        ],
    );
    let stdout = text(&o.stdout);
    assert!(o.status.success(), "{stdout}{}", text(&o.stderr));
    assert!(!stdout.contains("is skipped"), "{stdout}");
    assert!(stdout.contains("10 across"), "{stdout}");
    // The stand-in's front (the fixture) scores its two points.
    let ds = stdout
        .lines()
        .find(|l| l.starts_with("DualSPHysics 4.4 CPU"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert_eq!(ds.split_whitespace().nth(5), Some("2"), "{ds}");
    assert!(
        stdout.lines().any(|l| l.starts_with("sphm accurate")),
        "{stdout}"
    );
    assert!(
        stdout.lines().any(|l| l.starts_with("Liu & Liu Fortran")),
        "{stdout}"
    );
    // Every run's time: 2 pairs of each comparison.
    let runs = std::fs::read_to_string(out.join("peers_runs.csv")).unwrap();
    assert_eq!(runs.lines().count(), 1 + 2 * 2 * 2, "{runs}");
    // The scored fronts: the stand-in's three gauge rows, and sphm's steps.
    let fronts = std::fs::read_to_string(out.join("peers_fronts.csv")).unwrap();
    assert_eq!(fronts.matches("DualSPHysics,").count(), 3, "{fronts}");
    assert!(fronts.matches("sphm,").count() > 1, "{fronts}");
}
