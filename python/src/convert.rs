//! Python values to and from TOML, and a run's configuration from Python arguments.
//!
//! Not a routine of either original: the `set={...}` of `sphm.run` and
//! `sphm.Simulation` becomes the CLI's `--set key=value` list, so a value is checked by
//! the same code with the same message ([`sphm::app::run::resolve`]).

use crate::{bad_input, py_err};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use sphm::app::config::Config;
use toml::{Table, Value};

/// A Python value as TOML: bool, int, float, str, list or tuple, dict.
pub fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    if v.is_instance_of::<PyBool>() {
        Ok(Value::Boolean(v.extract()?))
    } else if v.is_instance_of::<PyInt>() {
        let n: i64 = v.extract().map_err(|_| {
            bad_input(format!(
                "{key} = {v} is not allowed: an integer that TOML holds (at most {})",
                i64::MAX
            ))
        })?;
        Ok(Value::Integer(n))
    } else if v.is_instance_of::<PyFloat>() {
        Ok(Value::Float(v.extract()?))
    } else if v.is_instance_of::<PyString>() {
        Ok(Value::String(v.extract()?))
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        Ok(Value::Array(
            items
                .iter()
                .map(|x| to_toml(key, x))
                .collect::<PyResult<_>>()?,
        ))
    } else if let Ok(d) = v.cast::<PyDict>() {
        let mut t = Table::new();
        for (k, x) in d.iter() {
            let k: String = k.extract()?;
            let sub = format!("{key}.{k}");
            t.insert(k, to_toml(&sub, &x)?);
        }
        Ok(Value::Table(t))
    } else {
        Err(bad_input(format!(
            "{key} = {v} is not allowed: a bool, int, float, str, list or dict"
        )))
    }
}

/// A TOML value as Python: tables become dicts, arrays lists.
pub fn from_toml<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Integer(n) => n.into_pyobject(py)?.into_any(),
        Value::Float(x) => x.into_pyobject(py)?.into_any(),
        Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let items: Vec<Bound<'py, PyAny>> = a
                .iter()
                .map(|x| from_toml(py, x))
                .collect::<PyResult<_>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, from_toml(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// The `--set key=value` list of a `set=` argument: a dict `{"sph.skf": 2}` (values as
/// Python values) or a list of `"key=value"` strings as the CLI takes them.
pub fn set_list(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(set) = set else {
        return Ok(Vec::new());
    };
    if set.is_none() {
        return Ok(Vec::new());
    }
    if let Ok(d) = set.cast::<PyDict>() {
        let mut out = Vec::new();
        for (k, v) in d.iter() {
            let k: String = k.extract().map_err(|_| {
                bad_input(format!(
                    "set: the key {k} is not allowed: a string such as \"sph.skf\""
                ))
            })?;
            out.push(format!("{k}={}", to_toml(&k, &v)?));
        }
        return Ok(out);
    }
    let items: Vec<Bound<'_, PyAny>> = set
        .try_iter()
        .map_err(|_| bad_input("set is not allowed as given: a dict {\"sph.skf\": 2} or a list of \"key=value\" strings"))?
        .collect::<PyResult<_>>()?;
    items
        .iter()
        .map(|s| {
            s.extract::<String>().map_err(|_| {
                bad_input(format!(
                    "set: {s} is not allowed: a \"key=value\" string, e.g. \"sph.skf=2\""
                ))
            })
        })
        .collect()
}

/// The configuration of `target` (an example name or a TOML file) as `sphm run` resolves
/// it from `--profile`, `--set`, `--engine` and `--steps`.
pub fn resolve(
    target: &str,
    profile: Option<&str>,
    set: Option<&Bound<'_, PyAny>>,
    engine: Option<&str>,
    steps: Option<usize>,
) -> PyResult<Config> {
    let mut sets = set_list(set)?;
    if let Some(e) = engine {
        sets.push(format!("engine={e}"));
    }
    sphm::app::run::resolve(target, profile, &sets, steps).map_err(py_err)
}

/// A run's configuration as a Python dict: the tables of `run.toml` and `sphm params`
/// ([`Config::to_toml`], read back).
pub fn config_dict<'py>(py: Python<'py>, cfg: &Config) -> PyResult<Bound<'py, PyAny>> {
    let table: Table = cfg
        .to_toml()
        .parse()
        .map_err(|e: toml::de::Error| py_err(e.into()))?;
    from_toml(py, &Value::Table(table))
}

/// The configuration of a `params` argument: a `Simulation`, or a dict of a complete
/// configuration (as `Simulation.params()` returns it).
pub fn config_of(params: &Bound<'_, PyAny>) -> PyResult<Config> {
    if let Ok(sim) = params.cast::<crate::Simulation>() {
        return Ok(sim.borrow().config().clone());
    }
    match to_toml("params", params)? {
        Value::Table(t) => {
            Config::from_toml_str(&toml::to_string(&t).map_err(|e| py_err(e.into()))?)
                .map_err(py_err)
        }
        _ => Err(bad_input(
            "params is not allowed as given: a Simulation or the dict of Simulation.params()",
        )),
    }
}
