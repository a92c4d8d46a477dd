//! The dam collapse's water column (`dam-collapse` under `corrected` and `accurate`):
//! its initial state, its keys and their errors, and its surge front against Martin &
//! Moyce (1952) through `sphm validate dam-collapse`. The resolution study itself (20,
//! 40, 80 particles across) takes some 20 minutes: `sphm validate dam-collapse`.

use sphm::app::config::Profile;
use sphm::app::profiles::preset;
use sphm::app::run::resolve;
use sphm::app::simulation::Simulation;
use sphm::app::validate_dam::{dam_collapse, DamOptions, MARTIN_MOYCE};
use sphm::app::walled_profiles::dam_resolution;
use sphm::parameters::{Example, FluidType};
use sphm::particles::WATER;
use sphm::scene::walls::scene_walls;
use sphm::scheme::keys::{Eos, WallModel};
use std::path::PathBuf;

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-dam-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn err(profile: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match resolve("dam-collapse", Some(profile), &sets, None) {
        Ok(_) => panic!("{sets:?} was accepted"),
        Err(e) => format!("{e:#}"),
    }
}

/// The column a x 2a of water at rest and hydrostatic against the left wall of the
/// 4a x 4a tank, 40 x 80 particles, the Tait equation with c0 = 10 sqrt(2 g H).
#[test]
fn the_water_column_starts_hydrostatic_in_its_tank() {
    for profile in [Profile::Corrected, Profile::Accurate] {
        let cfg = preset(Example::DamCollapse, profile).unwrap();
        let g = &cfg.ext.geom;
        assert_eq!(
            (g.column_width, g.column_height, g.tank_width, g.tank_height),
            (1.0, 2.0, 4.0, 4.0)
        );
        assert_eq!((g.column_cells, cfg.geom.nrp), (40, 3200));
        assert_eq!(cfg.flp.fluid_type, FluidType::Water);
        assert_eq!(cfg.ext.flp.eos, Eos::Tait);
        let c0 = 10.0 * (2.0f64 * 9.81 * 2.0).sqrt();
        assert!((cfg.flp.c_art_water - c0).abs() < 1e-12);
        let sim = Simulation::<2>::new(&cfg).unwrap();
        let p = &sim.parts;
        let dx = 1.0 / 40.0;
        let (mut xmax, mut ymax) = (0.0f64, 0.0f64);
        for i in 0..p.nrp {
            let [x, y] = p.x[i];
            assert!(x > 0.0 && x < 1.0 && y > 0.0 && y < 2.0, "{:?}", p.x[i]);
            (xmax, ymax) = (xmax.max(x), ymax.max(y));
            assert_eq!(p.part_type[i], WATER);
            // rho from p = rho0 g (H - y) under Tait.
            let pressure = 1000.0 * 9.81 * (2.0 - y);
            let rho = 1000.0 * (pressure * 7.0 / (1000.0 * c0 * c0) + 1.0).powf(1.0 / 7.0);
            assert!((p.rho[i] - rho).abs() < 1e-9 * rho, "particle {i}");
        }
        assert!((xmax - (1.0 - dx / 2.0)).abs() < 1e-12 && (ymax - (2.0 - dx / 2.0)).abs() < 1e-12);
        // The wall particles lie behind or on the four walls of the tank.
        let walls = scene_walls::<2>(&cfg.setup());
        assert_eq!(walls.len(), 4);
        for i in p.nrp..p.tnp() {
            assert!(
                walls.iter().any(|w| w.depth(&p.x[i]) >= -1e-12),
                "wall particle {i} at {:?} is in the tank",
                p.x[i]
            );
        }
        let expect = if profile == Profile::Accurate {
            WallModel::Dummy
        } else {
            WallModel::VirtualForce
        };
        assert_eq!(cfg.ext.walls.model, expect);
    }
}

#[test]
fn bad_column_keys_name_key_value_and_what_is_allowed() {
    let e = err("corrected", &["geom.tank_width=4.01"]);
    assert!(
        e.contains("geom.tank_width = 4.01 is not allowed") && e.contains("whole number"),
        "{e}"
    );
    let e = err("corrected", &["geom.column_cells=3"]);
    assert!(e.contains("geom.column_cells = 3 is not allowed"), "{e}");
    // (geom.column_cells alone sets geom.nrp, tests/walls.rs; a geom.nrp given with it is
    // the user's and must agree.)
    let e = err("corrected", &["geom.column_cells=20", "geom.nrp=3200"]);
    assert!(
        e.contains("geom.nrp = 3200 is not allowed") && e.contains("800"),
        "{e}"
    );
    let e = err("corrected", &["geom.tank_height=1"]);
    assert!(e.contains("geom.tank_height = 1 is not allowed"), "{e}");
    let e = err("corrected", &["geom.column_width=-1"]);
    assert!(e.contains("geom.column_width = -1 is not allowed"), "{e}");
    let e = err("sphm", &["geom.tank_width=4"]);
    assert!(
        e.contains("geom.tank_width = 4 is not allowed") && e.contains("gas column"),
        "{e}"
    );
    let sets = vec!["geom.column_width=1".to_string()];
    let e = format!(
        "{:#}",
        resolve("shear-cavity", Some("corrected"), &sets, None).unwrap_err()
    );
    assert!(e.contains("only dam-collapse has a water column"), "{e}");
    // A resolution with what it needs runs.
    let mut cfg = preset(Example::DamCollapse, Profile::Corrected).unwrap();
    dam_resolution(&mut cfg, 10);
    cfg.validate().unwrap();
    assert_eq!(cfg.geom.nrp, 200);
    assert!((cfg.tip.dt - 0.2 * 1.3 * 0.1 / cfg.flp.c_art_water).abs() < 1e-15);
}

