"""``fti reproduce`` and ``fti validate``: re-run a sample of a results file's episodes, compare them to the
file; check a results file (or a submission folder) and, optionally, re-run a sample of it.

A results file holds, per episode, the controller spec of its run, the scenario, the seed, the score and the
metrics. :func:`reproduce` reads the file through :func:`fti.results_check.read_results` first (bounds,
schema, versions, suite hash, plan, each score and the aggregate recomputed: a file that does not hold
together is refused, exit 2, before anything is re-run), then rebuilds the evaluation's jobs with
:func:`fti.evaluation.plan_jobs` (the file's ``runs``, its suite and its seeds: the same jobs ``fti eval``
ran, in the order of the file's episodes) and plays the sampled ones with :func:`fti.evaluation.run_jobs`,
the one rollout path of ``fti eval``. Each re-run record is compared with the recorded episode: the score,
``termination_reason`` and every metric of :data:`fti.metrics.METRIC_NAMES`.

What the order means: the recomputation checks catch a file whose numbers do not add up (an edited score
against its ``force_rmse``, an aggregate that is not its episodes'), and only a re-run catches a file whose
numbers add up but are not what the controller does (an edited metric with the summary recomputed, an
edited ``force_rmse`` with its score and aggregate). ``fti validate`` is the first, ``fti reproduce`` both.

The tolerance (:data:`SCORE_ABS_TOL`, :data:`METRIC_REL_TOL`, :data:`METRIC_ABS_TOL`; the measurement is in
docs/submitting.md). With the same versions on the same machine an episode re-runs bit for bit (the env's only
randomness is its seeded sensor noise), and the report says "identical". Across machines the same versions may
differ in the last bits of a floating-point operation (numpy and libm pick SIMD code by CPU). Multiplying
every action of an episode by (1 + 1e-15 u), u uniform in [-1, 1] (a few ulp at every step), moved a metric by
at most 7e-12 relative on the ``paper`` suite (six controllers), 6e-11 on ``dev`` and 1.6e-9 on ``test``
(three controllers each), and a score by at most 8.6e-8 points (one episode at score 47; every other one below
2e-12). So float metrics are accepted within a relative 1e-6 (absolute 1e-9 for a value near 0), and scores
within 1e-4 points, the same relative 1e-6 on the 100-point scale (for a score >= 0, a force_rmse within a
relative 1e-6 moves it by at most 1e-4 points): over 600 times the largest effect measured on a metric and
over 1000 times on a score, and a thousand times below the 0.1 points at which the leaderboard shows and ties
scores. Counts (``safety_events``), ``failed``, a missing value and ``termination_reason`` must be equal. A
difference beyond that is a change of behaviour (another library version, a changed controller, an edited
file), not rounding.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fti.metrics import METRIC_NAMES
from fti_env.validation import ConfigError

#: episodes re-run by default: enough to catch an edited or unreproducible file, quick on any machine
DEFAULT_EPISODES = 5
#: scores [points] agree within this (absolute): a relative 1e-6 of the 100-point scale
SCORE_ABS_TOL = 1e-4
#: float metrics agree within this relative difference ...
METRIC_REL_TOL = 1e-6
#: ... or this absolute one (a metric whose recorded value is 0 or near it)
METRIC_ABS_TOL = 1e-9

#: exit codes of both commands
EXIT_OK, EXIT_DIFFERS, EXIT_INVALID = 0, 1, 2


def _e(x: float) -> str:
    return f"{x:.0e}".replace("e-0", "e-")  # 1e-4, not 0.0001


TOLERANCE_TEXT = (f"identical bits expected with the same versions on the same machine; accepted: scores within "
                  f"{_e(SCORE_ABS_TOL)} points, each metric within a relative {_e(METRIC_REL_TOL)} (absolute "
                  f"{_e(METRIC_ABS_TOL)} near 0), counts, failure, missing values and termination reason equal")


# ---------------------------------------------------------------- flags


def episode_count(flag: str, value, n_episodes: int, where: str) -> int:
    """``--episodes`` / ``--reproduce``: an integer in 1..``n_episodes`` or ``all`` (every episode); ``None``
    (not given): :data:`DEFAULT_EPISODES`, or every episode of a smaller file."""
    from fti import cli_args

    if value is None:
        return min(DEFAULT_EPISODES, n_episodes)
    if value == "all":
        return n_episodes
    try:
        k = int(value) if isinstance(value, str) else value
    except ValueError:
        raise ConfigError(f"{flag}: must be an integer >= 1 or 'all', got {value!r}") from None
    cli_args.positive_int(flag, k)
    if k > n_episodes:
        raise ConfigError(f"{flag}: {k}, but {where} holds {n_episodes} episodes; give at most {n_episodes}, "
                          "or 'all'")
    return k


def check_count_flag(flag: str, value) -> None:
    """The form of ``--episodes`` / ``--reproduce`` before any file is read (its bound needs the file)."""
    episode_count(flag, value, math.inf, "")


def sample_indices(n_episodes: int, k: int, seed: int) -> list[int]:
    """``k`` of the episode indices 0..n-1, drawn without replacement by ``numpy.random.default_rng(seed)``,
    in file order: the same sample for the same file, K and seed on any machine."""
    if k >= n_episodes:
        return list(range(n_episodes))
    return sorted(int(i) for i in np.random.default_rng(seed).choice(n_episodes, size=k, replace=False))


# ---------------------------------------------------------------- the suite


def suite_of(results: dict, where: str, suite_file: str | Path | None = None):
    """The suite the file was run on: the shipped suite it names, or ``suite_file`` (a suite YAML, for a file
    of another suite); its content hash with the file's seeds must be the file's."""
    from fti.suites import available_suites, load_suite, suite_hash

    if suite_file is not None:
        suite, source = load_suite(Path(suite_file)), f"--suite {suite_file}"
    elif results["suite"] in available_suites():
        suite, source = load_suite(results["suite"]), f"the shipped suite {results['suite']!r}"
    else:
        raise ConfigError(f"{where}: suite: {results['suite']!r} is not a shipped suite; give the suite file it "
                          f"was run on with --suite PATH (its content hash must be {results['suite_hash']!r})")
    content = suite_hash(suite.scenarios, results["seeds"])
    if content != results["suite_hash"]:
        raise ConfigError(f"{where}: suite_hash: {results['suite_hash']!r}, but {source} (v{suite.version}) with "
                          f"the file's seeds {results['seeds']} has content hash {content!r}: not the scenarios "
                          "the file was run on, so its episodes cannot be re-run")
    return suite


# ---------------------------------------------------------------- comparing


def _float_close(recorded: float, rerun: float) -> bool:
    return abs(rerun - recorded) <= max(METRIC_ABS_TOL, METRIC_REL_TOL * abs(recorded))


def _same(name: str, recorded, rerun) -> bool:
    """Within the tolerance: the score absolute, a float metric relative, anything else equal."""
    if recorded is None or rerun is None or isinstance(recorded, (bool, str)) or isinstance(rerun, (bool, str)):
        return recorded == rerun and type(recorded) is type(rerun)
    if name == "score":
        return abs(rerun - recorded) <= SCORE_ABS_TOL
    if isinstance(recorded, int) and isinstance(rerun, int):  # a count
        return recorded == rerun
    return _float_close(float(recorded), float(rerun))


@dataclass
class EpisodeCheck:
    """One re-run episode against its record: (recorded, re-run) per field."""

    index: int
    run: int
    controller: str
    scenario: str
    seed: int
    fields: dict[str, tuple]  # "score", "termination_reason", each metric -> (recorded, re-run)

    @property
    def identical(self) -> bool:
        return all(a == b and type(a) is type(b) for a, b in self.fields.values())

    @property
    def beyond(self) -> list[str]:
        """The fields outside the tolerance."""
        return [k for k, (a, b) in self.fields.items() if not _same(k, a, b)]


def _as_written(record: dict) -> dict:
    """A re-run record as ``fti eval`` writes it (strict JSON: numpy numbers as Python's, NaN as null)."""
    from fti.evaluation import strict_json

    return json.loads(strict_json({k: record[k] for k in ("score", "metrics", "termination_reason")}))


def compare_episode(index: int, recorded: dict, rerun: dict) -> EpisodeCheck:
    new = _as_written(rerun)
    fields = {"score": (recorded["score"], new["score"]),
              "termination_reason": (recorded["termination_reason"], new["termination_reason"])}
    for name in METRIC_NAMES:
        fields[name] = (recorded["metrics"][name], new["metrics"][name])
    return EpisodeCheck(index, recorded["run"], recorded["controller"], recorded["scenario"], recorded["seed"],
                        fields)


# ---------------------------------------------------------------- re-running


@dataclass
class Report:
    """What :func:`reproduce` found."""

    path: str
    n_episodes: int
    seed: int
    checks: list[EpisodeCheck]
    recorded_versions: dict | None
    recorded_machine: dict | None
    versions: dict = field(default_factory=dict)
    machine: dict = field(default_factory=dict)

    @property
    def differing(self) -> list[EpisodeCheck]:
        return [c for c in self.checks if c.beyond]

    @property
    def exit_code(self) -> int:
        return EXIT_DIFFERS if self.differing else EXIT_OK


def reproduce(path: str | Path, episodes=None, seed: int = 0, suite_file: str | Path | None = None,
              workers: int = 1, results: dict | None = None) -> Report:
    """Re-run ``episodes`` (a count, ``"all"``, or ``None``: the default) of the results file ``path``, drawn
    by ``seed`` (:func:`sample_indices`), and compare each with its record. ``results``: the file already read
    and verified (by ``fti validate``); otherwise it is read here, and a file that fails the checks of
    :mod:`fti.results_check` raises :class:`ConfigError` before anything runs."""
    from fti import results_check
    from fti.evaluation import plan_jobs, run_jobs
    from fti.provenance import machine, software_versions

    where = str(path)
    data = results if results is not None else results_check.read_results(path)
    eps = data["episodes"]
    k = episode_count("--episodes", episodes, len(eps), where)
    indices = sample_indices(len(eps), k, seed)
    suite = suite_of(data, where, suite_file)
    runs = data["runs"]
    label = data["controller"] if len(runs) > 1 else None
    jobs = plan_jobs(runs, suite, data["seeds"], label)[3]
    # the file's episodes are the plan in job order (checked on read); a suite given with --suite is checked here
    if len(jobs) != len(eps):
        raise ConfigError(f"{where}: episodes: {len(eps)}, but the plan of its runs on {suite.name!r} has "
                          f"{len(jobs)} jobs")
    for i in indices:
        spec, cfg, job_seed = jobs[i]
        if (spec, cfg["name"], job_seed) != (eps[i]["controller"], eps[i]["scenario"], eps[i]["seed"]):
            raise ConfigError(f"{where}: episodes[{i}]: {eps[i]['controller']!r} on {eps[i]['scenario']!r} seed "
                              f"{eps[i]['seed']}, but the plan has {spec!r} on {cfg['name']!r} seed {job_seed} there")
    records = run_jobs([jobs[i] for i in indices], workers=workers, progress=False, backend="pool")
    checks = [compare_episode(i, eps[i], rec) for i, rec in zip(indices, records)]
    return Report(path=where, n_episodes=len(eps), seed=seed, checks=checks,
                  recorded_versions=data.get("versions"), recorded_machine=data.get("machine"),
                  versions=software_versions(), machine=machine())


# ---------------------------------------------------------------- reporting


def _value(x) -> str:
    return "null" if x is None else repr(x)


def _difference(recorded, rerun) -> str:
    """``re-run - recorded`` for two numbers, else whether they are equal."""
    numbers = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (recorded, rerun))
    if numbers:
        d = rerun - recorded
        return "0" if d == 0 else f"{d:+.3g}"
    return "same" if recorded == rerun else f"{_value(recorded)} -> {_value(rerun)}"


