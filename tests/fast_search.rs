//! The fast path (`sph.NNPS = 2`): the cell linked list finds exactly the direct
//! search's pairs, the parallel sums agree with the originals' order to 1e-12 after 40
//! steps, and the result does not depend on the number of threads (bit for bit).

mod common;

use common::{field, rel_max_diff};
use sphm::config::Config;
use sphm::direct_find::{direct_find, Pairs};
use sphm::link_list::{link_list, CellList};
use sphm::particles::Particles;
use sphm::profiles::preset;
use sphm::shock_error::l1_density_error;
use sphm::single_step::Method;
use sphm::time_integration::Simulation;
use std::collections::BTreeMap;

/// Agreement of NNPS = 2 with NNPS = 1 after 40 steps (issue 5): only the order of the
/// additions in each sum differs.
const ORDER_TOL: f64 = 1e-12;

type PairMap = BTreeMap<(u32, u32), (u64, Vec<u64>)>;

/// The pairs as a set of (i, j) -> (W, dW/dx), bit patterns.
fn pair_map(p: &Pairs) -> PairMap {
    let d = p.dim;
    (0..p.niap())
        .map(|k| {
            let dw = p.dwdx[k * d..k * d + d]
                .iter()
                .map(|v| v.to_bits())
                .collect();
            ((p.i[k], p.j[k]), (p.w[k].to_bits(), dw))
        })
        .collect()
}

/// A rayon pool of `threads` threads.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// direct_find's pairs, and link_list's (the same on one thread, where each list is
/// built in one pass, as on two, where it is counted first).
fn both_searches<const D: usize>(cfg: &Config, parts: &Particles) -> (Pairs, Pairs) {
    let m = Method::new(cfg);
    let mut a = Pairs::default();
    direct_find::<D>(parts, &m.kernel, cfg.sph.max_nia, &mut a).unwrap();
    let cell_list = |threads: usize| {
        let pool = pool(threads);
        let mut b = Pairs::default();
        pool.install(|| {
            link_list::<D>(
                parts,
                &m.kernel,
                cfg.sph.max_nia,
                &mut CellList::default(),
                &mut b,
            )
        })
        .unwrap();
        b
    };
    let b = cell_list(1);
    assert!(b == cell_list(2), "link_list: 1 and 2 threads differ");
    // Three threads: three blocks of rows in the one-pass-per-thread search.
    assert!(b == cell_list(3), "link_list: 1 and 3 threads differ");
    (a, b)
}

/// Run `steps` steps of `cfg`, then compare both searches on that state.
fn assert_same_pairs(cfg: &Config, steps: usize) -> (usize, f64) {
    let mut sim = Simulation::new(cfg).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let (a, b) = match sim.parts.dim {
        1 => both_searches::<1>(cfg, &sim.parts),
        2 => both_searches::<2>(cfg, &sim.parts),
        _ => both_searches::<3>(cfg, &sim.parts),
    };
    assert!(a.niap() > 0);
    assert_eq!(
        a.niap(),
        b.niap(),
        "{} {}: pair count",
        cfg.example,
        cfg.profile
    );
    let (ma, mb) = (pair_map(&a), pair_map(&b));
    assert_eq!(ma.len(), a.niap(), "direct_find returned a pair twice");
    assert!(
        ma == mb,
        "{} {}: pair sets differ",
        cfg.example,
        cfg.profile
    );
    // Not only the set: the same list, in the same order, bit for bit.
    assert!(
        a == b,
        "{} {}: pair order differs",
        cfg.example,
        cfg.profile
    );
    let h = &sim.parts.hsml;
    let ratio =
        h.iter().cloned().fold(0.0, f64::max) / h.iter().cloned().fold(f64::INFINITY, f64::min);
    (a.niap(), ratio)
}

#[test]
fn cell_list_finds_the_direct_pairs_shock_tube_every_profile() {
    for profile in ["sphm", "liu", "corrected"] {
        let cfg = preset("shock-tube", profile).unwrap();
        assert_same_pairs(&cfg, 0);
        assert_same_pairs(&cfg, 20);
    }
    // 1600 particles: on two threads the lists are counted, then filled (the 1D sweep
    // in both passes).
    let refined = sphm::bench::shock_tube_refined("corrected", 1600).unwrap();
    assert_same_pairs(&refined, 5);
}

