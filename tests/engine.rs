//! The fast engine against the literal port: every profile and every switch a profile
//! can turn on, after 40 shock-tube steps, 1000 cavity steps and 20 steps of the 3D box,
//! the walled scenes (the accurate cavity, the tanks, the dam's water column) and the
//! kernel-gradient correction,
//! field by field; one and two threads bit for bit; a restart bit for bit; the Sod error.
//!
//! The measure of a field f is max_i |fast_i - literal_i| / max_i |literal_i| over the
//! real particles (as `sphm compare` measures). The engines differ in the order of their
//! sums, in products by 1/h for divisions and in fused terms: round-off, 1e-16 a
//! operation, which the steps carry along (the corrected cavity is not chaotic: a perturbation
//! of 1e-8 stays ~1e-7 after 1000 steps; where a scene is, see [`agree_chaotic`]). [`TOL`] is what the worst case measured here
//! needs: the shock tube ~1e-14, the cavity ~1e-12 after 1000 steps, and the quartic kernel
//! in the cavity 7e-11 (its W and dW/dx vanish at R = 2 by cancellation, where many pairs of
//! the lattice sit: the two engines' round-off of those tiny terms differs by 100 %).

use sphm::app::config::{Config, EngineChoice, Profile};
use sphm::app::profiles::{preset, SPHM_GAS_REPAIRED};
use sphm::app::simulation::Simulation;
use sphm::parameters::Example;
use sphm::particles::Particles;

/// The largest relative difference of any field allowed between the engines.
const TOL: f64 = 1e-10;

fn config(example: Example, profile: Profile, sets: &[&str], steps: usize) -> Config {
    let mut cfg = preset(example, profile).unwrap();
    for s in sets {
        cfg = cfg.set(s).unwrap_or_else(|e| panic!("{s}: {e:#}"));
    }
    cfg.tip.max_nts = steps;
    cfg.validate().unwrap();
    cfg
}

fn run<const D: usize>(cfg: &Config, engine: EngineChoice, steps: usize) -> Simulation<D> {
    let mut cfg = cfg.clone();
    cfg.engine = engine;
    let mut sim = Simulation::<D>::new(&cfg).unwrap();
    assert_eq!(sim.uses_engine(), engine == EngineChoice::Fast, "{cfg:?}");
    for _ in 0..steps {
        sim.step().unwrap_or_else(|e| panic!("{:?}: {e:#}", engine));
    }
    sim
}

/// The fields of the real particles, then the positions and velocities of the floating
/// bodies' particles (none in the scenes without bodies).
fn fields<const D: usize>(p: &Particles<D>) -> Vec<(String, Vec<f64>)> {
    let n = p.nrp;
    let mut out = Vec::new();
    for d in 0..D {
        out.push((format!("x{d}"), p.x[..n].iter().map(|r| r[d]).collect()));
        out.push((format!("v{d}"), p.v[..n].iter().map(|r| r[d]).collect()));
    }
    let body: Vec<usize> = (n..p.tnp())
        .filter(|&i| sphm::paper::body::body_of(p.part_type[i]).is_some())
        .collect();
    for d in 0..D {
        out.push((
            format!("body x{d}"),
            body.iter().map(|&i| p.x[i][d]).collect(),
        ));
        out.push((
            format!("body v{d}"),
            body.iter().map(|&i| p.v[i][d]).collect(),
        ));
    }
    for (name, f) in [
        ("rho", &p.rho),
        ("p", &p.p),
        ("c", &p.c),
        ("e", &p.e),
        ("hsml", &p.hsml),
    ] {
        out.push((name.to_string(), f[..n].to_vec()));
    }
    out
}

/// max_i |a_i - b_i| / max_i |b_i| of the worst field, and its name.
fn worst<const D: usize>(a: &Particles<D>, b: &Particles<D>) -> (f64, String) {
    let mut w = (0.0f64, String::new());
    for ((name, fa), (_, fb)) in fields(a).into_iter().zip(fields(b)) {
        let scale = fb.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = fa
            .iter()
            .zip(&fb)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let rel = if scale > 0.0 { diff / scale } else { diff };
        assert!(!rel.is_nan(), "{name}: NaN");
        if rel > w.0 {
            w = (rel, name);
        }
    }
    w
}

