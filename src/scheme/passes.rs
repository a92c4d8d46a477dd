//! Ports no original routine: the extended step as an ordered list of named passes,
//! chosen from the configuration ([`passes`], as PySPH's `get_equations` chooses its
//! equations), each holding its own constants.
//!
//! The list of a run that uses only the originals' methods is SPHM's `single_step.m`
//! call for call ([`crate::single_step`]); every other pass is one method the originals
//! lack, placed where it acts: the pairs of normal-force bodies split off after the
//! search (Sec. 8), the tube's mirror particles before the search and their density
//! after the density pass, the dummy bodies' motion before the density, the density diffusion
//! after the continuity density, the dummy walls' and bodies' pressure and velocity
//! after it (Adami et al. 2012), the kernel-gradient correction before the forces
//! (Bonet & Lok 1999), the equation of state of `flp.eos` inside the internal force
//! (Sec. 3.5.2), Morris' viscosity beside it, the paper's boundary forces (Secs.
//! 6.3.1-6.3.4) in place of SPHM's, the bodies' loads after the forces, the artificial
//! conductivity (Price 2008) after the artificial heat, and the shifting (Sun et al.
//! 2017) last.
//!
//! Input: the configuration of a run. Output: its passes ([`Pass`]).

use crate::beyond::ghost_part::{dummy_gravity, DummyConstants};
use crate::beyond::mirror_ends::{tube_walls, TubeWalls};
use crate::beyond::tait::WaterEos;
use crate::kernel::SmoothingKernel;
use crate::paper::body::BodySpec;
use crate::parameters::{
    ArtHeatForm, BoundaryForceApproach, BoundaryForceForm, Example, Flp, Layout, Nnps, PartApprox,
    Sle, Sph, TsType,
};
use crate::scene::walls::{scene_walls, Wall};
use crate::scheme::keys::{Setup, ViscForm, WallModel};
use crate::single_step::smoothing_kernel;

/// One pass of the extended step and its constants.
#[derive(Clone, Debug, PartialEq)]
pub enum Pass<const D: usize> {
    /// SPHM's `switch sph.example`: the virtual particles placed again (Sec. 6.1).
    VirtualParticles { example: Example, layout: Layout },
    /// Sec. 6.1 (Libersky et al. 1993): the tube's ends closed by mirror particles,
    /// made again from the real ones (`sph.mirror_ends`); `reach` the kernel's kappa.
    MirrorEnds { walls: TubeWalls, reach: f64 },
    /// The mirror particles take their sources' new density (after the density pass).
    MirrorDensity,
    /// `direct_find` or `link_list`: the pairs, W and dW/dx.
    Search {
        kernel: SmoothingKernel,
        nnps: Nnps,
        max_nia: usize,
    },
    /// Sec. 8: the pairs with a normal-force body's particle leave the SPH sums.
    SplitBodyPairs,
    /// Sec. 8, Eqs. (31)-(33): each dummy body's motion at this step from the last
    /// loads; its particles take the body's velocity (Adami et al. 2012).
    BodyMotions,
    /// Eq. (22) (`summation_density`).
    SummationDensity {
        kernel: SmoothingKernel,
        normalized: bool,
    },
    /// Sec. 4.1.2 (`continuity_density`).
    ContinuityDensity { sign_flipped: bool },
    /// Molteni & Colagrossi (2009): `sph.density_diffusion`.
    DensityDiffusion {
        delta: f64,
        water: WaterEos,
        gravity: f64,
    },
    /// Adami et al. (2012): the dummy walls' pressure and velocity from the fluid.
    DummyWalls {
        walls: Vec<Wall<D>>,
        constants: DummyConstants<D>,
    },
    /// The same for the dummy bodies' particles.
    DummyBodies { constants: DummyConstants<D> },
    /// Bonet & Lok (1999): the kernel gradients corrected for linear fields.
    KernelCorrection,
    /// `viscosity`: eta.
    Viscosity,
    /// eta with water's `flp.eta` in place of the originals' 1e-3
    /// ([`crate::beyond::water_viscosity`]).
    WaterViscosity { eta: f64 },
    /// `internal_force` (Eqs. (23)-(24), Sec. 4.4) with SPHM's equations of state, or
    /// with `flp.eos` (`water`: the Tait equation of Sec. 3.5.2); the deviator's
    /// viscous term when `visc`.
    InternalForce {
        sph: Sph,
        flp: Flp,
        part_approx: PartApprox,
        visc: bool,
        water: Option<WaterEos>,
        isothermal_sound_speed: bool,
    },
    /// Morris, Fox & Zhu (1997): the viscous term in place of the deviator's.
    MorrisViscosity,
    /// `art_visc` (Sec. 5.1).
    ArtificialViscosity { alpha: f64, beta: f64 },
    /// `external_force` (Secs. 6.2-6.3, SPHM's form).
    ExternalForce { sph: Sph },
    /// The paper's boundary forces, Secs. 6.3.1-6.3.4 (options 2-4 as printed), and
    /// gravity; `k_radial` the K of Eq. (29).
    PaperBoundaryForce { sph: Sph, k_radial: f64 },
    /// Sec. 8: the fluid's force on each body and the bodies' normal force on the fluid.
    BodyLoads,
    /// The adaptive time step (Sec. 5.4.1).
    AdaptiveTimeStep {
        ts_type: TsType,
        alpha: f64,
        beta: f64,
    },
    /// `hsml_update` (Sec. 5.3).
    SmoothingLength { sle: Sle, sigma: f64 },
    /// `art_heat` (Sec. 5.2).
    ArtificialHeat {
        alpha: f64,
        beta: f64,
        form: ArtHeatForm,
    },
    /// Price (2008): the artificial conductivity, alpha_u = `sph.conductivity`.
    Conductivity { alpha_u: f64 },
    /// `av_vel` (XSPH).
    AverageVelocity { epsilon: f64 },
    /// SPHM's dropped smoothing lengths (`quirks.discard_hsml_update`).
    DiscardSmoothingLength,
    /// Sun et al. (2017): the shift of each particle away from where its neighbours
    /// crowd, A = `sph.shifting`, as a rate.
    Shifting { kernel: SmoothingKernel, a: f64 },
    /// Adami, Hu & Adams (2013): the transport velocity's move of each particle, with the
    /// background pressure p_b (Pa).
    TransportVelocity { pb: f64 },
}

