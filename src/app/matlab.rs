//! Ports no original routine: SPHM's parameter script of a configuration: `sphm params
//! CONFIG --format matlab`.
//!
//! SPHM reads its switches from `examples/shock_tube_parameters.m` or
//! `examples/shear_cavity_parameters.m`, scripts that assign the fields of its structs
//! `geom`, `sph`, `tip`, `flp` and `plt` (Driver_SPHM.m runs the one of `sph.example`).
//! [`parameter_script`] writes that script for any configuration of this program: every
//! switch as SPHM names it, so that a SPHM user puts it in place of the shipped one, runs
//! the same case in MATLAB or Octave, and checks it with `sphm compare RUN --mat`.
//!
//! What SPHM cannot be told, because its code fixes it (sigma of `sle = 1`, epsilon of
//! XSPH, the artificial-heat constants, gamma, the water's sound speed, the number of
//! shock-tube particles, the cell-list search, and every behaviour of `[quirks]` that
//! differs from SPHM's own), is listed at the top of the script and returned, so that
//! the command can warn: with such a configuration SPHM runs a different case.

use crate::app::config::Config;
use crate::app::output::fmt_f64;
use crate::examples::default_nrp;
use crate::parameters::{ArtHeatForm, Example, Layout, Nnps, QuinticNorm};
use anyhow::{bail, Result};
use std::fmt::Write as _;

/// The values SPHM's code fixes, as SPHM has them.
mod sphm_fixed {
    /// `hsml_update.m`: `sigma = 1.3`.
    pub const SLE_SIGMA: f64 = 1.3;
    /// `avg_velocity.m`: `epsilon = 0.3`.
    pub const EPSILON: f64 = 0.3;
    /// `artificial_heat.m`: `alpha = 0.1; beta = 1.0`.
    pub const HEAT_ALPHA: f64 = 0.1;
    pub const HEAT_BETA: f64 = 1.0;
    /// `p_gas.m`: `gamma = 1.4`.
    pub const GAMMA: f64 = 1.4;
    /// `p_art_water.m`: `flp.c = 0.01`.
    pub const C_ART_WATER: f64 = 0.01;
}

/// The file SPHM reads the parameters of `example` from.
pub fn script_name(example: Example) -> Result<&'static str> {
    Ok(match example {
        Example::ShockTube => "shock_tube_parameters.m",
        Example::ShearCavity => "shear_cavity_parameters.m",
        Example::DamCollapse => "dam_collapse_parameters.m",
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => {
            bail!("the example {example} has no SPHM counterpart: no parameter script can run it")
        }
        Example::Box3d => bail!(
            "the example box-3d has no SPHM counterpart (SPHM has no 3D example): no parameter \
             script can run it"
        ),
    })
}