/// Both engines step by step; where the literal run becomes unstable (the scene's checks
/// stop it), the fast one must stop at the same step, and the states before are compared.
fn agree<const D: usize>(example: Example, profile: Profile, sets: &[&str], steps: usize) {
    agree_within::<D>(example, profile, sets, steps, TOL);
}

/// The relative size of one round-off: the perturbation of the positions by which
/// [`round_off_spread`] measures how far a scene carries a round-off along.
const ROUND_OFF: f64 = 1e-15;

/// How far apart two literal runs end after `steps` steps when one starts with its
/// positions moved by [`ROUND_OFF`] of themselves: what the scene makes of one round-off.
/// SPHM's cavity (its adaptive time step, its violent start at sound speed) multiplies a
/// round-off by ~1e9 in 200 steps and to O(1) by step 600, so no two orders of summation
/// can agree to [`TOL`] there; the engines must then agree as closely as two literal runs
/// a round-off apart.
fn round_off_spread<const D: usize>(cfg: &Config, steps: usize) -> f64 {
    let a = run::<D>(cfg, EngineChoice::Literal, steps);
    let mut cfg = cfg.clone();
    cfg.engine = EngineChoice::Literal;
    let mut b = Simulation::<D>::new(&cfg).unwrap();
    for x in &mut b.parts.x[..b.parts.nrp] {
        for xd in x.iter_mut() {
            *xd *= 1.0 + ROUND_OFF;
        }
    }
    for _ in 0..steps {
        b.step().unwrap();
    }
    worst(&b.parts, &a.parts).0
}

/// [`agree`] for a scene that multiplies round-off beyond [`TOL`]: the allowance is the
/// measured [`round_off_spread`], which a wrong term (1e-3 and more after a few steps)
/// exceeds by orders of magnitude.
fn agree_chaotic<const D: usize>(example: Example, profile: Profile, sets: &[&str], steps: usize) {
    let cfg = config(example, profile, sets, steps);
    let spread = round_off_spread::<D>(&cfg, steps);
    eprintln!("{example} {profile} {sets:?}: a round-off grows to {spread:.2e} in {steps} steps");
    assert!(
        spread < 1e-3,
        "the spread itself must stay small: {spread:e}"
    );
    agree_within::<D>(example, profile, sets, steps, TOL.max(spread));
}

fn agree_within<const D: usize>(
    example: Example,
    profile: Profile,
    sets: &[&str],
    steps: usize,
    tol: f64,
) {
    let cfg = config(example, profile, sets, steps);
    agree_config::<D>(&cfg, &format!("{sets:?}"), steps, tol);
}

/// [`agree_within`] on a configuration (`label` names its changes).
fn agree_config<const D: usize>(cfg: &Config, label: &str, steps: usize, tol: f64) {
    let (example, profile, sets) = (cfg.example, cfg.profile, label);
    let mut lit = run::<D>(cfg, EngineChoice::Literal, 0);
    let mut fast = run::<D>(cfg, EngineChoice::Fast, 0);
    let mut stopped = None;
    let (mut w, mut field, mut dt_rel) = (0.0, String::new(), 0.0f64);
    for _ in 0..steps {
        let (before_l, before_f) = (lit.parts.clone(), fast.parts.clone());
        match (lit.step(), fast.step()) {
            (Ok(_), Ok(_)) => {}
            (Err(a), Err(_)) => {
                // The states before the step, and the ones the checks refused.
                (w, field) = worst(&before_f, &before_l);
                let (wa, fa) = worst(&fast.parts, &lit.parts);
                if wa > w {
                    (w, field) = (wa, format!("{fa} after"));
                }
                stopped = Some(format!("{a:#}"));
                break;
            }
            (a, b) => panic!(
                "{example} {profile} {sets} at step {}: literal {:?}, fast {:?}",
                lit.its,
                a.err().map(|e| format!("{e:#}")),
                b.err().map(|e| format!("{e:#}"))
            ),
        }
        if lit.time > 0.0 {
            dt_rel = dt_rel.max((lit.time - fast.time).abs() / lit.time);
        }
    }
    if stopped.is_none() {
        (w, field) = worst(&fast.parts, &lit.parts);
    }
    let done = lit.its;
    eprintln!(
        "{example} {profile} {sets}: {done} steps, worst {w:.2e} ({field}), time {dt_rel:.1e}{}",
        stopped.map_or(String::new(), |s| format!("; both stopped: {s}"))
    );
    assert!(
        w <= tol,
        "{example} {profile} {sets}: {field} differs by {w:e}"
    );
    assert!(
        dt_rel <= tol,
        "{example} {profile} {sets}: time differs by {dt_rel:e}"
    );
}

