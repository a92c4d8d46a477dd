//! `sphm.port`: the literal routines one by one, over a state and its pairs.
//!
//! Not a routine of either original: each function here calls one module of the literal
//! port (the top of the library, one module per routine of SPHM and Liu & Liu) on a
//! state dict and a pairs dict ([`crate::state`]), with the keys of `params` (a
//! `Simulation` or the dict of `Simulation.params()`) that routine reads, and returns
//! what it returns. So a student recomputes one term of one equation from the state a
//! step started from and compares it with what the step computed.

use crate::convert::config_of;
use crate::py_err;
use crate::state::{dim_of, pairs as pairs_of, pairs_dict, particles, rows_array};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphm::parameters::{Nnps, Parameters};
use sphm::single_step::smoothing_kernel;

/// `$body` with the const `$d` set to `$dim` (1, 2 or 3).
macro_rules! by_dim {
    ($dim:expr, $d:ident => $body:expr) => {
        match $dim {
            1 => {
                const $d: usize = 1;
                $body
            }
            2 => {
                const $d: usize = 2;
                $body
            }
            _ => {
                const $d: usize = 3;
                $body
            }
        }
    };
}

/// `$body` with `$p` the parameters of `$params`, `$geom` the particles of `$state`
/// (dimension `$d`) and `$ia` the pairs of `$pairs`: what every routine over a state and
/// its pairs starts from.
macro_rules! over_pairs {
    ($state:expr, $pairs:expr, $params:expr, |$p:ident, $geom:ident: $d:ident, $ia:ident| $body:expr) => {{
        let $p = parameters($params)?;
        by_dim!(dim_of($state)?, $d => {
            #[allow(unused_mut)]
            let mut $geom = particles::<$d>($state)?;
            let $ia = pairs_of::<$d>($pairs, $geom.tnp())?;
            $body
        })
    }};
}

/// The parameters of a `params` argument.
fn parameters(params: &Bound<'_, PyAny>) -> PyResult<Parameters> {
    Ok(config_of(params)?.parameters())
}

/// The pairs of `state` found by `nnps`'s search, with W and dW/dx.
fn pairs_by<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
    nnps: Nnps,
) -> PyResult<Bound<'py, PyDict>> {
    let p = parameters(params)?;
    let k = smoothing_kernel(&p);
    by_dim!(dim_of(state)?, D => {
        let geom = particles::<D>(state)?;
        let ia = match nnps {
            Nnps::Direct => sphm::direct_find::direct_find(&geom, &k, p.sph.max_nia),
            Nnps::LinkList => sphm::link_list::link_list(&geom, &k, p.sph.max_nia),
        }
        .map_err(py_err)?;
        pairs_dict(py, &ia)
    })
}

/// `direct_find` (`sph.NNPS = 1`, Sec. 2.2): every pair closer than `scale_k` h, with W
/// and dW/dx. Returns the pairs (i, j, w, dwdx).
#[pyfunction]
fn port_direct_find<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    pairs_by(py, state, params, Nnps::Direct)
}

/// `link_list` (`sph.NNPS = 2`): the same pairs by a cell list (Liu & Liu's order).
#[pyfunction]
fn port_link_list<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    pairs_by(py, state, params, Nnps::LinkList)
}

/// `summation_density`, Eq. (22): rho_i = sum_j m_j W_ij (with `sph.normalized_density`
/// divided by sum_j m_j / rho_j W_ij). Returns rho of every particle of the state.
#[pyfunction]
fn port_summation_density<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        sphm::summation_density::summation_density(
            &mut geom,
            &ia,
            &smoothing_kernel(&p),
            p.sph.normalized_density,
        );
        Ok(PyArray1::from_vec(py, geom.rho))
    })
}

/// `continuity_density`, Sec. 4.1.2: drho_i/dt = sum_j m_j v_ij . dW_ij/dx_i. Returns
/// drho/dt of every particle.
#[pyfunction]
fn port_continuity_density<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        let drhodt = sphm::continuity_density::continuity_density(
            &geom,
            &ia,
            p.quirks.continuity_sign_flipped,
        );
        Ok(PyArray1::from_vec(py, drhodt))
    })
}

/// `viscosity`: the dynamic viscosity eta of each particle (water 1e-3 Pa s, gas 0).
#[pyfunction]
fn port_viscosity<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    by_dim!(dim_of(state)?, D => {
        let geom = particles::<D>(state)?;
        Ok(PyArray1::from_vec(py, sphm::viscosity::viscosity(&geom)))
    })
}

/// `internal_force`: the equation of state (Eqs. (19)-(21)), then Eqs. (23)-(24), the
/// pressure and viscous accelerations, and the energy equation of Sec. 4.4. `eta`:
/// the viscosities (default `viscosity(state)`). Returns dvdt (tnp, D), dedt, and the
/// p and c the equation of state gave.
#[pyfunction]
#[pyo3(signature = (state, pairs, params, eta=None))]
fn port_internal_force<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
    eta: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        let eta = match eta {
            Some(e) => e.as_array().to_vec(),
            None => sphm::viscosity::viscosity(&geom),
        };
        if eta.len() != geom.tnp() {
            return Err(crate::bad_input(format!(
                "eta has {} entries, the state {}",
                eta.len(),
                geom.tnp()
            )));
        }
        let f = sphm::internal_force::internal_force(
            &mut geom,
            &eta,
            &ia,
            &p.sph,
            &p.flp,
            p.quirks.isothermal_sound_speed,
        );
        let d = PyDict::new(py);
        d.set_item("dvdt", rows_array(py, &f.dvdt)?)?;
        d.set_item("dedt", PyArray1::from_vec(py, f.dedt))?;
        d.set_item("p", PyArray1::from_vec(py, geom.p))?;
        d.set_item("c", PyArray1::from_vec(py, geom.c))?;
        Ok(d)
    })
}

