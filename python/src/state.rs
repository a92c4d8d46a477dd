//! A particle state and its pairs as dicts of numpy arrays, and back.
//!
//! Not a routine of either original. A state's columns are the step files' (x, v in 1D;
//! x, y, vx, vy in 2D; x, y, z, vx, vy, vz in 3D; rho, p, e, hsml), one entry a
//! particle, plus mass, c (sound speed) and type (SPHM's `geom.part_type`: 1 gas, 2
//! water, negative for a virtual particle). A state with its virtual particles adds nrp
//! (the number of real ones, which come first) and virt_part_spac. Pairs are SPHM's `ia`:
//! i, j (0-based), w and dwdx (one row a pair, D columns).

use crate::bad_input;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphm::direct_find::Pairs;
use sphm::particles::Particles;

/// The step files' column names in `dim` dimensions.
pub fn columns(dim: usize) -> Vec<String> {
    sphm::app::output::header(dim)
}

/// A read-only numpy array that owns `v` (no copy).
pub fn array<'py>(py: Python<'py>, v: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let a = PyArray1::from_vec(py, v);
    a.call_method1("setflags", (false,))?;
    Ok(a)
}

/// Component `d` of the first `n` rows.
fn component<const D: usize>(rows: &[[f64; D]], n: usize, d: usize) -> Vec<f64> {
    rows[..n].iter().map(|r| r[d]).collect()
}

/// The state of `p` as a dict: its real particles, or (`virtual_too`) all of them.
pub fn state_dict<'py, const D: usize>(
    py: Python<'py>,
    p: &Particles<D>,
    virtual_too: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let n = if virtual_too { p.tnp() } else { p.nrp };
    let names = columns(D);
    let d = PyDict::new(py);
    for k in 0..D {
        d.set_item(&names[k], array(py, component(&p.x, n, k))?)?;
    }
    for k in 0..D {
        d.set_item(&names[D + k], array(py, component(&p.v, n, k))?)?;
    }
    for (name, v) in [
        ("rho", &p.rho),
        ("p", &p.p),
        ("e", &p.e),
        ("hsml", &p.hsml),
        ("mass", &p.mass),
        ("c", &p.c),
    ] {
        d.set_item(name, array(py, v[..n].to_vec())?)?;
    }
    let types: Vec<i64> = p.part_type[..n].iter().map(|&t| t as i64).collect();
    let t = PyArray1::from_vec(py, types);
    t.call_method1("setflags", (false,))?;
    d.set_item("type", t)?;
    if virtual_too {
        d.set_item("nrp", p.nrp)?;
        d.set_item("virt_part_spac", p.virt_part_spac)?;
    }
    Ok(d)
}

/// The columns of a step file (the real particles) of `p` as a dict.
pub fn step_dict<'py, const D: usize>(
    py: Python<'py>,
    p: &Particles<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = state_dict(py, p, false)?;
    for extra in ["mass", "c", "type"] {
        d.del_item(extra)?;
    }
    Ok(d)
}

/// The dimension of a state dict: 3 with a `z` column, 2 with `y`, else 1.
pub fn dim_of(state: &Bound<'_, PyDict>) -> PyResult<usize> {
    Ok(if state.contains("z")? {
        3
    } else if state.contains("y")? {
        2
    } else {
        1
    })
}

/// Column `name` of `state`, which must have `n` entries (`n = None`: any length).
fn column(state: &Bound<'_, PyDict>, name: &str, n: Option<usize>) -> PyResult<Vec<f64>> {
    let v = state
        .get_item(name)?
        .ok_or_else(|| bad_input(format!("the state has no column {name:?}")))?;
    let a: PyReadonlyArray1<'_, f64> = v.extract().map_err(|_| {
        bad_input(format!(
            "state[{name:?}] is not allowed as given: a one-dimensional array of floats"
        ))
    })?;
    let out = a.as_array().to_vec();
    if let Some(n) = n {
        if out.len() != n {
            return Err(bad_input(format!(
                "state[{name:?}] has {} entries, the state {n}",
                out.len()
            )));
        }
    }
    Ok(out)
}

