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
# # The four smoothing kernels (the paper's Sec. 2.2, SPHM's `kernel.m`)
#
# `sph.skf` picks the kernel: 1 the cubic spline (support 2h), 2 the Gaussian (3h),
# 3 the quintic spline (3h), 4 the quartic (2h, the shock tube's). `sphm.kernel`
# evaluates the port's `kernel` (src/kernel.rs), W and dW/dr, at distances r for a
# smoothing length h in 1, 2 or 3 dimensions. Each kernel integrates to 1 over its
# support: the check below integrates W numerically in 1D (dx), 2D (2 pi r dr) and 3D
# (4 pi r^2 dr). SPHM's 3D quintic, `quirks.quintic_3d_norm = "sphm"` (the book's
# 3/(359 pi h^3)), integrates to 360/359; Liu & Liu's `kernel.f` has 1/(120 pi h^3).

# %%
import json
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt
import numpy as np

import sphm

NAMES = {1: "cubic spline", 2: "Gauss", 3: "quintic", 4: "quartic"}
SUPPORT = {1: 2.0, 2: 3.0, 3: 3.0, 4: 2.0}  # scale_k: the support in units of h
h = 1.0

# %% [markdown]
# ## W and dW/dr in 1D

# %%
r = np.linspace(0.0, 3.2, 801)
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for skf, name in NAMES.items():
    w, dw = sphm.kernel(skf, r, h, 1)
    a.plot(r, w, label=name)
    b.plot(r, dw, label=name)
a.set_title("W(r, h = 1), 1D")
b.set_title("dW/dr, 1D")
for ax in (a, b):
    ax.set_xlabel("r / h")
    ax.axhline(0.0, color="k", lw=0.5)
a.legend()
fig.tight_layout()
fig.savefig("kernels.png", dpi=80)

# %% [markdown]
# ## Each kernel integrates to 1
# A composite Simpson rule on 20001 points of [0, support]: the kernels are piecewise
# polynomials (or the Gaussian, cut at 3h, where it has fallen to e^-9 = 1.2e-4 of its
# peak: its integral over the support is erf(3) in 1D, 1 - e^-9 in 2D and
# erf(3) - 6 e^-9 / sqrt(pi) in 3D, not 1).

# %%
def simpson(f, x):
    dx = x[1] - x[0]
    return dx / 3.0 * (f[0] + f[-1] + 4.0 * f[1:-1:2].sum() + 2.0 * f[2:-1:2].sum())


integrals = {}
for skf, name in NAMES.items():
    rr = np.linspace(0.0, SUPPORT[skf] * h, 20001)
    for dim, measure in [(1, 2.0 * np.ones_like(rr)), (2, 2.0 * np.pi * rr), (3, 4.0 * np.pi * rr**2)]:
        norms = ["liu", "sphm"] if (skf == 3 and dim == 3) else ["liu"]
        for norm in norms:
            w, _ = sphm.kernel(skf, rr, h, dim, quintic_3d_norm=norm)
            key = f"{name} {dim}D" + (f" ({norm})" if len(norms) > 1 else "")
            integrals[key] = float(simpson(w * measure, rr))
for key, value in integrals.items():
    print(f"{key:<24} integral of W = {value:.10f}")

# %% [markdown]
# ## dW/dr is the derivative of W
# The port's gradient against a central difference of its W, the largest difference
# over 0.01 h <= r <= support (SPHM's quintic gradient, `quirks.quintic_gradient_bug`,
# is not the derivative; the corrected form is):

# %%
gradient_error = {}
for skf, name in NAMES.items():
    rr = np.linspace(0.01, SUPPORT[skf] - 0.01, 3000)
    eps = 1e-6
    wp, _ = sphm.kernel(skf, rr + eps, h, 2)
    wm, _ = sphm.kernel(skf, rr - eps, h, 2)
    _, dw = sphm.kernel(skf, rr, h, 2)
    gradient_error[name] = float(np.max(np.abs((wp - wm) / (2 * eps) - dw)) / np.max(np.abs(dw)))
    print(f"{name:<14} max |dW/dr - central difference| / max |dW/dr| = {gradient_error[name]:.2e}")
_, buggy = sphm.kernel(3, np.array([0.5]), h, 2, quintic_gradient_bug=True)
_, right = sphm.kernel(3, np.array([0.5]), h, 2)
print(f"quintic dW/dr at r = h/2: corrected {right[0]:.6f}, SPHM's {buggy[0]:.6f}")

# %%
with open("kernels.json", "w") as f:
    json.dump({"integrals": integrals, "gradient_error": gradient_error}, f, indent=1)
