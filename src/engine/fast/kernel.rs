//! Ports no original routine: the four kernels of [`crate::kernel`] in the fast engine's
//! own arithmetic: every pair's W and the factor F of its gradient, dW_ij/dx_i = F (x_i -
//! x_j), computed from r_ij^2 with products by 1/h instead of divisions and without a
//! branch (each piece computed, the pair's own selected), so that the loop over a part's
//! pairs runs in SIMD lanes: compiled for AVX-512 and for AVX2 + FMA besides the baseline,
//! the widest the CPU has chosen at run time (the `multiversion` crate).
//!
//! The numbers are those of the literal formulas up to round-off (a few ulps: the
//! factors of h are products of 1/h, the pieces' polynomials are written as the literal
//! port writes them). The test that decides whether a pair interacts is not here: it is
//! the literal one, in [`super::neighbours`].

use crate::parameters::{QuinticNorm, Skf};
use crate::single_step::smoothing_kernel;
use multiversion::multiversion;
use std::f64::consts::PI;

/// A run's kernel, resolved once.
#[derive(Clone, Copy, Debug)]
pub struct KernelSpec {
    pub skf: Skf,
    /// `quirks.quintic_gradient_bug`.
    pub quintic_bug: bool,
    /// alpha_d h^D: the normalisation without its power of h.
    pub norm: f64,
    /// The support radius in units of h (`scale_k`).
    pub scale_k: f64,
}

impl KernelSpec {
    /// The kernel of these parameters in `D` dimensions.
    pub fn new<const D: usize>(p: &crate::parameters::Parameters) -> Self {
        let k = smoothing_kernel(p);
        let norm = match k.skf {
            Skf::CubicSpline => cubic_norm(D),
            Skf::Gauss => 1.0 / PI.powf(D as f64 / 2.0),
            Skf::Quintic => match D {
                1 => 1.0 / 120.0,
                2 => 7.0 / (478.0 * PI),
                _ => match k.quintic_3d_norm {
                    QuinticNorm::Sphm => 3.0 / (359.0 * PI),
                    QuinticNorm::Liu => 1.0 / (120.0 * PI),
                },
            },
            Skf::Quartic => match D {
                1 | 2 => cubic_norm(D),
                _ => 315.0 / (208.0 * PI),
            },
        };
        KernelSpec {
            skf: k.skf,
            quintic_bug: k.quintic_gradient_bug,
            norm,
            scale_k: crate::kernel::scale_k(k.skf),
        }
    }

    /// W(0, h): a particle's own term of the summation density.
    pub fn self_value<const D: usize>(&self, h: f64) -> f64 {
        let (w, _) = self.one::<D>(0.0, 1.0 / h);
        w
    }

    /// (W, F) of one pair at r^2 = `r2` with 1/h_ij = `inv_h`.
    #[inline(always)]
    pub fn one<const D: usize>(&self, r2: f64, inv_h: f64) -> (f64, f64) {
        let c = self.norm * pow_d::<D>(inv_h);
        match self.skf {
            Skf::CubicSpline => cubic(r2, inv_h, c),
            Skf::Gauss => gauss(r2, inv_h, c),
            Skf::Quintic => quintic(r2, inv_h, c, self.quintic_bug),
            Skf::Quartic => quartic(r2, inv_h, c),
        }
    }

    /// W and F of the pairs whose r^2 is `r2` (overwritten by W), F into `f`: with one h
    /// for every pair (`h_ij` empty) or each pair's own.
    pub fn eval<const D: usize>(&self, r2_into_w: &mut [f64], f: &mut [f64], h: f64, h_ij: &[f64]) {
        if h_ij.is_empty() {
            eval_uniform::<D>(self, r2_into_w, f, h);
        } else {
            eval_varying::<D>(self, r2_into_w, f, h_ij);
        }
    }
}

fn cubic_norm(d: usize) -> f64 {
    match d {
        1 => 1.0,
        2 => 15.0 / (7.0 * PI),
        _ => 3.0 / (2.0 * PI),
    }
}

#[inline(always)]
fn pow_d<const D: usize>(t: f64) -> f64 {
    match D {
        1 => t,
        2 => t * t,
        _ => t * t * t,
    }
}

