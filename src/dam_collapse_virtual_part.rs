//! Ports SPHM `examples/dam_collapse_virtual_part.m` (no counterpart in Liu & Liu's
//! Fortran). SPHM paper Sec. 6.1: type I virtual particles on the walls, here at a
//! quarter of the lattice spacing, vps = rps/4 = 0.3125 m, at rest: a floor y = 0 over
//! x = 0 .. 75, a left wall x = 0 up to y = 27.5, and a bar tilted at 45 degrees from
//! (50, 0) to (52.5, 2.5). All get rho = 1000, m = rho rps^2 (the real particles' mass,
//! though they are 4 times denser along a wall), p = 0, e = 357.1, h = rps, type -1
//! (SPHM: `-flp.fluid_type`), and a unit wall normal pointing into the fluid (this port's
//! addition, for boundary-force options 2 and 3, which SPHM cannot run).
//!
//! Virtual (boundary) particles of SPHM's dam collapse, regenerated at every step.
//!
//! SPHM sizes the block by `nvp = 75/vps + 27.5/vps + 2.5/vps` = 240 + 88 + 8 = 336, but
//! its three strides write 240 + 89 + 9 = 338 particles into it, each wall starting on the
//! last index of the one before (`quirks.layout`):
//!
//! - `sphm`, as SPHM's code does: the floor fills indices 1..240 (x = 0 .. 239 vps); the
//!   left wall (y = 0 .. 88 vps) starts at index 240 and overwrites the floor's last
//!   particle (74.6875, 0) with (0, 0); the bar (s = 0 .. 8) starts at index 328 and
//!   overwrites the wall's top (0, 27.5) with (50, 0). So (0, 0) and (50, 0) are each
//!   held by two particles at the same place (the floor's x = 0 and x = 160 vps), the
//!   floor ends at x = 74.375 and the wall at y = 27.1875; every index is written, none
//!   stays zero;
//! - `liu` (Liu & Liu have no dam collapse: every wall particle once, the count SPHM
//!   sized): the floor x = 0 .. 239 vps, the wall y = 1 .. 88 vps, the bar s = 1 .. 8,
//!   336 distinct particles.
//!
//! Input: the layout. Output: rows `nrp..` of the particles, and `virt_part_spac`.

use crate::examples::dam_collapse::{rps, E0, RHO0};
use crate::parameters::Layout;
use crate::particles::{Particles, GAS};
use std::f64::consts::FRAC_1_SQRT_2;

/// Length of the floor y = 0 (m).
pub const FLOOR_LENGTH: f64 = 75.0;
/// Height of the left wall x = 0 (m).
pub const WALL_HEIGHT: f64 = 27.5;
/// Horizontal (and vertical) span of the tilted bar (m).
pub const BAR_SPAN: f64 = 2.5;
/// x of the bar's foot on the floor (m).
pub const BAR_X0: f64 = 50.0;
/// Real particle spacing over virtual particle spacing (SPHM `geom.vps = geom.rps/4`).
pub const RPS_OVER_VPS: f64 = 4.0;

/// `geom.vps`: the spacing of the virtual particles.
pub fn vps() -> f64 {
    rps() / RPS_OVER_VPS
}

/// Intervals of `vps` in a length that holds a whole number of them (SPHM writes
/// `75/geom.vps` and uses it as an index).
fn intervals(length: f64) -> usize {
    (length / vps()) as usize
}

/// `geom.nvp`: 75/vps + 27.5/vps + 2.5/vps = 336 (both layouts).
pub fn nvp() -> usize {
    intervals(FLOOR_LENGTH) + intervals(WALL_HEIGHT) + intervals(BAR_SPAN)
}

/// The unit normal of the floor, the left wall and the bar, into the fluid.
const FLOOR_NORMAL: [f64; 2] = [0.0, 1.0];
const WALL_NORMAL: [f64; 2] = [1.0, 0.0];
const BAR_NORMAL: [f64; 2] = [-FRAC_1_SQRT_2, FRAC_1_SQRT_2];

