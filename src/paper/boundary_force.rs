//! Ports no original routine: the boundary forces of SPHM paper Sec. 6.3 as the paper
//! prints them.
//!
//! [`crate::external_force`] keeps SPHM's `external_force.m` for options 2 and 3
//! (`quirks.boundary_force_form = "sphm"`). This module is the paper's text
//! (`"paper"`), and the radial force (option 4), which no original has:
//!
//! - **normal force**, Sec. 6.3.1, Eqs. (26)-(27): the force per unit mass on fluid
//!   particle a from boundary particle k is f_ak = m_k/(m_a + m_k) B(x, y) n_k, summed
//!   over the boundary particles in a's support and added to dv/dt (Eq. (28)). n_k is
//!   the unit normal of k's wall ([`crate::scene::walls`]); y is the normal and x the tangential
//!   distance of a from k. The paper writes y = x^ak . n_k with x^ak = x^k - x^a and
//!   calls n_k outward; read with n_k pointing from the wall into the fluid (the only
//!   reading in which the force repels), y = (x^a - x^k) . n_k > 0 on the fluid side.
//!   A particle at y <= 0 has crossed the wall and gets no force (the stability check
//!   reports it).
//! - B(x, y), Sec. 6.3.2, **choice 1** (Monaghan, Kos & Issa 2003; option 3):
//!   B = Gamma(y) chi(x), chi = 1 - x/dp for 0 < x < dp, q = y/h, beta = 0.02 c_s^2 / y,
//!   Gamma = 2/3 beta (0 < q < 2/3), beta (2q - 3/2 q^2) (2/3 < q < 1),
//!   1/2 beta (2 - q)^2 (1 < q < 2), 0 beyond;
//!   **choice 2** (Monaghan & Kos 1999; option 2): B = R(y) P(x), q = y/(2h),
//!   R = A (1 - q)/sqrt(q) (q < 1), A = 0.01 c_s^2 / h, P = (1 + cos(pi x/dp))/2 (x < dp).
//!   c_s is the fluid particle's sound speed, h the pair's smoothing length, dp the
//!   spacing of the boundary particles (`geom.virt_part_spac`).
//! - **radial force**, Sec. 6.3.4, Eqs. (29)-(30) (Monaghan & Kajtar 2009):
//!   f_ak = K/beta x^ak/|x^ak|^2 W(|x^ak|/h) 2 m_k/(m_a + m_k), K = `walls.K` (0: g D of
//!   the scene, or 0.01 c^2 without gravity), beta = dx/dp with dx = (m_a/rho0)^(1/d)
//!   the fluid spacing. x^ak is read as x^a - x^k (repulsive, as in Monaghan & Kajtar's
//!   Eq. (3.1)); W is their Wendland kernel, Sec. 4: W(q) = 1.77/32 (1 + 5q/2 + 2q^2)
//!   (2 - q)^5 for q < 2, so that W(0) = 1.77.
//!
//! Gravity is added as `external_force` adds it.
//!
//! Input: the state, the pairs, the parameters. Output: `ext_dvdt` and its magnitude.

use crate::beyond::tait::TAIT_RHO0;
use crate::direct_find::Pairs;
use crate::external_force::{fluid_and_boundary, gravity, ExternalForce};
use crate::parameters::{BoundaryForceApproach, Sph};
use crate::particles::{dot, norm, sub, Particles};
use std::f64::consts::PI;

/// Gamma(y) of choice 1, with beta = 0.02 c_s^2 / y and q = y/h.
pub fn gamma_choice1(y: f64, h: f64, c_s: f64) -> f64 {
    if y <= 0.0 {
        return 0.0;
    }
    let beta = 0.02 * c_s * c_s / y;
    let q = y / h;
    if q < 2.0 / 3.0 {
        2.0 / 3.0 * beta
    } else if q < 1.0 {
        beta * (2.0 * q - 1.5 * q * q)
    } else if q < 2.0 {
        0.5 * beta * (2.0 - q) * (2.0 - q)
    } else {
        0.0
    }
}

/// chi(x) of choice 1: 1 - x/dp for 0 <= x < dp.
pub fn chi(x: f64, dp: f64) -> f64 {
    if x < dp {
        1.0 - x / dp
    } else {
        0.0
    }
}

