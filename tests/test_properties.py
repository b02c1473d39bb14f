"""Property-based tests (hypothesis): any scenario mapping gives a Scenario or a ConfigError, never
another exception; random actions on random valid scenarios keep observations and rewards finite;
to_config / from_config (and a YAML file between them) round-trip."""

import copy
import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from fti_env.config_files import dump_yaml, read_yaml
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError

# deterministic in CI (same examples every run), no per-example deadline (an env build takes ~50 ms)
FAST = settings(max_examples=150, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
ENV = settings(max_examples=12, deadline=None, derandomize=True,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def _u(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


_profiles = st.one_of(
    st.just({"kind": "flat"}),
    st.builds(lambda d, c, w: {"kind": "indent", "depth_m": d, "center_m": c, "half_width_m": w},
              _u(0.0, 0.01), _u(0.0, 0.4), _u(0.05, 0.2)),
    st.builds(lambda h, c, w: {"kind": "burr", "height_m": h, "center_m": c, "half_width_m": w},
              _u(0.0, 0.005), _u(0.0, 0.4), _u(0.05, 0.2)),
    st.builds(lambda s: {"kind": "tilt", "slope": s}, _u(-0.1, 0.1)),
    st.builds(lambda a, w, p: {"kind": "sinusoid", "amplitude_m": a, "wavelength_m": w, "phase_rad": p},
              _u(0.0, 0.003), _u(0.05, 0.3), _u(0.0, 6.3)),
    st.builds(lambda h, p, r: {"kind": "step", "height_m": h, "position_m": p, "ramp_slope": r},
              _u(0.0, 0.005), _u(0.0, 0.4), _u(0.01, 0.5)),
)


@st.composite
def valid_scenarios(draw) -> dict:
    """Scenario mappings inside every documented bound (a few still fail feasibility: filtered)."""
    control_hz = draw(st.sampled_from([250, 500, 1000]))
    physics_hz = control_hz * draw(st.integers(math.ceil(2000 / control_hz), 16000 // control_hz))
    n_steps = draw(st.integers(5, 60))
    duration = n_steps / control_hz
    k = draw(_u(math.log(1e3), math.log(1e6)).map(math.exp))
    if draw(st.booleans()):
        stiffness = {"kind": "constant", "k_e_n_per_m": k}
    else:
        stiffness = {"kind": "piecewise", "k_e_n_per_m": [k, k * draw(_u(0.5, 2.0))],
                     "switch_times_s": [draw(_u(0.01, 1.0)) * duration]}
    f = draw(_u(5.0, 100.0))
    force = draw(st.sampled_from(["constant", "step", "ramp", "sine"]))
    if force == "constant":
        force = {"kind": "constant", "f_d_n": f}
    elif force == "step":
        force = {"kind": "step", "f_d_n": [f, draw(_u(5.0, 100.0))], "switch_times_s": [draw(_u(0.0, duration))]}
    elif force == "ramp":
        t0 = draw(_u(0.0, 0.5 * duration))
        force = {"kind": "ramp", "from_n": f, "to_n": draw(_u(5.0, 100.0)), "start_s": t0,
                 "end_s": t0 + draw(_u(0.01, 0.5)) * duration}
    else:
        force = {"kind": "sine", "mean_n": f, "amplitude_n": draw(_u(0.0, 0.9)) * f,
                 "frequency_hz": draw(_u(0.1, control_hz / 10))}
    x_e = draw(_u(0.35, 0.45))
    start = draw(_u(0.0, 0.2))
    cfg = {
        "name": draw(st.text(st.characters(categories=("L", "N", "P", "S")), min_size=1, max_size=12)),  # printable
        "description": draw(st.text(max_size=20)),
        "wall": {"x_e_m": x_e, "profile": draw(_profiles), "stiffness": stiffness,
                 "contact": "spring"},
        "force": force,
        "x_d_m": min(0.6, x_e + draw(_u(0.0, 0.05))),
        "motion": {"length_m": draw(_u(0.0, 0.4)), "start_s": start, "end_s": start + draw(_u(0.5, 4.0)),
                   "z_start_m": draw(_u(0.25, 0.35))},
        "initial": draw(st.one_of(st.just({"kind": "just_contact"}),
                                  st.builds(lambda g: {"kind": "approach", "gap_m": g}, _u(1e-4, 0.05)))),
        "duration_s": duration,
        "control_hz": control_hz,
        "physics_hz": physics_hz,
        "sensor": draw(st.one_of(st.just("ideal"), st.fixed_dictionaries({
            "bias_n": _u(-5.0, 5.0), "noise_std_n": _u(0.0, 5.0),
            "lowpass_hz": st.one_of(st.none(), _u(1.0, 1e4)), "resolution_n": st.one_of(st.just(0.0), _u(1e-3, 1.0))}))),
        "safety_force_n": draw(_u(150.0, 1000.0)),
        "contact_loss_limit_s": draw(_u(0.01, 2.0)),
    }
    return cfg


def _load(cfg):
    try:
        return Scenario.from_config(cfg)
    except ConfigError:
        return None


_junk = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10**400, 10**400), st.floats(), st.text(max_size=6),
              st.complex_numbers(), st.binary(max_size=4)),
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)),
    max_leaves=8)


