"""Results files and shard records, verified as they are read: nothing is ranked, paired, plotted or merged
on trust.

A results file (:func:`read_results`, used by ``fti leaderboard``, ``fti compare`` and ``fti plot``) must
pass, in order:

1. **bounds**: at most :data:`MAX_BYTES` bytes and :data:`MAX_DEPTH` levels of nesting (checked on the text,
   before the parser recurses), strict JSON (no ``NaN``/``Infinity`` literal) and every number finite (a
   literal such as ``1e999`` parses as infinity and is refused with its JSON path);
2. **the schema** ``fti/results.schema.json`` (shipped with the package, :func:`schema`): required fields,
   types, ranges (episode and headline scores within [``FLOOR_SCORE``, 100], rates within [0, 1], counts
   >= 0). An integer field takes an integer literal only (JSON Schema also counts ``1.0``; fti never
   writes one);
3. **versions**: the score and metric versions are this fti's (older results cannot be recomputed);
4. **runs**: ``kind`` follows the runs (``method`` for several, else the run's own kind), a one-run file is
   named after its run, every episode names its run's controller;
5. **the suite**: a file naming a shipped suite at its shipped version must carry the content hash of that
   suite with the file's seeds, and a hash that is a shipped suite's must come with that suite's name and
   version (a copied hash); a file of another suite (a suite file elsewhere, an older version, ``--scenario``
   runs) is checked on its own;
6. **the plan**: every episode's seed is one of the file's seeds, and the episodes are
   :func:`fti.evaluation.episode_plan` of the suite (each run in turn, each scenario with every seed, or its
   first seed alone when deterministic), in order, each once; for a suite not shipped the plan is read off
   the first run and checked for that shape; ``n_scenarios`` and ``n_episodes`` count them;
7. **each episode**: a failed episode scores the floor, one that ended early (``termination_reason``) is
   failed, and where the scenario is known (a shipped suite) its score is recomputed from its
   ``force_rmse`` and the scenario's RMS(f_d) (:func:`fti.score.episode_score`);
8. **the aggregate**: recomputed whole from the episodes (:func:`fti.evaluation.summarize`: the headline of
   :func:`fti.score.aggregate`, whose bootstrap is seeded and so deterministic, the metric summary, each
   run's headline and their spread) and compared field by field.

Numbers recomputed are compared within :data:`REL_TOL` / :data:`ABS_TOL` (:func:`math.isclose`): the same
code on the same episodes gives the same bits, and the tolerance only absorbs another platform's last bits.
A file that fails raises :class:`fti_env.validation.ConfigError` (the CLI exits 2) naming the file, the
field as a JSON path (``episodes[3].score``) and the value as ``repr`` gives it, unrounded.

A shard JSONL (:mod:`fti.sweep`) is held to the same bounds, its lines to the schema's ``shard_header`` and
``shard_line``; a line's key must be its record's; its record passes the per-episode checks and, as the
plan carries every scenario, its score is recomputed (:func:`check_record_score`); a plan naming a shipped
suite must hold its content (:func:`check_plan_suite`).
"""

from __future__ import annotations

import functools
import json
import math
import re
from pathlib import Path

from jsonschema import Draft202012Validator, validators
from jsonschema.exceptions import best_match

from fti.metrics import METRICS_VERSION
from fti.score import FLOOR_SCORE, SCORE_VERSION, episode_score
from fti_env.validation import ConfigError

SCHEMA_PATH = Path(__file__).with_name("results.schema.json")
MAX_BYTES = 256 * 2**20  # a results file of 100,000 episodes is about 50 MB
MAX_DEPTH = 32  # a results file nests 4 levels, a shard's plan header (scenario configs) about 8
REL_TOL = 1e-9
ABS_TOL = 1e-9
#: top-level fields that say when and where a file was written: typed by the schema, not recomputable
INFORMATIONAL = ("versions", "machine", "git_commit", "created_utc", "wall_time_s", "workers", "run_with")


class NotJSON(ConfigError):
    """Text that does not parse as JSON (a shard's torn last line is one)."""


# ---------------------------------------------------------------- reading


