"""``fti leaderboard`` and ``fti compare``: rank results files, one Markdown table per suite; pair two of them.

Results are put together only if their suite content hashes are equal (the
scenarios' configs, the seeds run, the score and metric versions:
:func:`fti.suites.suite_hash`); anything else is refused with a message that
names both files and both hashes. Results of the previous format (score v1,
no hash) are refused. Every file is verified as it is read
(:mod:`fti.results_check`): a file that does not hold together is refused,
never ranked.

Ranked by the headline (:mod:`fti.score`): the mean over scenarios of the
seed-mean score with its 95 % bootstrap CI; beside it the failure rate with its
Wilson CI and the IQM. A learned method of several training runs shows the
spread of the runs' headlines; a shipped pretrained policy is labelled so.
Metric columns are the mean over scenarios of the seed-mean of the episodes
that have a value, with the number of episodes that have none in brackets.

**Differences you can trust** (:func:`versus_best_classical`): every row is
paired by scenario with the suite's best classical law (the best-ranked row of
kind ``controller``: not a policy, not a learned method) by
:func:`fti.score.paired`: the mean score difference with its 95 % CI (a
learned method's training runs resampled too) and the probability of
improvement with its CI. A row whose difference CI contains 0 is marked
**tied** (:func:`fti.score.tied`). Under each table, the suite's **minimum
detectable difference** (95 %, 80 % power, :func:`fti.score.minimum_detectable_difference`)
of the comparison of its two best classical laws: the smallest true gap at
the top of the classical ranking that the suite finds 80 % of the time (a
median over all classical laws would be set by the failing ones: one episode
at the floor moves a scenario by about 190 points). :func:`write_profiles` draws each suite's performance profile (rliable:
the fraction of runs x scenarios scoring above tau) beside the Markdown.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from fti import results_check
from fti.score import paired, score_matrix
from fti_env.validation import ConfigError

COLUMNS = ("force_rmse", "tracking_error", "peak_force", "overshoot", "settling_time", "contact_loss_fraction",
           "safety_events")
HEADERS = ("force RMSE [N]", "tracking err [N]", "peak [N]", "overshoot [N]", "settling [s]", "contact loss",
           "safety events")
KIND_LABELS = {"controller": "", "policy": "policy file", "pretrained": "shipped pretrained, selected on dev",
               "method": "all training runs"}
SUITE_ORDER = ("paper", "dev", "test")


def read_results(path: str | Path) -> dict:
    """A results file, verified as it is read (:mod:`fti.results_check`: bounds, the published schema, the
    suite's content hash and seeds, each episode's score and the aggregate recomputed from the episodes);
    refuses other formats. The path read is kept as ``_path``."""
    data = results_check.read_results(path)
    data["_path"] = str(path)
    return data


def _check_same_hash(rs: list[dict]) -> None:
    first = rs[0]
    for r in rs[1:]:
        if r["suite_hash"] != first["suite_hash"]:
            raise ConfigError(
                f"refusing to put together results of different suite content: {first['_path']} has suite "
                f"{first['suite']!r} hash {first['suite_hash']} (v{first['suite_version']}, seeds {first['seeds']}, "
                f"score v{first['score_version']}, metrics v{first['metrics_version']}) but {r['_path']} has suite "
                f"{r['suite']!r} hash {r['suite_hash']} (v{r['suite_version']}, seeds {r['seeds']}, score "
                f"v{r['score_version']}, metrics v{r['metrics_version']}). Re-run them on one suite and seeds.")


def group_by_suite(results: list[dict]) -> dict[str, list[dict]]:
    """{suite: results}; refuses a suite whose results differ in content hash."""
    groups: dict[str, list[dict]] = defaultdict(list)
    for r in results:
        groups[r["suite"]].append(r)
    for rs in groups.values():
        _check_same_hash(rs)
        names = [r["controller"] for r in rs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            paths = [r["_path"] for r in rs if r["controller"] in dup]
            raise ConfigError(f"controller {dup} appears more than once in suite {rs[0]['suite']!r}: {paths}")
    return dict(groups)


def _fmt(x, digits=3) -> str:
    if x is None:
        return "n/a"
    if isinstance(x, float):
        if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
            return f"{x:.2e}"
        return f"{x:.{digits}g}"
    return str(x)


def _metric_cell(m: dict) -> str:
    cell = _fmt(m["value"])
    return cell + (f" ({m['n_missing']} n/a)" if m["n_missing"] else "")


def _label(r: dict) -> str:
    extra = KIND_LABELS[r["kind"]]
    if r["kind"] == "method":
        s = r["aggregate"]["run_spread"]
        extra = f"{s['n_runs']} training runs, run headlines {s['min']:.1f}..{s['max']:.1f} (sd {s['std']:.1f})"
    return f"`{r['controller']}`" + (f" ({extra})" if extra else "")


def ranked(results: list[dict]) -> list[dict]:
    """One suite's results, best headline mean first."""
    return sorted(results, key=lambda r: -r["aggregate"]["score"]["mean"])


