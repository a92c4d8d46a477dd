//! Ports SPHM `examples/shear_cavity.m` and Liu & Liu `input.f` (subroutine
//! `shear_cavity`; book Example 4.3, p. 156). SPHM paper Sec. 7.2: a square of side
//! 1e-3 m filled with 40 x 40 water particles on a cell-centred lattice, at rest,
//! rho = 1000, m = dx^2 rho, e = 357.1, h = dx. The virtual particles of the walls are
//! appended by [`crate::virt_part`], which also runs at every step.
//!
//! Initial state of the 2D shear-driven cavity (Re = 1).
//!
//! Input: the number of virtual particles to make room for. Output: the particles.

use crate::particles::{Particles, WATER};

/// Side of the cavity L (m).
pub const SIDE: f64 = 1e-3;
/// Speed of the lid (m/s).
pub const V_INF: f64 = 1e-3;
/// Lattice cells per side (both originals' `mp = 40`).
pub const MP: usize = 40;
/// Density of water at rest (kg/m^3).
pub const RHO0: f64 = 1000.0;
/// Initial specific internal energy.
pub const E0: f64 = 357.1;

/// The initial real particles, with room for `nvp` virtual particles.
pub fn shear_cavity(nvp: usize) -> Particles<2> {
    let nrp = MP * MP;
    let mut p = Particles::zeros(nrp, nvp);
    let dx = SIDE / MP as f64;
    // k = j + i mp: x from the slow index, y from the fast one (MATLAB's X(:)).
    for i in 0..MP {
        for j in 0..MP {
            let k = j + i * MP;
            p.x[k] = [dx / 2.0 + i as f64 * dx, dx / 2.0 + j as f64 * dx];
        }
    }
    for k in 0..nrp {
        p.rho[k] = RHO0;
        p.mass[k] = dx * dx * RHO0;
        p.e[k] = E0;
        p.part_type[k] = WATER;
        p.hsml[k] = dx;
    }
    p
}
