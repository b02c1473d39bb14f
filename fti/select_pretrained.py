"""Pick the policy that ships in ``agents/pretrained/<algo>/``: ``python -m fti.select_pretrained ppo``.

Every run under ``runs/<algo>/seed*/`` offers its final model and, when its
VecNormalize statistics were kept, EvalCallback's best model. Each candidate is
scored with ``fti eval`` on the ``dev`` suite (never ``test``); the highest headline
score (:mod:`fti.score`: mean over scenarios) is copied (model, VecNormalize statistics, config, training summary) to
``agents/pretrained/<algo>/``, and the table of all candidates to
``agents/pretrained/<algo>/selection.json``.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from fti.evaluation import evaluate
from fti.suites import load_suite


def candidates(run_root: Path) -> list[Path]:
    out = []
    for run in sorted(run_root.glob("seed*")):
        if (run / "model.zip").is_file() and (run / "vecnormalize.pkl").is_file():
            out.append(run / "model.zip")
        if (run / "best" / "best_model.zip").is_file() and (run / "best" / "vecnormalize.pkl").is_file():
            out.append(run / "best" / "best_model.zip")
    return out


def select(algo: str, run_root: Path, workers: int = 2, out_root: Path = Path("agents") / "pretrained") -> dict:
    """Copy the best run (on dev) to ``out_root/<algo>/`` (under the working directory: the checkout's root)."""
    dev = load_suite("dev")
    rows = []
    for model in candidates(run_root):
        res, _ = evaluate(f"policy:{model}", dev, workers=workers, progress=False)
        s = res["aggregate"]["score"]
        rows.append({"model": str(model), "dev_score": s["mean"], "dev_ci": [s["ci_low"], s["ci_high"]],
                     "failure_rate": s["failure_rate"], "suite_hash": res["suite_hash"]})
        print(f"{model}: dev score {s['mean']:.1f} [{s['ci_low']:.1f}, {s['ci_high']:.1f}], "
              f"failed {100 * s['failure_rate']:.0f}%")
    if not rows:
        raise SystemExit(f"no finished runs with VecNormalize statistics under {run_root}")
    best = max(rows, key=lambda r: r["dev_score"])
    src = Path(best["model"])
    run = src.parent.parent if src.parent.name == "best" else src.parent
    dst = Path(out_root) / algo
    dst.mkdir(parents=True, exist_ok=True)
    shutil.copy(src, dst / "model.zip")
    shutil.copy(src.parent / "vecnormalize.pkl", dst / "vecnormalize.pkl")
    shutil.copy(run / "config.yml", dst / "config.yml")
    summaries = {str(p.parent): json.loads(p.read_text()) for p in sorted(run_root.glob("seed*/summary.json"))}
    (dst / "selection.json").write_text(json.dumps({"selected": best, "candidates": rows, "training": summaries},
                                                   indent=1))
    print(f"selected {src} -> {dst}")
    return best


if __name__ == "__main__":
    algo = sys.argv[1]
    select(algo, Path(sys.argv[2]) if len(sys.argv) > 2 else Path("runs") / algo)
