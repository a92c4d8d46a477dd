//! Stage by stage: feed the state SPHM had after step 10 (shock tube) and step 20
//! (shear cavity) to each module, and compare each output with what SPHM's function
//! returned on the same input (`reference/sphm-octave/*/stages_step*/`), chained as
//! `single_step` chains them. Tolerance: max |port - ref| / max |ref| <= 1e-12 per column.
//!
//! The literal port's routines (the modules at the top of the crate) are the ones under
//! test. (The fast engine, whose passes are fused and not stage by stage, is held to the
//! literal steps by `tests/engine.rs`.)

#![allow(clippy::needless_range_loop)]

mod common;

use common::{preset, reference_dir, rel_max_diff, Table};
use sphm::app::config::Config;
use sphm::direct_find::{direct_find, Pairs};
use sphm::parameters::ArtHeatForm;
use sphm::particles::Particles;
use sphm::single_step::smoothing_kernel;
use std::collections::HashMap;
use std::path::Path;

/// The tolerance the issue states for the stage comparison.
const TOL: f64 = 1e-12;

fn assert_close(what: &str, port: &[f64], reference: &[f64]) {
    let d = rel_max_diff(port, reference);
    assert!(
        d <= TOL,
        "{what}: max|port - ref|/max|ref| = {d:e} > {TOL:e}"
    );
}

/// The stored state as particles (`nrp` real ones first).
fn load_state<const D: usize>(dir: &Path) -> Particles<D> {
    let t = Table::read(&dir.join("state.csv"));
    let ptype = t.col("type");
    let nrp = ptype.iter().filter(|&&v| v > 0.0).count();
    let tnp = t.rows.len();
    let mut p = Particles::<D>::zeros(nrp, tnp - nrp);
    let (xs, vs): (Vec<&str>, Vec<&str>) = match D {
        1 => (vec!["x"], vec!["v"]),
        _ => (vec!["x", "y"], vec!["vx", "vy"]),
    };
    for d in 0..D {
        let (x, v) = (t.col(xs[d]), t.col(vs[d]));
        for i in 0..tnp {
            p.x[i][d] = x[i];
            p.v[i][d] = v[i];
        }
    }
    let (rho, e, h, m) = (t.col("rho"), t.col("e"), t.col("hsml"), t.col("mass"));
    for i in 0..tnp {
        p.rho[i] = rho[i];
        p.e[i] = e[i];
        p.hsml[i] = h[i];
        p.mass[i] = m[i];
        p.part_type[i] = ptype[i] as i32;
    }
    p
}

fn cols(t: &Table, prefix: &str, dim: usize) -> Vec<Vec<f64>> {
    (1..=dim).map(|d| t.col(&format!("{prefix}{d}"))).collect()
}

fn component(flat: &[f64], dim: usize, d: usize) -> Vec<f64> {
    flat.iter().skip(d).step_by(dim).copied().collect()
}

/// What each stage returned, vectors flat `(tnp, D)`.
struct Stages {
    /// The particles whose internal-force and artificial-viscosity rates were computed
    /// (`None`: all; `Some(nrp)`: the real ones, the virtual ones' left zero).
    rates_of: Option<usize>,
    /// The pairs: (i, j) 0-based, W, dW/dx (D numbers a pair).
    pairs: Vec<(usize, usize, f64, Vec<f64>)>,
    rho: Vec<f64>,
    p: Vec<f64>,
    c: Vec<f64>,
    int_dedt: Vec<f64>,
    int_dvdt: Vec<f64>,
    av_dedt: Vec<f64>,
    av_dvdt: Vec<f64>,
    max_phi: f64,
    ext_dvdt: Vec<f64>,
    heat: Vec<f64>,
    avg_v: Vec<f64>,
}

/// Every stage of the literal port's `single_step`, on the stored state.
fn literal_stages<const D: usize>(cfg: &Config, dir: &Path) -> Stages {
    let params = cfg.setup();
    let kernel = smoothing_kernel(&params);
    let mut p = load_state::<D>(dir);
    let tnp = p.tnp();

    let ia: Pairs<D> = direct_find(&p, &kernel, cfg.sph.max_nia).unwrap();
    sphm::summation_density::summation_density(&mut p, &ia, &kernel, false);
    let rho = p.rho.clone();
    let eta = sphm::viscosity::viscosity(&p);
    let int = sphm::internal_force::internal_force(
        &mut p,
        &eta,
        &ia,
        &cfg.sph,
        &cfg.flp,
        cfg.quirks.isothermal_sound_speed,
    );
    let av = sphm::art_visc::art_visc(&p, &ia, cfg.sph.alpha, cfg.sph.beta);
    let ext = sphm::external_force::external_force(&p, &ia, &cfg.sph);
    // SPHM's artificial_heat.m (the reference calls it although the examples have it off).
    let heat = sphm::art_heat::art_heat(
        &p,
        &ia,
        cfg.sph.heat_alpha,
        cfg.sph.heat_beta,
        ArtHeatForm::Sphm,
    );
    let avg_v = sphm::av_vel::av_vel(&p, &ia, cfg.sph.epsilon);
    assert_eq!(heat.len(), tnp);
    Stages {
        rates_of: None,
        pairs: (0..ia.niap())
            .map(|k| (ia.i[k], ia.j[k], ia.w[k], ia.dwdx[k].to_vec()))
            .collect(),
        rho,
        p: p.p.clone(),
        c: p.c.clone(),
        int_dedt: int.dedt,
        int_dvdt: int.dvdt.as_flattened().to_vec(),
        av_dedt: av.dedt,
        av_dvdt: av.dvdt.as_flattened().to_vec(),
        max_phi: av.max_phi,
        ext_dvdt: ext.dvdt.as_flattened().to_vec(),
        heat,
        avg_v: avg_v.as_flattened().to_vec(),
    }
}

