//! Ports SPHM `examples/dam_collapse.m` (after Liu & Liu 2003, Example 4.6, p. 161;
//! Liu & Liu's Fortran has no such example, and the SPHM paper does not describe it).
//! A square column of side 25 m holding 20 x 20 particles on a cell-centred lattice of
//! spacing `rps` = 25/20 = 1.25 m, at rest, rho = 1000, m = rps^2 rho, p = 0,
//! e = 357.1, h = rps. The virtual particles of the floor, the left wall and a tilted bar
//! are placed by [`crate::dam_collapse_virtual_part`], at the first step as in SPHM, and
//! again at every step.
//!
//! Initial state of SPHM's dam collapse (SPHM example 3, `sph.example = 3`).
//!
//! What SPHM's script does, kept here (README, "Where SPHM and Liu & Liu differ"):
//!
//! - the comments say "Water" and "water density", but `flp.fluid_type = 1`: the column
//!   is SPHM's **ideal gas** (`p_gas`, p = 0.4 rho e = 142840 Pa at rest), with no
//!   viscosity (`viscosity.m` gives eta only to |type| = 2);
//! - the particles are of type 1, the virtual ones of type -1.
//!
//! Input: the number of virtual particles to make room for. Output: the particles.

use crate::particles::{Particles, GAS};

/// Side of the square column (SPHM `xl`, m).
pub const SIDE: f64 = 25.0;
/// Lattice cells per side (SPHM `np = n - 1` with `n = 21`).
pub const NP: usize = 20;
/// Initial density (kg/m^3; SPHM's "water density").
pub const RHO0: f64 = 1000.0;
/// Initial specific internal energy (SPHM `sph.e = 357.1`).
pub const E0: f64 = 357.1;

/// The real particles' lattice spacing `geom.rps` = xl/np (m).
pub fn rps() -> f64 {
    SIDE / NP as f64
}

/// The initial real particles, with room for `nvp` virtual particles.
pub fn dam_collapse(nvp: usize) -> Particles<2> {
    let nrp = NP * NP;
    let mut p = Particles::zeros(nrp, nvp);
    let rps = rps();
    // meshgrid(rps/2 : rps : xl - rps/2) and X(:), Y(:): k = j + i np, x from the slow
    // index, y from the fast one. (Octave's range computes base + k inc, as here.)
    for i in 0..NP {
        for j in 0..NP {
            let k = j + i * NP;
            p.x[k] = [rps / 2.0 + i as f64 * rps, rps / 2.0 + j as f64 * rps];
        }
    }
    for k in 0..nrp {
        p.rho[k] = RHO0;
        // SPHM: `sph.mass = geom.rps^2 * flp.rho`.
        p.mass[k] = (rps * rps) * RHO0;
        p.p[k] = 0.0;
        p.e[k] = E0;
        p.part_type[k] = GAS;
        p.hsml[k] = rps;
    }
    p
}
