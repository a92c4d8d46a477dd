//! The right-hand side of one time step: all the SPH sums, in the originals' order.
//!
//! Ports SPHM `utilities/single_step.m` and Liu & Liu `single_step.f` (subroutine
//! `single_step`). SPHM paper Sec. 1.2 (the function hierarchy, Fig. 1). In order:
//!
//! 1. [`virtual_particles`]: regenerate the virtual particles (Sec. 6.1) of the
//!    example, SPHM's `switch sph.example`: [`virt_part`](crate::virt_part) (cavity) or
//!    [`dam_collapse_virtual_part`](crate::dam_collapse_virtual_part);
//! 2. [`direct_find`](crate::direct_find) (`sph.NNPS = 1`) or
//!    [`link_list`](crate::link_list) (`= 2`): the interacting pairs, W and dW/dx;
//! 3. [`summation_density`](crate::summation_density) (Eq. (22)) or
//!    [`continuity_density`](crate::continuity_density) (Sec. 4.1.2), with
//!    [`density_diffusion`](crate::density_diffusion) when `p.ext.sph.density_diffusion` > 0;
//! 4. [`viscosity`](crate::viscosity): eta;
//! 5. [`internal_force`](crate::internal_force): the equation of state, Eqs. (23)-(24),
//!    the energy equation of Sec. 4.4;
//! 6. [`art_visc`](crate::art_visc) (Sec. 5.1), 7. [`external_force`](crate::external_force)
//!    (Secs. 6.2-6.3), each when switched on;
//! 8. the adaptive time step (Sec. 5.4.1), `tip.ts_type` 2 or 3;
//! 9. [`hsml_update`](crate::hsml_update) (Sec. 5.3), 10. [`art_heat`](crate::art_heat)
//!    (Sec. 5.2), 11. [`av_vel`](crate::av_vel) (XSPH), each when switched on;
//! 12. the totals of the real particles: dv/dt = internal + external + artificial
//!     viscosity, de/dt = internal + artificial viscosity + artificial heat.
//!
//! With floating bodies (`[[body]]`, Sec. 8) the pairs with a particle of a
//! normal-force body (`model = 1`) leave the SPH sums after step 2 and give the normal
//! force of Eq. (26) on the fluid and the load on each body
//! ([`rigid_body`](crate::rigid_body)); a dummy-particle body (`model = 2`) stays in the
//! sums, takes its pressure and velocity from the fluid after step 3 and its load from
//! the pair forces' reactions after step 6 ([`dummy_body`](crate::dummy_body)).
//!
//! Input: the state and the parameters. Output: the rates SPHM leaves in `tip`
//! ([`Rates`]), `tip.dt` when it is adaptive, and the state's new rho (summation
//! density), p, c, h and virtual particles.

use crate::art_heat::art_heat;
use crate::art_visc::art_visc;
use crate::continuity_density::continuity_density;
use crate::dam_collapse_virtual_part::dam_collapse_virtual_part;
use crate::direct_find::{direct_find, Pairs};
use crate::external_force::external_force;
use crate::hsml_update::hsml_update;
use crate::internal_force::internal_force;
use crate::kernel::SmoothingKernel;
use crate::link_list::link_list;
use crate::parameters::{Example, Nnps, Parameters, Sle, TsType};
use crate::particles::Particles;
use crate::scheme::keys::Setup;
use crate::viscosity::viscosity;
use crate::{av_vel::av_vel, virt_part::virt_part};
use anyhow::Result;

/// What `single_step` leaves in SPHM's `tip` for the time integration.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rates<const D: usize> {
    /// `tip.dvdt`: total acceleration of the real particles.
    pub dvdt: Vec<[f64; D]>,
    /// `tip.dedt`: total de/dt of the real particles.
    pub dedt: Vec<f64>,
    /// `tip.drhodt`: drho/dt of every particle (continuity density only, else empty).
    pub drhodt: Vec<f64>,
    /// `tip.avg_v`: the XSPH correction of every particle (zero when off).
    pub avg_v: Vec<[f64; D]>,
    /// The force and torque of the fluid on each floating body (Sec. 8; empty without).
    pub bodies: Vec<crate::rigid_body::BodyLoad>,
}

/// The kernel of a run's parameters.
pub fn smoothing_kernel(p: &Parameters) -> SmoothingKernel {
    SmoothingKernel {
        skf: p.sph.skf,
        quintic_3d_norm: p.quirks.quintic_3d_norm,
        quintic_gradient_bug: p.quirks.quintic_gradient_bug,
    }
}

