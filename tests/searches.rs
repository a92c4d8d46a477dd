//! The neighbour searches: the literal `link_list` (`sph.NNPS = 2` under the literal
//! engine) finds exactly `direct_find`'s pairs, in its order, with the same W and dW/dx,
//! whatever h does; `sph.NNPS` 3 is refused with its reason; a `sph.max_nia` overflow
//! names the limit and the pair in either search and in the fast engine. (The fast engine's
//! own search is held to the literal steps by `tests/engine.rs`.)

mod common;

use common::preset;
use sphm::app::config::Config;
use sphm::app::shock_error::l1_density_error;
use sphm::app::simulation::Simulation;
use sphm::direct_find::direct_find;
use sphm::link_list::link_list;
use sphm::parameters::Nnps;
use sphm::particles::Particles;
use sphm::single_step::smoothing_kernel;
use sphm::time_integration::{time_step, TimeState};

/// The pairs of both literal searches on `parts`: identical, bit for bit.
fn assert_same_pairs<const D: usize>(cfg: &Config, parts: &Particles<D>, what: &str) -> usize {
    let kernel = smoothing_kernel(&cfg.setup());
    let direct = direct_find(parts, &kernel, cfg.sph.max_nia).unwrap();
    let cells = link_list(parts, &kernel, cfg.sph.max_nia).unwrap();
    assert_eq!(direct.i, cells.i, "{what}: first particles");
    assert_eq!(direct.j, cells.j, "{what}: second particles");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&direct.w), bits(&cells.w), "{what}: W");
    assert_eq!(
        bits(direct.dwdx.as_flattened()),
        bits(cells.dwdx.as_flattened()),
        "{what}: dW/dx"
    );
    direct.niap()
}

/// `steps` literal steps of `cfg`, the pairs compared after each.
fn along_a_run<const D: usize>(cfg: &Config, steps: usize) {
    let p = cfg.setup();
    let mut geom = sphm::input::input::<D>(&p);
    let mut ts = TimeState::<D>::start(&p);
    let label = format!("{} {}", cfg.example, cfg.profile);
    assert!(assert_same_pairs(cfg, &geom, &format!("{label} initial")) > 0);
    for _ in 0..steps {
        time_step(&mut geom, &p, &mut ts).unwrap();
        assert_same_pairs(cfg, &geom, &format!("{label} step {}", ts.its));
    }
}

#[test]
fn link_list_finds_the_direct_pairs_in_every_example() {
    for profile in ["sphm", "liu", "corrected"] {
        along_a_run::<1>(&preset("shock-tube", profile).unwrap(), 40);
        along_a_run::<3>(&preset("box-3d", profile).unwrap(), 5);
    }
    // The cavity with its virtual particles (both layouts).
    for profile in ["sphm", "liu"] {
        along_a_run::<2>(&preset("shear-cavity", profile).unwrap(), 5);
    }
}

/// With h varying from particle to particle (`sle = 1` and `2`), cells sized by the
/// largest h and the pair test r_ij < kappa h_ij still give direct_find's pairs.
#[test]
fn link_list_finds_the_direct_pairs_with_varying_h() {
    for sle in ["sph.sle=1", "sph.sle=2"] {
        let cfg = preset("shock-tube", "corrected").unwrap().set(sle).unwrap();
        along_a_run::<1>(&cfg, 10);
    }
    // h spread by hand over a factor 4 in 2D and 3D.
    let cfg = preset("shear-cavity", "corrected").unwrap();
    let mut cavity = sphm::input::input::<2>(&cfg.setup());
    for (k, h) in cavity.hsml.iter_mut().enumerate() {
        *h *= 0.5 + 1.5 * ((k * 7919) % 97) as f64 / 97.0;
    }
    assert_same_pairs(&cfg, &cavity, "cavity, h spread");
    let cfg = preset("box-3d", "corrected").unwrap();
    let mut cube = sphm::input::input::<3>(&cfg.setup());
    for (k, h) in cube.hsml.iter_mut().enumerate() {
        *h *= 0.5 + 1.5 * ((k * 104_729) % 89) as f64 / 89.0;
    }
    assert_same_pairs(&cfg, &cube, "box, h spread");
}

#[test]
fn nnps_choices() {
    assert_eq!(
        preset("shock-tube", "corrected").unwrap().sph.NNPS,
        Nnps::LinkList
    );
    assert_eq!(
        preset("shear-cavity", "liu").unwrap().sph.NNPS,
        Nnps::Direct
    );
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
        let mut sim = Simulation::<1>::new(&preset("shock-tube", profile).unwrap()).unwrap();
        for _ in 0..40 {
            sim.step().unwrap();
        }
        let l1 = l1_density_error(&sim.parts, sim.time);
        // Three significant digits: the reference rounds to them.
        assert_eq!(
            format!("{l1:.2e}"),
            format!("{expected:.2e}"),
            "{profile}: L1 = {l1}"
        );
    }
}

/// One pair too many for `sph.max_nia`: both literal searches stop, naming the limit and
/// the particles; so does a run under the fast engine, at the same step.
#[test]
fn max_nia_overflow_is_named_by_every_search() {
    let cfg = preset("shear-cavity", "corrected").unwrap();
    let parts = sphm::input::input::<2>(&cfg.setup());
    let kernel = smoothing_kernel(&cfg.setup());
    let niap = direct_find(&parts, &kernel, cfg.sph.max_nia)
        .unwrap()
        .niap();
    for (name, found) in [
        (
            "direct_find",
            direct_find(&parts, &kernel, niap - 1).map(|_| ()),
        ),
        (
            "link_list",
            link_list(&parts, &kernel, niap - 1).map(|_| ()),
        ),
    ] {
        let e = found.expect_err("one pair too many").to_string();
        assert!(
            e.contains(&format!("more than sph.max_nia = {}", niap - 1)) && e.contains("particle"),
            "{name}: {e}"
        );
    }
    for engine in ["literal", "fast"] {
        let c = cfg
            .set(&format!("sph.max_nia={}", niap - 1))
            .unwrap()
            .set(&format!("engine=\"{engine}\""))
            .unwrap();
        let mut sim = Simulation::<2>::new(&c).unwrap();
        let e = format!("{:#}", sim.step().expect_err("one pair too many"));
        assert!(
            e.contains("at step 1") && e.contains("sph.max_nia"),
            "{engine}: {e}"
        );
    }
}
