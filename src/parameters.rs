//! Ports SPHM's parameter structs `geom`, `sph`, `tip`, `flp` as its parameter scripts
//! set them (`examples/shock_tube_parameters.m`, `shear_cavity_parameters.m`,
//! `dam_collapse_parameters.m`), which hold Liu & Liu's `param.inc`, plus `[quirks]`: each
//! behaviour in which SPHM, Liu & Liu and the corrected port differ, as one named switch.
//!
//! Every switch that SPHM writes as a numeric code is an enum here that keeps SPHM's code
//! in TOML (`skf = 4` is [`Skf::Quartic`]); an unknown code is an error that names the key,
//! the value and the allowed codes, never a default branch. The string switches of
//! `[quirks]` (`layout = "liu"`) are enums of the same kind.
//!
//! These are plain data: which values a run accepts together, the presets of the
//! profiles and the TOML text with its comments belong to the application
//! (`app::config`, `app::profiles`).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An enum whose variants are SPHM's numeric codes of one switch (or the names of a
/// `[quirks]` choice), with the description of each that errors and `sphm params` show.
macro_rules! coded_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $key:literal, $code:ty {
            $( $(#[$vmeta:meta])* $variant:ident = $value:expr => $what:literal, )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant, )+
        }

        impl $name {
            /// The configuration key of this switch.
            pub const KEY: &'static str = $key;
            /// Every value, in the order of their codes.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The code that SPHM (or `[quirks]`) writes for this value.
            pub fn code(self) -> $code {
                match self { $($name::$variant => $value,)+ }
            }

            /// What the value means, as errors and comments say it.
            pub fn describe(self) -> &'static str {
                match self { $($name::$variant => $what,)+ }
            }

            /// The value of a code, if it is one.
            pub fn from_code(code: &$code) -> Option<Self> {
                Self::ALL.iter().copied().find(|v| v.code() == *code)
            }

            /// The allowed codes with their meanings, e.g. `1 (cubic spline), 2 (Gauss)`.
            pub fn allowed() -> String {
                let each: Vec<String> = Self::ALL
                    .iter()
                    .map(|v| format!("{:?} ({})", v.code(), v.describe()))
                    .collect();
                each.join(", ")
            }
        }

        impl std::fmt::Display for $name {
            /// The code, as the configuration writes it.
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.code())
            }
        }

        impl Serialize for $name {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                self.code().serialize(s)
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let code = <$code>::deserialize(d)?;
                Self::from_code(&code).ok_or_else(|| {
                    serde::de::Error::custom(format!(
                        "{} = {:?} is not allowed: {}",
                        $key,
                        code,
                        Self::allowed()
                    ))
                })
            }
        }
    };
}

pub(crate) use coded_enum;

coded_enum! {
    /// The built-in example (SPHM's `sph.example`, whose numbers [`Example::number`] gives).
    pub enum Example: "example", String {
        /// The 1D Sod shock tube, paper Sec. 7.1 (SPHM example 1).
        ShockTube = "shock-tube".to_string() => "1D Sod shock tube",
        /// The 2D shear-driven cavity, paper Sec. 7.2 (SPHM example 2).
        ShearCavity = "shear-cavity".to_string() => "2D shear-driven cavity",
        /// SPHM's 2D dam collapse of a gas column, after Liu & Liu Example 4.6 (SPHM
        /// example 3; not in the paper, not in Liu & Liu's Fortran).
        DamCollapse = "dam-collapse".to_string() => "2D dam collapse",
        /// A 3D Taylor-Green vortex of artificial water in a free cube (no original has a
        /// 3D example).
        Box3d = "box-3d".to_string() => "3D Taylor-Green box",
        /// Water at rest in a closed 2D tank under gravity (no original has it).
        HydrostaticTank = "hydrostatic-tank".to_string() => "2D hydrostatic tank",
        /// The same tank in 3D.
        HydrostaticTank3d = "hydrostatic-tank-3d".to_string() => "3D hydrostatic tank",
        /// A square box floating in the 2D tank, released tilted (paper Sec. 8).
        FloatingBox = "floating-box".to_string() => "2D floating box",
        /// A cube floating in the 3D tank, released tilted (paper Sec. 8, Eq. (32) with
        /// the inertia tensor).
        FloatingBox3d = "floating-box-3d".to_string() => "3D floating box",
    }
}