#[test]
fn cell_list_finds_the_direct_pairs_cavity_with_virtual_particles() {
    for profile in ["sphm", "liu", "corrected"] {
        let cfg = preset("shear-cavity", profile).unwrap();
        assert!(cfg.sph.virtual_part);
        let (n, _) = assert_same_pairs(&cfg, 5);
        assert!(n > 10_000);
    }
}

#[test]
fn cell_list_finds_the_direct_pairs_with_varying_h() {
    // sle = 2 on the shock tube: h evolves with div v; after 10 steps max h / min h ~ 7
    // (the run blows up at step 12, see the notes). Liu & Liu's hsml(1) cells would
    // miss pairs here.
    let cfg = preset("shock-tube", "corrected")
        .unwrap()
        .set("sph.sle=2")
        .unwrap();
    let (_, ratio) = assert_same_pairs(&cfg, 10);
    assert!(ratio > 5.0, "h should vary: max/min = {ratio}");
    let cfg = cfg.set("sph.sle=1").unwrap();
    let (_, ratio) = assert_same_pairs(&cfg, 3);
    assert!(ratio > 1.5, "h should vary: max/min = {ratio}");
    // In 2D and 3D (the cells' path, whose test takes h_ij pair by pair once the h differ):
    // the cavity's real particles' h evolve, the virtual ones' do not; the 3D box's with
    // its density.
    for (example, sle, steps) in [("shear-cavity", "sph.sle=2", 5), ("box-3d", "sph.sle=1", 5)] {
        let cfg = preset(example, "corrected").unwrap().set(sle).unwrap();
        let (_, ratio) = assert_same_pairs(&cfg, steps);
        assert!(ratio > 1.0, "{example}: h should vary: max/min = {ratio}");
    }
}

/// 20000 particles: above `link_list::BLOCKS_BELOW`, where several threads count the
/// pairs first, then write them (below, each thread finds its block's in one pass). A 2D
/// box with jittered positions, with h the same for all particles and then varying.
#[test]
fn cell_list_finds_the_direct_pairs_when_counted_first() {
    let n = 20_000;
    assert!(n > sphm::link_list::BLOCKS_BELOW);
    let (cfg, mut parts) = sphm::bench::resting_box(n).unwrap();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(11);
    let dx = parts.hsml[0];
    for k in 0..parts.nrp {
        for d in 0..2 {
            parts.x[[k, d]] += rand::Rng::random_range(&mut rng, -0.3..0.3) * dx;
        }
    }
    let pairs_equal = |parts: &Particles| {
        let (a, b) = both_searches::<2>(&cfg, parts);
        assert!(a.niap() > 4 * parts.nrp);
        assert!(a == b, "counted first: pair lists differ");
    };
    pairs_equal(&parts);
    for k in 0..parts.nrp {
        parts.hsml[k] = dx * rand::Rng::random_range(&mut rng, 0.8..1.2);
    }
    pairs_equal(&parts);
}

#[test]
fn cell_list_finds_the_direct_pairs_box_3d() {
    let cfg = preset("box-3d", "corrected").unwrap();
    assert_same_pairs(&cfg, 0);
    assert_same_pairs(&cfg, 5);
}

/// Every field of the real particles after `steps` steps of `cfg`.
fn fields(sim: &Simulation) -> Vec<(&'static str, Vec<f64>)> {
    let mut names = vec!["x", "v", "rho", "p", "e", "hsml"];
    if sim.parts.dim >= 2 {
        names.extend(["y", "vy"]);
    }
    if sim.parts.dim == 3 {
        names.extend(["z", "vz"]);
    }
    names
        .into_iter()
        .map(|n| (n, field(&sim.parts, n)))
        .collect()
}

fn run(cfg: &Config, steps: usize) -> Simulation {
    let mut sim = Simulation::new(cfg).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    sim
}

fn assert_nnps_agree(example: &str, profile: &str, extra: &[&str]) {
    assert_nnps_agree_after(example, profile, extra, 40)
}

