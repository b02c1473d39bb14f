"""fti.sweep: shards into resumable JSONL, merged into the results of one unsharded run."""

import json

import numpy as np
import pytest

from fti.evaluation import evaluate
from fti.suites import Suite
from fti.sweep import Plan, merged_runner, parse_shard, read_plan, run_shard
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError

VOLATILE = ("wall_time_s", "created_utc", "workers", "git_commit", "machine")  # when and where it ran


def _suite():
    scs = []
    for name, dur in (("paper/fig6", 0.4), ("paper/fig9", 0.5)):
        cfg = load_scenario(name).to_config()
        cfg.update({"name": f"{name}-short", "duration_s": dur, "sensor": {"noise_std_n": 0.3, "lowpass_hz": 200.0},
                    "motion": {"length_m": 0.05, "start_s": 0.05, "end_s": dur - 0.05, "z_start_m": 0.3}})
        scs.append(Scenario.from_config(cfg))
    return Suite(name="sweep-test", version=1, scenarios=tuple(scs), seeds=(0, 1))


def _plan(spec="lee_buss:tuned", suite=None):
    suite = suite or _suite()
    return Plan(runs=(spec,), label=None, suite=suite, seeds=suite.seeds)


def test_interrupted_shards_resume_and_merge_to_the_unsharded_results(tmp_path):
    suite = _suite()
    ref, ref_traces = evaluate("lee_buss:tuned", suite, progress=False)
    plan = _plan(suite=suite)
    assert len(plan.jobs()) == 4
    a, b = tmp_path / "s0.jsonl", tmp_path / "s1.jsonl"
    assert run_shard(plan, a, "0/2") == 2
    # shard 1 interrupted during its second episode's line (a torn tail): it resumes with that one
    assert run_shard(plan, b, "1/2") == 2
    lines = b.read_text().splitlines(keepends=True)
    assert len(lines) == 3 and json.loads(lines[0]) == {"plan": plan.to_json()}  # the header, then 2 episodes
    b.write_text(lines[0] + lines[1] + lines[2][: len(lines[2]) // 2])
    assert run_shard(plan, b, "1/2") == 1
    assert run_shard(plan, a, "0/2") == 0  # nothing left
    back = read_plan([a, b])  # the plan read back from the shards alone
    assert back.jobs() == plan.jobs() and back.suite == suite
    merged, traces = evaluate(back.controller, back.suite, seeds=list(back.seeds), progress=False,
                              runner=merged_runner([a, b]))
    for key in VOLATILE:
        merged.pop(key), ref.pop(key)
    assert json.dumps(merged, sort_keys=True) == json.dumps(ref, sort_keys=True)
    for got, want in zip(traces, ref_traces):
        assert got.keys() == want.keys() and all(np.array_equal(got[k], want[k], equal_nan=True) for k in want)


def test_bad_input(tmp_path):
    for spec in ("2/2", "-1/2", "1", "a/b", "0/0"):
        with pytest.raises(ConfigError, match="--shard"):
            parse_shard(spec)
    suite = _suite()
    plan = _plan(suite=suite)
    path = tmp_path / "s.jsonl"
    run_shard(plan, path, "0/4", traces=False)
    with pytest.raises(ConfigError, match="another plan"):  # a JSONL of another plan
        run_shard(_plan("seraji_colbaugh:tuned", suite), path, "0/4")
    with pytest.raises(ConfigError, match="missing"):
        evaluate("lee_buss:tuned", suite, progress=False, runner=merged_runner([path]))
    with pytest.raises(ConfigError, match="executor"):
        run_shard(plan, path, "0/4", executor="dask")
    other = tmp_path / "other.jsonl"
    run_shard(_plan("seraji_colbaugh:tuned", suite), other, "0/4", traces=False)
    with pytest.raises(ConfigError, match="different plans"):
        read_plan([path, other])
    with pytest.raises(ConfigError, match="twice"):
        read_plan([path, path])
    with pytest.raises(ConfigError, match="does not exist"):
        read_plan([tmp_path / "nope.jsonl"])
    headless = tmp_path / "old.jsonl"  # a shard of an older fti: episode lines without the plan header
    headless.write_text("".join(path.read_text().splitlines(keepends=True)[1:]))
    with pytest.raises(ConfigError, match="plan header"):
        read_plan([headless])


def test_a_ray_address_that_does_not_answer_is_refused_before_any_episode(tmp_path, monkeypatch):
    pytest.importorskip("ray", reason="the ray extra is not installed")
    monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:1")
    with pytest.raises(ConfigError, match="does not answer"):
        run_shard(_plan(), tmp_path / "r.jsonl", "0/1", executor="ray")
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_cli_shards_and_merge(tmp_path):
    import yaml

    from fti.cli import main

    files = []
    for sc in _suite().scenarios:
        f = tmp_path / f"{sc.name.replace('/', '_')}.yaml"
        f.write_text(yaml.safe_dump(sc.to_config()))
        files.append(str(f))
    common = ["eval", "lee_buss:tuned", "--scenario", *files, "--seeds", "0", "1", "--quiet"]
    for i in range(2):
        assert main([*common, "--shard", f"{i}/2", "--jsonl", str(tmp_path / f"s{i}.jsonl"), "--no-traces"]) == 0
    out = tmp_path / "merged.json"
    assert main(["merge", str(tmp_path / "s0.jsonl"), str(tmp_path / "s1.jsonl"), "--out", str(out),
                 "--no-traces"]) == 0
    ref = tmp_path / "ref.json"
    assert main([*common, "--out", str(ref), "--no-traces"]) == 0
    a, b = json.loads(out.read_text()), json.loads(ref.read_text())
    for key in VOLATILE:
        a.pop(key), b.pop(key)
    assert a == b


@pytest.mark.slow
def test_ray_shard_merges_to_the_local_results(tmp_path):
    pytest.importorskip("ray", reason="the ray extra is not installed")
    suite = _suite()
    ref, _ = evaluate("lee_buss:tuned", suite, progress=False)
    plan = _plan(suite=suite)
    assert run_shard(plan, tmp_path / "r.jsonl", "0/1", executor="ray", workers=2) == len(plan.jobs())
    merged, _ = evaluate("lee_buss:tuned", suite, progress=False, runner=merged_runner([tmp_path / "r.jsonl"]))
    for key in VOLATILE:
        merged.pop(key), ref.pop(key)
    assert merged == ref
