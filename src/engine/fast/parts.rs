//! Ports no original routine: pair sums in parallel parts, the same bits for any number of
//! threads.
//!
//! A pass states one pair's contributions to i and to j (`term`) once; [`run`] runs them
//! over the rows (i ascending, each row's j ascending, every j > i). The rows are cut into
//! consecutive parts of about [`PAIRS_PER_PART`] pairs (by the pairs alone, never by the
//! number of threads). Part c adds its rows' contributions into a buffer of its own that
//! spans its first particle to its farthest partner (part 0 into the output itself), and
//! the buffers are then added into the output part by part in ascending order: each
//! output is the same sum in the same order whichever thread ran which part. Each
//! particle's own row is summed in registers and added once, at the row's end.

use multiversion::multiversion;
use rayon::prelude::*;

/// About this many pairs a part: a power of two of parts, at most [`MAX_PARTS`]. The
/// 1920-particle cavity (12 498 pairs) is four parts, two for each of two threads.
pub const PAIRS_PER_PART: usize = 3072;
/// At most this many parts.
pub const MAX_PARTS: usize = 16;
/// Per-particle loops of fewer rows than this run on the calling thread alone (handing a
/// task to another thread costs about a microsecond, a row a few nanoseconds).
pub const SERIAL_ROWS: usize = 1024;
/// Tasks of a parallel per-particle loop for each thread (for balance when one thread
/// starts late).
const TASKS_PER_THREAD: usize = 2;

/// Rows of one task of a per-particle loop over `rows` rows, or `None` when the loop
/// runs on the calling thread. Each row's result depends on that row alone, so how the
/// rows are cut changes no bit.
fn task_rows(rows: usize) -> Option<usize> {
    let threads = rayon::current_num_threads();
    (threads > 1 && rows >= SERIAL_ROWS).then(|| {
        rows.div_ceil(TASKS_PER_THREAD * threads)
            .max(SERIAL_ROWS / 2)
    })
}

/// Rows `first[c]..first[c + 1]` form part c; its partners reach `hi[c]` (exclusive).
#[derive(Clone, Debug, Default)]
pub struct Partition {
    pub first: Vec<usize>,
    pub hi: Vec<usize>,
}

impl Partition {
    /// Number of parts.
    pub fn count(&self) -> usize {
        self.first.len().saturating_sub(1)
    }

    /// Cut rows `0..tnp` whose weight before row i is `before(i)` (of `total`) into
    /// parts of about [`PAIRS_PER_PART`].
    pub fn cut(&mut self, tnp: usize, total: usize, before: impl Fn(usize) -> usize) {
        let parts = (total / PAIRS_PER_PART)
            .clamp(1, MAX_PARTS)
            .next_power_of_two()
            .min(tnp.max(1));
        self.first.clear();
        self.first.push(0);
        let mut row = 0;
        for c in 1..parts {
            let target = c * total / parts;
            // The first row whose pairs start at or after the target.
            let (mut lo, mut hi) = (row, tnp);
            while lo < hi {
                let mid = (lo + hi) / 2;
                if before(mid) < target {
                    lo = mid + 1;
                } else {
                    hi = mid;
                }
            }
            row = lo;
            self.first.push(row);
        }
        self.first.push(tnp);
        self.hi.clear();
    }

    /// Set each part's reach from each row's farthest partner (`last(i)`: one past it).
    pub fn reach(&mut self, last: impl Fn(usize) -> Option<usize>) {
        self.hi.clear();
        for c in 0..self.count() {
            let (a, b) = (self.first[c], self.first[c + 1]);
            let far = (a..b).filter_map(&last).max().unwrap_or(b).max(b);
            self.hi.push(far);
        }
    }
}

/// The pairs as a pass reads them.
#[derive(Clone, Copy)]
pub struct PairView<'a> {
    pub start: &'a [usize],
    pub len: &'a [u32],
    pub j: &'a [u32],
    pub w: &'a [f64],
    pub f: &'a [f64],
    /// The corrected kernel gradient of each pair, `gd` numbers a pair (indexed as `w`;
    /// empty, `gd = 0`, without the kernel correction).
    pub g: &'a [f64],
    pub gd: usize,
}

