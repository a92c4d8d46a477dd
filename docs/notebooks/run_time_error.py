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
# # Run time against error: the profiles on the refined shock tube
#
# `sphm bench` refines the shock tube (N = 400, 800, 1600 particles, the same 4:1
# spacing, dt scaled with the spacing, to t = 0.2) under each profile and measures the
# wall time of the steps and the L1 density error against the exact solution (the
# volume-weighted mean |rho - rho_exact| over |x| <= 0.4). The same runs here, from
# Python: each is one `sphm.run` with the keys `bench` sets. The errors are the
# `bench` table's (the tests check it); the times are this machine's at this moment,
# one run each.

# %%
import json
import os
import time

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import sphm

N0, STEPS0, DT0 = 400, 40, 5e-3  # the paper's tube: 400 particles, 40 steps of 5e-3 s
SIZES = [400, 800, 1600]
PROFILES = ["sphm", "liu", "corrected"]


def refined(profile, n):
    """The keys of the shock tube of `profile` refined to n particles (bench's)."""
    base = sphm.Simulation("shock-tube", profile=profile).params()
    k = n // N0
    return {
        "geom.nrp": n,
        "geom.max_nrp": max(base["geom"]["max_nrp"], n),
        "sph.max_nia": max(base["sph"]["max_nia"], 100 * n),
        "tip.dt": DT0 / k,
        "tip.max_nts": STEPS0 * k,
    }


def l1_density(sim):
    s = sim.state()
    x = s["x"]
    inside = np.abs(x) <= 0.4
    w = (s["mass"] / s["rho"])[inside]
    exact = sphm.port.shocktube_exact(x[inside], sim.time)["rho"]
    return float(np.sum(w * np.abs(s["rho"][inside] - exact)) / np.sum(w))


# %% [markdown]
# ## The runs
# A `Simulation` is stepped so that its masses are at hand for the error weights; it
# steps what `sphm.run` and the CLI step.

# %%
rows = []
for profile in PROFILES:
    for n in SIZES:
        sim = sphm.Simulation("shock-tube", profile=profile, set=refined(profile, n))
        steps = sim.params()["tip"]["max_nts"]
        t0 = time.perf_counter()
        sim.step(steps)
        wall = time.perf_counter() - t0
        rows.append({"profile": profile, "engine": sim.engine, "particles": n, "steps": steps,
                     "wall_s": wall, "l1_density_error": l1_density(sim)})
        print(f"{profile:<10} {sim.engine:<8} N = {n:<5} {steps:>4} steps  {wall:8.3f} s  "
              f"L1(rho) = {rows[-1]['l1_density_error']:.6f}")

# %% [markdown]
# ## The plot: each profile's runs from N = 400 (left) to 1600

# %%
fig, ax = plt.subplots(figsize=(6, 4.5))
for profile in PROFILES:
    mine = [r for r in rows if r["profile"] == profile]
    ax.loglog([r["wall_s"] for r in mine], [r["l1_density_error"] for r in mine], "o-",
              label=f"{profile} ({mine[0]['engine']})")
    for r in mine:
        ax.annotate(str(r["particles"]), (r["wall_s"], r["l1_density_error"]), fontsize=7)
ax.set_xlabel("wall time of the steps (s)")
ax.set_ylabel("L1 density error at t = 0.2")
ax.set_title("Shock tube: run time against error")
ax.legend()
fig.tight_layout()
fig.savefig("run_time_error.png", dpi=80)

# %%
with open("run_time_error.json", "w") as f:
    json.dump(rows, f, indent=1)
