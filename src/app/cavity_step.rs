//! Ports no original routine: the accurate cavity's time step, from its viscosity,
//! sound speed and resolution.
//!
//! SPHM's cavity takes the paper's fixed dt = 5e-5 (Sec. 7.2)
//! for water's eta = 1e-3 at 40 x 40 particles, whatever the viscosity. Morris, Fox & Zhu
//! (1997, J. Comput. Phys. 136:214-226) bound the explicit step of a weakly
//! compressible viscous flow by the sound speed and by the viscous diffusion:
//!
//! ```text
//! dt = min(C_c h / c0, C_nu h^2 / nu),   nu = eta / rho0,
//! ```
//!
//! with C_c = 0.25 there and here. Their C_nu is 0.125; here it is 0.08, measured: at
//! Re = 1 (40^2, t = 0.5 s) 0.125 (dt = 7.8e-5) gives L2(v) 0.0155 of the lid speed
//! against 0.0097 at 0.08, which is the paper's dt = 5e-5 (docs/walls.md). At Re = 1 the
//! viscous limit decides, at Re = 100 (`flp.eta = 1e-5`) the acoustic one (6.25e-4).
//! Under `accurate` the cavity takes this dt and runs to [`CAVITY_T_END`]; a `tip.dt` or
//! `tip.max_nts` the user sets stays theirs.
//!
//! The law that keeps the particles evenly spread follows from the same limits: where
//! the acoustic limit sets dt (Re = 100), the transport velocity of Adami et al. (2013)
//! with p_b = [`TRANSPORT_PB`] rho0 c0^2 ([`crate::beyond::transport_velocity`]), whose
//! move scales as dt^2; where the viscous one does (Re = 1, dt 12.5 times smaller at
//! 40^2), that move is 150 times weaker and lets the lid drive the corner particle into
//! the wall (step ~850), so the shifting of Sun et al. (2017) stays (A = 0.002). Measured
//! at Re = 100 (docs/walls.md): A = 0.002 lets a particle through the left wall at
//! t = 7.5 s; the transport velocity at p_b = 0.5 rho0 c0^2 holds it.
//! Where the acoustic limit sets dt the cavity also takes the transport velocity's own
//! kernel, the quintic spline at h = dx (Morris 1997; its walls as many layers as the
//! support needs), without the kernel-gradient correction, as Adami et al.'s cavity:
//! measured at Re = 100 (docs/walls.md), the rms at Ghia's points over the run's last
//! 2 L/U falls from 0.024 / 0.021 (u / v; cubic, corrected, p_b = 0.5 rho0 c0^2) to
//! 0.012 / 0.013 (quintic, uncorrected, p_b = rho0 c0^2).
//! A `sph.shifting` or `sph.transport_velocity` the user sets stays theirs, the other off.
//!
//! Input: the configuration. Output: its `tip.dt`, `tip.max_nts` and the law.

use crate::app::config::{Config, Profile};
use crate::examples::shear_cavity::{RHO0, SIDE};
use crate::parameters::{Example, Skf};

/// C_c of the acoustic limit dt <= C_c h / c0 (Morris et al. 1997).
pub const ACOUSTIC_CFL: f64 = 0.25;
/// C_nu of the viscous limit dt <= C_nu h^2 / nu (measured, see the module doc).
pub const VISCOUS_CFL: f64 = 0.08;
/// p_b / (rho0 c0^2) of the accurate cavity's transport velocity, where the acoustic
/// limit sets dt: Adami et al.'s p_b = p0 with the quintic kernel (measured at Re = 100,
/// docs/walls.md; with the corrected cubic spline 0.5 / 1 / 2 / 3 gave rms
/// 0.014 / 0.014 / 0.034 / 0.027 in u at t = 10 L/U, 10 crossed the floor at step 96).
pub const TRANSPORT_PB: f64 = 1.0;
/// A of the accurate cavity's shifting where the viscous limit sets dt.
pub const SHIFTING_A: f64 = 0.002;
/// The accurate cavity's simulated time at Re = 1 (s): the paper's 10000 steps of 5e-5.
pub const CAVITY_T_END: f64 = 0.5;

