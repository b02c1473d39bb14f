"""``fti eval``: run a controller (or every training run of a learned method) on a suite, score it, write results.

The plan (:func:`episode_plan`): every scenario of the suite with every env
seed, except a *deterministic* scenario (:func:`fti.suites.is_deterministic`:
no sensor noise, the env's only randomness), which runs once, with the first
seed, since its seeds would be bit-identical copies. Each episode is scored
on its own trace and scenario alone (:mod:`fti.score`, no reference run).

The seam: :func:`run_jobs` runs a list of (controller spec, scenario config,
seed) jobs and returns one record per episode, in job order: in this process,
or in a local process pool with ``workers > 1`` (each worker builds its own
env), or (``backend="batched"``) as one batch on the batched plant, its physics
on ``workers`` threads (:mod:`fti.batched_rollout`; the same records, bit for
bit). :func:`evaluate` builds the jobs and the results dict from the records;
:func:`evaluate_each` evaluates several controllers and methods, each its own
results, with their episodes in one :func:`run_jobs` call (``fti eval A B ... --methods M ...``).

A learned *method* is evaluated as all of its training runs at once
(``controller_specs`` with several entries, e.g. one ``policy:<path>`` per
training seed): each run plays the whole plan, its episodes carry ``run`` (the
index into ``runs``), the headline aggregates every run's episodes (a scenario's
mean is over runs and seeds) and ``aggregate.runs`` gives each run's own
headline with the spread across runs. A shipped pretrained policy
(``policy:ppo``) is one run and is labelled ``"kind": "pretrained"``.

Results (:func:`write_results`): strict JSON (no NaN or Infinity literals; a
missing value is ``null``), with the suite's content hash, the score and
metric versions, per-episode metrics and scores, the aggregates, software
versions and the git commit; beside it ``<name>.episodes.csv`` (one tidy row
per episode) and ``<name>.traces.npz``. All are written to temporary files
first and moved into place together, results JSON last, mode 0644.
"""

from __future__ import annotations

import copy
import csv
import datetime
import io
import hashlib
import json
import math
import multiprocessing
import os
import subprocess
import tempfile
import time
from concurrent.futures import FIRST_COMPLETED, wait
from pathlib import Path
from queue import Empty

import gymnasium as gym
import numpy as np

from fti.metrics import METRIC_NAMES, METRICS_VERSION, trace_metrics
from fti.provenance import machine, software_versions
from fti.rollout import run_episode
from fti.score import SCORE_VERSION, aggregate, episode_score, reference_rms_n
from fti.stopping import WorkerPool, deferred
from fti.suites import Suite, is_deterministic, suite_hash
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError, as_int, choice

RESULTS_FORMAT = 2
_ENV = None


#: spec prefix of a learned policy -> whether its VecNormalize statistics are applied
POLICY_PREFIXES = {"policy": True, "policy_raw": False}


def resolve_controller(spec: str):
    """A fresh controller from a name: ``lee_buss:tuned``; ``policy:<name, run dir or .zip>`` for a learned
    one, ``policy_raw:<...>`` for one run without VecNormalize statistics (a model trained without them).

    Imported lazily: fti_env does not depend on baselines or agents at import time.
    """
    prefix, _, name = spec.partition(":")
    if prefix in POLICY_PREFIXES:
        from agents.policy_controller import load_policy_controller

        return load_policy_controller(name, normalize=POLICY_PREFIXES[prefix])
    from baselines.registry import make_controller

    return make_controller(spec)


def controller_kind(spec: str) -> str:
    """``pretrained`` for a shipped policy (``policy:ppo``), ``policy`` for a policy file, else ``controller``."""
    prefix, _, name = spec.partition(":")
    if prefix not in POLICY_PREFIXES:
        return "controller"
    from agents.policy_controller import ALGOS

    return "pretrained" if name in ALGOS else "policy"


def shared_env():
    """One ForceTracking env per process, reused for every episode (scenarios are swapped at reset)."""
    global _ENV
    if _ENV is None:
        import fti_env  # noqa: F401  (registers the env in worker processes)

        _ENV = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    return _ENV


