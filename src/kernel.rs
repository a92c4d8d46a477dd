//! Ports SPHM `utilities/kernel.m` and Liu & Liu `kernel.f` (subroutine `kernel`).
//! The SPHM paper gives no kernel formula (Sec. 2.2 defines the support domain, Sec. 7.1
//! names the quartic); the formulas are those of Liu & Liu (2003), pp. 62-66 and 92, in
//! the relative distance R = r_ij / h_ij:
//!
//! Smoothing kernel W(r, h) and its gradient dW/dx_i.
//!
//! | `skf` | kernel | W / alpha_d | support | alpha_d (1D, 2D, 3D) |
//! |---|---|---|---|---|
//! | 1 | cubic spline (Monaghan & Lattanzio 1985) | 2/3 - R^2 + R^3/2 (R <= 1); (2 - R)^3/6 (R <= 2) | 2h | 1/h, 15/(7 pi h^2), 3/(2 pi h^3) |
//! | 2 | Gauss (Gingold & Monaghan 1981) | exp(-R^2) | 3h | 1/(pi^(d/2) h^d) |
//! | 3 | quintic (Morris 1997) | (3-R)^5 - 6 (2-R)^5 + 15 (1-R)^5, dropping terms beyond 1, 2 | 3h | 1/(120 h), 7/(478 pi h^2), 1/(120 pi h^3) |
//! | 4 | quartic (Liu, Liu & Lam 2002) | 2/3 - 9/8 R^2 + 19/24 R^3 - 5/32 R^4 | 2h | 1/h, 15/(7 pi h^2), 315/(208 pi h^3) |
//!
//! dW/dx_i = (dW/dR) / h * x_ij / r_ij, written as `kernel.m` writes it: for the pieces
//! that contain R = 0, with x_ij / h^2 instead (no division by r_ij).
//!
//! Two quirks of the originals are switches: the 3D quintic normalisation 3/(359 pi h^3)
//! of SPHM and of Liu & Liu's book text, which integrates to 360/359 (`kernel.f` has the
//! exact 1/(120 pi h^3); `quirks.quintic_3d_norm`), and the quintic gradient for R < 1,
//! which both originals write (-120 + 120 R - 50 R^2) x/h^2 instead of the derivative
//! (-120 + 120 R^2 - 50 R^3) x/h^2 (`quirks.quintic_gradient_bug`). Integer powers are
//! products (as gfortran compiles `q**3`), not `pow` (as Octave does): the two agree to
//! an ulp.
//!
//! Input: r_ij, x_ij = x_i - x_j, h_ij and the kernel's switches. Output: (W, dW/dx_i).

use crate::parameters::{QuinticNorm, Skf};
use std::f64::consts::PI;

/// The kernel of a run: `sph.skf` and the two quintic switches of `[quirks]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothingKernel {
    /// `sph.skf`.
    pub skf: Skf,
    /// `quirks.quintic_3d_norm`.
    pub quintic_3d_norm: QuinticNorm,
    /// `quirks.quintic_gradient_bug`.
    pub quintic_gradient_bug: bool,
}

impl SmoothingKernel {
    /// The kernel `skf` without the quintic quirks.
    pub fn new(skf: Skf) -> Self {
        SmoothingKernel {
            skf,
            quintic_3d_norm: QuinticNorm::Liu,
            quintic_gradient_bug: false,
        }
    }
}

