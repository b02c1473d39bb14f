"""Suites, evaluation, results files, the leaderboard and its refusals, the CLI's errors."""

import json
import math

import numpy as np
import pytest

from fti.cli import main
from fti.evaluation import evaluate, load_traces, write_results
from fti.leaderboard import group_by_suite, read_results, render
from fti_env.scenario_catalog import load_scenario
from fti.suites import Suite, load_suite
from fti_env.validation import ConfigError


def test_shipped_suites():
    paper = load_suite("paper")
    assert [s.name for s in paper.scenarios] == [f"paper/fig{i}" for i in range(5, 12)]
    dev, test = load_suite("dev"), load_suite("test")
    assert len(dev.scenarios) >= 30 and len(test.scenarios) >= 30
    assert not set(dev.seeds) & set(test.seeds)
    for suite in (dev, test):
        assert {s.wall.profile.kind for s in suite.scenarios} == {"flat", "indent", "burr", "tilt", "sinusoid", "step"}
        assert {s.force.kind for s in suite.scenarios} == {"constant", "step", "ramp", "sine"}
        assert any(s.wall.stiffness.switch_times_s for s in suite.scenarios)
        assert any(s.sensor.is_ideal for s in suite.scenarios) and any(not s.sensor.is_ideal for s in suite.scenarios)
    k_dev = [k for s in dev.scenarios for k in s.wall.stiffness.values_n_per_m]
    k_test = [k for s in test.scenarios for k in s.wall.stiffness.values_n_per_m]
    assert min(k_dev) >= 0.5e3 and max(k_dev) <= 2e5  # training range, times the switch ratio
    assert min(k_test) < 1e3 or max(k_test) > 1e5  # the held-out suite goes beyond training


