import copy
import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering

import gymnasium as gym
import numpy as np
import pytest

import fti
from fti_env.scenario_catalog import load_scenario

gym.register_envs(fti)


def scenario_dict(name: str = "paper/fig6", **changes) -> dict:
    """A preset as a dict with top-level keys replaced (nested dicts replaced whole)."""
    cfg = copy.deepcopy(load_scenario(name).to_config())
    cfg.update(changes)
    return cfg


def short_scenario(name: str, duration_s: float, **changes):
    """A preset cut to ``duration_s`` with a 5 cm motion inside it, top-level keys replaced: a short episode."""
    from fti_env.scenario import Scenario

    cfg = load_scenario(name).to_config()
    cfg.update({"name": f"{name}-short", "duration_s": duration_s,
                "motion": {"length_m": 0.05, "start_s": 0.05, "end_s": duration_s - 0.05, "z_start_m": 0.3}})
    cfg.update(changes)
    return Scenario.from_config(cfg)


@pytest.fixture
def fig6_dict():
    return scenario_dict("paper/fig6")