/// SPHM `[geom, flp, tip] = single_step(geom, sph, flp, tip)`: all rates on the state
/// `geom`. `dt` (`tip.dt`) is replaced when the time step is adaptive. `previous_loads`
/// are the bodies' loads of the last step (`Rates::bodies`; empty before the first),
/// which the dummy-particle bodies' motion at this step reads.
pub fn single_step<const D: usize>(
    geom: &mut Particles<D>,
    p: &Setup,
    dt: &mut f64,
    previous_loads: &[crate::rigid_body::BodyLoad],
) -> Result<Rates<D>> {
    let (sph, q) = (&p.sph, &p.quirks);
    let (tnp, nrp) = (geom.tnp(), geom.nrp);
    let kernel = smoothing_kernel(p);

    if !crate::walls::builds_scene(p) {
        // (walls.rs's wall particles stay put: only the originals' are placed again.)
        virtual_particles(geom, p);
    }
    let ia: Pairs<D> = match sph.NNPS {
        Nnps::Direct => direct_find(geom, &kernel, sph.max_nia)?,
        Nnps::LinkList => link_list(geom, &kernel, sph.max_nia)?,
    };
    // Floating bodies (Sec. 8): a normal-force body is not in the fluid's sums, its
    // pairs go to the boundary force alone; a dummy body is, with the body's velocity.
    let (ia, body_pairs) = if p.ext.bodies.is_empty() {
        (ia, Pairs::default())
    } else {
        crate::rigid_body::split_pairs(geom, ia, &p.ext.bodies)
    };
    let dummy_bodies = p
        .ext
        .bodies
        .iter()
        .any(|b| b.model == crate::rigid_body::BodyModel::Dummy);
    let g_body = if sph.ext_force && sph.gravity_force {
        sph.g
    } else {
        0.0
    };
    // 3D bodies: the same passes with the inertia tensor (crate::dummy_body_3d), from the
    // bodies' particles in their own frame.
    let points = match crate::rigid_body_3d::as_3d(geom) {
        Some(_) if !p.ext.bodies.is_empty() => {
            let (dx, layers) = crate::walls::body_fill(p);
            crate::dummy_body_3d::all_points(&p.ext.bodies, dx, layers)
        }
        _ => Vec::new(),
    };
    let (mut motions3, mut half_step_velocity3) = (Vec::new(), Vec::new());
    let (motions, half_step_velocity) = match crate::rigid_body_3d::as_3d_mut(geom) {
        Some(g3) if dummy_bodies => {
            motions3 = crate::dummy_body_3d::body_motions_3d(
                g3,
                &p.ext.bodies,
                &points,
                previous_loads,
                g_body,
                *dt,
            );
            half_step_velocity3 =
                crate::dummy_body_3d::set_body_velocity_3d(g3, &p.ext.bodies, &motions3);
            (Vec::new(), Vec::new())
        }
        _ if dummy_bodies => {
            let m =
                crate::dummy_body::body_motions(geom, &p.ext.bodies, previous_loads, g_body, *dt);
            let saved = crate::dummy_body::set_body_velocity(geom, &p.ext.bodies, &m);
            (m, saved)
        }
        _ => (Vec::new(), Vec::new()),
    };
    let mut drhodt = Vec::new();
    if sph.sum_density {
        crate::summation_density::summation_density(geom, &ia, &kernel, sph.normalized_density);
    } else {
        drhodt = continuity_density(geom, &ia, q.continuity_sign_flipped);
        if p.ext.sph.density_diffusion > 0.0 {
            crate::density_diffusion::density_diffusion(geom, &ia, p, &mut drhodt);
        }
    }
    if crate::walls::uses_dummy(p) {
        crate::ghost_part::ghost_part(geom, &ia, p);
    }
    if dummy_bodies {
        match (crate::rigid_body_3d::as_3d_mut(geom), as_3d_pairs(&ia)) {
            (Some(g3), Some(ia3)) => {
                crate::dummy_body_3d::dummy_body_part_3d(g3, ia3, p, &motions3)
            }
            _ => crate::dummy_body::dummy_body_part(geom, &ia, p, &motions),
        }
    }
    // The forces, the smoothing-length update and the shifting that follow see the
    // corrected gradients; the density above the plain ones.
    let mut ia = ia;
    if p.ext.sph.kernel_correction {
        crate::kernel_correction::kernel_correction(geom, &mut ia);
    }
    let eta = viscosity(geom);
    let morris = sph.visc && p.ext.sph.visc_form == crate::scheme::keys::ViscForm::Morris;
    let deviator_sph = crate::parameters::Sph {
        visc: sph.visc && !morris,
        ..sph.clone()
    };
    let mut int = internal_force(
        geom,
        &eta,
        &ia,
        &deviator_sph,
        &p.flp,
        q.isothermal_sound_speed,
    );
    if morris {
        let (dv, de) = crate::laminar_viscosity::laminar_viscosity(geom, &eta, &ia);
        for i in 0..tnp {
            for d in 0..D {
                int.dvdt[i][d] += dv[i][d];
            }
            int.dedt[i] += de[i];
        }
    }
    let zero = || vec![[0.0; D]; tnp];
    let (art_dvdt, art_visc_dedt, max_phi_ij) = if sph.visc_artificial {
        let av = art_visc(geom, &ia, sph.alpha, sph.beta);
        (av.dvdt, av.dedt, av.max_phi)
    } else {
        (zero(), vec![0.0; tnp], 0.0)
    };
    let (ext_dvdt, magnitude_ext_dvdt) = if sph.ext_force {
        // The originals' routine for the Lennard-Jones force in every profile (it is the
        // same force), the paper's forms of Sec. 6.3 (src/boundary_force.rs) for the radial
        // force and, unless SPHM's form is asked for, the normal forces.
        use crate::parameters::{BoundaryForceApproach as Bfa, BoundaryForceForm};
        let approach = sph.boundary_force_approach;
        let paper = approach == Bfa::Radial
            || (approach != Bfa::LennardJones && q.boundary_force_form == BoundaryForceForm::Paper);
        // (Not between the fluid and a dummy body: its load is the pair forces' reaction.)
        let fluid_pairs;
        let ia_ext = if dummy_bodies {
            fluid_pairs = without_bodies(geom, &ia);
            &fluid_pairs
        } else {
            &ia
        };
        let ext = if paper {
            crate::boundary_force::external_force(geom, ia_ext, p)
        } else {
            external_force(geom, ia_ext, sph)
        };
        (ext.dvdt, ext.magnitude)
    } else {
        (zero(), vec![0.0; tnp])
    };
    let mut ext_dvdt = ext_dvdt;
    let mut body_loads = Vec::new();
    if !p.ext.bodies.is_empty() {
        let (f, mut loads) =
            crate::rigid_body::body_force(geom, &body_pairs, &p.ext.bodies, &points);
        for i in 0..tnp {
            for d in 0..D {
                ext_dvdt[i][d] += f[i][d];
            }
        }
        if dummy_bodies {
            // The reactions of the pair forces on the body's particles.
            let pair_dvdt: Vec<[f64; D]> = (0..tnp)
                .map(|i| std::array::from_fn(|d| int.dvdt[i][d] + art_dvdt[i][d]))
                .collect();
            let dummy = match (
                crate::rigid_body_3d::as_3d(geom),
                (&pair_dvdt as &dyn std::any::Any).downcast_ref::<Vec<[f64; 3]>>(),
            ) {
                (Some(g3), Some(dv3)) => {
                    crate::dummy_body_3d::dummy_loads_3d(g3, &p.ext.bodies, &motions3, dv3)
                }
                _ => crate::dummy_body::dummy_loads(geom, &p.ext.bodies, &motions, &pair_dvdt),
            };
            for (l, q) in loads.iter_mut().zip(&dummy) {
                for d in 0..3 {
                    l.force[d] += q.force[d];
                    l.torque[d] += q.torque[d];
                }
            }
        }
        body_loads = loads;
    }

    match p.tip.ts_type {
        TsType::Fixed => {}
        TsType::Monaghan1994 => {
            *dt = adaptive_dt_monaghan_1994(
                geom,
                sph.alpha,
                sph.beta,
                max_phi_ij,
                &magnitude_ext_dvdt,
            )
        }
        TsType::MonaghanKos1999 => *dt = adaptive_dt_monaghan_kos_1999(geom, max_phi_ij),
    }

    let hsml_at_start = geom.hsml.clone();
    hsml_update(geom, &ia, sph.sle, sph.sle_sigma, *dt);
    let art_heat = if sph.heat_artificial {
        art_heat(geom, &ia, sph.heat_alpha, sph.heat_beta, q.art_heat_form)
    } else {
        vec![0.0; tnp]
    };
    let avg_v = if sph.avg_velocity {
        av_vel(geom, &ia, sph.epsilon)
    } else {
        zero()
    };
    if sph.sle != Sle::Fixed && q.discard_hsml_update {
        // SPHM's single_step does not return `sph`: the new h served this step only.
        geom.hsml = hsml_at_start;
    }

    let mut shift_dv = Vec::new();
    if p.ext.sph.shifting > 0.0 {
        let dx = (geom.mass[0] / crate::beyond::tait::TAIT_RHO0).powf(1.0 / D as f64);
        shift_dv = crate::shifting::shifting(geom, &ia, &kernel, p.ext.sph.shifting, dx);
    }
    // The totals, real particles only.
    let mut dvdt: Vec<[f64; D]> = (0..nrp)
        .map(|i| std::array::from_fn(|d| int.dvdt[i][d] + ext_dvdt[i][d] + art_dvdt[i][d]))
        .collect();
    // The shift's velocity change, as a rate over the step (crate::shifting).
    for (i, dv) in shift_dv.iter().enumerate() {
        for d in 0..D {
            dvdt[i][d] += dv[d] / *dt;
        }
    }
    let dedt = (0..nrp)
        .map(|i| int.dedt[i] + art_visc_dedt[i] + art_heat[i])
        .collect();
    // The dummy bodies' particles move with the body's half-step velocity (Eq. (33)).
    crate::dummy_body::restore_velocity(geom, &half_step_velocity);
    if let Some(g3) = crate::rigid_body_3d::as_3d_mut(geom) {
        crate::dummy_body::restore_velocity(g3, &half_step_velocity3);
    }
    Ok(Rates {
        dvdt,
        dedt,
        drhodt,
        avg_v,
        bodies: body_loads,
    })
}