#[inline(always)]
fn sel(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

#[inline(always)]
fn pos(t: f64) -> f64 {
    sel(t > 0.0, t, 0.0)
}

/// Cubic spline: 2/3 - R^2 + R^3/2 (R <= 1), (2 - R)^3/6 (R <= 2).
#[inline(always)]
fn cubic(r2: f64, inv_h: f64, c: f64) -> (f64, f64) {
    let r = r2.sqrt();
    let q = r * inv_h;
    let w_in = c * (2.0 / 3.0 - q * q + 0.5 * (q * q * q));
    let f_in = c * (-2.0 + 1.5 * q) * (inv_h * inv_h);
    let t = pos(2.0 - q);
    let w_out = c * (1.0 / 6.0) * (t * t * t);
    let f_out = -0.5 * c * (t * t) * inv_h / r;
    let inner = q <= 1.0;
    (sel(inner, w_in, w_out), sel(inner, f_in, f_out))
}

/// Gauss: exp(-R^2), dW = -2 W x / h^2.
#[inline(always)]
fn gauss(r2: f64, inv_h: f64, c: f64) -> (f64, f64) {
    let q2 = r2 * (inv_h * inv_h);
    let w = c * (-q2).exp();
    let w = sel(q2 <= 9.0, w, 0.0);
    (w, -2.0 * w * (inv_h * inv_h))
}

/// Quintic: (3-R)^5 - 6 (2-R)^5 + 15 (1-R)^5, dropping the terms beyond 1, 2.
#[inline(always)]
fn quintic(r2: f64, inv_h: f64, c: f64, bug: bool) -> (f64, f64) {
    let r = r2.sqrt();
    let q = r * inv_h;
    let (a, b, e) = (pos(3.0 - q), pos(2.0 - q), pos(1.0 - q));
    let p5 = |t: f64| {
        let t2 = t * t;
        t2 * t2 * t
    };
    let p4 = |t: f64| {
        let t2 = t * t;
        t2 * t2
    };
    let w = c * (p5(a) - 6.0 * p5(b) + 15.0 * p5(e));
    let poly = if bug {
        -120.0 + 120.0 * q - 50.0 * (q * q)
    } else {
        -120.0 + 120.0 * (q * q) - 50.0 * (q * q * q)
    };
    let f_in = c * poly * (inv_h * inv_h);
    let f_out = c * (-5.0 * p4(a) + 30.0 * p4(b)) * inv_h / r;
    (w, sel(q <= 1.0, f_in, f_out))
}

/// Quartic: 2/3 - 9/8 R^2 + 19/24 R^3 - 5/32 R^4 (R <= 2).
#[inline(always)]
fn quartic(r2: f64, inv_h: f64, c: f64) -> (f64, f64) {
    let r = r2.sqrt();
    let q = r * inv_h;
    let q2 = q * q;
    let w =
        c * (2.0 / 3.0 - (9.0 / 8.0) * q2 + (19.0 / 24.0) * (q2 * q) - (5.0 / 32.0) * (q2 * q2));
    let f = c * (-9.0 / 4.0 + (19.0 / 8.0) * q - (5.0 / 8.0) * q2) * (inv_h * inv_h);
    let inside = q <= 2.0;
    (sel(inside, w, 0.0), sel(inside, f, 0.0))
}

/// Every pair with the same h (`sle = 0`): 1/h and the normalisation once.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma",))]
fn eval_uniform<const D: usize>(k: &KernelSpec, r2_into_w: &mut [f64], f: &mut [f64], h: f64) {
    let inv_h = 1.0 / h;
    let c = k.norm * pow_d::<D>(inv_h);
    let n = r2_into_w.len().min(f.len());
    let (w, f) = (&mut r2_into_w[..n], &mut f[..n]);
    match k.skf {
        Skf::CubicSpline => {
            for (w, f) in w.iter_mut().zip(f.iter_mut()) {
                (*w, *f) = cubic(*w, inv_h, c);
            }
        }
        Skf::Quartic => {
            for (w, f) in w.iter_mut().zip(f.iter_mut()) {
                (*w, *f) = quartic(*w, inv_h, c);
            }
        }
        Skf::Quintic => {
            let bug = k.quintic_bug;
            for (w, f) in w.iter_mut().zip(f.iter_mut()) {
                (*w, *f) = quintic(*w, inv_h, c, bug);
            }
        }
        Skf::Gauss => {
            for (w, f) in w.iter_mut().zip(f.iter_mut()) {
                (*w, *f) = gauss(*w, inv_h, c);
            }
        }
    }
}

/// Each pair its own h_ij.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma",))]
fn eval_varying<const D: usize>(
    k: &KernelSpec,
    r2_into_w: &mut [f64],
    f: &mut [f64],
    h_ij: &[f64],
) {
    let n = r2_into_w.len().min(f.len()).min(h_ij.len());
    let (w, f, h) = (&mut r2_into_w[..n], &mut f[..n], &h_ij[..n]);
    let norm = k.norm;
    macro_rules! each {
        ($formula:expr) => {
            for ((w, f), &h) in w.iter_mut().zip(f.iter_mut()).zip(h) {
                let inv_h = 1.0 / h;
                let c = norm * pow_d::<D>(inv_h);
                (*w, *f) = $formula(*w, inv_h, c);
            }
        };
    }
    match k.skf {
        Skf::CubicSpline => each!(cubic),
        Skf::Quartic => each!(quartic),
        Skf::Quintic => {
            let bug = k.quintic_bug;
            each!(|r2, inv_h, c| quintic(r2, inv_h, c, bug))
        }
        Skf::Gauss => each!(gauss),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{kernel, SmoothingKernel};

    /// W and dW/dx agree with the literal kernel to round-off, every kernel, quirk and
    /// dimension, across the support.
    #[test]
    fn kernels_agree_with_the_literal_formulas() {
        fn check<const D: usize>(skf: Skf, bug: bool) {
            let lit = SmoothingKernel {
                skf,
                quintic_3d_norm: QuinticNorm::Liu,
                quintic_gradient_bug: bug,
            };
            let mut spec = KernelSpec {
                skf,
                quintic_bug: bug,
                norm: 0.0,
                scale_k: crate::kernel::scale_k(skf),
            };
            let p = crate::app::profiles::preset(
                match D {
                    1 => crate::parameters::Example::ShockTube,
                    2 => crate::parameters::Example::ShearCavity,
                    _ => crate::parameters::Example::Box3d,
                },
                crate::app::config::Profile::Corrected,
            )
            .unwrap();
            let mut params = p.parameters();
            params.sph.skf = skf;
            params.quirks.quintic_gradient_bug = bug;
            params.quirks.quintic_3d_norm = QuinticNorm::Liu;
            spec.norm = KernelSpec::new::<D>(&params).norm;
            let h = 0.37;
            let n = 997;
            let mut worst = 0.0f64;
            let scale = kernel::<D>(0.0, [0.0; D], h, &lit).0;
            for s in 0..n {
                let r = spec.scale_k * h * s as f64 / n as f64;
                let dir: [f64; D] = std::array::from_fn(|d| [0.6, 0.8, 0.0][d]);
                let norm = dir.iter().map(|v| v * v).sum::<f64>().sqrt();
                let x: [f64; D] =
                    std::array::from_fn(|d| if D == 1 { r } else { r * dir[d] / norm });
                let r2: f64 = x.iter().map(|v| v * v).sum();
                let (w0, g0) = kernel::<D>(r2.sqrt(), x, h, &lit);
                let (w1, f1) = spec.one::<D>(r2, 1.0 / h);
                worst = worst.max((w1 - w0).abs() / scale);
                for d in 0..D {
                    worst = worst.max((f1 * x[d] - g0[d]).abs() * h / scale);
                }
                // The SIMD loops give the scalar numbers.
                let (mut wv, mut fv) = (vec![r2; 3], vec![0.0; 3]);
                spec.eval::<D>(&mut wv, &mut fv, h, &[]);
                assert_eq!((wv[2], fv[2]), (w1, f1));
                let (mut wv, mut fv) = (vec![r2; 3], vec![0.0; 3]);
                spec.eval::<D>(&mut wv, &mut fv, h, &[h, h, h]);
                assert_eq!((wv[1], fv[1]), (w1, f1));
            }
            assert!(worst < 1e-13, "{skf:?} {D}D bug {bug}: {worst:e}");
        }
        for &skf in Skf::ALL {
            for bug in [false, true] {
                check::<1>(skf, bug);
                check::<2>(skf, bug);
                check::<3>(skf, bug);
            }
        }
    }
}
