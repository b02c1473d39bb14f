"""Suites, evaluation, results files (strict JSON, CSV, modes), the leaderboard and compare and their refusals."""

import csv
import json
import math
import stat

import numpy as np
import pytest

from fti.cli import main
from fti.evaluation import episode_plan, evaluate, load_traces, sidecar, strict_json, write_results
from fti.leaderboard import group_by_suite, paired_comparison, read_results, render
from fti.score import FLOOR_SCORE
from fti.suites import Suite, is_deterministic, load_suite, suite_hash
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError
from fti_env.wall_profile import profile_class


def test_shipped_suites():
    paper = load_suite("paper")
    assert [s.name for s in paper.scenarios] == [f"paper/fig{i}" for i in range(5, 12)]
    dev, test = load_suite("dev"), load_suite("test")  # every scenario passed the loader's feasibility check
    assert dev.version >= 2 and test.version >= 2
    assert len(dev.scenarios) >= 30 and len(test.scenarios) >= 30
    assert not set(dev.seeds) & set(test.seeds)
    for suite in (dev, test):
        assert len({s.wall.profile.kind for s in suite.scenarios}) == 6
        assert {s.force.kind for s in suite.scenarios} == {"constant", "step", "ramp", "sine"}
        assert any(s.wall.stiffness.switch_times_s for s in suite.scenarios)
        assert any(is_deterministic(s) for s in suite.scenarios) and not all(is_deterministic(s)
                                                                             for s in suite.scenarios)


def test_test_family_is_wider_than_training_on_every_axis():
    train, held_out = load_scenario("random/train"), load_scenario("random/test")
    for axis in ("k_e_n_per_m", "stiffness_switch_ratio", "f_d_n", "x_e_offset_m", "x_d_depth_m", "noise_std_n"):
        (a, b), (c, d) = getattr(train, axis), getattr(held_out, axis)
        assert c <= a and d >= b and (c < a or d > b), axis
    assert set(held_out.profile_ranges) == set(train.profile_ranges)
    for kind, ranges in held_out.profile_ranges.items():
        wider = []
        for param, (c, d) in ranges.items():
            if param not in train.profile_ranges[kind]:  # fixed at the kind's default in training
                default = getattr(profile_class(kind)(), param)
                assert c <= default <= d, (kind, param)
                wider.append(c < d)
                continue
            a, b = train.profile_ranges[kind][param]
            assert c <= a and d >= b, (kind, param)
            wider.append(c < a or d > b)
        assert not ranges or any(wider), kind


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


def _noisy(name="paper/fig6", noise=0.5, rename=None, **sensor):
    cfg = load_scenario(name).to_config()
    cfg["sensor"] = {"noise_std_n": noise, **sensor}
    cfg["name"] = rename or f"{name}-noisy"
    return load_scenario(cfg)


def _suite(*scenarios, seeds=(0,), version=1):
    return Suite(name="mini", version=version, scenarios=tuple(scenarios), seeds=tuple(seeds))


def test_deterministic_scenarios_run_once_and_are_bit_identical_across_seeds():
    det = _noisy(noise=0.0, bias_n=0.3, lowpass_hz=100.0, rename="det")  # biased, filtered, but no noise
    noisy = _noisy()
    assert is_deterministic(det) and not is_deterministic(noisy)
    plan = episode_plan(_suite(det, noisy, seeds=(0, 1)), [0, 1])
    assert [(s.name, seed) for s, seed in plan] == [("det", 0), ("paper/fig6-noisy", 0), ("paper/fig6-noisy", 1)]
    # the claim behind running it once: its seeds play bit-identical episodes
    from fti.evaluation import run_one

    a, b = run_one("lee_buss:tuned", det.to_config(), 0), run_one("lee_buss:tuned", det.to_config(), 1)
    np.testing.assert_array_equal(a["trace"]["f_true_n"], b["trace"]["f_true_n"])


def test_results_are_complete_strict_json_with_csv_and_mode_0644(tmp_path):
    res, traces = evaluate("pure_impedance:paper", _suite(load_scenario("paper/fig6")), progress=False)
    ep = res["episodes"][0]
    for key in ("controller", "kind", "runs", "suite", "suite_version", "suite_hash", "score_version",
                "metrics_version", "aggregate", "versions", "git_commit", "episodes", "seeds"):
        assert key in res
    # pure impedance is an ordinary entry now: 100 (1 - RMS(e_f) / 50 N) of its own trace
    e = traces[0]["f_d_n"].astype(float) - traces[0]["f_true_n"].astype(float)
    assert ep["score"] == pytest.approx(100 * (1 - np.sqrt(np.mean(e**2)) / 50.0), abs=1e-3)
    res["episodes"][0]["metrics"]["settling_time"] = float("nan")  # a non-finite value must become null
    path = write_results(res, traces, tmp_path / "r.json")

    def no_constants(name):
        raise ValueError(name)

    data = json.loads(path.read_text(), parse_constant=no_constants)
    assert data["episodes"][0]["metrics"]["settling_time"] is None
    for p in (path, sidecar(path, "episodes.csv"), sidecar(path, "traces.npz")):
        assert stat.S_IMODE(p.stat().st_mode) == 0o644
    rows = list(csv.DictReader(sidecar(path, "episodes.csv").open()))
    assert len(rows) == 1 and rows[0]["scenario"] == "paper/fig6" and rows[0]["settling_time"] == ""
    assert float(rows[0]["score"]) == pytest.approx(ep["score"])
    tr = load_traces(path)[0]
    assert tr["f_true_n"].shape == tr["t_s"].shape and tr["t_s"][-1] == pytest.approx(10.0)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.episodes.csv", "r.json", "r.traces.npz"]