/// Scratch buffers of the parts beyond the first.
#[derive(Clone, Debug, Default)]
pub struct Buffers(Vec<Vec<f64>>);

/// Run a pair pass of `F` outputs a particle over the rows `0..rows` into `out`
/// (`tnp * F` numbers, overwritten): for each row i, `init(i)` once, then for each of
/// its pairs k (partner j) `term(&init, j, k)` gives the contributions to i and to j.
#[allow(clippy::too_many_arguments)]
pub fn run<const F: usize, S>(
    view: PairView,
    part: &Partition,
    bufs: &mut Buffers,
    out: &mut Vec<f64>,
    tnp: usize,
    rows: usize,
    init: impl Fn(usize) -> S + Sync,
    term: impl Fn(&S, usize, usize) -> ([f64; F], [f64; F]) + Sync,
) {
    out.clear();
    out.resize(tnp * F, 0.0);
    let parts = part.count();
    if parts <= 1 {
        rows_into::<F, S>(view, 0..rows.min(tnp), 0, out, &init, &term);
        return;
    }
    let first = &part.first;
    in_parts::<F>(part, bufs, out, tnp, |c, buf| {
        let r = first[c].min(rows)..first[c + 1].min(rows);
        let base = if c == 0 { 0 } else { first[c] };
        rows_into::<F, S>(view, r, base, buf, &init, &term);
    });
}

/// `one(c, buf)` for each part c of `part` into its buffer (part 0 into `out` itself, the
/// others into `bufs`, each spanning its first row to its reach), in parallel, then the
/// buffers added into `out` (`tnp * F` numbers), each output in part order.
fn in_parts<const F: usize>(
    part: &Partition,
    bufs: &mut Buffers,
    out: &mut [f64],
    tnp: usize,
    one: impl Fn(usize, &mut [f64]) + Sync,
) {
    let parts = part.count();
    // (Grown, never shrunk: a step cut into fewer parts than an earlier one keeps the
    // buffers, so a later step of more parts allocates none.)
    if bufs.0.len() < parts - 1 {
        bufs.0.resize_with(parts - 1, Vec::new);
    }
    let (head, _) = out.split_at_mut(part.hi[0] * F);
    let first = &part.first;
    // (Joins, not a list of tasks: nothing is allocated once the buffers are.)
    rayon::join(
        || one(0, head),
        || {
            bufs.0[..parts - 1]
                .par_iter_mut()
                .enumerate()
                .for_each(|(b, v)| {
                    let c = b + 1;
                    v.clear();
                    v.resize((part.hi[c] - first[c]) * F, 0.0);
                    one(c, v);
                })
        },
    );
    // Each output: part 0's sum, then the later parts' in ascending order.
    add_parts::<F>(part, bufs, out, tnp);
}

/// Pairs of a row evaluated together by [`run_lanes`].
pub const L: usize = 4;

