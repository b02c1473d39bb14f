"""Bad input is rejected at the boundary with an error naming the field and the allowed values."""

import json
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from conftest import scenario_dict
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError


def _wall(**changes):
    wall = {"x_e_m": 0.4, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}}
    wall.update(changes)
    return wall


@pytest.mark.parametrize("cfg, match", [
    (scenario_dict(wall=_wall(stiffness={"kind": "constant", "k_e_n_per_m": 0.0})),
     r"wall\.stiffness\.k_e_n_per_m: must be > 0"),
    (scenario_dict(wall=_wall(stiffness={"kind": "constant", "k_e_n_per_m": -5.0})), r"k_e_n_per_m: must be > 0"),
    (scenario_dict(wall=_wall(stiffness={"kind": "piecewise", "k_e_n_per_m": [1e4], "switch_times_s": [5.0]})),
     r"one more k_e_n_per_m value"),
    (scenario_dict(wall=_wall(stiffness={"kind": "spline"})), r"wall\.stiffness\.kind: 'spline' is not one of"),
    (scenario_dict(force={"kind": "constant", "f_d_n": 0.0}), r"force\.f_d_n: must be > 0"),
    (scenario_dict(force={"kind": "constant", "f_d_n": -10.0}), r"force\.f_d_n: must be > 0"),
    (scenario_dict(force={"kind": "sine", "mean_n": 10, "amplitude_n": 20, "frequency_hz": 1}), r"amplitude_n"),
    (scenario_dict(wall=_wall(profile={"kind": "zigzag"})),
     r"wall\.profile\.kind: 'zigzag' is not one of \['flat', 'indent', 'burr', 'tilt', 'sinusoid', 'step'\]"),
    (scenario_dict(wall=_wall(profile={"kind": "indent", "depth": 0.01})), r"unknown key\(s\) \['depth'\]"),
    (scenario_dict(control_hz=600), r"physics_hz: must be a multiple of control_hz \(600\), got 2000"),
    (scenario_dict(physics_hz=1000, control_hz=500), r"physics_hz: must be >= 2000"),
    (scenario_dict(duration_s=1.0001), r"duration_s: must be a whole number of control periods"),
    (scenario_dict(x_d_m=float("nan")), r"x_d_m: must be finite"),
    (scenario_dict(sensor={"noise_std_n": -1.0}), r"sensor\.noise_std_n: must be >= 0"),
    (scenario_dict(wall=_wall(contact="rigid")), r"wall\.contact: 'rigid' is not one of \['spring', 'mujoco'\]"),
    (scenario_dict(wall=_wall(contact="mujoco", profile={"kind": "burr"})), r"'mujoco' contact model supports only"),
    ({**scenario_dict(), "colour": "red"}, r"unknown key\(s\) \['colour'\]"),
])
def test_invalid_scenario_values(cfg, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(cfg)
    with pytest.raises(ValueError, match=match):  # ConfigError is a ValueError, also through gym.make
        gym.make("FTI/ForceTracking-v0", scenario=cfg)


def test_unknown_scenario_name_lists_available():
    with pytest.raises(ConfigError, match=r"unknown scenario 'paper/fig99'; available: \[.*'paper/fig6'.*\]"):
        gym.make("FTI/ForceTracking-v0", scenario="paper/fig99")


def test_missing_scenario_file():
    with pytest.raises(ConfigError, match=r"does not exist"):
        load_scenario("/nonexistent/wall.yaml")


def test_malformed_yaml_names_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("wall: {x_e_m: 0.4\nforce: [\n")
    with pytest.raises(ConfigError, match=rf"{path}: malformed YAML"):
        load_scenario(str(path))


def test_scenario_file_error_names_file_and_field(tmp_path):
    path = tmp_path / "soft.yaml"
    path.write_text("wall: {x_e_m: 0.4, stiffness: {kind: constant, k_e_n_per_m: -1}}\n"
                    "force: {kind: constant, f_d_n: 50}\nx_d_m: 0.42\n")
    with pytest.raises(ConfigError, match=rf"{path}: wall\.stiffness\.k_e_n_per_m: must be > 0"):
        load_scenario(str(path))


def test_yaml_file_roundtrip(tmp_path):
    import yaml

    sc = load_scenario("paper/fig11")
    path = tmp_path / "fig11.yaml"
    path.write_text(yaml.safe_dump(sc.to_config()))
    assert load_scenario(str(path)) == sc


@pytest.mark.parametrize("action, match", [
    (np.array([np.nan], np.float32), "action: must be finite"),
    (np.array([np.inf], np.float32), "action: must be finite"),
    (np.array([0.1, 0.2], np.float32), r"action: expected shape \(1,\)"),
])
def test_bad_actions(action, match):
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)


@pytest.mark.parametrize("kwargs, match", [
    ({"x_dc_scale_m": 0.0}, r"x_dc_scale_m: must be > 0"),
    ({"de_f_cutoff_hz": -1.0}, r"de_f_cutoff_hz: must be > 0"),
    ({"render_mode": "rgbd_tuple"}, r"render_mode: 'rgbd_tuple' is not one of"),
    ({"width": 0}, r"width: must be >= 16"),
    ({"height": "tall"}, r"height: expected an integer"),
])
def test_bad_env_kwargs(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make("FTI/ForceTracking-v0", scenario="paper/fig6", **kwargs)


def test_typo_kwarg_is_not_swallowed():
    with pytest.raises(TypeError, match="scenaro"):
        gym.make("FTI/ForceTracking-v0", scenaro="paper/fig6")


def test_bad_reset_options():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    with pytest.raises(ConfigError, match=r"options: allowed keys are \['scenario'\]"):
        env.reset(options={"scenery": "paper/fig7"})
    obs, info = env.reset(options={"scenario": "paper/fig7"})
    assert obs[8] == pytest.approx(0.401)  # x_d of fig7


def test_bad_family_file(tmp_path):
    path = tmp_path / "fam.yaml"
    path.write_text("family: {k_e_n_per_m: [1e5, 1e3]}\n")
    with pytest.raises(ConfigError, match=r"fam\.yaml: family: missing required key"):
        load_scenario(str(path))


# ---- the harness's CLI and results files (fti eval / leaderboard / compare)

def _results_file(tmp_path, source, name, edit=None):
    """A copy of the real results file ``source`` (a session fixture of conftest.py) as ``name``.json, edited
    in place by ``edit(data)`` to hold the one defect under test."""
    data = json.loads(Path(source).read_text())
    if edit is not None:
        edit(data)
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(data))
    return str(path)


