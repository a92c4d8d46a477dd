//! The two ways of running a pair sum: the originals' order, or a parallel gather.
//!
//! Not a routine of either original: every pair pass of SPHM and Liu & Liu
//! (`summation_density`, `internal_force`, `art_visc`, ...) is the loop
//!
//! ```text
//! for k = 1..niap:  out(i_k) += c_i(k);  out(j_k) += c_j(k)
//! ```
//!
//! Each pass here states only its per-pair contributions (c_i, c_j) once, as a closure,
//! and a [`PairLoop`] runs them:
//!
//! - [`PairLoop::Sequential`] (`sph.NNPS = 1`): exactly the loop above, in the pairs'
//!   order, so that every sum is added up in the originals' order (the golden tests
//!   compare these to round-off);
//! - [`PairLoop::Parallel`] (`sph.NNPS = 2`): for each particle n, in parallel, the
//!   contributions of n's pairs in a fixed order (pairs where n is i, by k; then pairs
//!   where n is j, by k). No sum is shared between threads, so the result is bit for bit
//!   the same for any number of threads; only the order of each particle's additions
//!   differs from the sequential loop.

use crate::direct_find::Pairs;
use rayon::prelude::*;

/// Particles per rayon task in a gather (a few thousand pair contributions).
const PARTICLES_PER_TASK: usize = 512;

/// Each particle's pairs, both ways round (a compressed sparse row index of [`Pairs`]).
#[derive(Clone, Debug, Default)]
pub struct Neighbours {
    /// Pairs `as_i[n]..as_i[n+1]` have n as first partner (the pairs are grouped by i).
    as_i: Vec<usize>,
    /// `k_as_j[as_j[n]..as_j[n+1]]` are the pairs with n as second partner, ascending.
    as_j: Vec<usize>,
    k_as_j: Vec<u32>,
}

impl Neighbours {
    /// Index `pairs` (which must be grouped by their first particle, as both searches
    /// return them) for `tnp` particles.
    pub fn build(&mut self, pairs: &Pairs, tnp: usize) {
        let niap = pairs.niap();
        assert!(
            niap <= u32::MAX as usize,
            "more than 2^32 pairs cannot be indexed"
        );
        for (a, b) in [(&mut self.as_i, &pairs.i), (&mut self.as_j, &pairs.j)] {
            a.clear();
            a.resize(tnp + 1, 0);
            for &n in b.iter() {
                a[n + 1] += 1;
            }
            for n in 0..tnp {
                a[n + 1] += a[n];
            }
        }
        debug_assert!(
            pairs.i.windows(2).all(|w| w[0] <= w[1]),
            "pairs not grouped by i"
        );
        self.k_as_j.clear();
        self.k_as_j.resize(niap, 0);
        // Counting sort of the pair indices by j (stable: ascending k in each row), with
        // as_j as the running cursor, shifted back afterwards.
        for (k, &j) in pairs.j.iter().enumerate() {
            self.k_as_j[self.as_j[j]] = k as u32;
            self.as_j[j] += 1;
        }
        for n in (1..=tnp).rev() {
            self.as_j[n] = self.as_j[n - 1];
        }
        self.as_j[0] = 0;
    }
}

/// How the pair passes run (see the module doc).
#[derive(Clone, Copy, Debug)]
pub enum PairLoop<'a> {
    Sequential,
    Parallel(&'a Neighbours),
}

