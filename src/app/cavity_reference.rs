//! Ports no original routine: finite-difference reference solution of the steady
//! shear-driven cavity.
//!
//! No original routine: the shear cavity of SPHM (paper Sec. 7.2, Fig. 13) and of Liu &
//! Liu (Example 4.3) has no closed form and neither code compares with anything. This is
//! the reference of the validation: the steady incompressible Navier-Stokes equations in the
//! streamfunction-vorticity form, in SI units,
//!
//! ```text
//! lap psi = -omega,                      u = d psi/dy,  v = -d psi/dx,
//! u d omega/dx + v d omega/dy = nu lap omega,
//! ```
//!
//! on the square [0, L]^2 with psi = 0 on the walls, the lid y = L moving with u = U,
//! second-order central differences on a uniform (n+1) x (n+1) node grid, and Thom's
//! wall vorticity omega_w = -2 psi_1 / h^2 (- 2 U / h on the lid). Solved by coupled
//! successive over-relaxation (one sweep of each equation, then the wall vorticity)
//! until both relative residuals (scaled by the size of the equation's terms) are below
//! `tol` (1e-8):
//!
//! ```text
//! r_psi   = max |lap_h psi + omega|           / max |omega|
//! r_omega = max |nu lap_h omega - u.grad_h omega| / (nu max |omega| / h^2)
//! ```
//!
//! (Scaled by U/L instead, the vorticity residual stalls at ~1e-7 on 128 cells: the
//! round-off of nu lap_h omega next to the lid corners, where omega ~ U/h.) Measured:
//! 64 cells 730 iterations 0.09 s, 128 cells 2070 iterations 1.0 s, 256 cells 7650
//! iterations 17 s; u(L/2, 0.53 L) = -0.20726, -0.20756, -0.20765 U.
//!
//! Inputs: [`CavityProblem`] (L, U, nu) and the cells per side n; output: the node
//! fields and bilinear interpolation of the velocity anywhere in the cavity.

use anyhow::{bail, Result};

/// Side, lid speed and kinematic viscosity of the cavity.
#[derive(Clone, Copy, Debug)]
pub struct CavityProblem {
    /// Side L (m).
    pub side: f64,
    /// Lid speed U (m/s) (in +x, at y = L).
    pub lid_speed: f64,
    /// Kinematic viscosity nu (m^2/s).
    pub nu: f64,
    /// Convergence tolerance of the scaled residuals.
    pub tol: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

/// Kinematic viscosity of the SPH cavity's water (m^2/s) (`viscosity`: eta = 1e-3 Pa s,
/// rho = 1000 kg/m^3).
pub const NU_WATER: f64 = 1e-6;
/// The issue's convergence tolerance.
pub const TOL: f64 = 1e-8;
/// Over-relaxation of the streamfunction sweep: the optimal factor of the model Poisson
/// problem, 2 / (1 + sin(pi/n)), but at most this (beyond it the coupled iteration
/// with Thom's wall vorticity diverges; measured on 32..256 cells).
const RELAX_PSI_MAX: f64 = 1.9;
/// Over-relaxation of the vorticity sweep (1.8 diverges on 32 and 64 cells).
const RELAX_OMEGA: f64 = 1.5;
/// Iteration limit: far more than any grid up to 256 cells needs.
const MAX_ITERATIONS: usize = 2_000_000;

impl CavityProblem {
    /// The SPHM / Liu & Liu cavity: L = 1e-3 m, U = 1e-3 m/s, nu = 1e-6 m^2/s (Re = 1).
    pub fn sphm_cavity() -> Self {
        CavityProblem {
            side: crate::examples::shear_cavity::SIDE,
            lid_speed: crate::examples::shear_cavity::V_INF,
            nu: NU_WATER,
            tol: TOL,
            max_iterations: MAX_ITERATIONS,
        }
    }

