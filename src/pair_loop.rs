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
//!   differs from the sequential loop. The plain gather evaluates a pair's terms once per
//!   partner; [`PairLoop::accumulate_once`] and [`PairLoop::accumulate2_once`] evaluate
//!   them once per pair and hand c_j over through a buffer, in the same order (for the
//!   passes whose terms cost more than storing them: artificial viscosity, deviator).

use crate::direct_find::Pairs;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Mutex;

/// Particles per rayon task in a gather (a few thousand pair contributions).
const PARTICLES_PER_TASK: usize = 512;

/// Each particle's pairs, both ways round (a compressed sparse row index of [`Pairs`]),
/// and the scratch space of [`PairLoop::accumulate2_once`].
#[derive(Debug, Default)]
pub struct Neighbours {
    /// Pairs `as_i[n]..as_i[n+1]` have n as first partner (the pairs are grouped by i).
    as_i: Vec<usize>,
    /// `k_as_j[as_j[n]..as_j[n+1]]` are the pairs with n as second partner, ascending.
    as_j: Vec<usize>,
    /// (Written in parallel by the counting sort; read with plain loads.)
    k_as_j: Vec<AtomicU32>,
    /// Counting-sort cursors, `SORT_CHUNKS x tnp`.
    cursor: Vec<u32>,
    /// The c_j of every pair, between the two phases of `accumulate2_once`.
    c_j: Mutex<Vec<f64>>,
}

impl Clone for Neighbours {
    fn clone(&self) -> Self {
        Neighbours {
            as_i: self.as_i.clone(),
            as_j: self.as_j.clone(),
            k_as_j: self
                .k_as_j
                .iter()
                .map(|k| AtomicU32::new(k.load(Ordering::Relaxed)))
                .collect(),
            cursor: self.cursor.clone(),
            c_j: Mutex::default(),
        }
    }
}

impl Neighbours {
    /// Index `pairs` (which must be grouped by their first particle, as both searches
    /// return them) for `tnp` particles. Runs in parallel; the index is the same for any
    /// number of threads (a stable counting sort in a fixed number of chunks).
    pub fn build(&mut self, pairs: &Pairs, tnp: usize) {
        let niap = pairs.niap();
        assert!(
            niap <= u32::MAX as usize,
            "more than 2^32 pairs cannot be indexed"
        );
        debug_assert!(
            pairs.i.windows(2).all(|w| w[0] <= w[1]),
            "pairs not grouped by i"
        );
        // as_i: where each particle's row starts (the pairs are grouped by i).
        self.as_i.clear();
        self.as_i.resize(tnp + 1, 0);
        self.as_i
            .par_iter_mut()
            .with_min_len(INDEX_PER_TASK)
            .enumerate()
            .for_each(|(n, a)| *a = pairs.i.partition_point(|&i| i < n));
        // Counting sort of the pair indices by j, stable (ascending k for each j), over
        // SORT_CHUNKS consecutive chunks of pairs: chunk c's pairs with j = n go to
        // cursor[c][n] onwards, after those of the chunks before it.
        let chunk = niap.div_ceil(SORT_CHUNKS).max(1);
        // One row of cursors per chunk (a row of at least one: chunks of an empty row
        // cannot be formed).
        let row_len = tnp.max(1);
        let cursor = &mut self.cursor;
        cursor.clear();
        cursor.resize(SORT_CHUNKS * row_len, 0);
        // Small lists in one task (forking costs more than it saves there).
        let tasks_min = if niap < SORT_PARALLEL_MIN {
            SORT_CHUNKS
        } else {
            1
        };
        cursor
            .par_chunks_mut(row_len)
            .zip(pairs.j.par_chunks(chunk))
            .with_min_len(tasks_min)
            .for_each(|(count, js)| {
                for &j in js {
                    count[j] += 1;
                }
            });
        self.as_j.clear();
        self.as_j.resize(tnp + 1, 0);
        let mut total = 0u32;
        for n in 0..tnp {
            self.as_j[n] = total as usize;
            for c in 0..SORT_CHUNKS {
                let here = cursor[c * tnp + n];
                cursor[c * tnp + n] = total;
                total += here;
            }
        }
        self.as_j[tnp] = total as usize;
        if self.k_as_j.len() < niap {
            self.k_as_j.resize_with(niap, || AtomicU32::new(0));
        }
        let k_as_j = &self.k_as_j;
        cursor
            .par_chunks_mut(row_len)
            .zip(pairs.j.par_chunks(chunk))
            .with_min_len(tasks_min)
            .enumerate()
            .for_each(|(c, (place, js))| {
                for (m, &j) in js.iter().enumerate() {
                    // Each slot is written by exactly one chunk: no race on its value.
                    k_as_j[place[j] as usize].store((c * chunk + m) as u32, Ordering::Relaxed);
                    place[j] += 1;
                }
            });
    }

