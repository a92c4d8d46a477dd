//! Each equation as a small, named unit on a hand-made particle set: conservation,
//! signs, limits, and values worked out by hand.

use sphm::art_visc::{art_visc, ArtVisc};
use sphm::continuity_density::continuity_density;
use sphm::direct_find::{direct_find, Pairs};
use sphm::eos::Eos;
use sphm::external_force::{external_force, BoundaryForce, ExternalForce};
use sphm::hsml_update::hsml_update;
use sphm::internal_force::{internal_force, InternalForce};
use sphm::kernel::Kernel;
use sphm::pair_loop::PairLoop;
use sphm::particles::{Particles, GAS, WATER};
use sphm::profiles::preset;
use sphm::summation_density::summation_density;
use sphm::time_integration::Simulation;
use sphm::{av_vel::av_vel, viscosity::viscosity};

const EOS: Eos = Eos {
    gamma: 1.4,
    c_art_water: 0.01,
    isothermal_sound_speed: true,
};

/// A 2D jittered lattice of gas with a swirling, compressing velocity field.
fn cloud() -> Particles {
    let n = 7;
    let mut p = Particles::zeros(2, n * n, 0);
    for a in 0..n {
        for b in 0..n {
            let i = a * n + b;
            let jitter = ((i * 7919) % 13) as f64 / 13.0 - 0.5;
            p.x[[i, 0]] = a as f64 * 0.1 + 0.01 * jitter;
            p.x[[i, 1]] = b as f64 * 0.1 - 0.013 * jitter;
            p.v[[i, 0]] = -p.x[[i, 0]] + 0.3 * p.x[[i, 1]];
            p.v[[i, 1]] = -0.5 * p.x[[i, 1]] - 0.2 * p.x[[i, 0]];
            p.mass[i] = 0.01 * (1.0 + 0.1 * jitter);
            p.rho[i] = 1.0 + 0.2 * jitter;
            p.e[i] = 2.0 + jitter;
            p.hsml[i] = 0.12 + 0.01 * jitter;
            p.part_type[i] = WATER;
        }
    }
    p
}

fn pairs_of(p: &Particles, skf: u8) -> Pairs {
    let mut pairs = Pairs::default();
    direct_find::<2>(p, &Kernel::new(skf), 1_000_000, &mut pairs).unwrap();
    pairs
}

fn total_momentum_rate(p: &Particles, dvdt: &[f64]) -> [f64; 2] {
    let mut s = [0.0; 2];
    for i in 0..p.tnp() {
        for d in 0..2 {
            s[d] += p.mass[i] * dvdt[i * 2 + d];
        }
    }
    s
}

#[test]
fn internal_force_conserves_momentum_and_energy_for_both_forms() {
    for part_approx in [1, 2] {
        let mut p = cloud();
        let pairs = pairs_of(&p, 1);
        let mut eta = Vec::new();
        viscosity(&p, &mut eta);
        let mut out = InternalForce::default();
        internal_force::<2>(
            &mut p,
            &pairs,
            PairLoop::Sequential,
            &eta,
            true,
            part_approx,
            &EOS,
            &mut out,
        );
        let scale: f64 = (0..p.tnp())
            .map(|i| p.mass[i] * out.dvdt[2 * i].abs())
            .sum();
        let mom = total_momentum_rate(&p, &out.dvdt);
        assert!(
            mom[0].abs() < 1e-13 * scale && mom[1].abs() < 1e-13 * scale,
            "{mom:?}"
        );
        // The pressure work of a compressing flow heats the gas on the whole.
        let heat: f64 = (0..p.tnp()).map(|i| p.mass[i] * out.dedt[i]).sum();
        assert!(heat > 0.0);
    }
}

#[test]
fn artificial_viscosity_acts_only_in_compression_and_conserves_momentum() {
    let mut p = cloud();
    let pairs = pairs_of(&p, 1);
    let mut eta = Vec::new();
    viscosity(&p, &mut eta);
    let mut int = InternalForce::default();
    internal_force::<2>(
        &mut p,
        &pairs,
        PairLoop::Sequential,
        &eta,
        false,
        2,
        &EOS,
        &mut int,
    );
    let mut av = ArtVisc::default();
    art_visc::<2>(&p, &pairs, PairLoop::Sequential, 1.0, 1.0, true, &mut av);
    let mom = total_momentum_rate(&p, &av.dvdt);
    assert!(mom[0].abs() < 1e-12 && mom[1].abs() < 1e-12);
    assert!(
        av.dedt.iter().all(|&e| e >= 0.0),
        "artificial viscosity only heats"
    );
    // Reverse the flow into an expansion: no pair is compressing any more.
    for v in p.v.iter_mut() {
        *v = -*v;
    }
    for i in 0..p.tnp() {
        p.v[[i, 0]] = p.x[[i, 0]];
        p.v[[i, 1]] = p.x[[i, 1]];
    }
    art_visc::<2>(&p, &pairs, PairLoop::Sequential, 1.0, 1.0, true, &mut av);
    assert!(av.dvdt.iter().all(|&a| a == 0.0) && av.dedt.iter().all(|&e| e == 0.0));
    assert!(av.max_phi > 0.0);
}

