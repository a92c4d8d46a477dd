//! Ports no original routine. What the fast engine computes, and the switches of a run resolved once into the
//! constants each pass takes.
//!
//! Ports no routine of the originals. [`unsupported`] is the one list of what the engine
//! supports: every switch of the parameters is named there with the values it computes
//! (a new switch or value does not compile until it is listed), and what it does not
//! compute says why (such a run steps with the literal port). [`Plan`] holds each pass's
//! constants, so that no pass reads `Parameters`.

use super::kernel::KernelSpec;
use crate::beyond::tait::WaterEos;
use crate::paper::body::{BodyModel, BodySpec};
use crate::parameters::{
    ArtHeatForm, BoundaryForceApproach, BoundaryForceForm, Example, Flp, FluidType, Geom, Layout,
    Nnps, Nsym, Parameters, PartApprox, QuinticNorm, Quirks, Skf, Sle, Sph, Tip, TsType,
};
use crate::scheme::keys::{Extensions, FlpExt, SceneGeom, Setup, Slip, SphExt, ViscForm};

/// Why the fast engine cannot step a run of these parameters (`None`: it can).
pub fn unsupported(p: &Setup) -> Option<String> {
    let Parameters {
        example,
        geom,
        sph,
        tip,
        flp,
        quirks,
    } = &p.port;
    let Extensions {
        geom:
            SceneGeom {
                column_width: _,
                column_height: _,
                tank_width: _,
                tank_height: _,
                column_cells: _,
                tank_rows: _,
            },
        sph: sph_ext,
        flp:
            FlpExt {
                eos: _,
                tait_gamma: _,
                p_background: _,
                eta: _,
            },
        walls: _,
        bodies,
    } = &p.ext;
    let SphExt {
        visc_form: _,
        shifting: _,
        transport_velocity: _,
        kernel_correction: _,
        density_diffusion,
        hsml_factor: _,
        mirror_ends,
        conductivity,
    } = sph_ext;
    let Geom {
        dim,
        nsym,
        nrp: _,
        max_nrp: _,
        x_mingeom: _,
        x_maxgeom: _,
        y_mingeom: _,
        y_maxgeom: _,
        z_mingeom: _,
        z_maxgeom: _,
    } = geom;
    if !(1..=3).contains(dim) {
        return Some(format!("geom.dim = {dim}"));
    }
    match example {
        Example::ShockTube
        | Example::ShearCavity
        | Example::DamCollapse
        | Example::Box3d
        | Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => {}
    }
    match nsym {
        Nsym::None | Nsym::Axial | Nsym::Central => {}
    }
    #[allow(non_snake_case)]
    let Sph {
        skf,
        part_approx,
        NNPS,
        sle,
        sle_sigma: _,
        sum_density: _,
        normalized_density: _,
        avg_velocity: _,
        epsilon: _,
        virtual_part,
        visc: _,
        ext_force,
        gravity_force: _,
        g: _,
        visc_artificial: _,
        alpha: _,
        beta: _,
        heat_artificial: _,
        heat_alpha: _,
        heat_beta: _,
        boundary_force_approach,
        rr0: _,
        n_1: _,
        n_2: _,
        dd: _,
        max_nia: _,
    } = sph;
    match skf {
        Skf::CubicSpline | Skf::Gauss | Skf::Quintic | Skf::Quartic => {}
    }
    match part_approx {
        PartApprox::SumOverProduct | PartApprox::SumOfRatios => {}
    }
    // The engine has its own search: NNPS picks the literal engine's.
    match NNPS {
        Nnps::Direct | Nnps::LinkList => {}
    }
    match sle {
        Sle::Fixed | Sle::FromDensity | Sle::Evolved => {}
    }
    let Quirks {
        frozen_energy: _,
        discard_hsml_update: _,
        continuity_sign_flipped: _,
        layout,
        art_heat_form,
        quintic_gradient_bug: _,
        isothermal_sound_speed: _,
        xsph_into_velocity: _,
        quintic_3d_norm,
        sphm_errors: _,
        boundary_force_form,
    } = quirks;
    match boundary_force_approach {
        BoundaryForceApproach::LennardJones => {}
        // Options 2 and 3 in SPHM's repaired form (external_force.m); the paper's forms
        // of Sec. 6.3 (src/boundary_force.rs) only the literal port has.
        BoundaryForceApproach::MonaghanKos1999 | BoundaryForceApproach::Monaghan2003 => {
            match boundary_force_form {
                BoundaryForceForm::Sphm => {}
                BoundaryForceForm::Paper if !(*ext_force && *virtual_part) => {}
                BoundaryForceForm::Paper => {
                    return Some("the paper's boundary forces (Eqs. (26)-(30))".into())
                }
            }
        }
        BoundaryForceApproach::Radial => return Some("the radial boundary force".into()),
    }
    // A 1D tube of a few hundred particles steps in the literal port in well under a
    // second: neither has a pass of the engine.
    if *mirror_ends {
        return Some("the mirror particles of the tube's ends (sph.mirror_ends)".into());
    }
    if *conductivity > 0.0 {
        return Some("the artificial conductivity (sph.conductivity)".into());
    }
    // The density diffusion (any delta >= 0) the engine has.
    let _ = density_diffusion;
    let walled = matches!(
        example,
        Example::ShearCavity
            | Example::DamCollapse
            | Example::HydrostaticTank
            | Example::HydrostaticTank3d
            | Example::FloatingBox
            | Example::FloatingBox3d
    );
    // Floating bodies (SPHM paper Sec. 8), 2D and 3D, both models.
    for b in bodies {
        match b.model {
            BodyModel::NormalForce | BodyModel::Dummy => {}
        }
    }
    if *virtual_part && !walled {
        return Some(format!("virtual particles in {example}"));
    }
    let Tip {
        nstart: _,
        ts_type,
        dt: _,
        max_nts: _,
    } = tip;
    match ts_type {
        TsType::Fixed | TsType::Monaghan1992 | TsType::MonaghanKos1999 => {}
    }
    let Flp {
        fluid_type,
        gamma: _,
        c_art_water: _,
    } = flp;
    match fluid_type {
        FluidType::Gas | FluidType::Water => {}
    }
    match (layout, art_heat_form, quintic_3d_norm) {
        (Layout::Sphm | Layout::Liu, ArtHeatForm::Sphm | ArtHeatForm::Liu, QuinticNorm::Sphm)
        | (Layout::Sphm | Layout::Liu, ArtHeatForm::Sphm | ArtHeatForm::Liu, QuinticNorm::Liu) => {}
    }
    None
}

