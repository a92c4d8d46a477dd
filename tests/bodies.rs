//! Floating bodies (SPHM paper Sec. 8): bad `[[body]]` input, momentum of body and fluid
//! in a closed tank, the stability checks, the output files, a restart. The validation
//! runs are `#[ignore]`d; each names its command.

#![allow(clippy::needless_range_loop)]

use sphm::app::config::EngineChoice;
use sphm::app::run::resolve;
use sphm::app::simulation::Simulation;
use sphm::paper::rigid_body::{body_rows, body_state};
use sphm::scene::walls::scene_walls;

/// A fresh directory of this test process.
fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sphm-bodies-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sets(s: &[&str]) -> Vec<String> {
    s.iter().map(|x| x.to_string()).collect()
}

fn err(target: &str, s: &[&str]) -> String {
    match resolve(target, None, &sets(s), None) {
        Ok(_) => panic!("{s:?} was accepted"),
        Err(e) => format!("{e:#}"),
    }
}

/// That `target` with the `--set`s `s` is refused with an error holding every one of
/// `wants`.
fn refused(target: &str, s: &[&str], wants: &[&str]) {
    let e = err(target, s);
    for w in wants {
        assert!(e.contains(w), "{s:?}: no {w:?} in: {e}");
    }
}

#[test]
fn bad_bodies_name_the_body_the_key_the_value_and_what_is_allowed() {
    refused(
        "floating-box",
        &["body.density=-500"],
        &["body 1: body.density = -500 is not allowed", "> 0"],
    );
    refused(
        "floating-box",
        &["body.density=0"],
        &["body 1: body.density = 0 is not allowed"],
    );
    refused(
        "floating-box",
        &["body.mass=3"],
        &["body 1: body.mass = 3 is not allowed", "one of the two"],
    );
    refused(
        "floating-box",
        &["body.width=0"],
        &["body 1: body.width = 0 is not allowed"],
    );
    refused(
        "floating-box",
        &["body.model=1", "body.spacing=0.2"],
        &[
            "body 1: body.spacing = 0.2 is not allowed",
            "0.0125 to 0.05",
        ],
    );
    // The dummy-particle model: no spacing of its own, two cells across at least, and
    // only the models there are.
    refused(
        "floating-box",
        &["body.spacing=0.025"],
        &[
            "body 1: body.spacing = 0.025 is not allowed",
            "body.model = 2",
        ],
    );
    refused(
        "floating-box",
        &["body.height=0.05"],
        &[
            "body 1: body.height = 0.05 is not allowed",
            "body.model = 2",
        ],
    );
    refused(
        "floating-box",
        &["body.model=3"],
        &["body.model = 3 is not allowed", "1 (", "2 ("],
    );
    refused("floating-box", &["body.model=\"dummy\""], &["body.model"]);
    resolve(
        "floating-box",
        None,
        &sets(&["body.model=1", "body.spacing=0.025"]),
        None,
    )
    .unwrap();
    refused(
        "floating-box",
        &["body.position=[0.2, 0.5]"],
        &[
            "body 1: body.position = [0.2, 0.5] is not allowed",
            "the wall x = 0",
        ],
    );
    refused(
        "floating-box",
        &["body.shape=\"circle\""],
        &["body 1: body.radius = 0 is not allowed"],
    );
    refused(
        "floating-box",
        &["body.colour=1"],
        &["unknown key `body.colour`"],
    );
    refused(
        "hydrostatic-tank",
        &["body.density=500"],
        &["has no [[body]]"],
    );
    // Two bodies, the second on the first.
    let dir = temp_dir("input");
    let path = dir.join("two.toml");
    std::fs::write(
        &path,
        "example = \"floating-box\"\n\
         [[body]]\nshape = \"rectangle\"\nwidth = 0.4\nheight = 0.4\ndensity = 500\n\
         position = [0.6, 0.9]\n\
         [[body]]\nshape = \"circle\"\nradius = 0.1\nmass = 10\nposition = [0.75, 0.9]\n",
    )
    .unwrap();
    refused(
        path.to_str().unwrap(),
        &[],
        &[
            "body 1: body.position = [0.6, 0.9] is not allowed",
            "overlaps body 2",
        ],
    );
    // 3D: refused, the inertia tensor is not built.
    let path3 = dir.join("three.toml");
    std::fs::write(
        &path3,
        "example = \"hydrostatic-tank-3d\"\n\
         [[body]]\nshape = \"rectangle\"\nwidth = 0.4\nheight = 0.4\ndensity = 500\n",
    )
    .unwrap();
    refused(path3.to_str().unwrap(), &[], &["inertia tensor"]);
    // A body.side sets both sides.
    let cfg = resolve("floating-box", None, &sets(&["body.side=0.3"]), None).unwrap();
    assert_eq!(
        (cfg.ext.bodies[0].width, cfg.ext.bodies[0].height),
        (0.3, 0.3)
    );
}

/// The fluid particles within the kernel's support (2h) of a wall, with their density at
/// the start: while none of them has moved or changed density, the walls have not acted.
struct WallWatch {
    near: Vec<usize>,
    rho: Vec<f64>,
}

impl WallWatch {
    fn new(sim: &Simulation<2>) -> Self {
        let walls = scene_walls::<2>(&sim.params);
        let support = 2.0 * sim.parts.hsml[0];
        let near: Vec<usize> = (0..sim.parts.nrp)
            .filter(|&i| walls.iter().any(|w| w.depth(&sim.parts.x[i]) > -support))
            .collect();
        let rho = near.iter().map(|&i| sim.parts.rho[i]).collect();
        WallWatch { near, rho }
    }