fn assert_nnps_agree_after(example: &str, profile: &str, extra: &[&str], steps: usize) {
    let mut c1 = preset(example, profile).unwrap();
    for s in extra {
        c1 = c1.set(s).unwrap();
    }
    let c1 = c1.set("sph.NNPS=1").unwrap();
    let c2 = c1.set("sph.NNPS=2").unwrap();
    let (a, b) = (run(&c1, steps), run(&c2, steps));
    assert!(
        (a.time - b.time).abs() <= ORDER_TOL * a.time,
        "{} vs {}",
        a.time,
        b.time
    );
    let mut worst = 0.0f64;
    let mut differs = false;
    for ((name, fa), (_, fb)) in fields(&a).into_iter().zip(fields(&b)) {
        let d = rel_max_diff(&fb, &fa);
        differs |= fa != fb;
        assert!(
            d <= ORDER_TOL,
            "{example} {profile} {extra:?}: field {name} differs by {d:e} between NNPS 1 and 2"
        );
        worst = worst.max(d);
    }
    eprintln!("{example} {profile} {extra:?}: NNPS 1 vs 2 after {steps} steps: {worst:e} (bitwise equal: {})", !differs);
}

#[test]
fn nnps_2_agrees_with_nnps_1_after_40_steps_shock_tube() {
    for profile in ["sphm", "liu", "corrected"] {
        assert_nnps_agree("shock-tube", profile, &[]);
    }
    // The passes that the presets leave off: artificial heat, XSPH, continuity
    // density, and sle = 2 (for 10 steps: it blows up at step 12).
    assert_nnps_agree(
        "shock-tube",
        "corrected",
        &["sph.heat_artificial=true", "sph.avg_velocity=true"],
    );
    assert_nnps_agree_after("shock-tube", "corrected", &["sph.sle=2"], 10);
    assert_nnps_agree("shock-tube", "corrected", &["sph.sum_density=false"]);
}

#[test]
fn nnps_2_agrees_with_nnps_1_after_40_steps_cavity() {
    for profile in ["sphm", "liu", "corrected"] {
        assert_nnps_agree("shear-cavity", profile, &[]);
    }
}

fn run_with_threads(cfg: &Config, steps: usize, threads: usize) -> Simulation {
    let pool = pool(threads);
    pool.install(|| run(cfg, steps))
}

fn assert_thread_independent(cfg: &Config, steps: usize) {
    assert_eq!(cfg.sph.NNPS, 2);
    let a = run_with_threads(cfg, steps, 1);
    let b = run_with_threads(cfg, steps, 2);
    assert_same_runs(&a, &b, &format!("{} {}", cfg.example, cfg.profile));
}

/// Two runs agree bit for bit: every field, the pairs, the total rates.
fn assert_same_runs(a: &Simulation, b: &Simulation, what: &str) {
    for ((name, fa), (_, fb)) in fields(a).into_iter().zip(fields(b)) {
        let same = fa.iter().zip(&fb).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same, "{what}: field {name} differs between 1 and 2 threads");
    }
    let (ra, rb) = (&a.rates, &b.rates);
    assert_eq!(ra.pairs, rb.pairs);
    for (x, y) in [(&ra.dvdt, &rb.dvdt), (&ra.dedt, &rb.dedt)] {
        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
    }
}

#[test]
fn parallel_sums_are_bit_identical_for_1_and_2_threads() {
    let st = preset("shock-tube", "corrected").unwrap();
    assert_thread_independent(&st, 40);
    let st_all = st
        .set("sph.heat_artificial=true")
        .unwrap()
        .set("sph.avg_velocity=true")
        .unwrap()
        .set("geom.nrp=3200")
        .unwrap()
        .set("tip.dt=6.25e-4")
        .unwrap();
    assert_thread_independent(&st_all, 10);
    assert_thread_independent(&preset("shear-cavity", "corrected").unwrap(), 20);
    let cav_cont = preset("shear-cavity", "corrected")
        .unwrap()
        .set("sph.sum_density=false")
        .unwrap();
    assert_thread_independent(&cav_cont, 10);
    assert_thread_independent(&preset("box-3d", "corrected").unwrap(), 5);
}

