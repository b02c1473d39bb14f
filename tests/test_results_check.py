"""fti.results_check: results files and shard records are verified when read; each bad case is refused with
a ConfigError (the CLI exits 2) that names the file, the field and the value, and nothing else is raised."""

import copy
import functools
import json
import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from jsonschema import Draft202012Validator

from conftest import shard_suite
from fti import results_check
from fti.cli import main
from fti.evaluation import evaluate, summarize, write_results
from fti.leaderboard import read_results
from fti.metrics import METRIC_NAMES
from fti.score import FLOOR_SCORE
from fti.suites import Suite, load_suite, suite_hash
from fti.sweep import Plan, merged_runner, read_plan
from fti_env.validation import ConfigError

ROOT = Path(__file__).resolve().parents[1]


# ---------------------------------------------------------------- real files, made once per session


@pytest.fixture(scope="session")
def paper_file(tmp_path_factory) -> Path:
    """``fti eval lee_buss:tuned --suite paper``: a shipped suite, so every check applies."""
    path = tmp_path_factory.mktemp("paper") / "lb.json"
    assert main(["eval", "lee_buss:tuned", "--suite", "paper", "--quiet", "--no-traces", "--out", str(path)]) == 0
    return path


@pytest.fixture(scope="session")
def method_file(tmp_path_factory) -> Path:
    """A method of two runs on the paper suite, one of them failing (the paper's gains diverge at 2 ms)."""
    path = tmp_path_factory.mktemp("method") / "two.json"
    res, _ = evaluate(["lee_buss:tuned", "lee_buss:paper"], load_suite("paper"), progress=False, label="two-laws")
    write_results(res, None, path)
    return path


# custom_file (a suite not shipped) and shard_file (a shard of shard_suite()) are session fixtures of
# tests/conftest.py, shared with the CLI tests of bad results


def _load(path: Path) -> dict:
    return json.loads(path.read_text())


def _refused(data: dict, *match: str) -> str:
    """check_results of ``data`` raises a ConfigError whose message holds every ``match``; the message."""
    with pytest.raises(ConfigError) as err:
        results_check.check_results(data, "r.json")
    for m in match:
        assert m in str(err.value), str(err.value)
    return str(err.value)


# ---------------------------------------------------------------- valid files pass unchanged


def test_results_written_by_fti_eval_pass_unchanged(paper_file, method_file, custom_file):
    for path in (paper_file, method_file, custom_file):
        data = read_results(path)
        assert data.pop("_path") == str(path)
        assert data == _load(path)  # read as written, nothing changed
    method = _load(method_file)
    assert method["kind"] == "method" and any(e["metrics"]["failed"] for e in method["episodes"])


def test_the_schema_is_published_valid_and_agrees_with_the_score():
    schema = results_check.schema()
    Draft202012Validator.check_schema(schema)
    assert results_check.SCHEMA_PATH == ROOT / "fti" / "results.schema.json"
    defs = schema["$defs"]
    assert defs["score"]["minimum"] == FLOOR_SCORE and defs["score"]["maximum"] == 100
    assert tuple(defs["metrics"]["required"]) == METRIC_NAMES
    assert tuple(defs["aggregate"]["properties"]["metrics"]["required"]) == METRIC_NAMES
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "results.schema.json" in pyproject["tool"]["setuptools"]["package-data"]["fti"]
    assert any(d.startswith("jsonschema") for d in pyproject["project"]["dependencies"])


# ---------------------------------------------------------------- one test per case


def test_a_foreign_seed_is_refused(paper_file, custom_file):
    data = _load(paper_file)
    data["episodes"][3]["seed"] = 7
    _refused(data, "r.json: episodes[3].seed: 7 is not one of the file's seeds [0]")
    data = _load(custom_file)
    data["episodes"][1]["seed"] = 5
    _refused(data, "episodes[1].seed: 5")
    data = _load(paper_file)  # the seeds list edited too: then the content hash disagrees
    data["seeds"] = [7]
    for ep in data["episodes"]:
        ep["seed"] = 7
    _refused(data, f"suite_hash: {data['suite_hash']!r}, but the shipped suite 'paper' v2 run with seeds [7]")


