//! Walls: the wall geometry and its particles, bad wall parameters, the boundary forces
//! of SPHM paper Sec. 6.3 on a real state, the hydrostatic tank and the `accurate`
//! profile. The slow validation runs are `#[ignore]`d; each names its command.

use sphm::app::config::Profile;
use sphm::app::profiles::preset;
use sphm::app::run::resolve;
use sphm::app::simulation::Simulation;
use sphm::parameters::Example;
use sphm::scene::walls::{dummy_layers, scene_walls};
use sphm::scheme::keys::WallModel;
use sphm::scheme::passes::dummy_constants;

fn err(example: &str, profile: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match resolve(example, Some(profile), &sets, None).and_then(|c| c.validate().map(|_| c)) {
        Ok(_) => panic!("{sets:?} was accepted"),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn bad_wall_parameters_name_key_value_and_what_is_allowed() {
    let e = err("hydrostatic-tank", "corrected", &["walls.spacing=-0.5"]);
    assert!(
        e.contains("walls.spacing = -0.5 is not allowed") && e.contains(">= 0"),
        "{e}"
    );
    let e = err("shear-cavity", "accurate", &["walls.layers=1"]);
    assert!(
        e.contains("walls.layers = 1 is not allowed") && e.contains("support"),
        "{e}"
    );
    let e = err("shear-cavity", "accurate", &["walls.model=7"]);
    assert!(e.contains("walls.model") && e.contains("dummy"), "{e}");
    let e = err("shock-tube", "corrected", &["walls.model=2"]);
    assert!(e.contains("walls.model = 2 is not allowed"), "{e}");
    let e = err("shear-cavity", "accurate", &["geom.nrp=1000"]);
    assert!(e.contains("geom.nrp = 1000") && e.contains("n^2"), "{e}");
    let e = err("hydrostatic-tank", "corrected", &["walls.K=-1"]);
    assert!(e.contains("walls.K = -1 is not allowed"), "{e}");
}

#[test]
fn dummy_walls_fill_the_support_and_own_their_wall() {
    let cfg = preset(Example::ShearCavity, Profile::Accurate).unwrap();
    let p = cfg.setup();
    assert_eq!(cfg.ext.walls.model, WallModel::Dummy);
    let sim = Simulation::<2>::new(&cfg).unwrap();
    let parts = &sim.parts;
    let layers = dummy_layers(&p);
    assert_eq!(layers, 2, "cubic spline, h = dx: support 2 dx");
    // (n + 2 layers)^2 - n^2 dummy particles on the continued lattice.
    let n = 40;
    assert_eq!(parts.nrp, n * n);
    assert_eq!(parts.nvp, (n + 2 * layers).pow(2) - n * n);
    let walls = scene_walls::<2>(&p);
    for i in parts.nrp..parts.tnp() {
        assert!(walls.iter().any(|w| w.depth(&parts.x[i]) > 0.0));
        assert!(parts.part_type[i] < 0);
    }
    // The lid's dummies move with the lid (their no-slip velocity is 2 U - v~ once the
    // step has run); the corners stay at rest.
    let lid = parts.nrp
        + (0..parts.nvp)
            .find(|&k| {
                let x = parts.x[parts.nrp + k];
                x[1] > 1e-3 && x[0] > 0.0 && x[0] < 1e-3
            })
            .unwrap();
    assert_eq!(parts.v[lid], [1e-3, 0.0]);
}

#[test]
fn any_square_cavity_runs_with_dummy_walls() {
    let sets = vec!["geom.nrp=400".to_string()];
    let cfg = resolve("shear-cavity", Some("accurate"), &sets, Some(5)).unwrap();
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    assert_eq!(sim.parts.nrp, 400);
    assert!(sim.uses_engine(), "dummy walls run on the fast engine");
    for _ in 0..5 {
        sim.step().unwrap();
    }
}

#[test]
fn the_tank_starts_hydrostatic_inside_its_walls() {
    for (example, dim) in [("hydrostatic-tank", 2), ("hydrostatic-tank-3d", 3)] {
        for model in ["walls.model=1", "walls.model=2"] {
            let sets = vec![model.to_string()];
            let cfg = resolve(example, Some("corrected"), &sets, Some(3)).unwrap();
            assert_eq!(cfg.example.dim(), dim);
            if dim == 2 {
                let mut sim = Simulation::<2>::new(&cfg).unwrap();
                let bottom = (0..sim.parts.nrp)
                    .min_by(|&a, &b| sim.parts.x[a][1].total_cmp(&sim.parts.x[b][1]))
                    .unwrap();
                assert!(sim.parts.rho[bottom] > 1000.0, "compressed by its weight");
                for _ in 0..3 {
                    sim.step().unwrap();
                }
            } else {
                let mut sim = Simulation::<3>::new(&cfg).unwrap();
                sim.step().unwrap();
            }
        }
    }
}

#[test]
fn a_particle_pushed_through_a_wall_is_named_with_the_wall_and_the_step() {
    let cfg = resolve("hydrostatic-tank", Some("corrected"), &[], Some(1)).unwrap();
    let mut sim = Simulation::<2>::new(&cfg).unwrap();
    sim.step().unwrap();
    sim.parts.x[0][1] = -1e-4;
    let e = format!("{:#}", sim.check().unwrap_err());
    assert!(
        e.contains("step 1") && e.contains("particle 1 crossed the bottom y = 0"),
        "{e}"
    );
}

#[test]
fn the_sphm_profile_keeps_sphm_boundary_code_and_the_others_the_paper() {
    use sphm::parameters::BoundaryForceForm;
    let sphm = preset(Example::ShearCavity, Profile::Sphm).unwrap();
    assert_eq!(sphm.quirks.boundary_force_form, BoundaryForceForm::Sphm);
    assert_eq!(sphm.ext.walls.model, WallModel::VirtualForce);
    let corrected = preset(Example::ShearCavity, Profile::Corrected).unwrap();
    assert_eq!(
        corrected.quirks.boundary_force_form,
        BoundaryForceForm::Paper
    );
    // A run.toml without the new keys reads as before.
    let text = corrected.to_toml();
    let old: String = text
        .lines()
        .filter(|l| {
            ![
                "boundary_force_form",
                "visc_form",
                "shifting",
                "eos =",
                "tait_gamma",
                "p_background",
            ]
            .iter()
            .any(|k| l.trim_start().starts_with(k))
        })
        .take_while(|l| !l.starts_with("[walls]"))
        .collect::<Vec<_>>()
        .join("\n");
    let back = sphm::app::config::Config::from_toml_str(&old).unwrap();
    assert_eq!(back.ext.walls, Default::default());
    assert_eq!(back.quirks.boundary_force_form, BoundaryForceForm::Sphm);
}

/// `sphm validate hydrostatic-tank --dim 2` (about two minutes): every wall model runs
/// its tank to t = 2 s; dummy walls keep every particle inside and the kinetic energy
/// of the second half below 1e-6 m g H.
#[test]
#[ignore]
fn tank_validation_per_wall_model() {
    let opts = sphm::app::validate_tank::TankOptions {
        dim: 2,
        profile: "corrected".into(),
        models: vec![],
        sets: vec![],
        t_end: sphm::app::validate_tank::VALIDATE_T_END,
        out: std::env::temp_dir().join("sphm-walls-tank"),
    };
    let rows = sphm::app::validate_tank::hydrostatic_tank(&opts).unwrap();
    let ghost = rows.iter().find(|r| r.model == "ghost").unwrap();
    assert!(ghost.failure.is_none() && ghost.inside_walls == 0);
    assert!(ghost.kinetic_per_mgh < 1e-6);
}

/// `sphm validate shear-cavity --profile accurate` (about a minute): the accurate
/// cavity at t = 0.5 s against the finite-difference reference, well below the
/// corrected profile's 0.080 (u) and 0.050 (v).
#[test]
#[ignore]
fn accurate_cavity_beats_the_corrected_one() {
    let opts = sphm::app::validate_cavity::CavityOptions {
        profile: Some("accurate".into()),
        re: 1.0,
        sets: vec![],
        steps: None,
        grid: 128,
        monitor_every: 500,
        out: std::env::temp_dir().join("sphm-walls-cavity"),
    };
    let r = sphm::app::validate_cavity::shear_cavity(&opts).unwrap();
    assert!(r.u_l2 < 0.04 && r.v_l2 < 0.04, "{} {}", r.u_l2, r.v_l2);
}

/// Adami et al. (2012), Eq. (27): below a fluid at hydrostatic rest the dummy particles
/// extrapolate the pressure with the weight of the fluid between them, p_w ~ rho0 g
/// (H - y_w); no-slip mirrors a tangential fluid velocity, free-slip keeps it.
#[test]
fn dummy_pressure_is_extrapolated_with_gravity_and_velocity_mirrored() {
    use sphm::single_step::smoothing_kernel;
    let sets = vec!["walls.model=2".to_string()];
    let cfg = resolve("hydrostatic-tank", Some("corrected"), &sets, Some(1)).unwrap();
    let p = cfg.setup();
    let mut parts = sphm::scheme::step::initial_state::<2>(&p);
    let kernel = smoothing_kernel(&p);
    let ia = sphm::link_list::link_list(&parts, &kernel, p.sph.max_nia).unwrap();
    sphm::beyond::ghost_part::ghost_part(
        &mut parts,
        &ia,
        &scene_walls::<2>(&p),
        &dummy_constants::<2>(&p),
    );
    let (nrp, g) = (parts.nrp, 9.81);
    // Dummies under the middle of the bottom, first layer.
    let mut checked = 0;
    for i in nrp..parts.tnp() {
        let [x, y] = parts.x[i];
        if (0.5..1.5).contains(&x) && y < 0.0 && y > -0.05 {
            let exact = 1000.0 * g * (1.0 - y);
            assert!(
                (parts.p[i] - exact).abs() < 0.02 * exact,
                "p_w = {} at y = {y}, rho0 g (H - y) = {exact}",
                parts.p[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 10);
    // A uniform tangential flow u = 1 along the bottom.
    for fluid in [false, true] {
        let mut q = p.clone();
        if fluid {
            q.ext.walls.slip = sphm::scheme::keys::Slip::FreeSlip;
        }
        let mut moving = parts.clone();
        for i in 0..nrp {
            moving.v[i] = [1.0, 0.0];
        }
        sphm::beyond::ghost_part::ghost_part(
            &mut moving,
            &ia,
            &scene_walls::<2>(&q),
            &dummy_constants::<2>(&q),
        );
        let w = (nrp..moving.tnp())
            .find(|&i| {
                let [x, y] = moving.x[i];
                (0.5..1.5).contains(&x) && y < 0.0 && y > -0.05
            })
            .unwrap();
        let want = if fluid { 1.0 } else { -1.0 };
        assert!((moving.v[w][0] - want).abs() < 1e-9, "{:?}", moving.v[w]);
    }
}

#[test]
fn the_accurate_shock_tube_is_the_cubic_spline_with_closed_ends_in_the_literal_port() {
    let cfg = preset(Example::ShockTube, Profile::Accurate).unwrap();
    assert_eq!(cfg.sph.skf, sphm::parameters::Skf::CubicSpline);
    assert!(cfg.ext.sph.mirror_ends);
    // The engine has no mirror pass: the 1D tube steps in the literal port.
    let why = sphm::engine::fast::unsupported(&cfg.setup()).unwrap();
    assert!(why.contains("sph.mirror_ends"), "{why}");
    assert_eq!(cfg.engine, sphm::app::config::EngineChoice::Literal);
    let mut sim = Simulation::<1>::new(&cfg).unwrap();
    assert!(!sim.uses_engine());
    // h from the local spacing at t = 0: the dense side's h is a quarter of the sparse
    // side's.
    let (h0, h1) = (sim.parts.hsml[0], sim.parts.hsml[sim.parts.nrp - 1]);
    assert!((h1 / h0 - 4.0).abs() < 1e-12, "{h0} {h1}");
    sim.step().unwrap();
    // Images of the end particles within 2h of the walls.
    assert!(sim.parts.nvp > 0);
    // Without the switch the engine steps it.
    let sets = vec!["sph.mirror_ends=false".to_string()];
    let free = resolve("shock-tube", Some("accurate"), &sets, None).unwrap();
    assert!(sphm::engine::fast::unsupported(&free.setup()).is_none());
    // The other scenes have no ends to close.
    let e = err("shear-cavity", "accurate", &["sph.mirror_ends=true"]);
    assert!(e.contains("sph.mirror_ends = true is not allowed"), "{e}");
    let e = err("shock-tube", "accurate", &["sph.conductivity=-1"]);
    assert!(e.contains("sph.conductivity = -1 is not allowed"), "{e}");
}

#[test]
fn the_tank_resolution_decides_its_lattice_step_and_steps() {
    // geom.tank_rows = 40: dx halves, nrp x 4, dt halves, the same end time.
    let base = resolve("hydrostatic-tank", Some("accurate"), &[], None).unwrap();
    let sets = vec!["geom.tank_rows=40".to_string()];
    let fine = resolve("hydrostatic-tank", Some("accurate"), &sets, None).unwrap();
    assert_eq!(base.ext.geom.tank_rows, 20);
    assert_eq!(fine.geom.nrp, 4 * base.geom.nrp);
    assert_eq!(fine.tip.dt, 0.5 * base.tip.dt);
    assert_eq!(fine.sph.rr0, 0.5 * base.sph.rr0);
    let (t0, t1) = (
        base.tip.dt * base.tip.max_nts as f64,
        fine.tip.dt * fine.tip.max_nts as f64,
    );
    assert!((t0 - t1).abs() <= fine.tip.dt, "{t0} {t1}");
    let sim = Simulation::<2>::new(&fine).unwrap();
    assert_eq!(sim.parts.nrp, 80 * 40);
    // A key the user sets as well is theirs; the floating box's body keeps the spacing.
    let sets = vec!["geom.tank_rows=40".to_string(), "tip.dt=1e-4".to_string()];
    let mine = resolve("floating-box", Some("corrected"), &sets, Some(2)).unwrap();
    assert_eq!((mine.tip.dt, mine.tip.max_nts), (1e-4, 2));
    let mut sim = Simulation::<2>::new(&mine).unwrap();
    assert!(sim.parts.nrp < 80 * 40, "the box takes the fluid's place");
    sim.step().unwrap();
    // The dam's column follows geom.column_cells the same way.
    let sets = vec!["geom.column_cells=20".to_string()];
    let dam = resolve("dam-collapse", Some("accurate"), &sets, None).unwrap();
    assert_eq!(dam.geom.nrp, 20 * 40);
    // Too few rows, or rows where there is no tank: the key and what is allowed.
    let e = err("hydrostatic-tank-3d", "accurate", &["geom.tank_rows=3"]);
    assert!(
        e.contains("geom.tank_rows = 3 is not allowed") && e.contains("at least 4"),
        "{e}"
    );
    let e = err("shear-cavity", "accurate", &["geom.tank_rows=30"]);
    assert!(e.contains("geom.tank_rows = 30 is not allowed"), "{e}");
}

#[test]
fn density_diffusion_is_refused_where_it_has_no_meaning() {
    let e = err("shear-cavity", "accurate", &["sph.density_diffusion=0.1"]);
    assert!(
        e.contains("sph.density_diffusion = 0.1 is not allowed") && e.contains("sum_density"),
        "{e}"
    );
    let e = err(
        "hydrostatic-tank",
        "accurate",
        &["sph.density_diffusion=-0.1"],
    );
    assert!(
        e.contains("sph.density_diffusion = -0.1 is not allowed"),
        "{e}"
    );
    let e = err("hydrostatic-tank", "accurate", &["sph.shifting=-1"]);
    assert!(e.contains("sph.shifting = -1 is not allowed"), "{e}");
}

#[test]
fn density_diffusion_vanishes_at_rest_and_smooths_a_bump() {
    use sphm::beyond::density_diffusion::density_diffusion;
    let sets = vec!["sph.density_diffusion=0.1".to_string()];
    let cfg = resolve("hydrostatic-tank", Some("accurate"), &sets, None).unwrap();
    let p = cfg.setup();
    let mut parts = Simulation::<2>::new(&cfg).unwrap().parts;
    let kernel = sphm::single_step::smoothing_kernel(&p);
    let ia = sphm::direct_find::direct_find(&parts, &kernel, cfg.sph.max_nia).unwrap();
    let nrp = parts.nrp;
    // The tank at rest is hydrostatic: psi_ij = 0 for every pair, to round-off of the
    // equation of state and its inverse (rho ~ 1e3, B ~ 2e5).
    let mut d = vec![0.0; parts.tnp()];
    density_diffusion(&parts, &ia, 0.1, &p.water_eos(), p.gravity(), &mut d);
    let scale = 0.1 * parts.hsml[0] * cfg.flp.c_art_water * 1e3 / parts.hsml[0].powi(2);
    let worst = d[..nrp].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(worst < 1e-9 * scale, "{worst:e} against {scale:e}");
    assert!(d[nrp..].iter().all(|&x| x == 0.0), "fluid pairs only");
    // Without gravity: a denser particle loses density to its neighbours, and the
    // volume-weighted sum sum_i V_i D_i vanishes (each pair's two terms cancel).
    let mut q = p.clone();
    q.sph.gravity_force = false;
    parts.rho[..nrp].fill(1000.0);
    let bump = nrp / 2 + 10;
    parts.rho[bump] = 1001.0;
    let mut d = vec![0.0; parts.tnp()];
    density_diffusion(&parts, &ia, 0.1, &q.water_eos(), q.gravity(), &mut d);
    assert!(d[bump] < 0.0, "{}", d[bump]);
    let neighbours: Vec<usize> = (0..ia.niap())
        .filter(|&k| ia.i[k] == bump || ia.j[k] == bump)
        .map(|k| ia.i[k] + ia.j[k] - bump)
        .filter(|&n| n < nrp)
        .collect();
    assert!(neighbours.len() > 8);
    assert!(neighbours.iter().all(|&n| d[n] > 0.0));
    let volume_rate: f64 = (0..nrp).map(|i| parts.mass[i] / parts.rho[i] * d[i]).sum();
    assert!(volume_rate.abs() < 1e-12 * d[bump].abs(), "{volume_rate:e}");
}

#[test]
fn the_tank_s_pressure_rows_hold_its_lattice_and_the_initial_hydrostatic_state() {
    use sphm::app::validate_tank::pressure_rows;
    let cfg = resolve("hydrostatic-tank", Some("accurate"), &[], None).unwrap();
    let mut parts = Simulation::<2>::new(&cfg).unwrap().parts;
    // (The state holds rho; p follows from it at the first step.)
    for i in 0..parts.nrp {
        parts.p[i] = cfg.setup().water_eos().water(parts.rho[i]).0;
    }
    let rows = pressure_rows(&parts, &cfg.setup());
    assert_eq!(rows.len(), 20);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!((r.row, r.count), (k, 40));
        assert!((r.depth - (k as f64 + 0.5) * 0.05).abs() < 1e-12, "{r:?}");
        // The initial density is the equation of state's inverse of rho0 g (H - y).
        assert!(r.err_min.abs() < 1e-12 && r.err_max.abs() < 1e-12, "{r:?}");
    }
}

/// `flp.eta`, water's viscosity: SPHM's 1e-3 by default; under `accurate` the cavity's
/// time step follows from it (the viscous limit at Re = 1, the acoustic one at Re = 100)
/// unless the user sets tip.dt; other profiles keep their dt; bad values are refused.
#[test]
fn the_accurate_cavitys_time_step_follows_the_viscosity() {
    let step = |profile: &str, sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let c = resolve("shear-cavity", Some(profile), &sets, None).unwrap();
        (c.ext.flp.eta, c.tip.dt, c.tip.max_nts)
    };
    assert_eq!(step("accurate", &[]), (1e-3, 5e-5, 10000));
    assert_eq!(step("accurate", &["flp.eta=1e-5"]), (1e-5, 6.25e-4, 800));
    assert_eq!(step("accurate", &["flp.eta=1e-5", "tip.dt=1e-4"]).1, 1e-4);
    assert_eq!(step("accurate", &["geom.nrp=6400"]), (1e-3, 1.25e-5, 40000));
    assert_eq!(step("corrected", &["flp.eta=1e-5"]), (1e-5, 5e-5, 10000));
    assert_eq!(step("sphm", &[]).0, 1e-3);
    for bad in ["flp.eta=-1", "flp.eta=0", "flp.eta=nan"] {
        let e = err("shear-cavity", "accurate", &[bad]);
        assert!(
            e.contains("flp.eta = ") && e.contains("a finite number > 0"),
            "{e}"
        );
    }
}

/// flp.eta reaches the viscous force of both engines: a few steps of the corrected
/// cavity differ with eta, and the two engines agree on the new eta's run.
#[test]
fn the_viscosity_key_reaches_both_engines() {
    let run = |engine: &str, eta: &str| {
        let sets = vec![format!("engine=\"{engine}\""), format!("flp.eta={eta}")];
        let cfg = resolve("shear-cavity", Some("corrected"), &sets, Some(20)).unwrap();
        let mut sim = sphm::app::simulation::Simulation::<2>::new(&cfg).unwrap();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        sim.parts.v[..sim.parts.nrp].to_vec()
    };
    let (water, thin) = (run("fast", "1e-3"), run("fast", "1e-5"));
    assert_ne!(water, thin);
    let literal = run("literal", "1e-5");
    let worst = thin
        .iter()
        .zip(&literal)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "{worst}");
}

/// The accurate cavity's law that spreads the particles follows its time step: the
/// shifting where the viscous limit sets dt (Re = 1), the transport velocity where the
/// acoustic one does (Re = 100); a law the user sets stays, the other off; both at once
/// are refused by name.
#[test]
fn the_accurate_cavitys_particle_law_follows_its_time_step() {
    let law = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let c = resolve("shear-cavity", Some("accurate"), &sets, None).unwrap();
        c.validate().unwrap();
        (c.ext.sph.shifting, c.ext.sph.transport_velocity)
    };
    assert_eq!(law(&[]), (0.002, 0.0));
    assert_eq!(law(&["flp.eta=1e-5"]), (0.0, 1.0));
    assert_eq!(law(&["flp.eta=1e-5", "sph.shifting=0.003"]), (0.003, 0.0));
    assert_eq!(law(&["sph.transport_velocity=1"]), (0.0, 1.0));
    let e = err(
        "shear-cavity",
        "corrected",
        &["sph.shifting=0.002", "sph.transport_velocity=1"],
    );
    assert!(
        e.contains("sph.transport_velocity = 1 is not allowed") && e.contains("sph.shifting=0"),
        "{e}"
    );
    for bad in ["sph.transport_velocity=-1", "sph.transport_velocity=inf"] {
        let e = err("shear-cavity", "corrected", &[bad]);
        assert!(e.contains("sph.transport_velocity = "), "{e}");
    }
}