/// The passes of a run (see the module doc), in their order.
pub fn passes<const D: usize>(p: &Setup) -> Vec<Pass<D>> {
    let (sph, q, x) = (&p.sph, &p.quirks, &p.ext);
    let kernel = smoothing_kernel(p);
    let bodies = !x.bodies.is_empty();
    let dummy_bodies = x
        .bodies
        .iter()
        .any(|b| b.model == crate::paper::body::BodyModel::Dummy);
    let water = p.water_eos();
    let constants = dummy_constants::<D>(p);
    let mut out = Vec::new();
    if !crate::scene::walls::builds_scene(p) && sph.virtual_part {
        out.push(Pass::VirtualParticles {
            example: p.example,
            layout: q.layout,
        });
    }
    if x.sph.mirror_ends {
        out.push(Pass::MirrorEnds {
            walls: tube_walls(p.geom.nrp),
            reach: crate::kernel::scale_k(sph.skf),
        });
    }
    out.push(Pass::Search {
        kernel,
        nnps: sph.NNPS,
        max_nia: sph.max_nia,
    });
    if bodies {
        out.push(Pass::SplitBodyPairs);
    }
    if dummy_bodies {
        out.push(Pass::BodyMotions);
    }
    if sph.sum_density {
        out.push(Pass::SummationDensity {
            kernel,
            normalized: sph.normalized_density,
        });
    } else {
        out.push(Pass::ContinuityDensity {
            sign_flipped: q.continuity_sign_flipped,
        });
        if x.sph.density_diffusion > 0.0 {
            out.push(Pass::DensityDiffusion {
                delta: x.sph.density_diffusion,
                water,
                gravity: p.gravity(),
            });
        }
    }
    if x.sph.mirror_ends {
        out.push(Pass::MirrorDensity);
    }
    if x.walls.model == WallModel::Dummy {
        out.push(Pass::DummyWalls {
            walls: scene_walls::<D>(p),
            constants: constants.clone(),
        });
    }
    if dummy_bodies {
        out.push(Pass::DummyBodies { constants });
    }
    if x.sph.kernel_correction {
        out.push(Pass::KernelCorrection);
    }
    if x.flp.eta == crate::viscosity::WATER_DYNAMIC_VISCOSITY {
        out.push(Pass::Viscosity);
    } else {
        out.push(Pass::WaterViscosity { eta: x.flp.eta });
    }
    let morris = sph.visc && x.sph.visc_form == ViscForm::Morris;
    out.push(Pass::InternalForce {
        // (internal_force reads sph.visc: the deviator's viscous term stays out when
        // Morris' takes its place.)
        sph: Sph {
            visc: sph.visc && !morris,
            ..sph.clone()
        },
        flp: p.flp.clone(),
        part_approx: sph.part_approx,
        visc: sph.visc && !morris,
        water: (!x.flp.is_unused()).then_some(water),
        isothermal_sound_speed: q.isothermal_sound_speed,
    });
    if morris {
        out.push(Pass::MorrisViscosity);
    }
    if sph.visc_artificial {
        out.push(Pass::ArtificialViscosity {
            alpha: sph.alpha,
            beta: sph.beta,
        });
    }
    if sph.ext_force {
        use BoundaryForceApproach as Bfa;
        let approach = sph.boundary_force_approach;
        let paper = approach == Bfa::Radial
            || (approach != Bfa::LennardJones && q.boundary_force_form == BoundaryForceForm::Paper);
        out.push(if paper {
            Pass::PaperBoundaryForce {
                sph: sph.clone(),
                k_radial: radial_k(p),
            }
        } else {
            Pass::ExternalForce { sph: sph.clone() }
        });
    }
    if bodies {
        out.push(Pass::BodyLoads);
    }
    if p.tip.ts_type != TsType::Fixed {
        out.push(Pass::AdaptiveTimeStep {
            ts_type: p.tip.ts_type,
            alpha: sph.alpha,
            beta: sph.beta,
        });
    }
    out.push(Pass::SmoothingLength {
        sle: sph.sle,
        sigma: sph.sle_sigma,
    });
    if sph.heat_artificial {
        out.push(Pass::ArtificialHeat {
            alpha: sph.heat_alpha,
            beta: sph.heat_beta,
            form: q.art_heat_form,
        });
    }
    if x.sph.conductivity > 0.0 {
        out.push(Pass::Conductivity {
            alpha_u: x.sph.conductivity,
        });
    }
    if sph.avg_velocity {
        out.push(Pass::AverageVelocity {
            epsilon: sph.epsilon,
        });
    }
    if sph.sle != Sle::Fixed && q.discard_hsml_update {
        out.push(Pass::DiscardSmoothingLength);
    }
    if x.sph.shifting > 0.0 {
        out.push(Pass::Shifting {
            kernel,
            a: x.sph.shifting,
        });
    }
    if x.sph.transport_velocity > 0.0 {
        out.push(Pass::TransportVelocity {
            pb: transport_pressure(p),
        });
    }
    out
}