def test_a_copied_suite_hash_is_refused(paper_file, custom_file):
    dev = load_suite("dev")
    data = _load(paper_file)  # the paper file under the dev suite's name, hash and seeds: not dev's episodes
    data.update(suite="dev", suite_hash=suite_hash(dev.scenarios, dev.seeds), seeds=list(dev.seeds))
    _refused(data, "episodes: 7 episodes, but 1 run(s) of the plan of suite 'dev' v2 with seeds [0, 1]")
    data = _load(paper_file)  # dev's hash on the paper suite
    data["suite_hash"] = suite_hash(dev.scenarios, data["seeds"])
    _refused(data, f"suite_hash: {data['suite_hash']!r}, but the shipped suite 'paper' v2", "'910693302adc830a'")
    data = _load(custom_file)  # a suite not shipped, carrying the paper suite's hash
    data["suite_hash"] = _load(paper_file)["suite_hash"]
    data["seeds"] = [0]
    _refused(data, "is the content hash of the shipped suite 'paper' v2", f"names suite {data['suite']!r}")
    data = _load(paper_file)  # the paper results renamed
    data["suite"] = "my-suite"
    _refused(data, "is the content hash of the shipped suite 'paper'")


def test_an_edited_episode_score_is_refused(paper_file, custom_file, method_file):
    data = _load(paper_file)
    rmse = data["episodes"][3]["metrics"]["force_rmse"]
    data["episodes"][3]["score"] = 95.0000001
    _refused(data, "r.json: episodes[3].score: 95.0000001, but its force_rmse", repr(rmse), "RMS(f_d) 50.0 N")
    data["aggregate"] = summarize(data["episodes"], data["runs"])  # the aggregate forged to agree
    _refused(data, "r.json: episodes[3].score: 95.0000001, but its force_rmse")
    data = _load(custom_file)  # the scenarios are not known: the aggregate gives the edit away
    data["episodes"][0]["score"] += 1.0
    _refused(data, "aggregate.score.mean")
    data = _load(method_file)  # a failed episode scores the floor
    k = next(i for i, e in enumerate(data["episodes"]) if e["metrics"]["failed"])
    data["episodes"][k]["score"] = -99.0
    _refused(data, f"episodes[{k}].score: -99.0, but a failed episode scores the floor -100.0")


def test_an_edited_mean_is_refused(paper_file):
    data = _load(paper_file)
    data["aggregate"]["score"].update(mean=99.0, ci_low=28.5, ci_high=43.6)
    true_mean = _load(paper_file)["aggregate"]["score"]["mean"]
    _refused(data, f"aggregate.score.mean: 99.0, but recomputed from the episodes it is {true_mean!r}")
    data = _load(paper_file)  # the CI alone: the seeded bootstrap is recomputed exactly
    data["aggregate"]["score"]["ci_low"] = 28.5
    _refused(data, "aggregate.score.ci_low: 28.5")
    data = _load(paper_file)  # within the stated tolerance: the same number
    data["aggregate"]["score"]["ci_high"] *= 1 + results_check.REL_TOL / 10
    results_check.check_results(data, "r.json")


def test_an_edited_headline_of_a_method_is_refused(method_file):
    for field in (("run_spread", "max"), ("run_spread", "std"), ("runs", 1, "mean"), ("runs", 0, "failure_rate"),
                  ("metrics", "peak_force", "value"), ("metrics", "settling_time", "n_missing")):
        data = _load(method_file)
        node = data["aggregate"]
        for key in field[:-1]:
            node = node[key]
        value = node[field[-1]] + (1 if isinstance(node[field[-1]], int) else 0.01)
        node[field[-1]] = value
        _refused(data, results_check.json_path(("aggregate", *field)) + f": {value!r}, but recomputed")


