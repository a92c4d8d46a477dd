# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # One step of `single_step`, term by term, beside the paper's equations
#
# SPHM's `single_step.m` (src/single_step.rs) computes the rates of one time step in
# this order: the pairs (Sec. 2.2), the density (Eq. (22)), the equation of state
# (Eq. (19)) and the internal forces (Eqs. (23)-(24)), the artificial viscosity
# (Sec. 5.1), then the totals; `time_integration.m` (src/time_integration.rs) moves the
# particles with them (Sec. 5.4, leap-frog). Here each term is recomputed from the state
# the step started from with `sphm.port` (the literal routines one by one) and compared
# with what the step computed, bit for bit; the density also by hand, in numpy.
#
# The run is SPHM's shock tube as published (`--profile sphm`): the quartic kernel
# (`sph.skf = 4`), summation density, the ideal-gas EOS, Monaghan's artificial
# viscosity (alpha = beta = 1), no physical viscosity, no external force, fixed dt.

# %%
import json
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import sphm

sim = sphm.Simulation("shock-tube", profile="sphm")
prm = sim.params()
dt = prm["tip"]["dt"]
print(sim, "dt =", dt)
for key in ["skf", "sum_density", "visc", "visc_artificial", "heat_artificial", "ext_force"]:
    print(f"sph.{key} = {prm['sph'][key]}")

checks = {}  # what was compared, and whether it matched bit for bit