const TUBE: usize = 40;
const CAVITY: usize = 1000;

#[test]
fn shock_tube_every_profile_and_switch() {
    use Profile::*;
    let cases: &[(Profile, &[&str])] = &[
        (Corrected, &[]),
        (Sphm, &[]),
        (Liu, &[]),
        (Corrected, &["sph.skf=1"]),
        (Corrected, &["sph.skf=2"]),
        (Corrected, &["sph.skf=3"]),
        (
            Corrected,
            &["sph.skf=3", "quirks.quintic_gradient_bug=true"],
        ),
        (Corrected, &["sph.part_approx=1"]),
        (Corrected, &["sph.sum_density=false"]),
        (Sphm, &["sph.sum_density=false"]),
        (Corrected, &["sph.normalized_density=true"]),
        (Corrected, &["sph.sle=1"]),
        (Corrected, &["sph.sle=2"]),
        (Sphm, &["sph.sle=2"]),
        (Corrected, &["sph.visc_artificial=false", "tip.max_nts=10"]),
        (Corrected, &["sph.heat_artificial=true"]),
        (Liu, &["sph.heat_artificial=true"]),
        (Sphm, &["sph.heat_artificial=true"]),
        (Corrected, &["sph.avg_velocity=true"]),
        (Liu, &["sph.avg_velocity=true"]),
        (Corrected, &["tip.ts_type=2"]),
        (Corrected, &["tip.ts_type=3"]),
        (Corrected, &["quirks.isothermal_sound_speed=true"]),
        (Corrected, &["sph.NNPS=1"]),
    ];
    for (profile, sets) in cases {
        let steps = if sets.contains(&"tip.max_nts=10") {
            10
        } else {
            TUBE
        };
        agree::<1>(Example::ShockTube, *profile, sets, steps);
    }
}

/// The accurate cavity: dummy walls (Adami et al. 2012), Tait, Morris' viscosity,
/// shifting and the kernel-gradient correction, and without the correction. Not chaotic:
/// after 1000 steps a round-off (the positions moved by 1e-15 in a literal run) has grown
/// to 1.5e-13 (6.0e-13 without the correction), and the engines differ by 6.9e-14 (p;
/// 2.9e-14, v_y, without).
#[test]
fn shear_cavity_accurate() {
    agree::<2>(Example::ShearCavity, Profile::Accurate, &[], CAVITY);
    agree::<2>(
        Example::ShearCavity,
        Profile::Accurate,
        &["sph.kernel_correction=false"],
        CAVITY,
    );
}