/// The density pass: summation (Eq. (22), CSPM-normalised or not) or the continuity
/// equation (Sec. 4.1.2, SPHM's sign or the paper's).
#[derive(Clone, Copy, Debug)]
pub enum DensityPlan {
    Summation { normalized: bool },
    Continuity { sign: f64 },
}

/// The equation of state's constants: the gas's gamma, the water's, and the sound
/// speed's form.
#[derive(Clone, Debug)]
pub struct EosPlan {
    pub gamma: f64,
    pub water: WaterEos,
    pub isothermal_c: bool,
}

/// The dummy walls' constants (Adami et al. 2012): gravity along the last axis (0
/// without), the walls' slip, the fluid's equation of state.
#[derive(Clone, Debug)]
pub struct DummyPlan {
    pub g: f64,
    pub slip: Slip,
    pub water: WaterEos,
}

/// The boundary force of `external_force` on the fluid from the virtual particles.
#[derive(Clone, Copy, Debug)]
pub struct BoundaryPlan {
    pub approach: BoundaryForceApproach,
    /// Lennard-Jones: r0, n1, n2, D.
    pub rr0: f64,
    pub n_1: f64,
    pub n_2: f64,
    pub dd: f64,
}

/// Artificial heat (Sec. 5.2): g1, g2 and the form.
#[derive(Clone, Copy, Debug)]
pub struct HeatPlan {
    pub alpha: f64,
    pub beta: f64,
    pub liu: bool,
}

/// The adaptive time step (Sec. 5.4.1): its option and the artificial viscosity's
/// alpha and beta.
#[derive(Clone, Copy, Debug)]
pub struct TimeStepPlan {
    pub ts_type: TsType,
    pub alpha: f64,
    pub beta: f64,
}

/// The smoothing length's update (Sec. 5.3).
#[derive(Clone, Copy, Debug)]
pub struct HsmlPlan {
    pub sle: Sle,
    pub sigma: f64,
    /// SPHM: the new h serves this step only.
    pub discard: bool,
}

/// The density diffusion (continuity density only): its constants and gravity along the
/// last axis (0 without).
#[derive(Clone, Debug)]
pub struct Diffusion {
    /// delta (`sph.density_diffusion`).
    pub delta: f64,
    pub water: WaterEos,
    pub g: f64,
    /// The equation of state's inverse near a particle's state, a pair.
    pub near: super::tait_near::TaitNear,
}

/// The floating bodies (SPHM paper Sec. 8).
#[derive(Clone, Debug)]
pub struct BodyPlan {
    pub specs: Vec<BodySpec>,
    /// Gravity of Eq. (31) along the last axis (0 without).
    pub g: f64,
    /// The 3D bodies' particles in their own frame, each body's in its rows' order
    /// (empty in 2D).
    pub points: Vec<Vec<[f64; 3]>>,
    /// Whether some body is made of dummy particles (`model = 2`).
    pub dummy: bool,
}

/// How the particles are moved after the forces: the shifting of Sun et al. (2017) of
/// strength A, or the transport velocity of Adami et al. (2013) of background pressure
/// p_b (Pa).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Displacement {
    Shifting { a: f64 },
    Transport { pb: f64 },
}