def run_one(controller_spec: str, scenario_cfg: dict, seed: int) -> dict:
    """One scored episode (picklable in and out, for the process pool)."""
    scenario = Scenario.from_config(scenario_cfg, source=scenario_cfg.get("name", "scenario"))
    trace = run_episode(shared_env(), resolve_controller(controller_spec), seed=seed, scenario=scenario)
    return episode_record(controller_spec, scenario, seed, trace)


def episode_record(controller_spec: str, scenario: Scenario, seed: int, trace) -> dict:
    """The scored record of one episode's trace (whichever backend played it)."""
    m = trace_metrics(trace, scenario)
    return {"scenario": scenario.name, "seed": seed, "controller": controller_spec,
            "score": episode_score(m["force_rmse"], reference_rms_n(scenario), m["failed"]),
            "metrics": m, "termination_reason": trace.termination_reason,
            "trace": {k: v.astype(np.float32) for k, v in trace.signals.items()}}


BACKENDS = ("pool", "batched")


def run_jobs(jobs: list[tuple[str, dict, int]], workers: int = 1, progress: bool = False,
             desc: str = "episodes", backend: str = "pool", batch_size: int = 1024,
             templates: dict | None = None) -> list[dict]:
    """Run (controller spec, scenario config, seed) jobs; one :func:`run_one` record per job, in job order.

    ``backend="pool"``: one episode after another, or a process pool with ``workers > 1``;
    ``"batched"``: up to ``batch_size`` episodes at once on the batched plant, its physics on
    ``workers`` threads (:mod:`fti.batched_rollout`; episodes grouped by rates and length), the same records;
    ``templates``: controllers already resolved by spec (:func:`plan_jobs`'), which the batched backend
    copies instead of reading their files again."""
    from tqdm import tqdm

    backend = choice("backend", backend, BACKENDS)
    batch_size = as_int("batch_size", batch_size, low=1)
    # episodes done (the batched backend counts running ones in fractions: steps done / steps), elapsed, ETA
    bar = tqdm(total=len(jobs), desc=desc, disable=not progress, unit="ep",
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total} episodes [{elapsed}<{remaining}]")
    records = []
    with bar:  # closed on any exit: a stop's message starts on a line of its own
        if backend == "batched":
            records = _run_batched_on(jobs, batch_size, bar, workers, templates)
        elif workers > 1 and len(jobs) > 1:
            # spawn, not fork: a forked child of a process that has loaded torch (learned policies) can deadlock
            with WorkerPool(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
                for rec in pool.map(run_one, *zip(*jobs)):
                    records.append(rec)
                    bar.update()
        else:
            for job in jobs:
                records.append(run_one(*job))
                bar.update()
    return records


class _Controllers:
    """Fresh controllers by spec, each spec resolved (its files read) once: a copy of an unused template
    (a learned policy's ``fresh()``, sharing its loaded model; else a deep copy)."""

    def __init__(self, templates: dict | None = None):
        self._templates: dict[str, object] = dict(templates or {})

    def new(self, spec: str):
        if spec not in self._templates:
            self._templates[spec] = resolve_controller(spec)
        template = self._templates[spec]
        fresh = getattr(template, "fresh", None)
        if fresh is not None:
            return fresh()
        if controller_kind(spec) != "controller":  # a policy without fresh(): loaded again
            return resolve_controller(spec)
        return copy.deepcopy(template)


#: how the batched backend uses several CPUs: "processes" (the jobs dealt to one batch per process, its
#: physics on one thread: the Python side runs in parallel too) or "threads" (one batch, physics threads).
#: Processes: with the trained methods in the batch (make leaderboard), Python is about half of a step
#: (the policies' forwards and schedules); docs/performance.md
BATCHED_CPUS = "processes"


def _run_batched_on(jobs: list[tuple[str, dict, int]], batch_size: int, bar, workers: int,
                    templates: dict | None = None) -> list[dict]:
    """The batched backend on ``workers`` CPUs (:data:`BATCHED_CPUS`), records in job order."""
    if workers == 1 or len(jobs) < 2 or BATCHED_CPUS == "threads":
        return _run_batched(jobs, batch_size, bar, workers, templates)
    import sys

    # deal the jobs, in the order a batch sorts them (rates, length), to the processes: balanced parts
    scenarios = _scenarios(jobs)
    order = sorted(range(len(jobs)), key=lambda i: (scenarios[i].control_hz, scenarios[i].physics_hz,
                                                    scenarios[i].n_control_steps))
    parts = [order[p::workers] for p in range(workers)]
    # fork where no learned policy has loaded torch in this process (a forked torch can deadlock); else spawn
    method = "spawn" if "torch" in sys.modules else "fork"
    if method == "fork":  # what every process needs, once, before the fork: the env modules, its compiled kernel
        _warm_batched_plant()
    records: list = [None] * len(jobs)
    context = multiprocessing.get_context(method)
    queue = context.Queue()  # (part, episodes done) from the processes, for the progress bar
    shown = [0.0] * len(parts)  # each part's episodes counted on the bar
    finished = [False] * len(parts)

    def drain():
        while True:
            try:
                p, n = queue.get_nowait()
            except Empty:
                return
            if not finished[p]:  # a late message of a finished part: already counted whole
                shown[p] += n
                bar.update(n)

    with WorkerPool(max_workers=workers, mp_context=context, initializer=_report_to, initargs=(queue,)) as pool:
        futures = {pool.submit(_batched_part, [jobs[i] for i in part], batch_size, p): p
                   for p, part in enumerate(parts)}
        pending = set(futures)
        while pending:
            done, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            drain()
            for fut in done:
                p = futures[fut]
                for i, rec in zip(parts[p], fut.result()):
                    records[i] = rec
                finished[p] = True
                bar.update(len(parts[p]) - shown[p])
    queue.close()
    return records


def _warm_batched_plant() -> None:
    """Import the batched plant and load its compiled code (numba's cache) by one step of one arm."""
    import numpy as np  # noqa: F811

    from fti.batched_rollout import ForceTrackingVectorEnv

    venv = ForceTrackingVectorEnv(1)
    venv.reset(seed=0)
    venv.step(np.zeros((1, 1), np.float32))
    venv.close()


def _scenarios(jobs: list[tuple[str, dict, int]]) -> list[Scenario]:
    """Each job's scenario; a config shared by several jobs (one per controller) built once."""
    built: dict[int, Scenario] = {}
    for _, cfg, _ in jobs:
        if id(cfg) not in built:
            built[id(cfg)] = Scenario.from_config(cfg, source=cfg.get("name", "scenario"))
    return [built[id(cfg)] for _, cfg, _ in jobs]


_PROGRESS = None  # in a process of the batched backend: the queue its episodes done go to


def _report_to(queue) -> None:
    global _PROGRESS
    _PROGRESS = queue


class _PartProgress:
    """A progress bar's ``update`` that sends the episodes done to the parent process's bar."""

    def __init__(self, queue, part: int):
        self.queue, self.part = queue, part

    def update(self, n: float = 1) -> None:
        self.queue.put((self.part, n))


def _batched_part(jobs: list[tuple[str, dict, int]], batch_size: int, part: int) -> list[dict]:
    """One process's share of the batched backend (in a process :func:`_report_to` set up): its jobs'
    records, physics on one thread; episodes done reported as they go (every 100 steps of a batch)."""
    return _run_batched(jobs, batch_size, _PartProgress(_PROGRESS, part), 1)


def _run_batched(jobs: list[tuple[str, dict, int]], batch_size: int, bar, threads: int = 1,
                 templates: dict | None = None) -> list[dict]:
    from fti.batched_rollout import run_episodes

    scenarios = _scenarios(jobs)
    groups: dict[tuple[int, int], list[int]] = {}
    for i, sc in enumerate(scenarios):  # one batch steps at one rate; similar lengths idle least
        groups.setdefault((sc.control_hz, sc.physics_hz), []).append(i)
    records: list = [None] * len(jobs)
    controllers = _Controllers(templates)
    for idx in groups.values():
        idx.sort(key=lambda i: scenarios[i].n_control_steps)
        size = -(-len(idx) // -(-len(idx) // batch_size))  # as few batches as batch_size allows, of equal sizes
        for start in range(0, len(idx), size):
            chunk = idx[start:start + size]
            traces = run_episodes([controllers.new(jobs[i][0]) for i in chunk], [scenarios[i] for i in chunk],
                                  [jobs[i][2] for i in chunk], nthread=threads, progress=bar.update)
            for i, trace in zip(chunk, traces):
                records[i] = episode_record(jobs[i][0], scenarios[i], jobs[i][2], trace)
    return records


def episode_plan(suite: Suite, seeds: list[int]) -> list[tuple[Scenario, int]]:
    """(scenario, seed) pairs: every seed for a scenario with randomness, the first seed only otherwise."""
    return [(sc, seed) for sc in suite.scenarios for seed in (seeds if not is_deterministic(sc) else seeds[:1])]


def git_commit() -> str | None:
    """The checkout's HEAD (``-dirty`` with uncommitted changes to tracked files) when fti runs from a git
    checkout; ``None`` for an installed package (a wheel in a venv inside some checkout must not record it)."""
    root = Path(__file__).resolve().parents[1]
    if not (root / ".git").exists():
        return None
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=5)
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=5)
        return sha.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "") if sha.returncode == 0 else None
    except (OSError, subprocess.SubprocessError):
        return None


