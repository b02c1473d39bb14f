import contextlib
import copy
import os
import re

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


def out_of_date(env_id: str) -> bool:
    """Whether a newer version of ``env_id`` is registered: Gymnasium warns "out of date" when it is made."""
    from gymnasium.envs.registration import find_highest_version, parse_env_id

    ns, name, version = parse_env_id(env_id)
    return version is not None and version < find_highest_version(ns, name)


@contextlib.contextmanager
def making(env_id: str):
    """Around code that makes ``env_id`` (``gym.make``, ``gym.make_vec``, a training run): where the id is an
    old, frozen version (the tests of the frozen envs the shipped policies run on make them on purpose),
    Gymnasium's "out of date" warning is expected, so the test run shows none; else nothing is expected."""
    if out_of_date(env_id):
        with pytest.warns(DeprecationWarning, match=f"{re.escape(env_id)} is out of date"):
            yield
    else:
        yield


@pytest.fixture
def fig6_dict():
    return scenario_dict("paper/fig6")


# ---- real results files, made once per session and shared (tests/test_results_check.py, test_bad_input.py,
# test_cli_errors.py): a test of a bad file starts from one of these, edited to hold the one defect it tests


def shard_suite():
    """A suite of two short scenarios (fig6 noisy: seeds 0, 1; fig9 deterministic: seed 0 alone)."""
    from fti.suites import Suite

    scs = [short_scenario("paper/fig6", 0.3, sensor={"noise_std_n": 0.3, "lowpass_hz": 200.0}),
           short_scenario("paper/fig9", 0.4)]
    return Suite(name="shard-test", version=1, scenarios=tuple(scs), seeds=(0, 1))


@pytest.fixture(scope="session")
def custom_file(tmp_path_factory):
    """``fti eval --scenario A B --seeds 0 1``: a suite that is not shipped (its scenarios are not known)."""
    import yaml

    from fti.cli import main

    folder = tmp_path_factory.mktemp("custom")
    files = []
    for name, sc in (("a", short_scenario("paper/fig9", 0.4)),
                     ("b", short_scenario("paper/fig6", 0.3, sensor={"noise_std_n": 0.5, "lowpass_hz": 200.0}))):
        files.append(folder / f"{name}.yaml")
        files[-1].write_text(yaml.safe_dump(sc.to_config()))
    path = folder / "custom.json"
    assert main(["eval", "lee_buss:tuned", "--scenario", *map(str, files), "--seeds", "0", "1", "--quiet",
                 "--no-traces", "--out", str(path)]) == 0
    return path


@pytest.fixture(scope="session")
def shard_file(tmp_path_factory):
    """One shard (0/1) of a short plan: 3 episodes (fig9 is deterministic), without traces."""
    from fti.sweep import Plan, run_shard

    path = tmp_path_factory.mktemp("shard") / "s.jsonl"
    suite = shard_suite()
    run_shard(Plan(runs=("lee_buss:tuned",), label=None, suite=suite, seeds=suite.seeds), path, "0/1",
              traces=False)
    return path


def fails_one_line(argv, match, capsys):
    """``fti`` with ``argv`` exits 2 with one line on stderr that matches ``match``; returns the line."""
    from fti.cli import main

    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.search(match, err), err
    return err


def no_work(monkeypatch, target: str) -> None:
    """Make the command's work function ``target`` fail the test if it is ever called."""
    def work(*args, **kwargs):
        raise AssertionError(f"{target} ran before the bad input was refused")

    monkeypatch.setattr(target, work)
