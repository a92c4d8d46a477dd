//! Every detection path of `stability::check_state` and of the neighbour search: the
//! error names the step, the particle, the quantity and its value, and the files written
//! before the failure stay. Also the known blow-ups of Liu & Liu's shock tube with
//! `sle = 1` and `sle = 2` (positions reach ~1e13 within 40 steps in the Fortran).

mod common;

use common::preset;
use sphm::app::config::Config;
use sphm::app::run::{resolve, run, RunOptions};
use sphm::app::simulation::Simulation;
use sphm::app::stability::check_state;
use sphm::examples::shock_tube::shock_tube;
use sphm::parameters::Layout;
use sphm::particles::Particles;
use std::path::{Path, PathBuf};

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-stability-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Run `cfg` into `out`, which must fail; the error with its context chain.
fn failed_run(cfg: &Config, out: &Path, why: &str) -> String {
    let opts = RunOptions {
        out: out.to_path_buf(),
        save_every: 1,
        quiet: true,
    };
    format!("{:#}", run(cfg, &opts).expect_err(why))
}

fn shock_cfg() -> Config {
    preset("shock-tube", "corrected").expect("preset")
}

fn err_of(p: &Particles<1>, step: usize) -> String {
    format!(
        "{:#}",
        check_state(p, &shock_cfg().geom, step).expect_err("must fail")
    )
}

#[test]
fn non_finite_velocity_names_step_particle_quantity_value() {
    let mut p = shock_tube(400, Layout::Sphm);
    assert!(check_state(&p, &shock_cfg().geom, 12).is_ok());
    p.v[6][0] = f64::NAN;
    let e = err_of(&p, 12);
    for part in ["step 12", "particle 7", "velocity vx", "NaN"] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
}

#[test]
fn non_finite_pressure_and_sound_speed_are_caught() {
    let mut p = shock_tube(400, Layout::Sphm);
    p.p[20] = f64::INFINITY;
    let e = err_of(&p, 3);
    for part in ["step 3", "particle 21", "pressure p", "inf"] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
    let mut p = shock_tube(400, Layout::Sphm);
    p.c[20] = f64::NAN;
    let e = err_of(&p, 3);
    assert!(
        e.contains("sound speed c") && e.contains("particle 21"),
        "{e}"
    );
}

#[test]
fn non_positive_density_names_step_particle_value() {
    let mut p = shock_tube(400, Layout::Sphm);
    p.rho[3] = -0.5;
    let e = err_of(&p, 9);
    for part in ["step 9", "particle 4", "non-positive density rho", "-5e-1"] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
    p.rho[3] = 0.0;
    assert!(err_of(&p, 9).contains("density rho = 0e0"));
}

/// A negative e cannot come out of a step (the integrator clamps it, as both originals
/// do); the check still catches one in a state built by hand and says so, and a run
/// started from it fails at step 1 on the sound speed it implies.
#[test]
fn negative_energy_is_reported_and_the_integrator_clamps_it() {
    let mut p = shock_tube(400, Layout::Sphm);
    p.e[0] = -1.0;
    let e = err_of(&p, 1);
    for part in [
        "step 1",
        "particle 1",
        "negative specific internal energy",
        "-1e0",
        "clamps",
    ] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
    // A run from that state: the equation of state gives p < 0 and c = sqrt(gamma p/rho)
    // = NaN for the particle, which the check after step 1 names (before the clamp could
    // hide it in e).
    // (The engine, as the corrected profile runs it, and the literal port.)
    for nnps in ["sph.NNPS=2", "sph.NNPS=1"] {
        let cfg = shock_cfg().set(nnps).unwrap();
        let mut sim = Simulation::from_particles(&cfg, p.clone());
        let e = format!("{:#}", sim.step().expect_err("must fail"));
        for part in ["step 1", "particle 1", "sound speed c", "NaN"] {
            assert!(e.contains(part), "{nnps}: {part:?} missing in: {e}");
        }
    }
}