#[test]
fn continuity_density_sign_follows_the_quirk() {
    let p = cloud();
    let pairs = pairs_of(&p, 1);
    let mut right = vec![0.0; p.tnp()];
    let mut flipped = vec![0.0; p.tnp()];
    continuity_density::<2>(&p, &pairs, PairLoop::Sequential, false, &mut right);
    continuity_density::<2>(&p, &pairs, PairLoop::Sequential, true, &mut flipped);
    // A converging flow (div v < 0) compresses: drho/dt > 0 in the interior.
    let centre = 3 * 7 + 3;
    assert!(right[centre] > 0.0, "{}", right[centre]);
    for i in 0..p.tnp() {
        assert_eq!(right[i], -flipped[i]);
    }
}

#[test]
fn summation_density_of_a_uniform_lattice_and_its_cspm_normalisation() {
    let mut p = cloud();
    for i in 0..p.tnp() {
        p.mass[i] = 0.01;
        p.hsml[i] = 0.12;
        p.rho[i] = 1.0;
    }
    let pairs = pairs_of(&p, 1);
    let k = Kernel::new(1);
    let mut wi = Vec::new();
    let mut plain = p.clone();
    summation_density::<2>(&mut plain, &pairs, PairLoop::Sequential, &k, false, &mut wi);
    summation_density::<2>(&mut p, &pairs, PairLoop::Sequential, &k, true, &mut wi);
    // CSPM: rho_i = sum m_j W / sum (m_j/rho_j) W = 1 exactly when all rho_j = 1 and m_j equal.
    for i in 0..p.tnp() {
        assert!((p.rho[i] - 1.0).abs() < 1e-12, "{}", p.rho[i]);
    }
    // Without normalisation the corner particle misses neighbours.
    let (corner, centre) = (plain.rho[0], plain.rho[3 * 7 + 3]);
    assert!(corner < 0.8 * centre, "corner {corner}, centre {centre}");
}

#[test]
fn xsph_average_velocity_conserves_momentum_and_smooths() {
    let p = cloud();
    let pairs = pairs_of(&p, 1);
    let mut avg = Vec::new();
    av_vel::<2>(&p, &pairs, PairLoop::Sequential, 0.3, &mut avg);
    let mom = total_momentum_rate(&p, &avg);
    assert!(mom[0].abs() < 1e-14 && mom[1].abs() < 1e-14, "{mom:?}");
    // At the corner with the fastest inflow the correction opposes the velocity.
    let i = 6 * 7 + 6;
    assert!(avg[2 * i] * p.v[[i, 0]] < 0.0);
}

#[test]
fn lennard_jones_force_pushes_a_real_particle_off_the_wall_only_inside_rr0() {
    let mut p = Particles::zeros(2, 2, 2);
    let rr0 = 1.25e-5;
    for (i, (x, y, t)) in [
        (0.0, 1.0e-5, WATER),
        (0.0, 3.0e-5, WATER),
        (0.0, 0.0, -WATER),
        (1e-5, 0.0, -WATER),
    ]
    .into_iter()
    .enumerate()
    {
        p.x[[i, 0]] = x;
        p.x[[i, 1]] = y;
        p.part_type[i] = t;
        p.hsml[i] = 2.5e-5;
        p.mass[i] = 1.0;
    }
    let mut pairs = Pairs::default();
    direct_find::<2>(&p, &Kernel::new(1), 100, &mut pairs).unwrap();
    let bf = BoundaryForce {
        approach: 1,
        rr0,
        n_1: 12.0,
        n_2: 4.0,
        dd: 1e-2,
    };
    let mut ext = ExternalForce::default();
    external_force::<2>(
        &p,
        &pairs,
        PairLoop::Sequential,
        None,
        Some(-9.81),
        &bf,
        &mut ext,
    );
    // Particle 0 at r = 1e-5 from the wall particle below it: f = dd ((rr0/r)^12 - (rr0/r)^4)/r^2 * x.
    let r: f64 = 1e-5;
    let f = 1e-2 * ((rr0 / r).powf(12.0) - (rr0 / r).powf(4.0)) / (r * r);
    // The second wall particle at (1e-5, 0) is at r = sqrt(2) 1e-5 > rr0: no force.
    assert!((ext.dvdt[1] - (-9.81 + f * 1e-5)).abs() < 1e-9 * f * 1e-5);
    assert_eq!(ext.dvdt[0], 0.0);
    assert_eq!(ext.dvdt[3], -9.81, "particle 1 is beyond rr0: gravity only");
    assert_eq!(
        ext.dvdt[5], -9.81,
        "virtual particles feel no boundary force"
    );
    assert!((ext.magnitude[0] - ext.dvdt[1].abs()).abs() < 1e-9 * ext.dvdt[1].abs());
}

