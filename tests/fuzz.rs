//! Fuzz-style tests: random configurations and damaged files, thousands of them, seeded.
//! Whatever a user writes or whatever a disk returns, the program gives a result or an
//! error, never a panic (and never an abort, which would end the test process).
//!
//! - configurations: random `--set key=value` over every key of the presets, with values
//!   within and outside their ranges and of every type; the valid ones run a few steps;
//! - restart data: `restart.bin` truncated at many lengths and with flipped bytes;
//! - step files: truncated, with bytes flipped or replaced, columns removed;
//! - MAT-files: SPHM's own result file (when `../shared/reference/sphm-matlab/` is there)
//!   and one written by the port, truncated and bit-flipped.

mod common;

use common::preset;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sphm::app::compare::{compare, Source};
use sphm::app::config::Config;
use sphm::app::output::Formats;
use sphm::app::run::{restart, run_with, OutputOptions, RunOptions};
use sphm::app::save_output::SphmResults;
use sphm::app::simulation::Simulation;
use std::fs;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-fuzz-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    d
}

/// Every `section.key` of a preset, from its TOML.
fn keys(cfg: &Config) -> Vec<String> {
    let table = toml::Table::try_from(cfg).unwrap();
    let mut out = Vec::new();
    for (section, v) in &table {
        match v {
            toml::Value::Table(t) => out.extend(t.keys().map(|k| format!("{section}.{k}"))),
            _ => out.push(section.clone()),
        }
    }
    out
}

/// A random value as a user might type it: numbers near and far from every range,
/// codes, booleans, strings, garbage.
fn value(rng: &mut ChaCha8Rng) -> String {
    match rng.random_range(0..14) {
        0 => rng.random_range(-3i64..8).to_string(),
        1 => rng.random_range(0u64..100_000).to_string(),
        2 => format!(
            "{:e}",
            rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(-8..4))
        ),
        3 => format!("{}", rng.random_range(0.0..2.0)),
        4 => ["true", "false"][rng.random_range(0..2)].into(),
        5 => {
            ["\"sphm\"", "\"liu\"", "\"corrected\"", "\"x\"", "\"\""][rng.random_range(0..5)].into()
        }
        6 => ["1e-400", "1e400", "-0.0", "nan", "inf", "-inf"][rng.random_range(0..6)].into(),
        7 => [
            "9223372036854775807",
            "9223372036854775808",
            "-9223372036854775808",
        ][rng.random_range(0..3)]
        .into(),
        8 => ["[1, 2]", "{ a = 1 }", "1979-05-27", "'x'"][rng.random_range(0..4)].into(),
        9 => ["", "=", "==", "sph", "1 2"][rng.random_range(0..5)].into(),
        10 => format!("{}", rng.random_range(0.0..1e-3)),
        11 => format!("{}", rng.random_range(1..5)),
        12 => format!("{}", rng.random_range(1..13) * 5),
        _ => format!("{}", rng.random_range(-20.0..20.0)),
    }
}

/// A few steps of `cfg` (in its dimension), the outcome ignored: it must not panic.
fn a_few_steps(cfg: &Config, n: usize) {
    fn run<const D: usize>(cfg: &Config, n: usize) {
        if let Ok(mut sim) = Simulation::<D>::new(cfg) {
            for _ in 0..n {
                if sim.step().is_err() {
                    break;
                }
            }
        }
    }
    match cfg.geom.dim {
        1 => run::<1>(cfg, n),
        2 => run::<2>(cfg, n),
        _ => run::<3>(cfg, n),
    }
}

/// `cfg` with `assignment` applied, when the result validates; `None` when it is refused,
/// whose error must name what is wrong.
fn set_and_validate(cfg: &Config, assignment: &str) -> Option<Config> {
    match cfg.set(assignment).and_then(|c| c.validate().map(|_| c)) {
        Ok(c) => Some(c),
        Err(e) => {
            assert!(!format!("{e:#}").is_empty(), "{assignment}: an empty error");
            None
        }
    }
}