/// [`run`] with the pair terms evaluated `L` pairs at a time in SIMD lanes: each
/// particle's inputs are a record of `R` numbers (`recs`), and `term(r_i, r_j, f, g)` gets
/// the records of `L` partners field by field (`r_j[o][l]`: field o of lane l) with their
/// F and, when `KC`, their corrected kernel gradients (`g[d][l]`, from `view.g`; zero
/// otherwise), and gives the lanes' contributions to i and to each j. A row's last lanes
/// are padded with i itself, F = 0 and g = 0 (whose terms must then be zero: x_i - x_i =
/// 0).
#[allow(clippy::too_many_arguments)]
pub fn run_lanes<const F: usize, const R: usize, const KC: bool, T>(
    view: PairView,
    part: &Partition,
    bufs: &mut Buffers,
    out: &mut Vec<f64>,
    tnp: usize,
    rows: usize,
    recs: &[[f64; R]],
    term: T,
) where
    T: Fn(&[f64; R], &[[f64; L]; R], [f64; L], &[[f64; L]; 3]) -> ([[f64; L]; F], [[f64; L]; F])
        + Sync,
{
    out.clear();
    out.resize(tnp * F, 0.0);
    assert!(recs.len() >= tnp && view.len.len() >= rows.min(tnp));
    let parts = part.count();
    if parts <= 1 {
        rows_lanes::<F, R, KC, T>(view, 0, rows.min(tnp), 0, out, recs, &term);
        return;
    }
    let first = &part.first;
    in_parts::<F>(part, bufs, out, tnp, |c, buf| {
        let base = if c == 0 { 0 } else { first[c] };
        rows_lanes::<F, R, KC, T>(
            view,
            first[c].min(rows),
            first[c + 1].min(rows),
            base,
            buf,
            recs,
            &term,
        );
    });
}

/// The rows `r0..r1` into `buf` (which holds particles `base..`), `L` pairs at a time,
/// compiled for AVX-512 and AVX2 + FMA besides the baseline, chosen at run time.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma",))]
#[allow(clippy::too_many_arguments)]
fn rows_lanes<const F: usize, const R: usize, const KC: bool, T>(
    v: PairView,
    r0: usize,
    r1: usize,
    base: usize,
    buf: &mut [f64],
    recs: &[[f64; R]],
    term: &T,
) where
    T: Fn(&[f64; R], &[[f64; L]; R], [f64; L], &[[f64; L]; 3]) -> ([[f64; L]; F], [[f64; L]; F])
        + Sync,
{
    let gd = v.gd;
    for i in r0..r1 {
        let ri = &recs[i];
        let mut acc = [[0.0; L]; F];
        let k0 = v.start[i];
        let n = v.len[i] as usize;
        let (js, fs) = (&v.j[k0..k0 + n], &v.f[k0..k0 + n]);
        let mut k = 0;
        while k < n {
            let m = (n - k).min(L);
            let mut jl = [i; L];
            let mut fl = [0.0; L];
            let mut gl = [[0.0; L]; 3];
            for l in 0..m {
                jl[l] = js[k + l] as usize;
                fl[l] = fs[k + l];
                if KC {
                    let g = &v.g[(k0 + k + l) * gd..(k0 + k + l + 1) * gd];
                    for (d, &gv) in g.iter().enumerate() {
                        gl[d][l] = gv;
                    }
                }
            }
            let mut rj = [[0.0; L]; R];
            for l in 0..L {
                let r = &recs[jl[l]];
                for o in 0..R {
                    rj[o][l] = r[o];
                }
            }
            let (ci, cj) = term(ri, &rj, fl, &gl);
            for f in 0..F {
                for l in 0..L {
                    acc[f][l] += ci[f][l];
                }
            }
            for l in 0..m {
                let o = &mut buf[(jl[l] - base) * F..(jl[l] - base + 1) * F];
                for f in 0..F {
                    o[f] += cj[f][l];
                }
            }
            k += L;
        }
        let o = &mut buf[(i - base) * F..(i - base + 1) * F];
        for f in 0..F {
            o[f] += (acc[f][0] + acc[f][1]) + (acc[f][2] + acc[f][3]);
        }
    }
}

/// The later parts' buffers added into `out`, each output in part order.
fn add_parts<const F: usize>(part: &Partition, bufs: &Buffers, out: &mut [f64], tnp: usize) {
    let (first, parts) = (&part.first, part.count());
    let add = |lo: usize, chunk: &mut [f64]| {
        let hi = lo + chunk.len() / F;
        for c in 1..parts {
            let (a, b) = (first[c].max(lo), part.hi[c].min(hi));
            if a >= b {
                continue;
            }
            let src = &bufs.0[c - 1][(a - first[c]) * F..(b - first[c]) * F];
            for (o, s) in chunk[(a - lo) * F..(b - lo) * F].iter_mut().zip(src) {
                *o += s;
            }
        }
    };
    match task_rows(tnp) {
        None => add(0, out),
        Some(t) => out
            .par_chunks_mut(t * F)
            .enumerate()
            .for_each(|(b, chunk)| add(b * t, chunk)),
    }
}