impl Example {
    /// SPHM's `sph.example` (used in SPHM's result file names); the 3D box, which SPHM
    /// does not have, is 4.
    pub fn number(self) -> usize {
        match self {
            Example::ShockTube => 1,
            Example::ShearCavity => 2,
            Example::DamCollapse => 3,
            Example::Box3d => 4,
            Example::HydrostaticTank => 5,
            Example::HydrostaticTank3d => 6,
            Example::FloatingBox => 7,
            Example::FloatingBox3d => 8,
        }
    }

    /// `geom.dim` of the example.
    pub fn dim(self) -> usize {
        match self {
            Example::ShockTube => 1,
            Example::ShearCavity | Example::DamCollapse => 2,
            Example::Box3d | Example::HydrostaticTank3d | Example::FloatingBox3d => 3,
            Example::HydrostaticTank | Example::FloatingBox => 2,
        }
    }

    /// `flp.fluid_type` of the example (SPHM's `dam_collapse.m` sets 1, a gas).
    pub fn fluid_type(self) -> FluidType {
        match self {
            Example::ShockTube | Example::DamCollapse => FluidType::Gas,
            _ => FluidType::Water,
        }
    }
}

coded_enum! {
    /// `sph.skf`: the smoothing kernel (SPHM `kernel.m`, Liu & Liu `kernel.f`).
    pub enum Skf: "sph.skf", i64 {
        /// Cubic spline, Monaghan & Lattanzio (1985); support 2h.
        CubicSpline = 1 => "cubic spline",
        /// Gauss, Gingold & Monaghan (1981); support 3h.
        Gauss = 2 => "Gauss",
        /// Quintic spline, Morris (1997); support 3h.
        Quintic = 3 => "quintic",
        /// Quartic, Liu, Liu & Lam (2002); support 2h.
        Quartic = 4 => "quartic",
    }
}

coded_enum! {
    /// `sph.part_approx` (Liu & Liu `pa_sph`): the symmetrised pressure term of Eq. (23).
    pub enum PartApprox: "sph.part_approx", i64 {
        /// (p_i + p_j) / (rho_i rho_j): the paper's unnumbered second form (Sec. 4.2).
        SumOverProduct = 1 => "(p_i+p_j)/(rho_i rho_j)",
        /// p_i / rho_i^2 + p_j / rho_j^2: Eq. (23).
        SumOfRatios = 2 => "p_i/rho_i^2 + p_j/rho_j^2",
    }
}

coded_enum! {
    /// `sph.NNPS` (Liu & Liu `nnps`): the nearest-neighbour particle search.
    pub enum Nnps: "sph.NNPS", i64 {
        /// `direct_find`: every pair tested.
        Direct = 1 => "direct search",
        /// `link_list`: a cell linked list.
        LinkList = 2 => "cell linked list",
    }
}

coded_enum! {
    /// `sph.sle`: the smoothing-length evolution (paper Sec. 5.3).
    pub enum Sle: "sph.sle", i64 {
        /// h kept unchanged.
        Fixed = 0 => "fixed",
        /// h = sigma (m/rho)^(1/d).
        FromDensity = 1 => "h = sigma (m/rho)^(1/d)",
        /// dh/dt = h/d div v, Eq. (25).
        Evolved = 2 => "dh/dt = h/d div v",
    }
}

coded_enum! {
    /// `tip.ts_type`: the time step (paper Sec. 5.4.1).
    pub enum TsType: "tip.ts_type", i64 {
        /// `tip.dt` at every step.
        Fixed = 1 => "fixed",
        /// The CFL condition with the viscous and force terms of Monaghan (1989, 1992),
        /// the paper's [Mon89, Mon92]; Liu & Liu p. 142.
        Monaghan1992 = 2 => "Monaghan 1989, 1992",
        /// Monaghan & Kos (1999).
        MonaghanKos1999 = 3 => "Monaghan & Kos 1999",
    }
}

coded_enum! {
    /// `sph.boundary_force_approach`: the force of the virtual particles on the fluid
    /// (paper Secs. 6.2-6.3).
    pub enum BoundaryForceApproach: "sph.boundary_force_approach", i64 {
        /// Lennard-Jones repulsion, Monaghan (1994), Sec. 6.2.
        LennardJones = 1 => "Lennard-Jones",
        /// Normal force, Monaghan & Kos (1999), Sec. 6.3.2 choice 2.
        MonaghanKos1999 = 2 => "Monaghan & Kos 1999",
        /// Normal force, Monaghan (2003), Secs. 6.3.1-6.3.2 choice 1, Eqs. (26)-(28).
        Monaghan2003 = 3 => "Monaghan 2003",
        /// Radial force, Monaghan & Kajtar (2009), Sec. 6.3.4, Eqs. (29)-(30).
        Radial = 4 => "radial force, Monaghan & Kajtar 2009",
    }
}

