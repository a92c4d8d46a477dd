//! `sphm.Simulation`: a run stepped from Python, and `sphm.kernel`.
//!
//! Not a routine of either original: it holds the library's run in memory
//! ([`sphm::app::simulation::Simulation`], the code that steps `sphm run`), so that a
//! `Simulation` stepped N times equals `sphm.run(..., steps=N)` and the CLI's run bit for
//! bit. Besides the state it shows what SPHM's `single_step` computed in the last step:
//! the rates it left in `tip` (`rates()`) and the interacting pairs (`pairs()`, the
//! search of Sec. 2.2 on the state that step started from).

use crate::convert::{config_dict, resolve};
use crate::state::{pairs_dict, rows_array, state_dict};
use crate::{bad_input, py_err};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphm::app::config::Config;
use sphm::app::run::RunFailed;
use sphm::app::simulation::Simulation as Sim;
use sphm::direct_find::{direct_find, Pairs};
use sphm::engine::in_pool;
use sphm::kernel::{kernel, SmoothingKernel};
use sphm::link_list::link_list;
use sphm::parameters::{Nnps, QuinticNorm, Skf};
use sphm::particles::Particles;
use sphm::scheme::keys::Setup;
use sphm::single_step::{smoothing_kernel, virtual_particles};

/// A run of one dimension, with the state its last step started from.
pub struct Stepped<const D: usize> {
    pub sim: Sim<D>,
    /// The state before the last step (`None` before the first).
    pub start: Option<Particles<D>>,
}

/// A run of any dimension.
pub enum AnySim {
    D1(Stepped<1>),
    D2(Stepped<2>),
    D3(Stepped<3>),
}

/// `$body` with `$s` bound to the `Stepped<D>` of `$any`, whatever its D.
macro_rules! with_sim {
    ($any:expr, $s:ident => $body:expr) => {
        match $any {
            AnySim::D1($s) => $body,
            AnySim::D2($s) => $body,
            AnySim::D3($s) => $body,
        }
    };
}
pub(crate) use with_sim;

impl AnySim {
    /// The run of `cfg` at its initial state, checked as `sphm run` checks it.
    pub fn new(cfg: &Config) -> anyhow::Result<AnySim> {
        fn one<const D: usize>(cfg: &Config) -> anyhow::Result<Stepped<D>> {
            let sim = Sim::<D>::new(cfg)?;
            sim.check().map_err(|e| {
                e.context(RunFailed(format!(
                    "the state at step {} cannot be run",
                    sim.its
                )))
            })?;
            Ok(Stepped { sim, start: None })
        }
        Ok(match cfg.example.dim() {
            1 => AnySim::D1(one(cfg)?),
            2 => AnySim::D2(one(cfg)?),
            _ => AnySim::D3(one(cfg)?),
        })
    }
}

impl<const D: usize> Stepped<D> {
    /// One step, as `sphm run` takes it (a failure says where the run stopped).
    pub fn step(&mut self, keep_start: bool) -> anyhow::Result<()> {
        if keep_start {
            self.start = Some(self.sim.parts.clone());
        }
        let sim = &mut self.sim;
        in_pool(|| sim.step())
            .map(|_| ())
            .map_err(|e| e.context(RunFailed("the run stopped".into())))
    }
}

impl<const D: usize> Stepped<D> {
    /// The rates of the last step as a dict (`Simulation.rates`).
    fn rates_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.sim.saved_rates();
        let rows = |flat: &[f64]| -> Vec<[f64; D]> {
            flat.chunks_exact(D)
                .map(|c| std::array::from_fn(|d| c[d]))
                .collect()
        };
        let d = PyDict::new(py);
        d.set_item("dvdt", rows_array(py, &rows(&r.dvdt))?)?;
        d.set_item("dedt", PyArray1::from_vec(py, r.dedt))?;
        d.set_item("drhodt", PyArray1::from_vec(py, r.drhodt))?;
        d.set_item("avg_v", rows_array(py, &rows(&r.avg_v))?)?;
        Ok(d)
    }
}

