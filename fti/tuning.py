"""``fti tune CONTROLLER``: the documented, reproducible gain search behind every ``tuned`` preset.

Search set: ``n_scenarios`` draws from the training family ``random/train``
(``numpy.random.default_rng(seed)``), each run with env seed 0; never the
``dev``, ``test`` or ``paper`` suites. Objective: the leaderboard's own score
(:mod:`fti.score`: 100 (1 - RMS(f - f_d) / RMS(f_d)), failures at the floor),
aggregated as its headline, the mean over the search set. Search: ``n_candidates`` points of a
scrambled Latin hypercube (``scipy.stats.qmc``, the same seed) over the
controller's ``SEARCH_SPACE`` (log or linear per gain), always including the
default preset, then ``refine_rounds`` rounds of ``n_refine`` Latin-hypercube
points in a box around the best so far, half as wide each round. The best
gains and the search record go to ``<out-dir>/<controller>.yaml``: by default
``runs/tuned/``; ``make tune`` replaces the shipped ``configs/tuned/`` with
``--out-dir configs/tuned --force``.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
from pathlib import Path

import numpy as np
from scipy.stats import qmc

from baselines.registry import CONTROLLERS
from baselines.tuned_gains import write_tuned_gains
from fti.stopping import WorkerPool
from fti_env.validation import ConfigError

TUNING_FAMILY = "random/train"


def _search_set(n_scenarios: int, seed: int) -> list[dict]:
    from fti_env.scenario_catalog import load_scenario

    fam = load_scenario(TUNING_FAMILY)
    rng = np.random.default_rng(seed)
    return [fam.sample(rng, name=f"tune/{i:02d}").to_config() for i in range(n_scenarios)]


def _episode(name: str, gains: dict, scenario_cfg: dict) -> dict:
    """Score and failure of one episode of ``name`` with ``gains``."""
    from fti.evaluation import shared_env
    from fti.metrics import trace_metrics
    from fti.rollout import run_episode
    from fti.score import episode_score, reference_rms_n
    from fti_env.scenario import Scenario

    cls = CONTROLLERS[name]
    sc = Scenario.from_config(scenario_cfg)
    m = trace_metrics(run_episode(shared_env(), cls(cls.GAINS.from_dict(gains)), seed=0, scenario=sc), sc)
    return {"scenario": sc.name, "score": episode_score(m["force_rmse"], reference_rms_n(sc), m["failed"]),
            "failed": m["failed"]}


def _to_gains(space: dict, unit: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> dict:
    out = {}
    for (name, (_, _, scale)), u, a, b in zip(space.items(), unit, lo, hi):
        v = a + u * (b - a)
        out[name] = float(math.exp(v)) if scale == "log" else float(v)
    return out


def tune(name: str, n_scenarios: int = 16, n_candidates: int = 40, refine_rounds: int = 2, n_refine: int = 12,
         seed: int = 42, workers: int = 1, progress: bool = True,
         out_dir: Path = Path("runs") / "tuned") -> dict:
    """Run the search; returns the record written to ``out_dir/<name>.yaml`` (by default under the working
    directory's ``runs/``: the shipped presets ``configs/tuned/`` are replaced only on purpose)."""
    from tqdm import tqdm

    from fti.score import SCORE_VERSION, aggregate

    if name not in CONTROLLERS or not hasattr(CONTROLLERS[name], "SEARCH_SPACE"):
        tunable = sorted(n for n, c in CONTROLLERS.items() if hasattr(c, "SEARCH_SPACE"))
        raise ConfigError(f"controller: {name!r} has no SEARCH_SPACE; tunable: {tunable}")
    cls = CONTROLLERS[name]
    space = cls.SEARCH_SPACE
    base = cls.PRESETS["paper" if "paper" in cls.PRESETS else "default"].to_dict()
    scenarios = _search_set(n_scenarios, seed)
    pool = (WorkerPool(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
            if workers > 1 else None)
    mapper = pool.map if pool else map

    def run_all(gain_sets: list[dict], desc: str) -> list[list[dict]]:
        jobs = [(g, sc) for g in gain_sets for sc in scenarios]
        out = []
        with tqdm(total=len(jobs), desc=desc, disable=not progress, unit="ep") as bar:  # closed on a stop too
            for r in mapper(_episode, [name] * len(jobs), [j[0] for j in jobs], [j[1] for j in jobs]):
                out.append(r)
                bar.update()
        return [out[i * len(scenarios):(i + 1) * len(scenarios)] for i in range(len(gain_sets))]

    with pool or contextlib.nullcontext():  # a stop or a failure ends the workers at once (WorkerPool)
        def score(results: list[dict]) -> dict:
            return aggregate([r["scenario"] for r in results], [r["score"] for r in results],
                             [r["failed"] for r in results])

        lo = np.array([math.log(a) if s == "log" else a for a, _, s in space.values()])
        hi = np.array([math.log(b) if s == "log" else b for _, b, s in space.values()])
        evaluated: list[tuple[dict, dict]] = []
        default = dict(base)
        candidates = [default] + [{**base, **_to_gains(space, u, lo, hi)}
                                  for u in qmc.LatinHypercube(d=len(space), seed=seed).random(n_candidates)]
        for gains, res in zip(candidates, run_all(candidates, f"tune {name}: {len(candidates)} candidates")):
            evaluated.append((gains, score(res)))
        width = (hi - lo) / 4
        for r in range(refine_rounds):
            best = max(evaluated, key=lambda e: e[1]["mean"])[0]
            centre = np.array([math.log(best[k]) if s == "log" else best[k] for k, (_, _, s) in space.items()])
            a, b = np.maximum(lo, centre - width), np.minimum(hi, centre + width)
            cands = [{**base, **_to_gains(space, u, a, b)}
                     for u in qmc.LatinHypercube(d=len(space), seed=seed + 1 + r).random(n_refine)]
            for gains, res in zip(cands, run_all(cands, f"refine {r + 1}/{refine_rounds}")):
                evaluated.append((gains, score(res)))
            width = width / 2
    best_gains, best_score = max(evaluated, key=lambda e: e[1]["mean"])
    default_score = evaluated[0][1]
    record = {
        "controller": name,
        "gains": best_gains,
        "objective": f"mean score (fti.score v{SCORE_VERSION}) over {n_scenarios} draws from {TUNING_FAMILY} "
                     f"(rng seed {seed}), env seed 0",
        "score": best_score,
        "default_preset_score": default_score,
        "n_evaluated": len(evaluated),
        "search_space": {k: list(v) for k, v in space.items()},
        "generated_by": f"fti tune {name} --n-scenarios {n_scenarios} --n-candidates {n_candidates} "
                        f"--refine-rounds {refine_rounds} --n-refine {n_refine} --seed {seed}",
    }
    write_tuned_gains(name, record, out_dir)
    return record