/// The switches of a run, resolved once.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The scene's configuration (the virtual particles, walls and bodies it places).
    pub p: Setup,
    pub kernel: KernelSpec,
    /// `geom.nsym` as a number.
    pub nsym: f64,
    /// SPHM's frozen energy.
    pub frozen_energy: bool,
    pub density: DensityPlan,
    pub diffusion: Option<Diffusion>,
    pub eos: EosPlan,
    /// Dummy wall particles (`walls.model = 2`).
    pub dummy: Option<DummyPlan>,
    /// The kernel-gradient correction (`sph.kernel_correction`).
    pub kc: bool,
    /// `sph.visc`: the physical viscosity (when some eta is not zero).
    pub visc: bool,
    /// Water's dynamic viscosity (`flp.eta`).
    pub water_eta: f64,
    /// Morris' viscosity (`sph.visc_form = 2`) in place of the deviator's.
    pub morris: bool,
    /// div v needed (`sle = 2` or artificial heat).
    pub need_div_v: bool,
    /// The second pressure form, p_i/rho_i^2 + p_j/rho_j^2.
    pub pa2: bool,
    /// Monaghan's artificial viscosity: alpha, beta.
    pub art_visc: Option<(f64, f64)>,
    /// External forces: gravity along the last axis, and the boundary force.
    pub gravity: Option<f64>,
    pub boundary: Option<BoundaryPlan>,
    pub time_step: TimeStepPlan,
    pub hsml: HsmlPlan,
    pub heat: Option<HeatPlan>,
    /// XSPH's epsilon, and whether it goes into v (else into dx/dt only).
    pub xsph: Option<f64>,
    pub xsph_into_v: bool,
    /// Shifting's A, or the transport velocity's p_b: how the particles are moved after
    /// the forces.
    pub shifting: Option<Displacement>,
    pub bodies: Option<BodyPlan>,
}

impl Plan {
    /// The plan of these parameters in `D` dimensions.
    pub fn new<const D: usize>(p: &Setup) -> Self {
        let (sph, q) = (&p.sph, &p.quirks);
        let ext = &p.ext.sph;
        let gravity = (sph.ext_force && sph.gravity_force).then_some(sph.g);
        Plan {
            p: p.clone(),
            kernel: KernelSpec::new::<D>(p),
            nsym: p.geom.nsym.code() as f64,
            frozen_energy: q.frozen_energy,
            density: if sph.sum_density {
                DensityPlan::Summation {
                    normalized: sph.normalized_density,
                }
            } else {
                DensityPlan::Continuity {
                    sign: if q.continuity_sign_flipped { -1.0 } else { 1.0 },
                }
            },
            diffusion: (!sph.sum_density && ext.density_diffusion > 0.0).then(|| Diffusion {
                delta: ext.density_diffusion,
                water: p.water_eos(),
                g: gravity.unwrap_or(0.0),
                near: super::tait_near::TaitNear::new(&p.water_eos()),
            }),
            eos: EosPlan {
                gamma: p.flp.gamma,
                water: p.water_eos(),
                isothermal_c: q.isothermal_sound_speed,
            },
            dummy: crate::scene::walls::uses_dummy(p).then(|| DummyPlan {
                g: gravity.unwrap_or(0.0),
                slip: p.ext.walls.slip,
                water: p.water_eos(),
            }),
            kc: ext.kernel_correction,
            visc: sph.visc,
            water_eta: p.ext.flp.eta,
            morris: ext.visc_form == ViscForm::Morris,
            need_div_v: sph.sle == Sle::Evolved || sph.heat_artificial,
            pa2: sph.part_approx == PartApprox::SumOfRatios,
            art_visc: sph.visc_artificial.then_some((sph.alpha, sph.beta)),
            gravity,
            boundary: sph.ext_force.then_some(BoundaryPlan {
                approach: sph.boundary_force_approach,
                rr0: sph.rr0,
                n_1: sph.n_1,
                n_2: sph.n_2,
                dd: sph.dd,
            }),
            time_step: TimeStepPlan {
                ts_type: p.tip.ts_type,
                alpha: sph.alpha,
                beta: sph.beta,
            },
            hsml: HsmlPlan {
                sle: sph.sle,
                sigma: sph.sle_sigma,
                discard: q.discard_hsml_update,
            },
            heat: sph.heat_artificial.then_some(HeatPlan {
                alpha: sph.heat_alpha,
                beta: sph.heat_beta,
                liu: q.art_heat_form == ArtHeatForm::Liu,
            }),
            xsph: sph.avg_velocity.then_some(sph.epsilon),
            xsph_into_v: q.xsph_into_velocity,
            shifting: if ext.transport_velocity > 0.0 {
                Some(Displacement::Transport {
                    pb: crate::scheme::passes::transport_pressure(p),
                })
            } else {
                (ext.shifting > 0.0).then_some(Displacement::Shifting { a: ext.shifting })
            },
            bodies: (!p.ext.bodies.is_empty()).then(|| {
                let (specs, dx, layers) = crate::scheme::passes::bodies_of(p);
                BodyPlan {
                    points: if D == 3 {
                        crate::beyond::dummy_body_3d::all_points(&specs, dx, layers)
                    } else {
                        Vec::new()
                    },
                    dummy: specs.iter().any(|b| b.model == BodyModel::Dummy),
                    specs,
                    g: gravity.unwrap_or(0.0),
                }
            }),
        }
    }
}