/// The accurate cavity's methods one switch away: the first pressure form,
/// continuity density with dummy walls, artificial viscosity, and Morris' viscosity, Tait
/// and shifting each on the corrected cavity (virtual particles), 200 steps: measured
/// 7.3e-14, 4.2e-15, 6.8e-14, 8.6e-15, 7.7e-15, 2.7e-14 (v_y). (Free slip has no cavity
/// flow, the lid's pull being slip: the tank has it.) The transport velocity (Adami et
/// al. 2013) in place of the shifting: the accurate cavity at Re = 100 (its own dt) and
/// the corrected one, 200 steps.
#[test]
fn shear_cavity_accurate_switches() {
    use Profile::*;
    let cases: &[(Profile, &[&str])] = &[
        (Accurate, &["sph.part_approx=1"]),
        (Accurate, &["sph.sum_density=false"]),
        (Accurate, &["sph.visc_artificial=true"]),
        (Corrected, &["sph.visc_form=2"]),
        (Corrected, &["flp.eos=2", "flp.tait_gamma=1"]),
        (Corrected, &["sph.shifting=0.002"]),
        (
            Accurate,
            &[
                "sph.shifting=0",
                "sph.transport_velocity=0.5",
                "flp.eta=1e-5",
                "tip.dt=6.25e-4",
            ],
        ),
        (Corrected, &["sph.transport_velocity=1"]),
    ];
    for (profile, sets) in cases {
        let p = config(Example::ShearCavity, *profile, sets, 200).setup();
        assert_eq!(sphm::engine::fast::unsupported(&p), None, "{sets:?}");
        agree::<2>(Example::ShearCavity, *profile, sets, 200);
    }
}

/// The kernel-gradient correction (Bonet & Lok 1999, `sph.kernel_correction`) on the
/// engine, held to [`TOL`] as the uncorrected scenes. The `accurate` cavity and tanks
/// have it (their tests above: the cavity 1000 steps, the tank 2D 500 steps with no-slip
/// and free-slip walls), and so do its switches there (the first pressure form,
/// artificial viscosity); here the corrected cavity (virtual particles: the real-virtual
/// pairs' L_i dW_ij, the deviator's stress, artificial viscosity) 1000 steps, the other
/// passes that read the corrected gradient (the Newtonian deviator under accurate,
/// sle = 2 with artificial heat, sle = 2 with Morris: div v alone) 200 steps, the 3D tank
/// 200 steps, and the 3D box and the shock tube (D = 3 and 1, no walls). Measured: 8.0e-13
/// (v_x), 5.1e-14 (p), 2.6e-14, 7.1e-14; the 3D tank 2.0e-12 (v_x; a literal run a
/// round-off apart: 2.5e-12); box 1.1e-15, tube 5.7e-15. The inverse of M_i adds no
/// visible amplification of the engines' round-off.
#[test]
fn kernel_correction_on_the_engine() {
    use Profile::*;
    let kc = "sph.kernel_correction=true";
    let cases: &[(Example, Profile, &[&str], usize)] = &[
        (Example::ShearCavity, Corrected, &[kc], CAVITY),
        (Example::ShearCavity, Accurate, &["sph.visc_form=1"], 200),
        (
            Example::ShearCavity,
            Corrected,
            &[kc, "sph.sle=2", "sph.heat_artificial=true"],
            200,
        ),
        (Example::ShearCavity, Accurate, &["sph.sle=2"], 200),
    ];
    for (example, profile, sets, steps) in cases {
        let p = config(*example, *profile, sets, *steps).setup();
        assert!(p.ext.sph.kernel_correction);
        assert_eq!(sphm::engine::fast::unsupported(&p), None, "{sets:?}");
        agree::<2>(*example, *profile, sets, *steps);
    }
    agree::<3>(Example::HydrostaticTank3d, Accurate, &[], 200);
    agree::<3>(Example::Box3d, Corrected, &[kc], 20);
    agree::<1>(Example::ShockTube, Corrected, &[kc], TUBE);
}

#[test]
fn shear_cavity_corrected_sphm_liu() {
    agree::<2>(Example::ShearCavity, Profile::Corrected, &[], CAVITY);
    agree::<2>(Example::ShearCavity, Profile::Liu, &[], CAVITY);
    agree_chaotic::<2>(Example::ShearCavity, Profile::Sphm, &[], 200);
}

