//! Each equation as a small, named unit on a hand-made particle set: conservation,
//! signs, limits, and values worked out by hand.
//!
//! The units hold for the literal port's routines (`sphm::<routine>`, the reference);
//! the whole-run units run under the literal port and the fast engine alike.

mod common;

use common::preset;
use sphm::app::config::{Config, EngineChoice};
use sphm::app::simulation::Simulation;
use sphm::app::stability::Unstable;
use sphm::direct_find::{direct_find, Pairs};
use sphm::kernel::SmoothingKernel;
use sphm::parameters::{
    BoundaryForceApproach, BoundaryForceForm, Flp, FluidType, Nsym, PartApprox, Skf, Sle, Sph,
    TsType,
};
use sphm::particles::{Particles, GAS, WATER};

/// The ratio of specific heats and the water's sound speed of these units.
const GAMMA: f64 = 1.4;
const C_ART_WATER: f64 = 0.01;

/// The fluid properties of these units, as the literal routines take them.
fn flp() -> Flp {
    Flp {
        fluid_type: FluidType::Water,
        gamma: GAMMA,
        c_art_water: C_ART_WATER,
    }
}

/// A complete `sph` (the corrected cavity's) for the literal routines that read theirs.
fn sph() -> Sph {
    preset("shear-cavity", "corrected").unwrap().sph
}

/// The jitter in [-1/2, 1/2) of particle i of the hand-made lattices.
fn jitter(i: usize) -> f64 {
    ((i * 7919) % 13) as f64 / 13.0 - 0.5
}

/// An n x n lattice of spacing 0.1 with its positions jittered: mass 0.01, density 1,
/// h = 0.12, water; nothing else set.
fn jittered_lattice(n: usize) -> Particles<2> {
    let mut p = Particles::<2>::zeros(n * n, 0);
    for a in 0..n {
        for b in 0..n {
            let i = a * n + b;
            p.x[i] = [
                a as f64 * 0.1 + 0.01 * jitter(i),
                b as f64 * 0.1 - 0.013 * jitter(i),
            ];
            p.mass[i] = 0.01;
            p.rho[i] = 1.0;
            p.hsml[i] = 0.12;
            p.part_type[i] = WATER;
        }
    }
    p
}

/// A 2D jittered lattice of gas with a swirling, compressing velocity field.
fn cloud() -> Particles<2> {
    let n = 7;
    let mut p = jittered_lattice(n);
    for a in 0..n {
        for b in 0..n {
            let i = a * n + b;
            let jitter = jitter(i);
            p.v[i][0] = -p.x[i][0] + 0.3 * p.x[i][1];
            p.v[i][1] = -0.5 * p.x[i][1] - 0.2 * p.x[i][0];
            p.mass[i] = 0.01 * (1.0 + 0.1 * jitter);
            p.rho[i] = 1.0 + 0.2 * jitter;
            p.e[i] = 2.0 + jitter;
            p.hsml[i] = 0.12 + 0.01 * jitter;
        }
    }
    p
}

/// The literal search's pairs.
fn pairs_of(p: &Particles<2>, skf: Skf) -> Pairs<2> {
    direct_find(p, &SmoothingKernel::new(skf), 1_000_000).unwrap()
}

fn total_momentum_rate(p: &Particles<2>, dvdt: &[f64]) -> [f64; 2] {
    let mut s = [0.0; 2];
    for i in 0..p.tnp() {
        for d in 0..2 {
            s[d] += p.mass[i] * dvdt[i * 2 + d];
        }
    }
    s
}

/// The internal force's momentum balance and heating, on its flat outputs.
fn check_internal_force(what: &str, p: &Particles<2>, dvdt: &[f64], dedt: &[f64]) {
    let scale: f64 = (0..p.tnp()).map(|i| p.mass[i] * dvdt[2 * i].abs()).sum();
    let mom = total_momentum_rate(p, dvdt);
    assert!(
        mom[0].abs() < 1e-13 * scale && mom[1].abs() < 1e-13 * scale,
        "{what}: {mom:?}"
    );
    // The pressure work of a compressing flow heats the gas on the whole.
    let heat: f64 = (0..p.tnp()).map(|i| p.mass[i] * dedt[i]).sum();
    assert!(heat > 0.0, "{what}: {heat}");
}