/// The domain box `geom.x_mingeom .. x_maxgeom`: a particle outside fails the check.
#[test]
fn leaving_the_domain_box_names_the_axis_and_keys() {
    let mut p = shock_tube(400, Layout::Sphm);
    p.x[399][0] = 10.5;
    let e = err_of(&p, 4);
    for part in [
        "step 4",
        "particle 400",
        "left the allowed region",
        "x = 1.05e1",
        "geom.x_maxgeom",
    ] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
}

/// Liu & Liu's shock tube with `sle = 1` / `sle = 2` blows up (the Fortran writes
/// positions of 1e13 by step 40). The port stops at the first step its scene's limits
/// see it and reports it: sle = 1 at step 4 (particle 316 faster than the gas's speed
/// limit, twice its escape speed; a step later it would leave the tube's region), sle = 2
/// at step 22 (the energy of the undriven tube has grown by more than 10 %); the steps
/// before stay on disk.
#[test]
fn liu_shock_tube_with_sle_blows_up_and_is_reported() {
    for (sle, step, what) in [
        (1, 4, "particle 316 moves at |v| = 1.56998"),
        (2, 22, "the total energy sum m (|v|^2/2 + e) grew"),
    ] {
        let cfg =
            resolve("shock-tube", Some("liu"), &[format!("sph.sle={sle}")], None).expect("config");
        let out = tmp_dir(&format!("sle{sle}"));
        let e = failed_run(&cfg, &out, "the run must stop");
        for part in [
            format!("unstable at step {step}:"),
            what.to_string(),
            out.display().to_string(),
        ] {
            assert!(e.contains(&part), "sle={sle}: {part:?} missing in: {e}");
        }
        for s in 1..step {
            assert!(
                out.join(format!("step_{s:05}.csv")).is_file(),
                "step {s} kept"
            );
        }
        assert!(!out.join(format!("step_{step:05}.csv")).exists());
        assert!(out.join("run.toml").is_file() && out.join("time.csv").is_file());
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// Liu & Liu's shock tube with `sle = 1`, stepped by the literal port alone (no checks,
/// as the Fortran runs): `steps` steps, or until `stop` says so; the state after each.
fn liu_sle1_unchecked(steps: usize, mut stop: impl FnMut(usize, &Particles<1>) -> bool) {
    let cfg = resolve("shock-tube", Some("liu"), &["sph.sle=1".into()], None).unwrap();
    let p = cfg.setup();
    let mut geom = sphm::input::input::<1>(&p);
    let mut ts = sphm::time_integration::TimeState::start(&p);
    for _ in 0..steps {
        sphm::time_integration::time_step(&mut geom, &p, &mut ts).unwrap();
        if stop(ts.its, &geom) {
            break;
        }
    }
}

/// Without any check the blow-up is what the Fortran prints: |x| beyond 1e12 within 40
/// steps.
#[test]
fn liu_sle1_unchecked_reaches_the_fortran_magnitudes() {
    let mut xmax: f64 = 0.0;
    liu_sle1_unchecked(40, |_, geom| {
        xmax = geom
            .x
            .as_flattened()
            .iter()
            .fold(xmax, |a, x| a.max(x.abs()));
        false
    });
    assert!(xmax > 1e12, "max |x| = {xmax:e}");
}

/// `sph.max_nia` overflow in the neighbour search: the error names the step, the pair
/// (both particles), the key and its value; earlier steps stay on disk.
#[test]
fn max_nia_overflow_names_step_pair_and_key() {
    // The pair counts of the corrected shock tube, step by step.
    let cfg = shock_cfg();
    let mut sim = Simulation::<1>::new(&cfg).unwrap();
    let mut counts = Vec::new();
    for _ in 0..cfg.tip.max_nts {
        sim.step().unwrap();
        let engine = sim
            .engine_mut()
            .expect("the corrected profile runs the engine");
        counts.push(engine.pairs());
    }
    let limit = counts[0];
    let first_over = counts
        .iter()
        .position(|&c| c > limit)
        .expect("the pair count grows during the run")
        + 1;
    assert!(first_over > 1);
    let cfg = resolve(
        "shock-tube",
        Some("corrected"),
        &[format!("sph.max_nia={limit}")],
        None,
    )
    .unwrap();
    let out = tmp_dir("max-nia");
    let e = failed_run(&cfg, &out, "overflow");
    for part in [
        format!("at step {first_over}"),
        "too many interactions".into(),
        format!("sph.max_nia = {limit}"),
        "particle".into(),
    ] {
        assert!(e.contains(&part), "{part:?} missing in: {e}");
    }
    for s in 1..first_over {
        assert!(out.join(format!("step_{s:05}.csv")).is_file());
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The non-finite path on a real state: left unchecked, Liu & Liu's `sle = 1` shock tube
/// runs on until a position overflows to -inf (step 265); the check names it.
#[test]
fn non_finite_position_of_a_real_state_is_named() {
    let mut named = None;
    // The allowed region opened to +-1e300, so that the first particle the check names is
    // the non-finite one, not one of the particles that left the box before.
    let mut open = shock_cfg().geom;
    (open.x_mingeom, open.x_maxgeom) = (-1e300, 1e300);
    liu_sle1_unchecked(400, |its, geom| {
        let bad = geom.x.iter().any(|x| !x[0].is_finite());
        if bad {
            named = Some(format!(
                "{:#}",
                check_state(geom, &open, its).expect_err("non-finite")
            ));
        }
        bad
    });
    let e = named.expect("a position overflows within 400 steps");
    for part in [
        "unstable at step 265",
        "particle 188",
        "non-finite position x",
        "-inf",
    ] {
        assert!(e.contains(part), "{part:?} missing in: {e}");
    }
}

/// SPHM's dam collapse as shipped (10000 steps of 1e-3 s) does not finish: particle 40,
/// thrown up above the left wall's top, has at step 7177 a single neighbour (particle 19,
/// at r = 1.86 h, where the quartic kernel is negative: 1.70 < r/h < 2), so the CSPM
/// denominator m/rho_40 W(0) + m/rho_19 W_40,19 is -1.1e-4 and its density
/// 454/(-1.1e-4) = -4.1e6. The run stops there, naming the step, the particle and the
/// density.
#[test]
fn sphm_dam_collapse_stops_at_a_negative_cspm_density() {
    let cfg = preset("dam-collapse", "sphm").expect("preset");
    assert_eq!(cfg.tip.max_nts, 10000);
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    let err = loop {
        match sim.step() {
            Ok(info) => assert!(info.its < cfg.tip.max_nts, "the run finished"),
            Err(e) => break e,
        }
    };
    let msg = format!("{err:#}");
    assert!(
        err.chain()
            .any(|c| c.is::<sphm::app::stability::Unstable>()),
        "{msg}"
    );
    assert!(
        msg.contains("unstable at step 7177")
            && msg.contains("particle 40 has non-positive density rho"),
        "{msg}"
    );
}

/// SPHM's gas column with every SPHM quirk repaired (energy integrated, h kept, each wall
/// particle once, the adiabatic sound speed, XSPH moving the particles only) runs its
/// 10000 steps.
#[test]
fn repaired_gas_column_finishes_its_10000_steps() {
    let mut cfg = preset("dam-collapse", "sphm").expect("preset");
    for s in sphm::app::profiles::SPHM_GAS_REPAIRED {
        cfg = cfg.set(s).unwrap();
    }
    assert_eq!(cfg.tip.max_nts, 10000);
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    for _ in 0..cfg.tip.max_nts {
        sim.step().unwrap_or_else(|e| panic!("{e:#}"));
    }
    assert!((sim.time - 10.0).abs() < 1e-9, "t = {}", sim.time);
}
