//! Ports the method of Liu & Liu `link_list.f` (subroutine `link_list`, with
//! `init_grid.f` and `grid_geom.f`; book Sec. 4.4.2), not its code; SPHM stops with
//! "Linked-list algorithm not yet implemented!". A nearest-neighbour search with a cell
//! linked list (SPHM paper Sec. 2.2, the support domain): the particles are sorted into
//! square (cubic) cells of side kappa max_i h_i, so that the neighbours of a particle lie
//! in its own cell or the adjacent ones (3^d cells), and only those are tested.
//!
//! Liu & Liu's subroutine takes `hsml(1)` for every particle, sizing the cells and
//! testing r < kappa hsml(1), which is wrong whenever h varies (`sle` 1 or 2), on a fixed
//! 100 x 100 x 1 grid over `param.inc`'s region. This port sizes the cells by the largest
//! h over the particles' bounding box and uses [`direct_find`](crate::direct_find)'s test
//! r_ij < kappa h_ij, and it lists the pairs in `direct_find`'s order (for each i, the
//! j > i in increasing order): the same pairs, W and dW/dx, in the same order, so that
//! every sum downstream is the same as with `sph.NNPS = 1`.
//!
//! Input: the positions and smoothing lengths of all particles. Output: the pairs.

use crate::direct_find::{too_many_interactions, Pairs};
use crate::kernel::{kernel, scale_k, SmoothingKernel};
use crate::particles::{norm, sub, Particles};
use anyhow::{bail, Result};
use std::collections::HashMap;

/// Relative amount by which a cell is wider than the largest support radius, so that the
/// rounding of the cell numbers (a few ulps of the particle's distance from the lower
/// corner, in cells) can never put two particles closer than kappa max h two cells apart.
const CELL_MARGIN: f64 = 1e-9;

/// All interacting pairs, found through the cells.
pub fn link_list<const D: usize>(
    geom: &Particles<D>,
    k: &SmoothingKernel,
    max_nia: usize,
) -> Result<Pairs<D>> {
    let scale_k = scale_k(k.skf);
    let tnp = geom.tnp();
    let max_h = geom.hsml.iter().fold(0.0f64, |a, &b| a.max(b));
    let cell_size = scale_k * max_h * (1.0 + CELL_MARGIN);
    let mut lower = [f64::INFINITY; D];
    for x in &geom.x {
        for d in 0..D {
            lower[d] = lower[d].min(x[d]);
        }
    }
    // The cell of a particle: its position in cells from the lower corner.
    let cell_of = |x: [f64; D]| -> [i64; D] {
        std::array::from_fn(|d| ((x[d] - lower[d]) / cell_size).floor() as i64)
    };
    // Liu & Liu's `celldata`: the particles of each cell, in increasing order.
    let mut cells: HashMap<[i64; D], Vec<usize>> = HashMap::new();
    for i in 0..tnp {
        cells.entry(cell_of(geom.x[i])).or_default().push(i);
    }
    let mut ia = Pairs::default();
    let mut candidates = Vec::new();
    for i in 0..tnp {
        // The particles j > i of the 3^d cells around i's own.
        candidates.clear();
        let home = cell_of(geom.x[i]);
        for offset in 0..3usize.pow(D as u32) {
            let cell: [i64; D] =
                std::array::from_fn(|d| home[d] + (offset / 3usize.pow(d as u32) % 3) as i64 - 1);
            if let Some(members) = cells.get(&cell) {
                candidates.extend(members.iter().copied().filter(|&j| j > i));
            }
        }
        candidates.sort_unstable();
        for &j in &candidates {
            let x_ij = sub(geom.x[i], geom.x[j]);
            let r_ij = norm(x_ij);
            let hsml_ij = 0.5 * (geom.hsml[i] + geom.hsml[j]);
            if r_ij < scale_k * hsml_ij {
                if ia.niap() >= max_nia {
                    bail!(too_many_interactions(max_nia, i, j));
                }
                let (w, dwdx) = kernel(r_ij, x_ij, hsml_ij, k);
                ia.push(i, j, w, dwdx);
            }
        }
    }
    Ok(ia)
}
