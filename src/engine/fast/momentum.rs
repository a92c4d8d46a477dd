//! Ports no original routine. Pass (C): momentum and energy in one pass over the pairs: the pressure term (SPHM
//! paper Eqs. (23)-(24), either pressure form), the viscous stress eta D' / rho^2 of both
//! partners as one symmetric tensor a particle, Monaghan's artificial viscosity (Sec.
//! 5.1), both energy terms as one factor a pair; or Morris' viscosity (Morris, Fox & Zhu
//! 1997, `sph.visc_form = 2`) in place of the stress.
//!
//! Ports the arithmetic of [`crate::internal_force`], [`crate::art_visc`] and
//! [`crate::beyond::laminar_viscosity`] over the engine's pairs: each pair's term once for both
//! partners, four pairs of a row at a time over per-particle records (the cavity's case
//! in explicit AVX2 lanes where the CPU has them: the same operations, the same bits).
//!
//! Input: x, v, p, rho, c, h, m, the stress (or eta), the pairs' F (or the corrected
//! gradients). Output: dv/dt and de/dt of every particle (`out_c`, `D + 1` a particle).

use super::access::{fill_records, nt, pair_view, tix};
use super::parts::{fill, per_block, run_lanes, run_rows, L};
use super::state::FastEngine;
use crate::particles::Particles;

/// Where a momentum record (`D` dimensions) holds its fields after x and v (D numbers
/// each): the pressure factor, 1/rho, rho, c, h, m, then the stress (or eta).
pub const fn momentum_offsets(d: usize) -> [usize; 7] {
    let o = 2 * d;
    [o, o + 1, o + 2, o + 3, o + 4, o + 5, o + 6]
}

/// The viscous term of the momentum pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viscous {
    None,
    /// The deviator's stress (pass (B)).
    Deviator,
    /// Morris' form.
    Morris,
}

impl<const D: usize> FastEngine<D> {
    /// (C) over the rows `0..rows`: `pa2` the second pressure form, `av` the artificial
    /// viscosity's alpha and beta, `kc` the corrected gradients.
    pub(super) fn momentum(
        &mut self,
        g: &Particles<D>,
        rows: usize,
        pa2: bool,
        viscous: Viscous,
        av: Option<(f64, f64)>,
        kc: bool,
    ) {
        let tnp = g.tnp();
        let (rho, p) = (&g.rho[..], &g.p[..]);
        if pa2 {
            fill(&mut self.s.pf, tnp, |n| p[n] / (rho[n] * rho[n]));
        } else {
            fill(&mut self.s.inv_rho, tnp, |n| 1.0 / rho[n]);
        }
        if viscous == Viscous::Deviator {
            let nt = nt(D);
            let (eta, s) = (&self.eta, &mut self.s);
            let fb = nt + 1;
            s.stress.resize(tnp * nt, 0.0);
            let b = &s.out_b;
            per_block(&mut s.stress, nt, |first, block| {
                for (k, st) in block.chunks_exact_mut(nt).enumerate() {
                    let n = first + k;
                    let f = if pa2 {
                        eta[n] / (rho[n] * rho[n])
                    } else {
                        eta[n]
                    };
                    for c in 0..nt {
                        st[c] = 2.0 * f * b[n * fb + c];
                    }
                }
            });
        }
        let (alpha, beta) = av.unwrap_or((0.0, 0.0));
        let on = av.is_some();
        macro_rules! go {
            ($pa2:literal, $vk:literal, $av:literal) => {
                self.momentum_d::<$pa2, $vk, $av>(g, rows, kc, alpha, beta)
            };
        }
        match (pa2, viscous, on) {
            (true, Viscous::None, true) => go!(true, 0, true),
            (true, Viscous::None, false) => go!(true, 0, false),
            (true, Viscous::Deviator, true) => go!(true, 1, true),
            (true, Viscous::Deviator, false) => go!(true, 1, false),
            (true, Viscous::Morris, true) => go!(true, 2, true),
            (true, Viscous::Morris, false) => go!(true, 2, false),
            (false, Viscous::None, true) => go!(false, 0, true),
            (false, Viscous::None, false) => go!(false, 0, false),
            (false, Viscous::Deviator, true) => go!(false, 1, true),
            (false, Viscous::Deviator, false) => go!(false, 1, false),
            (false, Viscous::Morris, true) => go!(false, 2, true),
            (false, Viscous::Morris, false) => go!(false, 2, false),
        }
    }