@pytest.mark.parametrize("argv, match", [
    (["eval", "lee_buss:tuned", "--policy", "ppo"], "either a controller or --policy"),
    (["eval", "lee_buss:tuned", "--method", "m"], "--method: labels a method of several training runs"),
    (["eval", "--policy", "a.zip", "b.zip"], "--method: several policies"),
    (["eval"], "give a controller"),
    (["eval", "lee_buss:tuned", "--no-normalize"], "--no-normalize: applies to learned policies"),
    (["eval", "pure_impedance:paper", "--scenario", "random/train"], "are scenario families"),
])
def test_bad_eval_arguments_exit_2_with_one_line(argv, match, capsys):
    from fti.cli import main

    assert main([*argv, "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.search(match, err)


def test_leaderboard_and_compare_refuse_bad_results(custom_file, tmp_path, capsys):
    from fti.cli import main

    def old_format(d):  # a results file of score v1, as fti wrote it before the suite hash
        d.update(format=1, score_version="1")
        del d["suite_hash"]

    def nan_literal(d):
        d["aggregate"]["score"]["mean"] = "NAN"

    hash_a = json.loads(custom_file.read_text())["suite_hash"]
    hash_b = "b" * 16 if hash_a != "b" * 16 else "c" * 16  # the same suite name, other content
    old = _results_file(tmp_path, custom_file, "old", old_format)
    hole = _results_file(tmp_path, custom_file, "hole", lambda d: d["aggregate"]["metrics"].pop("force_rmse"))
    nan = Path(_results_file(tmp_path, custom_file, "nan", nan_literal))
    nan.write_text(nan.read_text().replace('"NAN"', "NaN"))
    a = _results_file(tmp_path, custom_file, "a")
    b = _results_file(tmp_path, custom_file, "b", lambda d: d.update(suite_hash=hash_b))
    for alone in (a, b):  # each file of the pair is valid on its own: only putting them together is refused
        assert main(["leaderboard", alone]) == 0
    pair = rf"refusing to put together results of different suite content: {re.escape(a)} has suite .* hash " \
           rf"{hash_a} .* but {re.escape(b)} has suite .* hash {hash_b} "
    for argv, match in ((["leaderboard", old], rf"{re.escape(old)}: results of score v1 \(format 1, no suite hash\)"),
                        (["leaderboard", hole],
                         rf"{re.escape(hole)}: aggregate\.metrics: 'force_rmse' is a required property"),
                        (["leaderboard", str(nan)],
                         rf"{re.escape(str(nan))}: not a results JSON \(non-standard JSON constant NaN\)"),
                        (["leaderboard", str(tmp_path / "none.json")],
                         rf"{re.escape(str(tmp_path / 'none.json'))}: no such results file"),
                        (["compare", a, b], pair),
                        (["leaderboard", a, b], pair)):
        capsys.readouterr()
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip()
        assert "\n" not in err and re.search(match, err), (argv, err)


@pytest.mark.parametrize("argv, match", [
    (["eval", "--policy", "ppo", "ppo", "--method", "m", "--suite", "paper"], "name the same model"),
    (["eval", "--policy", "ppo", "agents/pretrained/ppo", "--method", "m", "--suite", "paper"],
     "name the same model"),
    (["tune", "lee_buss", "--seed", "-1"], "--seed: must be an integer >= 0"),
    (["tune", "lee_buss", "--n-scenarios", "0"], "--n-scenarios: must be an integer >= 1"),
    (["tune", "lee_buss", "--refine-rounds", "-1"], "--refine-rounds: must be an integer >= 0"),
    (["train", "--algo", "ppo", "--seed", "-1"], "--seed: must be an integer >= 0"),
    (["run", "paper/fig6", "--controller", "lee_buss:tuned", "lee_buss:tuned"], "each controller once"),
])
def test_other_commands_check_their_numbers_first(argv, match, capsys, tmp_path, monkeypatch):
    from fti.cli import main

    monkeypatch.chdir(Path(__file__).resolve().parents[1])  # agents/pretrained/ppo is a checkout path
    if argv[0] in ("run", "train"):
        argv = [*argv, "--out" if argv[0] == "run" else "--run-dir", str(tmp_path / "out")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.search(match, err), (argv, err)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


def test_merge_refuses_a_line_that_is_not_a_shard_entry(shard_file, tmp_path, capsys):
    from fti.cli import main

    lines = shard_file.read_text().splitlines()
    entry = json.loads(lines[1])  # the first episode line after the plan header
    del entry["job"]  # without its job index it is not a shard entry
    lines[1] = json.dumps(entry)
    bad = tmp_path / "b.jsonl"
    bad.write_text("".join(f"{line}\n" for line in lines))
    capsys.readouterr()
    assert main(["merge", str(bad), "--out", str(tmp_path / "m.json"), "--no-traces"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.search(
        rf"{re.escape(str(bad))}: line 2: \(the top level\): 'job' is a required property", err), err
    assert not (tmp_path / "m.json").exists()
