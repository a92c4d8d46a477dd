//! # sphm: Smoothed Particle Hydrodynamics, ported from SPHM and Liu & Liu
//!
//! A faithful Rust port of SPHM (Marco Sutti's MATLAB package; paper "SPHM: a MATLAB
//! package for Smoothed Particle Hydrodynamics simulations", 2022) and of the Fortran 77
//! code of G. R. Liu and M. B. Liu (*Smoothed Particle Hydrodynamics: a meshfree particle
//! method*, 2003) that SPHM itself ports.
//!
//! Three layers:
//!
//! - **The literal port**, the modules at the top of the crate: one per routine of the
//!   originals, named after it, each a plain loop in the originals' order beside its
//!   original, citing the paper's section and equation. It imports neither of the others.
//! - **The engine**, [`engine`]: the fast engine, free of the originals' arithmetic (a
//!   Verlet list, SIMD kernels, fused passes, parallel parts), held to the literal routines
//!   field by field by the tests; `engine = "fast" | "literal"` picks what steps a run.
//! - **The application**, [`app`]: configuration and profiles, the run driver, output,
//!   restart, comparison, validation, benchmarks and plots.
//!
//! | paper | literal module |
//! |---|---|
//! | Sec. 2.2 support domain; kernels | [`direct_find`] (`sph.NNPS = 1`), [`link_list`] (`= 2`), [`kernel`] |
//! | Eq. (22) summation density | [`summation_density`] |
//! | Sec. 4.1.2 continuity density | [`continuity_density`] |
//! | Eqs. (19), (20)-(21) EOS | [`eos`] |
//! | Eqs. (23), (24), Sec. 4.4 internal forces and energy | [`internal_force`], [`viscosity`] |
//! | Sec. 5.1 artificial viscosity | [`art_visc`] |
//! | Sec. 5.2 artificial heat | [`art_heat`], [`velocity_divergence`] |
//! | Sec. 5.3, Eq. (25) smoothing length | [`hsml_update`] |
//! | Sec. 5.4 time step, leap-frog | [`time_integration`], [`single_step`] |
//! | Secs. 6.1-6.3, Eqs. (26)-(28) virtual particles, boundary forces | [`virt_part`], [`external_force`] |
//! | Sec. 7.1 shock tube; exact Sod solution | [`examples::shock_tube`], [`shocktube_exact`] |
//! | Sec. 7.2 shear cavity | [`examples::shear_cavity`], [`virt_part`] |
//! | (not in the paper) SPHM's dam collapse, example 3 | [`examples::dam_collapse`], [`dam_collapse_virtual_part`] |
//! | (not in the paper) XSPH | [`av_vel`] |
//! | Sec. 6 walls as geometry; Sec. 6.1 ghost (dummy) particles, Adami et al. 2012 | [`walls`], [`ghost_part`] |
//! | Secs. 6.3.1-6.3.4, Eqs. (26)-(30) as printed; radial force | [`boundary_force`] |
//! | Sec. 8, Eqs. (31)-(33) floating rigid bodies (2D) | [`rigid_body`]; dummy-particle bodies (Adami et al. 2012) [`dummy_body`] |
//! | Sec. 8 in 3D, Eq. (32) with the inertia tensor | [`rigid_body_3d`], [`dummy_body_3d`], [`boundary_body_3d`], [`body_scene_3d`] |
//! | (not in the paper) Morris et al. 1997 viscosity; Sun et al. 2017 shifting | [`laminar_viscosity`], [`shifting`] |
//! | (not in the paper) kernel-gradient correction, Bonet & Lok 1999 | [`kernel_correction`] |
//! | the parameters (`geom`, `sph`, `tip`, `flp`, quirks) | [`parameters`] |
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
