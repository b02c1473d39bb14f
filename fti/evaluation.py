"""``fti eval``: run a controller on a suite for N seeds, score it, write results.

Every episode is run twice: the controller, and the score's reference
(``pure_impedance:paper``) on the same scenario and seed (:mod:`fti.score`).
Episodes run in a local process pool with ``workers > 1`` (each worker builds
its own env), else in this process. The results JSON holds the controller,
the suite and its version, the score version, per-episode metrics and scores,
the aggregate IQM and 95% CI, software versions and the git commit; it is
written atomically (temporary file + ``os.replace``), so an interrupted run
leaves no half-written file. Traces go beside it as ``<name>.traces.npz``.
"""

from __future__ import annotations

import datetime
import json
import multiprocessing
import os
import platform
import subprocess
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from importlib import metadata
from pathlib import Path

import gymnasium as gym
import numpy as np

from fti.metrics import METRIC_NAMES, trace_metrics
from fti.rollout import run_episode
from fti_env.scenario import Scenario
from fti.score import REFERENCE_CONTROLLER, SCORE_VERSION, aggregate, episode_score, iqm
from fti.suites import Suite

RESULTS_FORMAT = 1
_ENV = None


def resolve_controller(spec: str):
    """A fresh controller from a name: ``lee_buss:tuned``, or ``policy:<name or path>`` for a learned one.

    Imported lazily: fti_env does not depend on baselines or agents at import time.
    """
    if spec.startswith("policy:"):
        from agents.policy_controller import load_policy_controller

        return load_policy_controller(spec[len("policy:"):])
    from baselines.registry import make_controller

    return make_controller(spec)


def shared_env():
    """One ForceTracking env per process, reused for every episode (scenarios are swapped at reset)."""
    global _ENV
    if _ENV is None:
        import fti_env  # noqa: F401  (registers the env in worker processes)

        _ENV = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    return _ENV


def run_one(controller_spec: str, scenario_cfg: dict, seed: int, with_reference: bool = True) -> dict:
    """One scored episode (picklable in and out, for the process pool)."""
    scenario = Scenario.from_config(scenario_cfg, source=scenario_cfg.get("name", "scenario"))
    env = shared_env()
    trace = run_episode(env, resolve_controller(controller_spec), seed=seed, scenario=scenario)
    m = trace_metrics(trace, scenario)
    out = {"scenario": scenario.name, "seed": seed, "metrics": m, "termination_reason": trace.termination_reason,
           "trace": {k: v.astype(np.float32) for k, v in trace.signals.items()}}
    if with_reference:
        if controller_spec == REFERENCE_CONTROLLER:
            ref = m["force_rmse"]
        else:
            ref = trace_metrics(run_episode(env, resolve_controller(REFERENCE_CONTROLLER), seed=seed,
                                            scenario=scenario), scenario)["force_rmse"]
        out["force_rmse_ref"] = ref
        out["score"] = episode_score(m["force_rmse"], ref, m["failed"])
    return out


def software_versions() -> dict:
    out = {"python": platform.python_version()}
    for pkg in ("fti", "numpy", "scipy", "mujoco", "gymnasium", "stable-baselines3", "torch"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = None
    return out


def git_commit() -> str | None:
    try:
        root = Path(__file__).resolve().parents[1]
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=5)
        return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "") if sha.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def evaluate(controller_spec: str, suite: Suite, seeds: list[int] | None = None, workers: int = 1,
             progress: bool = True) -> tuple[dict, list[dict]]:
    """Run and score every (scenario, seed); returns (results dict, traces per episode)."""
    resolve_controller(controller_spec)  # fail fast on a bad name or policy file
    seeds = list(suite.seeds if seeds is None else seeds)
    jobs = [(controller_spec, sc.to_config(), seed) for sc in suite.scenarios for seed in seeds]
    t0 = time.perf_counter()
    from tqdm import tqdm

    bar = tqdm(total=len(jobs), desc=f"{controller_spec} on {suite.name}", disable=not progress, unit="ep")
    episodes = []
    if workers > 1:
        # spawn, not fork: a forked child of a process that has loaded torch (learned policies) can deadlock
        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            for ep in pool.map(run_one, *zip(*jobs)):
                episodes.append(ep)
                bar.update()
    else:
        for job in jobs:
            episodes.append(run_one(*job))
            bar.update()
    bar.close()
    traces = [ep.pop("trace") for ep in episodes]
    scores = [ep["score"] for ep in episodes]
    summary = {}
    for name in METRIC_NAMES:
        vals = np.array([float(ep["metrics"][name]) for ep in episodes], dtype=float)
        vals = vals[np.isfinite(vals)]
        summary[name] = iqm(vals) if vals.size else None
    summary["failed"] = float(np.mean([ep["metrics"]["failed"] for ep in episodes]))
    results = {
        "format": RESULTS_FORMAT,
        "controller": controller_spec,
        "suite": suite.name,
        "suite_version": suite.version,
        "score_version": SCORE_VERSION,
        "seeds": seeds,
        "n_episodes": len(episodes),
        "aggregate": {"score": aggregate(scores), "metrics_iqm": summary},
        "episodes": episodes,
        "versions": software_versions(),
        "git_commit": git_commit(),
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "wall_time_s": time.perf_counter() - t0,
        "workers": workers,
    }
    return results, traces


def _atomic_write(path: Path, write) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_results(results: dict, traces: list[dict] | None, path: str | Path) -> Path:
    """Write the results JSON (and traces NPZ) atomically."""
    path = Path(path)

    def _json(fh):
        fh.write(json.dumps(results, indent=1, default=_jsonable).encode())

    if traces is not None:
        arrays = {f"{i}/{k}": v for i, tr in enumerate(traces) for k, v in tr.items()}
        _atomic_write(path.with_suffix(".traces.npz"), lambda fh: np.savez_compressed(fh, **arrays))
    _atomic_write(path, _json)
    return path


def _jsonable(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.bool_):
        return bool(x)
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def load_traces(results_path: str | Path) -> list[dict]:
    """The per-episode traces written beside a results file."""
    path = Path(results_path).with_suffix(".traces.npz")
    data = np.load(path)
    out: dict[int, dict] = {}
    for key in data.files:
        i, name = key.split("/", 1)
        out.setdefault(int(i), {})[name] = data[key]
    return [out[i] for i in sorted(out)]