/// The pairs `single_step` finds on `start` (its virtual particles placed again, then
/// `direct_find` or `link_list` as `sph.NNPS` says), before floating bodies take their
/// pairs out and before any kernel-gradient correction.
pub fn search<const D: usize>(start: &Particles<D>, p: &Setup) -> anyhow::Result<Pairs<D>> {
    let mut geom = start.clone();
    if !sphm::scene::walls::builds_scene(p) && p.sph.virtual_part {
        virtual_particles(&mut geom, p.example, p.quirks.layout);
    }
    let k = smoothing_kernel(p);
    match p.sph.NNPS {
        Nnps::Direct => direct_find(&geom, &k, p.sph.max_nia),
        Nnps::LinkList => link_list(&geom, &k, p.sph.max_nia),
    }
}

/// A run stepped from Python.
///
/// `Simulation(example_or_toml, profile=None, set=None, engine=None)`: the example
/// (`"shock-tube"`, `"shear-cavity"`, ...) or TOML file, the profile (`"sphm"`,
/// `"liu"`, `"corrected"` (the default), `"accurate"`), keys as `--set` takes them
/// (`set={"sph.skf": 2}`) and the engine (`"literal"` or `"fast"`; default the
/// profile's), resolved as `sphm run` resolves them.
#[pyclass(name = "Simulation", module = "sphm")]
pub struct Simulation {
    pub inner: AnySim,
}

impl Simulation {
    /// The run's configuration.
    pub fn config(&self) -> &Config {
        with_sim!(&self.inner, s => &s.sim.cfg)
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (example_or_toml, profile=None, set=None, engine=None))]
    fn py_new(
        example_or_toml: &str,
        profile: Option<&str>,
        set: Option<&Bound<'_, PyAny>>,
        engine: Option<&str>,
    ) -> PyResult<Self> {
        let cfg = resolve(example_or_toml, profile, set, engine, None)?;
        Ok(Simulation {
            inner: AnySim::new(&cfg).map_err(py_err)?,
        })
    }

    /// Take `n` steps (Ctrl-C stops between two steps with KeyboardInterrupt); returns
    /// the number of the last completed step.
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: usize) -> PyResult<usize> {
        with_sim!(&mut self.inner, s => {
            for k in 0..n {
                s.step(k + 1 == n).map_err(py_err)?;
                py.check_signals()?;
            }
            Ok(s.sim.its)
        })
    }

    /// The state now: the step file's columns of the real particles plus mass, c and
    /// type; with `virtual=True` every particle (the real ones first) and nrp.
    #[pyo3(signature = (*, r#virtual=false))]
    fn state<'py>(&self, py: Python<'py>, r#virtual: bool) -> PyResult<Bound<'py, PyDict>> {
        with_sim!(&self.inner, s => state_dict(py, &s.sim.parts, r#virtual))
    }

    /// The state the last step started from (as `state`; before any step, the state now).
    #[pyo3(signature = (*, r#virtual=false))]
    fn start_state<'py>(&self, py: Python<'py>, r#virtual: bool) -> PyResult<Bound<'py, PyDict>> {
        with_sim!(&self.inner, s => {
            state_dict(py, s.start.as_ref().unwrap_or(&s.sim.parts), r#virtual)
        })
    }

    /// The interacting pairs of the last step (SPHM's `ia`: i, j 0-based, w = W_ij, dwdx =
    /// dW_ij/dx_i, one row a pair): the search on the state that step started from. Before
    /// any step: the pairs the first step will find.
    fn pairs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_sim!(&self.inner, s => {
            let start = s.start.as_ref().unwrap_or(&s.sim.parts);
            let ia = search(start, &s.sim.params).map_err(py_err)?;
            pairs_dict(py, &ia)
        })
    }

    /// The rates the last step left in SPHM's `tip`: dvdt (nrp, D), dedt, drhodt (the
    /// continuity equation's, else empty) and avg_v (XSPH, zero when off).
    fn rates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        with_sim!(&self.inner, s => s.rates_dict(py))
    }

    /// Every key of the run's configuration, as `sphm params` prints it, as a dict.
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        config_dict(py, self.config())
    }

    /// The configuration as TOML (what `run.toml` holds).
    fn toml(&self) -> String {
        self.config().to_toml()
    }

    /// Number of the last completed step.
    #[getter]
    fn its(&self) -> usize {
        with_sim!(&self.inner, s => s.sim.its)
    }

    /// Simulated time after the last completed step.
    #[getter]
    fn time(&self) -> f64 {
        with_sim!(&self.inner, s => s.sim.time)
    }

    /// `tip.dt` of the last completed step (before any, the first).
    #[getter]
    fn dt(&self) -> f64 {
        with_sim!(&self.inner, s => s.sim.dt)
    }

    /// The dimension.
    #[getter]
    fn dim(&self) -> usize {
        self.config().example.dim()
    }

    /// What steps the run: "fast" (the fast engine) or "literal" (the literal port).
    #[getter]
    fn engine(&self) -> &'static str {
        if with_sim!(&self.inner, s => s.sim.uses_engine()) {
            "fast"
        } else {
            "literal"
        }
    }

    fn __repr__(&self) -> String {
        let c = self.config();
        format!(
            "Simulation({} {} {}D, step {}, t = {}, engine {})",
            c.example,
            c.profile,
            c.example.dim(),
            self.its(),
            self.time(),
            self.engine()
        )
    }
}