/// What validates reads back from its TOML as the same configuration.
fn assert_reads_back(cfg: &Config) {
    match Config::from_toml_str(&cfg.to_toml()) {
        Ok(back) => assert_eq!(&back, cfg),
        Err(e) => panic!("{cfg:?} does not read back from its TOML: {e:#}"),
    }
}

/// Thousands of random configurations: each either an error or a configuration that
/// validates, reads back from its TOML, and (some of them) runs a few steps.
#[test]
fn random_configurations_give_errors_or_runs_never_panics() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut refused, mut accepted, mut ran) = (0, 0, 0);
    for trial in 0..4000 {
        let example = ["shock-tube", "shear-cavity", "box-3d"][trial % 3];
        let profile = ["sphm", "liu", "corrected"][rng.random_range(0..3)];
        let mut cfg = preset(example, profile).unwrap();
        let all = keys(&cfg);
        let mut ok = true;
        for _ in 0..rng.random_range(1..4) {
            let key = &all[rng.random_range(0..all.len())];
            let assignment = format!("{key}={}", value(&mut rng));
            match set_and_validate(&cfg, &assignment) {
                Some(c) => cfg = c,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            refused += 1;
            continue;
        }
        accepted += 1;
        assert_reads_back(&cfg);
        // The cheap ones run a couple of steps (the cavity's literal step takes ms).
        if example != "shear-cavity" && ran < 600 && cfg.geom.nrp <= 2000 {
            cfg.tip.max_nts = 2;
            a_few_steps(&cfg, 2);
            ran += 1;
        }
    }
    // (Both kinds are well represented: the generator's values fall inside and outside
    // the keys' ranges.)
    assert!(
        refused > 1000 && accepted > 250,
        "{refused} refused, {accepted} accepted"
    );
    eprintln!("{refused} refused, {accepted} accepted, {ran} ran");
}

/// A finished 6-step shock-tube run in `dir`, CSV and MAT-file.
fn made_run(dir: &Path) {
    let mut cfg = preset("shock-tube", "corrected").unwrap();
    cfg.tip.max_nts = 6;
    let opts = RunOptions {
        out: dir.to_path_buf(),
        save_every: 3,
        quiet: true,
    };
    let oo = OutputOptions {
        formats: Some(Formats::parse(&["csv,mat".to_string()]).unwrap()),
        ..Default::default()
    };
    run_with(&cfg, &opts, &oo).unwrap();
}

/// `restart.bin` truncated at many lengths, with flipped bytes and with garbage after the
/// magic line: `sphm run --restart` gives an error (or, for a harmless change, runs).
#[test]
fn damaged_restart_data_is_an_error_never_a_panic() {
    let dir = scratch("restart");
    made_run(&dir);
    let path = dir.join("restart.bin");
    let good = fs::read(&path).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut damaged: Vec<Vec<u8>> = Vec::new();
    for n in (0..good.len()).step_by(good.len() / 300 + 1) {
        damaged.push(good[..n].to_vec());
    }
    for _ in 0..300 {
        let mut d = good.clone();
        for _ in 0..rng.random_range(1..4) {
            let k = rng.random_range(0..d.len());
            d[k] ^= 1 << rng.random_range(0..8);
        }
        damaged.push(d);
    }
    for _ in 0..50 {
        let mut d = good[..24].to_vec();
        d.extend((0..rng.random_range(0..4000)).map(|_| rng.random::<u8>()));
        damaged.push(d);
    }
    let mut errors = 0;
    for d in &damaged {
        fs::write(&path, d).unwrap();
        if restart(&dir, Some(1), true, &OutputOptions::default()).is_err() {
            errors += 1;
        }
        // A restart that ran wrote a new restart.bin: put the damage back next time.
    }
    assert_eq!(
        errors,
        damaged.len(),
        "every damaged restart.bin is refused"
    );
    fs::remove_dir_all(&dir).unwrap();
}

