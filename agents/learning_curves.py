"""Learning curves across seeds: ``python -m agents.learning_curves RUN_DIR... --out curves.png``.

Each RUN_DIR is one method: its ``seed*/curves.jsonl`` (written by :mod:`agents.train` at
every evaluation) give the eval-scenario mean score against env steps; the plot shows the
mean over seeds and its 95 % t-interval (``scipy.stats.t``) at the evaluation points all
seeds share, and the failure rate below it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy import stats

from fti_env.validation import ConfigError


def read_curves(method_dir: Path) -> dict[str, list[dict]]:
    """{seed dir name: [evaluation records]} of one method."""
    out = {}
    for f in sorted(Path(method_dir).glob("seed*/curves.jsonl")):
        out[f.parent.name] = [json.loads(line) for line in f.read_text().splitlines() if line.strip()]
    if not out:
        raise ConfigError(f"learning curves: {method_dir} has no seed*/curves.jsonl (train with an evaluator first)")
    return out


def mean_ci(curves: dict[str, list[dict]], key: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(steps, mean, low, high) over seeds at the evaluation steps every seed has (the first of duplicates)."""
    per_seed = [{r["timesteps"]: r[key] for r in reversed(recs) if key in r} for recs in curves.values()]
    steps = np.array(sorted(set.intersection(*(set(p) for p in per_seed))))
    values = np.array([[p[s] for s in steps] for p in per_seed])  # (seeds, steps)
    mean = values.mean(axis=0)
    n = values.shape[0]
    if n < 2:
        return steps, mean, mean, mean
    half = stats.t.ppf(0.975, n - 1) * values.std(axis=0, ddof=1) / np.sqrt(n)
    return steps, mean, mean - half, mean + half


def plot(method_dirs: list[Path], out: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_s, ax_f) = plt.subplots(2, 1, figsize=(7, 6), sharex=True, height_ratios=[2, 1])
    for d in method_dirs:
        curves = read_curves(d)
        label = f"{Path(d).name} ({len(curves)} seeds)"
        steps, m, lo, hi = mean_ci(curves, "score")
        (line,) = ax_s.plot(steps, m, marker="o", label=label)
        ax_s.fill_between(steps, lo, hi, color=line.get_color(), alpha=0.2)
        steps, m, lo, hi = mean_ci(curves, "failure_rate")
        ax_f.plot(steps, m, marker="o", color=line.get_color())
        ax_f.fill_between(steps, lo, hi, color=line.get_color(), alpha=0.2)
    ax_s.set_ylabel("eval score (mean, 95% CI over seeds)")
    ax_f.set_ylabel("failure rate")
    ax_f.set_xlabel("env steps (decisions)")
    ax_s.legend(fontsize=8)
    ax_s.grid(alpha=0.3)
    ax_f.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m agents.learning_curves", description=__doc__.splitlines()[0])
    p.add_argument("method_dirs", nargs="+", help="one folder per method, holding seed*/curves.jsonl")
    p.add_argument("--out", required=True, help="the figure to write (.png, .pdf, .svg)")
    args = p.parse_args(argv)
    try:
        print(plot([Path(d) for d in args.method_dirs], Path(args.out)))
    except ConfigError as exc:
        print(f"learning curves: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