/// The keys the accurate cavity's time step follows.
pub const FOLLOWED_KEYS: &[&str] = &["flp.eta", "flp.c_art_water", "geom.nrp", "sph.hsml_factor"];

/// Whether `cfg` is the accurate cavity, whose time step follows from its keys.
pub fn derives_step(cfg: &Config) -> bool {
    cfg.profile == Profile::Accurate && cfg.example == Example::ShearCavity
}

/// The time step of the module doc for the cavity of `cfg`.
pub fn cavity_dt(cfg: &Config) -> f64 {
    let p = cfg.setup();
    let n = crate::scene::walls::cavity_side(cfg.geom.nrp).max(1);
    let h = crate::scene::walls::h_over_dx(&p) * SIDE / n as f64;
    let nu = cfg.ext.flp.eta / RHO0;
    (ACOUSTIC_CFL * h / cfg.flp.c_art_water).min(VISCOUS_CFL * (h * h / nu))
}

/// Set `tip.dt` to [`cavity_dt`], `tip.max_nts` to the steps to `t_end`, and the law
/// that spreads the particles (the module doc).
pub fn set_cavity_step(cfg: &mut Config, t_end: f64) {
    let dt = cavity_dt(cfg);
    if dt.is_finite() && dt > 0.0 {
        cfg.tip.dt = dt;
        cfg.tip.max_nts = crate::scene::walls::count_of((t_end / dt).round());
        let p = cfg.setup();
        let n = crate::scene::walls::cavity_side(cfg.geom.nrp).max(1);
        let h = crate::scene::walls::h_over_dx(&p) * SIDE / n as f64;
        let acoustic = dt == ACOUSTIC_CFL * h / cfg.flp.c_art_water;
        (cfg.ext.sph.shifting, cfg.ext.sph.transport_velocity) = if acoustic {
            (0.0, TRANSPORT_PB)
        } else {
            (SHIFTING_A, 0.0)
        };
        // The transport velocity's kernel (the module doc); the shifting's stays the
        // corrected cubic spline of the Re = 1 measurements.
        (cfg.sph.skf, cfg.ext.sph.kernel_correction) = if acoustic {
            (Skf::Quintic, false)
        } else {
            (Skf::CubicSpline, true)
        };
    }
}

/// After the user's keys are put back: a law the user set alone stays, the other off.
pub fn keep_users_law(cfg: &mut Config, set: impl Fn(&str) -> bool) {
    match (set("sph.shifting"), set("sph.transport_velocity")) {
        (true, false) => cfg.ext.sph.transport_velocity = 0.0,
        (false, true) => cfg.ext.sph.shifting = 0.0,
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn re_1_keeps_the_papers_step_and_re_100_takes_the_acoustic_one() {
        let mut cfg =
            crate::app::profiles::preset(Example::ShearCavity, Profile::Accurate).expect("preset");
        assert_eq!(cavity_dt(&cfg), 5e-5);
        cfg.ext.flp.eta = 1e-5;
        assert_eq!(cavity_dt(&cfg), 0.25 * (SIDE / 40.0) / 0.01);
        set_cavity_step(&mut cfg, 10.0);
        assert_eq!(cfg.tip.max_nts, 16000);
        assert_eq!(
            (cfg.ext.sph.shifting, cfg.ext.sph.transport_velocity),
            (0.0, TRANSPORT_PB)
        );
        assert_eq!(
            (cfg.sph.skf, cfg.ext.sph.kernel_correction),
            (Skf::Quintic, false)
        );
        cfg.ext.flp.eta = 1e-3;
        set_cavity_step(&mut cfg, 0.5);
        assert_eq!(
            (cfg.ext.sph.shifting, cfg.ext.sph.transport_velocity),
            (SHIFTING_A, 0.0)
        );
        assert_eq!(
            (cfg.sph.skf, cfg.ext.sph.kernel_correction),
            (Skf::CubicSpline, true)
        );
    }
}