def test_an_infinite_number_read_from_1e999_is_refused(paper_file, tmp_path):
    text = paper_file.read_text()
    mean = repr(_load(paper_file)["aggregate"]["score"]["mean"])
    bad = tmp_path / "inf.json"
    bad.write_text(text.replace(f'"mean": {mean}', '"mean": 1e999', 1))
    with pytest.raises(ConfigError, match=r"inf\.json: aggregate\.score\.mean: not a finite number, got inf"):
        read_results(bad)
    bad.write_text(text.replace('"wall_time_s": ', '"wall_time_s": -1e999 + 0 * ', 1))  # not JSON
    with pytest.raises(ConfigError, match="not a results JSON"):
        read_results(bad)
    data = _load(paper_file)  # a field nothing else checks: the finite bound
    data["wall_time_s"] = "WALL"
    bad.write_text(json.dumps(data).replace('"WALL"', "-1e999"))
    with pytest.raises(ConfigError, match=r"wall_time_s: not a finite number, got -inf"):
        read_results(bad)


def test_a_failure_rate_of_700_percent_is_refused(paper_file):
    data = _load(paper_file)
    data["aggregate"]["score"]["failure_rate"] = 7.0
    _refused(data, "aggregate.score.failure_rate: must be <= 1, got 7.0")


def test_a_negative_count_is_refused(paper_file):
    data = _load(paper_file)
    data["n_scenarios"] = -5
    _refused(data, "r.json: n_scenarios: must be >= 1, got -5")
    data = _load(paper_file)
    data["aggregate"]["score"]["n_scenarios"] = -5
    _refused(data, "aggregate.score.n_scenarios: must be >= 1, got -5")
    data = _load(paper_file)
    data["n_scenarios"] = 6  # in range, but not what the episodes are
    _refused(data, "n_scenarios: 6, but the episodes are of 7 scenarios")


def test_an_episode_score_of_500_is_refused(paper_file):
    data = _load(paper_file)
    data["episodes"][2]["score"] = 500
    _refused(data, "episodes[2].score: must be <= 100, got 500")
    data["episodes"][2]["score"] = -100.00000000000001  # below the floor, unrounded in the message
    _refused(data, "episodes[2].score: must be >= -100, got -100.00000000000001")


def test_types_and_structure_are_the_schemas(paper_file):
    for edit, match in ((lambda d: d["episodes"][0].__setitem__("seed", 0.0),
                         "episodes[0].seed: expected integer, got 0.0"),
                        (lambda d: d["episodes"][0]["metrics"].__setitem__("failed", 0),
                         "metrics.failed: expected boolean"),
                        (lambda d: d.__setitem__("seeds", [0, 0]), "seeds: must not repeat an item"),
                        (lambda d: d["episodes"][0].__setitem__("extra", 1), "episodes[0]: Unevaluated properties"),
                        (lambda d: d["aggregate"]["score"].pop("iqm"), "'iqm' is a required property"),
                        (lambda d: d.__setitem__("suite_hash", "XYZ"), "suite_hash: must match"),
                        (lambda d: d.__setitem__("score_version", "1"), "score_version: '1', but this fti scores"),
                        (lambda d: d.__setitem__("kind", "policy"), "kind: 'policy', but runs"),
                        (lambda d: d.__setitem__("controller", "lee_buss:paper"), "controller: 'lee_buss:paper'"),
                        (lambda d: d["episodes"].append(copy.deepcopy(d["episodes"][0])), "episodes: 8 episodes"),
                        (lambda d: d["episodes"].insert(0, d["episodes"].pop(1)), "episodes[0]: run 0, scenario")):
        data = _load(paper_file)
        edit(data)
        _refused(data, match)


