//! # sphm: Smoothed Particle Hydrodynamics, ported from SPHM and Liu & Liu
//!
//! A faithful Rust port of SPHM (Marco Sutti's MATLAB package; paper "SPHM: a MATLAB
//! package for Smoothed Particle Hydrodynamics simulations", 2022) and of the Fortran 77
//! code of G. R. Liu and M. B. Liu (*Smoothed Particle Hydrodynamics: a meshfree particle
//! method*, 2003) that SPHM itself ports.
//!
//! Three layers, and the methods the originals lack beside them:
//!
//! - **The literal port**, the modules at the top of the crate: one per routine of the
//!   originals, named after it, each a plain loop in the originals' order beside its
//!   original, citing the paper's section and equation. `single_step` and
//!   `time_integration` read beside SPHM's `single_step.m` and `time_integration.m`. It
//!   imports none of the other layers.
//! - **What the originals lack**, a layer of its own, split by where it comes from:
//!   [`paper`] (what the SPHM paper describes and neither original implements: the
//!   boundary forces of Secs. 6.3.1-6.3.4, the floating bodies of Sec. 8), [`beyond`]
//!   (methods of the wider literature: Tait's equation of state, dummy walls and bodies
//!   after Adami et al. 2012, Morris' viscosity, shifting, the kernel-gradient correction,
//!   density diffusion), [`scene`] (the geometry of the scenes neither original has: walls,
//!   tanks, the water column, body placement), and [`scheme`]: the keys of these methods
//!   and the extended step as an ordered list of named passes, chosen from the
//!   configuration, in which SPHM's calls keep their order.
//! - **The engine**, [`engine`]: the fast engine, free of the originals' arithmetic (a
//!   Verlet list, SIMD kernels, fused passes, parallel parts), held to the literal routines
//!   field by field by the tests; `engine = "fast" | "literal"` picks what steps a run.
//! - **The application**, [`app`]: configuration and profiles, the run driver, output,
//!   restart, comparison, validation, benchmarks and plots.
//!
//! | paper | module |
//! |---|---|
//! | Secs. 2.1-2.2, Eqs. (1)-(2): kernel, support domain | [`kernel`], [`direct_find`] (`sph.NNPS = 1`), [`link_list`] (`= 2`) |
//! | Eq. (22) summation density | [`summation_density`] |
//! | Sec. 4.1.2 continuity density | [`continuity_density`] |
//! | Sec. 3.5, Eq. (19) ideal gas; artificial water p = c^2 rho | [`eos`] |
//! | Eqs. (23), (24), Sec. 4.4 internal forces and energy | [`internal_force`], [`viscosity`] |
//! | Sec. 5.1 artificial viscosity | [`art_visc`] |
//! | Sec. 5.2 artificial heat | [`art_heat`], [`velocity_divergence`] |
//! | Sec. 5.3, Eq. (25) smoothing length | [`hsml_update`] |
//! | Sec. 5.4 time step, leap-frog | [`time_integration`], [`single_step`] |
//! | Sec. 6.1 virtual particles of type I (Fig. 6); Secs. 6.2-6.3 boundary forces, SPHM's form | [`virt_part`], [`external_force`] |
//! | Sec. 7.1 shock tube; exact Sod solution | [`examples::shock_tube`], [`shocktube_exact`] |
//! | Sec. 7.2 shear cavity | [`examples::shear_cavity`], [`virt_part`] |
//! | (not in the paper) SPHM's dam collapse, example 3 | [`examples::dam_collapse`], [`dam_collapse_virtual_part`] |
//! | (not in the paper) XSPH | [`av_vel`] |
//! | the parameters (`geom`, `sph`, `tip`, `flp`, quirks) | [`parameters`] |
//! | **paper, in neither original:** Secs. 6.3.1-6.3.4, Eqs. (26)-(30) as printed; radial force | [`paper::boundary_force`] |
//! | Sec. 8, Eqs. (31)-(33) floating rigid bodies, 2D; 3D with the inertia tensor | [`paper::body`], [`paper::rigid_body`], [`paper::rigid_body_3d`], [`paper::boundary_body_3d`] |
//! | Sec. 3.5.2 Tait equation (B of Eq. (20)) | [`beyond::tait`] |
//! | **beyond the paper:** dummy wall and body particles, Adami, Hu & Adams 2012 | [`beyond::ghost_part`], [`beyond::dummy_body`], [`beyond::dummy_body_3d`] |
//! | Morris, Fox & Zhu 1997 viscosity; Sun et al. 2017 shifting | [`beyond::laminar_viscosity`], [`beyond::shifting`] |
//! | kernel-gradient correction, Bonet & Lok 1999; density diffusion, Molteni & Colagrossi 2009 | [`beyond::kernel_correction`], [`beyond::density_diffusion`] |
//! | Sec. 6.1 mirror particles closing a tube's ends (Libersky et al. 1993); artificial conductivity, Price 2008 | [`beyond::mirror_ends`], [`beyond::artificial_conductivity`] |
//! | walls as geometry, tanks, the water column, body placement | [`scene::wall`], [`scene::walls`], [`scene::bodies`], [`scene::bodies_3d`] |
//! | the extensions' keys; the extended step as named passes | [`scheme::keys`], [`scheme::passes`], [`scheme::step`] |
//!
//! `docs/guide.md` walks through the paper section by section with these modules.

// Index loops over particles and dimensions read like the equations they compute.
#![allow(clippy::needless_range_loop)]

pub mod art_heat;
pub mod art_visc;
pub mod av_vel;
pub mod continuity_density;
pub mod dam_collapse_virtual_part;
pub mod direct_find;
pub mod eos;
pub mod examples;
pub mod external_force;
pub mod hsml_update;
pub mod input;
pub mod internal_force;
pub mod kernel;
pub mod link_list;
pub mod parameters;
pub mod particles;
pub mod shocktube_exact;
pub mod single_step;
pub mod summation_density;
pub mod time_integration;
pub mod velocity_divergence;
pub mod virt_part;
pub mod viscosity;

pub mod beyond;
pub mod paper;
pub mod scene;
pub mod scheme;

pub mod app;
pub mod engine;
