"""sphm.run, sphm.load and sphm.Simulation against the CLI's run files, bit for bit."""

import subprocess
import sys

import numpy as np
import pytest

import sphm
from conftest import assert_same_bits, read_step, read_times


def assert_run_equals_dir(run, out):
    steps, times = read_times(out)
    assert list(run.steps) == steps
    assert_same_bits(run.time, np.array(times), "time")
    for step in steps:
        want = read_step(out / f"step_{step:05d}.csv")
        got = run.state(step)
        assert list(got) == list(want), f"step {step}: columns"
        for name in want:
            assert_same_bits(got[name], want[name], f"step {step} {name}")


def test_shock_tube_sphm_40_steps_equals_the_cli(cli_run):
    out = cli_run("shock-tube", "--profile", "sphm", "--steps", "40")
    run = sphm.run("shock-tube", profile="sphm", steps=40)
    assert len(run) == 40
    assert_run_equals_dir(run, out)


def test_the_readme_line_prints_the_step_files_numbers(cli_run):
    out = cli_run("shock-tube", "--profile", "sphm", "--steps", "40")
    line = (
        "import sphm, numpy as np; r = sphm.run('shock-tube', profile='sphm', steps=40); "
        "print(repr(r.state(40)['rho'][:3].tolist()))"
    )
    printed = subprocess.run([sys.executable, "-c", line], capture_output=True, text=True)
    assert printed.returncode == 0, printed.stderr
    rho = read_step(out / "step_00040.csv")["rho"][:3]
    assert printed.stdout.strip() == repr(rho.tolist())


@pytest.mark.parametrize(
    "target, args",
    [
        ("shear-cavity", ("--profile", "corrected", "--steps", "30", "--save-every", "10")),
        ("shear-cavity", ("--profile", "sphm", "--steps", "5")),
        ("dam-collapse", ("--profile", "corrected", "--steps", "20", "--set", "sph.skf=2")),
        ("box-3d", ("--profile", "corrected", "--steps", "3")),
    ],
)
def test_other_examples_equal_the_cli(cli_run, target, args):
    out = cli_run(target, *args)
    opts = dict(zip(args[::2], args[1::2]))
    sets = [v for k, v in zip(args[::2], args[1::2]) if k == "--set"]
    run = sphm.run(
        target,
        profile=opts["--profile"],
        steps=int(opts["--steps"]),
        save_every=int(opts["--save-every"]) if "--save-every" in opts else None,
        set=sets,
    )
    assert_run_equals_dir(run, out)


def test_load_reads_the_cli_directory(cli_run):
    out = cli_run("shock-tube", "--profile", "sphm", "--steps", "40")
    loaded = sphm.load(out)
    assert_run_equals_dir(loaded, out)
    assert loaded.params() == sphm.run("shock-tube", profile="sphm", steps=40).params()


@pytest.mark.parametrize(
    "target, profile, steps",
    [("shock-tube", "sphm", 40), ("shock-tube", "corrected", 40), ("shear-cavity", "corrected", 25)],
)
def test_a_simulation_stepped_n_times_equals_run(target, profile, steps):
    run = sphm.run(target, profile=profile, steps=steps)
    sim = sphm.Simulation(target, profile=profile)
    one_by_one = {}
    for _ in range(steps):
        sim.step()
        one_by_one[sim.its] = sim.state()
    assert sim.its == steps
    assert sim.time == run.time[-1]
    for step in run.steps:
        want = run.state(step)
        for name in want:
            assert_same_bits(one_by_one[step][name], want[name], f"step {step} {name}")
    # n steps at once are the same steps.
    at_once = sphm.Simulation(target, profile=profile)
    assert at_once.step(steps) == steps
    for name, column in run.state(steps).items():
        assert_same_bits(at_once.state()[name], column, f"step({steps}) {name}")


def test_engines_and_settings_follow_the_cli(cli_run):
    out = cli_run(
        "shock-tube", "--profile", "corrected", "--engine", "literal", "--steps", "10",
        "--set", "sph.skf=3", "--set", "sph.sle=2",
    )
    run = sphm.run(
        "shock-tube", profile="corrected", engine="literal", steps=10,
        set={"sph.skf": 3, "sph.sle": 2},
    )
    assert_run_equals_dir(run, out)
    assert sphm.Simulation("shock-tube", profile="corrected", engine="literal").engine == "literal"
    assert sphm.Simulation("shock-tube", profile="corrected").engine == "fast"