/// p_b of the transport velocity: `sph.transport_velocity` rho0 c0^2, with c0 the sound
/// speed of `p_art_water` (`flp.c_art_water`).
pub fn transport_pressure(p: &Setup) -> f64 {
    let c0 = p.flp.c_art_water;
    p.ext.sph.transport_velocity * (crate::beyond::tait::TAIT_RHO0 * (c0 * c0))
}

/// The constants of the dummy particles of `p`'s walls and bodies.
pub fn dummy_constants<const D: usize>(p: &Setup) -> DummyConstants<D> {
    DummyConstants {
        slip: p.ext.walls.slip,
        gravity: dummy_gravity::<D>(p.gravity()),
        water: p.water_eos(),
        gamma: p.flp.gamma,
        isothermal_sound_speed: p.quirks.isothermal_sound_speed,
    }
}

/// Whether `passes` are SPHM's own (no pass of a method the originals lack).
pub fn originals_only<const D: usize>(passes: &[Pass<D>]) -> bool {
    passes.iter().all(|p| {
        matches!(
            p,
            Pass::VirtualParticles { .. }
                | Pass::Search { .. }
                | Pass::SummationDensity { .. }
                | Pass::ContinuityDensity { .. }
                | Pass::Viscosity
                | Pass::InternalForce { water: None, .. }
                | Pass::ArtificialViscosity { .. }
                | Pass::ExternalForce { .. }
                | Pass::AdaptiveTimeStep { .. }
                | Pass::SmoothingLength { .. }
                | Pass::ArtificialHeat { .. }
                | Pass::AverageVelocity { .. }
                | Pass::DiscardSmoothingLength
        )
    })
}

/// The bodies of a run and what their passes read: the specifications, the fluid's
/// spacing and the dummy layers (the 3D bodies' body-frame particles come from them).
pub fn bodies_of(p: &Setup) -> (Vec<BodySpec>, f64, usize) {
    let (dx, layers) = crate::scene::walls::body_fill(p);
    (p.ext.bodies.clone(), dx, layers)
}

/// K of the radial force, Eq. (29): `walls.K`, or g D (D the scene's water depth,
/// Sec. 6.3.4), or 0.01 c^2 without gravity (Monaghan & Kajtar 2009, Sec. 4).
pub fn radial_k(p: &Setup) -> f64 {
    if p.ext.walls.K > 0.0 {
        return p.ext.walls.K;
    }
    let gravity = p.sph.ext_force && p.sph.gravity_force && p.sph.g != 0.0;
    match p.example {
        Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d
            if gravity =>
        {
            p.sph.g.abs() * crate::scene::walls::TANK_DEPTH
        }
        Example::DamCollapse if gravity && crate::scene::walls::water_column(p) => {
            p.sph.g.abs() * crate::scene::walls::fluid_depth(p)
        }
        _ => 0.01 * p.flp.c_art_water * p.flp.c_art_water,
    }
}