coded_enum! {
    /// `quirks.boundary_force_form`: how options 2 and 3 of `sph.boundary_force_approach`
    /// read Eqs. (26)-(28).
    pub enum BoundaryForceForm: "quirks.boundary_force_form", String {
        /// SPHM's `external_force.m`: m_f/(m_f+m_b), along x_fb/r, c^2 = 3500, 0.66 for
        /// 2/3, P cut off at 3 dp.
        Sphm = "sphm".to_string() => "SPHM's external_force.m",
        /// The paper as printed: m_k/(m_a+m_k) B n_k, c_s of the fluid, 2/3, P and chi
        /// cut off at dp.
        Paper = "paper".to_string() => "Eqs. (26)-(28) as printed",
    }
}

// (coded_enum! derives no Default.)
#[allow(clippy::derivable_impls)]
impl Default for BoundaryForceForm {
    fn default() -> Self {
        BoundaryForceForm::Sphm
    }
}

coded_enum! {
    /// `geom.nsym` (Liu & Liu `nsym`): the symmetry of a 1D problem.
    pub enum Nsym: "geom.nsym", i64 {
        /// Planar: no symmetry terms.
        None = 0 => "none",
        /// Axial symmetry.
        Axial = 1 => "axial",
        /// Central symmetry.
        Central = 2 => "central",
    }
}

coded_enum! {
    /// `flp.fluid_type`: 1 ideal gas (`p_gas`), 2 artificial water (`p_art_water`).
    pub enum FluidType: "flp.fluid_type", i64 {
        /// Ideal gas, Eq. (19).
        Gas = 1 => "ideal gas",
        /// Artificial water, Morris (1997).
        Water = 2 => "water",
    }
}

coded_enum! {
    /// `quirks.layout`: the particle layout of the examples.
    pub enum Layout: "quirks.layout", String {
        /// SPHM's setup scripts.
        Sphm = "sphm".to_string() => "SPHM's setup scripts",
        /// Liu & Liu's `input.f` and `virt_part.f`.
        Liu = "liu".to_string() => "Liu & Liu's input.f and virt_part.f",
    }
}

coded_enum! {
    /// `quirks.art_heat_form`: the artificial-heat formula (paper Sec. 5.2).
    pub enum ArtHeatForm: "quirks.art_heat_form", String {
        /// SPHM's `artificial_heat.m`: q_i without m_j.
        Sphm = "sphm".to_string() => "SPHM's artificial_heat.m",
        /// Liu & Liu's `art_heat.f`: mu_i with m_j.
        Liu = "liu".to_string() => "Liu & Liu's art_heat.f",
    }
}

coded_enum! {
    /// `quirks.quintic_3d_norm`: the 3D quintic kernel's normalisation.
    pub enum QuinticNorm: "quirks.quintic_3d_norm", String {
        /// 3/(359 pi h^3), SPHM and Liu & Liu's book text: integrates to 360/359.
        Sphm = "sphm".to_string() => "3/(359 pi h^3)",
        /// 1/(120 pi h^3), Liu & Liu's `kernel.f`: integrates to 1.
        Liu = "liu".to_string() => "1/(120 pi h^3)",
    }
}

/// `geom.*`: dimension, size and symmetry of the problem.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Geom {
    /// `geom.dim`: dimension of the problem (fixed by the example).
    pub dim: usize,
    /// `geom.nsym` (Liu & Liu `nsym`): symmetry of a 1D problem.
    pub nsym: Nsym,
    /// `geom.nrp`: number of real particles. Fixed for the cavity (40 x 40) and the 3D box;
    /// the shock tube takes any multiple of 5 (4/5 of them on the dense side, spacings
    /// 4:1, h = 2 dx_right), so that it can be refined.
    pub nrp: usize,
    /// `geom.max_nrp` (Liu & Liu `maxn`): maximum number of real particles.
    pub max_nrp: usize,
    /// Liu & Liu `x_mingeom`: lower x limit of the allowed region (stability check).
    pub x_mingeom: f64,
    /// Liu & Liu `x_maxgeom`: upper x limit of the allowed region.
    pub x_maxgeom: f64,
    /// Liu & Liu `y_mingeom`.
    pub y_mingeom: f64,
    /// Liu & Liu `y_maxgeom`.
    pub y_maxgeom: f64,
    /// Liu & Liu `z_mingeom`.
    pub z_mingeom: f64,
    /// Liu & Liu `z_maxgeom`.
    pub z_maxgeom: f64,
}