#[test]
fn shear_cavity_switches() {
    use Profile::*;
    let cases: &[(Profile, &[&str], usize)] = &[
        (Corrected, &["sph.skf=2"], 200),
        (Corrected, &["sph.skf=3"], 200),
        (Corrected, &["sph.skf=4"], CAVITY),
        (Corrected, &["sph.part_approx=1"], CAVITY),
        (Corrected, &["sph.sum_density=false"], 200),
        (Corrected, &["sph.normalized_density=true"], CAVITY),
        (Corrected, &["sph.avg_velocity=true"], CAVITY),
        (Corrected, &["sph.visc_artificial=false"], CAVITY),
        (Corrected, &["sph.heat_artificial=true"], 200),
        (Corrected, &["sph.sle=1"], 200),
        (Corrected, &["sph.sle=2"], 200),
        // The fast engine has options 2 and 3 in SPHM's repaired form; the paper's form
        // (the corrected profile's) steps in the literal port.
        (
            Corrected,
            &[
                "sph.boundary_force_approach=2",
                "quirks.boundary_force_form=\"sphm\"",
            ],
            200,
        ),
        (
            Corrected,
            &[
                "sph.boundary_force_approach=3",
                "quirks.boundary_force_form=\"sphm\"",
            ],
            200,
        ),
        (Corrected, &["sph.gravity_force=true"], 200),
        (Sphm, &["sph.sum_density=false"], 200),
    ];
    for (profile, sets, steps) in cases {
        agree::<2>(Example::ShearCavity, *profile, sets, *steps);
    }
    // The adaptive time steps change dt with the fastest particle, which the violent
    // start makes chaotic as in SPHM's own profile.
    for ts in ["tip.ts_type=2", "tip.ts_type=3"] {
        agree_chaotic::<2>(Example::ShearCavity, Profile::Corrected, &[ts], 200);
    }
}

/// SPHM's gas column of the dam collapse, 1000 steps (t = 1 s): as SPHM has it (its
/// layout with the two doubled wall particles), and with every SPHM quirk repaired
/// (each wall particle once). Beyond ~t = 5 s the gas falling off the floor's end
/// carries a round-off along ~10x per 500 steps (two literal runs differ by 1e-2 at
/// t = 10 s), which these steps stay short of.
#[test]
fn dam_collapse_gas_column() {
    agree::<2>(Example::DamCollapse, Profile::Sphm, &[], 1000);
    agree::<2>(Example::DamCollapse, Profile::Sphm, SPHM_GAS_REPAIRED, 1000);
}

/// The water column of the dam collapse with `cells` particles across, `steps` steps.
fn dam_column(profile: Profile, cells: usize, steps: usize) -> Config {
    let mut cfg = preset(Example::DamCollapse, profile).unwrap();
    sphm::app::walled_profiles::dam_resolution(&mut cfg, cells);
    cfg.tip.max_nts = steps;
    cfg.validate().unwrap();
    cfg
}

/// The walled scenes with gravity: the hydrostatic tank in 2D (500 steps, t = 0.15 s)
/// and 3D (100 steps), each with virtual particles and the Lennard-Jones force
/// (`corrected`) and with dummy walls and the kernel-gradient correction (`accurate`), and
/// the dam's water column with 10 across through the collapse, the surge and the impact
/// on the far wall (2000 steps, T = 3.7). Measured (a literal run a round-off apart after
/// the same steps; the engines): tank 2D corrected 6.5e-12, 7.0e-13 (v_x); accurate, at
/// its former alpha = 0.24, 3.1e-11, 3.6e-11 (v_x, of a fluid nearly at rest), and the
/// engines at alpha = 1 8.2e-11 (v_x), free slip 6.6e-11; the column corrected 1.8e-10,
/// 8.2e-11 (p), accurate 1.1e-11, 7.9e-12 (p); the 3D tank's engines 1.0e-12 (v_y,
/// corrected) and 2.8e-12 (v_x, accurate). The column is held to its measured spread
/// where that exceeds [`TOL`].
#[test]
fn hydrostatic_tanks_and_the_water_column() {
    for profile in [Profile::Corrected, Profile::Accurate] {
        agree::<2>(Example::HydrostaticTank, profile, &[], 500);
        if profile == Profile::Accurate {
            agree::<2>(Example::HydrostaticTank, profile, &["walls.slip=2"], 500);
        }
        agree::<3>(Example::HydrostaticTank3d, profile, &[], 100);
        let cfg = dam_column(profile, 10, 2000);
        let spread = round_off_spread::<2>(&cfg, 2000);
        eprintln!("the water column, {profile}: a round-off grows to {spread:.2e}");
        assert!(
            spread < 1e-3,
            "the spread itself must stay small: {spread:e}"
        );
        agree_config::<2>(&cfg, "10 across", 2000, TOL.max(spread));
    }
}

