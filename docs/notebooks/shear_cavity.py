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
# # The shear-driven cavity (the paper's Sec. 7.2, Figs. 12 and 13)
#
# A square of side 1 mm of water (nu = 1e-6 m^2/s, rho = 1000 kg/m^3), its lid moving at
# 1 mm/s: 1600 real particles on a 40 x 40 lattice and 320 virtual particles on the
# walls (Fig. 12), dt = 5e-5 s, 10000 steps to the steady state (Fig. 13: the particles,
# and the velocity field with its recirculation). The run below is `sphm run
# shear-cavity --profile corrected --steps 10000` (SPHM's example with its bugs fixed,
# on the fast engine: a few seconds), bit for bit; the tests check it against the CLI.

# %%
import json
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import sphm

sim = sphm.Simulation("shear-cavity", profile="corrected")
prm = sim.params()
print(sim, f"dt = {sim.dt}, {prm['tip']['max_nts']} steps")

# %% [markdown]
# ## Fig. 12: the initial particles
# Real particles (type 2, water) as dots, virtual ones (type -2) as grey squares.

# %%
s0 = sim.state(virtual=True)
real = s0["type"] > 0
print(f"{real.sum()} real and {(~real).sum()} virtual particles")
# The side of the square and the lid's speed, from the virtual particles on the walls:
L = s0["x"][~real].max() - s0["x"][~real].min()
lid = s0["vx"][~real].max()
print(f"side L = {L} m, lid speed U = {lid} m/s")
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(s0["x"][real], s0["y"][real], "k.", ms=3)
ax.plot(s0["x"][~real], s0["y"][~real], "s", color="0.6", ms=3)
ax.set_aspect("equal")
ax.set_title("Fig. 12: initial particles")
fig.savefig("shear_cavity_fig12.png", dpi=80)

# %% [markdown]
# ## Fig. 13: the steady state after 10000 steps

# %%
sim.step(prm["tip"]["max_nts"])
s = sim.state()
print(sim)
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5))
a.plot(s["x"], s["y"], "k.", ms=3)
a.set_title("(a) particles")
speed = np.hypot(s["vx"], s["vy"])
q = b.quiver(s["x"], s["y"], s["vx"], s["vy"], speed, cmap="viridis")
fig.colorbar(q, ax=b, label="|v| (m/s)")
b.set_title("(b) velocity")
for ax in (a, b):
    ax.set_aspect("equal")
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
fig.suptitle(f"Fig. 13: steady state at t = {sim.time:.3f} s")
fig.savefig("shear_cavity_fig13.png", dpi=80)

# %% [markdown]
# ## The velocity profile on the vertical centreline
# The SPH interpolation of the real particles' velocity at points (L/2, y):
# u(x) = sum_b m_b / rho_b u_b W(|x - x_b|, h_b), with the run's kernel, divided by the
# same sum of W (Shepard), so that the profile near the walls is not pulled to zero by
# the missing neighbours.


# %%
def centreline(state, ys, skf):
    u = np.zeros_like(ys)
    vol = state["mass"] / state["rho"]
    for k, y in enumerate(ys):
        r = np.hypot(state["x"] - L / 2, state["y"] - y)
        w = np.zeros_like(r)
        for h in np.unique(state["hsml"]):
            at = state["hsml"] == h
            w[at] = sphm.kernel(skf, r[at], h, 2)[0]
        u[k] = np.sum(vol * state["vx"] * w) / np.sum(vol * w)
    return u


ys = np.linspace(0.05 * L, 0.95 * L, 19)
u = centreline(s, ys, prm["sph"]["skf"])
fig, ax = plt.subplots(figsize=(4, 5))
ax.plot(u / lid, ys / L, "o-")
ax.axvline(0.0, color="k", lw=0.5)
ax.set_xlabel("u / U (lid)")
ax.set_ylabel("y / L")
ax.set_title("u on x = L/2")
fig.tight_layout()
fig.savefig("shear_cavity_centreline.png", dpi=80)
print(f"u_min / U = {u.min() / lid:.4f} at y / L = {ys[np.argmin(u)] / L:.2f}")

# %%
with open("shear_cavity.json", "w") as f:
    json.dump(
        {"its": sim.its, "time": sim.time, "max_speed": float(speed.max()),
         "centre_y": ys.tolist(), "centre_u": u.tolist()},
        f, indent=1,
    )