    /// Reynolds number U L / nu.
    pub fn reynolds(&self) -> f64 {
        self.lid_speed * self.side / self.nu
    }
}

/// The converged node fields.
#[derive(Clone, Debug)]
pub struct CavityReference {
    pub problem: CavityProblem,
    /// Cells per side.
    pub n: usize,
    /// Streamfunction and vorticity at node (i, j) = index j * (n+1) + i, x = i h, y = j h.
    pub psi: Vec<f64>,
    pub omega: Vec<f64>,
    /// Node velocities (u, v), same indexing.
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub iterations: usize,
    /// max(r_psi, r_omega) at the end.
    pub residual: f64,
}

/// Solve the cavity on `n` x `n` cells.
pub fn solve(pr: &CavityProblem, n: usize) -> Result<CavityReference> {
    if n < 4 {
        bail!("cavity reference grid n = {n} is not allowed: at least 4 cells per side");
    }
    let m = n + 1;
    let side = pr.side;
    let h = side / n as f64;
    let idx = |i: usize, j: usize| j * m + i;
    let mut psi = vec![0.0; m * m];
    let mut omega = vec![0.0; m * m];
    // Optimal SOR factor of the model Poisson problem on this grid.
    let relax = (2.0 / (1.0 + (std::f64::consts::PI / n as f64).sin())).min(RELAX_PSI_MAX);
    let nu = pr.nu;
    let lid = pr.lid_speed;
    let h2 = h * h;
    let wall_vorticity = |psi: &[f64], omega: &mut [f64]| {
        for k in 1..n {
            omega[idx(k, 0)] = -2.0 * psi[idx(k, 1)] / h2;
            omega[idx(k, n)] = -2.0 * psi[idx(k, n - 1)] / h2 - 2.0 * lid / h;
            omega[idx(0, k)] = -2.0 * psi[idx(1, k)] / h2;
            omega[idx(n, k)] = -2.0 * psi[idx(n - 1, k)] / h2;
        }
    };
    let vel = |psi: &[f64], i: usize, j: usize| {
        (
            (psi[idx(i, j + 1)] - psi[idx(i, j - 1)]) / (2.0 * h),
            -(psi[idx(i + 1, j)] - psi[idx(i - 1, j)]) / (2.0 * h),
        )
    };
    let residuals = |psi: &[f64], omega: &[f64]| {
        let wmax = omega.iter().fold(0.0f64, |a, w| a.max(w.abs()));
        let (mut rp, mut rw) = (0.0f64, 0.0f64);
        for j in 1..n {
            for i in 1..n {
                let k = idx(i, j);
                let lap = |f: &[f64]| (f[k + 1] + f[k - 1] + f[k + m] + f[k - m] - 4.0 * f[k]) / h2;
                rp = rp.max((lap(psi) + omega[k]).abs());
                let (u, v) = vel(psi, i, j);
                let adv = u * (omega[k + 1] - omega[k - 1]) / (2.0 * h)
                    + v * (omega[k + m] - omega[k - m]) / (2.0 * h);
                rw = rw.max((nu * lap(omega) - adv).abs());
            }
        }
        (rp / wmax, rw / (nu * wmax / h2))
    };
    let mut iterations = 0;
    let mut residual = f64::INFINITY;
    // Residuals are checked every few sweeps (they cost as much as a sweep).
    const CHECK_EVERY: usize = 10;
    wall_vorticity(&psi, &mut omega);
    while iterations < pr.max_iterations {
        for j in 1..n {
            for i in 1..n {
                let k = idx(i, j);
                let gs = 0.25 * (psi[k + 1] + psi[k - 1] + psi[k + m] + psi[k - m] + h2 * omega[k]);
                psi[k] += relax * (gs - psi[k]);
            }
        }
        wall_vorticity(&psi, &mut omega);
        for j in 1..n {
            for i in 1..n {
                let k = idx(i, j);
                let (u, v) = vel(&psi, i, j);
                let d = nu / h2;
                let (cu, cv) = (u / (2.0 * h), v / (2.0 * h));
                let gs = ((d - cu) * omega[k + 1]
                    + (d + cu) * omega[k - 1]
                    + (d - cv) * omega[k + m]
                    + (d + cv) * omega[k - m])
                    / (4.0 * d);
                omega[k] += RELAX_OMEGA * (gs - omega[k]);
            }
        }
        iterations += 1;
        if iterations % CHECK_EVERY == 0 {
            wall_vorticity(&psi, &mut omega);
            let (rp, rw) = residuals(&psi, &omega);
            residual = rp.max(rw);
            if !residual.is_finite() {
                bail!("the cavity reference iteration diverged at iteration {iterations}");
            }
            if residual < pr.tol {
                break;
            }
        }
    }
    if residual >= pr.tol {
        bail!(
            "the cavity reference did not converge to {} in {} iterations (residual {residual:e})",
            pr.tol,
            pr.max_iterations
        );
    }
    let mut u = vec![0.0; m * m];
    let mut v = vec![0.0; m * m];
    for k in 0..m {
        u[idx(k, n)] = lid;
    }
    for j in 1..n {
        for i in 1..n {
            let (a, b) = vel(&psi, i, j);
            u[idx(i, j)] = a;
            v[idx(i, j)] = b;
        }
    }
    Ok(CavityReference {
        problem: *pr,
        n,
        psi,
        omega,
        u,
        v,
        iterations,
        residual,
    })
}

impl CavityReference {
    /// Bilinear interpolation of the node velocities at (x, y) (clamped to the cavity).
    pub fn velocity(&self, x: f64, y: f64) -> [f64; 2] {
        let n = self.n;
        let m = n + 1;
        let h = self.problem.side / n as f64;
        let fx = (x / h).clamp(0.0, n as f64);
        let fy = (y / h).clamp(0.0, n as f64);
        let i = (fx.floor() as usize).min(n - 1);
        let j = (fy.floor() as usize).min(n - 1);
        let (a, b) = (fx - i as f64, fy - j as f64);
        let at = |f: &[f64]| {
            let k = j * m + i;
            (1.0 - a) * (1.0 - b) * f[k]
                + a * (1.0 - b) * f[k + 1]
                + (1.0 - a) * b * f[k + m]
                + a * b * f[k + m + 1]
        };
        [at(&self.u), at(&self.v)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of the SPH lattice's centreline, (k + 1/2) L / 40.
    fn line(pr: &CavityProblem) -> Vec<f64> {
        (0..40).map(|k| (k as f64 + 0.5) * pr.side / 40.0).collect()
    }

    fn centrelines(r: &CavityReference) -> Vec<f64> {
        let pr = r.problem;
        let mid = pr.side / 2.0;
        let mut out: Vec<f64> = line(&pr).iter().map(|&y| r.velocity(mid, y)[0]).collect();
        out.extend(line(&pr).iter().map(|&x| r.velocity(x, mid)[1]));
        out
    }

    /// The centreline velocities are grid-converged: halving h changes them by less than
    /// 1e-3 of the lid speed at 64 -> 128 cells, and the changes shrink like h^2 (ratio
    /// 4 within [3, 5]), so the 128-cell reference is within ~ (change)/3 of the limit.
    #[test]
    fn centreline_velocities_are_grid_converged() {
        let pr = CavityProblem::sphm_cavity();
        assert!((pr.reynolds() - 1.0).abs() < 1e-12);
        let lines: Vec<Vec<f64>> = [32, 64, 128]
            .iter()
            .map(|&n| {
                let r = solve(&pr, n).expect("converges");
                assert!(r.residual < TOL);
                centrelines(&r)
            })
            .collect();
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / pr.lid_speed
        };
        let d1 = diff(&lines[0], &lines[1]);
        let d2 = diff(&lines[1], &lines[2]);
        assert!(d2 < 1e-3, "64 -> 128 changes the centrelines by {d2:e} U");
        let ratio = d1 / d2;
        assert!((3.0..=5.0).contains(&ratio), "refinement ratio {ratio}");
    }
}