    fn untouched(&self, sim: &Simulation<2>) -> bool {
        self.near
            .iter()
            .zip(&self.rho)
            .all(|(&i, &r)| sim.parts.v[i] == [0.0, 0.0] && sim.parts.rho[i] == r)
    }
}

/// sum m v of the fluid plus M V of the bodies.
fn momentum(sim: &Simulation<2>) -> ([f64; 2], [f64; 2]) {
    let p = &sim.parts;
    let mut fluid = [0.0; 2];
    for i in 0..p.nrp {
        for d in 0..2 {
            fluid[d] += p.mass[i] * p.v[i][d];
        }
    }
    let mut body = [0.0; 2];
    for (k, spec) in sim.cfg.ext.bodies.iter().enumerate() {
        let s = body_state(p, spec, k);
        for d in 0..2 {
            body[d] += spec.total_mass() * s.v[d];
        }
    }
    (fluid, body)
}

#[test]
fn normal_force_body_and_fluid_conserve_momentum_in_a_closed_tank_without_gravity() {
    // Without gravity the tank's water is at rest at rho0 (p = 0): the walls exert no
    // force on it (the dummy pressure, the mirrored velocity and the Lennard-Jones force
    // are all zero) while every fluid particle within the kernel's support of a wall is
    // untouched, which lasts some steps (each step's sums carry a change one support
    // further). Until then body + fluid conserve their momentum to round-off.
    let mut cfg = resolve(
        "floating-box",
        None,
        // A small box near the surface: the farthest from the walls.
        &sets(&[
            "sph.gravity_force=false",
            "body.side=0.2",
            "body.density=500",
            "body.model=1",
        ]),
        Some(40),
    )
    .unwrap();
    // (The literal port's conservation; tests/engine.rs holds the fast engine to it.)
    cfg.engine = EngineChoice::Literal;
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    assert!(!sim.uses_engine(), "the literal port steps this run");
    let walls = WallWatch::new(&sim);
    let (mut largest, mut checked) = (0.0f64, 0);
    loop {
        sim.step().unwrap();
        if !walls.untouched(&sim) {
            break;
        }
        let (fluid, body) = momentum(&sim);
        largest = largest.max(body[0].hypot(body[1]));
        for d in 0..2 {
            assert!(
                (fluid[d] + body[d]).abs() <= 1e-13 * largest,
                "step {}: fluid {fluid:?} + body {body:?}",
                sim.its
            );
        }
        checked += 1;
    }
    eprintln!("body + fluid momentum conserved over {checked} steps");
    assert!(checked >= 5, "only {checked} steps before the walls act");
    // The box was pushed (its particles start within 2h of fluid particles).
    assert!(largest > 1e-3, "body momentum {largest}");
    let s = body_state(&sim.parts, &cfg.ext.bodies[0], 0);
    assert!(s.omega != 0.0, "the tilted box turns");
}

/// Steps of the dummy body's momentum test: the box's motion reaches no wall sooner.
const DUMMY_MOMENTUM_STEPS: usize = 40;

/// |fluid + body momentum - the start's| over |the start's| allowed under the dummy
/// body: measured 1.0e-15 over the 8 steps before the walls act (round-off of the sums of
/// ~1e4 pair forces).
const DUMMY_MOMENTUM_TOLERANCE: f64 = 1e-13;

#[test]
fn dummy_body_and_fluid_conserve_momentum_in_a_closed_tank_without_gravity() {
    // Without gravity the water is at rest at rho0 (p = 0) and the body at rest feels
    // nothing: the box is set moving (V, Omega) and pushes the water through the pair
    // forces of its dummy particles; the force on it is their exact reaction. Until the
    // disturbance reaches a wall (the walls then act on the water) fluid + body keep
    // the box's momentum to round-off.
    let mut cfg = resolve(
        "floating-box",
        None,
        &sets(&[
            "sph.gravity_force=false",
            "body.side=0.2",
            "body.density=500",
            "body.model=2",
        ]),
        Some(DUMMY_MOMENTUM_STEPS),
    )
    .unwrap();
    // (The literal port's conservation; tests/engine.rs holds the fast engine to it.)
    cfg.engine = EngineChoice::Literal;
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    assert!(!sim.uses_engine(), "the literal port steps this run");
    let spec = cfg.ext.bodies[0].clone();
    let s0 = body_state(&sim.parts, &spec, 0);
    let (v0, omega0) = ([0.2, -0.1], 0.5);
    for i in body_rows(&sim.parts, 0) {
        let r = [sim.parts.x[i][0] - s0.x[0], sim.parts.x[i][1] - s0.x[1]];
        sim.parts.v[i] = [v0[0] - omega0 * r[1], v0[1] + omega0 * r[0]];
    }
    let start = [spec.total_mass() * v0[0], spec.total_mass() * v0[1]];
    let scale = start[0].hypot(start[1]);
    let walls = WallWatch::new(&sim);
    let (mut worst, mut checked, mut pushed) = (0.0f64, 0, 0.0f64);
    for _ in 0..DUMMY_MOMENTUM_STEPS {
        sim.step().unwrap();
        if !walls.untouched(&sim) {
            break;
        }
        let (fluid, body) = momentum(&sim);
        pushed = pushed.max(fluid[0].hypot(fluid[1]));
        for d in 0..2 {
            worst = worst.max((fluid[d] + body[d] - start[d]).abs() / scale);
        }
        checked += 1;
    }
    eprintln!(
        "dummy body: fluid + body momentum kept to {worst:e} of M V over {checked} steps \
         (the fluid took up {:.3} of it)",
        pushed / scale
    );
    assert!(worst <= DUMMY_MOMENTUM_TOLERANCE, "{worst:e}");
    assert!(checked >= 5, "only {checked} steps before the walls act");
    assert!(pushed > 1e-3 * scale, "the fluid was pushed: {pushed:e}");
    let s = body_state(&sim.parts, &spec, 0);
    assert!(
        s.omega != 0.0 && s.omega < omega0,
        "the water brakes the turn"
    );
}

