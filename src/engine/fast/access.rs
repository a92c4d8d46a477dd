//! Ports no original routine. How the passes read the pairs and the particles: a pair's gradient, a particle's row,
//! per-particle records, the components of a symmetric tensor.
//!
//! Ports no routine of the originals: the fast engine's own access to its flat arrays
//! ([`super::neighbours::Neighbours`], `Particles::x` flattened).

use super::neighbours::Neighbours;
use super::parts::PairView;

/// Components of a symmetric D x D tensor: (a, b) with a <= b, row by row.
pub const fn nt(d: usize) -> usize {
    d * (d + 1) / 2
}

/// The index of (a, b), a <= b, among the `nt(D)` components.
#[inline(always)]
pub fn tix<const D: usize>(a: usize, b: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    // Rows 0..a hold D, D-1, ... components.
    a * D - a * (a + 1) / 2 + b
}

/// The pairs as the passes after the kernel correction read them: with each pair's
/// corrected gradient when `kc`.
pub fn pair_view<'a>(nb: &'a Neighbours, gc: &'a [f64], kc: bool, d: usize) -> PairView<'a> {
    let mut view = nb.view();
    if kc {
        view.g = gc;
        view.gd = d;
    }
    view
}

/// dW_ij/dx_i of pair k (row i, partner j): the corrected gradient when the view has
/// them, else F_ij (x_i - x_j).
#[inline(always)]
pub fn gradient<const D: usize>(
    view: &PairView,
    k: usize,
    xi: &[f64; D],
    xj: &[f64; D],
) -> [f64; D] {
    if view.gd > 0 {
        std::array::from_fn(|d| view.g[k * D + d])
    } else {
        let f = view.f[k];
        std::array::from_fn(|d| f * (xi[d] - xj[d]))
    }
}

/// `n` records of `R` numbers in `store` (kept between steps).
pub fn records<const R: usize>(store: &mut Vec<f64>, n: usize) -> &mut [[f64; R]] {
    store.resize(n * R, 0.0);
    let (rows, _) = store.as_chunks_mut::<R>();
    rows
}

/// [`records`] with record n set by `set(n, record)`, in parallel tasks.
pub fn fill_records<const R: usize>(
    store: &mut Vec<f64>,
    n: usize,
    set: impl Fn(usize, &mut [f64; R]) + Sync,
) -> &[[f64; R]] {
    let recs = records::<R>(store, n);
    super::parts::per_row(recs, set);
    recs
}

/// Row `i` of a flat `(n, D)` array.
#[inline(always)]
pub fn row<const D: usize>(a: &[f64], i: usize) -> [f64; D] {
    let r = &a[i * D..i * D + D];
    std::array::from_fn(|d| r[d])
}

/// The virtual partners of fluid particle `i`: the tail of its row from the first
/// partner `j >= nrp` (the virtual particles come last, rows sorted by j), as pair
/// indices and partners.
pub fn virtual_tail(
    nb: &Neighbours,
    i: usize,
    nrp: usize,
) -> impl Iterator<Item = (usize, usize)> + '_ {
    let k0 = nb.start[i];
    let row_j = &nb.j[k0..k0 + nb.len[i] as usize];
    let from = row_j.partition_point(|&j| (j as usize) < nrp);
    (k0 + from..).zip(row_j[from..].iter().map(|&j| j as usize))
}
