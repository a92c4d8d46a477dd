"""sphm from Python: SPHM (M. Sutti's MATLAB package) and Liu & Liu's SPH code, ported
to Rust, with numpy arrays in and out.

    import sphm
    r = sphm.run("shock-tube", profile="sphm", steps=40)   # as `sphm run` makes it
    r.state(40)["rho"]                                     # step_00040.csv's column
    sim = sphm.Simulation("shock-tube", profile="sphm")     # stepped from Python
    sim.step(); sim.state(); sim.pairs(); sim.rates(); sim.params()
    sphm.port.summation_density(state, pairs, sim)          # one routine of the port

Errors carry the command line's message: `ConfigError` (bad input: key, value, what is
allowed) and `RunFailed` (a run that stopped at a step), both `sphm.Error`.
docs/python.md describes each function.
"""

from ._errors import ConfigError, Error, RunFailed
from ._sphm import Run, Simulation, load, run
from ._sphm import kernel_values as _kernel_values
from . import port

__all__ = [
    "ConfigError",
    "Error",
    "Run",
    "RunFailed",
    "Simulation",
    "kernel",
    "load",
    "port",
    "run",
]


def kernel(skf, r, h, dim, quintic_3d_norm="liu", quintic_gradient_bug=False):
    """W and dW/dr of the smoothing kernel `skf` (SPHM's sph.skf: 1 cubic spline,
    2 Gauss, 3 quintic, 4 quartic) at distances `r` (a number or an array) for the
    smoothing length `h` in `dim` dimensions (SPHM's kernel.m, Sec. 2.2).

    `quintic_3d_norm` ("liu": 1/(120 pi h^3), or SPHM's "sphm": 3/(359 pi h^3)) and
    `quintic_gradient_bug` (SPHM's quintic gradient) are the quirks of those names.
    """
    import numpy as np

    r = np.ascontiguousarray(np.atleast_1d(np.asarray(r, dtype=float)))
    return _kernel_values(int(skf), r, float(h), int(dim), quintic_3d_norm, bool(quintic_gradient_bug))