/// Two numpy columns (`kernel_values`: W and dW/dr).
type Columns2<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// W and dW/dr of the kernel `skf` (SPHM's `sph.skf`: 1 cubic spline, 2 Gauss, 3
/// quintic, 4 quartic) at distances `r` with smoothing length `h` in `dim` dimensions
/// (SPHM `kernel.m`, Sec. 2.2). The 3D quintic's normalisation and the quintic gradient
/// as SPHM has it are the quirks `quirks.quintic_3d_norm` and
/// `quirks.quintic_gradient_bug` (here the corrected forms unless asked).
#[pyfunction]
#[pyo3(signature = (skf, r, h, dim, quintic_3d_norm="liu", quintic_gradient_bug=false))]
pub fn kernel_values<'py>(
    py: Python<'py>,
    skf: i64,
    r: PyReadonlyArray1<'py, f64>,
    h: f64,
    dim: usize,
    quintic_3d_norm: &str,
    quintic_gradient_bug: bool,
) -> PyResult<Columns2<'py>> {
    let skf = Skf::from_code(&skf).ok_or_else(|| {
        bad_input(format!(
            "sph.skf = {skf} is not allowed: {}",
            Skf::allowed()
        ))
    })?;
    let norm = QuinticNorm::from_code(&quintic_3d_norm.to_string()).ok_or_else(|| {
        bad_input(format!(
            "quirks.quintic_3d_norm = {quintic_3d_norm:?} is not allowed: {}",
            QuinticNorm::allowed()
        ))
    })?;
    if !(h.is_finite() && h > 0.0) {
        return Err(bad_input(format!("h = {h} is not allowed: a length > 0")));
    }
    let k = SmoothingKernel {
        skf,
        quintic_3d_norm: norm,
        quintic_gradient_bug,
    };
    fn along<const D: usize>(r: f64, h: f64, k: &SmoothingKernel) -> (f64, f64) {
        let mut x = [0.0; D];
        x[0] = r;
        let (w, dw) = kernel(r, x, h, k);
        (w, dw[0])
    }
    let (w, dwdr): (Vec<f64>, Vec<f64>) = r
        .as_array()
        .iter()
        .map(|&r| match dim {
            1 => Ok(along::<1>(r, h, &k)),
            2 => Ok(along::<2>(r, h, &k)),
            3 => Ok(along::<3>(r, h, &k)),
            _ => Err(bad_input(format!("dim = {dim} is not allowed: 1, 2 or 3"))),
        })
        .collect::<PyResult<Vec<_>>>()?
        .into_iter()
        .unzip();
    Ok((PyArray1::from_vec(py, w), PyArray1::from_vec(py, dwdr)))
}