/// The floating bodies (SPHM paper Sec. 8) on the engine: the 2D box of dummy particles
/// (`model = 2`, the preset, with the density diffusion and Tait) and of boundary particles
/// with Eq. (26)'s normal force (`model = 1`), 600 steps (t = 0.18 s, the box tilting back
/// and settling from its 5 degrees); a circle of each model, 300 steps; the accurate
/// profile's box 300 steps; the 3D cube of each model and the sphere, 100 steps (t = 0.06
/// s). Every field of the fluid and the bodies' particles (positions, velocities) held to
/// [`TOL`] step by step. Measured: 2D dummy 2.1e-13 (v_x), normal 2.5e-13 (the body's
/// v_x); circles 2.6e-13 (the body's v_x), 1.3e-13 (p); accurate 1.8e-13 (the body's
/// v_x); 3D cube 4.5e-14 (p), 5.3e-14 (the body's v_x), sphere 2.5e-13 (the body's v_y).
#[test]
fn floating_bodies_on_the_engine() {
    use Profile::*;
    let normal = &["body.model=1", "body.spacing=0.025"][..];
    let circle = &[
        "body.shape=\"circle\"",
        "body.radius=0.25",
        "body.width=0",
        "body.height=0",
    ][..];
    for (profile, sets, steps) in [
        (Corrected, &[][..], 600),
        (Corrected, normal, 600),
        (Corrected, circle, 300),
        (Corrected, &[circle, &["body.model=1"]].concat()[..], 300),
        (Accurate, &[][..], 300),
    ] {
        let p = config(Example::FloatingBox, profile, sets, steps).setup();
        assert_eq!(sphm::engine::fast::unsupported(&p), None, "{sets:?}");
        agree::<2>(Example::FloatingBox, profile, sets, steps);
    }
    let sphere = &[
        "body.shape=\"sphere\"",
        "body.radius=0.25",
        "body.width=0",
        "body.height=0",
        "body.depth=0",
    ][..];
    for sets in [&[][..], &["body.model=1"], sphere] {
        agree::<3>(Example::FloatingBox3d, Corrected, sets, 100);
    }
}

#[test]
fn box_3d_every_profile_and_kernel() {
    use Profile::*;
    for profile in [Corrected, Sphm, Liu] {
        agree::<3>(Example::Box3d, profile, &[], 20);
    }
    for sets in [
        &["sph.skf=1"][..],
        &["sph.skf=2"],
        &["sph.skf=4"],
        &["sph.part_approx=1"],
        &["sph.visc_artificial=false"],
        &["sph.sum_density=false"],
        &["sph.sle=2"],
    ] {
        agree::<3>(Example::Box3d, Corrected, sets, 20);
    }
}

