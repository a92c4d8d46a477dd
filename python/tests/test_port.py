"""sphm.port: the literal routines one by one give back the terms of the step's sums."""

import numpy as np
import pytest

import sphm
from conftest import assert_same_bits


def first_step(example, profile):
    sim = sphm.Simulation(example, profile=profile, engine="literal")
    start = sim.state(virtual=True)
    sim.step()
    return sim, start


@pytest.mark.parametrize("profile", ["sphm", "liu"])
def test_the_cavitys_first_step_term_by_term(profile):
    sim, start = first_step("shear-cavity", profile)
    prm = sim.params()
    pairs = sim.pairs()
    assert start["nrp"] == 1600 and len(start["rho"]) > 1600  # with its virtual particles
    again = sphm.port.direct_find(start, sim)
    for key in ["i", "j", "w", "dwdx"]:
        assert_same_bits(again[key], pairs[key], f"pairs {key}")
    state = dict(start)
    rates = sim.rates()
    nrp = start["nrp"]
    if prm["sph"]["sum_density"]:
        state["rho"] = sphm.port.summation_density(start, pairs, sim)
        assert_same_bits(state["rho"][:nrp], sim.state()["rho"], "rho")
    else:
        drhodt = sphm.port.continuity_density(start, pairs, sim)
        assert_same_bits(drhodt, rates["drhodt"], "drho/dt")
    eta = sphm.port.viscosity(state)
    assert np.all(eta[start["type"] == 2] == 1e-3)
    internal = sphm.port.internal_force(state, pairs, sim, eta=eta)
    state = dict(state, p=internal["p"], c=internal["c"])
    zero = np.zeros_like(internal["dvdt"])
    ext = sphm.port.external_force(state, pairs, sim)["dvdt"] if prm["sph"]["ext_force"] else zero
    art = sphm.port.art_visc(state, pairs, sim)["dvdt"] if prm["sph"]["visc_artificial"] else zero
    assert_same_bits((internal["dvdt"] + ext + art)[:nrp], rates["dvdt"], "dv/dt")


def test_routines_refuse_what_does_not_fit():
    sim, start = first_step("shock-tube", "sphm")
    pairs = sim.pairs()
    bad = dict(pairs, i=pairs["i"] + 10**6)
    with pytest.raises(sphm.ConfigError, match="particle index"):
        sphm.port.summation_density(start, bad, sim)
    short = dict(start, hsml=start["hsml"][:-1])
    with pytest.raises(sphm.ConfigError, match="hsml"):
        sphm.port.summation_density(short, pairs, sim)
    with pytest.raises(sphm.ConfigError):
        sphm.port.summation_density(start, pairs, {"sph": {"skf": 4}})


def test_params_as_a_dict_are_the_simulations():
    sim, start = first_step("shock-tube", "sphm")
    pairs = sim.pairs()
    by_sim = sphm.port.summation_density(start, pairs, sim)
    by_dict = sphm.port.summation_density(start, pairs, sim.params())
    assert_same_bits(by_dict, by_sim, "rho")


def test_params_are_the_clis(tmp_path):
    import tomllib

    from conftest import cli

    text = cli("params", "shear-cavity", "--profile", "liu", "--set", "sph.skf=3").stdout
    sim = sphm.Simulation("shear-cavity", profile="liu", set={"sph.skf": 3})
    assert sim.params() == tomllib.loads(text)
    assert sim.toml() == text


def test_the_kernels_at_the_origin():
    # W(0, h) of the cubic spline: 2/3 of its factor 1/h (1D), 15/(7 pi h^2) (2D).
    w, dw = sphm.kernel(1, 0.0, 0.5, 1)
    assert w[0] == pytest.approx(2.0 / 3.0 / 0.5, rel=1e-15) and dw[0] == 0.0
    w, _ = sphm.kernel(1, [0.0], 0.5, 2)
    assert w[0] == pytest.approx(2.0 / 3.0 * 15.0 / (7.0 * np.pi * 0.25), rel=1e-15)
    with pytest.raises(sphm.ConfigError, match="sph.skf = 9 is not allowed"):
        sphm.kernel(9, [0.0], 1.0, 1)
