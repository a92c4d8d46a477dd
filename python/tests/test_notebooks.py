"""The notebooks of docs/notebooks/ execute, and their numbers are the CLI's.

Each notebook is a jupytext percent-format script: run here with `python` (the cells in
order, as a kernel runs them), in a scratch directory where it leaves its figures and a
JSON file of its numbers, which the tests compare with what the `sphm` binary prints or
writes for the same runs.
"""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, cli, read_step, read_times

NOTEBOOKS = ROOT / "docs" / "notebooks"
# numpy's sums run in another order than the library's loops: the error norms agree to
# a few ulps, not bit for bit.
SUM_ORDER_RTOL = 1e-12


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Run each notebook once; returns name -> its JSON numbers."""
    done = {}

    def run(name):
        if name not in done:
            cwd = tmp_path_factory.mktemp(name)
            env = dict(os.environ, MPLBACKEND="Agg")
            p = subprocess.run([sys.executable, str(NOTEBOOKS / f"{name}.py")], cwd=cwd,
                               env=env, capture_output=True, text=True)
            assert p.returncode == 0, f"{name}.py failed:\n{p.stdout}\n{p.stderr}"
            pngs = list(cwd.glob("*.png"))
            assert pngs, f"{name}.py drew no figure"
            done[name] = json.loads((cwd / f"{name}.json").read_text())
        return done[name]

    return run


def test_every_notebook_is_tested():
    tested = {"shock_tube", "single_step", "kernels", "shear_cavity", "run_time_error"}
    assert {p.stem for p in NOTEBOOKS.glob("*.py")} == tested


def test_shock_tube_errors_are_validate_shock_tubes(executed, tmp_path):
    got = executed("shock_tube")
    cli("validate", "shock-tube", "--profile", "sphm", "--profile", "corrected", "--out", str(tmp_path))
    lines = (tmp_path / "shock_tube_errors.csv").read_text().splitlines()
    assert lines[0] == "profile,quantity,L1,L2,Linf,t,n_window"
    assert len(lines) == 1 + 2 * 4
    for line in lines[1:]:
        profile, q, l1, l2, linf, t, _ = line.split(",")
        assert float(t) == got["time"]
        mine = got["errors"][profile][q]
        for name, want in [("L1", l1), ("L2", l2), ("Linf", linf)]:
            assert mine[name] == pytest.approx(float(want), rel=SUM_ORDER_RTOL), (profile, q, name)


def test_single_step_recomputes_every_term_bit_for_bit(executed):
    checks = executed("single_step")
    assert len(checks) >= 18
    assert all(checks.values()), [k for k, ok in checks.items() if not ok]


def test_kernels_integrate_to_their_norms(executed):
    got = executed("kernels")
    integrals = got["integrals"]
    e9 = math.exp(-9.0)
    gauss = {1: math.erf(3.0), 2: 1.0 - e9, 3: math.erf(3.0) - 6.0 * e9 / math.sqrt(math.pi)}
    assert len(integrals) == 13
    for key, value in integrals.items():
        dim = int(key.split()[-2][0] if key.endswith(")") else key.split()[-1][0])
        if key.startswith("Gauss"):
            want = gauss[dim]
        elif key.endswith("(sphm)"):
            want = 360.0 / 359.0
        else:
            want = 1.0
        # Simpson's rule on 20001 points of a piecewise polynomial (or the Gaussian).
        assert value == pytest.approx(want, abs=1e-9), key
    for name, err in got["gradient_error"].items():
        assert err < 1e-6, name


def test_cavity_steady_state_is_the_clis(executed, tmp_path):
    got = executed("shear_cavity")
    cli("run", "shear-cavity", "--profile", "corrected", "--steps", "10000",
        "--save-every", "10000", "--quiet", "--out", str(tmp_path))
    steps, times = read_times(tmp_path)
    assert steps[-1] == got["its"] == 10000
    assert times[-1] == got["time"]
    s = read_step(tmp_path / "step_10000.csv")
    assert float(np.hypot(s["vx"], s["vy"]).max()) == got["max_speed"]
    # The recirculation: the return flow below the lid, the lid's drag above it.
    u = np.array(got["centre_u"])
    assert u.min() < 0.0 < u.max()


def test_run_time_against_error_is_benchs(executed, tmp_path):
    rows = executed("run_time_error")
    cli("bench", "--profiles", "sphm,liu,corrected", "--max-n", "1600", "--cavity-steps", "0",
        "--out", str(tmp_path))
    lines = (tmp_path / "shock_tube.csv").read_text().splitlines()
    head = lines[0].split(",")
    bench = {}
    for line in lines[1:]:
        r = dict(zip(head, line.split(",")))
        bench[(r["profile"], r["engine"], int(r["particles"]))] = r
    assert len(rows) == 9
    for r in rows:
        b = bench[(r["profile"], r["engine"], r["particles"])]
        assert int(b["steps"]) == r["steps"]
        # bench prints the error to 6 decimals.
        assert b["l1_density_error"] == f"{r['l1_density_error']:.6f}", (r, b)
