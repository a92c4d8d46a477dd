//! Ports no original routine: the four profiles: complete presets of every key of
//! [`Config`] for each example.
//!
//! - `sphm`: SPHM as published (commit 61edf3c): the values of
//!   `shock_tube_parameters.m` / `shear_cavity_parameters.m` / `dam_collapse_parameters.m`
//!   and every SPHM quirk on.
//! - `liu`: Liu & Liu's Fortran as printed: `param.inc` as set for each example in the
//!   book, the Fortran particle layouts, energy integrated, `fac = 2.0` in `h_upgrade`.
//!   The Fortran has no dam collapse: `liu` refuses it.
//! - `corrected` (the default): SPHM's example parameters with every SPHM bug fixed, and
//!   where SPHM's code and its paper disagree, the paper (the cavity at a fixed
//!   dt = 5e-5 for 10000 steps; the shock tube to t = 0.2). Its dam collapse, and the
//!   `accurate` one, is the classical water column in a tank
//!   ([`crate::app::walled_profiles`]) in place of SPHM's gas column.
//!
//! - `accurate`: the corrected profile with dummy walls and the methods that make the
//!   walled scenes accurate ([`crate::app::walled_profiles`]).
//!
//! Profiles differ only through values; no code asks which profile it runs.

use crate::app::config::{Config, EngineChoice, Profile};
use crate::examples::shock_tube_parameters::shock_tube_parameters;
use crate::parameters::{
    ArtHeatForm, BoundaryForceForm, Example, Flp, Geom, Layout, Nnps, Nsym, QuinticNorm, Quirks,
    Skf, Sle, Sph, Tip, TsType,
};
use anyhow::{anyhow, Result};

/// Liu & Liu's `maxn` and SPHM's `geom.max_nrp`.
const MAX_NRP: usize = 12000;
pub use crate::app::walled_profiles::PAIRS_PER_PARTICLE;

/// Liu & Liu's `x_maxgeom = 10.e0` (and the other five limits, up to sign).
const GEOM_LIMIT: f64 = 10.0;

/// The dam collapse's allowed region, +-10 km each way (no original has one for it; its
/// column is 25 m and the floor 75 m, so Liu & Liu's +-10 m would stop it at once). The
/// scene's own checks (`app::scene`) bound where a particle may be far more tightly;
/// this only catches what has left every scale of the problem.
const DAM_GEOM_LIMIT: f64 = 1.0e4;

/// The profile used when none is given.
pub const DEFAULT_PROFILE: Profile = Profile::Corrected;

/// The `--set` overrides that repair, on top of `--profile sphm`, each SPHM quirk its gas
/// column (the dam collapse) meets: the energy integrated, the updated smoothing length
/// kept, each wall particle once, the adiabatic sound speed, XSPH moving the particles
/// only, the quintic's true gradient (README's quirks table, rows 1, 2, 20, 9, 10, 8).
pub const SPHM_GAS_REPAIRED: &[&str] = &[
    "quirks.frozen_energy=false",
    "quirks.discard_hsml_update=false",
    "quirks.layout=\"liu\"",
    "quirks.isothermal_sound_speed=false",
    "quirks.xsph_into_velocity=false",
    "quirks.quintic_gradient_bug=false",
];

/// The switches every profile starts from: SPHM's shock tube's
/// ([`shock_tube_parameters`]), each example then setting its own (the shock tube its
/// kernel); the cubic spline is the other examples' kernel.
fn base_sph() -> Sph {
    Sph {
        skf: Skf::CubicSpline,
        ..shock_tube_parameters().sph
    }
}

fn quirks(profile: Profile) -> Quirks {
    let sphm = profile == Profile::Sphm;
    // Behaviours that both originals share and only the corrected profile repairs.
    let original = matches!(profile, Profile::Sphm | Profile::Liu);
    let (layout, art_heat_form, quintic_3d_norm) = if sphm {
        (Layout::Sphm, ArtHeatForm::Sphm, QuinticNorm::Sphm)
    } else {
        (Layout::Liu, ArtHeatForm::Liu, QuinticNorm::Liu)
    };
    Quirks {
        frozen_energy: sphm,
        discard_hsml_update: sphm,
        continuity_sign_flipped: sphm,
        layout,
        art_heat_form,
        quintic_gradient_bug: original,
        isothermal_sound_speed: original,
        xsph_into_velocity: original,
        quintic_3d_norm,
        sphm_errors: sphm,
        boundary_force_form: if sphm {
            BoundaryForceForm::Sphm
        } else {
            BoundaryForceForm::Paper
        },
    }
}

/// The profiles a command was asked for, or all three when none was named.
pub fn profiles_or_all(asked: &[String]) -> Result<Vec<Profile>> {
    if asked.is_empty() {
        Ok(Profile::ALL.to_vec())
    } else {
        asked.iter().map(|p| profile(p)).collect()
    }
}

/// The profile named `name` (an error names the allowed ones).
pub fn profile(name: &str) -> Result<Profile> {
    Profile::from_code(&name.to_string()).ok_or_else(|| {
        anyhow!(
            "profile {name:?} is not allowed: one of {}",
            Profile::allowed()
        )
    })
}