def metric_summary(episodes: list[dict]) -> dict:
    """Per metric: the mean over scenarios of the scenario's mean over its non-missing episodes, and how
    many episodes had no value (``n_missing``); ``value`` is ``None`` when no episode had one."""
    out = {}
    for name in METRIC_NAMES:
        by_scenario: dict[str, list[float]] = {}
        missing = 0
        for ep in episodes:
            v = ep["metrics"][name]
            if v is None:
                missing += 1
            else:
                by_scenario.setdefault(ep["scenario"], []).append(float(v))
        means = [float(np.mean(v)) for v in by_scenario.values()]
        out[name] = {"value": float(np.mean(means)) if means else None, "n_missing": missing}
    return out


def summarize(episodes: list[dict], runs: list[str]) -> dict:
    """The results' ``aggregate``: the score summary, the metric summary and, per training run, its headline."""
    # the headline's CI resamples the training runs too (as whole runs): each episode's run goes with it
    score = aggregate([e["scenario"] for e in episodes], [e["score"] for e in episodes],
                      [e["metrics"]["failed"] for e in episodes], [e["run"] for e in episodes])
    per_run = []
    for i, spec in enumerate(runs):
        eps = [e for e in episodes if e["run"] == i]
        a = aggregate([e["scenario"] for e in eps], [e["score"] for e in eps], [e["metrics"]["failed"] for e in eps])
        per_run.append({"run": i, "controller": spec, "mean": a["mean"], "ci_low": a["ci_low"],
                        "ci_high": a["ci_high"], "failure_rate": a["failure_rate"]})
    means = np.array([r["mean"] for r in per_run])
    spread = {"n_runs": len(runs), "min": float(means.min()), "max": float(means.max()),
              "std": float(means.std(ddof=1)) if len(runs) > 1 else 0.0}
    return {"score": score, "metrics": metric_summary(episodes), "runs": per_run, "run_spread": spread}


