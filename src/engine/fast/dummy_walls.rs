//! Ports no original routine. The dummy wall particles' p, rho, c and v from the fluid (Adami, Hu & Adams 2012,
//! Sec. 2.3): the engine's form of [`crate::beyond::ghost_part`].
//!
//! Ports no routine of the originals. The fluid-dummy pairs are the tails of the fluid's
//! rows (the dummy particles come last), summed in row order; then each dummy particle
//! takes Adami's Eqs. (22), (23), (27), (28) as [`crate::beyond::ghost_part`] states them.
//!
//! Input: the pairs' W, the fluid's p, rho, x and v, each dummy particle's wall velocity
//! and normal. Output: p, rho, c and v of the dummy particles (rows `nrp..`).

use super::access::virtual_tail;
use super::neighbours::Neighbours;
use super::parts::per_block2;
use super::plan::DummyPlan;
use crate::beyond::ghost_part::FluidSum;
use crate::beyond::tait::TAIT_RHO0;
use crate::particles::Particles;
use crate::scheme::keys::Slip;

/// Sums of a dummy particle over its fluid partners: W, p W, then rho (x_w - x_f) W and
/// v W (D each; at most 3 dimensions).
pub const GHOST_F: usize = 8;

/// Each virtual particle's sums over its fluid partners ([`GHOST_F`] numbers each, rows
/// `nrp..`), the fluid's p already from the new density.
pub fn ghost_sums<const D: usize>(nb: &Neighbours, g: &Particles<D>, sums: &mut Vec<f64>) {
    let nrp = g.nrp;
    let nvp = g.tnp() - nrp;
    sums.clear();
    sums.resize(nvp * GHOST_F, 0.0);
    for i in 0..nrp {
        let (pi, ri, xi, vi) = (g.p[i], g.rho[i], g.x[i], g.v[i]);
        for (k, w) in virtual_tail(nb, i, nrp) {
            let wk = nb.w[k];
            let s = &mut sums[(w - nrp) * GHOST_F..(w - nrp + 1) * GHOST_F];
            s[0] += wk;
            s[1] += pi * wk;
            for d in 0..D {
                s[2 + d] += ri * (g.x[w][d] - xi[d]) * wk;
                s[2 + D + d] += vi[d] * wk;
            }
        }
    }
}

/// The sums of virtual particle `n` (row `nrp + n`) as the extension layer reads them.
pub fn ghost_sum<const D: usize>(sums: &[f64], n: usize) -> FluidSum<D> {
    let s = &sums[n * GHOST_F..(n + 1) * GHOST_F];
    FluidSum {
        w: s[0],
        p: s[1],
        rho_x: std::array::from_fn(|d| s[2 + d]),
        v: std::array::from_fn(|d| s[2 + D + d]),
    }
}

/// Set the dummy wall particles' state from their sums ([`ghost_sums`]; see the module
/// doc); `skip(w)` names the virtual particles that are not wall particles (a floating
/// body's), left alone.
pub fn dummy_walls<const D: usize>(
    c: &DummyPlan,
    g: &mut Particles<D>,
    wall_v: &[f64],
    wall_n: &[f64],
    sums: &[f64],
    skip: impl Fn(usize) -> bool + Sync,
) {
    let nrp = g.nrp;
    let water = &c.water;
    let rest = water.water(TAIT_RHO0).0;
    // rho and v of each dummy particle, then its p and c of that rho, in parallel tasks.
    per_block2(
        &mut g.rho[nrp..],
        1,
        &mut g.v[nrp..],
        1,
        |first, rho, vel| {
            for (k, (rho, vel)) in rho.iter_mut().zip(vel.iter_mut()).enumerate() {
                let n = first + k;
                if skip(nrp + n) {
                    continue;
                }
                let s = &sums[n * GHOST_F..(n + 1) * GHOST_F];
                let (wv, wn) = (&wall_v[n * D..n * D + D], &wall_n[n * D..n * D + D]);
                let (pressure, v): (f64, [f64; D]) = if s[0] > 0.0 {
                    let pw = (s[1] + c.g * s[2 + D - 1]) / s[0];
                    let vt: [f64; D] = std::array::from_fn(|d| s[2 + D + d] / s[0]);
                    let v = match c.slip {
                        Slip::NoSlip => std::array::from_fn(|d| 2.0 * wv[d] - vt[d]),
                        Slip::FreeSlip => {
                            let mut vn = 0.0;
                            for d in 0..D {
                                vn += (vt[d] - wv[d]) * wn[d];
                            }
                            std::array::from_fn(|d| vt[d] - 2.0 * vn * wn[d])
                        }
                    };
                    (pw, v)
                } else {
                    (rest, std::array::from_fn(|d| wv[d]))
                };
                *rho = water.density_of_pressure(pressure);
                *vel = v;
            }
        },
    );
    let rho = &g.rho;
    per_block2(&mut g.p[nrp..], 1, &mut g.c[nrp..], 1, |first, p, c| {
        for (k, (p, c)) in p.iter_mut().zip(c.iter_mut()).enumerate() {
            let w = nrp + first + k;
            if !skip(w) {
                (*p, *c) = water.water(rho[w]);
            }
        }
    });
}