/// Particles from a state dict ([`state_dict`]); mass, c, type, nrp, virt_part_spac
/// may be absent (then 0, 0, 0, every particle real, 0).
pub fn particles<const D: usize>(state: &Bound<'_, PyDict>) -> PyResult<Particles<D>> {
    let names = columns(D);
    let rho = column(state, "rho", None)?;
    let n = rho.len();
    let tnp_col = |name: &str| -> PyResult<Vec<f64>> {
        if state.contains(name)? {
            column(state, name, Some(n))
        } else {
            Ok(vec![0.0; n])
        }
    };
    let nrp: usize = match state.get_item("nrp")? {
        Some(v) => v.extract()?,
        None => n,
    };
    if nrp > n {
        return Err(bad_input(format!(
            "state[\"nrp\"] = {nrp} is not allowed: at most the {n} particles of the state"
        )));
    }
    let mut p = Particles::<D>::zeros(nrp, n - nrp);
    for k in 0..D {
        let x = column(state, &names[k], Some(n))?;
        let v = column(state, &names[D + k], Some(n))?;
        for i in 0..n {
            p.x[i][k] = x[i];
            p.v[i][k] = v[i];
        }
    }
    p.rho = rho;
    p.p = tnp_col("p")?;
    p.e = tnp_col("e")?;
    p.hsml = column(state, "hsml", Some(n))?;
    p.mass = tnp_col("mass")?;
    p.c = tnp_col("c")?;
    if let Some(t) = state.get_item("type")? {
        let t: PyReadonlyArray1<'_, i64> = t.extract().map_err(|_| {
            bad_input("state[\"type\"] is not allowed as given: an array of integers")
        })?;
        p.part_type = t.as_array().iter().map(|&t| t as i32).collect();
        if p.part_type.len() != n {
            return Err(bad_input(format!(
                "state[\"type\"] has {} entries, the state {n}",
                p.part_type.len()
            )));
        }
    }
    if let Some(s) = state.get_item("virt_part_spac")? {
        p.virt_part_spac = s.extract()?;
    }
    Ok(p)
}

/// Rows of D numbers as an (n, D) array.
pub fn rows_array<'py, const D: usize>(
    py: Python<'py>,
    rows: &[[f64; D]],
) -> PyResult<Bound<'py, PyAny>> {
    let flat = rows.as_flattened().to_vec();
    let a = PyArray1::from_vec(py, flat).reshape([rows.len(), D])?;
    Ok(a.into_any())
}

/// The pairs as a dict: i, j (0-based), w, dwdx (n, D).
pub fn pairs_dict<'py, const D: usize>(
    py: Python<'py>,
    ia: &Pairs<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let idx = |v: &[usize]| PyArray1::from_vec(py, v.iter().map(|&k| k as i64).collect());
    d.set_item("i", idx(&ia.i))?;
    d.set_item("j", idx(&ia.j))?;
    d.set_item("w", PyArray1::from_vec(py, ia.w.clone()))?;
    d.set_item("dwdx", rows_array(py, &ia.dwdx)?)?;
    Ok(d)
}

/// Pairs from a dict ([`pairs_dict`]), each index below `tnp`.
pub fn pairs<const D: usize>(d: &Bound<'_, PyDict>, tnp: usize) -> PyResult<Pairs<D>> {
    let get = |name: &str| {
        d.get_item(name)?
            .ok_or_else(|| bad_input(format!("the pairs have no entry {name:?}")))
    };
    let index = |name: &str| -> PyResult<Vec<usize>> {
        let a: PyReadonlyArray1<'_, i64> = get(name)?.extract().map_err(|_| {
            bad_input(format!(
                "pairs[{name:?}] is not allowed as given: an array of integers"
            ))
        })?;
        a.as_array()
            .iter()
            .map(|&k| {
                usize::try_from(k).ok().filter(|&k| k < tnp).ok_or_else(|| {
                    bad_input(format!(
                        "pairs[{name:?}] holds {k}: a particle index in 0..{tnp}"
                    ))
                })
            })
            .collect()
    };
    let (i, j) = (index("i")?, index("j")?);
    let w: PyReadonlyArray1<'_, f64> = get("w")?
        .extract()
        .map_err(|_| bad_input("pairs[\"w\"] is not allowed as given: an array of floats"))?;
    let w = w.as_array().to_vec();
    let dw: PyReadonlyArray2<'_, f64> = get("dwdx")?.extract().map_err(|_| {
        bad_input(format!(
            "pairs[\"dwdx\"] is not allowed as given: an array of floats of shape (n, {D})"
        ))
    })?;
    let dw = dw.as_array();
    if j.len() != i.len() || w.len() != i.len() || dw.shape() != [i.len(), D] {
        return Err(bad_input(format!(
            "the pairs do not agree: {} i, {} j, {} w and dwdx of shape {:?} (n, {D})",
            i.len(),
            j.len(),
            w.len(),
            dw.shape()
        )));
    }
    let dwdx = (0..i.len())
        .map(|k| std::array::from_fn(|c| dw[[k, c]]))
        .collect();
    Ok(Pairs { i, j, w, dwdx })
}