/// R(y) of choice 2: A (1 - q)/sqrt(q), q = y/(2h), A = 0.01 c_s^2 / h.
pub fn r_choice2(y: f64, h: f64, c_s: f64) -> f64 {
    if y <= 0.0 {
        return 0.0;
    }
    let q = y / (2.0 * h);
    let a = 0.01 * c_s * c_s / h;
    if q < 1.0 {
        a * (1.0 - q) / q.sqrt()
    } else {
        0.0
    }
}

/// P(x) of choice 2: (1 + cos(pi x/dp))/2 for x < dp.
pub fn p_choice2(x: f64, dp: f64) -> f64 {
    if x < dp {
        0.5 * (1.0 + (PI * x / dp).cos())
    } else {
        0.0
    }
}

/// Monaghan & Kajtar's (2009, Sec. 4) kernel of the radial force, W(0) = 1.77.
pub fn w_radial(q: f64) -> f64 {
    if q < 2.0 {
        1.77 / 32.0 * (1.0 + 2.5 * q + 2.0 * q * q) * (2.0 - q).powi(5)
    } else {
        0.0
    }
}

/// Eq. (26): f_ak of the normal force on a (per unit mass).
#[allow(clippy::too_many_arguments)]
pub fn normal_force<const D: usize>(
    approach: BoundaryForceApproach,
    x_ak: [f64; D],
    n_k: [f64; D],
    m_a: f64,
    m_k: f64,
    h: f64,
    dp: f64,
    c_s: f64,
) -> [f64; D] {
    let y = dot(x_ak, n_k);
    let x = (dot(x_ak, x_ak) - y * y).max(0.0).sqrt();
    let b = match approach {
        BoundaryForceApproach::MonaghanKos1999 => r_choice2(y, h, c_s) * p_choice2(x, dp),
        _ => gamma_choice1(y, h, c_s) * chi(x, dp),
    };
    let s = m_k / (m_a + m_k) * b;
    std::array::from_fn(|d| s * n_k[d])
}

/// Eq. (29): f_ak of the radial force on a (per unit mass).
pub fn radial_force<const D: usize>(
    x_ak: [f64; D],
    k: f64,
    beta: f64,
    h: f64,
    m_a: f64,
    m_k: f64,
) -> [f64; D] {
    let r2 = dot(x_ak, x_ak);
    let r = r2.sqrt();
    let s = k / beta / r2 * w_radial(r / h) * 2.0 * m_k / (m_a + m_k);
    std::array::from_fn(|d| s * x_ak[d])
}