/// `art_visc`, Sec. 5.1: Monaghan's artificial viscosity with `sph.alpha`, `sph.beta`.
/// Returns dvdt (tnp, D), dedt and max_phi (the largest phi_ij, for the time step).
#[pyfunction]
fn port_art_visc<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        let a = sphm::art_visc::art_visc(&geom, &ia, p.sph.alpha, p.sph.beta);
        let d = PyDict::new(py);
        d.set_item("dvdt", rows_array(py, &a.dvdt)?)?;
        d.set_item("dedt", PyArray1::from_vec(py, a.dedt))?;
        d.set_item("max_phi", a.max_phi)?;
        Ok(d)
    })
}

/// `external_force`, Secs. 6.2-6.3 as the originals have them: gravity and the
/// boundary force between real and virtual particles. Returns dvdt (tnp, D) and the
/// magnitude of each particle's.
#[pyfunction]
fn port_external_force<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        let f = sphm::external_force::external_force(&geom, &ia, &p.sph);
        let d = PyDict::new(py);
        d.set_item("dvdt", rows_array(py, &f.dvdt)?)?;
        d.set_item("magnitude", PyArray1::from_vec(py, f.magnitude))?;
        Ok(d)
    })
}

/// `art_heat`, Sec. 5.2: the artificial heat flux with `sph.heat_alpha`,
/// `sph.heat_beta`. Returns de/dt of every particle.
#[pyfunction]
fn port_art_heat<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        let h = sphm::art_heat::art_heat(
            &geom,
            &ia,
            p.sph.heat_alpha,
            p.sph.heat_beta,
            p.quirks.art_heat_form,
        );
        Ok(PyArray1::from_vec(py, h))
    })
}

/// `av_vel` (XSPH, not in the paper): the average-velocity correction with
/// `sph.epsilon`. Returns avg_v (tnp, D).
#[pyfunction]
fn port_av_vel<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        rows_array(py, &sphm::av_vel::av_vel(&geom, &ia, p.sph.epsilon))
    })
}

/// `hsml_update`, Sec. 5.3, Eq. (25): the smoothing lengths after a step of `dt` as
/// `sph.sle` says. Returns h of every particle.
#[pyfunction]
fn port_hsml_update<'py>(
    py: Python<'py>,
    state: &Bound<'py, PyDict>,
    pairs: &Bound<'py, PyDict>,
    params: &Bound<'py, PyAny>,
    dt: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    over_pairs!(state, pairs, params, |p, geom: D, ia| {
        sphm::hsml_update::hsml_update(&mut geom, &ia, p.sph.sle, p.sph.sle_sigma, dt);
        Ok(PyArray1::from_vec(py, geom.hsml))
    })
}

/// The exact solution of the Sod shock tube at positions `x` and time `t`
/// (`shocktube_exact`, Sec. 7.1; the paper's Fig. 11). Returns rho, u, p, e.
#[pyfunction]
fn port_shocktube_exact<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    t: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let sol = sphm::shocktube_exact::shocktube_exact(&sphm::shocktube_exact::SOD);
    let states: Vec<_> = x.as_array().iter().map(|&x| sol.sample(x, t)).collect();
    let d = PyDict::new(py);
    d.set_item(
        "rho",
        PyArray1::from_vec(py, states.iter().map(|s| s.rho).collect()),
    )?;
    d.set_item(
        "u",
        PyArray1::from_vec(py, states.iter().map(|s| s.u).collect()),
    )?;
    d.set_item(
        "p",
        PyArray1::from_vec(py, states.iter().map(|s| s.p).collect()),
    )?;
    d.set_item(
        "e",
        PyArray1::from_vec(py, states.iter().map(|s| s.e).collect()),
    )?;
    Ok(d)
}

/// Add the `port_*` functions to the module (python/python/sphm/port.py names them).
pub fn add(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(port_direct_find, m)?)?;
    m.add_function(wrap_pyfunction!(port_link_list, m)?)?;
    m.add_function(wrap_pyfunction!(port_summation_density, m)?)?;
    m.add_function(wrap_pyfunction!(port_continuity_density, m)?)?;
    m.add_function(wrap_pyfunction!(port_viscosity, m)?)?;
    m.add_function(wrap_pyfunction!(port_internal_force, m)?)?;
    m.add_function(wrap_pyfunction!(port_art_visc, m)?)?;
    m.add_function(wrap_pyfunction!(port_external_force, m)?)?;
    m.add_function(wrap_pyfunction!(port_art_heat, m)?)?;
    m.add_function(wrap_pyfunction!(port_av_vel, m)?)?;
    m.add_function(wrap_pyfunction!(port_hsml_update, m)?)?;
    m.add_function(wrap_pyfunction!(port_shocktube_exact, m)?)?;
    Ok(())
}