/// `sph.*`: the SPH method and its switches.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct Sph {
    /// `sph.skf`: the smoothing kernel.
    pub skf: Skf,
    /// `sph.part_approx` (`pa_sph`): the pressure term's form.
    pub part_approx: PartApprox,
    /// `sph.NNPS` (`nnps`): the neighbour search.
    pub NNPS: Nnps,
    /// `sph.sle`: smoothing-length evolution.
    pub sle: Sle,
    /// sigma of `hsml_update` for `sle = 1` (SPHM 1.3, Liu & Liu `fac` 2.0).
    pub sle_sigma: f64,
    /// `sph.sum_density` (`summation_density`): summation density, else continuity equation.
    pub sum_density: bool,
    /// `sph.normalized_density` (`nor_density`): CSPM normalisation of the summation density.
    pub normalized_density: bool,
    /// `sph.avg_velocity` (`average_velocity`): XSPH velocity correction.
    pub avg_velocity: bool,
    /// epsilon of `avg_velocity` (XSPH factor, 0 <= epsilon <= 1).
    pub epsilon: f64,
    /// `sph.virtual_part`: use virtual (boundary) particles.
    pub virtual_part: bool,
    /// `sph.visc`: physical viscosity.
    pub visc: bool,
    /// `sph.ext_force` (`ex_force`): external forces (gravity, boundary force).
    pub ext_force: bool,
    /// `sph.gravity_force` (`self_gravity`): gravity in the last coordinate direction.
    pub gravity_force: bool,
    /// `sph.g`: gravitational acceleration (SPHM -9.81, Liu & Liu -9.8).
    pub g: f64,
    /// `sph.visc_artificial`: Monaghan artificial viscosity.
    pub visc_artificial: bool,
    /// `sph.alpha`: artificial-viscosity coefficient of the bulk (linear) term.
    pub alpha: f64,
    /// `sph.beta`: artificial-viscosity coefficient of the quadratic term.
    pub beta: f64,
    /// `sph.heat_artificial`: artificial heat conduction.
    pub heat_artificial: bool,
    /// alpha (Liu & Liu `g1`) of `artificial_heat`.
    pub heat_alpha: f64,
    /// beta (Liu & Liu `g2`) of `artificial_heat`.
    pub heat_beta: f64,
    /// `sph.boundary_force_approach`: the boundary force.
    pub boundary_force_approach: BoundaryForceApproach,
    /// `sph.rr0`: cut-off distance of the Lennard-Jones boundary force.
    pub rr0: f64,
    /// `sph.n_1`: repulsive exponent of the Lennard-Jones force.
    pub n_1: f64,
    /// `sph.n_2`: attractive exponent of the Lennard-Jones force.
    pub n_2: f64,
    /// `sph.dd`: strength of the Lennard-Jones force.
    pub dd: f64,
    /// `sph.max_nia` (`max_interaction`): maximum number of interacting pairs.
    pub max_nia: usize,
}

/// `tip.*`: time-integration parameters.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tip {
    /// `tip.nstart`: number of the step before the first step of this run.
    pub nstart: usize,
    /// `tip.ts_type`: the time step.
    pub ts_type: TsType,
    /// `tip.dt`: the time step (the first one when adaptive).
    pub dt: f64,
    /// `tip.max_nts` (`maxtimestep`): number of time steps.
    pub max_nts: usize,
}

/// `flp.*`: fluid properties.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Flp {
    /// `flp.fluid_type`: fixed by the example.
    pub fluid_type: FluidType,
    /// Ratio of specific heats of `p_gas`.
    pub gamma: f64,
    /// Sound speed of `p_art_water` (Morris 1997 form, p = c^2 rho).
    pub c_art_water: f64,
}