def _versions_text(versions: dict | None) -> str:
    if not versions:
        return "not recorded"
    return ", ".join(f"{k} {v}" for k, v in versions.items())


def _machine_text(m: dict | None) -> str:
    if not m:
        return "not recorded"
    return f"{m.get('cpu_model')}, {m.get('usable_cpus')} CPUs usable, {m.get('platform')}"


def version_changes(recorded: dict | None, now: dict) -> list[str]:
    """``name recorded -> now`` for each package whose version differs (or that one side lacks)."""
    if not recorded:
        return ["the file records no versions"]
    keys = list(dict.fromkeys([*recorded, *now]))
    return [f"{k} {recorded.get(k, 'not recorded')} -> {now.get(k, 'not recorded')}" for k in keys
            if recorded.get(k) != now.get(k) and k in recorded]


def _unrecorded(recorded: dict | None, now: dict) -> str:
    """The packages of the re-run whose version the file does not record (an older fti recorded fewer)."""
    missing = [k for k in now if recorded and k not in recorded]
    return f" (not recorded in the file: {', '.join(missing)})" if missing else ""


def format_report(r: Report) -> str:
    """The per-episode report of ``fti reproduce`` and its verdict (the last line)."""
    shown = ", ".join(f"episodes[{c.index}]" for c in r.checks)
    lines = [f"{r.path}: re-ran {len(r.checks)} of {r.n_episodes} episodes (drawn with --seed {r.seed}): {shown}",
             f"recorded with: {_versions_text(r.recorded_versions)}; machine: {_machine_text(r.recorded_machine)}",
             f"re-run with:   {_versions_text(r.versions)}; machine: {_machine_text(r.machine)}",
             f"versions that differ: {', '.join(version_changes(r.recorded_versions, r.versions)) or 'none'}"
             + _unrecorded(r.recorded_versions, r.versions),
             f"tolerance: {TOLERANCE_TEXT}"]
    for c in r.checks:
        rec, new = c.fields["score"]
        state = "identical" if c.identical else ("BEYOND TOLERANCE" if c.beyond else "within tolerance")
        lines.append(f"episodes[{c.index}] run {c.run} `{c.controller}` {c.scenario} seed {c.seed}: score "
                     f"{_value(rec)} recorded, {_value(new)} re-run, difference {_difference(rec, new)}: {state}")
        parts = []
        for name, (a, b) in c.fields.items():
            if name == "score":
                continue
            text = f"{name} {_difference(a, b)}"
            if name in c.beyond:
                text += f" ({_value(a)} recorded, {_value(b)} re-run)"
            parts.append(text)
        lines.append("    differences (re-run - recorded): " + ", ".join(parts))
    lines.append(verdict(r))
    return "\n".join(lines)


