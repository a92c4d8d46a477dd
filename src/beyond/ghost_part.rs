//! Ports no original routine: dummy (ghost) wall particles: their pressure, density and
//! velocity from the fluid.
//!
//! Not in either original. SPHM paper Sec. 6.1 describes ghost particles (type II
//! virtual particles, Fig. 5) that fill the region outside a wall so that a fluid
//! particle near it sees a complete kernel. They are built here as Adami, Hu & Adams
//! (2012), "A generalized wall boundary condition for smoothed particle hydrodynamics",
//! J. Comput. Phys. 231:7057-7075, Sec. 2.3: fixed dummy particles on the fluid's
//! lattice continued into the wall ([`crate::scene::walls`]), which at every step take
//!
//! ```text
//! p_w   = ( sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf   (Eq. 27)
//! rho_w = the density of p_w under the equation of state                        (Eq. 28)
//! v~_w  = sum_f v_f W_wf / sum_f W_wf                                           (Eq. 22)
//! v_w   = 2 v_wall - v~_w   (no-slip, Eq. 23);  v~_w with its normal part reflected
//!         through the wall's (free-slip)
//! ```
//!
//! over the fluid particles f in the support of w (a_w = 0: the walls here do not
//! accelerate; g is the body force of `external_force`). A dummy particle with no fluid
//! in its support takes p = p(rho0) and the wall's velocity. In the SPH sums that follow
//! (density, pressure, viscosity) the dummy particles then act as fluid particles do.
//!
//! Input: the state after the density pass, the pairs and the parameters. Output: p,
//! rho, c and v of the wall particles (rows `nrp..`).

use crate::direct_find::Pairs;
use crate::particles::{dot, Particles};
use crate::scene::wall::{owner, Wall};
use crate::scheme::keys::Slip;

/// Set p, rho, c and v of every dummy wall particle of `geom` (see the module doc); the
/// fluid's p and c are set from the equation of state on the way.
pub fn ghost_part<const D: usize>(
    geom: &mut Particles<D>,
    ia: &Pairs<D>,
    walls: &[Wall<D>],
    c: &DummyConstants<D>,
) {
    let (nrp, tnp) = (geom.nrp, geom.tnp());
    crate::beyond::tait::eos(geom, c.gamma, &c.water, c.isothermal_sound_speed);
    let g = c.gravity;
    let sums = fluid_sums(geom, ia);
    let rest = c.water.water(crate::beyond::tait::TAIT_RHO0).0;
    for n in 0..tnp - nrp {
        let w = nrp + n;
        if crate::paper::body::body_of(geom.part_type[w]).is_some() {
            // (A floating body's particles take theirs from its motion, crate::beyond::dummy_body,
            // or none, crate::paper::rigid_body.)
            continue;
        }
        let wall = &walls[owner(walls, &geom.x[w])];
        let (pressure, v) = if sums.w[n] > 0.0 {
            let pw = sums.pressure(n, g);
            let v_tilde = sums.velocity(n);
            let v = match c.slip {
                Slip::NoSlip => std::array::from_fn(|d| 2.0 * wall.velocity[d] - v_tilde[d]),
                Slip::FreeSlip => {
                    let nrm = wall.normal();
                    let rel: [f64; D] = std::array::from_fn(|d| v_tilde[d] - wall.velocity[d]);
                    let vn = dot(rel, nrm);
                    std::array::from_fn(|d| v_tilde[d] - 2.0 * vn * nrm[d])
                }
            };
            (pw, v)
        } else {
            (rest, wall.velocity)
        };
        geom.rho[w] = c.water.density_of_pressure(pressure);
        (geom.p[w], geom.c[w]) = c.water.water(geom.rho[w]);
        geom.v[w] = v;
    }
}

/// Adami's sums over the fluid neighbours f of each dummy particle w (rows `nrp..`,
/// indexed from 0): sum_f W_wf, sum_f p_f W_wf, sum_f rho_f (x_w - x_f) W_wf and
/// sum_f v_f W_wf (Eqs. 22 and 27).
pub struct FluidSums<const D: usize> {
    /// sum_f W_wf.
    pub w: Vec<f64>,
    /// sum_f p_f W_wf.
    pub p: Vec<f64>,
    /// sum_f rho_f (x_w - x_f) W_wf.
    pub rho_x: Vec<[f64; D]>,
    /// sum_f v_f W_wf.
    pub v: Vec<[f64; D]>,
}