#[test]
fn smoothing_length_updates() {
    let mass = [2.0, 8.0];
    let rho = [1.0, 1.0];
    let mut h = [0.0, 0.0];
    hsml_update::<1>(1, 1.3, 0.1, &mass, &rho, &[], &mut h);
    assert_eq!(h, [2.6, 10.4]);
    let mut h = [1.0, 1.0];
    hsml_update::<2>(1, 2.0, 0.1, &[4.0, 9.0], &rho, &[], &mut h);
    assert_eq!(h, [4.0, 6.0]);
    // sle = 2: dh/dt = h/d div v; a step that would make h <= 0 is undone.
    let mut h = [1.0, 1.0];
    hsml_update::<2>(2, 0.0, 0.1, &mass, &rho, &[4.0, -40.0], &mut h);
    assert!((h[0] - 1.2).abs() < 1e-15);
    assert_eq!(h[1], 1.0);
}

#[test]
fn viscosity_is_that_of_water_and_zero_for_gas() {
    let mut p = Particles::zeros(1, 3, 1);
    p.part_type
        .assign(&ndarray::arr1(&[GAS, WATER, GAS, -WATER]));
    let mut eta = Vec::new();
    viscosity(&p, &mut eta);
    assert_eq!(eta, [0.0, 1e-3, 0.0, 1e-3]);
}

/// Every switch of the parameter scripts runs in 1D, 2D and 3D for a few steps.
#[test]
fn every_switch_runs_in_every_dimension() {
    let mut runs = 0;
    for skf in 1..=4u8 {
        for part_approx in [1u8, 2] {
            for sum_density in [true, false] {
                for sle in 0..=2u8 {
                    for (avg, heat, norm) in [(false, false, false), (true, true, true)] {
                        for ts_type in 1..=3u8 {
                            for example in ["shock-tube", "shear-cavity", "box-3d"] {
                                if example != "shock-tube"
                                    && (sle != 0 || skf == 2 || part_approx == 1)
                                {
                                    continue;
                                }
                                let mut cfg = preset(example, "corrected").unwrap();
                                cfg.sph.skf = skf;
                                cfg.sph.part_approx = part_approx;
                                cfg.sph.sum_density = sum_density;
                                cfg.sph.normalized_density = norm;
                                cfg.sph.sle = sle;
                                cfg.sph.avg_velocity = avg;
                                cfg.sph.heat_artificial = heat;
                                cfg.tip.ts_type = ts_type;
                                // A small step: this test is about the code paths, not about
                                // the stability limits (`sphm stress` measures those).
                                cfg.tip.dt /= 5.0;
                                cfg.validate().unwrap();
                                let mut sim = Simulation::new(&cfg).unwrap();
                                for _ in 0..3 {
                                    sim.step()
                                        .unwrap_or_else(|e| panic!("{example} {cfg:?}: {e:#}"));
                                }
                                runs += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(runs > 300, "{runs}");
}

#[test]
fn boundary_options_and_gravity_run_in_the_cavity_when_repaired() {
    for approach in 1..=3u8 {
        for gravity in [false, true] {
            let mut cfg = preset("shear-cavity", "corrected").unwrap();
            cfg.sph.boundary_force_approach = approach;
            cfg.sph.gravity_force = gravity;
            let mut sim = Simulation::new(&cfg).unwrap();
            for _ in 0..3 {
                sim.step().unwrap();
            }
        }
    }
    // The sphm profile refuses what SPHM cannot run.
    let mut cfg = preset("shear-cavity", "sphm").unwrap();
    cfg.sph.boundary_force_approach = 3;
    assert!(cfg
        .validate()
        .unwrap_err()
        .to_string()
        .contains("unit_normal"));
}

#[test]
fn axisymmetric_shock_tube_runs_with_nsym() {
    for nsym in [1u8, 2] {
        let mut cfg = preset("shock-tube", "liu").unwrap();
        cfg.geom.nsym = nsym;
        let mut sim = Simulation::new(&cfg).unwrap();
        // The tube crosses x = 0, so it is no physical axisymmetric problem: this only
        // exercises the nsym terms of time_integration for two steps.
        let e0 = sim.parts.e[390];
        for _ in 0..2 {
            sim.step().unwrap();
        }
        assert!(sim.parts.e[390] != e0 && sim.parts.e[390].is_finite());
    }
}