#[test]
fn dummy_body_particles_extrapolate_pressure_and_velocity_from_the_fluid() {
    // A hand-made state: a 4 dx square of dummy particles (accelerating upward at 2 m/s^2,
    // moving at u) in water on the lattice, hydrostatic in the body's frame, p = p0 +
    // rho0 (g - a) . (x - x0), moving at v_f. Each body particle takes Adami's Eq. (27)
    // (checked against the sums written out here) and, as the field is linear, p(x_k) to
    // the density's variation; no-slip gives 2 u - v_f (Eqs. (22)-(23)).
    use sphm::beyond::dummy_body::{dummy_body_part, BodyMotion};
    use sphm::scene::bodies::add_bodies;
    let cfg = resolve("floating-box", None, &sets(&["body.side=0.2"]), None).unwrap();
    let mut params = cfg.setup();
    let dx = 0.05;
    let h = 1.2 * dx;
    let rho0 = 1000.0;
    let mut spec = cfg.ext.bodies[0].clone();
    spec.position = vec![0.0, 0.0];
    spec.angle = 0.0;
    params.ext.bodies = vec![spec.clone()];
    let (g, a, p0) = (params.sph.g, 2.0, 5000.0);
    let (u, v_f) = ([0.1, 0.05], [0.3, -0.2]);
    let pressure = |x: [f64; 2]| p0 + rho0 * (g - a) * x[1];
    let mut p = sphm::particles::Particles::<2>::zeros(0, 0);
    for i in -8i32..8 {
        for j in -8i32..8 {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            if x[0].abs() > 0.1 || x[1].abs() > 0.1 {
                p.x.push(x);
                p.rho
                    .push(params.water_eos().density_of_pressure(pressure(x)));
            }
        }
    }
    let n = p.x.len();
    p.nrp = n;
    p.v = vec![v_f; n];
    p.mass = vec![rho0 * dx * dx; n];
    p.p = vec![0.0; n];
    p.c = vec![0.0; n];
    p.e = vec![0.0; n];
    p.hsml = vec![h; n];
    p.part_type = vec![sphm::particles::WATER; n];
    add_bodies(&mut p, std::slice::from_ref(&spec), dx, 3, rho0, 0.0, h);
    assert_eq!(p.nvp, 16, "4 x 4 dummy particles");
    let motion = BodyMotion {
        x: [0.0, 0.0],
        v: u,
        omega: 0.0,
        a: [0.0, a],
        alpha: 0.0,
        angle: 0.0,
    };
    let kernel = sphm::single_step::smoothing_kernel(&params);
    let ia = sphm::direct_find::direct_find(&p, &kernel, 1_000_000).unwrap();
    let before = p.clone();
    let constants = sphm::scheme::passes::dummy_constants::<2>(&params);
    dummy_body_part(&mut p, &ia, &params.ext.bodies, &constants, &[motion]);
    let mut checked = 0;
    for k in n..p.tnp() {
        // Eq. (27) written out.
        let (mut sw, mut sp, mut srx) = (0.0, 0.0, 0.0);
        for q in 0..ia.niap() {
            let f = match (ia.i[q], ia.j[q]) {
                (f, j) if j == k && f < n => f,
                (i, f) if i == k && f < n => f,
                _ => continue,
            };
            let w = ia.w[q];
            let p_f = params.water_eos().water(before.rho[f]).0;
            sw += w;
            sp += p_f * w;
            srx += before.rho[f] * (p.x[k][1] - p.x[f][1]) * w;
        }
        assert!(sw > 0.0, "every dummy particle has water in its support");
        let want = (sp + (g - a) * srx) / sw;
        assert!(
            (p.p[k] - want).abs() <= 1e-9 * want.abs(),
            "{} vs {want}",
            p.p[k]
        );
        let exact = pressure(p.x[k]);
        assert!(
            (p.p[k] - exact).abs() <= 0.02 * rho0 * (a - g) * dx,
            "particle {k}: {} vs the hydrostatic {exact}",
            p.p[k]
        );
        for d in 0..2 {
            assert!((p.v[k][d] - (2.0 * u[d] - v_f[d])).abs() < 1e-12);
        }
        checked += 1;
    }
    // (Without the body's acceleration in Eq. (27) p_k would miss rho0 a (y_k - y_f),
    // some rho0 a dx = 100 Pa, against the 12 Pa allowed.)
    assert_eq!(checked, 16);
}

/// A fluid particle moved onto the body's centre, then the body moved `shift` along
/// `axis`: each stops the run's checks, naming the particle, the body and the `wall`.
fn checks_see_inside_and_out<const D: usize>(
    sim: &Simulation<D>,
    centre: [f64; D],
    axis: usize,
    shift: f64,
    wall: &str,
) {
    sim.check().unwrap();
    let mut inside = sim.clone();
    inside.parts.x[7] = centre;
    let e = format!("{:#}", inside.check().unwrap_err());
    assert!(
        e.contains("unstable at step 0: fluid particle 8 entered body 1"),
        "{e}"
    );
    let mut out = sim.clone();
    for i in body_rows(&out.parts, 0) {
        out.parts.x[i][axis] += shift;
    }
    let e = format!("{:#}", out.check().unwrap_err());
    assert!(
        e.contains("body 1 left the tank") && e.contains(wall),
        "{e}"
    );
}