def test_the_plan_of_a_suite_not_shipped_is_checked_for_its_shape(custom_file):
    data = _load(custom_file)  # fig9 is deterministic (one episode), fig6 noisy (seeds 0, 1)
    assert [(e["scenario"], e["seed"]) for e in data["episodes"]] == [
        ("paper/fig9-short", 0), ("paper/fig6-short", 0), ("paper/fig6-short", 1)]
    data["episodes"][2]["seed"] = 0
    _refused(data, "scenario 'paper/fig6-short' of run 0 has seeds [0, 0]")
    data = _load(custom_file)
    data["episodes"][0]["scenario"] = "paper/fig6-short"
    _refused(data, "scenario 'paper/fig6-short' of run 0 has seeds [0, 0, 1]")


def test_deep_nesting_and_size_are_bounded_with_a_clear_error(paper_file, tmp_path, monkeypatch):
    bad = tmp_path / "deep.json"
    bad.write_text("[" * 200_000 + "]" * 200_000)  # the parser alone would raise RecursionError
    with pytest.raises(ConfigError, match=r"deep\.json: nested more than 32 levels deep"):
        read_results(bad)
    data = _load(paper_file)  # a valid file with a deep value where any value may go
    data["versions"]["numpy"] = "DEEP"
    bad.write_text(json.dumps(data).replace('"DEEP"', "[" * 40 + "]" * 40))
    with pytest.raises(ConfigError, match="nested more than 32 levels"):
        read_results(bad)
    assert main(["leaderboard", str(bad)]) == 2
    assert main(["compare", str(paper_file), str(bad)]) == 2
    assert results_check.nesting_depth('{"a": "[[[[", "b": [{"c": "\\"]]"}]}') == 3  # brackets in strings
    monkeypatch.setattr(results_check, "MAX_BYTES", 1000)
    with pytest.raises(ConfigError, match=r"lb\.json: \d+ bytes, more than the 1000 a results file may have"):
        read_results(paper_file)


def test_a_bad_file_names_file_field_and_value_and_the_cli_exits_2(paper_file, tmp_path, capsys):
    data = _load(paper_file)
    data["episodes"][3]["score"] = 95.0000001
    bad = tmp_path / "edited.json"
    bad.write_text(json.dumps(data))
    for argv in (["leaderboard", str(bad)], ["compare", str(paper_file), str(bad)],
                 ["plot", str(bad), "--out", str(tmp_path / "plots")]):
        capsys.readouterr()
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert f"{bad}: episodes[3].score: 95.0000001, but" in err and err.count("\n") == 1, err
    assert main(["leaderboard", str(paper_file)]) == 0  # the file it came from is fine


# ---------------------------------------------------------------- shards


def _shard_lines(shard_file: Path) -> list[dict]:
    return [json.loads(line) for line in shard_file.read_text().splitlines()]


def _write(path: Path, lines: list) -> Path:
    path.write_text("".join((x if isinstance(x, str) else json.dumps(x)) + "\n" for x in lines))
    return path


def test_shards_merge_as_written(shard_file, tmp_path):
    out = tmp_path / "merged.json"
    assert main(["merge", str(shard_file), "--out", str(out), "--no-traces"]) == 0
    read_results(out)  # and the merge's results verify