/// Step files truncated, with bytes changed, with a column removed or emptied:
/// `sphm compare` of the run with itself gives an error or a report.
#[test]
fn damaged_step_files_give_errors_never_a_panic() {
    let a = scratch("steps-a");
    let b = scratch("steps-b");
    made_run(&a);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let good = fs::read(a.join("step_00003.csv")).unwrap();
    for trial in 0..400 {
        let _ = fs::remove_dir_all(&b);
        fs::create_dir_all(&b).unwrap();
        for f in ["time.csv", "step_00003.csv", "step_00006.csv"] {
            fs::copy(a.join(f), b.join(f)).unwrap();
        }
        let mut d = good.clone();
        match trial % 5 {
            0 => d.truncate(rng.random_range(0..d.len())),
            1 => {
                for _ in 0..rng.random_range(1..20) {
                    let k = rng.random_range(0..d.len());
                    let junk = b",.-e0x\n\r\"NaNinf 9";
                    d[k] = junk[rng.random_range(0..junk.len())];
                }
            }
            2 => {
                let text = String::from_utf8_lossy(&good).into_owned();
                let col = rng.random_range(0..6);
                let cut: Vec<String> = text
                    .lines()
                    .map(|l| {
                        let mut c: Vec<&str> = l.split(',').collect();
                        if col < c.len() && rng.random_range(0..4) > 0 {
                            c.remove(col);
                        }
                        c.join(",")
                    })
                    .collect();
                d = cut.join("\n").into_bytes();
            }
            3 => {
                d = (0..rng.random_range(0..500))
                    .map(|_| rng.random::<u8>())
                    .collect()
            }
            _ => {
                let k = rng.random_range(0..d.len());
                d[k] ^= 1 << rng.random_range(0..8);
            }
        }
        fs::write(b.join("step_00003.csv"), &d).unwrap();
        if let (Ok(sa), Ok(sb)) = (Source::open(&a), Source::open(&b)) {
            if let Ok(c) = compare(&sa, &sb) {
                let _ = c.report(1e-10);
                let _ = c.worst_rel();
            }
        }
    }
    fs::remove_dir_all(&a).unwrap();
    fs::remove_dir_all(&b).unwrap();
}

