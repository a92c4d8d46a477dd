//! Ports SPHM `examples/shock_tube.m` and Liu & Liu `input.f` (subroutine `shock_tube`;
//! book Example 3.6, p. 94). SPHM paper Sec. 7.1: 400 particles on [-0.6, 0.6], 320 of
//! spacing dx/4 on the left (rho = 1, p = 1, e = 2.5) and 80 of spacing dx = 0.6/80 on
//! the right (rho = 0.25, p = 0.1795, e = 1.795), all at rest, m = 0.75/400, h = 2 dx.
//!
//! Initial state of the 1D Sod shock tube.
//!
//! Input: the number of particles and the layout. Output: the particles.

use crate::parameters::Layout;
use crate::particles::{Particles, GAS};

/// Length of each half of the tube.
pub const TUBE_LENGTH: f64 = 0.6;
/// Real particles in the high-density half.
pub const N_LEFT: usize = 320;
/// Real particles in the low-density half.
pub const N_RIGHT: usize = 80;
/// Liu & Liu's `hsml(i) = 0.015`.
const LIU_HSML: f64 = 0.015;
/// Particles left of this position start in the high-pressure state.
const INTERFACE: f64 = 1e-8;
/// Total mass of the tube (both originals' `mass(i) = 0.75/400`, times 400).
const TOTAL_MASS: f64 = 0.75;
/// Left state (rho, p, e) and right state.
const LEFT: (f64, f64, f64) = (1.0, 1.0, 2.5);
const RIGHT: (f64, f64, f64) = (0.25, 0.1795, 1.795);

/// The initial particles: `nrp` of them (400 in both originals; any multiple of 5, with
/// 4/5 on the dense side), h = 2 dx of the sparse side. The `liu` layout takes Liu &
/// Liu's literal h = 0.015 at nrp = 400 instead of SPHM's `2 * geom.part_spac`.
pub fn shock_tube(nrp: usize, layout: Layout) -> Particles<1> {
    let n_right = nrp / 5;
    let n_left = nrp - n_right;
    let mut p = Particles::zeros(nrp, 0);
    let part_spac = TUBE_LENGTH / n_right as f64;
    let hsml = if layout == Layout::Liu && nrp == N_LEFT + N_RIGHT {
        LIU_HSML
    } else {
        2.0 * part_spac
    };
    for i in 0..nrp {
        p.mass[i] = TOTAL_MASS / nrp as f64;
        p.hsml[i] = hsml;
        p.part_type[i] = GAS;
        p.x[i][0] = if i < n_left {
            -TUBE_LENGTH + part_spac / 4.0 * i as f64
        } else {
            part_spac * (i - n_left + 1) as f64
        };
        let (rho, pressure, e) = if p.x[i][0] <= INTERFACE { LEFT } else { RIGHT };
        p.rho[i] = rho;
        p.p[i] = pressure;
        p.e[i] = e;
    }
    p
}