/// One and two threads give the same bits.
#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    fn in_pool<const D: usize>(cfg: &Config, threads: usize, steps: usize) -> Simulation<D> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run::<D>(cfg, EngineChoice::Fast, steps))
    }
    let cavity = config(Example::ShearCavity, Profile::Corrected, &[], 300);
    assert_eq!(
        in_pool::<2>(&cavity, 1, 300).parts,
        in_pool::<2>(&cavity, 2, 300).parts
    );
    let accurate = config(Example::ShearCavity, Profile::Accurate, &[], 300);
    assert_eq!(
        in_pool::<2>(&accurate, 1, 300).parts,
        in_pool::<2>(&accurate, 2, 300).parts
    );
    let tank = config(Example::HydrostaticTank, Profile::Accurate, &[], 200);
    assert_eq!(
        in_pool::<2>(&tank, 1, 200).parts,
        in_pool::<2>(&tank, 2, 200).parts
    );
    let column = dam_column(Profile::Accurate, 10, 300);
    assert_eq!(
        in_pool::<2>(&column, 1, 300).parts,
        in_pool::<2>(&column, 2, 300).parts
    );
    let floating = config(Example::FloatingBox, Profile::Corrected, &[], 200);
    assert_eq!(
        in_pool::<2>(&floating, 1, 200).parts,
        in_pool::<2>(&floating, 2, 200).parts
    );
    let tube = config(Example::ShockTube, Profile::Corrected, &[], TUBE);
    assert_eq!(
        in_pool::<1>(&tube, 1, TUBE).parts,
        in_pool::<1>(&tube, 2, TUBE).parts
    );
    // A tube large enough for several parts.
    let big = config(
        Example::ShockTube,
        Profile::Corrected,
        &["geom.nrp=4000", "geom.max_nrp=4000", "tip.dt=5e-4"],
        20,
    );
    let (a, b) = (in_pool::<1>(&big, 1, 20), in_pool::<1>(&big, 2, 20));
    assert_eq!(a.parts, b.parts);
    let mut a3 = in_pool::<1>(&big, 3, 20);
    assert_eq!(a.parts, a3.parts);
    assert!(a3.engine_mut().unwrap().pairs() > 20000);
}

/// A run split by a restart from the saved state and rates equals the uninterrupted one
/// bit for bit, and so does one that rebuilds its Verlet list at every step.
#[test]
fn restart_and_rebuilt_lists_give_the_same_bits() {
    fn check<const D: usize>(cfg: &Config, split: usize, steps: usize) {
        let whole = run::<D>(cfg, EngineChoice::Fast, steps);
        let first = run::<D>(cfg, EngineChoice::Fast, split);
        let mut rest = Simulation::<D>::from_particles(cfg, first.parts.clone());
        rest.its = first.its;
        rest.time = first.time;
        rest.dt = first.dt;
        rest.restore_rates(first.saved_rates());
        for _ in split..steps {
            rest.step().unwrap();
        }
        assert_eq!(whole.parts, rest.parts);
        assert_eq!(whole.time.to_bits(), rest.time.to_bits());
        let mut forgetful = run::<D>(cfg, EngineChoice::Fast, 0);
        for _ in 0..steps {
            forgetful.forget_candidates();
            forgetful.step().unwrap();
        }
        assert_eq!(whole.parts, forgetful.parts);
    }
    check::<2>(
        &config(Example::ShearCavity, Profile::Corrected, &[], 120),
        37,
        120,
    );
    check::<2>(
        &config(Example::ShearCavity, Profile::Liu, &["engine=\"fast\""], 60),
        21,
        60,
    );
    check::<2>(
        &config(Example::ShearCavity, Profile::Accurate, &[], 120),
        37,
        120,
    );
    // The dummy body's motion at a step reads the last step's load (the restart's rates).
    check::<2>(
        &config(Example::FloatingBox, Profile::Corrected, &[], 120),
        37,
        120,
    );
    check::<3>(
        &config(Example::FloatingBox3d, Profile::Corrected, &[], 30),
        11,
        30,
    );
    check::<1>(
        &config(Example::ShockTube, Profile::Corrected, &[], TUBE),
        17,
        TUBE,
    );
    check::<1>(
        &config(
            Example::ShockTube,
            Profile::Corrected,
            &["sph.sum_density=false"],
            TUBE,
        ),
        9,
        TUBE,
    );
}

