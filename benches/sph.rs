//! `cargo bench`: the literal kernel and searches, one step of each example under each
//! profile's method with the literal port and with the fast engine, and a whole
//! shock-tube run (divan). Timings, not tests: nothing here can fail on speed.
//!
//! The steps run as `sphm run` runs them (`Simulation::step`: the step, then the
//! stability checks), on a developed state (the cavity after 500 steps, the shock tube
//! after 20, the 3D box after 5), not the initial lattice, whose branches all go one way.

use divan::{black_box, Bencher};
use sphm::app::config::{Config, EngineChoice};
use sphm::app::simulation::Simulation;
use sphm::direct_find::direct_find;
use sphm::kernel::{kernel, SmoothingKernel};
use sphm::link_list::link_list;
use sphm::parameters::Skf;
use sphm::particles::Particles;
use sphm::single_step::smoothing_kernel;

/// The preset of `example` under `profile`, by their names.
fn preset(example: &str, profile: &str) -> Config {
    sphm::app::profiles::preset(
        sphm::app::profiles::example(example).unwrap(),
        sphm::app::profiles::profile(profile).unwrap(),
    )
    .unwrap()
}

fn main() {
    divan::main();
}

/// W and dW/dx of each kernel (the literal `kernel.m` form) at 1000 distances in 2D.
#[divan::bench(args = [1i64, 2, 3, 4])]
fn kernel_2d(b: Bencher, skf: i64) {
    let k = SmoothingKernel::new(Skf::from_code(&skf).unwrap());
    let rs: Vec<f64> = (0..1000).map(|n| n as f64 * 3e-3).collect();
    b.bench(|| {
        let mut s = 0.0;
        for &r in &rs {
            let (w, dw) = kernel::<2>(black_box(r), [r * 0.6, r * 0.8], 1.0, &k);
            s += w + dw[0];
        }
        s
    });
}

/// How many steps before timing: a developed state.
fn warm_steps(example: &str) -> usize {
    match example {
        "shear-cavity" => 500,
        "shock-tube" => 20,
        _ => 5,
    }
}

/// The state of `example` under the corrected profile after its warm steps.
fn developed<const D: usize>(example: &str) -> (Config, Particles<D>) {
    let cfg = preset(example, "corrected");
    let mut sim = Simulation::<D>::new(&cfg).unwrap();
    for _ in 0..warm_steps(example) {
        sim.step().unwrap();
    }
    (cfg, sim.parts)
}

/// The literal searches on a developed state: `direct_find` (every pair tested) and
/// `link_list` (through cells), the same pairs.
fn search<const D: usize>(b: Bencher, example: &str, cells: bool) {
    let (cfg, parts) = developed::<D>(example);
    let k = smoothing_kernel(&cfg.setup());
    b.bench_local(|| {
        let pairs = if cells {
            link_list(black_box(&parts), &k, cfg.sph.max_nia)
        } else {
            direct_find(black_box(&parts), &k, cfg.sph.max_nia)
        };
        pairs.unwrap().niap()
    });
}

#[divan::bench(args = ["shock-tube", "shear-cavity", "box-3d"], sample_count = 20)]
fn search_direct_find(b: Bencher, example: &str) {
    match example {
        "shock-tube" => search::<1>(b, example, false),
        "shear-cavity" => search::<2>(b, example, false),
        _ => search::<3>(b, example, false),
    }
}

#[divan::bench(args = ["shock-tube", "shear-cavity", "box-3d"], sample_count = 20)]
fn search_link_list(b: Bencher, example: &str) {
    match example {
        "shock-tube" => search::<1>(b, example, true),
        "shear-cavity" => search::<2>(b, example, true),
        _ => search::<3>(b, example, true),
    }
}

/// One step of `example` under `profile` by `engine`, after the warm steps.
fn one_step<const D: usize>(b: Bencher, example: &str, profile: &str, engine: EngineChoice) {
    let mut cfg = preset(example, profile);
    cfg.engine = engine;
    let mut sim = Simulation::<D>::new(&cfg).unwrap();
    for _ in 0..warm_steps(example) {
        sim.step().unwrap();
    }
    b.bench_local(|| {
        let mut s = sim.clone();
        s.step().unwrap().its
    });
}

const PROFILES: [&str; 3] = ["sphm", "liu", "corrected"];

#[divan::bench(args = PROFILES)]
fn step_shock_tube_literal(b: Bencher, profile: &str) {
    one_step::<1>(b, "shock-tube", profile, EngineChoice::Literal);
}

#[divan::bench(args = PROFILES)]
fn step_shock_tube_fast(b: Bencher, profile: &str) {
    one_step::<1>(b, "shock-tube", profile, EngineChoice::Fast);
}

#[divan::bench(args = PROFILES, sample_count = 10)]
fn step_shear_cavity_literal(b: Bencher, profile: &str) {
    one_step::<2>(b, "shear-cavity", profile, EngineChoice::Literal);
}

#[divan::bench(args = PROFILES, sample_count = 20)]
fn step_shear_cavity_fast(b: Bencher, profile: &str) {
    one_step::<2>(b, "shear-cavity", profile, EngineChoice::Fast);
}

#[divan::bench(args = PROFILES)]
fn step_box_3d_literal(b: Bencher, profile: &str) {
    one_step::<3>(b, "box-3d", profile, EngineChoice::Literal);
}

#[divan::bench(args = PROFILES)]
fn step_box_3d_fast(b: Bencher, profile: &str) {
    one_step::<3>(b, "box-3d", profile, EngineChoice::Fast);
}

/// The 40-step shock tube as `sphm run` steps it (each profile's own engine), on a rayon
/// worker.
#[divan::bench(args = PROFILES, sample_count = 20)]
fn shock_tube_40_steps(b: Bencher, profile: &str) {
    let mut cfg = preset("shock-tube", profile);
    cfg.tip.max_nts = 40;
    b.bench(|| {
        sphm::engine::in_pool(|| {
            let mut sim = Simulation::<1>::new(&cfg).unwrap();
            for _ in 0..40 {
                sim.step().unwrap();
            }
            sim.time
        })
    });
}
