import numpy as np
import pytest
from scipy import stats

from fti.score import FAILED_SCORE, aggregate, episode_score, iqm


def test_episode_score_anchors():
    assert episode_score(10.0, 10.0, False) == 0.0  # as good as pure impedance
    assert episode_score(0.0, 10.0, False) == 100.0  # zero force error
    assert episode_score(5.0, 10.0, False) == 50.0
    assert episode_score(30.0, 10.0, False) == -100.0  # clipped
    assert episode_score(1.0, 10.0, True) == FAILED_SCORE
    assert episode_score(float("nan"), 10.0, False) == FAILED_SCORE


def test_iqm_is_the_middle_half_mean():
    x = [0, 1, 2, 3, 4, 5, 6, 100]  # 8 values: drop 2 at each end
    assert iqm(x) == pytest.approx(np.mean([2, 3, 4, 5]))
    assert iqm(x) == pytest.approx(stats.trim_mean(x, 0.25))


def test_aggregate_ci_brackets_iqm_and_is_reproducible():
    rng = np.random.default_rng(1)
    x = rng.normal(50, 10, size=60)
    a = aggregate(x)
    assert a["ci_low"] < a["iqm"] < a["ci_high"] and a["n"] == 60
    assert a == aggregate(x)
    assert a["ci_high"] - a["ci_low"] < 12  # about 4 standard errors of a mean of 30 values of sd 10
    const = aggregate([5.0, 5.0, 5.0])
    assert const["iqm"] == const["ci_low"] == const["ci_high"] == 5.0
