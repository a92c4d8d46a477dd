//! Ports no original routine: error norms of a shock-tube run against the exact Sod
//! solution.
//!
//! No original routine: SPHM's `Driver_Sod_shocktube.m` only plots the exact solution
//! over the particles (paper Sec. 7.1, Fig. 11); Liu & Liu have no counterpart. This is
//! the measure of the reference data's README:
//!
//! ```text
//! L1(q)   = sum_i w_i |q_i - q_exact(x_i, t)| / sum_i w_i
//! L2(q)   = sqrt( sum_i w_i (q_i - q_exact(x_i, t))^2 / sum_i w_i )
//! Linf(q) = max_i |q_i - q_exact(x_i, t)|
//! ```
//!
//! over the real particles i with |x_i| <= 0.4 ([`ERROR_WINDOW`]; the tube is
//! [-0.6, 0.6] and at t = 0.2 all four waves lie inside |x| < 0.4, while the free ends
//! of the particle column, which no original treats as walls, stay outside), with the
//! particle volumes w_i = m_i / rho_i as weights (a volume-weighted mean, i.e. a
//! midpoint-rule approximation of (1/|Omega|) int |q - q_exact| dx). rho_i is the SPH
//! density the run carries (summation density in every preset). q is rho, v, p or the
//! specific internal energy e. Inputs: the particles and the time t > 0; outputs: the
//! norms. With this definition the reference data give 0.0576 (SPHM, Octave) and
//! 0.0155 (Liu & Liu, Fortran) for L1(rho) at t = 0.2; the tests check that the port
//! reproduces both.

use crate::particles::Particles;
use crate::shocktube_exact::{shocktube_exact, State, SOD};

/// Half-width of the window |x| <= 0.4 over which the errors are measured.
pub const ERROR_WINDOW: f64 = 0.4;
/// A narrower window, |x| <= 0.35, free of the waves from the free ends of the particle
/// column: the rarefaction from x = -0.6 (rho = 1, p = 1 next to vacuum) has its head at
/// -0.6 + c_1 t = -0.363 at t = 0.2, the one from x = +0.6 at 0.6 - c_5 t = 0.3995; both
/// lie inside |x| <= 0.4, so the error there has a part that does not vanish with
/// refinement (the free-end problem is not Sod's). Used by the convergence sweep.
pub const INNER_WINDOW: f64 = 0.35;

/// The three norms of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Norms {
    pub l1: f64,
    pub l2: f64,
    pub linf: f64,
}

/// The norms of density, velocity, pressure and specific internal energy.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShockErrors {
    pub rho: Norms,
    pub v: Norms,
    pub p: Norms,
    pub e: Norms,
    /// Number of particles inside the window.
    pub n: usize,
}

