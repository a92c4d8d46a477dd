//! Ports SPHM `examples/shock_tube_parameters.m`: the parameters with which SPHM runs its
//! shock tube (paper Sec. 7.1), every switch as SPHM sets it and every behaviour of
//! SPHM's code on (`[quirks]`): the `sphm` profile of the shock tube, built with the
//! port alone (`tests/guide.rs` holds it equal to `sphm params shock-tube --profile sphm`).
//!
//! Input: none. Output: [`Parameters`].

use crate::parameters::{
    ArtHeatForm, BoundaryForceApproach, BoundaryForceForm, Example, Flp, FluidType, Geom, Layout,
    Nnps, Nsym, Parameters, PartApprox, QuinticNorm, Quirks, Skf, Sle, Sph, Tip, TsType,
};

/// SPHM's `geom.max_nrp` (Liu & Liu `maxn`).
const MAX_NRP: usize = 12000;
/// SPHM's `sph.max_nia = 100 * geom.max_nrp`.
const MAX_NIA: usize = 100 * MAX_NRP;
/// Liu & Liu's allowed region, `x_mingeom = -10` .. `x_maxgeom = 10` in each direction.
const GEOM_LIMIT: f64 = 10.0;
/// SPHM's time step and number of steps of the shock tube.
const DT: f64 = 0.005;
const MAX_NTS: usize = 100;

/// The parameters of SPHM's shock tube (see the module doc).
pub fn shock_tube_parameters() -> Parameters {
    Parameters {
        example: Example::ShockTube,
        geom: Geom {
            dim: 1,
            nsym: Nsym::None,
            nrp: super::shock_tube::N_LEFT + super::shock_tube::N_RIGHT,
            max_nrp: MAX_NRP,
            x_mingeom: -GEOM_LIMIT,
            x_maxgeom: GEOM_LIMIT,
            y_mingeom: -GEOM_LIMIT,
            y_maxgeom: GEOM_LIMIT,
            z_mingeom: -GEOM_LIMIT,
            z_maxgeom: GEOM_LIMIT,
        },
        sph: Sph {
            skf: Skf::Quartic,
            part_approx: PartApprox::SumOfRatios,
            NNPS: Nnps::Direct,
            sle: Sle::Fixed,
            sle_sigma: 1.3,
            sum_density: true,
            normalized_density: false,
            avg_velocity: false,
            epsilon: 0.3,
            virtual_part: false,
            visc: false,
            ext_force: false,
            gravity_force: false,
            g: -9.81,
            visc_artificial: true,
            alpha: 1.0,
            beta: 1.0,
            heat_artificial: false,
            heat_alpha: 0.1,
            heat_beta: 1.0,
            boundary_force_approach: BoundaryForceApproach::LennardJones,
            rr0: 1.25e-5,
            n_1: 12.0,
            n_2: 4.0,
            dd: 1e-2,
            max_nia: MAX_NIA,
        },
        tip: Tip {
            nstart: 0,
            ts_type: TsType::Fixed,
            dt: DT,
            max_nts: MAX_NTS,
        },
        flp: Flp {
            fluid_type: FluidType::Gas,
            gamma: 1.4,
            c_art_water: 0.01,
        },
        quirks: Quirks {
            frozen_energy: true,
            discard_hsml_update: true,
            continuity_sign_flipped: true,
            layout: Layout::Sphm,
            art_heat_form: ArtHeatForm::Sphm,
            quintic_gradient_bug: true,
            isothermal_sound_speed: true,
            xsph_into_velocity: true,
            quintic_3d_norm: QuinticNorm::Sphm,
            sphm_errors: true,
            boundary_force_form: BoundaryForceForm::Sphm,
        },
    }
}