def plan_jobs(controller_specs: str | list[str], suite: Suite, seeds: list[int] | None = None,
              label: str | None = None) -> tuple[list[str], list[int], list, list, dict]:
    """(runs, seeds, plan, jobs, templates) of an evaluation, checked: every run plays the whole plan, in job
    order; ``templates`` holds each run's controller, resolved once to check its name or files."""
    runs = [controller_specs] if isinstance(controller_specs, str) else list(controller_specs)
    if not runs:
        raise ValueError("evaluate: no controller given")
    if len(runs) > 1 and not label:
        raise ValueError("evaluate: a method of several runs needs a label")
    if len(set(runs)) != len(runs):
        raise ValueError(f"evaluate: a run is listed twice in {runs}")
    templates = {spec: resolve_controller(spec) for spec in runs}  # fail fast on a bad name or policy file
    seeds = list(suite.seeds if seeds is None else seeds)
    plan = episode_plan(suite, seeds)
    configs = [sc.to_config() for sc, _ in plan]  # one per plan entry, shared by every run's job
    jobs = [(spec, cfg, seed) for spec in runs for cfg, (_, seed) in zip(configs, plan)]
    return runs, seeds, plan, jobs, templates


def evaluate(controller_specs: str | list[str], suite: Suite, seeds: list[int] | None = None, workers: int = 1,
             progress: bool = True, label: str | None = None, backend: str = "pool",
             runner=None) -> tuple[dict, list[dict] | None]:
    """Run and score the plan for every run in ``controller_specs``; returns (results dict, traces per episode).

    ``label`` names a method of several runs (required then); one spec is its own label. ``runner``
    replaces :func:`run_jobs` (same arguments, one record per job in job order), e.g.
    :func:`fti.sweep.merged_runner` to score shards run elsewhere; traces are ``None`` when a
    record has none.
    """
    runs, seeds, plan, jobs, templates = plan_jobs(controller_specs, suite, seeds, label)
    workers = max(1, min(workers, len(jobs)))  # a process per job at most (the rest would idle)
    t0 = time.perf_counter()
    name = label or runs[0]
    episodes = (runner or run_jobs)(jobs, workers=workers, progress=progress, desc=f"{name} on {suite.name}",
                                    backend=backend, templates=templates)
    return _results(name, runs, suite, seeds, plan, episodes, time.perf_counter() - t0, workers)