def test_bad_suite_file_names_file_and_entry(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("name: s\nversion: 1\nseeds: [0]\nscenarios: [paper/fig6, paper/fig99]\n")
    with pytest.raises(ConfigError, match=r"s\.yaml: scenarios\[1\]: .*unknown scenario 'paper/fig99'"):
        load_suite(str(path))
    path.write_text("name: s\nversion: 1\nseeds: [0]\nscenarios: [random/train]\n")
    with pytest.raises(ConfigError, match=r"is a family; a suite lists concrete scenarios"):
        load_suite(str(path))
    with pytest.raises(ConfigError, match=r"unknown suite 'nope'; available: \['dev', 'paper', 'test'\]"):
        load_suite("nope")


def _one_scenario_suite(name="paper/fig6", version=1):
    return Suite(name="mini", version=version, scenarios=(load_scenario(name),), seeds=(0,))


def test_pure_impedance_scores_zero_and_results_are_complete(tmp_path):
    res, traces = evaluate("pure_impedance:paper", _one_scenario_suite(), progress=False)
    ep = res["episodes"][0]
    assert ep["score"] == 0.0 and ep["force_rmse_ref"] == ep["metrics"]["force_rmse"]
    for key in ("controller", "suite", "suite_version", "score_version", "aggregate", "versions", "git_commit",
                "episodes", "seeds"):
        assert key in res
    assert res["versions"]["mujoco"] and res["aggregate"]["score"]["iqm"] == 0.0
    path = write_results(res, traces, tmp_path / "r.json")
    back = read_results(path)
    assert back["episodes"][0]["metrics"]["force_rmse"] == pytest.approx(ep["metrics"]["force_rmse"])
    tr = load_traces(path)[0]
    assert tr["f_true_n"].shape == tr["t_s"].shape and tr["t_s"][-1] == pytest.approx(10.0)


def test_lee_buss_tuned_beats_pure_impedance_on_fig6():
    res, _ = evaluate("lee_buss:tuned", _one_scenario_suite(), progress=False)
    ep = res["episodes"][0]
    assert ep["score"] > 50 and not ep["metrics"]["failed"]
    # pure impedance on fig6 settles near 18.18 N, 31.8 N short; the tuned law is within a few newtons
    assert ep["force_rmse_ref"] > 30 and ep["metrics"]["steady_state_error"] < 5


def test_parallel_and_serial_evaluation_agree():
    suite = Suite(name="mini", version=1, scenarios=tuple(load_suite("dev").scenarios[:2]), seeds=(0,))
    a, _ = evaluate("lee_buss:tuned", suite, workers=1, progress=False)
    b, _ = evaluate("lee_buss:tuned", suite, workers=2, progress=False)
    assert [e["score"] for e in a["episodes"]] == [e["score"] for e in b["episodes"]]


def test_interrupted_write_leaves_no_file(tmp_path):
    res, traces = evaluate("pure_impedance:paper", _one_scenario_suite(), progress=False)
    res["bad"] = object()  # not JSON-serialisable: the write fails half-way
    with pytest.raises(TypeError):
        write_results(res, None, tmp_path / "r.json")
    assert list(tmp_path.iterdir()) == []


def _fake(controller, suite="paper", suite_version=1, score_version="1", iqm=10.0):
    return {"controller": controller, "suite": suite, "suite_version": suite_version, "score_version": score_version,
            "n_episodes": 7, "seeds": [0], "_path": f"{controller}.json",
            "aggregate": {"score": {"iqm": iqm, "ci_low": iqm - 1, "ci_high": iqm + 1, "n": 7},
                          "metrics_iqm": {"force_rmse": 1.0, "failed": 0.0}}}


def test_leaderboard_ranks_and_refuses_mixed_versions():
    text = render([_fake("a", iqm=10.0), _fake("b", iqm=50.0)])
    assert text.index("`b`") < text.index("`a`")
    assert "50.0 [49.0, 51.0]" in text
    with pytest.raises(ConfigError, match="refusing to rank results of suite 'paper' with different suite or score"):
        group_by_suite([_fake("a"), _fake("b", suite_version=2)])
    with pytest.raises(ConfigError, match="different suite or score"):
        group_by_suite([_fake("a"), _fake("b", score_version="2")])
    assert set(group_by_suite([_fake("a"), _fake("b", suite="dev")])) == {"paper", "dev"}


def test_corrupt_results_file(tmp_path):
    p = tmp_path / "r.json"
    p.write_text("{not json")
    with pytest.raises(ConfigError, match="not a results JSON"):
        read_results(p)
    p.write_text(json.dumps({"hello": 1}))
    with pytest.raises(ConfigError, match="not an fti results file"):
        read_results(p)


def test_cli_errors_are_messages_not_tracebacks(capsys):
    assert main(["eval", "lee_buss:nope", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "unknown controller 'lee_buss:nope'; valid: [" in err and "lee_buss:tuned" in err
    assert main(["eval", "--policy", "/nonexistent/model.zip", "--quiet"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["eval", "lee_buss:tuned", "--suite", "nope", "--quiet"]) == 2


def test_cli_eval_writes_results(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["eval", "pure_impedance:paper", "--scenario", "configs/scenarios/paper/fig7.yaml", "--quiet",
                 "--out", str(out)]) == 0
    r = read_results(out)
    assert r["episodes"][0]["scenario"] == "paper/fig7" and math.isclose(r["episodes"][0]["score"], 0.0)
    assert np.isfinite(r["aggregate"]["metrics_iqm"]["force_rmse"])


def test_paired_comparison():
    from fti.leaderboard import paired_comparison

    a, b = _fake("a"), _fake("b")
    a["episodes"] = [{"scenario": f"s{i}", "seed": 0, "score": 50.0 + i} for i in range(10)]
    b["episodes"] = [{"scenario": f"s{i}", "seed": 0, "score": 50.0} for i in range(10)]
    r = paired_comparison(a, b)
    assert r["mean_difference"] == pytest.approx(4.5) and r["a_better"] == 9 and r["ties"] == 1
    assert r["ci_low"] < 4.5 < r["ci_high"]
    b["episodes"] = b["episodes"][:-1]
    with pytest.raises(ConfigError, match="not run on the same scenarios and seeds"):
        paired_comparison(a, b)
    with pytest.raises(ConfigError, match="cannot pair"):
        paired_comparison(a, _fake("c", suite="dev"))
