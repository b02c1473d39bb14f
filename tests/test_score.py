"""Score v2 and its aggregates against hand-derived numbers (derivations beside them)."""

import math

import numpy as np
import pytest

from fti.metrics import episode_metrics
from fti.score import (FLOOR_SCORE, aggregate, episode_score, iqm, paired,
                       probability_of_improvement, reference_rms_n, wilson_interval)
from fti.suites import load_suite
from fti_env.scenario_catalog import load_scenario

DT = 0.002
T = np.arange(0, 10.0 + DT / 2, DT)


def test_anchors():
    assert episode_score(0.0, 50.0, False) == 100.0  # zero force error
    assert episode_score(50.0, 50.0, False) == 0.0  # the RMS of f_d itself: what f = 0 gives
    assert episode_score(25.0, 50.0, False) == 50.0
    assert episode_score(500.0, 50.0, False) == FLOOR_SCORE  # clipped
    assert episode_score(1.0, 50.0, True) == FLOOR_SCORE
    assert episode_score(None, 50.0, False) == FLOOR_SCORE
    with pytest.raises(ValueError):
        episode_score(1.0, 0.0, False)


@pytest.mark.parametrize("name", ["paper/fig6", "paper/fig11"])
def test_reference_rms_is_the_scenarios_f_d(name):
    sc = load_scenario(name)
    assert reference_rms_n(sc) == pytest.approx(50.0)  # constant 50 N: RMS = 50


def test_reference_rms_of_a_sine():
    cfg = load_scenario("paper/fig6").to_config()
    cfg["force"] = {"kind": "sine", "mean_n": 40.0, "amplitude_n": 10.0, "frequency_hz": 0.5}
    # over 5 whole periods: mean(f_d^2) = m^2 + a^2/2 (the extra end sample sits at sin = 0)
    assert reference_rms_n(load_scenario(cfg)) == pytest.approx(math.sqrt(40**2 + 10**2 / 2), rel=1e-3)


@pytest.mark.parametrize("f_d", [
    np.full_like(T, 50.0),
    np.where(T < 5.0, 30.0, 70.0),
    40.0 + 10.0 * np.sin(2 * np.pi * 0.5 * T),
])
def test_a_hovering_trace_scores_zero_and_is_not_a_failure(f_d):
    m = episode_metrics(T, np.zeros_like(T), f_d, np.zeros_like(T), np.zeros_like(T))
    rms = float(np.sqrt(np.mean(f_d**2)))
    assert not m["failed"] and m["contact_loss_fraction"] == 1.0
    assert episode_score(m["force_rmse"], rms, m["failed"]) == pytest.approx(0.0, abs=1e-12)


def test_monotone_in_the_error_on_every_dev_scenario():
    """Same scenario (same f_d), lower RMSE: never a lower score; strictly higher above the floor."""
    rmse = np.linspace(0.0, 300.0, 3001)
    for sc in load_suite("dev").scenarios:
        ref = reference_rms_n(sc)
        s = np.array([episode_score(r, ref, False) for r in rmse])
        assert np.all(np.diff(s) <= 0)
        above = s[:-1] > FLOOR_SCORE
        assert np.all(np.diff(s)[above] < 0)


def test_score_does_not_need_any_reference_controller(monkeypatch):
    """The episode's score is 100 (1 - RMS(f - f_d) / 50 N) from its own trace, with pure impedance gone."""
    from baselines import registry
    from fti.evaluation import run_one

    cfg = load_scenario("paper/fig6").to_config()
    before = run_one("lee_buss:tuned", cfg, 0)
    monkeypatch.delitem(registry.CONTROLLERS, "pure_impedance")
    after = run_one("lee_buss:tuned", cfg, 0)
    assert after["score"] == before["score"]
    tr = after["trace"]
    e = tr["f_d_n"].astype(float) - tr["f_true_n"].astype(float)
    assert after["score"] == pytest.approx(100 * (1 - np.sqrt(np.mean(e**2)) / 50.0), abs=1e-3)


def test_iqm_is_the_middle_half_mean():
    x = [0, 1, 2, 3, 4, 5, 6, 100]  # 8 values: drop 2 at each end
    assert iqm(x) == pytest.approx(np.mean([2, 3, 4, 5]))


