"""The leaderboard's statistics (fti.score, fti.leaderboard): the crossed bootstrap against an exact
enumeration and scipy, the probability of improvement against rliable's own, the minimum detectable
difference by simulation, tie marking, determinism, and a learned method's CI over its training runs."""

import itertools

import numpy as np
import pytest
from rliable import metrics as rly_metrics
from scipy import stats

from fti.leaderboard import markdown_table, render, versus_best_classical, write_profiles
from fti.leaderboard_page import suite_tables
from fti.score import (_poi, aggregate, bootstrap_replicates, minimum_detectable_difference, paired, score_matrix,
                       tied)

METRICS = ("force_rmse", "tracking_error", "peak_force", "overshoot", "settling_time", "contact_loss_fraction",
           "safety_events")


def _results(controller: str, matrix, kind: str = "controller") -> dict:
    """A results dict of one suite from a runs x scenarios score matrix (one episode per cell)."""
    matrix = np.atleast_2d(np.asarray(matrix, dtype=float))
    eps = [{"scenario": f"s{j:02d}", "seed": 0, "run": i, "score": float(matrix[i, j])}
           for i in range(matrix.shape[0]) for j in range(matrix.shape[1])]
    score = aggregate([e["scenario"] for e in eps], [e["score"] for e in eps], [False] * len(eps),
                      [e["run"] for e in eps])
    means = matrix.mean(axis=1)
    return {"controller": controller, "kind": kind, "runs": [controller] * matrix.shape[0], "suite": "dev",
            "suite_version": 1, "suite_hash": "aaaa", "score_version": "2", "metrics_version": "2", "seeds": [0],
            "_path": f"{controller}.json", "episodes": eps,
            "aggregate": {"score": score, "metrics": {k: {"value": 1.0, "n_missing": 0} for k in METRICS},
                          "runs": [], "run_spread": {"n_runs": matrix.shape[0], "min": float(means.min()),
                                                     "max": float(means.max()), "std": 0.0}}}


# ------------------------------------------------------------------ the bootstrap against independent computations

def test_crossed_bootstrap_matches_the_exact_enumeration():
    """2 training runs x 3 scenarios: every resample (3^3 scenario draws x 2^2 run draws, equally likely)
    enumerated by brute force; the bootstrap's replicates have that distribution's mean and sd."""
    x = np.array([[1.0, 4.0, 2.0], [5.0, 8.0, 6.0]])  # run 1 is 4 points better everywhere
    exact = [x[np.ix_(rows, cols)].mean() for cols in itertools.product(range(3), repeat=3)
             for rows in itertools.product(range(2), repeat=2)]
    reps = bootstrap_replicates([x], np.mean, n_resamples=20000)[:, 0]
    assert reps.mean() == pytest.approx(np.mean(exact), abs=0.03)
    assert reps.std() == pytest.approx(np.std(exact), rel=0.03)
    # rliable's per-cell resampling of runs would give a smaller spread: the runs' disagreement is shared
    per_cell = [np.mean([x[r, c] for r, c in zip(rows, cols)]) for cols in itertools.product(range(3), repeat=3)
                for rows in itertools.product(range(2), repeat=3)]
    assert np.std(exact) > 1.1 * np.std(per_cell)


def test_single_run_ci_is_scipys_percentile_bootstrap_of_the_scenario_mean():
    rng = np.random.default_rng(1)
    d = rng.normal(0.5, 2.0, size=36)
    p = paired({f"s{i}": [v] for i, v in enumerate(d)}, {f"s{i}": [0.0] for i in range(36)}, n_resamples=5000)
    ref = stats.bootstrap((d,), np.mean, n_resamples=5000, method="percentile", random_state=0).confidence_interval
    assert p["mean_difference"] == pytest.approx(d.mean(), abs=1e-12)
    assert (p["ci_low"], p["ci_high"]) == pytest.approx((ref.low, ref.high), abs=0.06)
    assert p["standard_error"] == pytest.approx(d.std() / np.sqrt(36), rel=0.05)  # the bootstrap SE of a mean


def test_probability_of_improvement_is_rliables():
    """Against rliable's metrics.probability_of_improvement (scipy's Mann-Whitney U per scenario), ties
    included, for 5 runs against 1 and 3 against 2."""
    rng = np.random.default_rng(2)
    for ra, rb in ((5, 1), (3, 2)):
        x = rng.integers(0, 4, size=(ra, 8)).astype(float)  # few values: many ties
        y = rng.integers(0, 4, size=(rb, 8)).astype(float)
        assert _poi(x, y) == pytest.approx(rly_metrics.probability_of_improvement(x, y), abs=1e-12)


def test_paired_difference_of_runs_matrices():
    a = {"s0": [90.0, 92.0], "s1": [80.0, 84.0]}
    b = {"s0": [89.0], "s1": [83.0]}
    p = paired(a, b)
    assert p["mean_difference"] == pytest.approx(((91 - 89) + (82 - 83)) / 2)
    assert p["a_better"] == 1 and p["b_better"] == 1
    # P: s0 both runs beat 89 (1.0); s1 84 > 83, 80 < 83 (0.5)
    assert p["probability_of_improvement"] == pytest.approx(0.75)
    with pytest.raises(ValueError, match="same number of runs"):
        paired({"s0": [1.0, 2.0], "s1": [1.0]}, {"s0": [1.0], "s1": [1.0]})


# ------------------------------------------------------------------ minimum detectable difference

