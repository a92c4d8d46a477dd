//! `sphm.run` and `sphm.load`: a whole run, its saved states as numpy arrays.
//!
//! Not a routine of either original: the run driver of `sphm run` (Driver_SPHM.m's
//! role), keeping the saved steps in memory instead of writing step files. It steps the
//! same [`sphm::app::simulation::Simulation`] the CLI steps and saves the same steps
//! (`--save-every`'s default, [`sphm::app::run::default_save_every`]), so
//! `run.state(n)` equals the CLI's `step_0000n.csv` bit for bit. `load` reads a run
//! directory the CLI wrote (`time.csv`, `run.toml`, the CSV step files).

use crate::convert::{config_dict, resolve};
use crate::simulation::{with_sim, AnySim};
use crate::state::step_dict;
use crate::{bad_input, py_err};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphm::app::compare::{ranges, Source};
use sphm::app::config::Config;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Where a run's saved states are.
enum Saved {
    /// In memory: step -> the step file's columns.
    Memory(BTreeMap<usize, Py<PyDict>>),
    /// In a run directory the CLI wrote, read when asked.
    Dir(Source),
}

/// A run's saved steps: `steps`, `time`, `state(step)`, `params()`.
#[pyclass(name = "Run", module = "sphm")]
pub struct Run {
    /// The saved steps, in order, with their times.
    steps: Vec<usize>,
    times: Vec<f64>,
    cfg: Config,
    saved: Saved,
    /// The run directory (`load`), else `None`.
    dir: Option<PathBuf>,
}

#[pymethods]
impl Run {
    /// The numbers of the saved steps.
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.steps.iter().map(|&s| s as i64).collect())
    }

    /// The time after each saved step (as `time.csv` lists it).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.times.clone())
    }

    /// The run directory of a loaded run (`None` for a run in memory).
    #[getter]
    fn dir(&self) -> Option<String> {
        self.dir.as_ref().map(|d| d.display().to_string())
    }

    /// The state of the real particles after saved step `step` (default: the last),
    /// the step file's columns as numpy arrays (x, v in 1D; x, y, vx, vy in 2D; ...;
    /// rho, p, e, hsml).
    #[pyo3(signature = (step=None))]
    fn state<'py>(&self, py: Python<'py>, step: Option<usize>) -> PyResult<Bound<'py, PyDict>> {
        let step = match step {
            Some(s) => s,
            None => *self
                .steps
                .last()
                .ok_or_else(|| bad_input("the run has no saved step"))?,
        };
        if self.steps.binary_search(&step).is_err() {
            return Err(bad_input(format!(
                "step {step} is not saved: the saved steps are {}",
                ranges(&self.steps)
            )));
        }
        match &self.saved {
            Saved::Memory(states) => Ok(states[&step].bind(py).clone()),
            Saved::Dir(source) => {
                let d = PyDict::new(py);
                for (name, v) in source.fields(step).map_err(py_err)? {
                    d.set_item(name, crate::state::array(py, v)?)?;
                }
                Ok(d)
            }
        }
    }

    /// Every key of the run's configuration, as a dict.
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        config_dict(py, &self.cfg)
    }

    /// The configuration as TOML (what `run.toml` holds).
    fn toml(&self) -> String {
        self.cfg.to_toml()
    }

    fn __len__(&self) -> usize {
        self.steps.len()
    }

    fn __repr__(&self) -> String {
        let at = match &self.dir {
            Some(d) => format!(" in {}", d.display()),
            None => String::new(),
        };
        format!(
            "Run({} {}, saved steps {}{at})",
            self.cfg.example,
            self.cfg.profile,
            ranges(&self.steps)
        )
    }
}

/// Run an example or a TOML file as `sphm run` does and keep its saved steps.
///
/// `run(example, profile=None, steps=None, set=None, engine=None, save_every=None)`:
/// `profile` `"sphm"`, `"liu"`, `"corrected"` (the default) or `"accurate"`; `steps`
/// overrides `tip.max_nts`; `set` keys as `--set` takes them (`{"sph.skf": 2}`); `engine`
/// `"literal"` or `"fast"` (default the profile's); `save_every` as `--save-every`
/// (default every step of a run of up to 100 steps, else about 100 saved steps).
/// Ctrl-C stops the run between two steps with KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (example, profile=None, steps=None, set=None, engine=None, save_every=None))]
pub fn run(
    py: Python<'_>,
    example: &str,
    profile: Option<&str>,
    steps: Option<usize>,
    set: Option<&Bound<'_, PyAny>>,
    engine: Option<&str>,
    save_every: Option<usize>,
) -> PyResult<Run> {
    let cfg = resolve(example, profile, set, engine, steps)?;
    let save_every =
        save_every.unwrap_or_else(|| sphm::app::run::default_save_every(cfg.tip.max_nts));
    if save_every == 0 {
        return Err(bad_input(
            "save_every = 0 is not allowed: a positive number of steps",
        ));
    }
    let mut any = AnySim::new(&cfg).map_err(py_err)?;
    let mut states = BTreeMap::new();
    let (mut saved_steps, mut times) = (Vec::new(), Vec::new());
    with_sim!(&mut any, s => {
        let first = s.sim.its;
        let last = cfg.tip.nstart + cfg.tip.max_nts;
        if first == last {
            // No step to run: the initial state is the one saved step, as the CLI's.
            states.insert(first, step_dict(py, &s.sim.parts)?.unbind());
            saved_steps.push(first);
            times.push(s.sim.time);
        }
        while s.sim.its < last {
            s.step(false).map_err(py_err)?;
            let its = s.sim.its;
            if its % save_every == 0 || its == last {
                states.insert(its, step_dict(py, &s.sim.parts)?.unbind());
                saved_steps.push(its);
                times.push(s.sim.time);
            }
            py.check_signals()?;
        }
    });
    Ok(Run {
        steps: saved_steps,
        times,
        cfg,
        saved: Saved::Memory(states),
        dir: None,
    })
}

/// A run directory written by `sphm run` (its `time.csv`, `run.toml` and CSV step files).
#[pyfunction]
pub fn load(dir: PathBuf) -> PyResult<Run> {
    let toml_path = dir.join("run.toml");
    let text = std::fs::read_to_string(&toml_path).map_err(|e| {
        bad_input(format!(
            "cannot read {}: {e} (is {} a run directory of sphm run?)",
            toml_path.display(),
            dir.display()
        ))
    })?;
    let cfg = Config::from_toml_str(&text)
        .map_err(|e| py_err(e.context(format!("in {}", toml_path.display()))))?;
    let source = Source::run_dir(Path::new(&dir)).map_err(py_err)?;
    let (steps, times) = source.times().into_iter().unzip();
    Ok(Run {
        steps,
        times,
        cfg,
        saved: Saved::Dir(source),
        dir: Some(dir),
    })
}