def read_text(path: str | Path, what: str) -> str:
    """The text of ``path``, refused above :data:`MAX_BYTES`; ``what`` names the kind of file in messages."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such {what} file") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror})") from None
    if size > MAX_BYTES:
        raise ConfigError(f"{path}: {size} bytes, more than the {MAX_BYTES} a {what} file may have")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a {what} JSON ({exc})") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read it ({exc.strerror})") from None


_STRING = re.compile(r'"(?:[^"\\\n]|\\.)*"')  # a JSON string on one line (it may hold brackets)
_BRACKET = re.compile(r"[\[\]{}]")


def nesting_depth(text: str, limit: int = MAX_DEPTH) -> int:
    """How deep the arrays and objects of JSON ``text`` nest, counting stops past ``limit`` (no recursion:
    a deeply nested text must not reach the parser, which would raise RecursionError)."""
    depth = deepest = 0
    for bracket in _BRACKET.findall(_STRING.sub("", text)):
        depth += 1 if bracket in "[{" else -1
        if depth > deepest:
            deepest = depth
            if deepest > limit:
                break
    return deepest


def _no_constant(name: str):
    raise ValueError(f"non-standard JSON constant {name}")


def loads(text: str, where: str, what: str = "JSON"):
    """Strict JSON: nesting bounded, no NaN/Infinity literal, every number finite. Syntax errors raise
    :class:`NotJSON`, the rest :class:`ConfigError`, each naming ``where``."""
    depth = nesting_depth(text)
    if depth > MAX_DEPTH:
        raise ConfigError(f"{where}: nested more than {MAX_DEPTH} levels deep (arrays and objects); "
                          f"not {what}")
    try:
        value = json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise NotJSON(f"{where}: not {what} ({exc})") from None
    except ValueError as exc:
        raise ConfigError(f"{where}: not {what} ({exc})") from None
    bad = _first_non_finite(value)
    if bad is not None:
        field, x = bad
        raise ConfigError(f"{where}: {json_path(field)}: {_non_finite_message(x)}")
    return value


def _first_non_finite(value):
    """(path, value) of the first non-finite float in document order, or None."""
    stack = [((), value)]
    while stack:
        path, x = stack.pop()
        if isinstance(x, float) and not math.isfinite(x):
            return path, x
        if isinstance(x, dict):
            stack.extend(reversed([((*path, k), v) for k, v in x.items()]))
        elif isinstance(x, list):
            stack.extend(reversed([((*path, i), v) for i, v in enumerate(x)]))
    return None


def _non_finite_message(x: float) -> str:
    return f"not a finite number, got {x!r} (a literal beyond +-1.8e308, such as 1e999, reads as infinity)"


def read_results(path: str | Path) -> dict:
    """A results file, read within the bounds and verified (:func:`check_results`)."""
    text = read_text(path, "results")
    data = loads(text, str(path), "a results JSON")
    check_results(data, str(path))
    return data


# ---------------------------------------------------------------- messages


def json_path(parts) -> str:
    """``("episodes", 3, "score")`` -> ``episodes[3].score``; the empty path is the top level."""
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += f"[{p}]"
        elif isinstance(p, str) and p.isidentifier():
            out += f".{p}" if out else p
        else:
            out += f"[{p!r}]"
    return out or "(the top level)"


def show(x, limit: int = 200) -> str:
    """``repr(x)``, unrounded, cut to ``limit`` characters."""
    text = repr(x)
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text)} characters)"


#: what each JSON-schema rule asks, with its value ``want``; the message adds ", got <the value>"
_RULE_MESSAGES = {
    "minimum": "must be >= {want!r}", "maximum": "must be <= {want!r}", "const": "must be {want!r}",
    "enum": "must be one of {want!r}", "pattern": "must match {want!r}", "minLength": "must not be empty",
    "minItems": "must hold at least {want} item(s)", "uniqueItems": "must not repeat an item",
}


def _schema_message(err) -> str:
    rule, want, x = err.validator, err.validator_value, err.instance
    if isinstance(x, float) and not math.isfinite(x):
        return _non_finite_message(x)
    if rule == "type":
        kinds = " or ".join(want) if isinstance(want, list) else want
        return f"expected {kinds}, got {show(x)}"
    if rule in _RULE_MESSAGES:
        return f"{_RULE_MESSAGES[rule].format(want=want)}, got {show(x)}"
    return err.message if len(err.message) <= 300 else err.message[:300] + "..."


# ---------------------------------------------------------------- the schema


@functools.cache
def schema() -> dict:
    """The published JSON Schema of results files (and, in ``$defs``, of shard lines)."""
    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


# an integer is an integer literal (JSON Schema would take 1.0, which fti never writes for a count or seed)
_TYPES = Draft202012Validator.TYPE_CHECKER.redefine(
    "integer", lambda _checker, x: isinstance(x, int) and not isinstance(x, bool))
_Validator = validators.extend(Draft202012Validator, type_checker=_TYPES)


@functools.cache
def _validator(definition: str | None):
    """The validator of the whole schema, or of one of its ``$defs``."""
    s = schema()
    if definition is not None:
        s = {"$defs": s["$defs"], "$ref": f"#/$defs/{definition}"}
    return _Validator(s)


def validate(data, definition: str | None, where: str) -> None:
    """``data`` against the schema (``definition``: one of its ``$defs``); the best error, as a message that
    names the field and the value."""
    err = best_match(_validator(definition).iter_errors(data))
    if err is not None:
        raise ConfigError(f"{where}: {json_path(err.absolute_path)}: {_schema_message(err)}")


# ---------------------------------------------------------------- results


def check_results(data, where: str) -> None:
    """Verify a parsed results file (the steps in the module docstring); ``where`` names it in messages."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: not an fti results file (not a JSON object)")
    if data.get("format") == 1 or ("score_version" in data and "suite_hash" not in data):
        raise ConfigError(f"{where}: results of score v{data.get('score_version')} (format 1, no suite hash); "
                          f"re-run `fti eval` with this version")
    missing = [k for k in schema()["required"] if k not in data]
    if missing:
        raise ConfigError(f"{where}: not an fti results file (missing {missing})")
    validate(data, None, where)
    for key, current in (("score_version", SCORE_VERSION), ("metrics_version", METRICS_VERSION)):
        if data[key] != current:
            raise ConfigError(f"{where}: {key}: {data[key]!r}, but this fti scores with version {current!r}; "
                              "re-run `fti eval` with this version")
    _check_runs(data, where)
    suite = known_suite(data["suite"], data["suite_version"], data["seeds"], data["suite_hash"], where,
                        "suite_hash")
    _check_plan(data, suite, where)
    rms = _reference_rms(suite.name) if suite is not None else {}
    for k, ep in enumerate(data["episodes"]):
        _check_record(ep, f"{where}: episodes[{k}]")
        if ep["scenario"] in rms:
            check_record_score(ep, rms[ep["scenario"]], f"{where}: episodes[{k}]")
    _check_aggregate(data, where)