def run_scores(r: dict) -> dict[str, list[float]]:
    """{scenario: the row's score in each training run (the run's mean over the scenario's env seeds)}."""
    eps = r["episodes"]
    names = list(dict.fromkeys(e["scenario"] for e in eps))
    m = score_matrix([e["scenario"] for e in eps], [e["score"] for e in eps], [e.get("run", 0) for e in eps])
    return {name: [float(v) for v in m[:, j]] for j, name in enumerate(names)}


def versus_best_classical(results: list[dict]) -> dict:
    """One suite's rows against its best classical law: ``reference`` (its controller name, None without a
    classical row), ``rows`` ({controller: :func:`fti.score.paired` of the row minus the reference}, the
    reference itself left out), ``runner_up`` (the second-best classical law) and
    ``minimum_detectable_difference`` (of the runner-up's comparison; None with fewer than two classical rows)."""
    classical = [r for r in ranked(results) if r["kind"] == "controller"]
    if not classical:
        return {"reference": None, "rows": {}, "runner_up": None, "minimum_detectable_difference": None}
    ref = classical[0]
    ref_scores = run_scores(ref)
    rows = {r["controller"]: paired(run_scores(r), ref_scores) for r in results if r is not ref}
    runner_up = classical[1]["controller"] if len(classical) > 1 else None
    return {"reference": ref["controller"], "rows": rows, "runner_up": runner_up,
            "minimum_detectable_difference": rows[runner_up]["minimum_detectable_difference"] if runner_up else None}


def _difference_cells(name: str, vs: dict) -> list[str]:
    if name == vs["reference"]:
        return ["reference", ""]
    p = vs["rows"].get(name)
    if p is None:
        return ["n/a", "n/a"]
    # two decimals: the differences that matter here are tenths of a point
    diff = f"{p['mean_difference']:+.2f} [{p['ci_low']:+.2f}, {p['ci_high']:+.2f}]" + (" tied" if p["tied"] else "")
    return [diff, f"{p['probability_of_improvement']:.2f} [{p['poi_ci_low']:.2f}, {p['poi_ci_high']:.2f}]"]