def test_strict_json_refuses_what_it_cannot_write():
    assert json.loads(strict_json({"a": [float("inf"), np.float32(1.5), np.bool_(True)]})) == {"a": [None, 1.5, True]}
    with pytest.raises(TypeError):
        strict_json({"bad": object()})


def test_lee_buss_tuned_beats_pure_impedance_on_fig6():
    res, _ = evaluate("lee_buss:tuned", _suite(load_scenario("paper/fig6")), progress=False)
    ep = res["episodes"][0]
    # pure impedance on fig6 settles near 18.18 N, 31.8 N short of 50: its score is below 100 (1 - 31.8/50) = 36
    ref, _ = evaluate("pure_impedance:paper", _suite(load_scenario("paper/fig6")), progress=False)
    assert ref["episodes"][0]["score"] < 36.4 and ep["score"] > ref["episodes"][0]["score"]
    assert not ep["metrics"]["failed"] and ep["metrics"]["tracking_error"] < 5


def test_parallel_and_serial_evaluation_agree():
    suite = _suite(load_scenario("paper/fig6"), load_scenario("paper/fig9"))
    a, _ = evaluate("lee_buss:tuned", suite, workers=1, progress=False)
    b, _ = evaluate("lee_buss:tuned", suite, workers=2, progress=False)
    assert [e["score"] for e in a["episodes"]] == [e["score"] for e in b["episodes"]]


def test_a_method_aggregates_all_its_runs():
    suite = _suite(load_scenario("paper/fig6"))
    res, _ = evaluate(["lee_buss:tuned", "pure_impedance:paper"], suite, progress=False, label="two-runs")
    assert res["kind"] == "method" and res["controller"] == "two-runs" and res["n_episodes"] == 2
    runs = res["aggregate"]["runs"]
    assert [r["controller"] for r in runs] == ["lee_buss:tuned", "pure_impedance:paper"]
    # one scenario: the headline is the mean of the two runs' scores; the spread spans them
    assert res["aggregate"]["score"]["mean"] == pytest.approx((runs[0]["mean"] + runs[1]["mean"]) / 2)
    spread = res["aggregate"]["run_spread"]
    assert spread["min"] == min(r["mean"] for r in runs) and spread["max"] == max(r["mean"] for r in runs)
    with pytest.raises(ValueError, match="label"):
        evaluate(["lee_buss:tuned", "pure_impedance:paper"], suite, progress=False)


def test_interrupted_write_leaves_no_file(tmp_path):
    res, traces = evaluate("pure_impedance:paper", _suite(load_scenario("paper/fig6")), progress=False)
    res["bad"] = object()  # not JSON-serialisable: the write fails before anything lands
    with pytest.raises(TypeError):
        write_results(res, traces, tmp_path / "r.json")
    assert list(tmp_path.iterdir()) == []


def test_suite_hash_covers_content_seeds_and_versions(monkeypatch):
    a = [load_scenario("paper/fig6")]
    h = suite_hash(a, [0])
    edited = a[0].to_config()
    edited["x_d_m"] = 0.421  # same name, other content
    assert suite_hash([load_scenario(edited)], [0]) != h
    assert suite_hash(a, [0, 1]) != h
    monkeypatch.setattr("fti.suites.SCORE_VERSION", "99")
    assert suite_hash(a, [0]) != h


def _fake(controller, suite="paper", suite_hash="aaaa", mean=10.0, scores=None, seeds=(0,)):
    scores = scores or {"s0": [mean]}
    eps = [{"scenario": s, "seed": 0, "run": 0, "score": v} for s, vs in scores.items() for v in vs]
    cell = {"value": 1.0, "n_missing": 0}
    return {"format": 2, "controller": controller, "kind": "controller", "runs": [controller], "suite": suite,
            "suite_version": 2, "suite_hash": suite_hash, "score_version": "2", "metrics_version": "2",
            "seeds": list(seeds), "_path": f"{controller}.json", "episodes": eps,
            "aggregate": {"score": {"mean": mean, "ci_low": mean - 1, "ci_high": mean + 1, "iqm": mean,
                                    "failure_rate": 0.1, "failure_ci_low": 0.02, "failure_ci_high": 0.3,
                                    "n_scenarios": len(scores), "n_episodes": len(eps)},
                          "metrics": {k: cell for k in ("force_rmse", "tracking_error", "peak_force", "overshoot",
                                                        "settling_time", "contact_loss_fraction", "safety_events")},
                          "runs": [], "run_spread": {"n_runs": 1, "min": mean, "max": mean, "std": 0.0}}}