    fn momentum_d<const PA2: bool, const VK: u8, const AV: bool>(
        &mut self,
        g: &Particles<D>,
        rows: usize,
        kc: bool,
        alpha: f64,
        beta: f64,
    ) {
        match (D, kc) {
            (1, false) => self.momentum_f::<2, PA2, VK, AV, false>(g, rows, alpha, beta),
            (2, false) => self.momentum_f::<3, PA2, VK, AV, false>(g, rows, alpha, beta),
            (_, false) => self.momentum_f::<4, PA2, VK, AV, false>(g, rows, alpha, beta),
            (1, true) => self.momentum_f::<2, PA2, VK, AV, true>(g, rows, alpha, beta),
            (2, true) => self.momentum_f::<3, PA2, VK, AV, true>(g, rows, alpha, beta),
            (_, true) => self.momentum_f::<4, PA2, VK, AV, true>(g, rows, alpha, beta),
        }
    }

    fn momentum_f<const F: usize, const PA2: bool, const VK: u8, const AV: bool, const KC: bool>(
        &mut self,
        g: &Particles<D>,
        rows: usize,
        alpha: f64,
        beta: f64,
    ) {
        match D {
            1 | 2 => self.momentum_r::<F, 16, PA2, VK, AV, KC>(g, rows, alpha, beta),
            _ => self.momentum_r::<F, 24, PA2, VK, AV, KC>(g, rows, alpha, beta),
        }
    }