/// `[quirks]`: each behaviour in which SPHM, Liu & Liu and the corrected port differ
/// (README, "Where SPHM and Liu & Liu differ").
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Quirks {
    /// SPHM: `time_integration` integrates a local `dedt` that is never set, so `e` only
    /// changes through the `nsym` term. false integrates `tip.dedt`.
    pub frozen_energy: bool,
    /// SPHM: `single_step` does not return `sph`, so the smoothing lengths that
    /// `hsml_update` computes are used within the step and then dropped.
    pub discard_hsml_update: bool,
    /// SPHM: `continuity_density` sums `m_j (v_j - v_i) . dW_ij` (wrong sign); Liu & Liu
    /// and the corrected port sum `m_j (v_i - v_j) . dW_ij`.
    pub continuity_sign_flipped: bool,
    /// Particle layout of the examples (SPHM: 80 virtual particles per cavity side with a
    /// duplicate at (0, L) and none at (L, 0), shock-tube h = 2 dx; Liu & Liu:
    /// 81 + 81 + 79 + 79 virtual particles, h = 0.015 literal).
    pub layout: Layout,
    /// Artificial-heat formula (SPHM's q_i has no m_j and the wrong dimension; Liu & Liu's
    /// mu_i is dimensionally consistent).
    pub art_heat_form: ArtHeatForm,
    /// Both originals: the quintic kernel's gradient for R < 1 is written
    /// (-120 + 120 R - 50 R^2) x/h^2; the derivative of W is (-120 + 120 R^2 - 50 R^3) x/h^2.
    pub quintic_gradient_bug: bool,
    /// Both originals: `p_gas` returns c = sqrt((gamma-1) e), the isothermal sound speed;
    /// false gives the adiabatic c = sqrt(gamma p/rho) (paper Sec. 3.5.2, after Eq. (21)).
    pub isothermal_sound_speed: bool,
    /// Both originals add the XSPH correction (no dt factor) to the velocity itself:
    /// v = v_min + dt dvdt + avg_v. false moves the particles with v + avg_v and leaves
    /// the velocity (momentum) alone, as XSPH is defined (Monaghan 1989).
    pub xsph_into_velocity: bool,
    /// 3D quintic kernel normalisation.
    pub quintic_3d_norm: QuinticNorm,
    /// SPHM stops with an error where its code cannot run: adaptive time step without
    /// artificial viscosity and external force (undefined `max_phi_ij`,
    /// `magnitude_ext_dvdt`), boundary-force options 2 and 3 (undefined
    /// `geom.unit_normal`), artificial heat with virtual particles (size mismatch).
    pub sphm_errors: bool,
    /// SPHM's `external_force.m` for boundary options 2 and 3, or the paper's Eqs. (26)-(28).
    #[serde(default)]
    pub boundary_force_form: BoundaryForceForm,
}

/// SPHM's parameters of a run: everything the literal port's routines read. (The keys
/// of the methods that neither original has are [`crate::scheme::keys::Extensions`].)
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    pub example: Example,
    pub geom: Geom,
    pub sph: Sph,
    pub tip: Tip,
    pub flp: Flp,
    pub quirks: Quirks,
}

/// A parameter's value as an error message shows it: as Rust prints it, or in powers of
/// ten where that would run to many digits (|v| >= 1e16, or 0 < |v| < 1e-5).
pub fn value_text(v: f64) -> String {
    let a = v.abs();
    if a.is_finite() && (a >= 1e16 || (a != 0.0 && a < 1e-5)) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_in_messages_stay_short() {
        assert_eq!(value_text(1e308), "1e308");
        assert_eq!(value_text(-2.5e-9), "-2.5e-9");
        assert_eq!(value_text(0.05), "0.05");
        assert_eq!(value_text(-1.0), "-1");
        assert_eq!(value_text(0.0), "0");
        assert_eq!(value_text(f64::NAN), "NaN");
        assert_eq!(value_text(f64::INFINITY), "inf");
    }

    #[test]
    fn codes_round_trip_and_unknown_codes_are_named() {
        for &skf in Skf::ALL {
            assert_eq!(Skf::from_code(&skf.code()), Some(skf));
        }
        assert_eq!(Skf::from_code(&7), None);
        assert_eq!(
            Skf::allowed(),
            "1 (cubic spline), 2 (Gauss), 3 (quintic), 4 (quartic)"
        );
        assert_eq!(Layout::Liu.code(), "liu");
        assert_eq!(Layout::from_code(&"sphm".to_string()), Some(Layout::Sphm));
    }
}