#[test]
fn a_fluid_particle_inside_a_body_or_a_body_out_of_the_tank_stops_the_run() {
    let cfg = resolve("floating-box", None, &[], Some(1)).unwrap();
    let sim = Simulation::<2>::new(&cfg).unwrap();
    let s = body_state(&sim.parts, &cfg.ext.bodies[0], 0);
    checks_see_inside_and_out(&sim, s.x, 0, 1.2, "the wall x = 2");
}

/// Run `example` 20 steps whole (CSV and VTK, every 10th step saved) and 10 + 10 with a
/// restart between; the restarted run's bodies.csv and last step equal the whole run's,
/// and the VTK file carries the bodies. Returns the whole run's bodies.csv.
fn whole_and_restarted_run(example: &str, tag: &str, set: &[&str]) -> String {
    let dir = temp_dir(tag);
    let whole = dir.join("whole");
    let bin = env!("CARGO_BIN_EXE_sphm");
    let run = |args: &[&str]| {
        let mut cmd = std::process::Command::new(bin);
        cmd.args(args);
        if args[1] != "--restart" {
            for kv in set {
                cmd.args(["--set", kv]);
            }
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let w = whole.to_str().unwrap();
    let (steps, every) = ("20", "10");
    run(&[
        "run",
        example,
        "--steps",
        steps,
        "--save-every",
        every,
        "--out",
        w,
        "--format",
        "csv,vtk",
    ]);
    let text = std::fs::read_to_string(whole.join("bodies.csv")).unwrap();
    let vtu = std::fs::read_to_string(whole.join("step_00020.vtu")).unwrap();
    assert!(vtu.contains("Name=\"body\""));
    let split = dir.join("split");
    let s = split.to_str().unwrap();
    run(&[
        "run",
        example,
        "--steps",
        every,
        "--save-every",
        every,
        "--out",
        s,
    ]);
    run(&["run", "--restart", s, "--steps", every]);
    let a = std::fs::read_to_string(split.join("bodies.csv")).unwrap();
    assert_eq!(a, text, "the restarted run's bodies equal the whole run's");
    assert_eq!(
        std::fs::read_to_string(split.join("step_00020.csv")).unwrap(),
        std::fs::read_to_string(whole.join("step_00020.csv")).unwrap()
    );
    text
}

#[test]
fn bodies_csv_vtk_and_a_restart_that_equals_the_whole_run() {
    let text = whole_and_restarted_run("floating-box", "output", &[]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "step,t,body,x,y,angle,vx,vy,omega");
    assert_eq!(lines.len(), 3, "{text}");
    assert!(lines[2].starts_with("20,"), "{text}");
    let angle: f64 = lines[1].split(',').nth(5).unwrap().parse().unwrap();
    assert!((angle - 5.0).abs() < 1.0, "released at 5 degrees: {angle}");
}

/// `sphm validate floating-box` (two runs of 16 s, a few minutes): prints the measured
/// tilt and draft against their targets; docs/bodies.md records them.
#[test]
#[ignore]
fn validate_floating_box_measures_tilt_and_draft() {
    box_validation_runs_both_densities(
        "validate",
        sphm::app::validate_bodies::floating_box,
        "floating_box.csv",
    );
}

/// A short `sphm validate floating-box` (0.2 s, s = 0.5): the history holds a point every
/// 0.05 s from the first step, starting at the release's 5 degrees and at the draft of
/// Archimedes (the s = 0.5 box's faces are between the rows there already: measured
/// 4.3e-7 of the side off it), and the figure is written when plotting is built in.
#[test]
fn a_short_box_validation_writes_its_history_and_figure() {
    let dir = temp_dir("history");
    let opts = sphm::app::validate_bodies::BoxOptions {
        t_end: Some(0.2),
        relative_density: vec![0.5],
        profile: "corrected".into(),
        sets: Vec::new(),
        out: dir.clone(),
    };
    let results = sphm::app::validate_bodies::floating_box(&opts).unwrap();
    let points = &results[0].history.points;
    let interval = sphm::app::validate_bodies::HISTORY_INTERVAL;
    assert_eq!(points.len(), 5, "{points:?}");
    for (k, p) in points.iter().enumerate() {
        assert!((p[0] - k as f64 * interval).abs() < 1e-3, "{points:?}");
    }
    assert!((points[0][1] - 5.0).abs() < 1e-3, "{points:?}");
    assert!(points[0][2].abs() < 1e-5, "{points:?}");
    let csv = std::fs::read_to_string(dir.join("floating_box_history.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + points.len(), "{csv}");
    assert_eq!(
        dir.join("floating_box.png").exists(),
        sphm::app::plot::ENABLED
    );
}

/// `sphm validate floating-box` refuses a relative density that does not float and an
/// end time that is not a time, in 2D and 3D, before any run or file.
#[test]
fn the_box_validation_refuses_a_bad_density_or_end_time() {
    let dir = temp_dir("bad-validation").join("out");
    let base = sphm::app::validate_bodies::BoxOptions {
        t_end: None,
        relative_density: Vec::new(),
        profile: "corrected".into(),
        sets: Vec::new(),
        out: dir.clone(),
    };
    type Run = fn(
        &sphm::app::validate_bodies::BoxOptions,
    ) -> anyhow::Result<Vec<sphm::app::validate_bodies::BoxResult>>;
    let runs: [Run; 2] = [
        sphm::app::validate_bodies::floating_box,
        sphm::app::validate_bodies_3d::floating_box_3d,
    ];
    for run in runs {
        for (s, t, wants) in [
            (
                1.5,
                None,
                "--relative-density 1.5 is not allowed: 0 < s < 1",
            ),
            (0.0, None, "--relative-density 0 is not allowed"),
            (
                0.5,
                Some(f64::NAN),
                "--t-end NaN is not allowed: a finite time > 0",
            ),
            (0.5, Some(-1.0), "--t-end -1 is not allowed"),
            (0.5, Some(0.0), "--t-end 0 is not allowed"),
        ] {
            let opts = sphm::app::validate_bodies::BoxOptions {
                t_end: t,
                relative_density: vec![s],
                ..base.clone()
            };
            let e = format!("{:#}", run(&opts).unwrap_err());
            assert!(e.contains(wants), "{e}");
            assert!(!dir.exists(), "{}", dir.display());
        }
    }
}

/// The validation `run` with its defaults (corrected profile, the scene's time, both
/// relative densities): two runs that finish with finite tilt and draft, and `csv` written.
fn box_validation_runs_both_densities(
    tag: &str,
    run: fn(
        &sphm::app::validate_bodies::BoxOptions,
    ) -> anyhow::Result<Vec<sphm::app::validate_bodies::BoxResult>>,
    csv: &str,
) {
    let dir = temp_dir(tag);
    let opts = sphm::app::validate_bodies::BoxOptions {
        t_end: None,
        relative_density: Vec::new(),
        profile: "corrected".into(),
        sets: Vec::new(),
        out: dir.clone(),
    };
    let results = run(&opts).unwrap();
    assert_eq!(results.len(), 2);
    for r in &results {
        assert!(r.failure.is_none(), "{:?}", r.failure);
        assert!(r.draft.is_finite() && r.tilt.is_finite());
    }
    assert!(dir.join(csv).exists());
}

#[test]
fn random_body_keys_give_errors_or_runnable_scenes_never_a_panic() {
    // A linear congruential generator: the same trials every run.
    let mut seed: u64 = 0x5eed;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as usize
    };
    let values = [
        "0",
        "-1",
        "1e300",
        "-1e-300",
        "0.3",
        "2.5",
        "0.05",
        "nan",
        "inf",
        "[]",
        "[1.0]",
        "[1.0, 0.8]",
        "[1e9, 0.5]",
        "\"circle\"",
        "\"square\"",
        "true",
        "45",
        "0.0125",
        "1",
        "2",
    ];
    let keys = [
        "shape", "width", "height", "radius", "density", "mass", "position", "angle", "spacing",
        "side", "model",
    ];
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..300 {
        let n = 1 + next() % 3;
        let s: Vec<String> = (0..n)
            .map(|_| {
                format!(
                    "body.{}={}",
                    keys[next() % keys.len()],
                    values[next() % values.len()]
                )
            })
            .collect();
        match resolve("floating-box", None, &s, Some(1)) {
            Ok(cfg) => {
                let sim = Simulation::<2>::new(&cfg).unwrap();
                sim.check().unwrap();
                accepted += 1;
            }
            Err(e) => {
                let e = format!("{e:#}");
                assert!(e.contains("body"), "{s:?}: {e}");
                refused += 1;
            }
        }
    }
    assert!(
        accepted > 10 && refused > 10,
        "{accepted} accepted, {refused} refused"
    );
}

// ---- 3D bodies: Eq. (32) with the inertia tensor (sphm::paper::rigid_body_3d) ----

use sphm::beyond::dummy_body_3d::all_points;
use sphm::paper::rigid_body_3d::{body_state_3d, cross3, move_bodies_3d, BodyState3};

/// body k's 3D state read from the particles of `sim`.
fn state_3d(sim: &Simulation<3>, k: usize) -> BodyState3 {
    let (dx, layers) = sphm::scene::walls::body_fill(&sim.params);
    let points = all_points(&sim.cfg.ext.bodies, dx, layers);
    body_state_3d(&sim.parts, &sim.cfg.ext.bodies[k], k, &points[k])
}

#[test]
fn bad_3d_bodies_name_the_body_the_key_the_value_and_what_is_allowed() {
    refused(
        "floating-box-3d",
        &["body.side=0.1"],
        &["body 1: body.width = 0.1 is not allowed", "0.15"],
    );
    refused(
        "floating-box-3d",
        &["body.depth=-0.3"],
        &["body 1: body.depth = -0.3 is not allowed"],
    );
    refused(
        "floating-box-3d",
        &["body.density=0"],
        &["body 1: body.density = 0 is not allowed"],
    );
    // The boundary particles of model 1: a spacing from a quarter to one fluid spacing;
    // the dummy particles': the fluid's only.
    refused(
        "floating-box-3d",
        &["body.model=1", "body.spacing=0.2"],
        &[
            "body 1: body.spacing = 0.2 is not allowed",
            "0.025 to 0.1 m",
        ],
    );
    refused(
        "floating-box-3d",
        &["body.spacing=0.05"],
        &[
            "body 1: body.spacing = 0.05 is not allowed",
            "body.model = 2",
        ],
    );
    assert!(resolve(
        "floating-box-3d",
        None,
        &sets(&["body.model=1", "body.spacing=0.05"]),
        None
    )
    .is_ok());
    refused(
        "floating-box-3d",
        &["body.shape=\"rectangle\""],
        &["body 1: body.shape = rectangle is not allowed", "box"],
    );
    refused(
        "floating-box-3d",
        &["body.shape=\"sphere\""],
        &["body 1: body.radius = 0 is not allowed"],
    );
    refused(
        "floating-box-3d",
        &["body.position=[0.2, 0.5, 0.8]"],
        &[
            "body 1: body.position = [0.2, 0.5, 0.8] is not allowed",
            "the wall x = 0",
        ],
    );
    refused(
        "floating-box-3d",
        &["body.position=[0.5, 0.8]"],
        &["[x, y, z]"],
    );
    refused(
        "floating-box-3d",
        &["body.axis=[0, 0, 0]"],
        &["body 1: body.axis = [0.0, 0.0, 0.0] is not allowed"],
    );
    // 3D keys in 2D.
    refused("floating-box", &["body.depth=0.3"], &["body.depth"]);
    refused(
        "floating-box",
        &["body.shape=\"box\""],
        &["body 1: body.shape = box is not allowed"],
    );
    // Two bodies, the second on the first.
    let dir = temp_dir("input3");
    let path = dir.join("two.toml");
    std::fs::write(
        &path,
        "example = \"floating-box-3d\"\n\
         [[body]]\nshape = \"box\"\nwidth = 0.3\nheight = 0.3\ndepth = 0.3\ndensity = 500\n\
         position = [0.3, 0.5, 0.9]\n\
         [[body]]\nshape = \"sphere\"\nradius = 0.15\nmass = 10\nposition = [0.6, 0.5, 0.9]\n",
    )
    .unwrap();
    refused(
        path.to_str().unwrap(),
        &[],
        &[
            "body 1: body.position = [0.3, 0.5, 0.9] is not allowed",
            "overlaps body 2",
        ],
    );
    // body.side sets the three sides of a box.
    let cfg = resolve("floating-box-3d", None, &sets(&["body.side=0.3"]), None).unwrap();
    let b = &cfg.ext.bodies[0];
    assert_eq!((b.width, b.height, b.depth), (0.3, 0.3, 0.3));
}

/// The 3D state of `sim` without its walls: the fluid and the bodies alone, so that
/// every force is a pair force among them (the 3D tank is too narrow, four kernel
/// supports, for a disturbance to stay off the walls for long).
fn without_walls(sim: &mut Simulation<3>) {
    let p = &sim.parts;
    let keep: Vec<usize> = (0..p.tnp())
        .filter(|&i| i < p.nrp || sphm::paper::rigid_body::body_of(p.part_type[i]).is_some())
        .collect();
    let mut q = sphm::particles::Particles::<3>::zeros(p.nrp, 0);
    for (n, &i) in keep.iter().enumerate() {
        if n >= p.nrp {
            q.x.push(p.x[i]);
            q.v.push(p.v[i]);
            q.mass.push(p.mass[i]);
            q.rho.push(p.rho[i]);
            q.p.push(p.p[i]);
            q.c.push(p.c[i]);
            q.e.push(p.e[i]);
            q.hsml.push(p.hsml[i]);
            q.part_type.push(p.part_type[i]);
            q.unit_normal.push(p.unit_normal[i - p.nrp]);
            q.nvp += 1;
        } else {
            q.x[n] = p.x[i];
            q.v[n] = p.v[i];
            q.mass[n] = p.mass[i];
            q.rho[n] = p.rho[i];
            q.p[n] = p.p[i];
            q.c[n] = p.c[i];
            q.e[n] = p.e[i];
            q.hsml[n] = p.hsml[i];
            q.part_type[n] = p.part_type[i];
        }
    }
    q.virt_part_spac = p.virt_part_spac;
    sim.parts = q;
}

/// Steps of the 3D momentum test.
const MOMENTUM_STEPS_3D: usize = 30;

#[test]
fn a_3d_dummy_body_and_the_fluid_conserve_momentum_without_gravity() {
    // The fluid at rest at rho0 without gravity (p = 0) and without walls feels nothing;
    // the cube, set moving (V, Omega about a skew axis), pushes it through its dummy
    // particles' pair forces, whose exact reaction is the load on it: fluid + body keep
    // the cube's momentum M V0 to round-off.
    let (w, w0) = cube_and_fluid_keep_momentum("body.model=2");
    assert!(w > 0.0 && w < w0, "the water brakes the turn: {w} of {w0}");
}

#[test]
fn a_3d_normal_force_body_and_the_fluid_conserve_momentum_without_gravity() {
    // The same with the cube's boundary particles: each pair's normal force (Eq. (26))
    // and its reaction on the cube cancel; their torque turns the cube otherwise.
    let (w, w0) = cube_and_fluid_keep_momentum("body.model=1");
    assert!(
        (w - w0).abs() > 1e-3 * w0,
        "the water acts on the turn: {w} of {w0}"
    );
}

/// The moving cube of body `model` in the fluid at rest without walls or gravity: the
/// momentum of fluid and body stays the cube's start M V0 to `DUMMY_MOMENTUM_TOLERANCE`,
/// and the water takes up part of it. Returns |Omega| at the end and at the start.
fn cube_and_fluid_keep_momentum(model: &str) -> (f64, f64) {
    let cfg = resolve(
        "floating-box-3d",
        None,
        &sets(&[
            "sph.gravity_force=false",
            "body.side=0.3",
            "body.density=500",
            model,
        ]),
        Some(MOMENTUM_STEPS_3D),
    )
    .unwrap();
    let mut sim = Simulation::<3>::new(&cfg).unwrap();
    without_walls(&mut sim);
    let spec = cfg.ext.bodies[0].clone();
    let s0 = state_3d(&sim, 0);
    let (v0, omega0) = ([0.2, -0.1, 0.15], [0.3, -0.5, 0.4]);
    for i in body_rows(&sim.parts, 0) {
        let r: [f64; 3] = std::array::from_fn(|d| sim.parts.x[i][d] - s0.x[d]);
        let u = cross3(omega0, r);
        sim.parts.v[i] = std::array::from_fn(|d| v0[d] + u[d]);
    }
    let m = spec.total_mass();
    let start: [f64; 3] = std::array::from_fn(|d| m * v0[d]);
    let scale = (start[0] * start[0] + start[1] * start[1] + start[2] * start[2]).sqrt();
    let (mut worst, mut pushed) = (0.0f64, 0.0f64);
    for _ in 0..MOMENTUM_STEPS_3D {
        sim.step().unwrap();
        let s = state_3d(&sim, 0);
        let mut fluid = [0.0; 3];
        for i in 0..sim.parts.nrp {
            for d in 0..3 {
                fluid[d] += sim.parts.mass[i] * sim.parts.v[i][d];
            }
        }
        pushed = pushed.max(fluid.iter().map(|f| f * f).sum::<f64>().sqrt());
        for d in 0..3 {
            worst = worst.max((fluid[d] + m * s.v[d] - start[d]).abs() / scale);
        }
    }
    eprintln!(
        "3D body ({model}): fluid + body momentum kept to {worst:e} of M V over \
         {MOMENTUM_STEPS_3D} steps (the fluid took up {:.3} of it)",
        pushed / scale
    );
    assert!(worst <= DUMMY_MOMENTUM_TOLERANCE, "{worst:e}");
    assert!(pushed > 1e-2 * scale, "the fluid was pushed: {pushed:e}");
    let s = state_3d(&sim, 0);
    let w = (s.omega[0].powi(2) + s.omega[1].powi(2) + s.omega[2].powi(2)).sqrt();
    (w, (0.3f64 * 0.3 + 0.5 * 0.5 + 0.4 * 0.4).sqrt())
}

/// A box alone (no fluid) of unequal sides, 3D particles as the scene places them.
fn lone_box() -> (
    sphm::paper::rigid_body::BodySpec,
    sphm::particles::Particles<3>,
    Vec<[f64; 3]>,
) {
    let cfg = resolve(
        "floating-box-3d",
        None,
        &sets(&[
            "body.width=0.6",
            "body.depth=0.4",
            "body.height=0.2",
            "body.angle=0",
        ]),
        None,
    )
    .unwrap();
    let mut spec = cfg.ext.bodies[0].clone();
    spec.position = vec![1.0, 2.0, 3.0];
    let (dx, layers) = (0.1, 3);
    let mut p = sphm::particles::Particles::<3>::zeros(0, 0);
    sphm::scene::bodies::add_bodies(
        &mut p,
        std::slice::from_ref(&spec),
        dx,
        layers,
        1000.0,
        0.0,
        0.12,
    );
    let points = all_points(std::slice::from_ref(&spec), dx, layers).remove(0);
    (spec, p, points)
}

/// Steps of the free rotation (Omega dt ~ 0.01 rad a step, 12 turns).
const FREE_SPIN_STEPS: usize = 8000;
/// |L - L0| / |L0| allowed over them: L is the leap-frog's variable, exact but for the
/// round-off of reading it back from the particles at every step, four ulps a step
/// (measured 3.4e-12 after the 8000 steps, growing linearly with the steps and the same
/// at half the step size: 9.4e-13 after 2000, 6.5e-12 after 16000).
const FREE_SPIN_L_TOLERANCE: f64 = FREE_SPIN_STEPS as f64 * 4.0 * f64::EPSILON;
/// |E - E0| / E0 of the kinetic energy Omega . L / 2 allowed: the midpoint rule's error
/// (measured 1.6e-6; the orientation second order in dt).
const FREE_SPIN_ENERGY_TOLERANCE: f64 = 1e-4;

#[test]
fn a_torque_free_box_spinning_about_a_skew_axis_keeps_its_angular_momentum() {
    // Euler's equations without torque: Omega precesses (the axis is not principal) while
    // L = I Omega stays fixed in the world frame and the energy Omega . L / 2 is kept.
    let (spec, mut p, points) = lone_box();
    let s0 = body_state_3d(&p, &spec, 0, &points);
    let omega0 = [2.0, 1.0, 3.0];
    for i in body_rows(&p, 0) {
        let r: [f64; 3] = std::array::from_fn(|d| p.x[i][d] - s0.x[d]);
        let u = cross3(omega0, r);
        p.v[i] = u;
    }
    let l0 = body_state_3d(&p, &spec, 0, &points).l;
    let e0 = 0.5 * (0..3).map(|d| omega0[d] * l0[d]).sum::<f64>();
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let dt = 0.01 / norm(omega0);
    let loads = [sphm::paper::rigid_body::BodyLoad::default()];
    let (mut worst_l, mut worst_e, mut turned) = (0.0f64, 0.0f64, 0.0f64);
    for step in 1..=FREE_SPIN_STEPS {
        move_bodies_3d(
            &mut p,
            std::slice::from_ref(&spec),
            std::slice::from_ref(&points),
            &loads,
            0.0,
            dt,
            step == 1,
        );
        let s = body_state_3d(&p, &spec, 0, &points);
        let dl = [s.l[0] - l0[0], s.l[1] - l0[1], s.l[2] - l0[2]];
        worst_l = worst_l.max(norm(dl) / norm(l0));
        let e = 0.5 * (0..3).map(|d| s.omega[d] * s.l[d]).sum::<f64>();
        worst_e = worst_e.max((e - e0).abs() / e0);
        let dw = [
            s.omega[0] - omega0[0],
            s.omega[1] - omega0[1],
            s.omega[2] - omega0[2],
        ];
        turned = turned.max(norm(dw) / norm(omega0));
        assert!(s
            .x
            .iter()
            .zip([1.0, 2.0, 3.0])
            .all(|(a, b)| (a - b).abs() < 1e-12));
    }
    eprintln!(
        "free spin: |L - L0|/|L0| <= {worst_l:e}, |E - E0|/E0 <= {worst_e:e}, Omega moved \
         by up to {turned:.3} of |Omega0|"
    );
    assert!(worst_l <= FREE_SPIN_L_TOLERANCE, "{worst_l:e}");
    assert!(worst_e <= FREE_SPIN_ENERGY_TOLERANCE, "{worst_e:e}");
    assert!(turned > 0.1, "Omega precesses: {turned}");
}

#[test]
fn a_constant_torque_and_force_give_the_leap_frog_s_exact_momenta() {
    // dL/dt = T and M dV/dt = F + M g with constant T, F: the leap-frog gives L = T (t -
    // dt/2) and V = a (t - dt/2) exactly (half a step behind), X = X0 + a t^2 / 2.
    let (spec, mut p, points) = lone_box();
    let m = spec.total_mass();
    let torque = [0.5, -0.2, 0.3];
    let force = [m, 0.0, -2.0 * m];
    let loads = [sphm::paper::rigid_body::BodyLoad { force, torque }];
    let (g, dt, n) = (-9.81, 1e-3, 500);
    for step in 1..=n {
        move_bodies_3d(
            &mut p,
            std::slice::from_ref(&spec),
            std::slice::from_ref(&points),
            &loads,
            g,
            dt,
            step == 1,
        );
    }
    let s = body_state_3d(&p, &spec, 0, &points);
    let t = n as f64 * dt;
    let a = [1.0, 0.0, -2.0 + g];
    for d in 0..3 {
        // (Read back from the particles at every step: round-off of 1e-15 a step.)
        assert!(
            (s.l[d] - torque[d] * (t - 0.5 * dt)).abs() < 1e-10,
            "{:?}",
            s.l
        );
        assert!((s.v[d] - a[d] * (t - 0.5 * dt)).abs() < 1e-10, "{:?}", s.v);
        let x0 = [1.0, 2.0, 3.0][d];
        assert!(
            (s.x[d] - (x0 + 0.5 * a[d] * t * t)).abs() < 1e-10,
            "{:?}",
            s.x
        );
    }
    // Still rigid: the particles keep their distances from the centre.
    for (i, r0) in body_rows(&p, 0).zip(&points) {
        let r: f64 = (0..3)
            .map(|d| (p.x[i][d] - s.x[d]).powi(2))
            .sum::<f64>()
            .sqrt();
        let want: f64 = r0.iter().map(|c| c * c).sum::<f64>().sqrt();
        assert!((r - want).abs() < 1e-12);
    }
}

#[test]
fn a_fluid_particle_inside_a_3d_body_or_the_body_out_of_the_tank_stops_the_run() {
    let cfg = resolve("floating-box-3d", None, &[], Some(1)).unwrap();
    let sim = Simulation::<3>::new(&cfg).unwrap();
    checks_see_inside_and_out(&sim, state_3d(&sim, 0).x, 1, 0.7, "the wall y = 1");
}

/// Steps of the short floating-cube run (0.18 s: the release's first heave).
const CUBE_STEPS: usize = 300;

#[test]
fn a_short_floating_cube_run_stays_stable_with_no_particle_in_a_wall() {
    let cfg = resolve("floating-box-3d", None, &[], Some(CUBE_STEPS)).unwrap();
    let mut sim = Simulation::<3>::new(&cfg).unwrap();
    let walls = scene_walls::<3>(&sim.params);
    let z0 = state_3d(&sim, 0).x[2];
    for _ in 0..CUBE_STEPS {
        sim.step().unwrap();
        sim.check().unwrap();
    }
    for i in 0..sim.parts.nrp {
        for w in &walls {
            assert!(w.depth(&sim.parts.x[i]) < 0.0, "particle {i} in {}", w.name);
        }
    }
    let s = state_3d(&sim, 0);
    assert!(
        (s.x[2] - z0).abs() < 0.1,
        "the cube floats near its draft: z {} from {z0}",
        s.x[2]
    );
}

#[test]
fn a_3d_run_writes_bodies_csv_and_vtk_and_a_restart_equals_the_whole_run() {
    let text = whole_and_restarted_run("floating-box-3d", "output3", &[]);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(
        lines[0],
        "step,t,body,x,y,z,qw,qx,qy,qz,vx,vy,vz,omega_x,omega_y,omega_z"
    );
    assert_eq!(lines.len(), 3, "{text}");
    // Released 5 degrees about (1, 1, 0)/sqrt 2: q = (cos 2.5, sin 2.5 (1, 1, 0)/sqrt 2).
    let q: Vec<f64> = lines[1]
        .split(',')
        .skip(6)
        .take(4)
        .map(|v| v.parse().unwrap())
        .collect();
    let half = 2.5f64.to_radians();
    assert!((q[0] - half.cos()).abs() < 1e-3, "{q:?}");
    assert!((q[1] - half.sin() / 2f64.sqrt()).abs() < 1e-3, "{q:?}");
}

#[test]
fn a_3d_normal_force_body_restarts_as_the_whole_run() {
    // The boundary particles' state (X, R, V, L) is read back from the surface lattice.
    let text = whole_and_restarted_run("floating-box-3d", "output3m1", &["body.model=1"]);
    assert_eq!(text.lines().count(), 3, "{text}");
}

/// `sphm validate floating-box --dim 3` (two runs of 4 s, some 15 minutes here): prints
/// the measured tilt and draft against their targets; docs/bodies.md records them.
#[test]
#[ignore]
fn validate_floating_box_3d_measures_tilt_and_draft() {
    box_validation_runs_both_densities(
        "validate3",
        sphm::app::validate_bodies_3d::floating_box_3d,
        "floating_box_3d.csv",
    );
}
