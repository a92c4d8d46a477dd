//! The cases `sphm bench` times are the ones it says: the refined shock tube keeps t = 0.2
//! and the 4:1 spacing, the scaling box is at rest and stays so.

use sphm::app::bench::{resting_box, shock_tube_refined};
use sphm::app::simulation::Simulation;
use sphm::parameters::Nnps;

#[test]
fn refined_shock_tube_reaches_t_0_2_with_dt_scaled() {
    for profile in ["sphm", "liu", "corrected"] {
        let cfg = shock_tube_refined(profile, 1600).unwrap();
        assert_eq!(cfg.geom.nrp, 1600);
        assert_eq!(cfg.tip.max_nts, 160);
        assert!((cfg.tip.dt - 1.25e-3).abs() < 1e-15);
        assert!((cfg.tip.dt * cfg.tip.max_nts as f64 - 0.2).abs() < 1e-12);
        let p = Simulation::<1>::new(&cfg).unwrap().parts;
        // 4:1 spacing: left neighbours 4x closer than right ones.
        let dl = p.x[1][0] - p.x[0][0];
        let dr = p.x[p.nrp - 1][0] - p.x[p.nrp - 2][0];
        assert!(
            (dr / dl - 4.0).abs() < 1e-9,
            "{profile}: spacing ratio {}",
            dr / dl
        );
    }
    assert!(shock_tube_refined("corrected", 1000).is_err());
}

#[test]
fn scaling_box_stays_at_rest() {
    let (cfg, parts) = resting_box(10_000).unwrap();
    assert_eq!(parts.nrp, 10_000);
    assert_eq!(cfg.sph.NNPS, Nnps::LinkList);
    let mut sim = Simulation::from_particles(&cfg, parts);
    assert!(sim.uses_engine());
    for _ in 0..5 {
        sim.step().unwrap();
    }
    // The free edges expand (p = c^2 rho pushes outwards). A step carries information at
    // most one support radius (2 h = 2 dx) inwards, so after 5 steps the particles more than
    // 12 spacings inside have seen no edge: they are still at rest.
    let dx = 1e-3 / 100.0;
    let mut interior = 0;
    for i in 0..sim.parts.nrp {
        let [x, y] = sim.parts.x[i];
        if x.min(y).min(1e-3 - x).min(1e-3 - y) > 12.0 * dx {
            interior += 1;
            let v = sim.parts.v[i][0].hypot(sim.parts.v[i][1]);
            assert!(v < 1e-12, "particle {i} at ({x}, {y}) moves: |v| = {v}");
        }
    }
    assert!(interior > 5000);
}

/// Sizes past any memory are refused by name, before anything is built or written: the
/// scaling box (its side squared wrapped, then an index panicked), the refined tube (its
/// pair room wrapped), and `sphm bench --max-n` before its coarser runs.
#[test]
fn bench_sizes_past_any_memory_are_refused_first() {
    for n in [100_000_000_000_000, usize::MAX] {
        let e = format!("{:#}", resting_box(n).unwrap_err());
        assert!(
            e.contains("geom.nrp = ") && e.contains("is too large"),
            "{e}"
        );
    }
    let e = format!(
        "{:#}",
        shock_tube_refined("corrected", 400 << 50).unwrap_err()
    );
    assert!(e.contains("is too large"), "{e}");
    assert_eq!(
        sphm::app::bench::shock_sizes(usize::MAX).last(),
        Some(&(400 << 55))
    );
    let out = std::env::temp_dir().join(format!("sphm-bench-too-large-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let opts = sphm::app::bench::BenchOptions {
        out: out.clone(),
        profiles: vec!["corrected".into()],
        shock_n_max: usize::MAX,
        cavity_steps: 0,
        scaling: false,
        scaling_max: 0,
        scaling_threads: vec![1],
    };
    let e = format!(
        "{:#}",
        sphm::app::bench::bench(&opts, std::path::Path::new("sphm")).unwrap_err()
    );
    assert!(
        e.contains("--max-n 18446744073709551615") && e.contains("is too large"),
        "{e}"
    );
    assert!(!out.exists());
}
