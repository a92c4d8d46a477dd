//! Ports no original routine: the fast engine's pairs: a cell list kept as a Verlet list of
//! candidates, filtered at every step with the literal test, each pair's kernel evaluated
//! in SIMD lanes.
//!
//! The cells (side k max h + skin) yield, for each particle i, the candidates j > i
//! within k h_ij + skin at the build, each row sorted by j. At every step each
//! candidate is tested with `direct_find`'s own test, r_ij < k h_ij (r_ij the root of
//! the sum of squares in index order, h_ij = (h_i + h_j)/2; with one h for every
//! particle, the equivalent r_ij^2 < t with t the least square whose root reaches k h),
//! so the pairs are exactly the literal search's, in its order (i ascending, j
//! ascending): they do not depend on when the list was built, and neither does anything
//! computed from them (a restarted run equals the uninterrupted one bit for bit). The
//! list is rebuilt when 2 max |x - x0| + k max |h - h0| reaches the skin (which
//! guarantees no pair is missed) or when the number of particles changed; where a list
//! does not survive one step (the shock tube), the next ones are built without a skin.
//!
//! Row i's pairs are stored from the row's first candidate slot on (`start[i]`, `len[i]`
//! pairs), so that rows are filtered independently (in parallel) and a part's pairs lie
//! in one range, whose kernels one loop evaluates (the slots past a row's pairs hold
//! numbers that no pass reads).

use super::kernel::KernelSpec;
use super::parts::{PairView, Partition};
use crate::direct_find::too_many_interactions;
use anyhow::{bail, Result};
use rayon::prelude::*;

/// Skin of the candidate list, as a fraction of the support radius k max h.
const SKIN_FRACTION: f64 = 0.1;
/// After a list with a skin served a single step, lists are built without one; every
/// this many builds a skin is tried again.
const SKIN_RETRY: usize = 16;
/// Relative safety of the candidate and validity tests against rounding.
const SAFETY: f64 = 1e-6;
/// Relative margin of the cell size over the candidate radius.
const CELL_MARGIN: f64 = 1e-6;
/// Rows of one task of the parallel build.
const ROWS_PER_TASK: usize = 2048;

/// The pairs of one step, with their kernel values.
#[derive(Clone, Debug, Default)]
pub struct Neighbours {
    // The candidate list and the state it was built from.
    x0: Vec<f64>,
    h0: Vec<f64>,
    skin: f64,
    served: usize,
    /// How many times the candidate list was built.
    pub builds: usize,
    /// Row i's candidates (and pairs) start at `start[i]`; length tnp + 1.
    pub start: Vec<usize>,
    cand: Vec<u32>,
    // This step's pairs.
    /// Number of pairs of row i.
    pub len: Vec<u32>,
    /// j of each pair.
    pub j: Vec<u32>,
    /// W_ij of each pair.
    pub w: Vec<f64>,
    /// F_ij of each pair: dW_ij/dx_i = F_ij (x_i - x_j).
    pub f: Vec<f64>,
    /// h_ij of each pair (only when h varies).
    h_ij: Vec<f64>,
    /// Number of pairs.
    pub niap: usize,
    /// The cut into parts of the pair passes (by the pairs: it does not depend on the
    /// candidates, so neither does the order of any sum).
    pub part: Partition,
    /// The cut of the filter (by the candidates).
    blocks: Partition,
    /// Pairs before row i (length tnp + 1).
    before: Vec<usize>,
    /// Pairs of each block of the filter.
    counts: Vec<usize>,
    // Cell scratch.
    cell_start: Vec<u32>,
    cell_parts: Vec<u32>,
    cell_of: Vec<u32>,
    cell_fill: Vec<u32>,
}

/// The squared distance of i and j as `direct_find` computes it (x_i - x_j, squares
/// summed in index order), and x_i - x_j.
#[inline(always)]
pub fn separation<const D: usize>(x: &[f64], i: usize, j: usize) -> (f64, [f64; D]) {
    let dx: [f64; D] = std::array::from_fn(|d| x[i * D + d] - x[j * D + d]);
    let mut r2 = dx[0] * dx[0];
    for d in 1..D {
        r2 += dx[d] * dx[d];
    }
    (r2, dx)
}