/// The example named `name` (an error names the allowed ones).
pub fn example(name: &str) -> Result<Example> {
    Example::from_code(&name.to_string()).ok_or_else(|| {
        anyhow!(
            "example {name:?} is not allowed: one of {}",
            Example::allowed()
        )
    })
}

/// The complete preset of `example` under `profile`.
pub fn preset(example: Example, profile: Profile) -> Result<Config> {
    let liu = profile == Profile::Liu;
    if liu && example == Example::DamCollapse {
        return Err(anyhow!(
            "profile liu has no example dam-collapse: Liu & Liu's Fortran has no dam collapse \
             (only the book's Example 4.6, which SPHM's example 3 follows); allowed: --profile \
             sphm or corrected"
        ));
    }
    let mut sph = base_sph();
    if matches!(profile, Profile::Corrected | Profile::Accurate) {
        // The cell linked list and parallel sums; sphm and liu keep the direct search
        // and the originals' order of every sum.
        sph.NNPS = Nnps::LinkList;
    }
    if liu {
        // Liu & Liu: h_upgrade's fac and ext_force's -9.8.
        sph.sle_sigma = 2.0;
        sph.g = -9.8;
    }
    let flp = Flp {
        fluid_type: example.fluid_type(),
        gamma: 1.4,
        c_art_water: 0.01,
    };
    // param.inc's allowed region, x_mingeom = -10 .. x_maxgeom = 10 in each direction.
    let limit = if example == Example::DamCollapse {
        DAM_GEOM_LIMIT
    } else {
        GEOM_LIMIT
    };
    let geom = Geom {
        dim: example.dim(),
        nsym: Nsym::None,
        nrp: crate::examples::default_nrp(example),
        max_nrp: MAX_NRP,
        x_mingeom: -limit,
        x_maxgeom: limit,
        y_mingeom: -limit,
        y_maxgeom: limit,
        z_mingeom: -limit,
        z_maxgeom: limit,
    };
    let tip = match example {
        Example::ShockTube => {
            // shock_tube_parameters.m: quartic kernel; param.inc for the book's shock tube:
            // cubic spline. Everything else as base_sph (artificial viscosity on).
            sph.skf = if liu { Skf::CubicSpline } else { Skf::Quartic };
            Tip {
                nstart: 0,
                ts_type: TsType::Fixed,
                dt: 5e-3,
                // SPHM ships max_nts = 100 (t = 0.5); the paper and Liu & Liu stop at
                // t = 0.2.
                max_nts: if profile == Profile::Sphm { 100 } else { 40 },
            }
        }
        Example::ShearCavity => {
            sph.skf = Skf::CubicSpline;
            sph.virtual_part = true;
            sph.visc = true;
            sph.ext_force = true;
            if liu {
                // param.inc as shipped for the cavity.
                sph.normalized_density = true;
                sph.avg_velocity = true;
                sph.visc_artificial = false;
            }
            Tip {
                nstart: 0,
                // SPHM's code: adaptive (first step already 5.8e-4); its paper and
                // Liu & Liu: fixed dt = 5e-5.
                ts_type: if profile == Profile::Sphm {
                    TsType::Monaghan1992
                } else {
                    TsType::Fixed
                },
                dt: 5e-5,
                max_nts: 10000,
            }
        }
        Example::DamCollapse => {
            // (sphm; the other profiles' water column: walled_profiles::adjust.)
            // dam_collapse_parameters.m: quartic kernel, h = 1.3 (m/rho)^(1/2), CSPM
            // density, XSPH, virtual particles, (gas: zero) viscosity, gravity and the
            // Lennard-Jones boundary force, artificial viscosity; fixed dt = 1e-3 for
            // 10000 steps. (Its `hsml_factor = 1.5` is read by nothing.)
            sph.skf = Skf::Quartic;
            sph.sle = Sle::FromDensity;
            sph.normalized_density = true;
            sph.avg_velocity = true;
            sph.virtual_part = true;
            sph.visc = true;
            sph.ext_force = true;
            sph.gravity_force = true;
            Tip {
                nstart: 0,
                ts_type: TsType::Fixed,
                dt: 1e-3,
                max_nts: 10000,
            }
        }
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => crate::app::walled_profiles::tank_tip(&mut sph),
        Example::Box3d => {
            // A 3D smoke case that no original ships: a viscous Taylor-Green vortex of
            // artificial water in a free cube, quintic kernel.
            sph.skf = Skf::Quintic;
            sph.visc = true;
            Tip {
                nstart: 0,
                ts_type: TsType::Fixed,
                dt: 5e-4,
                max_nts: 20,
            }
        }
    };
    // The literal port for the originals' profiles, the fast engine for the others.
    let engine = match profile {
        Profile::Sphm | Profile::Liu => EngineChoice::Literal,
        _ => EngineChoice::Fast,
    };
    let mut cfg = Config {
        example,
        profile,
        engine,
        geom,
        sph,
        tip,
        flp,
        quirks: quirks(profile),
        ext: Default::default(),
    };
    crate::app::walled_profiles::adjust(&mut cfg);
    cfg.validate()?;
    Ok(cfg)
}
