"""Sweeps beyond one process: an evaluation's episodes in shards, each written as JSON lines as its
episodes finish, on this machine or on a Ray cluster, merged into the results an unsharded run gives.

    fti eval lee_buss:tuned --suite dev --shard 0/4 --jsonl runs/dev.0.jsonl [--executor ray] [--no-traces]
    ... (shards 1/4, 2/4, 3/4, anywhere) ...
    fti merge runs/dev.*.jsonl --out runs/results/dev.json

A shard takes the jobs ``j`` of the plan (:func:`fti.evaluation.evaluate`'s job order) with
``j % n == i``. Its JSONL starts with one header line ``{"plan": ...}``: the runs (controller
specs), the method label, the whole suite (every scenario's config) and the seeds, so that
``fti merge`` needs nothing but the shards, and a shard resumed with another plan is refused.
Each finished episode appends one line ``{"job": j, "key": [controller, scenario,
seed], "record": ...}`` to the shard's JSONL (flushed and fsynced) and, unless ``--no-traces``,
its trace to ``<jsonl>.traces/<j>.npz``; so an interrupted shard, run again with the same
arguments, skips what it finished (a torn last line is dropped) and runs the rest. The merge
checks that every shard holds the same plan and every job of it is there exactly once with its key, and builds the results
with :func:`fti.evaluation.evaluate` itself, so they equal an unsharded run's but for the commit, the wall
time, the date and the worker count (``tests/test_sweep.py``). Every line is verified as it is read
(:mod:`fti.results_check`: strict JSON within bounds, the schema's shard lines, a key that is its record's);
the merge also recomputes each record's score from its ``force_rmse`` and its scenario in the plan, and
refuses a plan that names a shipped suite without holding its scenarios.

``--executor ray`` runs the shard's episodes as Ray tasks (the optional extra ``pip install
"fti[ray]"``): on the cluster named by ``RAY_ADDRESS`` (``ray start --head`` on the head node,
``ray start --address=<head>:6379`` on the others), else on a local Ray instance with
``--workers`` CPUs. An address that does not answer is an error before any episode runs.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fti import results_check
from fti.score import reference_rms_n
from fti.suites import Suite
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError, choice

EXECUTORS = ("local", "ray")


def parse_shard(spec) -> tuple[int, int]:
    """``"i/n"`` -> (i, n) with 0 <= i < n."""
    try:
        i_s, n_s = str(spec).split("/")
        i, n = int(i_s), int(n_s)
    except ValueError:
        raise ConfigError(f"--shard: expected i/n (e.g. 0/4), got {spec!r}") from None
    if n < 1 or not 0 <= i < n:
        raise ConfigError(f"--shard: i/n needs n >= 1 and 0 <= i < n, got {spec!r}")
    return i, n


@dataclass(frozen=True)
class Plan:
    """What an evaluation plays: its runs (controller specs), the method label, the suite and the seeds."""

    runs: tuple[str, ...]
    label: str | None
    suite: Suite
    seeds: tuple[int, ...]

    def jobs(self) -> list:
        """The (spec, scenario config, seed) jobs in :func:`fti.evaluation.evaluate`'s order."""
        from fti.evaluation import plan_jobs

        return plan_jobs(self.controller, self.suite, list(self.seeds), self.label)[3]

    @property
    def controller(self) -> str | list[str]:
        """What :func:`fti.evaluation.evaluate` takes: one spec, or the list of a method's runs."""
        return self.runs[0] if len(self.runs) == 1 else list(self.runs)

    def to_json(self) -> dict:
        s = self.suite
        return {"runs": list(self.runs), "label": self.label, "seeds": [int(x) for x in self.seeds],
                "suite": {"name": s.name, "version": s.version, "description": s.description,
                          "seeds": [int(x) for x in s.seeds], "scenarios": [sc.to_config() for sc in s.scenarios]}}

    @classmethod
    def from_json(cls, d: dict, where: str) -> "Plan":
        try:
            s = d["suite"]
            suite = Suite(name=s["name"], version=int(s["version"]), description=s["description"],
                          seeds=tuple(int(x) for x in s["seeds"]),
                          scenarios=tuple(Scenario.from_config(c) for c in s["scenarios"]))
            return cls(runs=tuple(d["runs"]), label=d["label"], suite=suite, seeds=tuple(int(x) for x in d["seeds"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(f"{where}: the plan header is not a plan ({exc!r})") from None


def _key(job) -> list:
    spec, cfg, seed = job
    return [spec, cfg.get("name"), int(seed)]


def _read(path: Path, repair: bool = False) -> tuple[dict | None, dict[int, dict]]:
    """(the plan header, the finished entries by job) of one JSONL; a torn last line (an interrupted write)
    is dropped. A missing or empty file has neither."""
    out: dict[int, dict] = {}
    if not path.is_file():
        return None, out
    lines = results_check.read_text(path, "shard").splitlines(keepends=True)
    header = None
    good = 0
    for n, line in enumerate(lines):
        where = f"{path}: line {n + 1}"
        try:  # strict JSON, nesting bounded, numbers finite
            entry = results_check.loads(line, where)
        except results_check.NotJSON:
            if n == len(lines) - 1:  # torn tail: a resumed shard cuts it so the next line starts clean
                if repair:
                    with open(path, "r+") as fh:
                        fh.truncate(good)
                break
            raise
        if n == 0 and isinstance(entry, dict) and "plan" in entry:
            results_check.check_shard_header(entry, where)
            header = entry["plan"]
            good += len(line.encode())
            continue
        results_check.check_shard_line(entry, where)  # its schema; its key is its record's
        job = entry["job"]
        if job in out and out[job] != entry:
            raise ConfigError(f"{where}: job {job} is on an earlier line with another record")
        out[job] = entry
        good += len(line.encode())
    if out and header is None:
        raise ConfigError(f"{path}: no plan header on its first line (written by an older fti?); run the shard again")
    return header, out


def _trace_dir(path: Path) -> Path:
    return path.with_name(path.name + ".traces")


def run_shard(plan: Plan, path, shard: str = "0/1", executor: str = "local", workers: int = 1,
              traces: bool = True, progress: bool = False) -> int:
    """Run shard ``i/n`` of ``plan`` into the JSONL ``path`` (resuming it); returns the episodes run now."""
    from tqdm import tqdm

    from fti.evaluation import run_one
    from fti.stopping import WorkerPool, deferred, reclaim

    i, n = parse_shard(shard)
    executor = choice("--executor", executor, EXECUTORS)
    path = Path(path)
    jobs = plan.jobs()
    header, done = _read(path, repair=True)
    if header is not None and header != _canonical(plan.to_json()):
        raise ConfigError(f"{path}: holds a shard of another plan (controller, suite or seeds); "
                          "give another --jsonl path")
    for j, entry in done.items():
        if j >= len(jobs) or entry["key"] != _key(jobs[j]):
            raise ConfigError(f"{path}: job {j} is {entry['key']}, not this plan's {_key(jobs[j]) if j < len(jobs) else None}"
                              " (another controller, suite or seeds)")
    todo = [j for j in range(len(jobs)) if j % n == i and j not in done]
    ray = _ray(workers) if executor == "ray" and todo else None  # before anything is written
    if ray is not None:
        reclaim()  # ray.init replaces the SIGINT / SIGTERM handlers: a stop must still end the run cleanly
    path.parent.mkdir(parents=True, exist_ok=True)
    if traces:
        _trace_dir(path).mkdir(parents=True, exist_ok=True)
    bar = tqdm(total=len(todo), disable=not progress, unit="ep", desc=f"shard {i}/{n}")
    with bar, open(path, "a") as fh:  # the bar closed on a stop too: its message starts on a line of its own
        if header is None:
            fh.seek(0)
            fh.truncate()  # a torn header: start clean
            fh.write(json.dumps({"plan": plan.to_json()}, allow_nan=False) + "\n")
            fh.flush()

        def write(j: int, record: dict) -> None:
            trace = record.pop("trace")
            with deferred():  # a stop (SIGINT, SIGTERM) waits until this episode is written whole
                if traces:
                    tmp = _trace_dir(path) / f"{j}.tmp.npz"
                    try:
                        np.savez_compressed(tmp, **trace)
                        os.replace(tmp, _trace_dir(path) / f"{j}.npz")
                    except BaseException:
                        tmp.unlink(missing_ok=True)
                        raise
                fh.write(json.dumps({"job": j, "key": _key(jobs[j]), "record": record}, allow_nan=False) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
            bar.update()

        if ray is not None:
            remote = ray.remote(run_one)
            pending = {remote.remote(*jobs[j]): j for j in todo}
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    write(pending.pop(ref), ray.get(ref))
        elif workers > 1 and len(todo) > 1:
            import multiprocessing
            from concurrent.futures import as_completed

            with WorkerPool(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
                futures = {pool.submit(run_one, *jobs[j]): j for j in todo}
                for fut in as_completed(futures):
                    write(futures[fut], fut.result())
        else:
            for j in todo:
                write(j, run_one(*jobs[j]))
    bar.close()
    return len(todo)


def _ray(workers: int):
    try:
        import ray
    except ImportError:
        raise ConfigError('--executor ray: Ray is not installed; pip install "fti[ray]"') from None
    address = os.environ.get("RAY_ADDRESS")
    if address and address != "auto":
        _probe(address)  # ray.init retries a dead address for minutes: ask the socket first
    try:
        if not ray.is_initialized():
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=workers, log_to_driver=False, include_dashboard=False)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise ConfigError(f"--executor ray: the Ray cluster at RAY_ADDRESS={address!r} does not answer ({exc})") \
            from None
    return ray


def _probe(address: str, timeout_s: float = 5.0) -> None:
    """A TCP connect to the head named by RAY_ADDRESS (``host:port`` or ``ray://host:port``)."""
    import socket

    hostport = address.split("://", 1)[-1]
    host, _, port = hostport.rpartition(":")
    try:
        with socket.create_connection((host or hostport, int(port or 10001)), timeout=timeout_s):
            pass
    except (OSError, ValueError) as exc:
        raise ConfigError(f"--executor ray: the Ray cluster at RAY_ADDRESS={address!r} does not answer ({exc}); "
                          "start it with `ray start --head`, or unset RAY_ADDRESS for a local Ray") from None


def _canonical(d: dict) -> dict:
    """A plan's JSON as it reads back from a JSONL (tuples as lists)."""
    return json.loads(json.dumps(d, allow_nan=False))


def read_plan(paths) -> Plan:
    """The plan of finished shards: every JSONL must hold the same one (merged by ``fti merge``)."""
    paths = [Path(p) for p in paths]
    if not paths:
        raise ConfigError("merge: give the shards' JSONL files")
    if len(set(p.resolve() for p in paths)) != len(paths):
        raise ConfigError(f"merge: a shard is listed twice in {[str(p) for p in paths]}")
    first = None
    for p in paths:
        if not p.is_file():
            raise ConfigError(f"merge: {p} does not exist")
        header, _ = _read(p)
        if header is None:
            raise ConfigError(f"merge: {p} has no plan header (an empty shard, or written by an older fti)")
        if first is None:
            first = (p, header)
        elif header != first[1]:
            raise ConfigError(f"merge: {p} and {first[0]} are shards of different plans (controller, suite or seeds)")
    plan = Plan.from_json(first[1], str(first[0]))
    results_check.check_plan_suite(plan, f"{first[0]}: line 1")  # a shipped suite's name holds its scenarios
    return plan


def merged_runner(paths):
    """A job runner for :func:`fti.evaluation.evaluate` that returns the records of finished shards instead of
    playing them; every job of the plan must be there once (traces ``None`` unless every episode kept one)."""
    paths = [Path(p) for p in paths]
    for p in paths:
        if not p.is_file():
            raise ConfigError(f"merge: {p} does not exist")

    def runner(jobs, **_ignored) -> list[dict]:
        entries: dict[int, tuple[Path, dict]] = {}
        for p in paths:
            for j, entry in _read(p)[1].items():
                if j in entries and entries[j][1]["record"] != entry["record"]:
                    raise ConfigError(f"merge: job {j} is in {entries[j][0]} and {p} with different results")
                entries[j] = (p, entry)
        missing = [j for j in range(len(jobs)) if j not in entries]
        if missing:
            raise ConfigError(f"merge: {len(missing)} of {len(jobs)} episodes missing (jobs {missing[:10]}...); "
                              "run their shards (again) first")
        extra = sorted(set(entries) - set(range(len(jobs))))
        if extra:
            raise ConfigError(f"merge: jobs {extra[:10]} are not in this plan (another suite or seeds?)")
        records = []
        f_d_rms: dict[str, float] = {}  # RMS(f_d) of each scenario of the plan, the score's normaliser
        for j in range(len(jobs)):
            p, entry = entries[j]
            if entry["key"] != _key(jobs[j]):
                raise ConfigError(f"merge: {p} job {j} is {entry['key']}, not this plan's {_key(jobs[j])}")
            cfg = jobs[j][1]
            if cfg["name"] not in f_d_rms:
                f_d_rms[cfg["name"]] = reference_rms_n(Scenario.from_config(cfg))
            # the score is recomputed from the record's force_rmse (an edited score is refused)
            results_check.check_record_score(entry["record"], f_d_rms[cfg["name"]], f"{p}: job {j}: record")
            rec = dict(entry["record"])
            npz = _trace_dir(p) / f"{j}.npz"
            rec["trace"] = dict(np.load(npz)) if npz.is_file() else None
            records.append(rec)
        return records

    return runner