/// The least r^2 whose root reaches `support`: r < support exactly when r^2 < this.
pub fn support_threshold(support: f64) -> f64 {
    let mut t = support * support;
    if !(t.is_finite() && t > 0.0) {
        return t;
    }
    while t.next_down().sqrt() >= support {
        t = t.next_down();
    }
    while t.sqrt() < support {
        t = t.next_up();
    }
    t
}

/// The outputs of the filter for a run of its blocks.
struct Lanes<'a> {
    j: &'a mut [u32],
    w: &'a mut [f64],
    f: &'a mut [f64],
    h: &'a mut [f64],
    len: &'a mut [u32],
    counts: &'a mut [usize],
}

/// Run `filter(r0, r1, lanes)` on each block `bounds[b]..bounds[b + 1]` of rows, in
/// parallel (halving the blocks with joins: nothing allocated).
fn split_blocks(
    bounds: &[usize],
    start: &[usize],
    l: Lanes,
    filter: &(impl Fn(usize, usize, Lanes) + Sync),
) {
    let blocks = bounds.len() - 1;
    if blocks == 1 {
        filter(bounds[0], bounds[1], l);
        return;
    }
    let mid = blocks / 2;
    let (r0, rm) = (bounds[0], bounds[mid]);
    let n = start[rm] - start[r0];
    let (ja, jb) = l.j.split_at_mut(n);
    let (wa, wb) = l.w.split_at_mut(n);
    let (fa, fb) = l.f.split_at_mut(n);
    let (ha, hb) = if l.h.is_empty() {
        (&mut [][..], &mut [][..])
    } else {
        l.h.split_at_mut(n)
    };
    let (la, lb) = l.len.split_at_mut(rm - r0);
    let (ca, cb) = l.counts.split_at_mut(mid);
    let a = Lanes {
        j: ja,
        w: wa,
        f: fa,
        h: ha,
        len: la,
        counts: ca,
    };
    let b = Lanes {
        j: jb,
        w: wb,
        f: fb,
        h: hb,
        len: lb,
        counts: cb,
    };
    rayon::join(
        || split_blocks(&bounds[..=mid], start, a, filter),
        || split_blocks(&bounds[mid..], start, b, filter),
    );
}