/// SPHM's parameter script of `cfg`, and what SPHM cannot be told of it (each a sentence
/// naming the key, the value here and what SPHM does instead).
pub fn parameter_script(cfg: &Config) -> Result<(String, Vec<String>)> {
    let name = script_name(cfg.example)?;
    let (sph, tip, q) = (&cfg.sph, &cfg.tip, &cfg.quirks);
    let mut cannot = Vec::new();
    let mut fixed = |key: &str, value: f64, sphm: f64| {
        if value != sphm {
            cannot.push(format!(
                "{key} = {} here; SPHM's code fixes it at {}",
                fmt_f64(value),
                fmt_f64(sphm)
            ));
        }
    };
    fixed("sph.sle_sigma", sph.sle_sigma, sphm_fixed::SLE_SIGMA);
    fixed("sph.epsilon", sph.epsilon, sphm_fixed::EPSILON);
    fixed("sph.heat_alpha", sph.heat_alpha, sphm_fixed::HEAT_ALPHA);
    fixed("sph.heat_beta", sph.heat_beta, sphm_fixed::HEAT_BETA);
    fixed("flp.gamma", cfg.flp.gamma, sphm_fixed::GAMMA);
    fixed(
        "flp.c_art_water",
        cfg.flp.c_art_water,
        sphm_fixed::C_ART_WATER,
    );
    if cfg.geom.nrp != default_nrp(cfg.example) {
        cannot.push(format!(
            "geom.nrp = {} here; SPHM's {} makes {}",
            cfg.geom.nrp,
            match cfg.example {
                Example::ShockTube => "shock_tube.m",
                Example::DamCollapse => "dam_collapse.m",
                _ => "shear_cavity.m",
            },
            default_nrp(cfg.example)
        ));
    }
    if cfg.geom.nsym.code() != 0 {
        cannot.push(format!(
            "geom.nsym = {} here; SPHM's shock_tube.m sets geom.nsym = 0",
            cfg.geom.nsym
        ));
    }
    if sph.NNPS != Nnps::Direct {
        // Not a difference of the result: the cell list finds direct_find's pairs.
        cannot.push(format!(
            "sph.NNPS = {} here (the cell list, which finds the same pairs); SPHM has only the \
             direct search, written as sph.NNPS = 1",
            sph.NNPS
        ));
    }
    cannot.extend(crate::app::walled_profiles::beyond_sphm(cfg));
    let mut quirk = |key: &str, here: String, sphm: String| {
        if here != sphm {
            cannot.push(format!(
                "quirks.{key} = {here} here; SPHM's code behaves as {sphm}"
            ));
        }
    };
    quirk("frozen_energy", q.frozen_energy.to_string(), "true".into());
    quirk(
        "discard_hsml_update",
        q.discard_hsml_update.to_string(),
        "true".into(),
    );
    quirk(
        "continuity_sign_flipped",
        q.continuity_sign_flipped.to_string(),
        "true".into(),
    );
    quirk("layout", q.layout.code(), Layout::Sphm.code());
    quirk(
        "art_heat_form",
        q.art_heat_form.code(),
        ArtHeatForm::Sphm.code(),
    );
    quirk(
        "quintic_gradient_bug",
        q.quintic_gradient_bug.to_string(),
        "true".into(),
    );
    quirk(
        "isothermal_sound_speed",
        q.isothermal_sound_speed.to_string(),
        "true".into(),
    );
    quirk(
        "xsph_into_velocity",
        q.xsph_into_velocity.to_string(),
        "true".into(),
    );
    quirk(
        "quintic_3d_norm",
        q.quintic_3d_norm.code(),
        QuinticNorm::Sphm.code(),
    );
    quirk("sphm_errors", q.sphm_errors.to_string(), "true".into());

    let mut s = String::new();
    let _ = writeln!(
        s,
        "%==========================================================================\n\
         % {name}: SPHM's parameters of the configuration below, written by\n\
         % `sphm params ... --format matlab` (example {}, profile {}).\n\
         % Put it in place of SPHM's examples/{name}, set sph.example = {} in\n\
         % Driver_SPHM.m, run it, and check the result file with\n\
         %   sphm compare RUN --mat results/example_{}_max_nts_{}.mat\n\
         %==========================================================================",
        cfg.example,
        cfg.profile,
        cfg.example.number(),
        cfg.example.number(),
        tip.max_nts
    );
    if cannot.is_empty() {
        let _ = writeln!(s, "% SPHM runs exactly this configuration.");
    } else {
        let _ = writeln!(
            s,
            "% SPHM cannot be told the following; with them it runs a different case:"
        );
        for c in &cannot {
            let _ = writeln!(s, "%   {c}");
        }
    }
    let flag = |b: bool| if b { "true" } else { "false" };
    let num = |v: f64| fmt_f64(v);
    let lines: Vec<(String, String)> = vec![
        ("geom.dim".into(), cfg.geom.dim.to_string()),
        ("tip.nstart".into(), tip.nstart.to_string()),
        ("tip.ts_type".into(), tip.ts_type.to_string()),
        ("tip.dt".into(), num(tip.dt)),
        ("tip.max_nts".into(), tip.max_nts.to_string()),
        ("flp.fluid_type".into(), cfg.flp.fluid_type.to_string()),
        ("plt.real_time".into(), "false".into()),
        ("plt.type".into(), "1".into()),
        ("plt.velocity".into(), "false".into()),
        ("geom.max_nrp".into(), cfg.geom.max_nrp.to_string()),
        ("sph.part_approx".into(), sph.part_approx.to_string()),
        ("sph.NNPS".into(), "1".into()),
        ("sph.sle".into(), sph.sle.to_string()),
        ("sph.skf".into(), sph.skf.to_string()),
        ("sph.sum_density".into(), flag(sph.sum_density).into()),
        ("sph.avg_velocity".into(), flag(sph.avg_velocity).into()),
        ("sph.virtual_part".into(), flag(sph.virtual_part).into()),
        ("sph.visc".into(), flag(sph.visc).into()),
        ("sph.ext_force".into(), flag(sph.ext_force).into()),
        (
            "sph.visc_artificial".into(),
            flag(sph.visc_artificial).into(),
        ),
        (
            "sph.heat_artificial".into(),
            flag(sph.heat_artificial).into(),
        ),
        ("sph.gravity_force".into(), flag(sph.gravity_force).into()),
        ("sph.g".into(), num(sph.g)),
        (
            "sph.normalized_density".into(),
            flag(sph.normalized_density).into(),
        ),
        (
            "sph.boundary_force_approach".into(),
            sph.boundary_force_approach.to_string(),
        ),
        ("sph.max_nia".into(), sph.max_nia.to_string()),
        ("sph.verbose".into(), "0".into()),
        ("sph.alpha".into(), num(sph.alpha)),
        ("sph.beta".into(), num(sph.beta)),
        ("sph.rr0".into(), num(sph.rr0)),
        ("sph.n_1".into(), num(sph.n_1)),
        ("sph.n_2".into(), num(sph.n_2)),
        ("sph.dd".into(), num(sph.dd)),
    ];
    for (key, value) in lines {
        let _ = writeln!(s, "{key} = {value};");
    }
    Ok((s, cannot))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::config::Profile;
    use crate::app::profiles::preset;

    #[test]
    fn sphm_profile_is_exactly_sphm_and_corrected_says_what_differs() {
        let cfg = preset(Example::ShockTube, Profile::Sphm).unwrap();
        let (s, cannot) = parameter_script(&cfg).unwrap();
        assert!(cannot.is_empty(), "{cannot:?}");
        assert!(s.contains("sph.skf = 4;\n"), "{s}");
        assert!(s.contains("tip.max_nts = 100;\n"));
        let cfg = preset(Example::ShearCavity, Profile::Corrected).unwrap();
        let (_, cannot) = parameter_script(&cfg).unwrap();
        assert!(cannot.iter().any(|c| c.starts_with("quirks.frozen_energy")));
        assert!(cannot.iter().any(|c| c.starts_with("sph.NNPS = 2")));
        let cfg = preset(Example::Box3d, Profile::Sphm).unwrap();
        assert!(parameter_script(&cfg).is_err());
    }
}