impl ShockErrors {
    /// (name, norms) of the four quantities in the order rho, v, p, e.
    pub fn quantities(&self) -> [(&'static str, Norms); 4] {
        [
            ("rho", self.rho),
            ("v", self.v),
            ("p", self.p),
            ("e", self.e),
        ]
    }
}

/// Volume-weighted mean |rho - rho_exact| over |x| <= 0.4 at time `t` (weights
/// m_i / rho_i): the L1 density error of the reference data's README.
pub fn l1_density_error(parts: &Particles<1>, t: f64) -> f64 {
    shock_errors(parts, t).rho.l1
}

/// All norms of the real particles of a 1D run at time `t` against the exact solution of
/// [`SOD`], over |x| <= [`ERROR_WINDOW`].
pub fn shock_errors(parts: &Particles<1>, t: f64) -> ShockErrors {
    shock_errors_in(parts, t, ERROR_WINDOW)
}

/// The norms over |x| <= `window`.
pub fn shock_errors_in(parts: &Particles<1>, t: f64, window: f64) -> ShockErrors {
    let exact = shocktube_exact(&SOD);
    let mut sum_w = 0.0;
    // Per quantity: sum w |d|, sum w d^2, max |d|.
    let mut acc = [[0.0f64; 3]; 4];
    let mut n = 0;
    for i in 0..parts.nrp {
        let x = parts.x[i][0];
        if x.abs() > window {
            continue;
        }
        let State { rho, u, p, e } = exact.sample(x, t);
        let w = parts.mass[i] / parts.rho[i];
        let diffs = [
            parts.rho[i] - rho,
            parts.v[i][0] - u,
            parts.p[i] - p,
            parts.e[i] - e,
        ];
        for (a, d) in acc.iter_mut().zip(diffs) {
            a[0] += w * d.abs();
            a[1] += w * d * d;
            a[2] = a[2].max(d.abs());
        }
        sum_w += w;
        n += 1;
    }
    let norms = |a: [f64; 3]| {
        if n == 0 {
            Norms {
                l1: f64::NAN,
                l2: f64::NAN,
                linf: f64::NAN,
            }
        } else {
            Norms {
                l1: a[0] / sum_w,
                l2: (a[1] / sum_w).sqrt(),
                linf: a[2],
            }
        }
    };
    ShockErrors {
        rho: norms(acc[0]),
        v: norms(acc[1]),
        p: norms(acc[2]),
        e: norms(acc[3]),
        n,
    }
}

/// The parts of the window over which [`part_errors`] splits the error: the free ends'
/// rarefactions (or, with closed ends, the constant states next to them), Sod's
/// rarefaction, its contact and its shock.
pub const PARTS: [&str; 4] = ["ends", "rarefaction", "contact", "shock"];

/// The share of one part of the window in the L1 norms of rho, v and p, and its extent.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PartError {
    /// Index into [`PARTS`].
    pub part: usize,
    /// Particles of the part inside the window.
    pub n: usize,
    /// sum over the part of w |q - q_exact| / sum over the window of w, for rho, v, p:
    /// the parts' shares add up to the window's L1.
    pub rho: f64,
    pub v: f64,
    pub p: f64,
}

/// Which part of [`PARTS`] the position `x` belongs to at time `t`: the wave nearest to
/// it, the waves being the free ends' rarefaction heads -L + c_1 t and L - c_5 t (L the
/// tube's half length, [`crate::examples::shock_tube::TUBE_LENGTH`]; everything beyond
/// them belongs to the ends), Sod's rarefaction [x_1, x_2] (an interval: distance 0
/// inside), the contact x_3 and the shock x_4. The boundaries are so the midpoints
/// between neighbouring waves.
pub fn part_of(x: f64, t: f64) -> usize {
    let exact = shocktube_exact(&SOD);
    let [x1, x2, x3, x4] = exact.wave_positions(t);
    let pr = &exact.problem;
    let c1 = (pr.gamma * pr.p_l / pr.rho_l).sqrt();
    let c5 = (pr.gamma * pr.p_r / pr.rho_r).sqrt();
    let l = crate::examples::shock_tube::TUBE_LENGTH;
    let (left_end, right_end) = (-l + c1 * t, l - c5 * t);
    let to = |a: f64, b: f64| {
        if x < a {
            a - x
        } else if x > b {
            x - b
        } else {
            0.0
        }
    };
    let d = [
        to(f64::NEG_INFINITY, left_end).min(to(right_end, f64::INFINITY)),
        to(x1, x2),
        (x - x3).abs(),
        (x - x4).abs(),
    ];
    (0..PARTS.len())
        .min_by(|&a, &b| d[a].total_cmp(&d[b]))
        .unwrap_or(0)
}