impl Neighbours {
    /// The pairs as a pass reads them.
    pub fn view(&self) -> PairView<'_> {
        PairView {
            start: &self.start,
            len: &self.len,
            j: &self.j,
            w: &self.w,
            f: &self.f,
            g: &[],
            gd: 0,
        }
    }

    /// Forget the candidate list (the next step builds it again; the pairs are the same).
    pub fn forget(&mut self) {
        self.skin = 0.0;
        self.x0.clear();
    }

    /// This step's pairs of the particles at `x` with smoothing lengths `h`, their W and
    /// F. Fails with the literal search's error beyond `max_nia` pairs.
    pub fn update<const D: usize>(
        &mut self,
        x: &[f64],
        h: &[f64],
        kernel: &KernelSpec,
        max_nia: usize,
    ) -> Result<()> {
        let tnp = h.len();
        if tnp > u32::MAX as usize - 1 {
            bail!(
                "{tnp} particles: at most {} in the fast engine",
                u32::MAX - 1
            );
        }
        if !self.valid::<D>(x, h, kernel.scale_k) {
            self.build::<D>(x, h, kernel.scale_k)?;
        } else {
            self.served += 1;
        }
        let ncand = self.cand.len();
        self.j.resize(ncand, 0);
        self.w.resize(ncand, 0.0);
        self.f.resize(ncand, 0.0);
        self.len.resize(tnp, 0);
        let (hmin, hmax) = h
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        let uniform = hmin == hmax;
        let k = kernel.scale_k;
        if uniform {
            self.h_ij.clear();
        } else {
            self.h_ij.resize(ncand, 0.0);
        }
        let ncand_all = self.start[tnp];
        let start_ref = &self.start;
        self.blocks.cut(tnp, ncand_all, |i| start_ref[i]);
        // Filter the candidates of each part's rows, then evaluate its kernels.
        let threshold = if uniform {
            support_threshold(k * (0.5 * (hmax + hmax)))
        } else {
            0.0
        };
        let (start, cand) = (&self.start[..], &self.cand[..]);
        let bounds = &self.blocks.first[..];
        self.counts.clear();
        self.counts.resize(self.blocks.count(), 0);
        let lanes = Lanes {
            j: &mut self.j[..start[tnp]],
            w: &mut self.w[..start[tnp]],
            f: &mut self.f[..start[tnp]],
            h: if uniform {
                &mut []
            } else {
                &mut self.h_ij[..start[tnp]]
            },
            len: &mut self.len[..],
            counts: &mut self.counts[..],
        };
        let filter = |r0: usize, r1: usize, l: Lanes| {
            let base = start[r0];
            let mut total = 0;
            for i in r0..r1 {
                let (s, e) = (start[i], start[i + 1]);
                let mut n = s - base;
                let hi = h[i];
                for &jj in &cand[s..e] {
                    let j = jj as usize;
                    let (r2, _) = separation::<D>(x, i, j);
                    let keep = if uniform {
                        r2 < threshold
                    } else {
                        let hij = 0.5 * (hi + h[j]);
                        l.h[n] = hij;
                        r2.sqrt() < k * hij
                    };
                    l.j[n] = jj;
                    l.w[n] = r2;
                    n += keep as usize;
                }
                l.len[i - r0] = (n - (s - base)) as u32;
                total += n - (s - base);
            }
            kernel.eval::<D>(l.w, l.f, hmax, l.h);
            l.counts[0] = total;
        };
        split_blocks(bounds, start, lanes, &filter);
        let counts = &self.counts;
        self.niap = counts.iter().sum();
        self.cut_parts();
        if self.niap > max_nia {
            // The pair that did not fit, in the literal search's order.
            let mut seen = 0;
            for i in 0..tnp {
                let n = self.len[i] as usize;
                if seen + n > max_nia {
                    let j = self.j[self.start[i] + (max_nia - seen)] as usize;
                    bail!(too_many_interactions(max_nia, i, j));
                }
                seen += n;
            }
        }
        Ok(())
    }

    /// Keep the pairs (i, j) with j < `from` and those for which `keep(i, j)` is true,
    /// each row in its order; `removed(i, j, W, F)` sees every other one before it goes.
    /// (Rows are sorted by j: only each row's tail from `from` is read.) The parts are
    /// cut again from the pairs kept.
    pub fn retain(
        &mut self,
        from: usize,
        keep: impl Fn(usize, usize) -> bool,
        mut removed: impl FnMut(usize, usize, f64, f64),
    ) {
        let tnp = self.len.len();
        for i in 0..tnp {
            let s = self.start[i];
            let e = s + self.len[i] as usize;
            let t = s + self.j[s..e].partition_point(|&j| (j as usize) < from);
            let mut n = t;
            for k in t..e {
                let j = self.j[k] as usize;
                if keep(i, j) {
                    self.j[n] = self.j[k];
                    self.w[n] = self.w[k];
                    self.f[n] = self.f[k];
                    n += 1;
                } else {
                    removed(i, j, self.w[k], self.f[k]);
                }
            }
            self.len[i] = (n - s) as u32;
        }
        self.niap = self.len.iter().map(|&l| l as usize).sum();
        self.cut_parts();
    }

    /// The parts of the pair passes, from this step's pairs.
    fn cut_parts(&mut self) {
        let tnp = self.len.len();
        self.before.clear();
        self.before.reserve(tnp + 1);
        let mut sum = 0usize;
        for &l in &self.len {
            self.before.push(sum);
            sum += l as usize;
        }
        self.before.push(sum);
        let before = &self.before;
        self.part.cut(tnp, sum, |i| before[i]);
        let (start, len, j) = (&self.start, &self.len, &self.j);
        self.part.reach(|i| {
            let n = len[i] as usize;
            (n > 0).then(|| j[start[i] + n - 1] as usize + 1)
        });
    }

    /// Whether the candidate list still holds every pair.
    fn valid<const D: usize>(&self, x: &[f64], h: &[f64], k: f64) -> bool {
        if self.skin <= 0.0 || self.x0.len() != x.len() || self.h0.len() != h.len() {
            return false;
        }
        let step = |(a, b): (f64, f64), (c, d): (f64, f64)| (a.max(c), b.max(d));
        let moved = |n: std::ops::Range<usize>| {
            n.map(|i| {
                let mut d2 = 0.0;
                for d in 0..D {
                    let t = x[i * D + d] - self.x0[i * D + d];
                    d2 += t * t;
                }
                (d2, (h[i] - self.h0[i]).abs())
            })
            .fold((0.0f64, 0.0f64), step)
        };
        let tnp = h.len();
        let (d2, dh) = if tnp < 16384 {
            moved(0..tnp)
        } else {
            (0..tnp.div_ceil(8192))
                .into_par_iter()
                .map(|b| moved(b * 8192..((b + 1) * 8192).min(tnp)))
                .reduce(|| (0.0, 0.0), step)
        };
        // NaN fails the test: the list is rebuilt, and the build refuses it.
        2.0 * d2.sqrt() + k * dh < self.skin * (1.0 - SAFETY)
    }

    /// Build the candidate list from the cells.
    fn build<const D: usize>(&mut self, x: &[f64], h: &[f64], k: f64) -> Result<()> {
        let tnp = h.len();
        if let Some(n) = (0..tnp).find(|&i| !(0..D).all(|d| x[i * D + d].is_finite())) {
            bail!("particle {}: its position is not finite", n + 1);
        }
        if let Some(n) = (0..tnp).find(|&i| !(h[i].is_finite() && h[i] > 0.0)) {
            bail!(
                "particle {}: its smoothing length {} is not positive",
                n + 1,
                h[n]
            );
        }
        let with_skin = self.served > 1 || self.builds.is_multiple_of(SKIN_RETRY);
        let max_h = h.iter().fold(0.0f64, |a, &b| a.max(b));
        self.skin = if with_skin {
            SKIN_FRACTION * k * max_h
        } else {
            0.0
        };
        self.served = 1;
        self.builds += 1;
        let skin = self.skin;
        let reach = k * max_h + skin;
        // The grid over the bounding box, at most two cells per particle.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for i in 0..tnp {
            for d in 0..D {
                lo[d] = lo[d].min(x[i * D + d]);
                hi[d] = hi[d].max(x[i * D + d]);
            }
        }
        // The cells a side, counted in floating point (a huge box over a tiny h, or a box
        // past any double, is no overflow): cells widened until their count is at most
        // two a particle; a box no finite cell fits is one cell.
        let most = (2 * tnp.max(1) + 8) as f64;
        let mut size = reach * (1.0 + CELL_MARGIN);
        let sides = |size: f64| -> [f64; 3] {
            std::array::from_fn(|d| {
                if d < D && tnp > 0 {
                    ((hi[d] - lo[d]) / size).floor() + 1.0
                } else {
                    1.0
                }
            })
        };
        // (No side is NaN: the positions are finite, so is hi - lo or it is +inf.)
        while size.is_finite() && sides(size).iter().product::<f64>() > most {
            size *= 1.5;
        }
        if !size.is_finite() {
            size = f64::INFINITY;
        }
        // (At most `most` cells in all, so each side is a whole number a usize holds.)
        let ncell: [usize; 3] = sides(size).map(|n| if n.is_finite() { n as usize } else { 1 });
        let cell = |i: usize| -> [usize; 3] {
            std::array::from_fn(|d| {
                if d < D {
                    (((x[i * D + d] - lo[d]) / size).floor() as usize).min(ncell[d] - 1)
                } else {
                    0
                }
            })
        };
        let linear = |c: [usize; 3]| c[0] + ncell[0] * (c[1] + ncell[1] * c[2]);
        let cells = ncell.iter().product::<usize>();
        self.cell_of.clear();
        self.cell_of
            .extend((0..tnp).map(|i| linear(cell(i)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_parts.resize(tnp, 0);
        self.cell_fill.clear();
        self.cell_fill.extend_from_slice(&self.cell_start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let at = &mut self.cell_fill[c as usize];
            self.cell_parts[*at as usize] = i as u32;
            *at += 1;
        }
        let (cell_start, cell_parts) = (&self.cell_start[..], &self.cell_parts[..]);
        // With one h for every particle, one candidate radius.
        let uniform = h.iter().all(|&v| v == h[0]);
        let uniform_bound = {
            let radius = k * h.first().copied().unwrap_or(0.0) + skin;
            radius * radius * (1.0 + SAFETY)
        };
        let row = |i: usize, out: &mut Vec<u32>| {
            let c = cell(i);
            let first = out.len();
            let span = |d: usize| {
                if d < D {
                    c[d].saturating_sub(1)..(c[d] + 2).min(ncell[d])
                } else {
                    0..1
                }
            };
            for cz in span(2) {
                for cy in span(1) {
                    for cx in span(0) {
                        let cc = linear([cx, cy, cz]);
                        let members =
                            &cell_parts[cell_start[cc] as usize..cell_start[cc + 1] as usize];
                        for &jj in members {
                            let j = jj as usize;
                            if j <= i {
                                continue;
                            }
                            let (r2, _) = separation::<D>(x, i, j);
                            let bound = if uniform {
                                uniform_bound
                            } else {
                                let radius = k * (0.5 * (h[i] + h[j])) + skin;
                                radius * radius * (1.0 + SAFETY)
                            };
                            if r2 < bound {
                                out.push(jj);
                            }
                        }
                    }
                }
            }
            out[first..].sort_unstable();
        };
        self.cand.clear();
        self.start.clear();
        self.start.push(0);
        // In 1D with the particles in x order (the shock tube's never pass each other),
        // the candidates of i are the particles after it up to the first farther than
        // the largest radius: a sweep, already in ascending j, without cells or sorting.
        let sweep = D == 1 && x.windows(2).all(|w| w[0] <= w[1]);
        if sweep {
            let far = reach * (1.0 + CELL_MARGIN);
            for i in 0..tnp {
                for j in i + 1..tnp {
                    let (r2, dx) = separation::<D>(x, i, j);
                    if -dx[0] >= far {
                        break;
                    }
                    let bound = if uniform {
                        uniform_bound
                    } else {
                        let radius = k * (0.5 * (h[i] + h[j])) + skin;
                        radius * radius * (1.0 + SAFETY)
                    };
                    if r2 < bound {
                        self.cand.push(j as u32);
                    }
                }
                self.start.push(self.cand.len());
            }
        } else if tnp <= 2 * ROWS_PER_TASK || rayon::current_num_threads() == 1 {
            for i in 0..tnp {
                row(i, &mut self.cand);
                self.start.push(self.cand.len());
            }
        } else {
            let blocks: Vec<(Vec<u32>, Vec<u32>)> = (0..tnp.div_ceil(ROWS_PER_TASK))
                .into_par_iter()
                .map(|b| {
                    let mut out = Vec::new();
                    let mut lens = Vec::new();
                    for i in b * ROWS_PER_TASK..((b + 1) * ROWS_PER_TASK).min(tnp) {
                        let before = out.len();
                        row(i, &mut out);
                        lens.push((out.len() - before) as u32);
                    }
                    (out, lens)
                })
                .collect();
            for (out, lens) in blocks {
                self.cand.extend_from_slice(&out);
                for l in lens {
                    let last = *self.start.last().expect("starts with 0");
                    self.start.push(last + l as usize);
                }
            }
        }
        self.x0.clear();
        self.x0.extend_from_slice(x);
        self.h0.clear();
        self.h0.extend_from_slice(h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell grid for any box and h that passes the particles' checks: a tiny h over a
    /// unit box, a box past any double, a huge h; no count overflows, no panic, and the
    /// candidates are the pairs within reach.
    #[test]
    fn the_cell_grid_is_bounded_for_any_box_and_h() {
        let cases: [(Vec<f64>, f64, usize); 4] = [
            (vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0], 1e-300, 0),
            (vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0], 1e-20, 0),
            (
                vec![-1e308, 0.0, 1e308, 0.0, 0.0, 1e308, 0.0, 0.0],
                1e-300,
                0,
            ),
            (vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0], 1e300, 6),
        ];
        for (x, h, pairs) in cases {
            let mut n = Neighbours::default();
            n.build::<2>(&x, &[h; 4], 2.0).unwrap();
            assert_eq!(n.cand.len(), pairs, "h = {h:e}, x = {x:?}");
            assert!(n.cell_start.len() <= 2 * 4 + 8 + 1);
        }
    }
}