/// The Sod error of the corrected shock tube, unchanged to 3 digits (0.0161).
#[test]
fn sod_error_unchanged() {
    let cfg = config(Example::ShockTube, Profile::Corrected, &[], TUBE);
    let fast = run::<1>(&cfg, EngineChoice::Fast, TUBE);
    let l1 = sphm::app::shock_error::l1_density_error(&fast.parts, fast.time);
    assert!((l1 - 0.0161).abs() < 0.00005, "L1 = {l1}");
}

/// The presets, the key and its errors.
#[test]
fn engine_key_presets_and_errors() {
    for ex in [
        Example::ShockTube,
        Example::ShearCavity,
        Example::DamCollapse,
        Example::Box3d,
    ] {
        assert_eq!(
            preset(ex, Profile::Corrected).unwrap().engine,
            EngineChoice::Fast
        );
        assert_eq!(
            preset(ex, Profile::Sphm).unwrap().engine,
            EngineChoice::Literal
        );
        if ex != Example::DamCollapse {
            assert_eq!(
                preset(ex, Profile::Liu).unwrap().engine,
                EngineChoice::Literal
            );
        }
        assert_eq!(
            sphm::engine::fast::unsupported(&preset(ex, Profile::Corrected).unwrap().setup()),
            None,
            "{ex}"
        );
    }
    let cfg = preset(Example::ShockTube, Profile::Corrected).unwrap();
    let err = format!("{:#}", cfg.set("engine=turbo").unwrap_err());
    assert!(
        err.contains("engine") && err.contains("literal") && err.contains("fast"),
        "{err}"
    );
    let lit = cfg.set("engine=literal").unwrap();
    assert_eq!(lit.engine, EngineChoice::Literal);
    let text = lit.to_toml();
    assert!(text.contains("engine = \"literal\""), "{text}");
    assert_eq!(Config::from_toml_str(&text).unwrap(), lit);
    assert!(sphm::engine::fast::unsupported(&cfg.setup()).is_none());
}

/// The cavity's centreline errors at steady state under the fast engine (the corrected
/// profile's 10000 steps against the finite-difference reference), unchanged to 3
/// digits: L2 0.082 (u) and 0.049 (v) of the lid speed.
#[test]
fn cavity_centreline_errors_unchanged() {
    let out = std::env::temp_dir().join(format!("sphm-engine-cavity-{}", std::process::id()));
    let opts = sphm::app::validate_cavity::CavityOptions {
        profile: Some("corrected".into()),
        re: 1.0,
        sets: vec![],
        steps: None,
        grid: 128,
        monitor_every: 500,
        out: out.clone(),
    };
    let v = sphm::app::validate_cavity::shear_cavity(&opts).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    assert!((v.u_l2 - 0.0821).abs() < 0.0005, "L2(u) = {}", v.u_l2);
    assert!((v.v_l2 - 0.0495).abs() < 0.0005, "L2(v) = {}", v.v_l2);
}

/// No preset steps with the literal engine when it asks for the fast one: every example
/// under every profile that has it (the fallback line never appears for a preset).
#[test]
fn no_preset_falls_back_to_the_literal_engine() {
    let mut fast = 0;
    for &example in Example::ALL {
        for &profile in Profile::ALL {
            let Ok(cfg) = preset(example, profile) else {
                continue;
            };
            if cfg.engine == EngineChoice::Fast {
                fast += 1;
                assert_eq!(
                    sphm::engine::fast::unsupported(&cfg.setup()),
                    None,
                    "{example} {profile}"
                );
            }
        }
    }
    // Every example under corrected and accurate but the accurate shock tube, whose
    // mirror particles only the literal port has (its preset says so: engine = literal).
    assert!(fast >= 15, "{fast} presets on the fast engine");
    let tube = preset(Example::ShockTube, Profile::Accurate).unwrap();
    assert_eq!(tube.engine, EngineChoice::Literal);
    assert!(sphm::engine::fast::unsupported(&tube.setup()).is_some());
}
