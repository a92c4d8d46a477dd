//! Ports SPHM `utilities/single_step.m` and Liu & Liu `single_step.f` (subroutine
//! `single_step`): the right-hand side of one time step, all the SPH sums, in the
//! originals' order. SPHM paper Sec. 1.2 (the function hierarchy, Fig. 1):
//!
//! 1. [`virtual_particles`]: regenerate the virtual particles (Sec. 6.1) of the
//!    example, SPHM's `switch sph.example`: [`virt_part`](crate::virt_part) (cavity) or
//!    [`dam_collapse_virtual_part`](crate::dam_collapse_virtual_part);
//! 2. [`direct_find`](crate::direct_find) (`sph.NNPS = 1`) or
//!    [`link_list`](crate::link_list) (`= 2`): the interacting pairs, W and dW/dx;
//! 3. [`summation_density`](crate::summation_density) (Eq. (22)) or
//!    [`continuity_density`](crate::continuity_density) (Sec. 4.1.2);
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
//! Input: the state and the parameters. Output: the rates SPHM leaves in `tip`
//! ([`Rates`]), `tip.dt` when it is adaptive, and the state's new rho (summation
//! density), p, c, h and virtual particles.

use crate::art_heat::art_heat;
use crate::art_visc::art_visc;
use crate::av_vel::av_vel;
use crate::continuity_density::continuity_density;
use crate::dam_collapse_virtual_part::dam_collapse_virtual_part;
use crate::direct_find::{direct_find, Pairs};
use crate::external_force::external_force;
use crate::hsml_update::hsml_update;
use crate::internal_force::internal_force;
use crate::kernel::SmoothingKernel;
use crate::link_list::link_list;
use crate::parameters::{Example, Layout, Nnps, Parameters, Sle, TsType};
use crate::particles::Particles;
use crate::summation_density::summation_density;
use crate::virt_part::virt_part;
use crate::viscosity::viscosity;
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
/// `geom`. `dt` (`tip.dt`) is replaced when the time step is adaptive.
pub fn single_step<const D: usize>(
    geom: &mut Particles<D>,
    p: &Parameters,
    dt: &mut f64,
) -> Result<Rates<D>> {
    let (sph, q) = (&p.sph, &p.quirks);
    let (tnp, nrp) = (geom.tnp(), geom.nrp);
    let kernel = smoothing_kernel(p);

    if sph.virtual_part {
        virtual_particles(geom, p.example, q.layout);
    }
    let ia = search(geom, &kernel, sph.NNPS, sph.max_nia)?;
    let mut drhodt = Vec::new();
    if sph.sum_density {
        summation_density(geom, &ia, &kernel, sph.normalized_density);
    } else {
        drhodt = continuity_density(geom, &ia, q.continuity_sign_flipped);
    }
    let eta = viscosity(geom);
    let int = internal_force(geom, &eta, &ia, sph, &p.flp, q.isothermal_sound_speed);
    let zero = || vec![[0.0; D]; tnp];
    let (art_dvdt, art_visc_dedt, max_phi_ij) = if sph.visc_artificial {
        let av = art_visc(geom, &ia, sph.alpha, sph.beta);
        (av.dvdt, av.dedt, av.max_phi)
    } else {
        (zero(), vec![0.0; tnp], 0.0)
    };
    let (ext_dvdt, magnitude_ext_dvdt) = if sph.ext_force {
        let ext = external_force(geom, &ia, sph);
        (ext.dvdt, ext.magnitude)
    } else {
        (zero(), vec![0.0; tnp])
    };
    match p.tip.ts_type {
        TsType::Fixed => {}
        TsType::Monaghan1992 => {
            *dt = adaptive_dt_monaghan_1992(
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
    // The totals, real particles only.
    let dvdt = (0..nrp)
        .map(|i| std::array::from_fn(|d| int.dvdt[i][d] + ext_dvdt[i][d] + art_dvdt[i][d]))
        .collect();
    let dedt = (0..nrp)
        .map(|i| int.dedt[i] + art_visc_dedt[i] + art_heat[i])
        .collect();
    Ok(Rates {
        dvdt,
        dedt,
        drhodt,
        avg_v,
    })
}

/// The interacting pairs: `direct_find` (`sph.NNPS = 1`) or `link_list` (`= 2`).
pub fn search<const D: usize>(
    geom: &Particles<D>,
    kernel: &SmoothingKernel,
    nnps: Nnps,
    max_nia: usize,
) -> Result<Pairs<D>> {
    match nnps {
        Nnps::Direct => direct_find(geom, kernel, max_nia),
        Nnps::LinkList => link_list(geom, kernel, max_nia),
    }
}

/// The virtual particles of `example`, placed again (SPHM `single_step`: `switch
/// sph.example, case 2 shear_cavity_virtual_part, case 3 dam_collapse_virtual_part`),
/// when the state has any. The other examples have none (SPHM stops with "Unknown
/// example."; the configuration refuses `sph.virtual_part` for them).
pub fn virtual_particles<const D: usize>(
    geom: &mut Particles<D>,
    example: Example,
    layout: Layout,
) {
    if D != 2 || geom.nvp == 0 {
        return;
    }
    match example {
        Example::ShearCavity => virt_part(geom, layout),
        Example::DamCollapse => dam_collapse_virtual_part(geom, layout),
        Example::ShockTube
        | Example::Box3d
        | Example::HydrostaticTank
        | Example::HydrostaticTank3d
        | Example::FloatingBox
        | Example::FloatingBox3d => {}
    }
}

/// `tip.ts_type = 2` (SPHM paper Sec. 5.4.1, the formulation of [Mon89, Mon92]: Monaghan
/// 1989, 1992; Liu & Liu p. 142):
/// dt = min(0.4 dt_cv, 0.25 dt_f), dt_cv = min_i h_i / (c_i + 0.6 (alpha c_i + beta max phi)),
/// dt_f = min_i sqrt(h_i / |f_i|), over all particles (|f_i| = 0 gives no limit).
pub fn adaptive_dt_monaghan_1992<const D: usize>(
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