/// The pairs of `ia` without a particle of a floating body.
fn without_bodies<const D: usize>(geom: &Particles<D>, ia: &Pairs<D>) -> Pairs<D> {
    let body = |i: usize| crate::rigid_body::body_of(geom.part_type[i]).is_some();
    let mut out = Pairs::default();
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        if !body(i) && !body(j) {
            out.push(i, j, ia.w[n], ia.dwdx[n]);
        }
    }
    out
}

/// The virtual particles of `p.example`, placed again when `sph.virtual_part` is on (SPHM
/// `single_step`: `switch sph.example, case 2 shear_cavity_virtual_part, case 3
/// dam_collapse_virtual_part`). The other examples have none (SPHM stops with "Unknown
/// example."; the configuration refuses `sph.virtual_part` for them).
pub fn virtual_particles<const D: usize>(geom: &mut Particles<D>, p: &Setup) {
    if !(p.sph.virtual_part && geom.nvp > 0) {
        return;
    }
    let layout = p.quirks.layout;
    if let Some(g) = as_2d(geom) {
        match p.example {
            Example::ShearCavity => virt_part(g, layout),
            Example::DamCollapse => dam_collapse_virtual_part(g, layout),
            Example::ShockTube
            | Example::Box3d
            | Example::HydrostaticTank
            | Example::HydrostaticTank3d
            | Example::FloatingBox
            | Example::FloatingBox3d => {}
        }
    }
}