def evaluate_each(entries: list[str | tuple[str, list[str]]], suite: Suite, seeds: list[int] | None = None,
                  workers: int = 1, progress: bool = True,
                  backend: str = "batched") -> list[tuple[dict, list[dict] | None]]:
    """:func:`evaluate` of each entry on its own (one results dict each, the same as one ``evaluate`` call
    per entry), their episodes run together in one :func:`run_jobs` call: on the batched plant, one batch
    of every entry's episodes. An entry is a controller spec (its own label) or a method,
    ``(label, [run spec, ...])`` (``evaluate(runs, label=label)``). ``wall_time_s`` is the joint run's, and
    ``run_with`` lists the labels it ran with."""
    named = [(e, e) if isinstance(e, str) else (e[0], list(e[1])) for e in entries]
    labels = [label for label, _ in named]
    if not named or len(set(labels)) != len(labels):
        raise ValueError(f"evaluate_each: each controller or method once, got {labels}")
    planned = [plan_jobs(runs, suite, seeds, None if isinstance(runs, str) else label) for label, runs in named]
    jobs = [job for p in planned for job in p[3]]
    workers = max(1, min(workers, len(jobs)))
    t0 = time.perf_counter()
    templates = {spec: c for p in planned for spec, c in p[4].items()}
    records = run_jobs(jobs, workers=workers, progress=progress, desc=f"{len(named)} controllers on {suite.name}",
                       backend=backend, templates=templates)
    wall_s = time.perf_counter() - t0
    out, start = [], 0
    for label, (runs, run_seeds, plan, own, _) in zip(labels, planned):
        res, traces = _results(label, runs, suite, run_seeds, plan, records[start:start + len(own)], wall_s, workers)
        res["run_with"] = labels
        out.append((res, traces))
        start += len(own)
    return out


def _results(name: str, runs: list[str], suite: Suite, seeds: list[int], plan: list, episodes: list[dict],
             wall_time_s: float, workers: int) -> tuple[dict, list[dict] | None]:
    """The results dict of a plan's episode records (in job order) and their traces."""
    for i, ep in enumerate(episodes):
        ep["run"] = i // len(plan)
    traces = [ep.pop("trace") for ep in episodes]
    if any(t is None for t in traces):
        traces = None
    kinds = {controller_kind(s) for s in runs}
    results = {
        "format": RESULTS_FORMAT,
        "controller": name,
        "kind": "method" if len(runs) > 1 else kinds.pop(),
        "runs": runs,
        "suite": suite.name,
        "suite_version": suite.version,
        "suite_hash": suite_hash(suite.scenarios, seeds),
        "score_version": SCORE_VERSION,
        "metrics_version": METRICS_VERSION,
        "seeds": seeds,
        "n_scenarios": len(suite.scenarios),
        "n_episodes": len(episodes),
        "aggregate": summarize(episodes, runs),
        "episodes": episodes,
        "versions": software_versions(),
        "machine": machine(),
        "git_commit": git_commit(),
        "created_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "wall_time_s": wall_time_s,
        "workers": workers,
    }
    return results, traces


# ---------------------------------------------------------------- files

CSV_COLUMNS = ("controller", "run", "scenario", "seed", "score", *METRIC_NAMES, "termination_reason")


def sidecar(results_path: str | Path, kind: str) -> Path:
    """The file beside a results JSON, named from its full name: ``kind`` is ``traces.npz`` or
    ``episodes.csv`` (``o/run.1.json`` -> ``o/run.1.traces.npz``; a name without ``.json`` keeps
    all of it, so two results files never share a companion)."""
    path = Path(results_path)
    return path.with_name(f"{path.name.removesuffix('.json')}.{kind}")