def same(name, a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    ok = a.shape == b.shape and bool(np.all(a.view(np.int64) == b.view(np.int64)))
    checks[name] = ok
    print(f"{name:<44} {'bit for bit' if ok else 'DIFFERENT'}   max |a| = {np.max(np.abs(a)):.6e}")
    return ok


# %% [markdown]
# ## Step 1
# The first step starts from the initial state: no predictor (Sec. 5.4: step 1 goes
# dt/2 from the initial rates).

# %%
start = sim.state(virtual=True)
sim.step()
after = sim.state()
pairs = sim.pairs()
print(f"{len(pairs['i'])} pairs among {len(start['rho'])} particles")

# %% [markdown]
# ### The pairs and the kernel (Sec. 2.2)
# `direct_find` keeps each pair (a, b), a < b, with r_ab < kappa h_ab (kappa = 2 for the
# quartic) and evaluates W_ab and dW_ab/dx_a. The step's pairs are those of the search on
# the state it started from:

# %%
again = sphm.port.direct_find(start, sim)
same("pairs i", again["i"], pairs["i"])
same("pairs W_ab", again["w"], pairs["w"])
same("pairs dW_ab/dx_a", again["dwdx"], pairs["dwdx"])
# W_ab as the kernel function gives it at r_ab, h_ab = (h_a + h_b)/2:
i, j = pairs["i"], pairs["j"]
r = np.abs(start["x"][i] - start["x"][j])
w_kernel, _ = sphm.kernel(prm["sph"]["skf"], r, start["hsml"][0], 1)
same("W_ab from sphm.kernel", w_kernel, pairs["w"])

# %% [markdown]
# ### Eq. (22): summation density
# $$\rho_a = \sum_{b} m_b W_{ab}$$
# with the particle's own W(0, h_a) m_a first, then each pair adding to both of its
# particles, in the pairs' order (`summation_density.m`):

# %%
rho = sphm.port.summation_density(start, pairs, sim)
same("Eq. (22) summation_density", rho, after["rho"])

m, h = start["mass"], start["hsml"]
w0, _ = sphm.kernel(prm["sph"]["skf"], np.zeros(len(h)), h[0], 1)
by_hand = w0 * m
for n in range(len(i)):
    by_hand[i[n]] += m[j[n]] * pairs["w"][n]
    by_hand[j[n]] += m[i[n]] * pairs["w"][n]
same("Eq. (22) by hand in numpy", by_hand, after["rho"])

# %% [markdown]
# ### Eq. (19) and Eqs. (23)-(24): the internal force
# `internal_force` computes p = (gamma - 1) rho e (Eq. (19)) and c, then
# $$\frac{dv_a}{dt} = -\sum_b m_b\left(\frac{p_a}{\rho_a^2} + \frac{p_b}{\rho_b^2}\right)
# \frac{\partial W_{ab}}{\partial x_a}$$
# (the viscous part of Eq. (23) vanishes: a gas has mu = 0), and the energy equation of
# Sec. 4.4, on the state with the new density:

# %%
mid = dict(start, rho=rho)
internal = sphm.port.internal_force(mid, pairs, sim)
same("Eq. (19) p", internal["p"], after["p"])
gamma = prm["flp"]["gamma"]
same("Eq. (19) p = (gamma-1) rho e by hand", (gamma - 1) * rho * start["e"], after["p"])

# %% [markdown]
# ### Sec. 5.1: Monaghan's artificial viscosity
# $$\Pi_{ab} = \frac{-\alpha c_{ab}\phi_{ab} + \beta\phi_{ab}^2}{\rho_{ab}}, \qquad
# \phi_{ab} = \frac{h_{ab}\, v^{ba}\cdot x^{ba}}{\|x^{ba}\|^2 + (0.1 h_{ab})^2}$$
# for approaching pairs, on the state with the new p and c:

# %%
mid = dict(mid, p=internal["p"], c=internal["c"])
visc = sphm.port.art_visc(mid, pairs, sim)
print(f"largest phi_ab = {visc['max_phi']:.6e}")

# %% [markdown]
# ### The totals (`single_step.m`'s last lines)
# dv/dt = internal + external + artificial viscosity; de/dt = internal + artificial
# viscosity + artificial heat (here no external force, no artificial heat):

# %%
rates = sim.rates()
nrp = start["nrp"]
zero = np.zeros_like(internal["dvdt"])
dvdt = (internal["dvdt"] + zero + visc["dvdt"])[:nrp]
dedt = (internal["dedt"] + visc["dedt"] + 0.0)[:nrp]
same("dv/dt = internal + external + art. viscosity", dvdt, rates["dvdt"])
same("de/dt = internal + art. viscosity + art. heat", dedt, rates["dedt"])

# %% [markdown]
# ### Sec. 5.4: the first step of the leap-frog
# v = v0 + dt/2 dv/dt, x = x0 + dt v; SPHM never integrates e (`quirks.frozen_energy`:
# its local de/dt stays zero), so e stays:

# %%
v1 = start["v"][:nrp] + (dt / 2.0) * dvdt[:, 0]
x1 = start["x"][:nrp] + dt * v1
same("v after step 1", v1, after["v"])
same("x after step 1", x1, after["x"])
same("e after step 1 (frozen)", start["e"][:nrp], after["e"])

# %% [markdown]
# ## Step 2: the predictor
# From step 2 on, `time_integration.m` first predicts v (and e) to the half step with the
# last rates, computes the new rates there, and goes the whole dt from the step's start:
# v = v0 + dt dv/dt(t + dt/2), x = x0 + dt v.

# %%
before = sim.state(virtual=True)
last = sim.rates()
sim.step()
after2 = sim.state()
pairs2 = sim.pairs()
half = dict(before, v=before["v"] + (dt / 2.0) * last["dvdt"][:, 0])
rho2 = sphm.port.summation_density(half, pairs2, sim)
half = dict(half, rho=rho2)
internal2 = sphm.port.internal_force(half, pairs2, sim)
half = dict(half, p=internal2["p"], c=internal2["c"])
visc2 = sphm.port.art_visc(half, pairs2, sim)
dvdt2 = (internal2["dvdt"] + np.zeros_like(internal2["dvdt"]) + visc2["dvdt"])[:nrp]
same("step 2: dv/dt at the half step", dvdt2, sim.rates()["dvdt"])
dedt2 = (internal2["dedt"] + visc2["dedt"] + 0.0)[:nrp]
same("step 2: de/dt at the half step", dedt2, sim.rates()["dedt"])
v2 = before["v"] + dt * dvdt2[:, 0]
same("step 2: v", v2, after2["v"])
same("step 2: x", before["x"] + dt * v2, after2["x"])
same("step 2: rho", rho2, after2["rho"])

# %% [markdown]
# The terms of dv/dt at step 2 along the tube: the pressure gradient of Eq. (23) and
# the artificial viscosity, which damps the oscillations behind the shock.

# %%
fig, ax = plt.subplots(figsize=(8, 4))
xs = half["x"][:nrp]
ax.plot(xs, internal2["dvdt"][:nrp, 0], ".", ms=3, label="internal force, Eq. (23)")
ax.plot(xs, visc2["dvdt"][:nrp, 0], ".", ms=3, label="artificial viscosity, Sec. 5.1")
ax.plot(xs, dvdt2[:, 0], "k-", lw=0.8, label="dv/dt, the step's total")
ax.set_xlim(-0.1, 0.1)
ax.set_xlabel("x")
ax.set_title("The terms of dv/dt at step 2")
ax.legend()
fig.tight_layout()
fig.savefig("single_step_terms.png", dpi=80)

# %%
print(f"{sum(checks.values())} of {len(checks)} terms equal the step's bit for bit")
with open("single_step.json", "w") as f:
    json.dump(checks, f, indent=1)
