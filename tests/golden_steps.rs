//! Step-by-step comparison with the originals' outputs in `reference/`.
//!
//! For every step in the reference data and every field f:
//! max_i |port_i - ref_i| / max_i |ref_i| <= 1e-10.
//! The port reproduces both originals to round-off (~1e-13 after 20-1000 steps); the
//! tolerance leaves room only for the different order of floating-point operations
//! (Octave's `pow` and `norm`, gfortran's expression order).
//!
//! The `sphm` and `liu` profiles search with `sph.NNPS = 1`, so these runs step with the
//! literal port (the routines at the top of the crate), not with the engine.

mod common;

use common::{assert_step_matches, preset, reference_dir, Table};
use sphm::app::config::Config;
use sphm::app::simulation::Simulation;
use sphm::time_integration::{time_step, TimeState};

/// The tolerance the issue states for the step-by-step comparison.
const TOL: f64 = 1e-10;

/// Run `example` under `profile` and compare each listed step with `folder`.
fn check<const D: usize>(example: &str, profile: &str, folder: &str, steps: &[usize]) {
    let cfg = preset(example, profile).unwrap();
    check_cfg::<D>(&cfg, &format!("{example} {profile}"), folder, steps);
}

/// Run `cfg` with the literal port alone, as the originals run (no stability checks:
/// SPHM runs on where the port's checks would stop a run, and its numbers are still the
/// reference), and compare each listed step with `folder`.
fn check_cfg<const D: usize>(cfg: &Config, label: &str, folder: &str, steps: &[usize]) {
    let sim = Simulation::<D>::new(cfg).unwrap();
    assert!(
        !sim.uses_engine(),
        "{label}: the literal port steps this run"
    );
    let p = cfg.setup();
    let mut geom = sim.parts;
    let mut ts = TimeState::<D>::start(&p);
    let dir = reference_dir().join(folder);
    let times = Table::read(&dir.join("time.csv"));
    let t_ref = times.col("t");
    let last = *steps.iter().max().unwrap();
    let mut worst = 0.0f64;
    let mut checked = 0;
    while ts.its < last {
        time_step(&mut geom, &p, &mut ts).unwrap();
        if steps.contains(&ts.its) {
            let file = dir.join(format!("step_{:05}.csv", ts.its));
            worst = worst.max(assert_step_matches(&geom, &file, ts.its, TOL));
            let k = times
                .col("step")
                .iter()
                .position(|&s| s as usize == ts.its)
                .unwrap_or_else(|| panic!("{label}: step {} not in time.csv", ts.its));
            let dt_rel = (ts.time - t_ref[k]).abs() / t_ref[k];
            assert!(
                dt_rel <= TOL,
                "{label} step {}: t = {} vs {}",
                ts.its,
                ts.time,
                t_ref[k]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, steps.len());
    eprintln!("{label}: {checked} steps, worst relative difference {worst:e}");
}

/// Every SPHM switch that the shipped cases do not cover, each a reference run of SPHM
/// under Octave (`reference/sphm-octave/cases.csv`, made by `reference/scripts/`; see
/// `reference/PROVENANCE.md`): the shipped parameters plus the case's overrides, every
/// field of every step to 1e-10. A case listed without its data fails.
#[test]
fn sphm_switch_cases_match_octave() {
    let manifest = reference_dir().join("sphm-octave/cases.csv");
    let text = std::fs::read_to_string(&manifest).expect("reference/sphm-octave/cases.csv");
    let mut cases = 0;
    for line in text.lines().skip(1) {
        let cols: Vec<&str> = line.splitn(5, ',').collect();
        let [folder, case, example, steps, overrides] = cols[..] else {
            panic!("{}: malformed line {line:?}", manifest.display())
        };
        let mut cfg = preset(example, "sphm").unwrap();
        for s in overrides.split_whitespace() {
            cfg = cfg
                .set(s)
                .unwrap_or_else(|e| panic!("{case}: --set {s}: {e}"));
        }
        let steps: Vec<usize> = (1..=steps.parse::<usize>().unwrap()).collect();
        cfg.tip.max_nts = steps.len();
        let folder = format!("sphm-octave/{folder}");
        let label = format!("{case} ({overrides})");
        match example {
            "shock-tube" => {
                check_cfg::<1>(&cfg, &label, &folder, &steps);
            }
            _ => {
                check_cfg::<2>(&cfg, &label, &folder, &steps);
            }
        }
        cases += 1;
    }
    assert!(cases >= 20, "only {cases} cases in {}", manifest.display());
}

/// SPHM's shock tube with XSPH blows up (its correction is added to the velocity without
/// dt): the port follows it to round-off for 15 steps (sphm_switch_cases_match_octave),
/// then its stability check stops the run at step 15 (a particle faster than twice the
/// gas's escape speed), naming the step, the particle and the quantity, where SPHM runs
/// on into garbage (|x| ~ 2e5 at step 40).
#[test]
fn sphm_xsph_shock_tube_is_stopped_as_unstable() {
    let mut cfg = preset("shock-tube", "sphm").unwrap();
    cfg = cfg.set("sph.avg_velocity=true").unwrap();
    let mut sim = Simulation::<1>::new(&cfg).unwrap();
    let err = loop {
        match sim.step() {
            Ok(info) => assert!(info.its < 40, "the blow-up went unnoticed for 40 steps"),
            Err(e) => break e,
        }
    };
    let msg = format!("{err:#}");
    assert!(
        msg.contains("unstable at step") && msg.contains("particle"),
        "{msg}"
    );
    assert!(
        err.chain()
            .any(|c| c.is::<sphm::app::stability::Unstable>()),
        "{msg}"
    );
    eprintln!("{msg}");
}

/// The cases where SPHM itself stops with an error (`reference/sphm-octave/errors.csv`):
/// the `sphm` profile (quirks.sphm_errors) refuses them as SPHM fails.
#[test]
fn sphm_profile_refuses_what_sphm_cannot_run() {
    let path = reference_dir().join("sphm-octave/errors.csv");
    let text = std::fs::read_to_string(&path).expect("reference/sphm-octave/errors.csv");
    let mut n = 0;
    for line in text.lines().skip(1) {
        let cols: Vec<&str> = line.splitn(5, ',').collect();
        let (example, overrides) = (cols[1], cols[3]);
        let mut cfg = preset(example, "sphm").unwrap();
        let refused = overrides
            .split_whitespace()
            .try_for_each(|s| cfg.set(s).map(|c| cfg = c))
            .and_then(|_| cfg.validate());
        assert!(refused.is_err(), "{line}: the sphm profile runs it");
        n += 1;
    }
    assert!(n >= 1);
}

#[test]
fn sphm_shock_tube_40_steps_match_octave() {
    check::<1>(
        "shock-tube",
        "sphm",
        "sphm-octave/shock_tube",
        &(1..=40).collect::<Vec<_>>(),
    );
}

#[test]
fn sphm_shear_cavity_20_steps_match_octave() {
    check::<2>(
        "shear-cavity",
        "sphm",
        "sphm-octave/shear_cavity",
        &(1..=20).collect::<Vec<_>>(),
    );
}

/// SPHM's example 3, the dam collapse (`dam_collapse_parameters.m` as shipped, 400 gas
/// particles and 336 virtual ones): of its 40 reference steps, steps 1, 2, 3, 10, 20 and
/// 40 are stored (a step file is ~50 KB); every step runs, these are compared.
#[test]
fn sphm_dam_collapse_40_steps_match_octave() {
    check::<2>(
        "dam-collapse",
        "sphm",
        "sphm-octave/dam_collapse",
        &[1, 2, 3, 10, 20, 40],
    );
}

/// The dam collapse's virtual particles as SPHM's `dam_collapse_virtual_part.m` leaves
/// them (SPHM's final `geom`, `reference/sphm-octave/dam_collapse/virtual_particles.csv`):
/// every one of the 336 rows exactly, including the two that a later wall overwrites.
#[test]
fn sphm_dam_collapse_virtual_particles_match_octave() {
    let cfg = preset("dam-collapse", "sphm").unwrap();
    let sim = Simulation::<2>::new(&cfg).unwrap();
    let p = &sim.parts;
    let t = Table::read(&reference_dir().join("sphm-octave/dam_collapse/virtual_particles.csv"));
    assert_eq!(t.rows.len(), p.nvp, "number of virtual particles");
    let (index, x, y) = (t.col("index"), t.col("x"), t.col("y"));
    let (vx, vy, part_type) = (t.col("vx"), t.col("vy"), t.col("part_type"));
    for k in 0..p.nvp {
        let i = p.nrp + k;
        assert_eq!(index[k] as usize, i + 1, "row {k}: SPHM's 1-based index");
        assert_eq!(p.x[i], [x[k], y[k]], "virtual particle {}", i + 1);
        assert_eq!(p.v[i], [vx[k], vy[k]], "virtual particle {}", i + 1);
        assert_eq!(
            p.part_type[i] as f64,
            part_type[k],
            "virtual particle {}",
            i + 1
        );
    }
}

#[test]
fn liu_shock_tube_40_steps_match_fortran() {
    check::<1>(
        "shock-tube",
        "liu",
        "liu-fortran/shock_tube",
        &(1..=40).collect::<Vec<_>>(),
    );
}

#[test]
fn liu_shear_cavity_1000_steps_match_fortran() {
    let mut steps: Vec<usize> = (1..=40).collect();
    steps.extend((1..=10).map(|k| 100 * k));
    check::<2>("shear-cavity", "liu", "liu-fortran/shear_cavity", &steps);
}

/// The comparison must be able to fail: the other profile's run does not match.
#[test]
fn comparison_detects_a_different_profile() {
    let cfg = preset("shock-tube", "corrected").unwrap();
    let mut sim = Simulation::<1>::new(&cfg).unwrap();
    for _ in 0..10 {
        sim.step().unwrap();
    }
    let file = reference_dir().join("sphm-octave/shock_tube/step_00010.csv");
    let t = Table::read(&file);
    let d = common::rel_max_diff(&common::field(&sim.parts, "e"), &t.col("e"));
    assert!(
        d > 1e-3,
        "corrected energy should differ from SPHM's frozen one: {d}"
    );
}
