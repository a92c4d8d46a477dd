//! Ports SPHM `utilities/shocktube_exact.m` (driver `Driver_Sod_shocktube.m`); Liu & Liu
//! have no counterpart. Not in the SPHM paper (Sec. 7.1 compares with it in Fig. 11).
//! With Gamma = (g-1)/(g+1), beta = (g-1)/(2g) and the left state 1, right state 5:
//!
//! Exact solution of the Sod shock-tube Riemann problem.
//!
//! ```text
//! p3 = p4 solves (p1^beta - p^beta) sqrt((1-Gamma^2) p1^(1/g) / (Gamma^2 rho1))
//!              = (p - p5) sqrt((1-Gamma) / (rho5 (p + Gamma p5)))
//! u3 = u4 = the left-hand side at p3;   rho3 = rho1 (p3/p1)^(1/g)
//! rho4 = rho5 (p4 + Gamma p5) / (p5 + Gamma p4)
//! x1 = x0 - c1 t (rarefaction head),   x2 = x0 + (u3 - c3) t (tail),
//! x3 = x0 + u3 t (contact),            x4 = x0 + c5 sqrt(1 + (g+1)/(2g) (p4/p5 - 1)) t
//! fan: u = 2/(g+1) (c1 + (x - x0)/t), rho = rho1 f^(2/(g-1)), p = p1 f^(1/beta),
//!      f = 1 - (g-1)/2 u/c1;         e = p / ((g-1) rho) everywhere
//! ```
//!
//! SPHM solves for p3 with MATLAB's `fzero`; here bisection on [p5, p1] to round-off.

/// Left and right states at rest, the ratio of specific heats, the diaphragm position.
#[derive(Clone, Copy, Debug)]
pub struct SodProblem {
    pub rho_l: f64,
    pub p_l: f64,
    pub rho_r: f64,
    pub p_r: f64,
    pub gamma: f64,
    pub x_barrier: f64,
}

/// The initial states of the SPHM / Liu & Liu shock tube (paper Sec. 7.1).
pub const SOD: SodProblem = SodProblem {
    rho_l: 1.0,
    p_l: 1.0,
    rho_r: 0.25,
    p_r: 0.1795,
    gamma: 1.4,
    x_barrier: 0.0,
};

/// The solved wave structure (SPHM's `st_results`).
#[derive(Clone, Copy, Debug)]
pub struct SodSolution {
    pub problem: SodProblem,
    /// Star pressure p3 = p4.
    pub p3: f64,
    /// Star velocity u3 = u4.
    pub u3: f64,
    /// Density between rarefaction tail and contact.
    pub rho3: f64,
    /// Density between contact and shock.
    pub rho4: f64,
}

/// Density, velocity, pressure and specific internal energy at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
    pub e: f64,
}

fn sound_speed(gamma: f64, p: f64, rho: f64) -> f64 {
    (gamma * p / rho).sqrt()
}

/// Solve the Riemann problem (SPHM `shocktube_exact`, without the sampling grid).
pub fn shocktube_exact(pr: &SodProblem) -> SodSolution {
    let g = pr.gamma;
    let big_gamma = (g - 1.0) / (g + 1.0);
    let beta = (g - 1.0) / (2.0 * g);
    let (p1, p5) = (pr.p_l, pr.p_r);
    let left_coeff = ((1.0 - big_gamma * big_gamma) * p1.powf(1.0 / g)
        / (big_gamma * big_gamma * pr.rho_l))
        .sqrt();
    let u_left = |p: f64| (p1.powf(beta) - p.powf(beta)) * left_coeff;
    let f = |p: f64| {
        u_left(p) - (p - p5) * ((1.0 - big_gamma) / (pr.rho_r * (p + big_gamma * p5))).sqrt()
    };
    // f(p5) > 0 > f(p1) for p1 > p5: bisect to round-off.
    let (mut lo, mut hi) = (p5.min(p1), p5.max(p1));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p3 = 0.5 * (lo + hi);
    SodSolution {
        problem: *pr,
        p3,
        u3: u_left(p3),
        rho3: pr.rho_l * (p3 / p1).powf(1.0 / g),
        rho4: pr.rho_r * (p3 + big_gamma * p5) / (p5 + big_gamma * p3),
    }
}