/// MAT-files truncated at many lengths and with flipped bits: an error or the results,
/// never a panic. SPHM's own compressed file where it is available (under CI it must
/// be), and the port's uncompressed one.
#[test]
fn damaged_mat_files_give_errors_never_a_panic() {
    let dir = scratch("mat");
    made_run(&dir);
    let mut files = vec![dir.join("example_1_max_nts_6.mat")];
    let sphm = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/reference/sphm-matlab/example_1_max_nts_40.mat");
    if sphm.is_file() {
        files.push(sphm);
    } else {
        assert!(!common::in_ci(), "{} is missing under CI", sphm.display());
        eprintln!(
            "{} absent: only the port's MAT-file is fuzzed",
            sphm.display()
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let probe = dir.join("probe.mat");
    for f in &files {
        let good = fs::read(f).unwrap();
        assert!(SphmResults::read(f).is_ok(), "{} reads", f.display());
        let mut cases: Vec<Vec<u8>> = (0..good.len())
            .step_by(good.len() / 200 + 1)
            .map(|n| good[..n].to_vec())
            .collect();
        for _ in 0..400 {
            let mut d = good.clone();
            // Flips in the header and the first element's tags, where damage matters most.
            let k = if rng.random_range(0..2) == 0 {
                rng.random_range(0..d.len().min(512))
            } else {
                rng.random_range(0..d.len())
            };
            d[k] ^= 1 << rng.random_range(0..8);
            cases.push(d);
        }
        for d in cases {
            fs::write(&probe, d).unwrap();
            let _ = SphmResults::read(&probe);
        }
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// The keys of the walled scenes beyond the originals: walls, Tait's equation, shifting,
/// the scenes' sizes, the bodies.
const EXTENSION_KEYS: &[&str] = &[
    "walls.model",
    "walls.slip",
    "walls.layers",
    "walls.spacing",
    "walls.K",
    "flp.eos",
    "flp.tait_gamma",
    "flp.p_background",
    "sph.shifting",
    "sph.hsml_factor",
    "sph.visc_form",
    "sph.kernel_correction",
    "geom.tank_rows",
    "geom.column_cells",
    "geom.column_width",
    "geom.column_height",
    "body.density",
    "body.mass",
    "body.width",
    "body.height",
    "body.radius",
    "body.angle",
    "body.axis",
    "body.position",
    "body.shape",
    "body.spacing",
];

/// Random values of the wall, Tait, size and body keys over the walled scenes: an error
/// or a configuration that validates and reads back, never a panic; the small ones run.
#[test]
fn random_wall_tait_and_body_keys_give_errors_or_runs_never_panics() {
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let scenes = [
        "hydrostatic-tank",
        "hydrostatic-tank-3d",
        "floating-box",
        "floating-box-3d",
        "dam-collapse",
        "shear-cavity",
    ];
    let (mut refused, mut accepted) = (0, 0);
    // (Trials enough for a hundred accepted configurations, with the Tait, shifting and
    // body ranges checked.)
    for trial in 0..3000 {
        let example = scenes[trial % scenes.len()];
        let profile = ["corrected", "accurate"][rng.random_range(0..2)];
        let Ok(mut cfg) = preset(example, profile) else {
            continue;
        };
        let mut ok = true;
        for _ in 0..rng.random_range(1..3) {
            let key = EXTENSION_KEYS[rng.random_range(0..EXTENSION_KEYS.len())];
            let v = match rng.random_range(0..4) {
                0 => format!(
                    "[{}, {}, {}]",
                    value(&mut rng),
                    value(&mut rng),
                    value(&mut rng)
                ),
                1 => format!("1e{}", rng.random_range(-320..320)),
                _ => value(&mut rng),
            };
            match set_and_validate(&cfg, &format!("{key}={v}")) {
                Some(c) => cfg = c,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            refused += 1;
            continue;
        }
        accepted += 1;
        assert_reads_back(&cfg);
        if cfg.geom.nrp <= 1000 && accepted % 10 == 0 {
            a_few_steps(&cfg, 1);
        }
    }
    assert!(
        refused > 300 && accepted > 100,
        "{refused} refused, {accepted} accepted"
    );
    eprintln!("{refused} refused, {accepted} accepted");
}

/// The size keys at random magnitudes, one step each through the command line under an
/// address-space limit of 4 GB (`ulimit -v 4000000`): exit 0, 1 or 2 within a minute,
/// never a panic, an abort or an allocation failure.
#[test]
fn random_sizes_under_a_memory_limit_end_without_abort() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let dir = scratch("sizes");
    let sizes = [
        ("hydrostatic-tank", "sph.hsml_factor"),
        ("hydrostatic-tank", "walls.layers"),
        ("hydrostatic-tank", "walls.spacing"),
        ("hydrostatic-tank", "geom.tank_rows"),
        ("hydrostatic-tank-3d", "geom.tank_rows"),
        ("shear-cavity", "sph.hsml_factor"),
        ("dam-collapse", "geom.column_cells"),
        ("floating-box", "walls.spacing"),
    ];
    for trial in 0..48 {
        let (example, key) = sizes[trial % sizes.len()];
        let profile = ["corrected", "accurate"][rng.random_range(0..2)];
        let v = match rng.random_range(0..3) {
            0 => format!("1e{}", rng.random_range(-300..300)),
            1 => rng.random_range(0u64..100_000_000_000).to_string(),
            _ => format!("{}", rng.random_range(0.0..300.0)),
        };
        let v = if key.ends_with("rows") || key.ends_with("cells") || key.ends_with("layers") {
            v.parse::<f64>()
                .map_or(v.clone(), |x| (x.abs().min(9e18) as u64).to_string())
        } else {
            v
        };
        let line = format!(
            "ulimit -v 4000000 && exec timeout 60 {} run {example} --profile {profile} --set \
             {key}={v} --set walls.model=2 --steps 1 --quiet --out {}",
            env!("CARGO_BIN_EXE_sphm"),
            dir.display()
        );
        let line = if example == "hydrostatic-tank" && rng.random_range(0..2) == 0 {
            line.replace(" --set walls.model=2", "")
        } else {
            line
        };
        let o = std::process::Command::new("sh")
            .args(["-c", &line])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            matches!(o.status.code(), Some(0..=2)) && !err.contains("panicked"),
            "{line}: {:?} {err}",
            o.status
        );
    }
    let _ = fs::remove_dir_all(&dir);
}
