"""``fti leaderboard`` and ``fti compare``: rank results files, one Markdown table per suite; pair two of them.

Results are put together only if their suite content hashes are equal (the
scenarios' configs, the seeds run, the score and metric versions:
:func:`fti.suites.suite_hash`); anything else is refused with a message that
names both files and both hashes. Results of the previous format (score v1,
no hash) are refused.

Ranked by the headline (:mod:`fti.score`): the mean over scenarios of the
seed-mean score with its 95 % bootstrap CI; beside it the failure rate with its
Wilson CI and the IQM. A learned method of several training runs shows the
spread of the runs' headlines; a shipped pretrained policy is labelled so.
Metric columns are the mean over scenarios of the seed-mean of the episodes
that have a value, with the number of episodes that have none in brackets.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

from fti.score import paired
from fti_env.validation import ConfigError

COLUMNS = ("force_rmse", "tracking_error", "peak_force", "overshoot", "settling_time", "contact_loss_fraction",
           "safety_events")
HEADERS = ("force RMSE [N]", "tracking err [N]", "peak [N]", "overshoot [N]", "settling [s]", "contact loss",
           "safety events")
KIND_LABELS = {"controller": "", "policy": "policy file", "pretrained": "shipped pretrained, selected on dev",
               "method": "all training runs"}
SUITE_ORDER = ("paper", "dev", "test")
_REQUIRED = ("format", "controller", "kind", "runs", "suite", "suite_version", "suite_hash", "score_version",
             "metrics_version", "seeds", "aggregate", "episodes")


def _no_constant(name: str):
    raise ValueError(f"non-standard JSON constant {name}")


def read_results(path: str | Path) -> dict:
    """A results file, strictly parsed (a NaN or Infinity literal is an error); refuses other formats."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(), parse_constant=_no_constant)
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such results file") from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: not a results JSON ({exc})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: not an fti results file (not a JSON object)")
    if data.get("format") == 1 or ("score_version" in data and "suite_hash" not in data):
        raise ConfigError(f"{path}: results of score v{data.get('score_version')} (format 1, no suite hash); "
                          f"re-run `fti eval` with this version")
    missing = [k for k in _REQUIRED if k not in data]
    if missing:
        raise ConfigError(f"{path}: not an fti results file (missing {missing})")
    _check_types(data, path)
    data["_path"] = str(path)
    return data


_SCORE_KEYS = ("mean", "ci_low", "ci_high", "iqm", "failure_rate", "failure_ci_low", "failure_ci_high",
               "n_scenarios", "n_episodes")


def _check_types(data: dict, path: Path) -> None:
    """The fields the leaderboard, compare and plot read, with their types (a hand-edited or truncated
    file is a one-line error here, not a KeyError or a format error later)."""
    def number(x) -> bool:
        return isinstance(x, (int, float)) and not isinstance(x, bool)

    def bad(field: str, what: str):
        raise ConfigError(f"{path}: {field}: expected {what}")

    for key in ("controller", "kind", "suite", "suite_hash"):
        if not isinstance(data[key], str):
            bad(key, "a string")
    if not isinstance(data["seeds"], list) or not all(isinstance(v, int) and not isinstance(v, bool)
                                                      for v in data["seeds"]):
        bad("seeds", "a list of integers")
    agg = data["aggregate"]
    score = agg.get("score") if isinstance(agg, dict) else None
    if not isinstance(score, dict):
        bad("aggregate.score", "a mapping")
    for key in _SCORE_KEYS:
        if not number(score.get(key)):
            bad(f"aggregate.score.{key}", f"a number, got {score.get(key)!r}")
    metrics = agg.get("metrics")
    if not isinstance(metrics, dict) or not all(
            isinstance(m, dict) and (m.get("value") is None or number(m.get("value"))) and isinstance(m.get("n_missing"), int)
            for m in metrics.values()):
        bad("aggregate.metrics", "a mapping of {value: number or null, n_missing: integer}")
    missing = [c for c in COLUMNS if c not in metrics]
    if missing:
        bad("aggregate.metrics", f"every column {list(COLUMNS)}, missing {missing}")
    eps = data["episodes"]
    if not isinstance(eps, list) or not eps:
        bad("episodes", "a non-empty list")
    for i, e in enumerate(eps):
        if not (isinstance(e, dict) and isinstance(e.get("scenario"), str) and number(e.get("score"))
                and isinstance(e.get("seed"), int) and isinstance(e.get("run"), int)):
            bad(f"episodes[{i}]", "a mapping with scenario (string), seed and run (integers) and score (number)")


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


def markdown_table(results: list[dict]) -> str:
    """One row per results file, ranked by the headline mean score."""
    rows = sorted(results, key=lambda r: -r["aggregate"]["score"]["mean"])
    head = ["rank", "controller", "score [95% CI]", "failed [95% CI]", "IQM", "scenarios / episodes", *HEADERS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, r in enumerate(rows, 1):
        s = r["aggregate"]["score"]
        m = r["aggregate"]["metrics"]
        cells = [str(i), _label(r), f"{s['mean']:.1f} [{s['ci_low']:.1f}, {s['ci_high']:.1f}]",
                 f"{100 * s['failure_rate']:.0f}% [{100 * s['failure_ci_low']:.0f}, {100 * s['failure_ci_high']:.0f}]",
                 f"{s['iqm']:.1f}", f"{s['n_scenarios']} / {s['n_episodes']}", *(_metric_cell(m[c]) for c in COLUMNS)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _by_scenario(r: dict) -> dict[str, list[float]]:
    out: dict[str, list[float]] = defaultdict(list)
    for e in r["episodes"]:
        out[e["scenario"]].append(float(e["score"]))
    return dict(out)


def paired_comparison(a: dict, b: dict) -> dict:
    """A vs B by scenario (:func:`fti.score.paired`); refuses results of different suite content."""
    _check_same_hash([a, b])
    sa, sb = _by_scenario(a), _by_scenario(b)
    if set(sa) != set(sb):
        raise ConfigError(f"{a['_path']} and {b['_path']} were not run on the same scenarios")
    return {"suite": a["suite"], "suite_hash": a["suite_hash"], "a": a["controller"], "b": b["controller"],
            **paired(sa, sb)}


def render(results: list[dict]) -> str:
    out = []
    groups = group_by_suite(results)
    order = sorted(groups, key=lambda s: (SUITE_ORDER.index(s) if s in SUITE_ORDER else len(SUITE_ORDER), s))
    for suite in order:
        rs = groups[suite]
        v = rs[0]
        out.append(f"### Suite `{suite}` (v{v['suite_version']}, hash `{v['suite_hash']}`, score v{v['score_version']}, "
                   f"metrics v{v['metrics_version']}, seeds {v['seeds']}; {v['aggregate']['score']['n_scenarios']} "
                   f"scenarios)\n")
        out.append(markdown_table(rs) + "\n")
    return "\n".join(out)
