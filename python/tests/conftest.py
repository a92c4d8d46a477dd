"""Shared helpers of the Python tests: the CLI binary and its runs.

The tests compare the Python module with the `sphm` binary of the same tree
(target/release/sphm, or $SPHM_BIN): build it first (`cargo build --release`). A missing
binary fails the tests that need it; it never skips them.
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def sphm_bin():
    path = Path(os.environ.get("SPHM_BIN", ROOT / "target" / "release" / "sphm"))
    assert path.is_file(), f"{path} is missing: build it with `cargo build --release`"
    return str(path)


def cli(*args, check=True):
    """Run `sphm ARGS...`; returns the completed process (text output)."""
    p = subprocess.run([sphm_bin(), *args], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, f"sphm {' '.join(args)} exited {p.returncode}: {p.stderr}"
    return p


def read_step(path):
    """The columns of a CLI step file as float arrays (the shortest round-trip text, so
    parsing gives back the run's bits)."""
    lines = Path(path).read_text().splitlines()
    names = lines[0].split(",")
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return {n: rows[:, k] for k, n in enumerate(names)}


def read_times(run_dir):
    lines = (Path(run_dir) / "time.csv").read_text().splitlines()[1:]
    steps = [int(line.split(",")[0]) for line in lines]
    times = [float(line.split(",")[1]) for line in lines]
    return steps, times


def assert_same_bits(a, b, what):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape, f"{what}: shapes {a.shape} and {b.shape}"
    same = (a.view(np.int64) == b.view(np.int64)) if a.dtype == np.float64 else (a == b)
    bad = np.flatnonzero(~same.ravel())
    assert bad.size == 0, (
        f"{what}: {bad.size} entries differ, first at {bad[0]}: "
        f"{a.ravel()[bad[0]]!r} against {b.ravel()[bad[0]]!r}"
    )


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory):
    """`sphm run TARGET ARGS... --out DIR`, once per argument list; returns DIR."""
    made = {}

    def run(*args):
        if args not in made:
            out = tmp_path_factory.mktemp("cli")
            cli("run", *args, "--quiet", "--out", str(out))
            made[args] = out
        return made[args]

    return run