/// W and dW/dx_i of a pair at distance `r_ij` with `x_ij = x_i - x_j` and smoothing
/// length `hsml_ij` (SPHM `kernel(r_ij, x_ij, hsml_ij, geom, sph)`).
pub fn kernel<const D: usize>(
    r_ij: f64,
    x_ij: [f64; D],
    hsml_ij: f64,
    k: &SmoothingKernel,
) -> (f64, [f64; D]) {
    let h = hsml_ij;
    let r = r_ij / h; // relative distance R
    let mut w = 0.0;
    let mut dwdx = [0.0; D];
    match k.skf {
        Skf::CubicSpline => {
            let factor = cubic_spline_factor::<D>(h);
            if (0.0..=1.0).contains(&r) {
                w = factor * (2.0 / 3.0 - r * r + 0.5 * cube(r));
                let g = factor * (-2.0 + 3.0 / 2.0 * r) / (h * h);
                dwdx = x_ij.map(|x| g * x);
            } else if r > 1.0 && r <= 2.0 {
                w = factor * 1.0 / 6.0 * cube(2.0 - r);
                let g = -factor * 1.0 / 2.0 * ((2.0 - r) * (2.0 - r)) / h;
                dwdx = x_ij.map(|x| g * (x / r_ij));
            }
        }
        Skf::Gauss => {
            let factor = 1.0 / (PI.powf(D as f64 / 2.0) * h_pow::<D>(h));
            if (0.0..=3.0).contains(&r) {
                w = factor * (-(r * r)).exp();
                dwdx = x_ij.map(|x| w * (-2.0 * x / (h * h)));
            }
        }
        Skf::Quintic => {
            let factor = match D {
                1 => 1.0 / (120.0 * h),
                2 => 7.0 / (478.0 * PI * h_pow::<D>(h)),
                _ => match k.quintic_3d_norm {
                    QuinticNorm::Sphm => 3.0 / (359.0 * PI * h_pow::<D>(h)),
                    QuinticNorm::Liu => 1.0 / (120.0 * PI * h_pow::<D>(h)),
                },
            };
            if (0.0..=1.0).contains(&r) {
                w = factor * (pow5(3.0 - r) - 6.0 * pow5(2.0 - r) + 15.0 * pow5(1.0 - r));
                let dw_dr = if k.quintic_gradient_bug {
                    -120.0 + 120.0 * r - 50.0 * (r * r)
                } else {
                    -120.0 + 120.0 * (r * r) - 50.0 * cube(r)
                };
                let g = factor * dw_dr / (h * h);
                dwdx = x_ij.map(|x| g * x);
            } else if r > 1.0 && r <= 2.0 {
                w = factor * (pow5(3.0 - r) - 6.0 * pow5(2.0 - r));
                let g = factor * (-5.0 * pow4(3.0 - r) + 30.0 * pow4(2.0 - r)) / h;
                dwdx = x_ij.map(|x| g * (x / r_ij));
            } else if r > 2.0 && r <= 3.0 {
                w = factor * pow5(3.0 - r);
                let g = factor * (-5.0 * pow4(3.0 - r)) / h;
                dwdx = x_ij.map(|x| g * (x / r_ij));
            }
        }
        Skf::Quartic => {
            let factor = match D {
                1 | 2 => cubic_spline_factor::<D>(h),
                _ => 315.0 / (208.0 * PI * h_pow::<D>(h)),
            };
            if (0.0..=2.0).contains(&r) {
                let r2 = r * r;
                w = factor
                    * (2.0 / 3.0 - (9.0 / 8.0) * r2 + (19.0 / 24.0) * (r2 * r)
                        - (5.0 / 32.0) * (r2 * r2));
                let g = factor * (-9.0 / 4.0 + (19.0 / 8.0) * r - (5.0 / 8.0) * r2) / (h * h);
                dwdx = x_ij.map(|x| g * x);
            }
        }
    }
    (w, dwdx)
}

/// `scale_k` of `direct_find`: the support radius in units of h.
pub fn scale_k(skf: Skf) -> f64 {
    match skf {
        Skf::CubicSpline | Skf::Quartic => 2.0,
        Skf::Gauss | Skf::Quintic => 3.0,
    }
}

/// The normalisation alpha_d of the cubic spline (and of the quartic in 1D and 2D).
pub fn cubic_spline_factor<const D: usize>(h: f64) -> f64 {
    match D {
        1 => 1.0 / h,
        2 => 15.0 / (7.0 * PI * (h * h)),
        _ => 3.0 / (2.0 * PI * cube(h)),
    }
}

/// h^D as a product.
fn h_pow<const D: usize>(h: f64) -> f64 {
    match D {
        1 => h,
        2 => h * h,
        _ => cube(h),
    }
}

fn cube(t: f64) -> f64 {
    t * t * t
}

fn pow4(t: f64) -> f64 {
    let t2 = t * t;
    t2 * t2
}