#: the NPZ key holding the SHA-256 of the results JSON its traces belong to
RESULTS_SHA256_KEY = "results_sha256"


def strict_json(results: dict) -> str:
    """JSON with every non-finite float as ``null`` (RFC 8259: no NaN/Infinity literals)."""
    return json.dumps(_finite(results), indent=1, allow_nan=False)


def _finite(x):
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.integer, int)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if x is None or isinstance(x, str):
        return x
    raise TypeError(f"not JSON serialisable: {type(x).__name__}")


def episodes_csv(results: dict) -> str:
    """One row per episode; an empty cell is a missing value."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    runs = results["runs"]
    for ep in _finite(results["episodes"]):
        m = ep["metrics"]
        row = [runs[ep["run"]], ep["run"], ep["scenario"], ep["seed"], ep["score"], *(m[k] for k in METRIC_NAMES),
               ep["termination_reason"]]
        w.writerow(["" if v is None else v for v in row])
    return buf.getvalue()


def _stage(staged: list[tuple[Path, Path]], path: Path, final: Path, write) -> None:
    """Write a temporary file beside ``final`` (mode 0644; named after the results file ``path``) and record
    it in ``staged`` as (temporary, final) from the moment it exists, so the caller's cleanup removes it
    whatever stops the write."""
    final.parent.mkdir(parents=True, exist_ok=True)
    with deferred():  # a stop cannot fall between creating the file and recording it
        fd, tmp = tempfile.mkstemp(dir=final.parent, prefix=f".{path.name}.", suffix=".tmp")
        staged.append((Path(tmp), final))
    with os.fdopen(fd, "wb") as fh:
        write(fh)
    os.chmod(tmp, 0o644)


def write_results(results: dict, traces: list[dict] | None, path: str | Path) -> Path:
    """Write the results JSON, its episodes CSV (and traces NPZ): all staged first, then moved into place
    together, the JSON last. An error or a stop (SIGINT, SIGTERM) while staging leaves the previous files as
    they were and no temporary file; a stop during the moves takes effect after the last one."""
    path = Path(path)
    text = strict_json(results).encode()  # fails before anything is written
    table = episodes_csv(results).encode()
    staged: list[tuple[Path, Path]] = []
    try:
        if traces is not None:
            arrays = {f"{i}/{k}": v for i, tr in enumerate(traces) for k, v in tr.items()}
            arrays[RESULTS_SHA256_KEY] = np.array(hashlib.sha256(text).hexdigest())
            _stage(staged, path, sidecar(path, "traces.npz"), lambda fh: np.savez_compressed(fh, **arrays))
        _stage(staged, path, sidecar(path, "episodes.csv"), lambda fh: fh.write(table))
        _stage(staged, path, path, lambda fh: fh.write(text))
        with deferred():  # all the new files in place, or (an error before the first move) all the old ones
            for tmp, final in staged:
                os.replace(tmp, final)
    finally:
        with deferred():
            for tmp, _ in staged:
                tmp.unlink(missing_ok=True)
    return path


def load_traces(results_path: str | Path) -> list[dict]:
    """The per-episode traces written beside a results file; refused unless they were written with
    that very file (the NPZ holds the SHA-256 of its results JSON)."""
    npz = sidecar(results_path, "traces.npz")
    if not npz.is_file():
        raise ConfigError(f"{npz}: no traces file beside {results_path} (run `fti eval` again to write both)")
    try:
        data = np.load(npz)
        stamp = str(data[RESULTS_SHA256_KEY]) if RESULTS_SHA256_KEY in data.files else None
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{npz}: not a traces file ({exc})") from None
    if stamp != hashlib.sha256(Path(results_path).read_bytes()).hexdigest():
        raise ConfigError(f"{npz}: traces of another results file, not of {results_path} (its SHA-256 differs); "
                          f"run `fti eval` again to write both")
    out: dict[int, dict] = {}
    for key in data.files:
        if key == RESULTS_SHA256_KEY:
            continue
        i, name = key.split("/", 1)
        out.setdefault(int(i), {})[name] = data[key]
    return [out[i] for i in sorted(out)]
