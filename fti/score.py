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
statistical precipice", with the rliable library: a results file is a runs x
scenarios matrix, ``runs`` = training runs (one for a fixed controller or a
policy file), each cell the run's mean score over the scenario's env seeds):

- headline ``mean``: the mean over scenarios of each scenario's mean score over
  its episodes (its env seeds, and for a learned method its training runs), a
  failed episode entering at the floor; 95 % percentile-bootstrap CI from
  ``N_BOOTSTRAP`` resamples (rng seed ``BOOTSTRAP_SEED``) of :class:`CrossedBootstrap`:
  the scenarios resampled with replacement and, for a learned method, its
  training runs too, each drawn run's whole row (the same runs in every
  scenario: a training run that is worse everywhere moves the whole headline,
  which rliable's per-task resampling of runs would average away);
- ``failure_rate``: the mean over scenarios of each scenario's fraction of failed episodes (so a
  scenario weighs the same as in the headline), with a 95 % Wilson score interval that counts the
  scenarios, not the episodes, as the units (n = number of scenarios): seeds and training runs of one
  scenario are not independent draws, and counting them would narrow the interval (a method's five
  runs would make 36 scenarios look like 180 units); ``n_failed`` counts failed episodes;
- ``iqm`` (secondary): the interquartile mean (rliable's ``aggregate_iqm``, 25 %
  cut at each end) of the per-scenario mean scores. rliable's optimality gap at
  100 is 100 minus the mean here (no score exceeds 100), so it is not reported.

**Paired comparison** of A and B on one suite (:func:`paired`): the mean over
scenarios of A's scenario mean minus B's, with a 95 % CI from the same crossed
bootstrap, the scenarios drawn once for both (paired) and each one's training
runs drawn on their own; and the probability of improvement P(A > B) as
rliable defines it (``metrics.probability_of_improvement``): per scenario, the
Mann-Whitney statistic ``mean over run pairs (x_a > x_b) + 0.5 (x_a == x_b)`` of
the two rows' run scores, averaged over scenarios, with its CI from the same
resamples. A and B are **tied** (:func:`tied`) when the difference's 95 % CI
contains 0. The **minimum detectable difference** (:func:`minimum_detectable_difference`)
of a comparison is ``(z_0.975 + z_0.80) * SE``, SE the standard deviation of the
bootstrap replicates of the paired difference: a true difference of that size
is found (its CI excludes 0) in about 80 % of suites drawn like this one
(normal approximation; checked by simulation in ``tests/test_statistics.py``).
"""

from __future__ import annotations

import math

import numpy as np
from rliable import library as rly
from rliable import metrics as rly_metrics
from scipy import stats

SCORE_VERSION = "2"
FLOOR_SCORE = -100.0
N_BOOTSTRAP = 2000
BOOTSTRAP_SEED = 0
CONFIDENCE = 0.95
POWER = 0.8  # of the minimum detectable difference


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
    return float(rly_metrics.aggregate_iqm(np.asarray(values, dtype=float)))


class CrossedBootstrap(rly.StratifiedIndependentBootstrap):
    """rliable's stratified bootstrap of runs x scenarios score matrices (one per row compared, the same
    scenarios in the same order), crossed: each resample draws the scenarios with replacement once, the same
    draw for every matrix (so two rows stay paired by scenario), and each matrix's runs with replacement as
    whole rows (the same runs in every scenario). rliable's own ``StratifiedBootstrap`` draws a run per
    (run, scenario) cell, which treats a training run's scenarios as independent and so understates the
    spread between training runs; it also draws from the global ``np.random``, while this class draws from
    its own generator (``seed=``), so the same files always give the same intervals."""

    def update_indices(self):
        n_scenarios = self._args_shapes[0][1]
        scenarios = self.generator.integers(0, n_scenarios, size=(1, n_scenarios))
        rows = [self.generator.integers(0, shape[0], size=(shape[0], 1)) for shape in self._args_shapes]
        return [(r, scenarios) for r in rows], {}


def bootstrap_replicates(matrices: list[np.ndarray], statistic, n_resamples: int = N_BOOTSTRAP,
                         seed: int = BOOTSTRAP_SEED) -> np.ndarray:
    """(n_resamples, k) replicates of ``statistic(*matrices)`` (k values) under :class:`CrossedBootstrap`."""
    bs = CrossedBootstrap(*[np.asarray(m, dtype=float) for m in matrices], seed=np.random.default_rng(seed))
    return bs.apply(lambda *ms: np.atleast_1d(statistic(*ms)), n_resamples)


def score_matrix(scenarios, values, runs=None) -> np.ndarray:
    """The runs x scenarios matrix of each run's mean value over a scenario's episodes (scenarios in
    first-seen order); ``runs`` gives each episode's run index (all run 0 when None). Every run must have
    played every scenario."""
    runs = [0] * len(values) if runs is None else list(runs)
    names = list(dict.fromkeys(scenarios))
    col = {s: j for j, s in enumerate(names)}
    rows = sorted(set(runs))
    row = {r: i for i, r in enumerate(rows)}
    total = np.zeros((len(rows), len(names)))
    count = np.zeros((len(rows), len(names)))
    for s, v, r in zip(scenarios, values, runs):
        total[row[r], col[s]] += float(v)
        count[row[r], col[s]] += 1
    if (count == 0).any():
        raise ValueError("score_matrix: every run must have played every scenario")
    return total / count


def _groups(scenarios, values) -> list[np.ndarray]:
    """Values grouped by scenario, in first-seen order."""
    order: dict = {}
    for s, v in zip(scenarios, values):
        order.setdefault(s, []).append(float(v))
    return [np.asarray(v) for v in order.values()]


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


def aggregate(scenarios: list[str], scores: list[float], failed: list[bool], runs: list[int] | None = None) -> dict:
    """The suite summary above from per-episode (scenario, score, failed) and, for a learned method, each
    episode's training run index ``runs``."""
    if len(scores) == 0:
        raise ValueError("aggregate: no episodes")
    groups = _groups(scenarios, scores)
    means = np.array([g.mean() for g in groups])
    if all(g.size == 1 for g in groups) and np.ptp(means) == 0:
        lo = hi = float(means[0])
    else:
        lo, hi = _ci(bootstrap_replicates([score_matrix(scenarios, scores, runs)], np.mean)[:, 0])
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


