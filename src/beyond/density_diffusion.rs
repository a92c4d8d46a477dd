//! Ports no original routine: density diffusion: a diffusive term in the continuity
//! equation (delta-SPH).
//!
//! Not in either original. The continuity density (Sec. 4.1.2) lets a particle's density
//! drift from its neighbours' in modes the momentum equation does not see: in a tank at
//! rest, rows a little denser and lighter in turn below the free surface. Molteni &
//! Colagrossi (2009), "A simple procedure to improve the pressure evaluation in
//! hydrodynamic context using the SPH", Comput. Phys. Commun. 180:861-872, Eq. (9), add to
//! drho_i/dt
//!
//! ```text
//! D_i = 2 delta h c0 sum_j psi_ij (x_ji . dW_ij/dx_i) / (|x_ij|^2 + eta^2)  m_j / rho_j
//! ```
//!
//! with eta^2 = 0.01 h^2 and delta = 0.1 (Antuono et al. 2010, Comput. Phys. Commun.
//! 181:532, Sec. 3). Their psi_ij = rho_j - rho_i diffuses the hydrostatic density
//! gradient too; as Fourtakas, Dominguez, Vacondio & Rogers (2019), Comput. Fluids
//! 190:346, Eq. (12), only the density beyond the hydrostatic difference is diffused:
//!
//! ```text
//! psi_ij = rho_j - rho( p(rho_i) + rho0 g . (x_j - x_i) )
//! ```
//!
//! (rho(p) the equation of state's inverse, [`crate::eos::density_of_pressure`]; written
//! so, psi vanishes exactly in a hydrostatic state, and is rho_j - rho_i without gravity).
//! Only between fluid particles (the dummy walls take their density from the fluid's
//! pressure, [`crate::beyond::ghost_part`]); h and c0 are the pair's mean smoothing length and the
//! fluid's sound speed `flp.c_art_water`; delta is `sph.density_diffusion`.
//!
//! Input: the state after the continuity pass (density, mass, position, h), the pairs'
//! kernel gradients, the parameters. Output: D_i added to `drhodt` of the real particles.

use crate::beyond::ghost_part::dummy_gravity;
use crate::beyond::tait::WaterEos;
use crate::beyond::tait::TAIT_RHO0;
use crate::direct_find::Pairs;
use crate::particles::{dot, sub, Particles};

/// eta^2 / h^2 of the denominator (Molteni & Colagrossi 2009: eta = 0.1 h).
pub const ETA2_OVER_H2: f64 = 0.01;

/// Add D_i (see the module doc) with delta = `sph.density_diffusion` to `drhodt`;
/// `water` the equation of state, `gravity` g along the last axis (0 without).
pub fn density_diffusion<const D: usize>(
    geom: &Particles<D>,
    ia: &Pairs<D>,
    delta: f64,
    water: &WaterEos,
    gravity: f64,
    drhodt: &mut [f64],
) {
    let nrp = geom.nrp;
    let g = dummy_gravity::<D>(gravity);
    // p(rho_i) of the fluid particles, once each (geom.p is the last step's).
    let pressure: Vec<f64> = geom.rho[..nrp].iter().map(|&r| water.water(r).0).collect();
    for k in 0..ia.niap() {
        let (i, j) = (ia.i[k], ia.j[k]);
        if i >= nrp || j >= nrp {
            continue;
        }
        let x_ij = sub(geom.x[i], geom.x[j]);
        let h = 0.5 * (geom.hsml[i] + geom.hsml[j]);
        let (di, dj) = pair_terms(
            delta,
            water,
            g,
            x_ij,
            ia.dwdx[k],
            h,
            (geom.rho[i], pressure[i], geom.mass[i]),
            (geom.rho[j], pressure[j], geom.mass[j]),
        );
        drhodt[i] += di;
        drhodt[j] += dj;
    }
}

/// A fluid pair's terms of D_i and D_j (see the module doc): `x_ij`, dW_ij/dx_i `dwdx`,
/// the pair's mean `h`, gravity `g`, and each partner's (rho, p(rho), m).
#[allow(clippy::too_many_arguments)]
pub fn pair_terms<const D: usize>(
    delta: f64,
    water: &WaterEos,
    g: [f64; D],
    x_ij: [f64; D],
    dwdx: [f64; D],
    h: f64,
    (rho_i, p_i, m_i): (f64, f64, f64),
    (rho_j, p_j, m_j): (f64, f64, f64),
) -> (f64, f64) {
    pair_terms_by(
        delta,
        water.c0,
        g,
        x_ij,
        dwdx,
        h,
        (rho_i, m_i),
        (rho_j, m_j),
        |dp| water.density_of_pressure(p_i + dp),
        |dp| water.density_of_pressure(p_j + dp),
    )
}

/// [`pair_terms`] with the equation of state's inverse near each partner given:
/// `rho_near_i(dp)` = rho(p(rho_i) + dp), `rho_near_j(dp)` = rho(p(rho_j) + dp); `c0` the
/// sound speed.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn pair_terms_by<const D: usize>(
    delta: f64,
    c0: f64,
    g: [f64; D],
    x_ij: [f64; D],
    dwdx: [f64; D],
    h: f64,
    (rho_i, m_i): (f64, f64),
    (rho_j, m_j): (f64, f64),
    rho_near_i: impl Fn(f64) -> f64,
    rho_near_j: impl Fn(f64) -> f64,
) -> (f64, f64) {
    // (x_ji . dW_ij/dx_i) / (|x_ij|^2 + eta^2): positive.
    let f = -dot(x_ij, dwdx) / (dot(x_ij, x_ij) + ETA2_OVER_H2 * h * h);
    // p_j - p_i of a hydrostatic state: rho0 g . (x_j - x_i).
    let dp = -TAIT_RHO0 * dot(g, x_ij);
    let psi_ij = rho_j - rho_near_i(dp);
    let psi_ji = rho_i - rho_near_j(-dp);
    let coef = 2.0 * delta * h * c0 * f;
    (coef * psi_ij * m_j / rho_j, coef * psi_ji * m_i / rho_i)
}
