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


@pytest.fixture
def fig6_dict():
    return scenario_dict("paper/fig6")
