//! `sphm validate`: the reproduced figures of the reference data (L1 density error of
//! the shock tube at t = 0.2: SPHM 0.0576, Liu & Liu 0.0155), the outputs of the three
//! validation commands, and the convergence sweep at small k.

mod common;

use common::{reference_dir, Table};
use sphm::app::run::resolve;
use sphm::app::shock_error::l1_density_error;
use sphm::app::validate::{self, shock_tube_run, ShockOptions};
use sphm::app::validate_cavity::{self as cavity, CavityOptions};
use sphm::app::validate_convergence::{self as convergence, observed_order, ConvergenceOptions};
use std::path::PathBuf;

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-validate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// 3 significant digits, as the reference README prints them.
fn sig3(v: f64) -> String {
    format!("{v:.2e}")
}

/// The port's runs give the README's figures: SPHM (energy frozen by its bug) 0.0576,
/// Liu & Liu (cubic spline) 0.0155, at t = 0.2 (40 steps of 5e-3).
#[test]
fn shock_tube_l1_density_error_reproduces_the_reference_figures() {
    for (profile, expected) in [("sphm", "5.76e-2"), ("liu", "1.55e-2")] {
        let cfg = resolve("shock-tube", Some(profile), &[], None).unwrap();
        let r = shock_tube_run(profile, &cfg).unwrap();
        assert_eq!(r.steps, 40, "{profile}: t = 0.2 is 40 steps");
        assert!((r.time - 0.2).abs() < 1e-12);
        assert_eq!(
            sig3(r.errors.rho.l1),
            expected,
            "{profile}: {}",
            r.errors.rho.l1
        );
    }
}

/// The same definition applied to the originals' own step-40 output gives the same
/// figures (so the definition, not a tuned one, is what reproduces them).
#[test]
fn the_definition_gives_the_figures_on_the_originals_output() {
    for (dir, expected) in [("sphm-octave", "5.76e-2"), ("liu-fortran", "1.55e-2")] {
        let t = Table::read(&reference_dir().join(dir).join("shock_tube/step_00040.csv"));
        let col = |name: &str| t.header.iter().position(|h| h == name).unwrap();
        let n = t.rows.len();
        let mut p = sphm::particles::Particles::<1>::zeros(n, 0);
        for (i, row) in t.rows.iter().enumerate() {
            p.x[i][0] = row[col("x")];
            p.v[i][0] = row[col("v")];
            p.rho[i] = row[col("rho")];
            p.p[i] = row[col("p")];
            p.e[i] = row[col("e")];
            p.mass[i] = 0.75 / n as f64;
        }
        assert_eq!(sig3(l1_density_error(&p, 0.2)), expected, "{dir}");
    }
}