def verdict(r: Report) -> str:
    """One line: reproduced (identical or within the tolerance) or which episodes and fields differ."""
    n = len(r.checks)
    if not r.differing:
        same = sum(c.identical for c in r.checks)
        how = f"{same} identical" if same == n else f"{same} identical, {n - same} within the tolerance"
        return f"{r.path}: reproduced: {n} of {n} re-run episodes within tolerance ({how})"
    bad = "; ".join(f"episodes[{c.index}] ({c.scenario} seed {c.seed}): {', '.join(c.beyond)}" for c in r.differing)
    return f"{r.path}: DIFFERS: {len(r.differing)} of {n} re-run episodes beyond tolerance: {bad}"


# ---------------------------------------------------------------- validate


def _valid_line(path: str, data: dict) -> str:
    score = data["aggregate"]["score"]
    return (f"{path}: valid: `{data['controller']}` on suite {data['suite']!r} v{data['suite_version']} (hash "
            f"{data['suite_hash']}), {data['n_episodes']} episodes, score {score['mean']:.1f}")


def validate(paths: list[str], reproduce_k=None, seed: int = 0, suite_file: str | None = None,
             workers: int = 1, out=print) -> int:
    """``fti validate``: each path, a results file or a submission folder (:mod:`fti.submissions`), checked
    (:func:`fti.results_check.read_results`; a folder's ``submission.yaml`` too) and, with ``reproduce_k``,
    that many of each file's episodes re-run (:func:`reproduce`). One line per verdict through ``out``;
    returns the worst exit code: 2 invalid, 1 a reproduction differs, 0 valid (and reproduced)."""
    from fti import results_check
    from fti.submissions import is_submission, read_submission, results_in

    if reproduce_k is not None:
        check_count_flag("--reproduce", reproduce_k)
    code = EXIT_OK
    for given in paths:
        try:
            if is_submission(given):
                sub = read_submission(given)
                out(f"{given}: valid submission {sub.name!r} by {', '.join(sub.metadata['authors'])}: "
                    f"{len(sub.results)} results file(s)")
                files = list(sub.results)
            else:  # a results file, or a folder of them
                files = results_in(given)
                if not files:
                    raise ConfigError(f"no results JSON files in {given!r}")
            checked = []
            for f in files:
                data = results_check.read_results(f)
                out(_valid_line(str(f), data))
                checked.append((f, data))
        except ConfigError as exc:
            out(f"{given}: INVALID: {exc}")
            code = EXIT_INVALID
            continue
        if reproduce_k is None:
            continue
        for f, data in checked:
            episode_count("--reproduce", reproduce_k, len(data["episodes"]), str(f))
            report = reproduce(f, reproduce_k, seed=seed, suite_file=suite_file, workers=workers, results=data)
            out(verdict(report) + ("" if not report.differing else f" (`fti reproduce {f}` for the report)"))
            code = max(code, report.exit_code)
    return code
