"""Errors reach Python as exceptions carrying the CLI's message; Ctrl-C interrupts."""

import os
import signal
import subprocess
import sys
import time

import pytest

import sphm
from conftest import cli


def cli_message(*args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("error: ")
    return last[len("error: "):]


@pytest.mark.parametrize(
    "target, sets",
    [
        ("shock-tube", {"sph.skf": 7}),
        ("shock-tube", {"tip.dt": -1.0}),
        ("shear-cavity", {"sph.no_such_key": 1}),
        ("no-such-example", {}),
    ],
)
def test_bad_input_is_a_config_error_with_the_cli_message(target, sets):
    args = ["run", target, "--steps", "1", "--out", os.devnull + "-unused"]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    message = cli_message(*args)
    with pytest.raises(sphm.ConfigError) as e:
        sphm.run(target, steps=1, set=sets)
    assert str(e.value) == message
    assert isinstance(e.value, ValueError) and isinstance(e.value, sphm.Error)
    with pytest.raises(sphm.ConfigError) as e:
        sphm.Simulation(target, set=sets)
    assert str(e.value) == message


def test_a_bad_python_value_names_its_key():
    with pytest.raises(sphm.ConfigError, match=r"sph\.skf = .* is not allowed"):
        sphm.run("shock-tube", set={"sph.skf": object()})


def test_an_unstable_run_is_run_failed_naming_the_step(tmp_path):
    sets = {"tip.dt": 1.0}
    p = cli("run", "shock-tube", "--set", "tip.dt=1.0", "--steps", "5", "--out", str(tmp_path), check=False)
    assert p.returncode == 1, p.stderr
    with pytest.raises(sphm.RunFailed) as e:
        sphm.run("shock-tube", set=sets, steps=5)
    assert isinstance(e.value, RuntimeError)
    # The cause the CLI names after the words on its run directory, which a run in
    # memory has not.
    cause = str(e.value).split("the run stopped: ", 1)[1]
    assert p.stderr.strip().splitlines()[-1].endswith(": " + cause), (p.stderr, str(e.value))
    assert "at step" in str(e.value)


def test_a_step_not_saved_is_refused():
    r = sphm.run("shock-tube", profile="sphm", steps=4, save_every=2)
    assert list(r.steps) == [2, 4]
    with pytest.raises(sphm.ConfigError, match="step 3 is not saved"):
        r.state(3)


def test_ctrl_c_interrupts_a_long_run():
    code = (
        "import sphm, time, sys\n"
        "print('started', flush=True)\n"
        "sphm.run('shear-cavity', profile='sphm', steps=10**9)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(2.0)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        _, err = p.communicate(timeout=20)
    finally:
        p.kill()
    assert "KeyboardInterrupt" in err, err
    assert time.monotonic() - sent < 20