/// Gravity and the boundary force of options 2-4 in the paper's form (see module doc).
/// `k_radial` is K of Eq. (29) (the radial force's; see `crate::scheme`).
pub fn external_force<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    sph: &Sph,
    k_radial: f64,
) -> ExternalForce<D> {
    let mut ext_dvdt = gravity(geom.tnp(), sph);
    let dp = geom.virt_part_spac;
    for n in 0..ia.niap() {
        let (i, j) = (ia.i[n], ia.j[n]);
        let Some((a, k)) = fluid_and_boundary(&geom.part_type, i, j) else {
            continue;
        };
        let x_ak = sub(geom.x[a], geom.x[k]);
        let h = 0.5 * (geom.hsml[a] + geom.hsml[k]);
        let (m_a, m_k) = (geom.mass[a], geom.mass[k]);
        let f = match sph.boundary_force_approach {
            BoundaryForceApproach::LennardJones => {
                let r = norm(x_ak);
                if r >= sph.rr0 {
                    continue;
                }
                let s =
                    sph.dd * ((sph.rr0 / r).powf(sph.n_1) - (sph.rr0 / r).powf(sph.n_2)) / (r * r);
                std::array::from_fn(|d| s * x_ak[d])
            }
            BoundaryForceApproach::Radial => {
                let dx = (m_a / TAIT_RHO0).powf(1.0 / D as f64);
                radial_force(x_ak, k_radial, dx / dp, h, m_a, m_k)
            }
            normal => {
                let n_k = geom.unit_normal[k - geom.nrp];
                normal_force(normal, x_ak, n_k, m_a, m_k, h, dp, geom.c[a])
            }
        };
        for d in 0..D {
            ext_dvdt[a][d] += f[d];
        }
    }
    ExternalForce::of(ext_dvdt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_the_printed_piecewise_form_and_continuous() {
        let (h, c) = (1.0, 10.0);
        // q < 2/3: 2/3 beta, beta = 0.02 c^2 / y.
        let y = 0.5;
        assert!((gamma_choice1(y, h, c) - 2.0 / 3.0 * 0.02 * 100.0 / y).abs() < 1e-12);
        // 2/3 < q < 1: beta (2q - 1.5 q^2).
        let y = 0.8;
        let beta = 2.0 / y;
        assert!((gamma_choice1(y, h, c) - beta * (1.6 - 1.5 * 0.64)).abs() < 1e-12);
        // 1 < q < 2: beta/2 (2 - q)^2; 0 beyond.
        let y = 1.5;
        assert!((gamma_choice1(y, h, c) - 0.5 * (2.0 / y) * 0.25).abs() < 1e-12);
        assert_eq!(gamma_choice1(2.5, h, c), 0.0);
        // The pieces of 2q - 3q^2/2 meet 2/3 at q = 2/3 and 1/2 at q = 1.
        let at = |q: f64| gamma_choice1(q, h, c) * q / 2.0;
        for (q, want) in [(2.0 / 3.0, 2.0 / 3.0), (1.0, 0.5)] {
            assert!((at(q - 1e-9) - want).abs() < 1e-6 && (at(q + 1e-9) - want).abs() < 1e-6);
        }
        assert_eq!(gamma_choice1(-0.1, h, c), 0.0);
    }

    #[test]
    fn chi_and_p_cut_off_at_the_boundary_spacing() {
        assert_eq!(chi(0.0, 2.0), 1.0);
        assert!((chi(0.5, 2.0) - 0.75).abs() < 1e-15);
        assert_eq!(chi(2.0, 2.0), 0.0);
        assert_eq!(p_choice2(0.0, 1.0), 1.0);
        assert!((p_choice2(0.5, 1.0) - 0.5).abs() < 1e-15);
        assert_eq!(p_choice2(1.0, 1.0), 0.0);
        assert_eq!(p_choice2(2.9, 1.0), 0.0, "not 3 dp as external_force.m");
    }

    #[test]
    fn r_of_choice_2() {
        // q = y/(2h) = 1/4: A (3/4)/(1/2), A = 0.01 c^2 / h.
        let (h, c) = (2.0, 10.0);
        assert!((r_choice2(1.0, h, c) - 0.01 * 100.0 / h * 1.5).abs() < 1e-12);
        assert_eq!(r_choice2(4.0, h, c), 0.0);
    }

    #[test]
    fn normal_force_is_along_the_normal_with_m_k_over_m_a_plus_m_k() {
        let n = [0.0, 1.0];
        // a above k by y = 0.5 h, 0.25 dp along the wall; m_k = 3 m_a.
        let (h, dp, c) = (1.0, 0.5, 10.0);
        let f = normal_force(
            BoundaryForceApproach::Monaghan2003,
            [0.125, 0.5],
            n,
            1.0,
            3.0,
            h,
            dp,
            c,
        );
        let want = 0.75 * gamma_choice1(0.5, h, c) * chi(0.125, dp);
        assert_eq!(f[0], 0.0, "no tangential part");
        assert!((f[1] - want).abs() < 1e-12 && f[1] > 0.0, "repels: {f:?}");
        let f2 = normal_force(
            BoundaryForceApproach::MonaghanKos1999,
            [0.125, 0.5],
            n,
            1.0,
            1.0,
            h,
            dp,
            c,
        );
        assert!((f2[1] - 0.5 * r_choice2(0.5, h, c) * p_choice2(0.125, dp)).abs() < 1e-12);
    }

    #[test]
    fn radial_force_is_eq_29() {
        assert!((w_radial(0.0) - 1.77).abs() < 1e-12);
        assert_eq!(w_radial(2.0), 0.0);
        let (k, beta, h) = (9.81, 2.0, 0.06);
        let x = [0.03, 0.04];
        let f = radial_force(x, k, beta, h, 1.0, 1.0);
        let s = k / beta / 0.0025 * w_radial(0.05 / h);
        assert!((f[0] - s * 0.03).abs() < 1e-9 && (f[1] - s * 0.04).abs() < 1e-9);
        // Eq. (30): equal masses give 2 m_k/(m_a+m_k) = 1; a heavier k pushes harder.
        let heavier = radial_force(x, k, beta, h, 1.0, 3.0);
        assert!((heavier[1] / f[1] - 1.5).abs() < 1e-12);
    }
}
