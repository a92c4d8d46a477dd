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
# # The shock tube against the exact solution (the paper's Sec. 7.1, Fig. 11)
#
# SPHM's example 1: Sod's tube on [-0.6, 0.6], 320 particles of spacing 0.0015 on the
# left (rho = 1, p = 1) and 80 of spacing 0.0075 on the right (rho = 0.25, p = 0.1795),
# an ideal gas with gamma = 1.4, 40 steps of dt = 0.005 to t = 0.2. The run below is
# the one `sphm run shock-tube --profile sphm` makes (bit for bit; the tests check it),
# beside the `corrected` profile (SPHM with its bugs fixed) and the exact solution
# (`shocktube_exact`).
#
# The errors are the volume-weighted means of `sphm validate shock-tube` over
# |x| <= 0.4 (weights m_i / rho_i): L1(q) = sum_i w_i |q_i - q_exact(x_i)| / sum_i w_i.

# %%
import json
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import sphm

WINDOW = 0.4  # the error window |x| <= 0.4 of `sphm validate shock-tube`

T_END = 0.2  # the paper's final time

# %% [markdown]
# ## The runs
# A `Simulation` keeps the particles' masses, which the error weights need. Each runs
# to t = 0.2 (the 40 steps of the paper; the `sphm` profile's `tip.max_nts` is 100).

# %%
runs = {}
for profile in ["sphm", "corrected"]:
    sim = sphm.Simulation("shock-tube", profile=profile)
    sim.step(round(T_END / sim.dt))
    runs[profile] = sim
    print(sim)

# %% [markdown]
# ## The errors against the exact solution at t = 0.2


# %%
def errors(sim):
    s = sim.state()
    x = s["x"]
    exact = sphm.port.shocktube_exact(x, sim.time)
    inside = np.abs(x) <= WINDOW
    w = (s["mass"] / s["rho"])[inside]
    out = {}
    for q, q_exact in [("rho", "rho"), ("v", "u"), ("p", "p"), ("e", "e")]:
        d = (s[q] - exact[q_exact])[inside]
        out[q] = {
            "L1": float(np.sum(w * np.abs(d)) / np.sum(w)),
            "L2": float(np.sqrt(np.sum(w * d * d) / np.sum(w))),
            "Linf": float(np.max(np.abs(d))),
        }
    return out


table = {profile: errors(sim) for profile, sim in runs.items()}
print(f"{'profile':<10} {'q':<4} {'L1':>12} {'L2':>12} {'Linf':>12}")
for profile, qs in table.items():
    for q, n in qs.items():
        print(f"{profile:<10} {q:<4} {n['L1']:12.4e} {n['L2']:12.4e} {n['Linf']:12.4e}")

# %% [markdown]
# ## Fig. 11: density, velocity, pressure and internal energy

# %%
x_exact = np.linspace(-WINDOW, WINDOW, 2001)
exact = sphm.port.shocktube_exact(x_exact, runs["sphm"].time)
fig, axes = plt.subplots(2, 2, figsize=(10, 7))
for ax, (q, q_exact, label) in zip(
    axes.ravel(),
    [("rho", "rho", "density"), ("v", "u", "velocity"), ("p", "p", "pressure"),
     ("e", "e", "internal energy")],
):
    ax.plot(x_exact, exact[q_exact], "k-", lw=1, label="exact")
    for profile, style in [("sphm", "o"), ("corrected", "x")]:
        s = runs[profile].state()
        ax.plot(s["x"], s[q], style, ms=3, mfc="none", label=profile)
    ax.set_xlim(-WINDOW, WINDOW)
    ax.set_xlabel("x")
    ax.set_title(label)
axes[0, 0].legend()
fig.suptitle(f"Shock tube at t = {runs['sphm'].time:.3f} (SPHM Fig. 11)")
fig.tight_layout()
fig.savefig("shock_tube_fig11.png", dpi=80)

# %% [markdown]
# The numbers the tests compare with `sphm validate shock-tube`:

# %%
with open("shock_tube.json", "w") as f:
    json.dump({"time": runs["sphm"].time, "errors": table}, f, indent=1)