def _check_runs(data: dict, where: str) -> None:
    from fti.evaluation import controller_kind

    runs = data["runs"]
    kind = "method" if len(runs) > 1 else controller_kind(runs[0])
    if data["kind"] != kind:
        raise ConfigError(f"{where}: kind: {data['kind']!r}, but runs {show(runs)} are of kind {kind!r}")
    if len(runs) == 1 and data["controller"] != runs[0]:
        raise ConfigError(f"{where}: controller: {data['controller']!r}, but a file of one run is named after "
                          f"it, {runs[0]!r}")
    if "run_with" in data and data["controller"] not in data["run_with"]:
        raise ConfigError(f"{where}: run_with: {show(data['run_with'])} does not hold its own controller "
                          f"{data['controller']!r}")
    for k, ep in enumerate(data["episodes"]):
        if ep["run"] >= len(runs):
            raise ConfigError(f"{where}: episodes[{k}].run: {ep['run']!r}, but the file has {len(runs)} run(s)")
        if ep["controller"] != runs[ep["run"]]:
            raise ConfigError(f"{where}: episodes[{k}].controller: {ep['controller']!r}, but run {ep['run']} is "
                              f"{runs[ep['run']]!r}")


def _check_plan(data: dict, suite, where: str) -> None:
    """The episodes are the plan of the suite (or of the first run when the suite is not known), per run."""
    from fti.evaluation import episode_plan

    seeds, runs, eps = data["seeds"], data["runs"], data["episodes"]
    for k, ep in enumerate(eps):
        if ep["seed"] not in seeds:
            raise ConfigError(f"{where}: episodes[{k}].seed: {ep['seed']!r} is not one of the file's seeds {seeds}")
    if suite is not None:
        plan = [(sc.name, seed) for sc, seed in episode_plan(suite, seeds)]
        source = f"the plan of suite {suite.name!r} v{suite.version} with seeds {seeds}"
    else:
        plan = _plan_of_first_run(eps, seeds, where)
        source = "the plan of the first run"
    n = len(plan)
    if len(eps) != n * len(runs):
        raise ConfigError(f"{where}: episodes: {len(eps)} episodes, but {len(runs)} run(s) of {source} "
                          f"({n} episodes each) make {n * len(runs)}")
    for k, ep in enumerate(eps):
        got, want = (ep["run"], ep["scenario"], ep["seed"]), (k // n, *plan[k % n])
        if got != want:
            raise ConfigError(f"{where}: episodes[{k}]: run {got[0]!r}, scenario {got[1]!r}, seed {got[2]!r}, "
                              f"but {source} has run {want[0]!r}, scenario {want[1]!r}, seed {want[2]!r} there")
    n_scenarios = len({name for name, _ in plan})
    if data["n_scenarios"] != n_scenarios:
        raise ConfigError(f"{where}: n_scenarios: {data['n_scenarios']!r}, but the episodes are of "
                          f"{n_scenarios} scenarios")
    if data["n_episodes"] != len(eps):
        raise ConfigError(f"{where}: n_episodes: {data['n_episodes']!r}, but the file holds {len(eps)} episodes")


def _plan_of_first_run(eps: list[dict], seeds: list[int], where: str) -> list[tuple[str, int]]:
    """Run 0's (scenario, seed) pairs, checked for the plan's shape: scenario by scenario, each with every seed
    in order or (a deterministic scenario) the first seed alone."""
    plan = [(ep["scenario"], ep["seed"]) for ep in eps if ep["run"] == 0]
    if not plan:
        raise ConfigError(f"{where}: episodes: none of run 0")
    by_scenario: dict[str, list[int]] = {}
    previous = None
    for name, seed in plan:
        if name != previous and name in by_scenario:
            raise ConfigError(f"{where}: episodes: scenario {name!r} of run 0 is not in one block "
                              "(episodes are written scenario by scenario)")
        by_scenario.setdefault(name, []).append(seed)
        previous = name
    for name, got in by_scenario.items():
        if got != list(seeds) and got != list(seeds[:1]):
            raise ConfigError(f"{where}: episodes: scenario {name!r} of run 0 has seeds {got}, not the file's seeds "
                              f"{seeds} (or, deterministic, its first seed alone)")
    return plan


def _check_record(rec: dict, where: str) -> None:
    """What one scored episode must hold together (a results episode or a shard record)."""
    m, reason = rec["metrics"], rec["termination_reason"]
    if reason is not None and not m["failed"]:
        raise ConfigError(f"{where}.metrics.failed: {m['failed']!r}, but the episode ended early "
                          f"(termination_reason {reason!r}), which fails it")
    if reason == "safety_limit" and m["safety_events"] < 1:
        raise ConfigError(f"{where}.metrics.safety_events: {m['safety_events']!r}, but the episode ended at the "
                          "safety limit, which counts one")
    if m["failed"] and rec["score"] != FLOOR_SCORE:
        raise ConfigError(f"{where}.score: {rec['score']!r}, but a failed episode scores the floor {FLOOR_SCORE!r}")


def check_record_score(rec: dict, f_d_rms_n: float, where: str) -> None:
    """The episode's score is :func:`fti.score.episode_score` of its ``force_rmse`` against RMS(f_d)."""
    m = rec["metrics"]
    want = episode_score(m["force_rmse"], f_d_rms_n, m["failed"])
    if not _close(rec["score"], want):
        raise ConfigError(f"{where}.score: {rec['score']!r}, but its force_rmse {m['force_rmse']!r} N against the "
                          f"scenario's RMS(f_d) {f_d_rms_n!r} N scores {want!r}")


def _check_aggregate(data: dict, where: str) -> None:
    from fti.evaluation import summarize

    _compare(data["aggregate"], summarize(data["episodes"], data["runs"]), ("aggregate",), where)


def _close(got, want) -> bool:
    if got is None or want is None or isinstance(got, bool) or isinstance(want, bool):
        return got is want
    if isinstance(got, int) and isinstance(want, int):
        return got == want
    if isinstance(got, (int, float)) and isinstance(want, (int, float)):
        try:
            return math.isclose(got, want, rel_tol=REL_TOL, abs_tol=ABS_TOL)
        except OverflowError:  # an integer beyond any float
            return False
    return got == want


def _compare(got, want, path: tuple, where: str) -> None:
    """``got`` (read) equals ``want`` (recomputed from the episodes): same keys and lengths, numbers close."""
    if isinstance(want, dict) and isinstance(got, dict):
        for key in got:
            if key not in want:
                raise ConfigError(f"{where}: {json_path((*path, key))}: not a field of the aggregate fti writes")
        for key, value in want.items():
            if key not in got:
                raise ConfigError(f"{where}: {json_path(path)}: missing {key!r}")
            _compare(got[key], value, (*path, key), where)
    elif isinstance(want, list) and isinstance(got, list):
        if len(got) != len(want):
            raise ConfigError(f"{where}: {json_path(path)}: {len(got)} items, but the episodes give {len(want)}")
        for i, (g, w) in enumerate(zip(got, want)):
            _compare(g, w, (*path, i), where)
    elif not _close(got, want):
        raise ConfigError(f"{where}: {json_path(path)}: {show(got)}, but recomputed from the episodes it is "
                          f"{show(want)}")


# ---------------------------------------------------------------- suites


@functools.cache
def _shipped(name: str):
    from fti.suites import load_suite

    return load_suite(name)


@functools.cache
def _reference_rms(name: str) -> dict[str, float]:
    """{scenario: RMS(f_d) in N} of a shipped suite (the score's normaliser)."""
    from fti.score import reference_rms_n

    return {sc.name: reference_rms_n(sc) for sc in _shipped(name).scenarios}


def known_suite(name: str, version: int, seeds, content_hash: str, where: str, field: str):
    """The shipped suite a file was run on, or None for another suite.

    A file naming a shipped suite at its shipped version must carry its content hash with ``seeds``; a hash
    that is a shipped suite's (with ``seeds``) must come with that suite's name and version."""
    from fti.suites import available_suites, suite_hash

    shipped = available_suites()
    if name in shipped and version == _shipped(name).version:
        suite = _shipped(name)
        expected = suite_hash(suite.scenarios, seeds)
        if content_hash != expected:
            raise ConfigError(f"{where}: {field}: {content_hash!r}, but the shipped suite {name!r} v{version} run "
                              f"with seeds {list(seeds)} has content hash {expected!r} (another suite under its "
                              "name, a copied hash or an edited file; re-run `fti eval` on the suite)")
        return suite
    for other in shipped:
        suite = _shipped(other)
        if suite_hash(suite.scenarios, seeds) == content_hash:
            raise ConfigError(f"{where}: {field}: {content_hash!r} is the content hash of the shipped suite "
                              f"{other!r} v{suite.version} with seeds {list(seeds)}, but the file names suite "
                              f"{name!r} v{version}")
    return None


# ---------------------------------------------------------------- shards


def check_shard_header(entry, where: str) -> None:
    """A shard's first line: ``{"plan": ...}`` as :meth:`fti.sweep.Plan.to_json` writes it."""
    validate(entry, "shard_header", where)


def check_shard_line(entry, where: str) -> None:
    """A shard's episode line: its schema, its key is its record's (controller, scenario, seed), and the
    record holds together (:func:`_check_record`)."""
    validate(entry, "shard_line", where)
    rec = entry["record"]
    own = [rec["controller"], rec["scenario"], rec["seed"]]
    if entry["key"] != own:
        raise ConfigError(f"{where}: key: {show(entry['key'])}, but its record is of {show(own)}")
    _check_record(rec, f"{where}: record")


def check_plan_suite(plan, where: str) -> None:
    """A plan naming a shipped suite at its version holds that suite's scenarios, and a plan holding a
    shipped suite's scenarios names it (:func:`known_suite` of the results the merge would write)."""
    from fti.suites import suite_hash

    s = plan.suite
    known_suite(s.name, s.version, plan.seeds, suite_hash(s.scenarios, plan.seeds), where,
                "plan.suite.scenarios")