def test_an_edited_shard_score_is_refused_by_merge(shard_file, tmp_path, capsys):
    lines = _shard_lines(shard_file)
    score = lines[2]["record"]["score"]
    lines[2]["record"]["score"] = score - 5.9 if score - 5.9 >= FLOOR_SCORE else score + 5.9
    bad = _write(tmp_path / "edited.jsonl", lines)
    out = tmp_path / "merged.json"
    capsys.readouterr()
    assert main(["merge", str(bad), "--out", str(out), "--no-traces"]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: job 1: record.score: {lines[2]['record']['score']!r}, but its force_rmse" in err, err
    assert not out.exists()


def test_bad_shard_lines_are_refused_naming_line_field_and_value(shard_file, tmp_path):
    suite = shard_suite()
    cases = []
    lines = _shard_lines(shard_file)
    lines[1]["record"]["score"] = 500
    cases.append((lines, "line 2: record.score: must be <= 100, got 500"))
    lines = _shard_lines(shard_file)
    lines[1]["key"][2] = 1
    cases.append((lines, "line 2: key: ['lee_buss:tuned', 'paper/fig6-short', 1], but its record is of"))
    lines = _shard_lines(shard_file)
    lines[1]["record"]["termination_reason"] = "diverged"
    cases.append((lines, "line 2: record.metrics.failed: False, but the episode ended early"))
    lines = _shard_lines(shard_file)
    lines[0]["plan"]["suite"]["version"] = "1"
    cases.append((lines, "line 1: plan.suite.version: expected integer, got '1'"))
    lines = _shard_lines(shard_file)
    lines[1]["record"]["metrics"]["peak_force"] = "NAN"
    cases.append(([json.dumps(x).replace('"NAN"', "NaN") for x in lines],
                  "line 2: not JSON (non-standard JSON constant NaN)"))
    lines = _shard_lines(shard_file)
    lines[1]["record"]["metrics"]["peak_force"] = "INF"
    cases.append(([json.dumps(x).replace('"INF"', "1e999") for x in lines],
                  "line 2: record.metrics.peak_force: not a finite"))
    lines = _shard_lines(shard_file)
    cases.append(([lines[0], "[" * 100_000, *lines[1:]], "line 2: nested more than 32 levels deep"))
    lines = _shard_lines(shard_file)
    cases.append(([*lines, {**lines[1], "record": {**lines[1]["record"], "score": 1.0}}],
                   "line 5: job 0 is on an earlier line with another record"))
    for i, (lines, match) in enumerate(cases):
        bad = _write(tmp_path / f"bad{i}.jsonl", lines)
        with pytest.raises(ConfigError) as err:
            read_plan([bad])
            evaluate("lee_buss:tuned", suite, progress=False, runner=merged_runner([bad]))
        assert f"{bad}: {match}" in str(err.value), str(err.value)


def test_a_plan_naming_a_shipped_suite_must_hold_its_scenarios(tmp_path):
    paper = load_suite("paper")
    fake = Suite(name="paper", version=paper.version, scenarios=paper.scenarios[:2], seeds=paper.seeds)
    plan = Plan(runs=("lee_buss:tuned",), label=None, suite=fake, seeds=fake.seeds)
    path = _write(tmp_path / "fake.jsonl", [{"plan": plan.to_json()}])
    with pytest.raises(ConfigError,
                       match=r"fake\.jsonl: line 1: plan\.suite\.scenarios: .* but the shipped suite 'paper'"):
        read_plan([path])
    renamed = Suite(name="mine", version=1, scenarios=paper.scenarios, seeds=paper.seeds)
    path = _write(tmp_path / "renamed.jsonl",
                  [{"plan": Plan(("lee_buss:tuned",), None, renamed, renamed.seeds).to_json()}])
    with pytest.raises(ConfigError, match="is the content hash of the shipped suite 'paper'"):
        read_plan([path])
    real = _write(tmp_path / "real.jsonl", [{"plan": Plan(("lee_buss:tuned",), None, paper, paper.seeds).to_json()}])
    assert read_plan([real]).suite == paper


# ---------------------------------------------------------------- properties


def _paths(x, path=()):
    """Every path into ``x`` (the whole document excluded)."""
    out = []
    items = x.items() if isinstance(x, dict) else enumerate(x) if isinstance(x, list) else ()
    for k, v in items:
        out.append((*path, k))
        out.extend(_paths(v, (*path, k)))
    return out


def _parent(data, path):
    for k in path[:-1]:
        data = data[k]
    return data


# a change of one episode's number reaches the aggregate averaged over up to 14 episodes and is compared
# within REL_TOL of values up to 100: below this it may pass as the same number
EQUIVALENT_WITHIN = 1e-5


def _same(a, b) -> bool:
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=0, abs_tol=EQUIVALENT_WITHIN)
    return type(a) is type(b) and a == b


