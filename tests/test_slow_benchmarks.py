"""Long benchmarks (``make test-slow``): whole suites, minutes each. No thresholds from a past run: each
check compares controllers measured in the same run, or uses an anchor of the score's definition."""

import pytest

from fti.evaluation import evaluate
from fti.leaderboard import paired_comparison
from fti.suites import load_suite

pytestmark = pytest.mark.slow


def _run(spec, suite):
    res, _ = evaluate(spec, suite, workers=2, progress=False)
    res["_path"] = spec
    return res


def test_tuned_lee_buss_clearly_beats_pure_impedance_on_dev():
    dev = load_suite("dev")
    tuned, pure = _run("lee_buss:tuned", dev), _run("pure_impedance:paper", dev)
    r = paired_comparison(tuned, pure)
    assert r["ci_low"] > 0 and r["probability_of_improvement"] > 0.5
    # the tuned law tracks: better than applying no force (score 0) with its whole CI
    assert tuned["aggregate"]["score"]["ci_low"] > 0


def test_pretrained_ppo_is_not_worse_than_its_centre_on_dev():
    """The schedule starts at the tuned preset (action 0); training must not have made it significantly worse."""
    dev = load_suite("dev")
    r = paired_comparison(_run("policy:ppo", dev), _run("lee_buss:tuned", dev))
    assert r["ci_high"] > 0