/// Overwrite rows `nrp..` of `geom` with the virtual particles (SPHM
/// `[geom, sph, flp] = dam_collapse_virtual_part(geom, sph, flp)`).
pub fn dam_collapse_virtual_part<const D: usize>(geom: &mut Particles<D>, layout: Layout) {
    let rps = rps();
    let vps = vps();
    let nrp = geom.nrp;
    let (n_floor, n_wall, n_bar) = (
        intervals(FLOOR_LENGTH),
        intervals(WALL_HEIGHT),
        intervals(BAR_SPAN),
    );
    let mut place = |n: usize, x: [f64; 2], normal: [f64; 2]| {
        geom.x[nrp + n] = std::array::from_fn(|d| x[d]);
        geom.v[nrp + n] = [0.0; D];
        geom.unit_normal[n] = std::array::from_fn(|d| normal[d]);
    };
    match layout {
        Layout::Sphm => {
            // LOWER BOUNDARY: stride1 = 1:75/vps at indices nrp + stride1.
            for s in 1..=n_floor {
                place(s - 1, [vps * (s - 1) as f64, 0.0], FLOOR_NORMAL);
            }
            // LEFT BOUNDARY: stride2 = 0:27.5/vps at indices nrp + 75/vps + stride2.
            for s in 0..=n_wall {
                place(n_floor + s - 1, [0.0, vps * s as f64], WALL_NORMAL);
            }
            // TILTED BAR: stride3 = 0:2.5/vps at nrp + 75/vps + 27.5/vps + stride3.
            for s in 0..=n_bar {
                let (x, y) = (BAR_X0 + vps * s as f64, vps * s as f64);
                place(n_floor + n_wall + s - 1, [x, y], BAR_NORMAL);
            }
        }
        Layout::Liu => {
            for s in 0..n_floor {
                place(s, [vps * s as f64, 0.0], FLOOR_NORMAL);
            }
            for s in 1..=n_wall {
                place(n_floor + s - 1, [0.0, vps * s as f64], WALL_NORMAL);
            }
            for s in 1..=n_bar {
                let (x, y) = (BAR_X0 + vps * s as f64, vps * s as f64);
                place(n_floor + n_wall + s - 1, [x, y], BAR_NORMAL);
            }
        }
    }
    // The physical variables of every virtual particle, in SPHM's order.
    for i in nrp..geom.tnp() {
        geom.rho[i] = RHO0;
        geom.mass[i] = geom.rho[i] * (rps * rps);
        geom.p[i] = 0.0;
        geom.e[i] = E0;
        geom.part_type[i] = -GAS;
        geom.hsml[i] = rps;
    }
    geom.virt_part_spac = vps;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::dam_collapse::{dam_collapse, NP};

    fn layout(l: Layout) -> Particles<2> {
        let mut p = dam_collapse(nvp());
        dam_collapse_virtual_part(&mut p, l);
        p
    }

    /// The virtual particles at `at`, by 0-based index among the virtual ones.
    fn held_by(p: &Particles<2>, at: [f64; 2]) -> Vec<usize> {
        (p.nrp..p.tnp())
            .filter(|&i| p.x[i] == at)
            .map(|i| i - p.nrp)
            .collect()
    }

    #[test]
    fn counts_are_those_sphm_sizes() {
        assert_eq!(vps(), 0.3125);
        assert_eq!(
            (
                intervals(FLOOR_LENGTH),
                intervals(WALL_HEIGHT),
                intervals(BAR_SPAN)
            ),
            (240, 88, 8)
        );
        assert_eq!(nvp(), 336);
        let p = layout(Layout::Sphm);
        assert_eq!((p.nrp, p.nvp), (NP * NP, 336));
    }

    #[test]
    fn sphm_layout_overwrites_two_indices() {
        let p = layout(Layout::Sphm);
        let nrp = p.nrp;
        // Index 240 (1-based; 239 here) is the left wall's foot, not the floor's end.
        assert_eq!(p.x[nrp + 239], [0.0, 0.0]);
        assert!(held_by(&p, [74.6875, 0.0]).is_empty());
        assert_eq!(p.x[nrp + 238], [74.375, 0.0]);
        // Index 328 is the bar's foot, not the wall's top.
        assert_eq!(p.x[nrp + 327], [50.0, 0.0]);
        assert!(held_by(&p, [0.0, 27.5]).is_empty());
        assert_eq!(p.x[nrp + 326], [0.0, 27.1875]);
        // Two particles each at (0, 0) and (50, 0): the floor's and the wall's or bar's.
        assert_eq!(held_by(&p, [0.0, 0.0]), vec![0, 239]);
        assert_eq!(held_by(&p, [50.0, 0.0]), vec![160, 327]);
        assert_eq!(p.x[p.tnp() - 1], [52.5, 2.5]);
        // Every other place once: 336 indices, 334 places.
        let mut places: Vec<[u64; 2]> = p.x[nrp..]
            .iter()
            .map(|x| [x[0].to_bits(), x[1].to_bits()])
            .collect();
        places.sort();
        places.dedup();
        assert_eq!(places.len(), 334);
        for i in nrp..p.tnp() {
            assert_eq!(p.part_type[i], -GAS);
            assert_eq!((p.rho[i], p.mass[i], p.e[i]), (1000.0, 1562.5, 357.1));
            assert_eq!((p.hsml[i], p.p[i], p.v[i]), (1.25, 0.0, [0.0, 0.0]));
        }
        assert_eq!(p.virt_part_spac, 0.3125);
    }

    #[test]
    fn liu_layout_places_every_wall_particle_once() {
        let p = layout(Layout::Liu);
        let mut places: Vec<[u64; 2]> = p.x[p.nrp..]
            .iter()
            .map(|x| [x[0].to_bits(), x[1].to_bits()])
            .collect();
        places.sort();
        places.dedup();
        assert_eq!(places.len(), 336);
        for at in [
            [74.6875, 0.0],
            [0.0, 27.5],
            [0.0, 0.0],
            [50.0, 0.0],
            [52.5, 2.5],
        ] {
            assert_eq!(held_by(&p, at).len(), 1, "{at:?}");
        }
    }
}