fn pow5(t: f64) -> f64 {
    pow4(t) * t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Simpson's rule on [a, b] with n (even) intervals.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for k in 1..n {
            s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    /// The integral of W over R^d, piecewise between the kernel's break points.
    fn integral<const D: usize>(k: &SmoothingKernel, h: f64) -> f64 {
        let shell = |r: f64| {
            let w = kernel::<D>(r, [0.0; D], h, k).0;
            match D {
                1 => 2.0 * w,
                2 => 2.0 * PI * r * w,
                _ => 4.0 * PI * r * r * w,
            }
        };
        let support = scale_k(k.skf) as usize;
        (0..support)
            .map(|s| simpson(shell, s as f64 * h, (s + 1) as f64 * h, 4000))
            .sum()
    }

    fn erf(x: f64) -> f64 {
        // The truncated Gaussian's mass needs erf(3) only: series to round-off.
        let mut sum = 0.0;
        let mut term = x;
        let mut n = 0.0;
        while term.abs() > 1e-18 {
            sum += term / (2.0 * n + 1.0);
            n += 1.0;
            term *= -x * x / n;
        }
        2.0 / PI.sqrt() * sum
    }

    #[test]
    fn kernels_are_normalised_in_1d_2d_3d() {
        let h = 0.37;
        for skf in [Skf::CubicSpline, Skf::Quintic, Skf::Quartic] {
            let k = SmoothingKernel::new(skf);
            for (d, got) in [
                (1, integral::<1>(&k, h)),
                (2, integral::<2>(&k, h)),
                (3, integral::<3>(&k, h)),
            ] {
                assert!((got - 1.0).abs() < 1e-10, "{skf:?}, {d}D: integral {got}");
            }
        }
        // The Gauss kernel is cut at R = 3: its mass is that of the truncated Gaussian.
        let g = SmoothingKernel::new(Skf::Gauss);
        let e3 = erf(3.0);
        let m2 = 1.0 - (-9.0f64).exp();
        let m3 = e3 - 6.0 / PI.sqrt() * (-9.0f64).exp();
        assert!((integral::<1>(&g, h) - e3).abs() < 1e-10);
        assert!((integral::<2>(&g, h) - m2).abs() < 1e-10);
        assert!((integral::<3>(&g, h) - m3).abs() < 1e-10);
    }

    #[test]
    fn sphm_quintic_3d_normalisation_is_off_by_360_over_359() {
        let k = SmoothingKernel {
            quintic_3d_norm: QuinticNorm::Sphm,
            ..SmoothingKernel::new(Skf::Quintic)
        };
        let got = integral::<3>(&k, 1.0);
        assert!((got - 360.0 / 359.0).abs() < 1e-10, "{got}");
    }

    /// dW/dx_i against a central difference of W in each piece of each kernel, relative
    /// to the kernel's scale alpha_d / h.
    fn gradient_error<const D: usize>(k: &SmoothingKernel, dir: [f64; D], radii: &[f64]) -> f64 {
        let h = 0.8;
        let scale = kernel::<D>(0.0, [0.0; D], h, k).0 / h;
        let mut worst = 0.0f64;
        for &r in radii {
            let x: [f64; D] = std::array::from_fn(|d| r * h * dir[d]);
            let norm = |y: [f64; D]| y.iter().map(|v| v * v).sum::<f64>().sqrt();
            let (_, g) = kernel::<D>(norm(x), x, h, k);
            for d in 0..D {
                let eps = 1e-6;
                let mut xp = x;
                let mut xm = x;
                xp[d] += eps;
                xm[d] -= eps;
                let fd = (kernel::<D>(norm(xp), xp, h, k).0 - kernel::<D>(norm(xm), xm, h, k).0)
                    / (2.0 * eps);
                worst = worst.max((g[d] - fd).abs() / scale);
            }
        }
        worst
    }

    const RADII: [f64; 8] = [0.1, 0.45, 0.9, 1.2, 1.7, 1.95, 2.4, 2.8];

    #[test]
    fn gradients_equal_finite_differences_of_w() {
        for &skf in Skf::ALL {
            let k = SmoothingKernel::new(skf);
            let radii: Vec<f64> = RADII
                .iter()
                .copied()
                .filter(|&r| r < scale_k(skf))
                .collect();
            let e1 = gradient_error::<1>(&k, [1.0], &radii);
            let e2 = gradient_error::<2>(&k, [0.6, 0.8], &radii);
            let e3 = gradient_error::<3>(&k, [0.48, 0.6, 0.64], &radii);
            for (d, e) in [(1, e1), (2, e2), (3, e3)] {
                assert!(e < 1e-7, "{skf:?} {d}D: |dW/dx - FD| = {e:e}");
            }
        }
    }

    #[test]
    fn originals_quintic_gradient_is_wrong_inside_r_1() {
        let k = SmoothingKernel {
            quintic_gradient_bug: true,
            ..SmoothingKernel::new(Skf::Quintic)
        };
        assert!(gradient_error::<2>(&k, [0.6, 0.8], &[0.5]) > 1e-2);
        // Outside R = 1 the originals' pieces are right.
        assert!(gradient_error::<2>(&k, [0.6, 0.8], &[1.5, 2.5]) < 1e-7);
    }

    #[test]
    fn cubic_spline_values() {
        let k = SmoothingKernel::new(Skf::CubicSpline);
        // W(0) = 2/3 / h in 1D, and W vanishes at R = 2.
        assert!((kernel::<1>(0.0, [0.0], 2.0, &k).0 - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(kernel::<1>(4.0, [4.0], 2.0, &k).0, 0.0);
        assert_eq!(scale_k(Skf::CubicSpline), 2.0);
        assert_eq!(scale_k(Skf::Gauss), 3.0);
    }
}