    /// (C) with each particle's inputs in one record of `R` numbers (one bounds check
    /// and two or three cache lines a partner): x, v, p/rho^2 (PA2) or p (PA1), 1/rho,
    /// rho, c, h, m, then 2 eta D'/rho^2 (or 2 eta D').
    fn momentum_r<
        const F: usize,
        const R: usize,
        const PA2: bool,
        const VK: u8,
        const AV: bool,
        const KC: bool,
    >(
        &mut self,
        g: &Particles<D>,
        rows: usize,
        alpha: f64,
        beta: f64,
    ) {
        let tnp = g.tnp();
        let (x, v) = (g.x.as_flattened(), g.v.as_flattened());
        let (mass, rho, c, h) = (&g.mass[..], &g.rho[..], &g.c[..], &g.hsml[..]);
        let s = &mut self.s;
        let pf: &[f64] = if PA2 { &s.pf } else { &g.p };
        let nt = nt(D);
        let [o_pf, o_ir, o_rho, o_c, o_h, o_m, o_s] = momentum_offsets(D);
        debug_assert!(o_s + nt <= R);
        let (inv_rho, stress, eta) = (&s.inv_rho, &s.stress, &self.eta);
        let recs = fill_records::<R>(&mut s.rec, tnp, |n, r| {
            r[..D].copy_from_slice(&x[n * D..n * D + D]);
            r[D..2 * D].copy_from_slice(&v[n * D..n * D + D]);
            r[o_pf] = pf[n];
            r[o_ir] = if PA2 { 1.0 } else { inv_rho[n] };
            r[o_rho] = rho[n];
            r[o_c] = c[n];
            r[o_h] = h[n];
            r[o_m] = mass[n];
            if VK == 1 {
                r[o_s..o_s + nt].copy_from_slice(&stress[n * nt..n * nt + nt]);
            } else if VK == 2 {
                r[o_s] = eta[n];
            }
        });
        let nb = &self.nb;
        let view = pair_view(nb, &s.gc, KC, D);
        #[cfg(target_arch = "x86_64")]
        if D == 2 && PA2 && VK == 1 && AV && !KC && R == 16 && is_x86_feature_detected!("avx2") {
            // The cavity's case in explicit 256-bit lanes (the same operations, the same
            // bits as the generic lanes below).
            let (recs16, _) = recs.as_flattened().as_chunks::<16>();
            run_rows::<F>(
                &nb.part,
                &mut self.bufs,
                &mut s.out_c,
                tnp,
                rows,
                |r0, r1, base, buf| {
                    // SAFETY: the CPU has AVX2 (checked above).
                    unsafe {
                        super::avx2::momentum_rows_2d(view, r0, r1, base, buf, recs16, alpha, beta)
                    }
                },
            );
            return;
        }
        run_lanes::<F, R, KC, _>(
            view,
            &nb.part,
            &mut self.bufs,
            &mut s.out_c,
            tnp,
            rows,
            recs,
            #[inline(always)]
            move |ri: &[f64; R], rj: &[[f64; L]; R], fl: [f64; L], gl: &[[f64; L]; 3]| {
                let [o_pf, o_ir, o_rho, o_c, o_h, o_m, o_s] = momentum_offsets(D);
                let mut ci = [[0.0; L]; F];
                let mut cj = [[0.0; L]; F];
                for l in 0..L {
                    let f = fl[l];
                    let dx: [f64; D] = std::array::from_fn(|d| ri[d] - rj[d][l]);
                    let dw: [f64; D] =
                        std::array::from_fn(|d| if KC { gl[d][l] } else { f * dx[d] });
                    let vij: [f64; D] = std::array::from_fn(|d| ri[D + d] - rj[D + d][l]);
                    let mut vdw = vij[0] * dw[0];
                    for d in 1..D {
                        vdw += vij[d] * dw[d];
                    }
                    let rr = if PA2 { 1.0 } else { ri[o_ir] * rj[o_ir][l] };
                    let mut gp = (ri[o_pf] + rj[o_pf][l]) * rr;
                    if AV {
                        let mut vx = vij[0] * dx[0];
                        let mut r2 = dx[0] * dx[0];
                        for d in 1..D {
                            vx += vij[d] * dx[d];
                            r2 += dx[d] * dx[d];
                        }
                        let hij = 0.5 * (ri[o_h] + rj[o_h][l]);
                        let phi = hij * vx / (r2 + 0.01 * (hij * hij));
                        let cij = 0.5 * (ri[o_c] + rj[o_c][l]);
                        let rhoij = 0.5 * (ri[o_rho] + rj[o_rho][l]);
                        let pi = (beta * phi - alpha * cij) * phi / rhoij;
                        // Only approaching pairs, without a branch (pi is finite).
                        gp += if vx < 0.0 { pi } else { 0.0 };
                    }
                    let mut force: [f64; D] = std::array::from_fn(|d| -gp * dw[d]);
                    let mut de = 0.5 * gp * vdw;
                    if VK == 2 {
                        // Morris et al. (1997): (eta_i + eta_j) x_ij . dW_ij /
                        // (rho_i rho_j (r^2 + 0.01 h_ij^2)) v_ij, and its heat.
                        let mut r2 = dx[0] * dx[0];
                        let mut v2 = vij[0] * vij[0];
                        for d in 1..D {
                            r2 += dx[d] * dx[d];
                            v2 += vij[d] * vij[d];
                        }
                        let hij = 0.5 * (ri[o_h] + rj[o_h][l]);
                        // x_ij . dW_ij (F r^2 for the plain gradient).
                        let xdw = if KC {
                            let mut t = dx[0] * dw[0];
                            for d in 1..D {
                                t += dx[d] * dw[d];
                            }
                            t
                        } else {
                            f * r2
                        };
                        let fm = (ri[o_s] + rj[o_s][l]) * xdw
                            / ((ri[o_rho] * rj[o_rho][l]) * (r2 + 0.01 * (hij * hij)));
                        for d in 0..D {
                            force[d] += fm * vij[d];
                        }
                        de -= 0.5 * fm * v2;
                    }
                    if VK == 1 {
                        for a in 0..D {
                            let mut t = 0.0;
                            for b in 0..D {
                                let ix = o_s + tix::<D>(a, b);
                                t += (ri[ix] + rj[ix][l]) * dw[b];
                            }
                            force[a] += rr * t;
                        }
                    }
                    let (mi, mj) = (ri[o_m], rj[o_m][l]);
                    for d in 0..D {
                        ci[d][l] = mj * force[d];
                        cj[d][l] = -mi * force[d];
                    }
                    ci[D][l] = mj * de;
                    cj[D][l] = mi * de;
                }
                (ci, cj)
            },
        );
    }
}