#[test]
fn internal_force_conserves_momentum_and_energy_for_both_forms() {
    for part_approx in [PartApprox::SumOverProduct, PartApprox::SumOfRatios] {
        let what = format!("part_approx = {part_approx}");
        // The literal port.
        let mut p = cloud();
        let ia = pairs_of(&p, Skf::CubicSpline);
        let eta = sphm::viscosity::viscosity(&p);
        let sph = Sph {
            visc: true,
            part_approx,
            ..sph()
        };
        let out = sphm::internal_force::internal_force(&mut p, &eta, &ia, &sph, &flp(), true);
        check_internal_force(
            &format!("literal, {what}"),
            &p,
            out.dvdt.as_flattened(),
            &out.dedt,
        );
    }
}

/// The compressing cloud for the artificial viscosity, p and c set by the internal force.
fn compressed_cloud() -> Particles<2> {
    let mut p = cloud();
    let ia = pairs_of(&p, Skf::CubicSpline);
    let eta = sphm::viscosity::viscosity(&p);
    let sph = Sph {
        visc: false,
        part_approx: PartApprox::SumOfRatios,
        ..sph()
    };
    sphm::internal_force::internal_force(&mut p, &eta, &ia, &sph, &flp(), true);
    p
}

/// The same cloud moving apart: no pair is compressing any more.
fn expanding(mut p: Particles<2>) -> Particles<2> {
    for i in 0..p.tnp() {
        p.v[i] = p.x[i];
    }
    p
}

#[test]
fn artificial_viscosity_acts_only_in_compression_and_conserves_momentum() {
    // The literal port.
    let p = compressed_cloud();
    let ia = pairs_of(&p, Skf::CubicSpline);
    let av = sphm::art_visc::art_visc(&p, &ia, 1.0, 1.0);
    let mom = total_momentum_rate(&p, av.dvdt.as_flattened());
    assert!(mom[0].abs() < 1e-12 && mom[1].abs() < 1e-12, "{mom:?}");
    assert!(
        av.dedt.iter().all(|&e| e >= 0.0),
        "artificial viscosity only heats"
    );
    let q = expanding(p.clone());
    let av = sphm::art_visc::art_visc(&q, &ia, 1.0, 1.0);
    assert!(av.dvdt.as_flattened().iter().all(|&a| a == 0.0) && av.dedt.iter().all(|&e| e == 0.0));
    assert!(av.max_phi > 0.0);
}

fn check_continuity(what: &str, right: &[f64], flipped: &[f64]) {
    // A converging flow (div v < 0) compresses: drho/dt > 0 in the interior.
    let centre = 3 * 7 + 3;
    assert!(right[centre] > 0.0, "{what}: {}", right[centre]);
    assert_eq!(right.len(), flipped.len());
    for i in 0..right.len() {
        assert_eq!(right[i], -flipped[i], "{what}: particle {i}");
    }
}

#[test]
fn continuity_density_sign_follows_the_quirk() {
    let p = cloud();
    let ia = pairs_of(&p, Skf::CubicSpline);
    let right = sphm::continuity_density::continuity_density(&p, &ia, false);
    let flipped = sphm::continuity_density::continuity_density(&p, &ia, true);
    check_continuity("literal", &right, &flipped);
}

fn check_summation_density(what: &str, plain: &Particles<2>, normalised: &Particles<2>) {
    // CSPM: rho_i = sum m_j W / sum (m_j/rho_j) W = 1 exactly when all rho_j = 1 and m_j equal.
    for i in 0..normalised.tnp() {
        assert!(
            (normalised.rho[i] - 1.0).abs() < 1e-12,
            "{what}: {}",
            normalised.rho[i]
        );
    }
    // Without normalisation the corner particle misses neighbours.
    let (corner, centre) = (plain.rho[0], plain.rho[3 * 7 + 3]);
    assert!(
        corner < 0.8 * centre,
        "{what}: corner {corner}, centre {centre}"
    );
}

#[test]
fn summation_density_of_a_uniform_lattice_and_its_cspm_normalisation() {
    let mut p = cloud();
    for i in 0..p.tnp() {
        p.mass[i] = 0.01;
        p.hsml[i] = 0.12;
        p.rho[i] = 1.0;
    }
    let ia = pairs_of(&p, Skf::CubicSpline);
    let k = SmoothingKernel::new(Skf::CubicSpline);
    let (mut plain, mut normalised) = (p.clone(), p.clone());
    sphm::summation_density::summation_density(&mut plain, &ia, &k, false);
    sphm::summation_density::summation_density(&mut normalised, &ia, &k, true);
    check_summation_density("literal", &plain, &normalised);
}