/// The measured points, the CSV files and the figure of `sphm validate dam-collapse` on
/// a short coarse run; the front starts at the column's last particle, a - dx/2.
#[test]
fn validate_dam_collapse_writes_the_table_csv_and_figure() {
    let out = tmp_dir("validate");
    let opts = DamOptions {
        profiles: vec!["corrected".into()],
        cells: vec![10],
        t_end: 1.0,
        sets: vec![],
        out: out.clone(),
    };
    let runs = dam_collapse(&opts).unwrap();
    assert_eq!(runs.len(), 1);
    let r = &runs[0];
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert_eq!(r.front[0].0, 0.0);
    assert!((r.front[0].1 - 0.95).abs() < 1e-12, "{:?}", r.front[0]);
    assert!(r.front.last().unwrap().0 >= 1.0 - 1e-9);
    // The points with T < 1 of both series.
    let expected = MARTIN_MOYCE
        .iter()
        .flat_map(|(_, p)| p.iter())
        .filter(|p| p.0 < 1.0)
        .count();
    assert_eq!(r.errors.len(), expected);
    for e in &r.errors {
        assert!(e.z_sph > 1.0 && e.rel.is_finite(), "{e:?}");
    }
    for f in [
        "dam_collapse_front.csv",
        "dam_collapse_errors.csv",
        "dam_collapse_summary.csv",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(text.lines().count() >= 2, "{f}: {text}");
    }
    if sphm::app::plot::ENABLED {
        assert!(out.join("dam_collapse_front.png").exists());
    }
    let bad = DamOptions {
        profiles: vec!["sphm".into()],
        ..opts.clone()
    };
    let e = format!("{:#}", dam_collapse(&bad).unwrap_err());
    assert!(e.contains("gas column"), "{e}");
    let bad = DamOptions {
        sets: vec!["geom.column_cells=20".into()],
        ..opts.clone()
    };
    let e = format!("{:#}", dam_collapse(&bad).unwrap_err());
    assert!(e.contains("--cells sets the resolution"), "{e}");
    let bad = DamOptions {
        cells: vec![20, 0],
        ..opts.clone()
    };
    let e = format!("{:#}", dam_collapse(&bad).unwrap_err());
    assert!(
        e.contains("--cells 0 is not allowed: at least 4 particles across"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The coarsest run of README's dam-break table, unchanged to 3 digits: corrected, 20
/// particles across a, mean |error| 4.60 % and largest 9.72 % against Martin & Moyce
/// over T <= 3 as run, the front at the far wall at T = 3.42; the time origin that fits
/// best, the one the target is read with, is 0.065 later.
#[test]
fn corrected_front_at_20_across_unchanged() {
    let out = tmp_dir("front20");
    let opts = DamOptions {
        profiles: vec!["corrected".into()],
        cells: vec![20],
        t_end: sphm::app::walled_profiles::DAM_T_END,
        sets: vec![],
        out: out.clone(),
    };
    let r = dam_collapse(&opts).unwrap().remove(0);
    let _ = std::fs::remove_dir_all(&out);
    assert!(r.failure.is_none(), "{:?}", r.failure);
    assert_eq!(r.errors.iter().filter(|e| e.t <= 3.0).count(), 9);
    assert!(
        (r.mean_abs() - 0.0460).abs() < 0.0005,
        "mean {}",
        r.mean_abs()
    );
    assert!((r.max_abs() - 0.0972).abs() < 0.0005, "max {}", r.max_abs());
    let t_wall = r.t_wall.expect("the front reaches the far wall");
    assert!((t_wall - 3.424).abs() < 0.0005, "T wall {t_wall}");
    assert!(r.passes());
    // The best-fitting time origin (scored): the front delayed by 0.065 in T, mean
    // |error| 3.13 %, largest 9.81 %.
    let s = r.shift.expect("a time origin fits");
    assert!((s.dt - 0.065).abs() < 0.0026, "{s:?}");
    assert!((s.mean - 0.0313).abs() < 0.0005, "{s:?}");
    assert!((s.max - 0.0981).abs() < 0.0005, "{s:?}");
}

/// `sphm validate dam-collapse` exits 1 exactly when a run misses the target, and says
/// which: the exit status follows the `passes` column of its summary.
#[test]
fn validate_dam_collapse_exit_status_follows_the_verdict() {
    let out = tmp_dir("exit");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sphm"))
        .args([
            "validate",
            "dam-collapse",
            "--profile",
            "corrected",
            "--cells",
            "10",
        ])
        .args(["--t-end", "1.0", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let summary = std::fs::read_to_string(out.join("dam_collapse_summary.csv")).unwrap();
    let header: Vec<&str> = summary.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "passes").unwrap();
    let row: Vec<&str> = summary.lines().nth(1).unwrap().split(',').collect();
    let passes: bool = row[col].parse().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    if passes {
        assert_eq!(o.status.code(), Some(0), "{stderr}");
    } else {
        assert_eq!(o.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("targets missed: corrected at 10 across"),
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}