def test_leaderboard_ranks_and_refuses_mixed_hashes_naming_both():
    text = render([_fake("a", mean=10.0), _fake("b", mean=50.0)])
    assert text.index("`b`") < text.index("`a`")
    assert "50.0 [49.0, 51.0]" in text and "10% [2, 30]" in text
    with pytest.raises(ConfigError, match=r"a\.json has suite 'paper' hash aaaa .* but b\.json has suite 'paper' "
                                          r"hash bbbb .*seeds \[0, 1\]"):
        group_by_suite([_fake("a"), _fake("b", suite_hash="bbbb", seeds=(0, 1))])
    assert set(group_by_suite([_fake("a"), _fake("b", suite="dev", suite_hash="cccc")])) == {"paper", "dev"}


def test_missing_metric_values_are_shown_and_counted():
    r = _fake("a")
    r["aggregate"]["metrics"]["settling_time"] = {"value": None, "n_missing": 3}
    assert "n/a (3 n/a)" in render([r])


def test_compare_pairs_by_scenario_and_refuses_mixed_hashes():
    a = _fake("a", scores={f"s{i}": [50.0 + i, 50.0 + i] for i in range(10)})
    b = _fake("b", scores={f"s{i}": [50.0] for i in range(10)})
    r = paired_comparison(a, b)
    assert r["n_scenarios"] == 10 and r["mean_difference"] == pytest.approx(4.5)
    assert r["probability_of_improvement"] == pytest.approx(0.95)
    with pytest.raises(ConfigError, match="hash aaaa .* hash bbbb"):
        paired_comparison(a, _fake("c", suite_hash="bbbb", scores={f"s{i}": [1.0] for i in range(10)}))
    with pytest.raises(ConfigError, match="not run on the same scenarios"):
        paired_comparison(a, _fake("c", scores={"s0": [1.0]}))


def test_corrupt_or_old_results_files(tmp_path):
    p = tmp_path / "r.json"
    p.write_text("{not json")
    with pytest.raises(ConfigError, match="not a results JSON"):
        read_results(p)
    p.write_text('{"a": NaN}')
    with pytest.raises(ConfigError, match="not a results JSON .*NaN"):
        read_results(p)
    p.write_text(json.dumps({"hello": 1}))
    with pytest.raises(ConfigError, match="not an fti results file"):
        read_results(p)
    p.write_text(json.dumps({"format": 1, "score_version": "1", "controller": "x"}))
    with pytest.raises(ConfigError, match="score v1 .*re-run"):
        read_results(p)


def test_cli_errors_are_messages_not_tracebacks(capsys):
    assert main(["eval", "lee_buss:nope", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "unknown controller 'lee_buss:nope'; valid: [" in err and "lee_buss:tuned" in err
    assert main(["eval", "--policy", "/nonexistent/model.zip", "--quiet"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["eval", "lee_buss:tuned", "--suite", "nope", "--quiet"]) == 2
    assert main(["eval", "--policy", "a.zip", "b.zip", "--quiet"]) == 2
    assert "--method" in capsys.readouterr().err
    assert main(["eval", "--quiet"]) == 2


def test_cli_eval_leaderboard_compare_plot(tmp_path, capsys):
    out_a, out_b = tmp_path / "a.json", tmp_path / "b.json"
    for spec, out in (("pure_impedance:paper", out_a), ("lee_buss:tuned", out_b)):
        assert main(["eval", spec, "--scenario", "configs/scenarios/paper/fig7.yaml",
                     "configs/scenarios/paper/fig9.yaml", "--quiet", "--out", str(out)]) == 0
    r = read_results(out_a)
    assert [e["scenario"] for e in r["episodes"]] == ["paper/fig7", "paper/fig9"]
    assert math.isfinite(r["aggregate"]["metrics"]["force_rmse"]["value"])
    capsys.readouterr()
    assert main(["compare", str(out_b), str(out_a)]) == 0
    assert "probability of improvement P(lee_buss:tuned > pure_impedance:paper) = 1.00" in capsys.readouterr().out
    board = tmp_path / "LEADERBOARD.md"
    assert main(["leaderboard", str(tmp_path), "--out", str(board)]) == 0
    text = board.read_text()
    assert text.index("`lee_buss:tuned`") < text.index("`pure_impedance:paper`")
    assert main(["plot", str(out_a), str(out_b), "--out", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "metrics.png").is_file()
    assert main(["leaderboard", str(tmp_path / "plots")]) == 2  # no results there


def test_floor_is_the_lowest_score():
    res, _ = evaluate("lee_buss:paper", _suite(load_scenario("paper/fig6")), progress=False)
    ep = res["episodes"][0]  # the paper's gains diverge when sampled at 2 ms
    assert ep["metrics"]["failed"] and ep["score"] == FLOOR_SCORE
    assert res["aggregate"]["score"]["failure_rate"] == 1.0
