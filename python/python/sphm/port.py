"""The literal routines one by one (the top of the library: one module per routine of
SPHM and Liu & Liu), over a state and its pairs.

A state is a dict of numpy arrays with the step files' columns (x, v in 1D; x, y, vx,
vy in 2D; x, y, z, vx, vy, vz in 3D; rho, p, e, hsml) plus mass, c and type, as
`Simulation.state(virtual=True)` returns it (with nrp, the number of real particles,
which come first). Pairs are SPHM's `ia` as `Simulation.pairs()` returns them: i, j
(0-based), w = W_ij and dwdx = dW_ij/dx_i (one row a pair). `params` is a Simulation
or the dict of `Simulation.params()`: each routine reads the keys the original reads.

Each routine returns what the original computes, for every particle of the state; the
step sums them in `single_step` (src/single_step.rs) in the originals' order.
"""

from ._sphm import (
    port_art_heat as art_heat,
    port_art_visc as art_visc,
    port_av_vel as av_vel,
    port_continuity_density as continuity_density,
    port_direct_find as direct_find,
    port_external_force as external_force,
    port_hsml_update as hsml_update,
    port_internal_force as internal_force,
    port_link_list as link_list,
    port_shocktube_exact as shocktube_exact,
    port_summation_density as summation_density,
    port_viscosity as viscosity,
)

__all__ = [
    "art_heat",
    "art_visc",
    "av_vel",
    "continuity_density",
    "direct_find",
    "external_force",
    "hsml_update",
    "internal_force",
    "link_list",
    "shocktube_exact",
    "summation_density",
    "viscosity",
]