fn check_xsph(what: &str, p: &Particles<2>, avg: &[f64]) {
    let mom = total_momentum_rate(p, avg);
    assert!(
        mom[0].abs() < 1e-14 && mom[1].abs() < 1e-14,
        "{what}: {mom:?}"
    );
    // At the corner with the fastest inflow the correction opposes the velocity.
    let i = 6 * 7 + 6;
    assert!(avg[2 * i] * p.v[i][0] < 0.0, "{what}");
}

#[test]
fn xsph_average_velocity_conserves_momentum_and_smooths() {
    let p = cloud();
    let ia = pairs_of(&p, Skf::CubicSpline);
    let avg = sphm::av_vel::av_vel(&p, &ia, 0.3);
    check_xsph("literal", &p, avg.as_flattened());
}

/// The Lennard-Jones force on two real particles above two wall particles, with gravity.
fn check_lennard_jones(what: &str, rr0: f64, dvdt: &[f64], magnitude: &[f64]) {
    // Particle 0 at r = 1e-5 from the wall particle below it: f = dd ((rr0/r)^12 - (rr0/r)^4)/r^2 * x.
    let r: f64 = 1e-5;
    let f = 1e-2 * ((rr0 / r).powf(12.0) - (rr0 / r).powf(4.0)) / (r * r);
    // The second wall particle at (1e-5, 0) is at r = sqrt(2) 1e-5 > rr0: no force.
    assert!(
        (dvdt[1] - (-9.81 + f * 1e-5)).abs() < 1e-9 * f * 1e-5,
        "{what}: {}",
        dvdt[1]
    );
    assert_eq!(dvdt[0], 0.0, "{what}");
    assert_eq!(
        dvdt[3], -9.81,
        "{what}: particle 1 is beyond rr0: gravity only"
    );
    assert_eq!(
        dvdt[5], -9.81,
        "{what}: virtual particles feel no boundary force"
    );
    assert!(
        (magnitude[0] - dvdt[1].abs()).abs() < 1e-9 * dvdt[1].abs(),
        "{what}"
    );
}

#[test]
fn lennard_jones_force_pushes_a_real_particle_off_the_wall_only_inside_rr0() {
    let mut p = Particles::<2>::zeros(2, 2);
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
        p.x[i] = [x, y];
        p.part_type[i] = t;
        p.hsml[i] = 2.5e-5;
        p.mass[i] = 1.0;
    }
    // The literal port.
    let ia = direct_find(&p, &SmoothingKernel::new(Skf::CubicSpline), 100).unwrap();
    let sph = Sph {
        boundary_force_approach: BoundaryForceApproach::LennardJones,
        rr0,
        n_1: 12.0,
        n_2: 4.0,
        dd: 1e-2,
        gravity_force: true,
        g: -9.81,
        ..sph()
    };
    let ext = sphm::external_force::external_force(&p, &ia, &sph);
    check_lennard_jones("literal", rr0, ext.dvdt.as_flattened(), &ext.magnitude);
}

#[test]
fn smoothing_length_updates() {
    use sphm::hsml_update::hsml_update;
    // The literal port: sle = 1, h = sigma (m/rho)^(1/d).
    let mut p = Particles::<1>::zeros(2, 0);
    p.mass = vec![2.0, 8.0];
    p.rho = vec![1.0, 1.0];
    hsml_update(&mut p, &Pairs::default(), Sle::FromDensity, 1.3, 0.1);
    assert_eq!(p.hsml, [2.6, 10.4]);
    let mut p = Particles::<2>::zeros(2, 0);
    p.mass = vec![4.0, 9.0];
    p.rho = vec![1.0, 1.0];
    p.hsml = vec![1.0, 1.0];
    hsml_update(&mut p, &Pairs::default(), Sle::FromDensity, 2.0, 0.1);
    assert_eq!(p.hsml, [4.0, 6.0]);
    // sle = 2: dh/dt = h/d div v; a step that would make h <= 0 is undone. Two pairs
    // made by hand with a virtual particle at rest-mass 1 give div v = 4 and -40 (the
    // virtual particle's own h is not updated).
    let mut p = Particles::<2>::zeros(2, 1);
    p.mass = vec![2.0, 8.0, 1.0];
    p.rho = vec![1.0, 1.0, 1.0];
    p.hsml = vec![1.0, 1.0, 1.0];
    p.v[2] = [1.0, 0.0];
    let mut ia = Pairs::<2>::default();
    ia.push(0, 2, 0.0, [4.0, 0.0]);
    ia.push(1, 2, 0.0, [-40.0, 0.0]);
    assert_eq!(
        sphm::velocity_divergence::velocity_divergence(&p, &ia)[..2],
        [4.0, -40.0]
    );
    hsml_update(&mut p, &ia, Sle::Evolved, 0.0, 0.1);
    assert!((p.hsml[0] - 1.2).abs() < 1e-15, "{}", p.hsml[0]);
    assert_eq!(p.hsml[1..], [1.0, 1.0]);
}

