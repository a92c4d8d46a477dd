//! Ports no original routine: the keys of the methods that neither SPHM nor Liu & Liu
//! has, and the configuration of a run that composes them with SPHM's parameters.
//!
//! A run's configuration is [`Setup`]: SPHM's [`Parameters`] (`geom`, `sph`, `tip`, `flp`,
//! `[quirks]`, what the literal port reads) and the [`Extensions`] of this layer:
//!
//! - the scenes' sizes (`geom.column_*`, `geom.tank_*`: [`SceneGeom`]);
//! - the methods from the wider literature (`sph.visc_form`, `sph.shifting`,
//!   `sph.kernel_correction`, `sph.density_diffusion`, `sph.hsml_factor`,
//!   `sph.mirror_ends`, `sph.conductivity`: [`SphExt`];
//!   `flp.eos`, `flp.tait_gamma`, `flp.p_background`: [`FlpExt`]);
//! - the wall model (`[walls]`: [`WallParams`]) and the floating bodies (`[[body]]`:
//!   [`BodySpec`]).
//!
//! The TOML keys are those of SPHM's groups they sit in (`geom.tank_rows`, `sph.shifting`,
//! `flp.eos`), as they always were (`crate::app::config_file`); every value here at its
//! default is a run of the originals' methods alone.
//!
//! Input: the keys. Output: the configuration of a run.

pub use crate::beyond::tait::Eos;
use crate::beyond::tait::WaterEos;
use crate::paper::body::BodySpec;
use crate::parameters::{coded_enum, Parameters};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

coded_enum! {
    /// `walls.model`: how a scene's walls act on the fluid.
    pub enum WallModel: "walls.model", i64 {
        /// One layer of virtual particles on each wall (Sec. 6.1, type I), in the SPH
        /// sums as the originals have them, with the force of
        /// `sph.boundary_force_approach` (Secs. 6.2-6.3).
        VirtualForce = 1 => "virtual particles and sph.boundary_force_approach",
        /// Dummy particles filling each wall to the kernel's support, pressure
        /// extrapolated from the fluid and velocity mirrored (Adami, Hu & Adams 2012).
        Dummy = 2 => "dummy (ghost) particles, Adami, Hu & Adams 2012",
    }
}

coded_enum! {
    /// `walls.slip`: the velocity the dummy particles take (Adami et al. 2012, Sec. 2.3).
    pub enum Slip: "walls.slip", i64 {
        /// v_w = 2 v_wall - v~_w: the fluid velocity reflected through the wall's.
        NoSlip = 1 => "no-slip",
        /// Only the normal component reflected: no shear at the wall.
        FreeSlip = 2 => "free-slip",
    }
}

/// `[walls]`: the wall model of a scene and its parameters.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct WallParams {
    /// `walls.model`.
    pub model: WallModel,
    /// `walls.slip` (dummy particles only).
    pub slip: Slip,
    /// `walls.layers`: layers of dummy particles; 0 takes the fewest that cover the
    /// kernel's support kappa h.
    pub layers: usize,
    /// `walls.spacing`: spacing of the wall particles in fluid spacings Delta x; 0 takes
    /// the model's own: 1/2 for virtual particles (Delta p / Delta x, Sec. 6.3.2
    /// footnote), 1 for dummy particles (the fluid's lattice continued). The shear
    /// cavity's virtual particles keep the originals' 1/2.
    pub spacing: f64,
    /// `walls.K`: K of the radial force, Eq. (29) (m^2/s^2); 0 takes K = g D of the
    /// scene (D the water depth, Sec. 6.3.4), or 0.01 c^2 without gravity (Monaghan &
    /// Kajtar 2009, Sec. 4).
    pub K: f64,
}

impl Default for WallParams {
    /// The originals' walls: virtual particles with a force.
    fn default() -> Self {
        WallParams {
            model: WallModel::VirtualForce,
            slip: Slip::NoSlip,
            layers: 0,
            spacing: 0.0,
            K: 0.0,
        }
    }
}

coded_enum! {
    /// `sph.visc_form`: the viscous term of the momentum equation.
    pub enum ViscForm: "sph.visc_form", i64 {
        /// 2 sum m_j (eta_i D'_i/rho_i^2 + eta_j D'_j/rho_j^2) . dW, Eqs. (23)-(24).
        Deviator = 1 => "Eqs. (23)-(24), the deviator D'",
        /// sum m_j (eta_i + eta_j) x_ij . dW_ij / (rho_i rho_j (r^2 + 0.01 h^2)) v_ij:
        /// Morris, Fox & Zhu (1997), Eq. (8).
        Morris = 2 => "Morris, Fox & Zhu 1997",
    }
}

// (coded_enum! derives no Default.)
#[allow(clippy::derivable_impls)]
impl Default for ViscForm {
    fn default() -> Self {
        ViscForm::Deviator
    }
}

/// The scenes' sizes, keys of `[geom]`: the dam collapse's water column and the tanks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneGeom {
    /// `geom.column_width`: width a of the dam collapse's water column (m), at the tank's
    /// left wall ([`crate::scene::walls`]); 0 (every other example, and the `sphm` profile) is
    /// SPHM's gas column of `dam_collapse.m`.
    pub column_width: f64,
    /// `geom.column_height`: height of the water column (m; 2a: Martin & Moyce's n^2 = 2).
    pub column_height: f64,
    /// `geom.tank_width`: width of the dam collapse's tank (m).
    pub tank_width: f64,
    /// `geom.tank_height`: height of the tank's lid above its floor (m).
    pub tank_height: f64,
    /// `geom.column_cells`: fluid particles across the column's width (the resolution:
    /// dx = column_width / column_cells; `geom.nrp` is then n x round(n H/a)).
    pub column_cells: usize,
    /// `geom.tank_rows`: fluid rows of the hydrostatic tank and the floating box's tank
    /// (the resolution: dx = H / tank_rows; 0 for every other example).
    pub tank_rows: usize,
}

