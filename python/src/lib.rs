//! The compiled part of the Python package `sphm`: the library's runs, steps and literal
//! routines, with numpy arrays in and out.
//!
//! Not a routine of either original. What it offers (python/python/sphm/ names it for
//! the user):
//! - [`run`]: a run of an example or a TOML file, as `sphm run` makes it, with its saved
//!   states in memory ([`Run`]); [`load`]: a run directory the CLI wrote;
//! - [`Simulation`]: a run stepped from Python, its state, the pairs and rates of its
//!   last step, its parameters; [`kernel_values`]: the four kernels;
//! - `port_*` ([`port`]): the literal routines one by one over a state and its pairs.
//!
//! Errors are Python exceptions carrying the CLI's message ([`py_err`]): `ConfigError`
//! (a `ValueError`) where `sphm` exits with 2, `RunFailed` (a `RuntimeError`) where it
//! exits with 1. Ctrl-C raises `KeyboardInterrupt` between two steps.

// Index loops over particles and dimensions read like the equations they compute.
#![allow(clippy::needless_range_loop)]

use pyo3::prelude::*;

mod convert;
mod port;
mod runs;
mod simulation;
mod state;

pub use runs::{load, run, Run};
pub use simulation::{kernel_values, Simulation};

/// The Python exception of a library error: the CLI's message (`error: {e:#}` without
/// `error: `), as `sphm.RunFailed` where `sphm` exits with 1, else `sphm.ConfigError`
/// (both `sphm.Error`; python/python/sphm/_errors.py).
pub fn py_err(e: anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    let class = if sphm::app::run::exit_code(&e) == sphm::app::run::EXIT_FAILED {
        "RunFailed"
    } else {
        "ConfigError"
    };
    Python::attach(
        |py| match py.import("sphm._errors").and_then(|m| m.getattr(class)) {
            Ok(t) => PyErr::from_type(t.cast_into().expect("an exception class"), message),
            Err(e) => e,
        },
    )
}

/// A `ConfigError` with `message` (a bad argument of the Python interface).
pub fn bad_input(message: impl Into<String>) -> PyErr {
    py_err(anyhow::anyhow!(message.into()))
}

#[pymodule]
fn _sphm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Run>()?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(runs::run, m)?)?;
    m.add_function(wrap_pyfunction!(runs::load, m)?)?;
    m.add_function(wrap_pyfunction!(kernel_values, m)?)?;
    port::add(m)?;
    Ok(())
}