#[test]
fn viscosity_is_that_of_water_and_zero_for_gas() {
    let mut p = Particles::<1>::zeros(3, 1);
    p.part_type = vec![GAS, WATER, GAS, -WATER];
    assert_eq!(sphm::viscosity::viscosity(&p), [0.0, 1e-3, 0.0, 1e-3]);
}

/// `cfg` under each engine: the literal port and the fast engine.
fn both_layers(cfg: &Config) -> [Config; 2] {
    ["engine=\"literal\"", "engine=\"fast\""].map(|s| cfg.set(s).unwrap())
}

/// How a few steps of a configuration ended.
#[derive(Debug, PartialEq)]
enum Ran {
    /// Every step passed the checks.
    Clean,
    /// A step's state failed the stability checks (the step's code ran; the state it made
    /// is unphysical: e.g. the Monaghan & Kos time step ignores the viscous limit).
    Unstable,
}

/// A few steps of `cfg` in its dimension; any error but a stability stop.
fn steps(cfg: &Config, n: usize) -> Result<Ran, String> {
    fn run<const D: usize>(cfg: &Config, n: usize) -> Result<Ran, String> {
        let mut sim = Simulation::<D>::new(cfg).map_err(|e| format!("{e:#}"))?;
        // (Methods only the literal port has, e.g. the paper's boundary forces, run there.)
        let literal_only = sphm::engine::fast::unsupported(&cfg.setup()).is_some();
        assert_eq!(
            sim.uses_engine(),
            cfg.engine == EngineChoice::Fast && !literal_only
        );
        for _ in 0..n {
            match sim.step() {
                Ok(_) => {}
                Err(e) if e.chain().any(|c| c.is::<Unstable>()) => return Ok(Ran::Unstable),
                Err(e) => return Err(format!("{e:#}")),
            }
        }
        Ok(Ran::Clean)
    }
    match cfg.geom.dim {
        1 => run::<1>(cfg, n),
        2 => run::<2>(cfg, n),
        _ => run::<3>(cfg, n),
    }
}