/// The rows `rows`, into `buf`, which holds particles `base..`.
#[inline(always)]
fn rows_into<const F: usize, S>(
    v: PairView,
    rows: std::ops::Range<usize>,
    base: usize,
    buf: &mut [f64],
    init: &impl Fn(usize) -> S,
    term: &impl Fn(&S, usize, usize) -> ([f64; F], [f64; F]),
) {
    for i in rows {
        let s = init(i);
        let mut acc = [0.0; F];
        let k0 = v.start[i];
        let n = v.len[i] as usize;
        for (k, &jj) in (k0..k0 + n).zip(&v.j[k0..k0 + n]) {
            let j = jj as usize;
            let (ci, cj) = term(&s, j, k);
            for f in 0..F {
                acc[f] += ci[f];
            }
            let o = &mut buf[(j - base) * F..(j - base + 1) * F];
            for f in 0..F {
                o[f] += cj[f];
            }
        }
        let o = &mut buf[(i - base) * F..(i - base + 1) * F];
        for f in 0..F {
            o[f] += acc[f];
        }
    }
}

/// `f(n)` for n in `0..n` into `out`, in parallel tasks from [`SERIAL_ROWS`] on.
pub fn fill(out: &mut Vec<f64>, n: usize, f: impl Fn(usize) -> f64 + Sync) {
    out.resize(n, 0.0);
    per_row(&mut out[..n], |k, o| *o = f(k));
}

/// `f(n, &mut out[n])` for every row n of `out`, in parallel tasks from [`SERIAL_ROWS`] on.
pub fn per_row<T: Send>(out: &mut [T], f: impl Fn(usize, &mut T) + Sync) {
    per_block(out, 1, |first, block| {
        for (k, o) in block.iter_mut().enumerate() {
            f(first + k, o);
        }
    });
}

/// `f(first, block)` over blocks of `width`-element rows of `out` (`first`: the block's
/// first row), in parallel from [`SERIAL_ROWS`] rows on.
pub fn per_block<T: Send>(out: &mut [T], width: usize, f: impl Fn(usize, &mut [T]) + Sync) {
    let width = width.max(1);
    match task_rows(out.len() / width) {
        None => f(0, out),
        Some(t) => out
            .par_chunks_mut(t * width)
            .enumerate()
            .for_each(|(b, c)| f(b * t, c)),
    }
}

/// [`per_block`] over two arrays of the same rows, `wa` and `wb` elements a row:
/// `f(first, a_block, b_block)`.
pub fn per_block2<A: Send, B: Send>(
    a: &mut [A],
    wa: usize,
    b: &mut [B],
    wb: usize,
    f: impl Fn(usize, &mut [A], &mut [B]) + Sync,
) {
    let (wa, wb) = (wa.max(1), wb.max(1));
    let rows = a.len() / wa;
    debug_assert_eq!(rows, b.len() / wb);
    match task_rows(rows) {
        None => f(0, a, b),
        Some(t) => a
            .par_chunks_mut(t * wa)
            .zip(b.par_chunks_mut(t * wb))
            .enumerate()
            .for_each(|(k, (x, y))| f(k * t, x, y)),
    }
}