/// The state as a 2D one, when it is.
/// `ia` as 3D pairs, if it is.
fn as_3d_pairs<const D: usize>(ia: &Pairs<D>) -> Option<&Pairs<3>> {
    (ia as &dyn std::any::Any).downcast_ref::<Pairs<3>>()
}

fn as_2d<const D: usize>(geom: &mut Particles<D>) -> Option<&mut Particles<2>> {
    (geom as &mut dyn std::any::Any).downcast_mut::<Particles<2>>()
}

/// `tip.ts_type = 2` (SPHM paper Sec. 5.4.1; Monaghan 1994; Liu & Liu p. 142):
/// dt = min(0.4 dt_cv, 0.25 dt_f), dt_cv = min_i h_i / (c_i + 0.6 (alpha c_i + beta max phi)),
/// dt_f = min_i sqrt(h_i / |f_i|), over all particles (|f_i| = 0 gives no limit).
pub fn adaptive_dt_monaghan_1994<const D: usize>(
    geom: &Particles<D>,
    alpha: f64,
    beta: f64,
    max_phi_ij: f64,
    magnitude_ext_dvdt: &[f64],
) -> f64 {
    let mut dt_cv = f64::INFINITY;
    let mut dt_f = f64::INFINITY;
    for i in 0..geom.tnp() {
        let (h, c) = (geom.hsml[i], geom.c[i]);
        dt_cv = dt_cv.min(h / (c + 0.6 * (alpha * c + beta * max_phi_ij)));
        dt_f = dt_f.min((h / magnitude_ext_dvdt[i]).sqrt());
    }
    (0.4 * dt_cv).min(0.25 * dt_f)
}

/// `tip.ts_type = 3` (SPHM paper Sec. 5.4.1; Monaghan & Kos 1999):
/// dt = min_i 0.3 h_i / (c_i + max phi).
pub fn adaptive_dt_monaghan_kos_1999<const D: usize>(geom: &Particles<D>, max_phi_ij: f64) -> f64 {
    (0..geom.tnp())
        .map(|i| 0.3 * geom.hsml[i] / (geom.c[i] + max_phi_ij))
        .fold(f64::INFINITY, f64::min)
}