/// The methods of the wider literature, keys of `[sph]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SphExt {
    /// `sph.visc_form`: the viscous term (with `sph.visc`).
    pub visc_form: ViscForm,
    /// `sph.shifting`: A of the particle shifting of Sun et al. (2017); 0 off.
    pub shifting: f64,
    /// `sph.transport_velocity`: the background pressure of the transport velocity of
    /// Adami et al. (2013) ([`crate::beyond::transport_velocity`]), in units of
    /// rho0 c0^2 (1: theirs); 0 off.
    pub transport_velocity: f64,
    /// `sph.kernel_correction`: kernel gradients corrected for linear fields (Bonet & Lok
    /// 1999, [`crate::beyond::kernel_correction`]).
    pub kernel_correction: bool,
    /// `sph.density_diffusion`: delta of the density diffusion of Molteni & Colagrossi
    /// (2009) with Fourtakas et al.'s (2019) hydrostatic part left out
    /// ([`crate::beyond::density_diffusion`]); 0 off; continuity density only.
    pub density_diffusion: f64,
    /// `sph.hsml_factor`: h / dx of a walled scene ([`crate::scene::walls`]), or of the
    /// shock tube at t = 0 (h_i = factor (m_i/rho_i)^(1/d), its local spacing); 0 the
    /// scene's own.
    pub hsml_factor: f64,
    /// `sph.mirror_ends`: the shock tube's ends closed by mirror particles (SPHM paper
    /// Sec. 6.1, Libersky et al. 1993; [`crate::beyond::mirror_ends`]); false: free ends.
    pub mirror_ends: bool,
    /// `sph.conductivity`: alpha_u of the artificial conductivity of Price (2008)
    /// ([`crate::beyond::artificial_conductivity`]); 0 off.
    pub conductivity: f64,
}

/// gamma of the Tait equation when `flp.tait_gamma` is not given (Sec. 3.5.2: 7).
pub const DEFAULT_TAIT_GAMMA: f64 = 7.0;

/// The Tait equation of state, keys of `[flp]` ([`crate::beyond::tait`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FlpExt {
    /// `flp.eos`: the equation of state of water.
    pub eos: Eos,
    /// gamma of the Tait equation (7, Monaghan 2005; 1 gives p = c^2 (rho - rho0)).
    pub tait_gamma: f64,
    /// Background pressure p_b of the Tait equation (Pa).
    pub p_background: f64,
    /// `flp.eta`: dynamic viscosity of water (Pa s). Both originals hard-code 1e-3
    /// ([`crate::viscosity`], the default: the cavity at Re = 1); 1e-5 is Re = 100.
    pub eta: f64,
}

impl Default for FlpExt {
    /// Morris' p = c^2 rho of both originals.
    fn default() -> Self {
        FlpExt {
            eos: Eos::Morris,
            tait_gamma: DEFAULT_TAIT_GAMMA,
            p_background: 0.0,
            eta: crate::viscosity::WATER_DYNAMIC_VISCOSITY,
        }
    }
}

impl FlpExt {
    /// Whether the water is both originals' Morris form (`flp.eos = 1`).
    pub fn is_unused(&self) -> bool {
        self.eos == Eos::Morris
    }
}

/// Every key of this layer. `Extensions::default()` is a run of the originals' methods.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Extensions {
    pub geom: SceneGeom,
    pub sph: SphExt,
    pub flp: FlpExt,
    /// `[walls]`: the wall model ([`crate::scene::walls`]).
    pub walls: WallParams,
    /// `[[body]]`: the floating rigid bodies ([`crate::paper::rigid_body`]).
    pub bodies: Vec<BodySpec>,
}

impl Extensions {
    /// Whether every key is at its default: the run uses the originals' methods alone.
    pub fn is_unused(&self) -> bool {
        *self == Extensions::default()
    }
}

/// The configuration of a run: SPHM's parameters and this layer's keys. It reads as
/// SPHM's [`Parameters`] (`setup.sph.skf`), and `setup.ext` holds the rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Setup {
    pub port: Parameters,
    pub ext: Extensions,
}

impl std::ops::Deref for Setup {
    type Target = Parameters;
    fn deref(&self) -> &Parameters {
        &self.port
    }
}

impl std::ops::DerefMut for Setup {
    fn deref_mut(&mut self) -> &mut Parameters {
        &mut self.port
    }
}

impl Setup {
    /// The equation of state of water of this run (`flp.eos` and its constants).
    pub fn water_eos(&self) -> WaterEos {
        let f = &self.ext.flp;
        WaterEos {
            eos: f.eos,
            c0: self.port.flp.c_art_water,
            gamma: f.tait_gamma,
            p_background: f.p_background,
        }
    }

    /// Gravity along the last axis (`sph.g` when `sph.ext_force` and `sph.gravity_force`,
    /// else 0).
    pub fn gravity(&self) -> f64 {
        let s = &self.port.sph;
        if s.ext_force && s.gravity_force {
            s.g
        } else {
            0.0
        }
    }
}
