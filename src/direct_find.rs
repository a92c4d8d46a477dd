//! Ports SPHM `utilities/direct_find.m` and Liu & Liu `direct_find.f` (subroutine
//! `direct_find`; book Sec. 4.4.1, p. 148). SPHM paper Sec. 2.2 (support domain, Fig. 2):
//! particle j is a neighbour of i when r_ij < kappa h_ij, with h_ij = (h_i + h_j)/2 and
//! kappa = `scale_k` (2 for the cubic spline and the quartic, 3 for Gauss and quintic).
//!
//! Nearest-neighbour particle search by direct comparison of all pairs.
//!
//! Input: the positions and smoothing lengths of all `tnp` particles. Output: SPHM's
//! struct `ia` ([`Pairs`]): the pairs in SPHM's order (i = 1..tnp-1, j = i+1..tnp), with
//! W_ij and dW_ij/dx_i of each from [`kernel`].

use crate::kernel::{kernel, scale_k, SmoothingKernel};
use crate::particles::{norm, sub, Particles};
use anyhow::{bail, Result};

/// The interacting pairs: SPHM's struct `ia` (Liu & Liu's `niac`, `pair_i`, `pair_j`,
/// `w`, `dwdx`). Indices are 0-based.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pairs<const D: usize> {
    /// `ia.pair_i`.
    pub i: Vec<usize>,
    /// `ia.pair_j`.
    pub j: Vec<usize>,
    /// `ia.W_ij`.
    pub w: Vec<f64>,
    /// `ia.dW_ijdx`.
    pub dwdx: Vec<[f64; D]>,
}

impl<const D: usize> Pairs<D> {
    /// `ia.niap`: number of interacting pairs.
    pub fn niap(&self) -> usize {
        self.i.len()
    }

    /// Append pair k = niap + 1.
    pub fn push(&mut self, i: usize, j: usize, w: f64, dwdx: [f64; D]) {
        self.i.push(i);
        self.j.push(j);
        self.w.push(w);
        self.dwdx.push(dwdx);
    }
}

/// All interacting pairs (SPHM `ia = direct_find(geom, sph)`). Fails with SPHM's "Too
/// many interactions" when more than `max_nia` pairs are found.
pub fn direct_find<const D: usize>(
    geom: &Particles<D>,
    k: &SmoothingKernel,
    max_nia: usize,
) -> Result<Pairs<D>> {
    let scale_k = scale_k(k.skf);
    let tnp = geom.tnp();
    let mut ia = Pairs::default();
    for i in 0..tnp.saturating_sub(1) {
        for j in i + 1..tnp {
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

/// SPHM's "Too many interactions", with the pair that did not fit.
pub fn too_many_interactions(max_nia: usize, i: usize, j: usize) -> String {
    format!(
        "too many interactions: more than sph.max_nia = {max_nia} pairs (particle {} with \
         particle {}); raise sph.max_nia",
        i + 1,
        j + 1
    )
}