def _verified_content(data: dict, forged: bool = False) -> dict:
    """What the checks vouch for: the fields the schema defines but the informational ones (when and where it
    ran), a method's label, and a failed episode's termination reason (not recomputable: only an episode
    that failed may have one). Against a forger who recomputes the aggregate (``forged``), the episodes'
    metrics (and their summary) are vouched for only as far as the score recomputes them: ``failed``, and
    ``force_rmse`` of an episode scored above the floor; the rest would need the traces."""
    known = set(results_check.schema()["properties"]) - set(results_check.INFORMATIONAL)
    out = {k: copy.deepcopy(v) for k, v in data.items() if k in known}
    if out.get("kind") == "method":
        out.pop("controller", None)
    if forged and isinstance(out.get("aggregate"), dict):
        out["aggregate"].pop("metrics", None)
    for ep in out.get("episodes", []):
        if not (isinstance(ep, dict) and isinstance(ep.get("metrics"), dict)):
            continue
        m = ep["metrics"]
        if m.get("failed") is True:
            ep.pop("termination_reason", None)
        if forged:
            scored = m.get("failed") is False and ep.get("score", FLOOR_SCORE) > FLOOR_SCORE
            kept = ["failed", "force_rmse"] if scored else ["failed"]
            ep["metrics"] = {k: m[k] for k in kept if k in m}
    return out


@functools.cache
def _shipped_hashes(seeds: tuple) -> list[str]:
    return [suite_hash(load_suite(name).scenarios, seeds) for name in ("paper", "dev", "test")]


_VALUES = st.one_of(st.none(), st.booleans(), st.integers(-10**30, 10**30),
                    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=6),
                    st.lists(st.integers(0, 3), max_size=2),
                    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


def _plausible(data: dict) -> list:
    """Values a forger would try: every value of the file elsewhere, the shipped suites' hashes with the
    file's seeds, small integers."""
    pool = [_parent(data, p)[p[-1]] for p in _paths(data)]
    pool += _shipped_hashes(tuple(data["seeds"]))
    return [copy.deepcopy(v) for v in pool] + [0, 1, 2, 3, 0.0, 1.0]


def _mutate(draw, data: dict, forge: bool = False) -> dict:
    """One random change of a valid file: a value replaced (by any JSON value or a plausible one) or nudged,
    a key or item removed, added, duplicated or swapped; with ``forge``, the aggregate then recomputed from
    the changed episodes where they allow it."""
    values = st.one_of(_VALUES, st.sampled_from(_plausible(data)))
    data = copy.deepcopy(data)
    path = draw(st.sampled_from(_paths(data)))
    parent, key = _parent(data, path), path[-1]
    kind = draw(st.sampled_from(["replace", "nudge", "delete", "add", "duplicate", "swap"]))
    if kind == "nudge" and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
        parent[key] = draw(st.sampled_from([lambda x: x + 1, lambda x: -x, lambda x: x * (1 + 1e-6),
                                            lambda x: x + 1e-12, lambda x: float(x), lambda x: x * 2]))(parent[key])
    elif kind == "delete":
        del parent[key]
    elif kind == "add" and isinstance(parent, dict):
        parent[draw(st.sampled_from(["extra", "n_runs", "score", "run"]))] = draw(values)
    elif kind == "duplicate" and isinstance(parent, list):
        parent.insert(key, copy.deepcopy(parent[key]))
    elif kind == "swap" and isinstance(parent, list) and len(parent) > 1:
        other = draw(st.integers(0, len(parent) - 1))
        parent[key], parent[other] = parent[other], parent[key]
    else:
        parent[key] = draw(values)
    if forge:
        try:
            data["aggregate"] = summarize(data["episodes"], data["runs"])
        except Exception:  # episodes the summary cannot read: the aggregate stays as it was
            pass
    return data


