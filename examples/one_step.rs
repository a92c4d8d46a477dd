//! One step of SPHM's shock tube by hand, through the literal routines in the order of
//! SPHM's `single_step.m` and `time_integration.m` (SPHM paper Secs. 4-5.4), with SPHM's
//! own parameters (`shock_tube_parameters.m`, every quirk of SPHM's code on: the `sphm`
//! profile). It uses the port alone (no `sphm::app`).
//!
//! Run: `cargo run --release --example one_step`. It prints what each routine returns for
//! a few particles around the diaphragm, then checks that the step made by hand equals
//! the one `sphm::time_integration::time_step` makes.

use sphm::art_visc::art_visc;
use sphm::direct_find::direct_find;
use sphm::examples::shock_tube_parameters::shock_tube_parameters;
use sphm::input::input;
use sphm::internal_force::internal_force;
use sphm::single_step::smoothing_kernel;
use sphm::summation_density::summation_density;
use sphm::time_integration::{time_step, TimeState};
use sphm::viscosity::viscosity;

fn main() -> anyhow::Result<()> {
    // SPHM's shock tube (quartic kernel, summation density, artificial viscosity, a fixed
    // dt = 5e-3), as shock_tube_parameters.m sets it.
    let p = shock_tube_parameters();
    let mut geom = input::<1>(&p);
    let dt = p.tip.dt;
    let kernel = smoothing_kernel(&p);
    let show: Vec<usize> = (318..322).collect();

    // single_step.m, in its order. (sph.virtual_part is off for the tube.)
    // 1. The interacting pairs (Sec. 2.2): W_ab and dW_ab/dx_a (sph.NNPS = 1).
    let ia = direct_find(&geom, &kernel, p.sph.max_nia)?;
    println!(
        "direct_find: {} pairs among {} particles",
        ia.niap(),
        geom.tnp()
    );
    // 2. Summation density, Eq. (22).
    summation_density(&mut geom, &ia, &kernel, p.sph.normalized_density);
    // 3. Viscosity (zero for a gas), then the internal forces, Eqs. (23)-(24) and Sec. 4.4,
    //    which also set p and c from the equation of state, Eq. (19).
    let eta = viscosity(&geom);
    let int = internal_force(
        &mut geom,
        &eta,
        &ia,
        &p.sph,
        &p.flp,
        p.quirks.isothermal_sound_speed,
    );
    // 4. Artificial viscosity, Sec. 5.1. (No external force, fixed dt, h fixed, no
    //    artificial heat, no XSPH: the tube's switches.)
    let av = art_visc(&geom, &ia, p.sph.alpha, p.sph.beta);
    println!(
        "{:>4} {:>12} {:>12} {:>12} {:>12} {:>14} {:>14}",
        "i", "x", "rho", "p", "c", "dv/dt (int)", "dv/dt (art)"
    );
    for &i in &show {
        println!(
            "{:>4} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>14.6e} {:>14.6e}",
            i + 1,
            geom.x[i][0],
            geom.rho[i],
            geom.p[i],
            geom.c[i],
            int.dvdt[i][0],
            av.dvdt[i][0]
        );
    }
    // time_integration.m, step 1 of the leap-frog (Sec. 5.4): e, v half a step, x a full
    // step. SPHM integrates a local dedt that it never sets (quirks.frozen_energy): e
    // stays as it was.
    for i in 0..geom.nrp {
        let dvdt = int.dvdt[i][0] + av.dvdt[i][0];
        let dedt = if p.quirks.frozen_energy {
            0.0
        } else {
            int.dedt[i] + av.dedt[i]
        };
        geom.e[i] = (geom.e[i] + dt / 2.0 * dedt).max(0.0);
        geom.v[i][0] += dt / 2.0 * dvdt;
        geom.x[i][0] += dt * geom.v[i][0];
    }
    println!("after step 1 by hand:");
    for &i in &show {
        println!(
            "{:>4} x = {:.15}  v = {:.15e}  e = {:.15}",
            i + 1,
            geom.x[i][0],
            geom.v[i][0],
            geom.e[i]
        );
    }
    // The same step by the port's time loop.
    let mut lib = input::<1>(&p);
    let mut ts = TimeState::start(&p);
    time_step(&mut lib, &p, &mut ts)?;
    let same = (0..geom.nrp)
        .all(|i| lib.x[i] == geom.x[i] && lib.v[i] == geom.v[i] && lib.e[i] == geom.e[i]);
    println!(
        "time_integration::time_step gives {} numbers",
        if same { "the same" } else { "different" }
    );
    anyhow::ensure!(same, "the step by hand differs from time_step");
    Ok(())
}