/// The L1 error of rho, v and p over |x| <= [`ERROR_WINDOW`] split into the parts of
/// [`PARTS`] ([`part_of`]); the shares add up to [`shock_errors`]' L1.
pub fn part_errors(parts: &Particles<1>, t: f64) -> [PartError; 4] {
    let exact = shocktube_exact(&SOD);
    let mut out: [PartError; 4] = std::array::from_fn(|part| PartError {
        part,
        ..Default::default()
    });
    let mut sum_w = 0.0;
    for i in 0..parts.nrp {
        let x = parts.x[i][0];
        if x.abs() > ERROR_WINDOW {
            continue;
        }
        let s = exact.sample(x, t);
        let w = parts.mass[i] / parts.rho[i];
        let o = &mut out[part_of(x, t)];
        o.n += 1;
        o.rho += w * (parts.rho[i] - s.rho).abs();
        o.v += w * (parts.v[i][0] - s.u).abs();
        o.p += w * (parts.p[i] - s.p).abs();
        sum_w += w;
    }
    for o in &mut out {
        if sum_w > 0.0 {
            o.rho /= sum_w;
            o.v /= sum_w;
            o.p /= sum_w;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples::shock_tube::shock_tube;
    use crate::parameters::Layout;

    /// Particles that carry the exact solution have zero error; one perturbed particle
    /// gives exactly its weighted share.
    #[test]
    fn exact_state_has_zero_error_and_one_bump_its_weight() {
        let t = 0.2;
        let exact = shocktube_exact(&SOD);
        let mut p = shock_tube(400, Layout::Sphm);
        for i in 0..p.nrp {
            let s = exact.sample(p.x[i][0], t);
            p.rho[i] = s.rho;
            p.v[i][0] = s.u;
            p.p[i] = s.p;
            p.e[i] = s.e;
        }
        let err = shock_errors(&p, t);
        for (_, q) in err.quantities() {
            assert_eq!(q, Norms::default());
        }
        let inside: Vec<usize> = (0..p.nrp)
            .filter(|&i| p.x[i][0].abs() <= ERROR_WINDOW)
            .collect();
        assert_eq!(err.n, inside.len());
        let k = inside[10];
        p.rho[k] += 0.5;
        let sum_w: f64 = inside.iter().map(|&i| p.mass[i] / p.rho[i]).sum();
        let expected = p.mass[k] / p.rho[k] * 0.5 / sum_w;
        let got = l1_density_error(&p, t);
        assert!((got - expected).abs() <= 1e-15, "{got} vs {expected}");
        assert_eq!(shock_errors(&p, t).rho.linf, 0.5);
    }
    /// The parts' shares add up to the window's L1, and each wave's neighbourhood is its
    /// part.
    #[test]
    fn parts_add_up_and_sit_at_their_waves() {
        let t = 0.2;
        let [x1, x2, x3, x4] = shocktube_exact(&SOD).wave_positions(t);
        assert_eq!(PARTS[part_of(-0.39, t)], "ends");
        assert_eq!(PARTS[part_of(0.5 * (x1 + x2), t)], "rarefaction");
        assert_eq!(PARTS[part_of(x3 + 0.01, t)], "contact");
        assert_eq!(PARTS[part_of(x4 - 0.01, t)], "shock");
        let mut p = shock_tube(400, Layout::Sphm);
        for i in 0..p.nrp {
            p.rho[i] *= 1.0 + 0.01 * (i as f64).sin();
            p.v[i][0] = 0.1 * (i as f64).cos();
        }
        let whole = shock_errors(&p, t);
        let split = part_errors(&p, t);
        let sum = |f: fn(&PartError) -> f64| split.iter().map(f).sum::<f64>();
        assert!((sum(|e| e.rho) - whole.rho.l1).abs() <= 1e-14 * whole.rho.l1);
        assert!((sum(|e| e.v) - whole.v.l1).abs() <= 1e-14 * whole.v.l1);
        assert!((sum(|e| e.p) - whole.p.l1).abs() <= 1e-14 * whole.p.l1);
        assert_eq!(split.iter().map(|e| e.n).sum::<usize>(), whole.n);
        assert!(split.iter().all(|e| e.n > 0));
    }
}