/// Problems large enough for the per-particle loops to run in parallel blocks (the
/// time integration, the zeroing of the pair sums' outputs; above 4096 particles and
/// 65536 numbers): still bit for bit the same on one thread as on two. A 1D shock tube of
/// 12800 particles with the continuity equation and XSPH, and a 2D box of 40000 particles
/// with a random velocity field.
#[test]
fn large_problems_are_bit_identical_for_1_and_2_threads() {
    let st = sphm::bench::shock_tube_refined("corrected", 12800)
        .unwrap()
        .set("sph.sum_density=false")
        .unwrap()
        .set("sph.avg_velocity=true")
        .unwrap();
    assert_thread_independent(&st, 3);

    let (cfg, mut parts) = sphm::bench::resting_box(40_000).unwrap();
    // A smooth swirl plus a small random part, so that artificial viscosity acts.
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(7);
    for k in 0..parts.nrp {
        let (x, y) = (parts.x[[k, 0]], parts.x[[k, 1]]);
        let noise = |rng: &mut rand_chacha::ChaCha8Rng| rand::Rng::random_range(rng, -1e-4..1e-4);
        parts.v[[k, 0]] = 1e-3 * (y - 5e-4) + noise(&mut rng);
        parts.v[[k, 1]] = -1e-3 * (x - 5e-4) + noise(&mut rng);
    }
    let runs: Vec<Simulation> = [1, 2]
        .into_iter()
        .map(|threads| {
            pool(threads).install(|| {
                let mut sim = Simulation::from_particles(&cfg, parts.clone());
                for _ in 0..3 {
                    sim.step().unwrap();
                }
                sim
            })
        })
        .collect();
    assert!(runs[0].parts.v.iter().any(|&v| v != 0.0));
    assert_same_runs(
        &runs[0],
        &runs[1],
        "resting box with a swirl, 40000 particles",
    );
}

/// The candidate (Verlet) list: reused between steps, and the result does not depend on
/// when it is rebuilt (a run that rebuilds it at every step is the same bit for bit).
#[test]
fn candidate_list_is_reused_and_changes_nothing() {
    for (example, steps) in [("shear-cavity", 30), ("shock-tube", 40), ("box-3d", 10)] {
        let cfg = preset(example, "corrected").unwrap();
        let mut a = Simulation::new(&cfg).unwrap();
        let mut b = Simulation::new(&cfg).unwrap();
        for _ in 0..steps {
            a.step().unwrap();
            b.rates.forget_candidates();
            b.step().unwrap();
        }
        assert_eq!(b.rates.candidate_builds(), steps);
        eprintln!(
            "{example}: {} candidate-list builds in {steps} steps",
            a.rates.candidate_builds()
        );
        if example == "shear-cavity" {
            assert!(a.rates.candidate_builds() < steps / 5);
        }
        assert_eq!(a.rates.pairs, b.rates.pairs, "{example}: pairs");
        for ((name, fa), (_, fb)) in fields(&a).into_iter().zip(fields(&b)) {
            let same = fa.iter().zip(&fb).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same, "{example}: field {name} depends on the rebuilds");
        }
    }
}

#[test]
fn nnps_choices() {
    assert_eq!(preset("shock-tube", "corrected").unwrap().sph.NNPS, 2);
    assert_eq!(preset("shear-cavity", "liu").unwrap().sph.NNPS, 1);
    assert_eq!(preset("shear-cavity", "sphm").unwrap().sph.NNPS, 1);
    let err = preset("shock-tube", "corrected")
        .unwrap()
        .set("sph.NNPS=3")
        .and_then(|c| c.validate().map(|_| c))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("sph.NNPS = 3") && err.contains("tree"),
        "{err}"
    );
    let err = preset("shock-tube", "sphm")
        .unwrap()
        .set("sph.NNPS=4")
        .and_then(|c| c.validate().map(|_| c))
        .unwrap_err()
        .to_string();
    assert!(err.contains("sph.NNPS = 4"), "{err}");
}

/// The reference README: SPHM's 40-step shock tube has L1 = 0.0576, Liu & Liu's 0.0155.
#[test]
fn l1_density_error_reproduces_the_reference_values() {
    for (profile, expected) in [("sphm", 0.0576), ("liu", 0.0155)] {
        let sim = run(&preset("shock-tube", profile).unwrap(), 40);
        let l1 = l1_density_error(&sim.parts, sim.time);
        // Three significant digits: the reference rounds to them.
        let rounded = format!("{l1:.2e}");
        assert_eq!(rounded, format!("{expected:.2e}"), "{profile}: L1 = {l1}");
    }
}

