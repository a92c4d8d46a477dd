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
//! Input: the configuration. Output: its `tip.dt` and `tip.max_nts`.

use crate::app::config::{Config, Profile};
use crate::examples::shear_cavity::{RHO0, SIDE};
use crate::parameters::Example;

/// C_c of the acoustic limit dt <= C_c h / c0 (Morris et al. 1997).
pub const ACOUSTIC_CFL: f64 = 0.25;
/// C_nu of the viscous limit dt <= C_nu h^2 / nu (measured, see the module doc).
pub const VISCOUS_CFL: f64 = 0.08;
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

/// Set `tip.dt` to [`cavity_dt`] and `tip.max_nts` to the steps to `t_end`.
pub fn set_cavity_step(cfg: &mut Config, t_end: f64) {
    let dt = cavity_dt(cfg);
    if dt.is_finite() && dt > 0.0 {
        cfg.tip.dt = dt;
        cfg.tip.max_nts = crate::scene::walls::count_of((t_end / dt).round());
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
    }
}