impl PairLoop<'_> {
    /// Add the contributions of every pair to `out`, a flat `(tnp, W)` array.
    /// `f(k, i, j)` returns (c_i, c_j) of pair k, or `None` when the pair adds nothing.
    #[inline(always)]
    pub fn accumulate<const W: usize, F>(self, pairs: &Pairs, out: &mut [f64], f: F)
    where
        F: Fn(usize, usize, usize) -> Option<([f64; W], [f64; W])> + Sync,
    {
        self.accumulate_width::<W, F>(W, pairs, out, f);
    }

    /// The loop of both: contributions are arrays of `M >= width` entries, of which the
    /// first `width` are added to a flat `(tnp, width)` output.
    #[inline(always)]
    fn accumulate_width<const M: usize, F>(self, width: usize, pairs: &Pairs, out: &mut [f64], f: F)
    where
        F: Fn(usize, usize, usize) -> Option<([f64; M], [f64; M])> + Sync,
    {
        match self {
            PairLoop::Sequential => {
                for k in 0..pairs.niap() {
                    let (i, j) = (pairs.i[k], pairs.j[k]);
                    if let Some((ci, cj)) = f(k, i, j) {
                        for w in 0..width {
                            out[i * width + w] += ci[w];
                        }
                        for w in 0..width {
                            out[j * width + w] += cj[w];
                        }
                    }
                }
            }
            PairLoop::Parallel(nb) => {
                out.par_chunks_mut(width)
                    .with_min_len(PARTICLES_PER_TASK)
                    .enumerate()
                    .for_each(|(n, o)| {
                        let mut acc = [0.0; M];
                        acc[..width].copy_from_slice(o);
                        gather(nb, pairs, n, &f, |c| {
                            for w in 0..width {
                                acc[w] += c[w];
                            }
                        });
                        o.copy_from_slice(&acc[..width]);
                    });
            }
        }
    }

    /// As [`accumulate`](Self::accumulate) for two outputs: `a` of width `A` and `b` of
    /// width 1 (an acceleration and an energy rate). `f` returns ((a_i, b_i), (a_j, b_j)).
    #[inline(always)]
    pub fn accumulate2<const A: usize, F>(self, pairs: &Pairs, a: &mut [f64], b: &mut [f64], f: F)
    where
        F: Fn(usize, usize, usize) -> Option<Contribution2<A>> + Sync,
    {
        match self {
            PairLoop::Sequential => {
                for k in 0..pairs.niap() {
                    let (i, j) = (pairs.i[k], pairs.j[k]);
                    if let Some(((ai, bi), (aj, bj))) = f(k, i, j) {
                        for d in 0..A {
                            a[i * A + d] += ai[d];
                        }
                        for d in 0..A {
                            a[j * A + d] += aj[d];
                        }
                        b[i] += bi;
                        b[j] += bj;
                    }
                }
            }
            PairLoop::Parallel(nb) => {
                a.par_chunks_mut(A)
                    .zip(b.par_iter_mut())
                    .with_min_len(PARTICLES_PER_TASK)
                    .enumerate()
                    .for_each(|(n, (oa, ob))| {
                        let mut acc = [0.0; A];
                        acc.copy_from_slice(oa);
                        let mut acc_b = *ob;
                        gather(nb, pairs, n, &f, |(ca, cb)| {
                            for d in 0..A {
                                acc[d] += ca[d];
                            }
                            acc_b += cb;
                        });
                        oa.copy_from_slice(&acc);
                        *ob = acc_b;
                    });
            }
        }
    }
}

/// Run `f` on a worker thread of rayon's pool (unless already on one, or the pool has a
/// single thread), so that the parallel passes it starts are cheap forks and joins
/// rather than jobs handed over from outside the pool (each such hand-over wakes a
/// worker and puts the caller to sleep, once per pass).
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() || rayon::current_num_threads() == 1 {
        f()
    } else {
        rayon::scope(|_| f())
    }
}

/// Per-pair contributions to an (A-vector, scalar) output pair: ((a_i, b_i), (a_j, b_j)).
pub type Contribution2<const A: usize> = (([f64; A], f64), ([f64; A], f64));

/// Feed `add` particle n's share of each of its pairs, in the fixed gather order.
#[inline(always)]
fn gather<C, F>(nb: &Neighbours, pairs: &Pairs, n: usize, f: &F, mut add: impl FnMut(C))
where
    F: Fn(usize, usize, usize) -> Option<(C, C)>,
{
    for k in nb.as_i[n]..nb.as_i[n + 1] {
        if let Some((ci, _)) = f(k, n, pairs.j[k]) {
            add(ci);
        }
    }
    for &k in &nb.k_as_j[nb.as_j[n]..nb.as_j[n + 1]] {
        let k = k as usize;
        if let Some((_, cj)) = f(k, pairs.i[k], n) {
            add(cj);
        }
    }
}