def test_a_true_difference_at_the_mdd_is_found_about_80_percent_of_the_time():
    """Suites of 36 scenarios whose paired differences are N(delta, 2^2): at delta = the MDD of that noise
    (2.80 * 2 / 6) the CI excludes 0 in about 80 % of suites (our definition's power), at delta = 0 in
    about 5 %; and the MDD each suite estimates from its own data is close to that value."""
    rng = np.random.default_rng(5)
    n, sd, sims = 36, 2.0, 100
    mdd = minimum_detectable_difference(sd / np.sqrt(n))
    assert mdd == pytest.approx((1.959964 + 0.841621) * sd / 6, rel=1e-5)
    zeros = {f"s{i}": [0.0] for i in range(n)}
    found, false, estimates = 0, 0, []
    for _ in range(sims):
        noise = rng.normal(0.0, sd, size=n)
        p = paired({f"s{i}": [mdd + v] for i, v in enumerate(noise)}, zeros, n_resamples=400)
        found += not p["tied"]
        estimates.append(p["minimum_detectable_difference"])
        q = paired({f"s{i}": [v] for i, v in enumerate(noise)}, zeros, n_resamples=400)
        false += not q["tied"]
    assert 0.65 <= found / sims <= 0.93
    assert false / sims <= 0.12
    assert np.median(estimates) == pytest.approx(mdd, rel=0.15)


# ------------------------------------------------------------------ ties, determinism, the table

def _suite():
    rng = np.random.default_rng(7)
    base = 90 + rng.normal(0, 3, size=20)  # scenario difficulty, shared by every row
    noise = rng.normal(0, 1.0, size=20)
    return [
        _results("best", base),
        _results("close", base + noise - noise.mean()),  # no better, no worse on average: tied
        _results("worse", base - 1.0 + rng.normal(0, 0.1, size=20)),  # 1 point worse everywhere: not tied
        _results("learned", base + 0.5 + rng.normal(0, 0.1, size=(3, 20)), kind="method"),
    ]


def test_rows_within_the_noise_are_tied_and_the_page_agrees():
    rs = _suite()
    vs = versus_best_classical(rs)
    assert vs["reference"] == "best"  # the learned row ranks first but is no classical law
    assert vs["rows"]["close"]["tied"] and not vs["rows"]["worse"]["tied"] and not vs["rows"]["learned"]["tied"]
    assert tied(-0.1, 0.2) and tied(0.0, 0.3) and not tied(0.1, 0.3)
    table = markdown_table(rs)
    lines = {line.split(" | ")[1].strip("`").split("`")[0]: line for line in table.splitlines()[2:]}
    assert "| reference |" in lines["best"] and " tied |" in lines["close"] and "tied" not in lines["worse"]
    assert "vs `best` [95% CI]" in table
    page = {r["controller"]: r for r in suite_tables(rs)[0]["rows"]}
    assert [page[c]["tied"] for c in ("best", "close", "worse", "learned")] == [False, True, False, False]
    assert page["worse"]["versus_best_classical"]["ci_high"] < 0 < page["learned"]["versus_best_classical"]["ci_low"]
    # the suite's MDD: that of the two best classical laws' comparison (close - best), not worse's
    assert vs["runner_up"] == "close"
    mdd = vs["rows"]["close"]["minimum_detectable_difference"]
    assert vs["minimum_detectable_difference"] == mdd != vs["rows"]["worse"]["minimum_detectable_difference"]
    assert f"**{mdd:.2f} points**" in render(rs) and "`close` - `best`" in render(rs)


def test_the_same_files_give_the_same_table_whatever_the_global_rng():
    rs = _suite()
    np.random.seed(1)
    first = render(rs)
    np.random.seed(2)  # rliable's own bootstrap would draw from here; ours has its own seeded generator
    state = np.random.get_state()
    assert render(rs) == first
    assert np.array_equal(np.random.get_state()[1], state[1])  # and it leaves the global stream alone


def test_a_methods_ci_is_wider_when_its_training_runs_disagree():
    """Same scenario means, same per-cell noise; in one method the 5 runs sit 3 points apart everywhere."""
    rng = np.random.default_rng(3)
    base = 90 + rng.normal(0, 2, size=(1, 30))
    agree = base + rng.normal(0, 0.2, size=(5, 30))
    offsets = np.array([[-3.0], [-1.5], [0.0], [1.5], [3.0]])
    disagree = agree + offsets
    a, d = _results("a", agree, "method"), _results("d", disagree, "method")
    width = {k: r["aggregate"]["score"]["ci_high"] - r["aggregate"]["score"]["ci_low"] for k, r in (("a", a), ("d", d))}
    assert a["aggregate"]["score"]["mean"] == pytest.approx(d["aggregate"]["score"]["mean"])
    assert width["d"] > 1.5 * width["a"]
    # the run spread enters as sd(run means) / sqrt(5), about 1.06 points of SE: an interval of about 4+
    assert width["d"] > 2 * 1.96 * offsets.std(ddof=1) / np.sqrt(5) * 0.8


def test_score_matrix_needs_every_run_on_every_scenario():
    m = score_matrix(["a", "a", "b", "b", "a"], [1.0, 3.0, 5.0, 7.0, 2.0], [0, 0, 0, 1, 1])
    assert m.tolist() == [[2.0, 5.0], [2.0, 7.0]]  # run 0's two seeds on a averaged
    with pytest.raises(ValueError, match="every run"):
        score_matrix(["a", "b", "a"], [1.0, 2.0, 3.0], [0, 0, 1])


def test_a_profile_per_suite_beside_the_markdown(tmp_path):
    rs = _suite()
    figures = write_profiles(rs, tmp_path / "BOARD.md")
    assert figures == {"dev": "BOARD_profile_dev.png"}
    assert (tmp_path / "BOARD_profile_dev.png").stat().st_size > 10_000
    assert "![performance profile of suite dev](BOARD_profile_dev.png)" in render(rs, figures)
