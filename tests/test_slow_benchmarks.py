"""Long benchmarks (``make test-slow``): whole suites, minutes each."""

import pytest

from fti.evaluation import evaluate
from fti.suites import load_suite

pytestmark = pytest.mark.slow


def test_tuned_lee_buss_clearly_beats_pure_impedance_on_dev():
    res, _ = evaluate("lee_buss:tuned", load_suite("dev"), workers=2, progress=False)
    score = res["aggregate"]["score"]
    assert score["ci_low"] > 75  # measured IQM 86.3 [83.3, 88.6]; pure impedance is 0 by definition
    assert res["aggregate"]["metrics_iqm"]["failed"] == 0.0


def test_pretrained_ppo_is_not_worse_than_its_centre_on_dev():
    """The schedule starts at the tuned preset (action 0); training must not have made it worse."""
    res, _ = evaluate("policy:ppo", load_suite("dev"), workers=2, progress=False)
    assert res["aggregate"]["score"]["iqm"] >= 86.3 - 1.0  # measured 88.8
