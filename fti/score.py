"""The score, version ``SCORE_VERSION``; changing anything here changes it (and every suite hash).

**Per episode** (a fixed, analytic reference: nothing but the controller's own
trace and the scenario enters; no other controller, no plant code):

    nRMSE = RMS(f - f_d) / RMS(f_d)        over the whole episode, t = 0 .. duration_s
    score = 100 (1 - nRMSE),  clipped below at FLOOR_SCORE = -100

``RMS(f - f_d)`` is the metric ``force_rmse`` (:mod:`fti.metrics`, every control
sample, in contact or not); ``RMS(f_d)`` is computed from the scenario's f_d on
the control grid ``t_k = k / control_hz``, k = 0 .. n_control_steps. Anchors, as
D4RL anchors its normalised scores to fixed references: **100 = zero force
error, 0 = applies no force** (f = 0 gives nRMSE = 1 exactly, whatever f_d),
negative = worse than not touching the wall (e.g. pressing at 2 f_d). A
``failed`` episode (:mod:`fti.metrics`: terminated early, or chattered off the
wall for most of the run) scores ``FLOOR_SCORE``, the lowest score there is.
Properties (tested in ``tests/test_score.py``): for a given scenario the score
is a strictly decreasing function of ``force_rmse`` down to the floor; it is
invariant to whether any other controller exists or was run; a trace that
hovers off the wall scores exactly 0 (never touching is not a failure).

**Per suite** (after Agarwal et al. 2021, "Deep RL at the edge of the
statistical precipice", with scenarios as the independent units):

- headline ``mean``: the mean over scenarios of each scenario's mean score over
  its episodes (its env seeds, and for a learned method its training runs), a
  failed episode entering at the floor; 95 % percentile-bootstrap CI from
  ``N_BOOTSTRAP`` resamples (rng seed ``BOOTSTRAP_SEED``) that resample the
  scenarios with replacement and, nested inside each drawn scenario, its episodes;
- ``failure_rate``: the mean over scenarios of each scenario's fraction of failed episodes (so a
  scenario weighs the same as in the headline), with a 95 % Wilson score interval that counts the
  scenarios, not the episodes, as the units (n = number of scenarios): seeds and training runs of one
  scenario are not independent draws, and counting them would narrow the interval (a method's five
  runs would make 36 scenarios look like 180 units); ``n_failed`` counts failed episodes;
- ``iqm`` (secondary): the interquartile mean (``scipy.stats.trim_mean``, 25 %
  cut at each end) of the per-scenario mean scores.

**Paired comparison** of A and B on one suite (:func:`paired`): the mean over
scenarios of A's scenario mean minus B's, bootstrap CI over scenarios; and the
probability of improvement P(A > B) as rliable defines it: per scenario, the
Mann-Whitney statistic ``mean over pairs (x_a > x_b) + 0.5 (x_a == x_b)`` of
the two sets of episode scores, averaged over scenarios, with a bootstrap CI
over scenarios.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

SCORE_VERSION = "2"
FLOOR_SCORE = -100.0
N_BOOTSTRAP = 2000
BOOTSTRAP_SEED = 0
CONFIDENCE = 0.95


def reference_rms_n(scenario) -> float:
    """RMS(f_d) (N) of ``scenario`` on its control grid over the whole episode: the score's fixed normaliser
    (:meth:`fti_env.scenario.Scenario.f_d_rms_n`, its one home, which the learned envs' rewards use too)."""
    return scenario.f_d_rms_n()


def episode_score(force_rmse_n: float | None, f_d_rms_n: float, failed: bool) -> float:
    """100 (1 - force_rmse / RMS(f_d)) clipped below at the floor; a failed episode scores the floor."""
    if not (f_d_rms_n > 0 and math.isfinite(f_d_rms_n)):
        raise ValueError(f"episode_score: RMS(f_d) must be finite and > 0, got {f_d_rms_n}")
    if failed or force_rmse_n is None or not math.isfinite(force_rmse_n):
        return FLOOR_SCORE
    return float(max(FLOOR_SCORE, 100.0 * (1.0 - force_rmse_n / f_d_rms_n)))


def iqm(values) -> float:
    return float(stats.trim_mean(np.asarray(values, dtype=float), 0.25))


def _groups(scenarios, values) -> list[np.ndarray]:
    """Values grouped by scenario, in first-seen order."""
    order: dict = {}
    for s, v in zip(scenarios, values):
        order.setdefault(s, []).append(float(v))
    return [np.asarray(v) for v in order.values()]


def nested_bootstrap(groups: list[np.ndarray], statistic=None, n_resamples: int = N_BOOTSTRAP,
                     seed: int = BOOTSTRAP_SEED) -> np.ndarray:
    """Bootstrap replicates of the mean over groups of each group's mean (or ``statistic`` of the group means):
    resample the groups with replacement and, nested inside each drawn group, its members."""
    rng = np.random.default_rng(seed)
    n = len(groups)
    size = np.array([g.size for g in groups])
    table = np.full((n, size.max()), np.nan)
    for i, g in enumerate(groups):
        table[i, :g.size] = g
    picks = rng.integers(0, n, size=(n_resamples, n))  # scenarios drawn
    inner = (rng.random((n_resamples, n, size.max())) * size[picks][..., None]).astype(int)  # members of each
    valid = np.arange(size.max())[None, None, :] < size[picks][..., None]  # a group of k draws k members
    drawn = np.where(valid, table[picks[..., None], inner], 0.0)
    means = drawn.sum(axis=2) / size[picks]
    return means.mean(axis=1) if statistic is None else np.array([statistic(m) for m in means])


def _ci(reps: np.ndarray) -> tuple[float, float]:
    a = (1 - CONFIDENCE) / 2
    return float(np.quantile(reps, a)), float(np.quantile(reps, 1 - a))


def wilson_interval(p: float, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion p observed over n units (p may be a mean of fractions)."""
    z = stats.norm.ppf(0.5 + CONFIDENCE / 2)
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2)) / (1 + z**2 / n)
    # the interval contains p; min/max only undo the rounding at p = 0 and p = 1
    return float(min(p, max(0.0, centre - half))), float(max(p, min(1.0, centre + half)))


def aggregate(scenarios: list[str], scores: list[float], failed: list[bool]) -> dict:
    """The suite summary above from per-episode (scenario, score, failed)."""
    if len(scores) == 0:
        raise ValueError("aggregate: no episodes")
    groups = _groups(scenarios, scores)
    means = np.array([g.mean() for g in groups])
    if all(g.size == 1 for g in groups) and np.ptp(means) == 0:
        lo = hi = float(means[0])
    else:
        lo, hi = _ci(nested_bootstrap(groups))
    fail_rate = float(np.mean([g.mean() for g in _groups(scenarios, [float(f) for f in failed])]))
    f_lo, f_hi = wilson_interval(fail_rate, len(groups))
    return {"mean": float(means.mean()), "ci_low": lo, "ci_high": hi, "iqm": iqm(means),
            "failure_rate": fail_rate, "failure_ci_low": f_lo, "failure_ci_high": f_hi,
            "n_failed": int(np.sum(failed)), "n_scenarios": len(groups), "n_episodes": len(failed)}


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) + 0.5 P(X = Y) over all pairs of the two samples (the Mann-Whitney U statistic / (n m))."""
    x = np.asarray(x, dtype=float)[:, None]
    y = np.asarray(y, dtype=float)[None, :]
    return float(np.mean((x > y) + 0.5 * (x == y)))


def paired(a: dict[str, list[float]], b: dict[str, list[float]], n_resamples: int = N_BOOTSTRAP,
           seed: int = BOOTSTRAP_SEED) -> dict:
    """A vs B on the same scenarios: ``a``/``b`` map scenario -> its episode scores."""
    if set(a) != set(b) or not a:
        raise ValueError("paired: a and b must cover the same, non-empty set of scenarios")
    keys = sorted(a)
    diff = np.array([np.mean(a[s]) - np.mean(b[s]) for s in keys])
    poi = np.array([probability_of_improvement(a[s], b[s]) for s in keys])
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, len(keys), size=(n_resamples, len(keys)))
    d_lo, d_hi = _ci(diff[picks].mean(axis=1))
    p_lo, p_hi = _ci(poi[picks].mean(axis=1))
    return {"n_scenarios": len(keys), "mean_difference": float(diff.mean()), "ci_low": d_lo, "ci_high": d_hi,
            "probability_of_improvement": float(poi.mean()), "poi_ci_low": p_lo, "poi_ci_high": p_hi,
            "a_better": int((diff > 0).sum()), "b_better": int((diff < 0).sum()), "ties": int((diff == 0).sum())}