def _poi(x: np.ndarray, y: np.ndarray) -> float:
    """rliable's ``metrics.probability_of_improvement`` of runs x scenarios matrices x over y, vectorised
    (the same number: per scenario the Mann-Whitney U of x's runs against y's over n m, averaged)."""
    gt = x[:, None, :] > y[None, :, :]
    eq = x[:, None, :] == y[None, :, :]
    return float(np.mean(gt + 0.5 * eq))


def paired(a: dict[str, list[float]], b: dict[str, list[float]], n_resamples: int = N_BOOTSTRAP,
           seed: int = BOOTSTRAP_SEED) -> dict:
    """A vs B on the same scenarios: ``a``/``b`` map scenario -> its score in each training run (the run's
    mean over the scenario's env seeds; one value for a fixed controller), the same runs in every scenario."""
    if set(a) != set(b) or not a:
        raise ValueError("paired: a and b must cover the same, non-empty set of scenarios")
    keys = sorted(a)
    for name, d in (("a", a), ("b", b)):
        if len({len(d[s]) for s in keys}) != 1:
            raise ValueError(f"paired: {name} must hold the same number of runs in every scenario")
    xa = np.array([a[s] for s in keys], dtype=float).T  # runs x scenarios
    xb = np.array([b[s] for s in keys], dtype=float).T
    diff = xa.mean(axis=0) - xb.mean(axis=0)
    reps = bootstrap_replicates([xa, xb], lambda x, y: (x.mean() - y.mean(), _poi(x, y)), n_resamples, seed)
    d_lo, d_hi = _ci(reps[:, 0])
    p_lo, p_hi = _ci(reps[:, 1])
    se = float(reps[:, 0].std(ddof=1))
    return {"n_scenarios": len(keys), "mean_difference": float(diff.mean()), "ci_low": d_lo, "ci_high": d_hi,
            "standard_error": se, "minimum_detectable_difference": minimum_detectable_difference(se),
            "tied": tied(d_lo, d_hi),
            "probability_of_improvement": _poi(xa, xb), "poi_ci_low": p_lo, "poi_ci_high": p_hi,
            "a_better": int((diff > 0).sum()), "b_better": int((diff < 0).sum()), "ties": int((diff == 0).sum())}


def tied(ci_low: float, ci_high: float) -> bool:
    """A paired difference is a tie when its 95 % CI contains 0 (the data do not say which row is better).
    Not |difference| < MDD: a small difference measured precisely is a real one."""
    return bool(ci_low <= 0.0 <= ci_high)


def minimum_detectable_difference(standard_error: float) -> float:
    """The true paired difference found (95 % CI excluding 0) with probability ``POWER`` (80 %): (z_0.975 +
    z_0.80) SE, SE the standard error of the paired difference (normal approximation)."""
    return float((stats.norm.ppf(0.5 + CONFIDENCE / 2) + stats.norm.ppf(POWER)) * standard_error)