fn check_pairs<const D: usize>(what: &str, pairs: &[(usize, usize, f64, Vec<f64>)], dir: &Path) {
    let t = Table::read(&dir.join("pairs.csv"));
    let (ri, rj, rw) = (t.col("i"), t.col("j"), t.col("w"));
    let rdw: Vec<Vec<f64>> = match D {
        1 => vec![t.col("dwdx")],
        _ => vec![t.col("dwdx"), t.col("dwdy")],
    };
    assert_eq!(pairs.len(), ri.len(), "{what}: number of pairs");
    // Pairs as a set: (i, j) -> index in the port's list.
    let index: HashMap<(usize, usize), usize> = pairs
        .iter()
        .enumerate()
        .map(|(k, &(i, j, _, _))| ((i + 1, j + 1), k))
        .collect();
    let mut w = Vec::new();
    let mut dw = vec![Vec::new(); D];
    for r in 0..ri.len() {
        let key = (ri[r] as usize, rj[r] as usize);
        let k = *index
            .get(&key)
            .unwrap_or_else(|| panic!("{what}: SPHM pair {key:?} not found by the search"));
        w.push(pairs[k].2);
        for d in 0..D {
            dw[d].push(pairs[k].3[d]);
        }
    }
    assert_close(&format!("{what}: pairs: w"), &w, &rw);
    for d in 0..D {
        assert_close(&format!("{what}: pairs: dwdx{}", d + 1), &dw[d], &rdw[d]);
    }
}

/// A rate of every particle against SPHM's; with `Some(nrp)`, of the real particles,
/// the virtual ones' zero.
fn assert_rates(what: &str, rates_of: Option<usize>, port: &[f64], reference: &[f64]) {
    match rates_of {
        None => assert_close(what, port, reference),
        Some(nrp) => {
            assert_eq!(port.len(), reference.len(), "{what}: lengths differ");
            assert_close(what, &port[..nrp], &reference[..nrp]);
            assert!(
                port[nrp..].iter().all(|&v| v == 0.0),
                "{what}: a virtual particle's rate is not zero"
            );
        }
    }
}

/// Each stage's output against SPHM's.
fn check<const D: usize>(what: &str, cfg: &Config, s: &Stages, dir: &Path) {
    check_pairs::<D>(what, &s.pairs, dir);
    assert_close(
        &format!("{what}: summation_density"),
        &s.rho,
        &Table::read(&dir.join("rho.csv")).col("rho"),
    );

    let t = Table::read(&dir.join("internal_force.csv"));
    assert_close(&format!("{what}: internal_force: p"), &s.p, &t.col("p"));
    assert_close(&format!("{what}: internal_force: c"), &s.c, &t.col("c"));
    assert_rates(
        &format!("{what}: internal_force: dedt"),
        s.rates_of,
        &s.int_dedt,
        &t.col("dedt"),
    );
    for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
        assert_rates(
            &format!("{what}: internal_force: dvdt{}", d + 1),
            s.rates_of,
            &component(&s.int_dvdt, D, d),
            col,
        );
    }

    let t = Table::read(&dir.join("art_visc.csv"));
    assert_rates(
        &format!("{what}: art_visc: dedt"),
        s.rates_of,
        &s.av_dedt,
        &t.col("dedt"),
    );
    for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
        assert_rates(
            &format!("{what}: art_visc: dvdt{}", d + 1),
            s.rates_of,
            &component(&s.av_dvdt, D, d),
            col,
        );
    }
    let max_phi = Table::read(&dir.join("max_phi.csv")).col("max_phi")[0];
    assert_close(
        &format!("{what}: art_visc: max_phi"),
        &[s.max_phi],
        &[max_phi],
    );

    // (Only the cavity has external forces: the shock tube's reference has no file.)
    if cfg.sph.ext_force {
        let t = Table::read(&dir.join("external_force.csv"));
        for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
            assert_close(
                &format!("{what}: external_force: dvdt{}", d + 1),
                &component(&s.ext_dvdt, D, d),
                col,
            );
        }
    }

    assert_close(
        &format!("{what}: art_heat"),
        &s.heat,
        &Table::read(&dir.join("art_heat.csv")).col("dedt"),
    );

    let t = Table::read(&dir.join("av_vel.csv"));
    for (d, col) in cols(&t, "v", D).iter().enumerate() {
        assert_close(
            &format!("{what}: av_vel: v{}", d + 1),
            &component(&s.avg_v, D, d),
            col,
        );
    }
}

/// Every stage of `single_step` on the stored state, by the literal port.
fn stages<const D: usize>(cfg: &Config, folder: &str) {
    let dir = reference_dir().join(folder);
    check::<D>("literal", cfg, &literal_stages::<D>(cfg, &dir), &dir);
}

#[test]
fn shock_tube_stages_at_step_10_match_sphm() {
    let cfg = preset("shock-tube", "sphm").unwrap();
    stages::<1>(&cfg, "sphm-octave/shock_tube/stages_step10");
}

#[test]
fn shear_cavity_stages_at_step_20_match_sphm() {
    let cfg = preset("shear-cavity", "sphm").unwrap();
    stages::<2>(&cfg, "sphm-octave/shear_cavity/stages_step20");
}
