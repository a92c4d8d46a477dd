//! Ports no original routine: initial state of `box-3d`: a 3D smoke case that neither
//! original ships.
//!
//! A cube of side 1e-3 m holding 6 x 6 x 6 artificial-water particles on a cell-centred
//! lattice, moving as a Taylor-Green vortex
//! v = U (sin kx cos ky cos kz, -cos kx sin ky cos kz, 0), k = 2 pi / L, U = 1e-3 m/s,
//! with no walls. It exercises the 3D branches of every module (kernels, deviator,
//! viscous force, artificial viscosity) and is pinned by a snapshot in `golden/`.
//!
//! Output: the particles.

use crate::examples::shear_cavity::{E0, RHO0};
use crate::particles::{Particles, WATER};
use std::f64::consts::PI;

/// Particles per side.
pub const N_SIDE: usize = 6;
/// Side of the cube (m).
pub const SIDE: f64 = 1e-3;
/// Velocity amplitude (m/s).
pub const U: f64 = 1e-3;
/// Smoothing length in units of the lattice spacing.
pub const H_OVER_DX: f64 = 1.2;

/// The initial particles.
pub fn box_3d() -> Particles<3> {
    let n = N_SIDE;
    let mut p = Particles::zeros(n * n * n, 0);
    let dx = SIDE / n as f64;
    let k = 2.0 * PI / SIDE;
    let mut idx = 0;
    for i in 0..n {
        for j in 0..n {
            for l in 0..n {
                let (x, y, z) = (
                    dx / 2.0 + i as f64 * dx,
                    dx / 2.0 + j as f64 * dx,
                    dx / 2.0 + l as f64 * dx,
                );
                p.x[idx] = [x, y, z];
                p.v[idx] = [
                    U * (k * x).sin() * (k * y).cos() * (k * z).cos(),
                    -U * (k * x).cos() * (k * y).sin() * (k * z).cos(),
                    0.0,
                ];
                p.rho[idx] = RHO0;
                p.mass[idx] = dx * dx * dx * RHO0;
                p.e[idx] = E0;
                p.part_type[idx] = WATER;
                p.hsml[idx] = H_OVER_DX * dx;
                idx += 1;
            }
        }
    }
    p
}