def _check_text(text: str):
    data = results_check.loads(text, "m.json", "a results JSON")
    results_check.check_results(data, "m.json")
    return data


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_every_mutation_of_a_file_of_a_shipped_suite_is_equivalent_or_refused(paper_file, method_file, data):
    original = _load(data.draw(st.sampled_from([paper_file, method_file])))
    forge = data.draw(st.booleans())
    mutated = _mutate(data.draw, original, forge)
    try:
        _check_text(json.dumps(mutated, allow_nan=True))
    except ConfigError:
        return
    assert _same(_verified_content(mutated, forge), _verified_content(original, forge)), "a changed file verified"


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_a_mutated_file_of_any_suite_is_refused_only_with_config_error(custom_file, data):
    """The scenarios of a suite not shipped are not known, so a renamed scenario may pass; nothing raises
    another exception."""
    try:
        _check_text(json.dumps(_mutate(data.draw, _load(custom_file)), allow_nan=True))
    except ConfigError:
        pass


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_a_mangled_text_is_refused_only_with_config_error(paper_file, data):
    text = paper_file.read_text()
    at = data.draw(st.integers(0, len(text)))
    cut = data.draw(st.integers(0, 50))
    insert = data.draw(st.sampled_from(["", "[", "]", "{", "}", '"', ",", "1e999", "NaN", "-", "\\", "\x00", "é"]))
    try:
        got = _check_text(text[:at] + insert + text[at + cut:])
    except ConfigError:
        return
    assert _same(_verified_content(got), _verified_content(json.loads(text)))


_METRIC = {"force_rmse": st.floats(0, 1e6), "tracking_error": st.none() | st.floats(0, 1e6),
           "peak_force": st.none() | st.floats(-1e6, 1e6), "overshoot": st.none() | st.floats(-1e6, 1e6),
           "settling_time": st.none() | st.floats(0, 100), "contact_loss_fraction": st.floats(0, 1),
           "position_rmse": st.floats(0, 10), "safety_events": st.integers(0, 50)}


@st.composite
def _valid_results(draw) -> dict:
    """A results file of a suite not shipped with random episodes, its aggregate from fti.evaluation."""
    n_scenarios = draw(st.integers(1, 4))
    seeds = draw(st.lists(st.integers(0, 10**6), min_size=1, max_size=3, unique=True))
    runs = [f"lee_buss:run{i}" for i in range(draw(st.integers(1, 2)))]
    plan = [(f"s/{i}", seed) for i in range(n_scenarios) for seed in (seeds[:1] if draw(st.booleans()) else seeds)]
    episodes = []
    for run, spec in enumerate(runs):
        for name, seed in plan:
            failed = draw(st.booleans())
            metrics = {k: draw(s) for k, s in _METRIC.items()} | {"failed": failed}
            episodes.append({"scenario": name, "seed": seed, "controller": spec,
                             "score": FLOOR_SCORE if failed else draw(st.floats(FLOOR_SCORE, 100)), "metrics": metrics,
                             "termination_reason": draw(st.sampled_from([None, "diverged"])) if failed else None,
                             "run": run})
    return {"format": 2, "controller": runs[0] if len(runs) == 1 else "method-x",
            "kind": "controller" if len(runs) == 1 else "method", "runs": runs, "suite": "generated",
            "suite_version": 1, "suite_hash": draw(st.text("0123456789abcdef", min_size=16, max_size=16)),
            "score_version": "2", "metrics_version": "2", "seeds": seeds, "n_scenarios": n_scenarios,
            "n_episodes": len(episodes), "aggregate": summarize(episodes, runs), "episodes": episodes}


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_valid_results())
def test_a_valid_file_always_passes(results):
    got = _check_text(json.dumps(results, allow_nan=False))
    assert got == results