/// [`run`]'s parts and buffers around a row loop of the caller's: `rows_fn(r0, r1, base,
/// buf)` adds the rows `r0..r1` into `buf`, which holds particles `base..`.
#[allow(clippy::too_many_arguments)]
pub fn run_rows<const F: usize>(
    part: &Partition,
    bufs: &mut Buffers,
    out: &mut Vec<f64>,
    tnp: usize,
    rows: usize,
    rows_fn: impl Fn(usize, usize, usize, &mut [f64]) + Sync,
) {
    out.clear();
    out.resize(tnp * F, 0.0);
    let parts = part.count();
    if parts <= 1 {
        rows_fn(0, rows.min(tnp), 0, out);
        return;
    }
    let first = &part.first;
    in_parts::<F>(part, bufs, out, tnp, |c, buf| {
        let base = if c == 0 { 0 } else { first[c] };
        rows_fn(first[c].min(rows), first[c + 1].min(rows), base, buf);
    });
}

/// `f(r0, r1, k0, block)` over the parts' rows, in parallel: `block` is the slice of
/// `out` (`width` numbers a pair, indexed as the pairs: row i's from `start[i]`) that the
/// rows `r0..r1` own, beginning at pair `k0`. Each pair's numbers depend on that pair
/// alone, so the result is the same for any number of threads.
pub fn per_pair_rows(
    part: &Partition,
    start: &[usize],
    out: &mut [f64],
    width: usize,
    f: &(impl Fn(usize, usize, usize, &mut [f64]) + Sync),
) {
    fn split(
        first: &[usize],
        start: &[usize],
        out: &mut [f64],
        width: usize,
        f: &(impl Fn(usize, usize, usize, &mut [f64]) + Sync),
    ) {
        let k0 = start[first[0]];
        if first.len() <= 2 {
            f(first[0], first[first.len() - 1], k0, out);
            return;
        }
        let mid = first.len() / 2;
        let (a, b) = out.split_at_mut((start[first[mid]] - k0) * width);
        rayon::join(
            || split(&first[..=mid], start, a, width, f),
            || split(&first[mid..], start, b, width, f),
        );
    }
    if part.first.len() < 2 {
        return;
    }
    split(&part.first, start, out, width, f);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same sums for 1, 2 and 3 threads, and equal to a plain loop up to round-off.
    #[test]
    fn parts_give_the_same_bits_for_any_thread_count() {
        let tnp = 20000;
        let mut start = vec![0];
        let mut len = Vec::new();
        let mut j = Vec::new();
        for i in 0..tnp {
            let mut n = 0;
            for d in [1usize, 7, 150, 19000] {
                if i + d < tnp && (i * 7 + d) % 3 != 0 {
                    j.push((i + d) as u32);
                    n += 1;
                }
            }
            len.push(n);
            start.push(j.len());
        }
        let w: Vec<f64> = (0..j.len()).map(|k| (k as f64 * 0.37).sin()).collect();
        let view = PairView {
            start: &start,
            len: &len,
            j: &j,
            w: &w,
            f: &w,
            g: &[],
            gd: 0,
        };
        let mut part = Partition::default();
        let mut before = vec![0];
        for &l in &len {
            before.push(before.last().unwrap() + l as usize);
        }
        part.cut(tnp, j.len(), |i| before[i]);
        part.reach(|i| (len[i] > 0).then(|| j[start[i] + len[i] as usize - 1] as usize + 1));
        assert!(part.count() > 1);
        let go = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut out = Vec::new();
                run::<2, f64>(
                    view,
                    &part,
                    &mut Buffers::default(),
                    &mut out,
                    tnp,
                    tnp,
                    |i| i as f64,
                    |&xi, jj, k| ([w[k] * jj as f64, 1.0], [w[k] * xi, -0.5]),
                );
                out
            })
        };
        let one = go(1);
        assert_eq!(one, go(2));
        assert_eq!(one, go(3));
        let mut plain = vec![0.0; 2 * tnp];
        for i in 0..tnp {
            for k in start[i]..start[i] + len[i] as usize {
                let jj = j[k] as usize;
                plain[2 * i] += w[k] * jj as f64;
                plain[2 * i + 1] += 1.0;
                plain[2 * jj] += w[k] * i as f64;
                plain[2 * jj + 1] -= 0.5;
            }
        }
        for (a, b) in one.iter().zip(&plain) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} vs {b}");
        }
    }
}