def markdown_table(results: list[dict], vs: dict | None = None) -> str:
    """One row per results file (of one suite), ranked by the headline mean score, each paired with the best
    classical law (``vs``: :func:`versus_best_classical`, computed here when not given)."""
    rows = ranked(results)
    vs = versus_best_classical(results) if vs is None else vs
    ref = f"`{vs['reference']}`" if vs["reference"] else "best classical"
    head = ["rank", "controller", "score [95% CI]", f"vs {ref} [95% CI]", "P(better) [95% CI]", "failed [95% CI]",
            "IQM", "scenarios / episodes", *HEADERS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, r in enumerate(rows, 1):
        s = r["aggregate"]["score"]
        m = r["aggregate"]["metrics"]
        cells = [str(i), _label(r), f"{s['mean']:.1f} [{s['ci_low']:.1f}, {s['ci_high']:.1f}]",
                 *_difference_cells(r["controller"], vs),
                 f"{100 * s['failure_rate']:.0f}% [{100 * s['failure_ci_low']:.0f}, {100 * s['failure_ci_high']:.0f}]",
                 f"{s['iqm']:.1f}", f"{s['n_scenarios']} / {s['n_episodes']}", *(_metric_cell(m[c]) for c in COLUMNS)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def paired_comparison(a: dict, b: dict) -> dict:
    """A vs B by scenario (:func:`fti.score.paired`); refuses results of different suite content."""
    _check_same_hash([a, b])
    sa, sb = run_scores(a), run_scores(b)
    if set(sa) != set(sb):
        raise ConfigError(f"{a['_path']} and {b['_path']} were not run on the same scenarios")
    return {"suite": a["suite"], "suite_hash": a["suite_hash"], "a": a["controller"], "b": b["controller"],
            **paired(sa, sb)}


def mdd_line(suite_rows: list[dict], vs: dict) -> str:
    """The sentence under a suite's table: its minimum detectable difference and the tie rule."""
    n = suite_rows[0]["aggregate"]["score"]["n_scenarios"]
    if vs["minimum_detectable_difference"] is None:
        return f"Minimum detectable difference: n/a (fewer than two classical laws on this suite; {n} scenarios)."
    return (f"Minimum detectable difference (95 %, 80 % power, paired over the {n} scenarios): "
            f"**{vs['minimum_detectable_difference']:.2f} points**, (1.96 + 0.84) x the bootstrap SE of the paired "
            f"difference of the two best classical laws, `{vs['runner_up']}` - `{vs['reference']}`. "
            f"*tied*: the difference's 95 % CI contains 0.")


def profile_path(out: Path, suite: str) -> Path:
    """Where :func:`write_profiles` puts a suite's figure: beside ``out``, ``<out stem>_profile_<suite>.png``
    (the suite name made one safe file-name component: a custom suite's name may hold ``/`` and ``:``)."""
    from fti.cli_args import slug

    return out.with_name(f"{out.stem}_profile_{slug(suite)}.png")


def write_profiles(results: list[dict], out: str | Path) -> dict[str, str]:
    """A performance profile per suite (rliable: for each tau, the fraction of a row's runs x scenarios
    scoring above tau; a fixed controller has one run), drawn with rliable's plot_utils beside ``out``;
    returns {suite: the figure's file name}. The x axis spans the 5th percentile of all the suite's cells to
    the highest, where the rows differ; no bands (sixteen rows would hide each other): the CIs are the table's."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rliable import library as rly
    from rliable import plot_utils

    out = Path(out)
    written = {}
    for suite, rs in group_by_suite(results).items():
        rows = [r for r in ranked(rs) if r["kind"] != "ceiling"]
        cells = {r["controller"]: np.array(list(run_scores(r).values())).T for r in rows}  # runs x scenarios
        pooled = np.concatenate([c.ravel() for c in cells.values()])
        taus = np.linspace(np.percentile(pooled, 5), pooled.max(), 201)
        profiles = {name: rly.score_distributions(c, taus) for name, c in cells.items()}
        palette = plt.get_cmap("tab20")
        colors = {name: palette(i % 20) for i, name in enumerate(cells)}
        styles = {"controller": "solid", "method": "dotted"}
        linestyles = {r["controller"]: styles.get(r["kind"], "dashed") for r in rows}
        fig, ax = plt.subplots(figsize=(11, 5.5))
        plot_utils.plot_performance_profiles(profiles, taus, ax=ax, colors=colors, linestyles=linestyles,
                                             xlabel=r"score $\tau$",
                                             ylabel=r"fraction of runs x scenarios with score $> \tau$")
        ax.set_title(f"suite {suite}: performance profile (solid: classical, dashed: policy, dotted: learned "
                     f"method)", fontsize=10)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))  # beside the curves, not on them
        fig.tight_layout()
        path = profile_path(out, suite)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written[suite] = path.name
    return written


def provenance_line(results: list[dict]) -> str:
    """Where the rows were made: each recorded library version (several values where the rows disagree) and
    each CPU model recorded, so a reader can tell whether a fresh machine should reproduce them."""
    versions: dict[str, set] = defaultdict(set)
    cpus = set()
    for r in results:
        for pkg, v in (r.get("versions") or {}).items():
            versions[pkg].add(str(v))
        cpu = (r.get("machine") or {}).get("cpu_model")
        cpus.add(cpu if cpu else "not recorded")
    libs = ", ".join(f"{pkg} {' / '.join(sorted(vs))}" for pkg, vs in versions.items())
    return f"Made with {libs or 'versions not recorded'}; CPU: {' / '.join(sorted(cpus))}."


def render(results: list[dict], figures: dict[str, str] | None = None) -> str:
    """The Markdown of every suite: heading, table, minimum detectable difference and (``figures``: {suite:
    file name}, from :func:`write_profiles`) its performance-profile figure."""
    figures = figures or {}
    out = []
    groups = group_by_suite(results)
    order = sorted(groups, key=lambda s: (SUITE_ORDER.index(s) if s in SUITE_ORDER else len(SUITE_ORDER), s))
    for suite in order:
        rs = groups[suite]
        v = rs[0]
        out.append(f"### Suite `{suite}` (v{v['suite_version']}, hash `{v['suite_hash']}`, score v{v['score_version']}, "
                   f"metrics v{v['metrics_version']}, seeds {v['seeds']}; {v['aggregate']['score']['n_scenarios']} "
                   f"scenarios)\n")
        vs = versus_best_classical(rs)
        out.append(markdown_table(rs, vs) + "\n")
        out.append(mdd_line(rs, vs) + "\n")
        out.append(provenance_line(rs) + "\n")
        if suite in figures:
            out.append(f"![performance profile of suite {suite}]({figures[suite]})\n")
    return "\n".join(out)