impl SodSolution {
    /// Positions (x1, x2, x3, x4) of rarefaction head and tail, contact and shock at `t`.
    pub fn wave_positions(&self, t: f64) -> [f64; 4] {
        let pr = &self.problem;
        let g = pr.gamma;
        let c1 = sound_speed(g, pr.p_l, pr.rho_l);
        let c3 = sound_speed(g, self.p3, self.rho3);
        let c5 = sound_speed(g, pr.p_r, pr.rho_r);
        let x0 = pr.x_barrier;
        [
            x0 - c1 * t,
            x0 + (self.u3 - c3) * t,
            x0 + self.u3 * t,
            x0 + c5 * (1.0 + 0.5 * (g + 1.0) / g * (self.p3 / pr.p_r - 1.0)).sqrt() * t,
        ]
    }

    /// The exact state at position `x` and time `t > 0`.
    pub fn sample(&self, x: f64, t: f64) -> State {
        let pr = &self.problem;
        let g = pr.gamma;
        let gm1 = g - 1.0;
        let [x1, x2, x3, x4] = self.wave_positions(t);
        let (rho, u, p) = if x < x1 {
            (pr.rho_l, 0.0, pr.p_l)
        } else if x < x2 {
            let c1 = sound_speed(g, pr.p_l, pr.rho_l);
            let u = 2.0 / (g + 1.0) * (c1 + (x - pr.x_barrier) / t);
            let factor = 1.0 - gm1 / 2.0 * u / c1;
            let beta = gm1 / (2.0 * g);
            (
                pr.rho_l * factor.powf(2.0 / gm1),
                u,
                pr.p_l * factor.powf(1.0 / beta),
            )
        } else if x < x3 {
            (self.rho3, self.u3, self.p3)
        } else if x < x4 {
            (self.rho4, self.u3, self.p3)
        } else {
            (pr.rho_r, 0.0, pr.p_r)
        };
        State {
            rho,
            u,
            p,
            e: p / (rho * gm1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn star_state_of_the_shock_tube() {
        let s = shocktube_exact(&SOD);
        assert!((s.p3 - 0.42935).abs() < 5e-6, "p* = {}", s.p3);
        assert!((s.u3 - 0.67310).abs() < 5e-6, "u* = {}", s.u3);
        assert!((s.rho3 - 0.54666).abs() < 5e-6, "rho3 = {}", s.rho3);
        assert!((s.rho4 - 0.45733).abs() < 5e-6, "rho4 = {}", s.rho4);
        let [x1, x2, x3, x4] = s.wave_positions(0.2);
        for (got, want) in [(x1, -0.2366), (x2, -0.0751), (x3, 0.1346), (x4, 0.2969)] {
            assert!((got - want).abs() < 1e-4, "{got} vs {want}");
        }
    }

    #[test]
    fn sampled_states_are_continuous_in_the_fan_and_jump_at_the_waves() {
        let s = shocktube_exact(&SOD);
        let t = 0.2;
        let [x1, x2, x3, x4] = s.wave_positions(t);
        let eps = 1e-9;
        let a = s.sample(x1 - eps, t);
        let b = s.sample(x1 + eps, t);
        assert!((a.rho - b.rho).abs() < 1e-6 && (a.p - b.p).abs() < 1e-6);
        let a = s.sample(x2 - eps, t);
        let b = s.sample(x2 + eps, t);
        assert!((a.rho - b.rho).abs() < 1e-6 && (a.u - b.u).abs() < 1e-6);
        // Contact: pressure and velocity continuous, density jumps.
        let a = s.sample(x3 - eps, t);
        let b = s.sample(x3 + eps, t);
        assert_eq!(a.p, b.p);
        assert!((a.rho - b.rho).abs() > 0.05);
        // Shock: everything jumps.
        let a = s.sample(x4 - eps, t);
        let b = s.sample(x4 + eps, t);
        assert!(a.p > b.p && a.rho > b.rho && a.u > b.u);
        assert_eq!((b.rho, b.u, b.p), (0.25, 0.0, 0.1795));
        assert!(
            (b.e - 1.795).abs() < 1e-12,
            "e = p/((gamma-1) rho) = {}",
            b.e
        );
    }
}
