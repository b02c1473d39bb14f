"""``fti leaderboard``: rank results files by IQM score, one Markdown table per suite.

Results are ranked together only if they share the suite, its version and the
score version; anything else is refused with a message naming the files.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

from fti_env.validation import ConfigError

COLUMNS = ("force_rmse", "steady_state_error", "peak_force", "overshoot", "settling_time", "contact_loss_fraction",
           "safety_events", "failed")
HEADERS = ("force RMSE [N]", "steady err [N]", "peak [N]", "overshoot [N]", "settling [s]", "contact loss",
           "safety events", "failed")
_REQUIRED = ("controller", "suite", "suite_version", "score_version", "aggregate", "n_episodes")


def read_results(path: str | Path) -> dict:
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such results file") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: not a results JSON ({exc})") from None
    missing = [k for k in _REQUIRED if not isinstance(data, dict) or k not in data]
    if missing:
        raise ConfigError(f"{path}: not an fti results file (missing {missing})")
    data["_path"] = str(path)
    return data


def group_by_suite(results: list[dict]) -> dict[str, list[dict]]:
    """{suite: results}; refuses a suite whose results differ in suite or score version."""
    groups: dict[str, list[dict]] = defaultdict(list)
    for r in results:
        groups[r["suite"]].append(r)
    for suite, rs in groups.items():
        versions = {(r["suite_version"], r["score_version"]) for r in rs}
        if len(versions) > 1:
            detail = "; ".join(f"{r['_path']}: suite v{r['suite_version']}, score v{r['score_version']}" for r in rs)
            raise ConfigError(f"refusing to rank results of suite {suite!r} with different suite or score "
                              f"versions together: {detail}. Re-run them on one version.")
    return dict(groups)


def _fmt(x, digits=3) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
            return f"{x:.2e}"
        return f"{x:.{digits}g}"
    return str(x)


def markdown_table(results: list[dict]) -> str:
    """Ranked by IQM score; metric columns are IQMs over episodes, ``failed`` the fraction of episodes."""
    rows = sorted(results, key=lambda r: -r["aggregate"]["score"]["iqm"])
    head = ["rank", "controller", "score IQM [95% CI]", "n", *HEADERS]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, r in enumerate(rows, 1):
        s = r["aggregate"]["score"]
        m = r["aggregate"]["metrics_iqm"]
        cells = [str(i), f"`{r['controller']}`", f"{s['iqm']:.1f} [{s['ci_low']:.1f}, {s['ci_high']:.1f}]",
                 str(r["n_episodes"]), *(_fmt(m.get(c)) for c in COLUMNS)]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


SUITE_ORDER = ("paper", "dev", "test")


def paired_comparison(a: dict, b: dict) -> dict:
    """Per-episode score differences a - b on the same (scenario, seed) pairs, with a bootstrap 95% CI
    of their mean (the same resampling as the score's); refuses results of different suites or versions."""
    import numpy as np
    from scipy import stats

    if a["suite"] != b["suite"]:
        raise ConfigError(f"cannot pair results of suite {a['suite']!r} with suite {b['suite']!r}")
    group_by_suite([a, b])  # same suite and score versions
    sa = {(e["scenario"], e["seed"]): e["score"] for e in a["episodes"]}
    sb = {(e["scenario"], e["seed"]): e["score"] for e in b["episodes"]}
    if set(sa) != set(sb):
        raise ConfigError(f"{a['_path']} and {b['_path']} were not run on the same scenarios and seeds")
    d = np.array([sa[k] - sb[k] for k in sorted(sa)])
    ci = stats.bootstrap((d,), np.mean, n_resamples=2000, method="percentile",
                         random_state=np.random.default_rng(0)).confidence_interval if np.ptp(d) > 0 else None
    return {"suite": a["suite"], "a": a["controller"], "b": b["controller"], "n": int(d.size),
            "mean_difference": float(d.mean()), "ci_low": float(ci.low) if ci else float(d.mean()),
            "ci_high": float(ci.high) if ci else float(d.mean()), "a_better": int((d > 0).sum()),
            "b_better": int((d < 0).sum()), "ties": int((d == 0).sum())}


def render(results: list[dict]) -> str:
    out = []
    groups = group_by_suite(results)
    order = sorted(groups, key=lambda s: (SUITE_ORDER.index(s) if s in SUITE_ORDER else len(SUITE_ORDER), s))
    for suite, rs in ((s, groups[s]) for s in order):
        v = rs[0]
        out.append(f"### Suite `{suite}` (v{v['suite_version']}, score v{v['score_version']}, "
                   f"seeds {v.get('seeds')})\n")
        out.append(markdown_table(rs) + "\n")
    return "\n".join(out)