/// Every switch of the parameter scripts runs in 1D, 2D and 3D for a few steps, with the
/// literal port and with the engine.
#[test]
fn every_switch_runs_in_every_dimension() {
    let (mut runs, mut unstable) = (0, 0);
    for &skf in Skf::ALL {
        for &part_approx in PartApprox::ALL {
            for sum_density in [true, false] {
                for &sle in Sle::ALL {
                    for (avg, heat, norm) in [(false, false, false), (true, true, true)] {
                        for &ts_type in TsType::ALL {
                            for example in ["shock-tube", "shear-cavity", "box-3d"] {
                                if example != "shock-tube"
                                    && (sle != Sle::Fixed
                                        || skf == Skf::Gauss
                                        || part_approx == PartApprox::SumOverProduct)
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
                                let ran: Vec<Ran> = both_layers(&cfg)
                                    .iter()
                                    .map(|c| {
                                        steps(c, 3)
                                            .unwrap_or_else(|e| panic!("{example} {c:?}: {e}"))
                                    })
                                    .collect();
                                // Both layers compute the same numbers: the same outcome.
                                assert_eq!(ran[0], ran[1], "{example} {cfg:?}");
                                unstable += usize::from(ran[0] == Ran::Unstable);
                                runs += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(runs > 300, "{runs}");
    // Most combinations are sound; the unstable ones are the adaptive steps that ignore
    // the viscous limit in the water scenes.
    assert!(unstable * 4 < runs, "{unstable} of {runs} unstable");
}

#[test]
fn boundary_options_and_gravity_run_in_the_cavity_when_repaired() {
    for form in [BoundaryForceForm::Paper, BoundaryForceForm::Sphm] {
        for &approach in BoundaryForceApproach::ALL {
            for gravity in [false, true] {
                let mut cfg = preset("shear-cavity", "corrected").unwrap();
                cfg.sph.boundary_force_approach = approach;
                cfg.sph.gravity_force = gravity;
                cfg.quirks.boundary_force_form = form;
                for cfg in both_layers(&cfg) {
                    let ran = steps(&cfg, 3)
                        .unwrap_or_else(|e| panic!("{approach:?} {form:?} {gravity}: {e}"));
                    // Lennard-Jones, the radial force and the paper's normal forces (with the
                    // fluid's c_s) keep the cavity sound. SPHM's form of options 2 and 3
                    // carries its c^2 = 3500 m^2/s^2 for a cavity whose c^2 is 1e-4: a force
                    // 10^7 times the flow's scale, and the check stops the run at step 1.
                    let sphm_normal = form == BoundaryForceForm::Sphm
                        && matches!(
                            approach,
                            BoundaryForceApproach::MonaghanKos1999
                                | BoundaryForceApproach::Monaghan2003
                        );
                    let expect = if sphm_normal {
                        Ran::Unstable
                    } else {
                        Ran::Clean
                    };
                    assert_eq!(ran, expect, "{approach:?} {form:?} gravity {gravity}");
                }
            }
        }
    }
    // The sphm profile refuses what SPHM cannot run.
    let mut cfg = preset("shear-cavity", "sphm").unwrap();
    cfg.sph.boundary_force_approach = BoundaryForceApproach::Monaghan2003;
    assert!(cfg
        .validate()
        .unwrap_err()
        .to_string()
        .contains("unit_normal"));
}

#[test]
fn axisymmetric_shock_tube_runs_with_nsym() {
    for nsym in [Nsym::Axial, Nsym::Central] {
        let mut cfg = preset("shock-tube", "liu").unwrap();
        cfg.geom.nsym = nsym;
        for cfg in both_layers(&cfg) {
            let mut sim = Simulation::<1>::new(&cfg).unwrap();
            // The tube crosses x = 0, so it is no physical axisymmetric problem: this only
            // exercises the nsym terms of time_integration for two steps.
            let e0 = sim.parts.e[390];
            for _ in 0..2 {
                sim.step().unwrap();
            }
            assert!(
                sim.parts.e[390] != e0 && sim.parts.e[390].is_finite(),
                "{nsym:?}, engine: {}",
                sim.uses_engine()
            );
        }
    }
}

/// Bonet & Lok's correction (`sph.kernel_correction`) on an 11 x 11 lattice with its
/// positions jittered: the gradient sum_j V_j (f_j - f_i) dW_ij of a linear f at the
/// centre, a few % off with the plain kernel, is exact to round-off with L_i dW_ij, and
/// with the pair's (L_i + L_j)/2 dW_ij (what the forces use, one antisymmetric gradient
/// a pair) within the variation of L across the support (measured: 1.2e-2 plain, 9e-16
/// with L_i, 1.6e-3 pair-averaged).
#[test]
fn kernel_correction_makes_linear_gradients_exact_inside() {
    use sphm::beyond::kernel_correction::{correction_matrices, kernel_correction};
    let n = 11;
    let p = jittered_lattice(n);
    let plain = pairs_of(&p, Skf::CubicSpline);
    let l = correction_matrices(&p, &plain);
    let mut corrected = plain.clone();
    kernel_correction(&p, &mut corrected);
    let grad = [0.7, -1.3];
    let f = |x: [f64; 2]| 2.0 + grad[0] * x[0] + grad[1] * x[1];
    let centre = (n / 2) * n + n / 2;
    // sum_j V_j (f_j - f_c) C dW_cj over the centre's pairs, C from `corr`.
    let at_centre = |ia: &Pairs<2>, corr: &dyn Fn(usize) -> [[f64; 2]; 2]| {
        let mut g = [0.0; 2];
        for k in 0..ia.niap() {
            let (i, j) = (ia.i[k], ia.j[k]);
            let (other, sign) = match (i == centre, j == centre) {
                (true, _) => (j, 1.0),
                (_, true) => (i, -1.0),
                _ => continue,
            };
            let c = corr(k);
            let dw = [sign * ia.dwdx[k][0], sign * ia.dwdx[k][1]];
            let df = f(p.x[other]) - f(p.x[centre]);
            for d in 0..2 {
                g[d] += p.mass[other] / p.rho[other] * df * (c[d][0] * dw[0] + c[d][1] * dw[1]);
            }
        }
        ((g[0] - grad[0]).hypot(g[1] - grad[1])) / grad[0].hypot(grad[1])
    };
    let identity = |_: usize| [[1.0, 0.0], [0.0, 1.0]];
    let e_plain = at_centre(&plain, &identity);
    let e_own = at_centre(&plain, &|_| l[centre]);
    let e_pair = at_centre(&corrected, &identity);
    assert!(e_plain > 1e-2, "plain {e_plain:e}");
    assert!(e_own < 1e-14, "with L_i {e_own:e}");
    assert!(
        e_pair < 0.25 * e_plain,
        "pair-averaged {e_pair:e} against plain {e_plain:e}"
    );
}