/// One pair too many for `sph.max_nia`: the same error on one thread (one pass, which
/// gives up and counts) as on two (counted first), naming the limit and the particle.
#[test]
fn max_nia_overflow_is_the_same_error_on_one_and_two_threads() {
    let cfg = preset("shear-cavity", "corrected").unwrap();
    let sim = Simulation::new(&cfg).unwrap();
    let m = Method::new(&cfg);
    let niap = both_searches::<2>(&cfg, &sim.parts).0.niap();
    let error = |threads: usize, max_nia: usize| {
        let pool = pool(threads);
        let mut pairs = Pairs::default();
        pool.install(|| {
            link_list::<2>(
                &sim.parts,
                &m.kernel,
                max_nia,
                &mut CellList::default(),
                &mut pairs,
            )
        })
        .err()
        .map(|e| e.to_string())
    };
    assert_eq!(error(1, niap), None);
    let one = error(1, niap - 1).expect("one pair too many");
    assert_eq!(Some(one.clone()), error(2, niap - 1));
    assert!(
        one.contains(&format!(
            "{niap} pairs, more than sph.max_nia = {}",
            niap - 1
        )) && one.contains("particle"),
        "{one}"
    );
}

/// The shock tube's lists cannot outlive a step: after one list with a skin, the next
/// ones are found without one (in 1D, with the particles in x order, by a sweep along the
/// following particles; otherwise from the cells). Each step's pairs, with one cell list
/// kept from step to step as a run keeps it, equal direct_find's: with h fixed and
/// varying (`sle = 2`), and with the particles numbered backwards (not in x order: the
/// cells).
#[test]
fn cell_list_kept_across_steps_finds_the_direct_pairs_shock_tube() {
    let fixed = preset("shock-tube", "corrected").unwrap();
    let varying = fixed.set("sph.sle=2").unwrap();
    for (cfg, what) in [(&fixed, "h fixed"), (&varying, "sle = 2")] {
        let m = Method::new(cfg);
        let mut sim = Simulation::new(cfg).unwrap();
        let mut states = vec![sim.parts.clone()];
        for _ in 0..8 {
            sim.step().unwrap();
            states.push(sim.parts.clone());
        }
        let backwards: Vec<Particles> = states.iter().map(numbered_backwards).collect();
        for (states, order) in [(&states, "x order"), (&backwards, "backwards")] {
            for threads in [1, 2] {
                let pool = pool(threads);
                let mut grid = CellList::default();
                for (step, parts) in states.iter().enumerate() {
                    let (mut a, mut b) = (Pairs::default(), Pairs::default());
                    direct_find::<1>(parts, &m.kernel, cfg.sph.max_nia, &mut a).unwrap();
                    pool.install(|| {
                        link_list::<1>(parts, &m.kernel, cfg.sph.max_nia, &mut grid, &mut b)
                    })
                    .unwrap();
                    assert!(
                        a == b,
                        "{what}, {order}, step {step}, {threads} threads: pair lists differ"
                    );
                }
                assert_eq!(grid.builds, states.len(), "a list per step");
            }
        }
    }
}

/// The 1D sweep's rows whose r^2 are not all normal numbers (coincident particles, and two
/// 1e-160 apart, whose r^2 is subnormal) test each pair as `direct_find` does: the same
/// pairs, bit for bit, on one thread and on two, also for the 1600-particle tube, whose
/// two-thread search counts then fills.
#[test]
fn sweep_rows_with_coincident_and_subnormal_distances_find_the_direct_pairs() {
    for n in [400, 1600] {
        let cfg = sphm::bench::shock_tube_refined("corrected", n).unwrap();
        let mut parts = Simulation::new(&cfg).unwrap().parts;
        let x = parts.x.as_slice_mut().unwrap();
        // Particle 10 on 11, and the pair astride x = 0 moved to 0 and 1e-160 (x stays
        // in order, so the sweep serves).
        x[10] = x[11];
        let k = x.iter().position(|&v| v >= 0.0).unwrap() - 1;
        x[k] = 0.0;
        x[k + 1] = 1e-160;
        assert!(x.windows(2).all(|w| w[0] <= w[1]));
        let rr = (x[k] - x[k + 1]) * (x[k] - x[k + 1]);
        assert!(
            rr > 0.0 && rr < f64::MIN_POSITIVE,
            "r^2 = {rr:e} is not subnormal"
        );
        let m = Method::new(&cfg);
        let mut direct = Pairs::default();
        direct_find::<1>(&parts, &m.kernel, cfg.sph.max_nia, &mut direct).unwrap();
        let a = pair_map(&direct);
        assert!(a.contains_key(&(10, 11)) && a.contains_key(&(k as u32, k as u32 + 1)));
        // The sweep serves lists without a skin: a first list (with one) on the particles
        // moved far away, so that the list of the state itself is built without.
        let mut moved = parts.clone();
        moved.x += 1.0;
        for threads in [1, 2] {
            let mut grid = CellList::default();
            let mut cells = Pairs::default();
            pool(threads).install(|| {
                for state in [&moved, &parts] {
                    link_list::<1>(state, &m.kernel, cfg.sph.max_nia, &mut grid, &mut cells)
                        .unwrap();
                }
            });
            assert_eq!(grid.builds, 2);
            assert!(
                direct == cells,
                "{n} particles, {threads} threads: pair lists differ"
            );
        }
    }
}