impl<const D: usize> FluidSums<D> {
    /// The sums of dummy `n`.
    pub fn at(&self, n: usize) -> FluidSum<D> {
        FluidSum {
            w: self.w[n],
            p: self.p[n],
            rho_x: self.rho_x[n],
            v: self.v[n],
        }
    }

    /// Eq. (27): p_w of dummy `n` (its sum_f W_wf > 0) for the body force less the
    /// wall's acceleration, `g_minus_a`.
    pub fn pressure(&self, n: usize, g_minus_a: [f64; D]) -> f64 {
        self.at(n).pressure(g_minus_a)
    }

    /// Eq. (22): the fluid's velocity v~_w at dummy `n` (its sum_f W_wf > 0).
    pub fn velocity(&self, n: usize) -> [f64; D] {
        self.at(n).velocity()
    }
}

/// [`FluidSums`] of one dummy particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluidSum<const D: usize> {
    /// sum_f W_wf.
    pub w: f64,
    /// sum_f p_f W_wf.
    pub p: f64,
    /// sum_f rho_f (x_w - x_f) W_wf.
    pub rho_x: [f64; D],
    /// sum_f v_f W_wf.
    pub v: [f64; D],
}

impl<const D: usize> FluidSum<D> {
    /// Eq. (27): p_w (when sum_f W_wf > 0) for the body force less the wall's
    /// acceleration, `g_minus_a`.
    pub fn pressure(&self, g_minus_a: [f64; D]) -> f64 {
        let mut pw = self.p;
        for d in 0..D {
            pw += g_minus_a[d] * self.rho_x[d];
        }
        pw / self.w
    }

    /// Eq. (22): the fluid's velocity v~_w (when sum_f W_wf > 0).
    pub fn velocity(&self) -> [f64; D] {
        std::array::from_fn(|d| self.v[d] / self.w)
    }
}

/// Sum [`FluidSums`] over the fluid-dummy pairs of `ia` (the pairs' kernel values `w`).
pub fn fluid_sums<const D: usize>(geom: &Particles<D>, ia: &Pairs<D>) -> FluidSums<D> {
    let nrp = geom.nrp;
    let nvp = geom.tnp() - nrp;
    let mut s = FluidSums {
        w: vec![0.0; nvp],
        p: vec![0.0; nvp],
        rho_x: vec![[0.0; D]; nvp],
        v: vec![[0.0; D]; nvp],
    };
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        let (f, w) = match (i < nrp, j < nrp) {
            (true, false) => (i, j),
            (false, true) => (j, i),
            _ => continue,
        };
        let wk = ia.w[k];
        let n = w - nrp;
        s.w[n] += wk;
        s.p[n] += geom.p[f] * wk;
        for d in 0..D {
            s.rho_x[n][d] += geom.rho[f] * (geom.x[w][d] - geom.x[f][d]) * wk;
            s.v[n][d] += geom.v[f][d] * wk;
        }
    }
    s
}

/// The body force g of Eq. (27): `g` (`sph.g` when gravity is on, `external_force`'s,
/// else 0) along the last axis.
pub fn dummy_gravity<const D: usize>(g: f64) -> [f64; D] {
    let mut v = [0.0; D];
    v[D - 1] = g;
    v
}

/// The constants of the dummy particles of walls and bodies (Adami et al. 2012): the
/// velocity they take, the body force g of Eq. (27), and the equation of state their
/// pressure is read through (`flp.eos`; gas particles' `p_gas` with `gamma`).
#[derive(Clone, Debug, PartialEq)]
pub struct DummyConstants<const D: usize> {
    /// `walls.slip`.
    pub slip: Slip,
    /// [`dummy_gravity`].
    pub gravity: [f64; D],
    pub water: crate::beyond::tait::WaterEos,
    /// `flp.gamma`.
    pub gamma: f64,
    /// `quirks.isothermal_sound_speed`.
    pub isothermal_sound_speed: bool,
}