def _paths(node, prefix=()):
    """Every (path) to a value inside nested dicts/lists."""
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, prefix + (i,))
    return out


@st.composite
def mutated_scenarios(draw) -> dict:
    """A valid mapping with 1-3 values replaced by junk, keys deleted or unknown keys added."""
    cfg = copy.deepcopy(draw(valid_scenarios()))
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(cfg)
        path = draw(st.sampled_from(paths))
        parent = cfg
        for key in path[:-1]:
            parent = parent[key]
        op = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if op == "replace":
            parent[path[-1]] = draw(_junk)
        elif op == "delete" and isinstance(parent, dict):
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[draw(st.text(max_size=8))] = draw(_junk)
    return cfg


@FAST
@given(st.one_of(mutated_scenarios(), _junk))
def test_any_mapping_gives_a_scenario_or_a_config_error(cfg):
    try:
        sc = Scenario.from_config(cfg)
    except ConfigError:
        return
    assert isinstance(sc, Scenario)


@FAST
@given(valid_scenarios())
def test_valid_scenarios_round_trip(cfg):
    sc = _load(cfg)
    assume(sc is not None)
    back = Scenario.from_config(sc.to_config())
    assert back == sc
    assert back.to_config() == sc.to_config()


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])
@given(valid_scenarios())
def test_valid_scenarios_round_trip_through_a_yaml_file(tmp_path, cfg):
    sc = _load(cfg)
    assume(sc is not None)
    path = tmp_path / "sc.yaml"
    path.write_text(dump_yaml(sc.to_config(), allow_unicode=True), encoding="utf-8")
    assert Scenario.from_config(read_yaml(path)) == sc


@ENV
@given(valid_scenarios(), st.lists(st.floats(-3.0, 3.0, allow_nan=False), min_size=1, max_size=60),
       st.integers(0, 2**32 - 1))
def test_random_actions_keep_observations_and_rewards_finite(cfg, actions, seed):
    sc = _load(cfg)
    assume(sc is not None)
    env = gym.make("FTI/ForceTracking-v0", scenario=sc)
    obs, _ = env.reset(seed=seed)
    assert np.all(np.isfinite(obs))
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(np.array([a], dtype=np.float32))
        assert np.all(np.isfinite(obs)), (obs, info)
        assert math.isfinite(reward), info
        if terminated or truncated:
            break
    env.close()


@pytest.mark.parametrize("family", ["random/train", "random/test"])
def test_family_draws_always_load(family):
    """A family draw is a feasible scenario, never a ConfigError raised inside env.reset: 2000 draws."""
    from fti_env.scenario_catalog import load_scenario

    fam = load_scenario(family)
    rng = np.random.default_rng(1)
    failures = []
    for i in range(2000):
        try:
            fam.sample(rng)
        except ConfigError as exc:
            failures.append((i, str(exc)))
    assert not failures, failures[:3]