def test_failures_pay_in_the_headline_not_in_the_iqm():
    """20 scenarios at 90, 2 of them failing (10 %): mean = 0.9 * 90 + 0.1 * (-100) = 71; the IQM stays 90."""
    names = [f"s{i}" for i in range(20)]
    scores = [90.0] * 18 + [FLOOR_SCORE] * 2
    a = aggregate(names, scores, [False] * 18 + [True] * 2)
    assert a["mean"] == pytest.approx(71.0) and a["iqm"] == pytest.approx(90.0)
    assert a["failure_rate"] == pytest.approx(0.1) and a["n_failed"] == 2
    assert a["ci_low"] < 71.0 < a["ci_high"]


def test_headline_is_the_mean_of_scenario_means():
    # scenario a: seeds 10 and 30 (mean 20); b: one run, 80 -> (20 + 80) / 2 = 50, not the episode mean 40
    a = aggregate(["a", "a", "b"], [10.0, 30.0, 80.0], [False] * 3)
    assert a["mean"] == pytest.approx(50.0) and a["n_scenarios"] == 2 and a["n_episodes"] == 3


def test_bit_identical_seeds_do_not_narrow_the_ci():
    """A scenario's seeds enter as their mean: a scenario run twice with identical results counts once."""
    rng = np.random.default_rng(3)
    x = rng.normal(60, 15, size=30)
    names = [f"s{i}" for i in range(30)]
    a1 = aggregate(names, x, [False] * 30)
    a2 = aggregate(names * 2, np.concatenate([x, x]), [False] * 60)
    assert (a1["ci_low"], a1["ci_high"]) == pytest.approx((a2["ci_low"], a2["ci_high"]))
    # and the interval is about mean +- 1.96 sd / sqrt(30) (= +-5.4 for sd 15): a normal-theory check
    half = 1.96 * x.std(ddof=1) / math.sqrt(30)
    assert (a1["ci_high"] - a1["ci_low"]) / 2 == pytest.approx(half, rel=0.2)
    assert a1 == aggregate(names, x, [False] * 30)  # fixed seed: reproducible


@pytest.mark.parametrize("k, n", [(0, 20), (2, 20), (7, 72), (72, 72)])
def test_wilson_interval_against_scipy(k, n):
    """At whole counts the interval is scipy's Wilson interval (computed by scipy, not by our formula)."""
    from scipy import stats

    ref = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    assert wilson_interval(k / n, n) == pytest.approx((ref.low, ref.high), abs=1e-12)


@pytest.mark.parametrize("n", [1, 7, 36, 54, 270])
def test_wilson_interval_contains_the_rate_at_its_ends(n):
    for p in (0.0, 1.0):
        lo, hi = wilson_interval(p, n)
        assert lo <= p <= hi


def test_failure_interval_counts_scenarios_not_episodes():
    """36 scenarios, 3 of them failing in all 5 training runs (180 episodes, 15 failed): the rate is
    3/36 either way, but the interval is Wilson's for 3 of 36 units, not 15 of 180 (scipy's numbers)."""
    from scipy import stats

    names = [f"s{i}" for i in range(36)] * 5
    failed = [i % 36 < 3 for i in range(180)]
    a = aggregate(names, [FLOOR_SCORE if f else 90.0 for f in failed], failed)
    ref = stats.binomtest(3, 36).proportion_ci(confidence_level=0.95, method="wilson")
    assert a["failure_rate"] == pytest.approx(3 / 36) and a["n_failed"] == 15
    assert (a["failure_ci_low"], a["failure_ci_high"]) == pytest.approx((ref.low, ref.high), abs=1e-12)
    narrow = stats.binomtest(15, 180).proportion_ci(confidence_level=0.95, method="wilson")
    assert a["failure_ci_high"] - a["failure_ci_low"] > 1.5 * (narrow.high - narrow.low)


def test_probability_of_improvement():
    assert probability_of_improvement([2.0], [1.0]) == 1.0
    assert probability_of_improvement([1.0], [1.0]) == 0.5
    # pairs (1,2): 0, (3,2): 1, (1,1): 0.5, (3,1): 1 -> 2.5 / 4
    assert probability_of_improvement([1.0, 3.0], [2.0, 1.0]) == pytest.approx(0.625)


def test_paired_comparison_by_scenario():
    a = {f"s{i}": [50.0 + i] for i in range(10)}
    b = {f"s{i}": [50.0] for i in range(10)}
    r = paired(a, b)
    assert r["mean_difference"] == pytest.approx(4.5) and r["a_better"] == 9 and r["ties"] == 1
    assert r["probability_of_improvement"] == pytest.approx(0.95)  # 9 wins and one tie (0.5) over 10
    assert r["ci_low"] < 4.5 < r["ci_high"] and r["poi_ci_high"] <= 1.0
    with pytest.raises(ValueError, match="same"):
        paired(a, {"s0": [1.0]})
