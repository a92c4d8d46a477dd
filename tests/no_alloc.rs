//! "No per-step allocation in steady state", measured: a counting global allocator
//! around warm steps of the fast engine (`engine = "fast"`), for each example under each
//! profile's method, through `Simulation::step` as `sphm run` steps them (the stability
//! checks included).
//!
//! The fast engine is what a run needs to be fast; the literal port (the routines at the
//! top of the crate, `engine = "literal"`) returns fresh vectors from every routine, as
//! SPHM's functions return theirs, and is not measured here.

mod common;

use common::preset;
use sphm::app::config::Config;
use sphm::app::simulation::Simulation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Count the allocations of 3 steps after `warm` steps of each example under each
/// profile's method, stepped by the fast engine.
fn count_warm_steps(warm: usize) {
    // One thread: rayon's own bookkeeping of a multi-threaded pool is not the port's.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    pool.install(|| {
        for example in ["shock-tube", "shear-cavity", "box-3d", "floating-box"] {
            // (The floating box under SPHM's and Liu & Liu's methods goes unstable
            // within 50 steps.)
            let profiles = if example == "floating-box" {
                &["corrected", "accurate"][..]
            } else {
                &["sphm", "liu", "corrected", "accurate"][..]
            };
            for &profile in profiles {
                let mut cfg: Config = preset(example, profile)
                    .unwrap()
                    .set("engine=\"fast\"")
                    .unwrap();
                if example == "shock-tube" && profile == "accurate" {
                    // The tube's mirror ends are the literal port's alone: the rest of
                    // the accurate tube (adaptive h and dt) on the engine.
                    cfg = cfg.set("sph.mirror_ends=false").unwrap();
                }
                match example {
                    "shock-tube" => measure::<1>(&cfg, warm, example, profile),
                    "shear-cavity" | "floating-box" => measure::<2>(&cfg, warm, example, profile),
                    _ => measure::<3>(&cfg, warm, example, profile),
                }
            }
        }
    });
}

fn measure<const D: usize>(cfg: &Config, warm: usize, example: &str, profile: &str) {
    let start = ALLOCATIONS.load(Ordering::Relaxed);
    let mut sim = Simulation::<D>::new(cfg).unwrap();
    assert!(
        sim.uses_engine(),
        "{example} {profile}: the fast engine steps it"
    );
    assert!(
        ALLOCATIONS.load(Ordering::Relaxed) > start,
        "the counter counts"
    );
    // Warm up: buffers grow to the largest pair count seen so far.
    for _ in 0..warm {
        sim.step().unwrap();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let n = ALLOCATIONS.load(Ordering::Relaxed) - before;
    assert_eq!(n, 0, "{example} {profile}: {n} allocations in 3 warm steps");
}

/// Each preset under the fast engine. (One test: the counter is global, and tests run
/// side by side.) The `sphm` cavity's adaptive step (~5.8e-4, ten times the fixed one)
/// moves its particles farther per step, so that its pair count keeps growing for a few
/// steps: 10 warm steps.
#[test]
fn warm_steps_allocate_nothing() {
    count_warm_steps(10);
}
