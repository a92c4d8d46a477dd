//! Stage by stage: feed the state SPHM had after step 10 (shock tube) and step 20
//! (shear cavity) to each module, and compare each output with what SPHM's function
//! returned on the same input (`reference/sphm-octave/*/stages_step*/`), chained as
//! `single_step` chains them. Tolerance: max |port - ref| / max |ref| <= 1e-12 per column.

#![allow(clippy::needless_range_loop)]

mod common;

use common::{reference_dir, rel_max_diff, Table};
use sphm::art_heat::art_heat;
use sphm::art_visc::{art_visc, ArtVisc};
use sphm::direct_find::{direct_find, Pairs};
use sphm::external_force::{external_force, ExternalForce};
use sphm::internal_force::{internal_force, InternalForce};
use sphm::pair_loop::PairLoop;
use sphm::particles::Particles;
use sphm::profiles::preset;
use sphm::single_step::Method;
use sphm::summation_density::summation_density;
use sphm::velocity_divergence::velocity_divergence;
use sphm::viscosity::viscosity;
use sphm::{av_vel::av_vel, config::Config};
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
fn load_state<const D: usize>(dir: &Path) -> Particles {
    let t = Table::read(&dir.join("state.csv"));
    let ptype = t.col("type");
    let nrp = ptype.iter().filter(|&&v| v > 0.0).count();
    let tnp = t.rows.len();
    let mut p = Particles::zeros(D, nrp, tnp - nrp);
    let (xs, vs): (Vec<&str>, Vec<&str>) = match D {
        1 => (vec!["x"], vec!["v"]),
        _ => (vec!["x", "y"], vec!["vx", "vy"]),
    };
    for d in 0..D {
        let (x, v) = (t.col(xs[d]), t.col(vs[d]));
        for i in 0..tnp {
            p.x[[i, d]] = x[i];
            p.v[[i, d]] = v[i];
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

fn check_pairs<const D: usize>(pairs: &Pairs, dir: &Path) {
    let t = Table::read(&dir.join("pairs.csv"));
    let (ri, rj, rw) = (t.col("i"), t.col("j"), t.col("w"));
    let rdw: Vec<Vec<f64>> = match D {
        1 => vec![t.col("dwdx")],
        _ => vec![t.col("dwdx"), t.col("dwdy")],
    };
    assert_eq!(pairs.niap(), ri.len(), "number of pairs");
    // Pairs as a set: (i, j) -> index in the port's list.
    let index: HashMap<(usize, usize), usize> = (0..pairs.niap())
        .map(|k| ((pairs.i[k] as usize + 1, pairs.j[k] as usize + 1), k))
        .collect();
    let mut w = Vec::new();
    let mut dw = vec![Vec::new(); D];
    for r in 0..ri.len() {
        let key = (ri[r] as usize, rj[r] as usize);
        let k = *index
            .get(&key)
            .unwrap_or_else(|| panic!("SPHM pair {key:?} not found by direct_find"));
        w.push(pairs.w[k]);
        for d in 0..D {
            dw[d].push(pairs.dwdx[k * D + d]);
        }
    }
    assert_close("pairs: w", &w, &rw);
    for d in 0..D {
        assert_close(&format!("pairs: dwdx{}", d + 1), &dw[d], &rdw[d]);
    }
}

/// Every stage of `single_step` on the stored state.
fn stages<const D: usize>(cfg: &Config, folder: &str) {
    let dir = reference_dir().join(folder);
    let m = Method::new(cfg);
    let mut p = load_state::<D>(&dir);
    let tnp = p.tnp();

    let mut pairs = Pairs::default();
    direct_find::<D>(&p, &m.kernel, cfg.sph.max_nia, &mut pairs).unwrap();
    check_pairs::<D>(&pairs, &dir);

    let mut wi = Vec::new();
    summation_density::<D>(
        &mut p,
        &pairs,
        PairLoop::Sequential,
        &m.kernel,
        false,
        &mut wi,
    );
    assert_close(
        "summation_density",
        p.rho.as_slice().unwrap(),
        &Table::read(&dir.join("rho.csv")).col("rho"),
    );

    let mut eta = Vec::new();
    viscosity(&p, &mut eta);
    let mut int = InternalForce::default();
    internal_force::<D>(
        &mut p,
        &pairs,
        PairLoop::Sequential,
        &eta,
        cfg.sph.visc,
        cfg.sph.part_approx,
        &m.eos,
        &mut int,
    );
    let t = Table::read(&dir.join("internal_force.csv"));
    assert_close("internal_force: p", p.p.as_slice().unwrap(), &t.col("p"));
    assert_close("internal_force: c", p.c.as_slice().unwrap(), &t.col("c"));
    assert_close("internal_force: dedt", &int.dedt, &t.col("dedt"));
    for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
        assert_close(
            &format!("internal_force: dvdt{}", d + 1),
            &component(&int.dvdt, D, d),
            col,
        );
    }

    let mut av = ArtVisc::default();
    art_visc::<D>(
        &p,
        &pairs,
        PairLoop::Sequential,
        cfg.sph.alpha,
        cfg.sph.beta,
        true,
        &mut av,
    );
    let t = Table::read(&dir.join("art_visc.csv"));
    assert_close("art_visc: dedt", &av.dedt, &t.col("dedt"));
    for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
        assert_close(
            &format!("art_visc: dvdt{}", d + 1),
            &component(&av.dvdt, D, d),
            col,
        );
    }
    let max_phi = Table::read(&dir.join("max_phi.csv")).col("max_phi")[0];
    assert_close("art_visc: max_phi", &[av.max_phi], &[max_phi]);

    if dir.join("external_force.csv").exists() {
        let mut ext = ExternalForce::default();
        external_force::<D>(
            &p,
            &pairs,
            PairLoop::Sequential,
            None,
            None,
            &m.boundary,
            &mut ext,
        );
        let t = Table::read(&dir.join("external_force.csv"));
        for (d, col) in cols(&t, "dvdt", D).iter().enumerate() {
            assert_close(
                &format!("external_force: dvdt{}", d + 1),
                &component(&ext.dvdt, D, d),
                col,
            );
        }
    }

    let mut div_v = Vec::new();
    velocity_divergence::<D>(&p, &pairs, PairLoop::Sequential, &mut div_v);
    let mut heat = Vec::new();
    art_heat::<D>(
        &p,
        &pairs,
        PairLoop::Sequential,
        &div_v,
        cfg.sph.heat_alpha,
        cfg.sph.heat_beta,
        false,
        &mut heat,
    );
    assert_close(
        "art_heat",
        &heat,
        &Table::read(&dir.join("art_heat.csv")).col("dedt"),
    );

    let mut avg_v = Vec::new();
    av_vel::<D>(
        &p,
        &pairs,
        PairLoop::Sequential,
        cfg.sph.epsilon,
        &mut avg_v,
    );
    let t = Table::read(&dir.join("av_vel.csv"));
    for (d, col) in cols(&t, "v", D).iter().enumerate() {
        assert_close(
            &format!("av_vel: v{}", d + 1),
            &component(&avg_v, D, d),
            col,
        );
    }
    assert_eq!(heat.len(), tnp);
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
