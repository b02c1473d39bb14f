"""The normalized score, version ``SCORE_VERSION``; changing anything here changes it.

Per episode, from the force RMSE over the contact phase (:mod:`fti.metrics`):

    score = 100 * (1 - force_rmse / force_rmse_ref),  clipped to [-100, 100]

where ``force_rmse_ref`` is pure impedance control (``pure_impedance:paper``,
the paper's Fig. 5 law) on the same scenario and seed: 0 = as good as pure
impedance, 100 = zero force error, negative = worse than pure impedance. A
``failed`` episode scores -100. (Pure impedance never reaches the safety limit
on the suites: its force is bounded by k (x_d - x_e) <= 50 N.)

A suite's score is the interquartile mean (IQM, ``scipy.stats.trim_mean`` with
25% cut at each end) over all its episodes (scenarios x seeds), with a 95%
percentile bootstrap confidence interval of the IQM (``scipy.stats.bootstrap``,
2000 resamples, fixed seed 0), after Agarwal et al. (2021), "Deep RL at the edge
of the statistical precipice".
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

SCORE_VERSION = "1"
REFERENCE_CONTROLLER = "pure_impedance:paper"
FAILED_SCORE = -100.0


def episode_score(force_rmse: float, force_rmse_ref: float, failed: bool) -> float:
    if failed or not math.isfinite(force_rmse):
        return FAILED_SCORE
    if force_rmse_ref <= 0:
        return 100.0 if force_rmse == 0 else FAILED_SCORE
    return float(np.clip(100.0 * (1.0 - force_rmse / force_rmse_ref), -100.0, 100.0))


def iqm(values) -> float:
    return float(stats.trim_mean(np.asarray(values, dtype=float), 0.25))


def aggregate(scores) -> dict:
    """IQM and its bootstrap 95% CI over episode scores."""
    x = np.asarray(scores, dtype=float)
    if x.size == 0:
        raise ValueError("aggregate: no scores")
    if x.size < 2 or np.all(x == x[0]):
        return {"iqm": iqm(x), "ci_low": float(x.min()), "ci_high": float(x.max()), "n": int(x.size)}
    res = stats.bootstrap((x,), iqm, n_resamples=2000, confidence_level=0.95, method="percentile",
                          random_state=np.random.default_rng(0), vectorized=False)
    return {"iqm": iqm(x), "ci_low": float(res.confidence_interval.low),
            "ci_high": float(res.confidence_interval.high), "n": int(x.size)}