/// The same particles, numbered from the last to the first.
fn numbered_backwards(p: &Particles) -> Particles {
    use ndarray::s;
    let mut q = p.clone();
    q.x = p.x.slice(s![..;-1, ..]).as_standard_layout().into_owned();
    q.v = p.v.slice(s![..;-1, ..]).as_standard_layout().into_owned();
    for (to, from) in [
        (&mut q.mass, &p.mass),
        (&mut q.rho, &p.rho),
        (&mut q.p, &p.p),
        (&mut q.c, &p.c),
        (&mut q.e, &p.e),
        (&mut q.hsml, &p.hsml),
    ] {
        *to = from.slice(s![..;-1]).as_standard_layout().into_owned();
    }
    q.part_type = p
        .part_type
        .slice(s![..;-1])
        .as_standard_layout()
        .into_owned();
    q
}

/// The boundary force gathered row by row (NNPS = 2, fluid particles first) is the pair
/// loop's, bit for bit: each boundary option, with and without gravity, on the cavity
/// after 300 steps (its particles near the walls), and the pair loop is used where the
/// rows cannot serve (a boundary particle numbered among the fluid ones).
#[test]
fn boundary_force_by_rows_equals_the_pair_loop() {
    use sphm::external_force::{external_force, ExternalForce};
    use sphm::pair_loop::{PairLoop, Partition};
    let cfg = preset("shear-cavity", "corrected").unwrap();
    let mut sim = Simulation::new(&cfg).unwrap();
    for _ in 0..300 {
        sim.step().unwrap();
    }
    let m = Method::new(&cfg);
    let (mut grid, mut pairs) = (CellList::default(), Pairs::default());
    link_list::<2>(
        &sim.parts,
        &m.kernel,
        cfg.sph.max_nia,
        &mut grid,
        &mut pairs,
    )
    .unwrap();
    let mut cut = Partition::default();
    cut.build(&pairs, sim.parts.tnp());
    let bits = |e: &ExternalForce| {
        let b = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (b(&e.dvdt), b(&e.magnitude))
    };
    let mut swapped = sim.parts.clone();
    swapped.part_type[0] = swapped.part_type[swapped.tnp() - 1];
    for approach in 1..=3u8 {
        for gravity in [None, Some(-9.8)] {
            let mut bf = m.boundary;
            bf.approach = approach;
            // (The cavity's particles keep farther from the wall than rr0 = dx / 2: a
            // reach of 2 dx makes the Lennard-Jones force act.)
            bf.rr0 *= 4.0;
            let force = |parts: &Particles, pl: PairLoop, rows: Option<&[usize]>| {
                let mut out = ExternalForce::default();
                external_force::<2>(parts, &pairs, pl, rows, gravity, &bf, &mut out);
                out
            };
            let by_rows = force(&sim.parts, PairLoop::Parallel(&cut), Some(&grid.row));
            let ctx = format!("approach {approach}, gravity {gravity:?}");
            assert!(
                by_rows.magnitude[..sim.parts.nrp]
                    .iter()
                    .any(|&a| a > 0.0 && a.is_finite()),
                "{ctx}: no boundary force at all"
            );
            for pl in [PairLoop::Parallel(&cut), PairLoop::Sequential] {
                let pair_loop = force(&sim.parts, pl, None);
                assert!(bits(&by_rows) == bits(&pair_loop), "{ctx}: {pl:?} differs");
            }
            if approach == 1 {
                // (Options 2 and 3 take the wall normal of a boundary particle by its
                // index among the virtual ones.)
                let (a, b) = (
                    force(&swapped, PairLoop::Sequential, Some(&grid.row)),
                    force(&swapped, PairLoop::Sequential, None),
                );
                assert!(bits(&a) == bits(&b), "{ctx}: a boundary particle first");
            }
        }
    }
}