    /// The pairs with n as second partner, ascending.
    #[inline(always)]
    fn as_j_of(&self, n: usize) -> impl Iterator<Item = usize> + '_ {
        self.k_as_j[self.as_j[n]..self.as_j[n + 1]]
            .iter()
            .map(|k| k.load(Ordering::Relaxed) as usize)
    }
}

/// Chunks of the counting sort in [`Neighbours::build`] (fixed, so that the index does
/// not depend on the number of threads).
const SORT_CHUNKS: usize = 8;

/// Below this many pairs the counting sort runs as one task.
const SORT_PARALLEL_MIN: usize = 200_000;

/// Particles per rayon task when locating rows.
const INDEX_PER_TASK: usize = 4096;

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
        match self {
            PairLoop::Sequential => {
                for k in 0..pairs.niap() {
                    let (i, j) = (pairs.i[k], pairs.j[k]);
                    if let Some((ci, cj)) = f(k, i, j) {
                        for w in 0..W {
                            out[i * W + w] += ci[w];
                        }
                        for w in 0..W {
                            out[j * W + w] += cj[w];
                        }
                    }
                }
            }
            PairLoop::Parallel(nb) => {
                out.par_chunks_mut(W)
                    .with_min_len(PARTICLES_PER_TASK)
                    .enumerate()
                    .for_each(|(n, o)| {
                        let mut acc = [0.0; W];
                        acc.copy_from_slice(o);
                        gather(nb, pairs, n, &f, |c| {
                            for w in 0..W {
                                acc[w] += c[w];
                            }
                        });
                        o.copy_from_slice(&acc);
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

impl PairLoop<'_> {
    /// As [`accumulate2`](Self::accumulate2), but the parallel gather evaluates `f` once
    /// per pair instead of once per partner: a first phase, over the particles in
    /// parallel, adds each pair's (a_i, b_i) to its i and keeps its (a_j, b_j) in a buffer;
    /// a second adds those to their j. Each sum is added up in the same order as in the
    /// plain gather, whatever the number of threads. For passes whose pair terms cost
    /// more (divisions) than storing them.
    #[inline(always)]
    pub fn accumulate2_once<const A: usize, F>(
        self,
        pairs: &Pairs,
        a: &mut [f64],
        b: &mut [f64],
        f: F,
    ) where
        F: Fn(usize, usize, usize) -> Option<Contribution2<A>> + Sync,
    {
        match self {
            PairLoop::Sequential => self.accumulate2::<A, F>(pairs, a, b, f),
            PairLoop::Parallel(nb) => once::<A, 1, _>(nb, pairs, a, b, |k, i, j| {
                f(k, i, j).map(|((ai, bi), (aj, bj))| ((ai, [bi]), (aj, [bj])))
            }),
        }
    }

    /// As [`accumulate`](Self::accumulate), evaluating `f` once per pair (as
    /// [`accumulate2_once`](Self::accumulate2_once) does).
    #[inline(always)]
    pub fn accumulate_once<const W: usize, F>(self, pairs: &Pairs, out: &mut [f64], f: F)
    where
        F: Fn(usize, usize, usize) -> Option<([f64; W], [f64; W])> + Sync,
    {
        match self {
            PairLoop::Sequential => self.accumulate::<W, F>(pairs, out, f),
            PairLoop::Parallel(nb) => once::<W, 0, _>(nb, pairs, out, &mut [], |k, i, j| {
                f(k, i, j).map(|(ci, cj)| ((ci, []), (cj, [])))
            }),
        }
    }
}

/// Per-pair contributions to outputs of widths A and B: ((a_i, b_i), (a_j, b_j)).
type Contribution<const A: usize, const B: usize> = (([f64; A], [f64; B]), ([f64; A], [f64; B]));

/// The parallel gather that evaluates `f` once per pair, into `a` (width A) and `b`
/// (width B): a first phase, over the particles in parallel, adds each pair's c_i to its
/// i and keeps its c_j (A + B numbers per pair, in the scratch of `nb`); a second adds
/// those to their j. Each sum is added up in the same order as in the plain gather (n's
/// value, then its pairs as i by k, then as j by k), whatever the number of threads.
#[inline(always)]
fn once<const A: usize, const B: usize, F>(
    nb: &Neighbours,
    pairs: &Pairs,
    a: &mut [f64],
    b: &mut [f64],
    f: F,
) where
    F: Fn(usize, usize, usize) -> Option<Contribution<A, B>> + Sync,
{
    let width = A + B;
    let tnp = nb.as_i.len() - 1;
    let mut c_j = nb.c_j.lock().unwrap_or_else(|e| e.into_inner());
    if c_j.len() < width * pairs.niap() {
        c_j.resize(width * pairs.niap(), 0.0);
    }
    let first =
        |n0: usize, n1: usize, (Rows(oa, _), Rows(ob, _), Rows(buf, _)): (Rows, Rows, Rows)| {
            let k0 = nb.as_i[n0];
            for n in n0..n1 {
                let m = n - n0;
                let (mut acc, mut acc_b) = ([0.0; A], [0.0; B]);
                acc.copy_from_slice(&oa[m * A..(m + 1) * A]);
                acc_b.copy_from_slice(&ob[m * B..(m + 1) * B]);
                for k in nb.as_i[n]..nb.as_i[n + 1] {
                    let c = &mut buf[(k - k0) * width..(k - k0 + 1) * width];
                    match f(k, n, pairs.j[k]) {
                        Some(((ai, bi), (aj, bj))) => {
                            for d in 0..A {
                                acc[d] += ai[d];
                            }
                            for d in 0..B {
                                acc_b[d] += bi[d];
                            }
                            c[..A].copy_from_slice(&aj);
                            c[A..].copy_from_slice(&bj);
                        }
                        // +0 changes no sum here: every output starts at +0, and a sum that
                        // starts at +0 is never -0 (x + -x = +0 when rounding to nearest), so
                        // x + 0 = x for each partial sum.
                        None => c.fill(0.0),
                    }
                }
                oa[m * A..(m + 1) * A].copy_from_slice(&acc);
                ob[m * B..(m + 1) * B].copy_from_slice(&acc_b);
            }
        };
    let rows = (Rows(a, A), Rows(b, B), Rows(&mut c_j, width));
    in_blocks(nb, 0, tnp, rows, &first);
    let c_j = &*c_j;
    let second = |n0: usize, n1: usize, (Rows(oa, _), Rows(ob, _)): (Rows, Rows)| {
        for n in n0..n1 {
            let m = n - n0;
            let (mut acc, mut acc_b) = ([0.0; A], [0.0; B]);
            acc.copy_from_slice(&oa[m * A..(m + 1) * A]);
            acc_b.copy_from_slice(&ob[m * B..(m + 1) * B]);
            for k in nb.as_j_of(n) {
                let c = &c_j[k * width..(k + 1) * width];
                for d in 0..A {
                    acc[d] += c[d];
                }
                for d in 0..B {
                    acc_b[d] += c[A + d];
                }
            }
            oa[m * A..(m + 1) * A].copy_from_slice(&acc);
            ob[m * B..(m + 1) * B].copy_from_slice(&acc_b);
        }
    };
    in_blocks(nb, 0, tnp, (Rows(a, A), Rows(b, B)), &second);
}

/// Rows of a flat array, `.1` numbers each: per particle (split at particles) or, as the
/// last member of a triple, per pair (split at the first pair of a particle).
struct Rows<'a>(&'a mut [f64], usize);

/// Outputs that split between the particles of a block, for [`in_blocks`].
trait SplitAt: Sized + Send {
    /// Split at particle `mid` of a block that starts at particle `n0`.
    fn split(self, nb: &Neighbours, n0: usize, mid: usize) -> (Self, Self);
}

impl<'a> SplitAt for (Rows<'a>, Rows<'a>) {
    fn split(self, _: &Neighbours, n0: usize, mid: usize) -> (Self, Self) {
        let (Rows(a, aw), Rows(b, bw)) = self;
        let (a0, a1) = a.split_at_mut((mid - n0) * aw);
        let (b0, b1) = b.split_at_mut((mid - n0) * bw);
        ((Rows(a0, aw), Rows(b0, bw)), (Rows(a1, aw), Rows(b1, bw)))
    }
}

impl<'a> SplitAt for (Rows<'a>, Rows<'a>, Rows<'a>) {
    fn split(self, nb: &Neighbours, n0: usize, mid: usize) -> (Self, Self) {
        let (a, b, Rows(c, cw)) = self;
        let (ab0, ab1) = (a, b).split(nb, n0, mid);
        let (c0, c1) = c.split_at_mut((nb.as_i[mid] - nb.as_i[n0]) * cw);
        ((ab0.0, ab0.1, Rows(c0, cw)), (ab1.0, ab1.1, Rows(c1, cw)))
    }
}

/// `body(n0, n1, rows of n0..n1)` for blocks of particles covering `n0..n1`, in parallel.
fn in_blocks<S: SplitAt, F: Fn(usize, usize, S) + Sync>(
    nb: &Neighbours,
    n0: usize,
    n1: usize,
    rows: S,
    body: &F,
) {
    if n1 - n0 > PARTICLES_PER_TASK && rayon::current_num_threads() > 1 {
        let mid = n0 + (n1 - n0) / 2;
        let (left, right) = rows.split(nb, n0, mid);
        rayon::join(
            || in_blocks(nb, n0, mid, left, body),
            || in_blocks(nb, mid, n1, right, body),
        );
    } else {
        body(n0, n1, rows);
    }
}

/// Run `f` on a worker thread of rayon's pool (unless already on one), so that the
/// parallel passes it starts are cheap forks and joins rather than jobs handed over from
/// outside the pool (each such hand-over wakes a worker and puts the caller to sleep,
/// once per pass; with a one-thread pool too).
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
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
    for k in nb.as_j_of(n) {
        if let Some((_, cj)) = f(k, pairs.i[k], n) {
            add(cj);
        }
    }
}