#[test]
fn validate_shock_tube_writes_table_csv_and_figure() {
    let out = tmp_dir("shock");
    let runs = validate::shock_tube(&ShockOptions {
        profiles: Vec::new(),
        sets: Vec::new(),
        out: out.clone(),
    })
    .unwrap();
    // One run per profile (every profile when none is named).
    let n = sphm::app::config::Profile::ALL.len();
    assert_eq!(runs.len(), n);
    let csv = std::fs::read_to_string(out.join("shock_tube_errors.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + n * 4);
    assert!(csv.starts_with("profile,quantity,L1,L2,Linf"));
    let parts = std::fs::read_to_string(out.join("shock_tube_parts.csv")).unwrap();
    assert_eq!(parts.lines().count(), 1 + n * 4);
    let png = std::fs::metadata(out.join("shock_tube_profiles.png")).unwrap();
    assert!(png.len() > 10_000, "PNG of {} bytes", png.len());
    for r in &runs {
        for (q, n) in r.errors.quantities() {
            assert!(n.l1 <= n.l2 && n.l2 <= n.linf, "{} {q}: {n:?}", r.label);
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The accurate profile meets the shock tube's targets; the parts' table adds up; with its
/// methods off (free ends, SPHM's one h) the target is missed and named.
#[test]
fn the_accurate_shock_tube_meets_its_target_and_names_a_miss() {
    let cfg = resolve("shock-tube", Some("accurate"), &[], None).unwrap();
    let r = shock_tube_run("accurate", &cfg).unwrap();
    assert!(r.missed_targets().is_empty(), "{:?}", r.errors);
    assert!(r.errors.rho.l1 <= validate::TARGET_L1_RHO);
    let sum: f64 = r.parts_l1.iter().map(|p| p.rho).sum();
    assert!((sum - r.errors.rho.l1).abs() <= 1e-12, "{sum}");
    // Closed ends: the ends' share is nil.
    assert!(r.parts_l1[0].rho < 1e-5, "{:?}", r.parts_l1[0]);
    let sets: Vec<String> = ["sph.mirror_ends=false", "sph.hsml_factor=0"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let cfg = resolve("shock-tube", Some("accurate"), &sets, None).unwrap();
    let r = shock_tube_run("accurate", &cfg).unwrap();
    let missed = r.missed_targets();
    assert!(
        missed.iter().any(|m| m.contains("L1(rho)")),
        "{missed:?} {:?}",
        r.errors
    );
    // The ends' rarefactions are then in the table.
    assert!(r.parts_l1[0].rho > 1e-4, "{:?}", r.parts_l1[0]);
    // The other profiles have no target.
    let cfg = resolve("shock-tube", Some("corrected"), &[], None).unwrap();
    assert!(shock_tube_run("corrected", &cfg)
        .unwrap()
        .missed_targets()
        .is_empty());
}

#[test]
fn observed_order_of_a_power_law_is_its_exponent() {
    let pts: Vec<(f64, f64)> = (0..5)
        .map(|k| {
            let n = 400.0 * 2f64.powi(k);
            (n, 3.0 * n.powf(-0.75))
        })
        .collect();
    assert!((observed_order(&pts) - 0.75).abs() < 1e-12);
}

/// The sweep at k = 0..1: halving dx and dt lowers the L1 error; files are written.
#[test]
fn convergence_sweep_at_small_k() {
    let out = tmp_dir("conv");
    let pts = convergence::convergence(&ConvergenceOptions {
        max_k: 1,
        nnps: 1,
        methods: vec!["cubic".into(), "quartic+sle2".into()],
        out: out.clone(),
    })
    .unwrap();
    assert_eq!(pts.len(), 4);
    for m in ["cubic", "quartic+sle2"] {
        let e: Vec<f64> = pts
            .iter()
            .filter(|p| p.method == m)
            .map(|p| p.errors.rho.l1)
            .collect();
        assert!(e[1] < 0.75 * e[0], "{m}: {e:?}");
    }
    let csv = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    for f in [
        "convergence_error_vs_n.png",
        "convergence_error_vs_time.png",
    ] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 5_000, "{f}");
    }
    let bad = convergence::convergence(&ConvergenceOptions {
        max_k: 0,
        nnps: 1,
        methods: vec!["nope".into()],
        out: out.clone(),
    })
    .unwrap_err();
    assert!(format!("{bad}").contains("--method \"nope\" is not allowed"));
    let _ = std::fs::remove_dir_all(&out);
}

/// A short cavity run: the comparison machinery and the outputs (the steady-state run
/// is the ignored test below and `sphm validate shear-cavity`).
#[test]
fn validate_shear_cavity_short_run_writes_outputs() {
    let out = tmp_dir("cavity");
    let r = cavity::shear_cavity(&CavityOptions {
        profile: Some("corrected".into()),
        re: 1.0,
        sets: Vec::new(),
        steps: Some(100),
        grid: 32,
        monitor_every: 50,
        out: out.clone(),
    })
    .unwrap();
    assert_eq!(r.steps, 100);
    assert_eq!(r.monitor.len(), 1);
    assert_eq!(r.u_line.len(), 40);
    // At t = 5e-3 s the interior is still nearly at rest: the error is about the size of
    // the reference flow itself, and finite.
    assert!(
        r.u_l2.is_finite() && r.u_l2 > 0.05 && r.u_l2 < 1.0,
        "{}",
        r.u_l2
    );
    for f in [
        "shear_cavity_centrelines.csv",
        "shear_cavity_steadiness.csv",
        "shear_cavity_velocity.png",
        "shear_cavity_centrelines.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// The steady cavity (corrected profile, 10000 steps of 5e-5 s, t = 0.5 s; ~2 min with
/// the all-pairs search). Acceptance criteria, not a snapshot: the particle velocities
/// have stopped drifting (rms change rate below 2 V_lid per second; measured 0.88, the
/// noise floor reached by t ~ 0.2 s), the centreline errors are steady (spread of the
/// last 8 samples below 0.02 V_lid; measured 0.072-0.082), and both centreline rms
/// errors are below 0.1 V_lid (measured u 0.0821, v 0.0495).
#[test]
#[ignore = "about 2 minutes: cargo test --release -- --ignored, or sphm validate shear-cavity"]
fn steady_cavity_centrelines_agree_with_the_reference() {
    let out = tmp_dir("cavity-steady");
    let r = cavity::shear_cavity(&CavityOptions {
        profile: Some("corrected".into()),
        re: 1.0,
        sets: Vec::new(),
        steps: None,
        grid: 128,
        monitor_every: 500,
        out: out.clone(),
    })
    .unwrap();
    assert_eq!(r.steps, 10000);
    let last = r.monitor.last().unwrap();
    assert!(last.rms_rate < 2.0, "{last:?}");
    let tail: Vec<f64> = r.monitor.iter().rev().take(8).map(|m| m.u_l2).collect();
    let spread = tail.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - tail.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(spread < 0.02, "{tail:?}");
    assert!(r.u_l2 < 0.1 && r.v_l2 < 0.1, "u {} v {}", r.u_l2, r.v_l2);
    let _ = std::fs::remove_dir_all(&out);
}

/// The accurate cavity's verdict (`sphm validate shear-cavity --profile accurate` exits 1
/// on a miss): each target named with its value, on hand-made results.
#[test]
fn cavity_targets_name_what_is_missed() {
    use cavity::{CavityValidation, Steadiness};
    let sample = |t: f64, e: f64| Steadiness {
        t,
        rms_rate: 0.0,
        max_rate: 0.0,
        u_l2: e,
        v_l2: e,
    };
    let mut r = CavityValidation {
        steps: 10000,
        time: 0.5,
        wall_seconds: 1.0,
        monitor: vec![sample(0.1, 0.05), sample(0.2, 0.009), sample(0.5, 0.008)],
        u_l2: 0.008,
        u_max: 0.02,
        v_l2: 0.009,
        v_max: 0.02,
        u_line: vec![(0.4, -0.201, -0.2077), (0.5, -0.1, -0.1)],
        v_line: vec![],
    };
    // u_min -0.201 against -0.2077: 3.2 % weak.
    assert!((r.u_min_ratio() - 0.201 / 0.2077).abs() < 1e-15);
    assert_eq!(
        r.missed_targets(),
        ["u_min -3.2 % off the reference's (target 3 %)"]
    );
    r.u_line[0].1 = -0.205;
    assert!(r.missed_targets().is_empty(), "{:?}", r.missed_targets());
    r.monitor[2].v_l2 = 0.0125;
    r.u_l2 = 0.0129;
    assert_eq!(
        r.missed_targets(),
        [
            "L2(u) = 0.0129 > 0.01 at the end",
            "L2 = 0.0125 > 0.01 at t = 0.5000 s"
        ]
    );
}

/// A sweep whose finest run no machine holds is refused before its first run and before
/// any file (it ran every coarser run first, then overflowed the shift of 400 2^k).
#[test]
fn a_convergence_sweep_too_fine_for_memory_is_refused_first() {
    let out = std::env::temp_dir().join(format!("sphm-sweep-too-fine-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    for (k, wants) in [
        (
            40,
            "--max-k 40 is too large: the run of N = 439804651110400 particles",
        ),
        (100, "--max-k 100 is not allowed"),
        (u32::MAX, "is not allowed: N = 400 2^k = inf"),
    ] {
        let opts = sphm::app::validate_convergence::ConvergenceOptions {
            max_k: k,
            nnps: 2,
            methods: vec!["cubic".into()],
            out: out.clone(),
        };
        let e = format!(
            "{:#}",
            sphm::app::validate_convergence::convergence(&opts).unwrap_err()
        );
        assert!(e.contains(wants), "{e}");
        assert!(!out.exists());
    }
}

/// `sphm validate shear-cavity --re 100`, a short run: flp.eta = 1e-5, the time step the
/// accurate profile derives from it, Ghia's points sampled, the outputs written.
#[test]
fn re_100_short_run_samples_ghias_points_and_writes_outputs() {
    use sphm::app::validate_ghia::{ghia_cavity, GHIA_U, GHIA_V};
    let out = tmp_dir("ghia");
    let r = ghia_cavity(&CavityOptions {
        profile: None,
        re: 100.0,
        sets: Vec::new(),
        steps: Some(40),
        grid: 32,
        monitor_every: 20,
        out: out.clone(),
    })
    .unwrap();
    assert_eq!((r.steps, r.dt), (40, 6.25e-4));
    assert_eq!(r.monitor.len(), 1);
    assert_eq!((r.u_points.len(), r.v_points.len()), (17, 17));
    for (k, p) in r.u_points.iter().enumerate() {
        assert_eq!((p.0, p.2), GHIA_U[k]);
    }
    assert_eq!(r.v_points[8].2, GHIA_V[8].1);
    // At t = 0.025 L/U the interior is still at rest: the error is about Ghia's profile.
    assert!(r.u_rms > 0.05 && r.u_rms < 0.3, "{}", r.u_rms);
    assert!(!r.missed_targets().is_empty());
    for f in [
        "shear_cavity_re100_ghia.csv",
        "shear_cavity_re100_centrelines.csv",
        "shear_cavity_re100_centrelines.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// `--re 100` sets flp.eta itself and runs to a time: a user's flp.eta or tip.max_nts is
/// refused by name, as is a Reynolds number without a reference.
#[test]
fn re_100_refuses_what_it_sets_itself() {
    use sphm::app::validate_ghia::ghia_cavity;
    let opts = |re: f64, set: &str| CavityOptions {
        profile: None,
        re,
        sets: vec![set.to_string()],
        steps: Some(1),
        grid: 32,
        monitor_every: 20,
        out: tmp_dir("ghia-refused"),
    };
    let e = format!(
        "{:#}",
        ghia_cavity(&opts(100.0, "flp.eta=1e-4")).unwrap_err()
    );
    assert!(
        e.contains("--set flp.eta=1e-4 is not allowed with --re 100"),
        "{e}"
    );
    let e = format!(
        "{:#}",
        ghia_cavity(&opts(100.0, "tip.max_nts=5")).unwrap_err()
    );
    assert!(e.contains("--set tip.max_nts=5 is not allowed"), "{e}");
    let e = format!("{:#}", ghia_cavity(&opts(7.0, "sph.skf=1")).unwrap_err());
    assert!(e.contains("--re 7 is not allowed: 1 or 100"), "{e}");
    let e = format!(
        "{:#}",
        cavity::shear_cavity(&opts(7.0, "sph.skf=1")).unwrap_err()
    );
    assert!(e.contains("--re 7 is not allowed here"), "{e}");
}
