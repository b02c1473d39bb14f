"""fti.batched_rollout.run_episodes: N episodes on the batched plant give fti.rollout.run_episode's traces."""

import gymnasium as gym
import numpy as np
import pytest
import yaml

import fti_env  # noqa: F401
from baselines.jung_hsia_bonitz import JungHsiaBonitz, JungHsiaBonitzGains
from baselines.registry import make_controller
from fti.batched_rollout import run_episodes
from fti.rollout import run_episode
from fti_env.validation import ConfigError
from conftest import short_scenario


def _make(spec: str):
    if spec == "jhb_euler":
        return JungHsiaBonitz(JungHsiaBonitzGains(discretization="euler"))
    return make_controller(spec)


def test_batched_traces_equal_per_episode_traces():
    scenarios = [short_scenario("paper/fig9", 0.5), short_scenario("paper/fig8", 0.3, wall={
        "x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [2.0e4, 1.0e4], "switch_times_s": [0.15]}}),
                 short_scenario("paper/fig6", 0.4, sensor={"noise_std_n": 0.5, "lowpass_hz": 200.0}),
                 short_scenario("paper/fig6", 0.4), short_scenario("paper/fig9", 0.45),
                 short_scenario("paper/fig6", 0.35)]
    # batched laws (two lee_buss:tuned in one, the paper gains, which diverge, in another) and, without one,
    # a controller acting one object per episode (an Euler-discretised Jung-Hsia-Bonitz: no batched form)
    specs = ["lee_buss:tuned", "seraji_colbaugh:tuned", "lee_buss:tuned", "lee_buss:paper", "admittance_pi:tuned",
             "jhb_euler"]
    seeds = [0, 1, 2, 3, 4, 5]
    calls = []
    batched = run_episodes([_make(s) for s in specs], scenarios, seeds, progress=calls.append)
    # the progress calls: episodes done in fractions, never negative, summing to the batch
    assert len(calls) > 2 and min(calls) >= 0.0 and sum(calls) == pytest.approx(len(specs), abs=1e-9)
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    ended_early = 0
    for spec, sc, seed, got in zip(specs, scenarios, seeds, batched):
        ref = run_episode(env, _make(spec), seed=seed, scenario=sc)
        assert got.termination_reason == ref.termination_reason
        ended_early += ref.termination_reason is not None
        assert got.reward == ref.reward and got.scenario == ref.scenario and got.spec == ref.spec
        assert got.signals.keys() == ref.signals.keys()
        for key, v in ref.signals.items():
            assert np.array_equal(got.signals[key], v, equal_nan=True), key
    assert ended_early >= 1  # one episode ends early while the others run on


def test_bad_input():
    with pytest.raises(ConfigError, match="as many"):
        run_episodes([make_controller("lee_buss:tuned")], [], [0])


@pytest.mark.parametrize("cpus", ["threads", "processes"])
def test_run_jobs_batched_backend_gives_the_pool_records(cpus, monkeypatch):
    import fti.evaluation
    from fti.evaluation import run_jobs

    monkeypatch.setattr(fti.evaluation, "BATCHED_CPUS", cpus)  # how the two CPUs below are used

    fast = short_scenario("paper/fig6", 0.3, control_hz=250).to_config()  # another rate: its own batch
    jobs = [("lee_buss:tuned", short_scenario("paper/fig9", 0.4).to_config(), 0), ("seraji_colbaugh:tuned", fast, 1),
            ("lee_buss:tuned", short_scenario("paper/fig6", 0.35).to_config(), 2)]
    pool = run_jobs(jobs)
    batched = run_jobs(jobs, backend="batched", batch_size=2, workers=2)
    for a, b in zip(pool, batched):
        trace_a, trace_b = a.pop("trace"), b.pop("trace")
        assert a == b
        assert all(np.array_equal(trace_a[k], trace_b[k], equal_nan=True) for k in trace_a)
    with pytest.raises(ConfigError, match="backend"):
        run_jobs(jobs, backend="ray")


def test_processes_report_episodes_done_as_they_go(monkeypatch):
    """With the jobs dealt to processes, the progress bar moves while they run (each process's batch
    reports every 100 steps), and ends at the number of episodes."""
    import fti.evaluation

    monkeypatch.setattr(fti.evaluation, "BATCHED_CPUS", "processes")
    jobs = [("lee_buss:tuned", short_scenario("paper/fig6", 1.0).to_config(), seed) for seed in range(4)]
    calls = []

    class Bar:
        update = staticmethod(calls.append)

    records = fti.evaluation._run_batched_on(jobs, 1024, Bar(), 2)
    assert [r["seed"] for r in records] == [0, 1, 2, 3]
    assert sum(calls) == pytest.approx(len(jobs), abs=1e-9) and min(calls) >= 0
    assert len([c for c in calls if c > 0]) > 2  # more than one update per process: reported on the way


def test_several_controllers_in_one_batch_give_each_its_own_results(tmp_path):
    """``fti eval A B --backend batched --out-dir D``: each controller's results file is the one ``fti eval A
    --backend pool`` writes (but for when it ran), its traces the same arrays."""
    from fti.cli import main
    from fti.evaluation import load_traces
    from fti.leaderboard import read_results

    paths = []
    for name, sc in (("a", short_scenario("paper/fig9", 0.4)), ("b", short_scenario("paper/fig6", 0.3, sensor={
            "noise_std_n": 0.5, "lowpass_hz": 200.0}))):
        path = tmp_path / f"{name}.yaml"
        path.write_text(yaml.safe_dump(sc.to_config()))
        paths.append(str(path))
    specs = ["lee_buss:tuned", "admittance_pi:tuned", "seraji_colbaugh:tuned", "policy:ppo"]  # a policy: batched
    scen = ["--scenario", *paths, "--seeds", "0", "1", "--quiet"]
    assert main(["eval", *specs, *scen, "--backend", "batched", "--out-dir", str(tmp_path / "batched")]) == 0
    for spec in specs:
        ref_path = tmp_path / f"{spec}.json"
        assert main(["eval", spec, *scen, "--backend", "pool", "--out", str(ref_path)]) == 0
        got_path = tmp_path / "batched" / f"{spec.replace(':', '-')}.json"
        ref, got = read_results(ref_path), read_results(got_path)
        assert got.pop("run_with") == specs
        for key in ("created_utc", "wall_time_s", "workers", "machine", "_path"):
            ref.pop(key), got.pop(key)
        assert got == ref
        for a, b in zip(load_traces(ref_path), load_traces(got_path)):
            assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)
    assert main(["eval", "lee_buss:tuned", "lee_buss:tuned", *scen]) == 2  # each controller once
    assert main(["eval", *specs, *scen, "--out", str(tmp_path / "x.json")]) == 2  # one file per controller


def _method_folder(tmp_path, name: str, seeds: dict[str, str]):
    """A method's folder of training runs: ``seed<k>/`` copies of shipped runs (k -> the run copied)."""
    import shutil
    from pathlib import Path

    trained = Path(__file__).resolve().parents[1] / "agents" / "trained"
    folder = tmp_path / name
    for k, run in seeds.items():
        shutil.copytree(trained / run, folder / f"seed{k}")
    return folder


def test_methods_in_one_batch_give_each_the_results_of_its_own_eval(tmp_path):
    """``fti eval C --methods M1 M2 --backend batched --out-dir D``: each method's ``method-<name>.json`` is
    the file ``fti eval --policy M/seed* --method <name> --backend pool`` writes (but for when it ran), its
    runs in the order of k (seed2 before seed10, not as text sorts them)."""
    from fti.cli import main
    from fti.evaluation import load_traces
    from fti.leaderboard import read_results

    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(short_scenario("paper/fig6", 0.3, sensor={
        "noise_std_n": 0.5, "lowpass_hz": 200.0}).to_config()))
    scen = ["--scenario", str(path), "--seeds", "0", "1", "--quiet"]
    gain = _method_folder(tmp_path, "gains", {"10": "gain_v1/seed1", "2": "gain_v1/seed3"})
    resid = _method_folder(tmp_path, "resid", {"0": "residual_v1/seed0", "1": "residual_v1/seed4"})
    assert main(["eval", "lee_buss:tuned", *scen, "--methods", str(gain), str(resid), "--backend", "batched",
                 "--out-dir", str(tmp_path / "batched")]) == 0
    for folder, order in ((gain, ["seed2", "seed10"]), (resid, ["seed0", "seed1"])):
        runs = [str(folder / s) for s in order]
        ref_path = tmp_path / f"{folder.name}.json"
        assert main(["eval", "--policy", *runs, "--method", folder.name, *scen, "--backend", "pool",
                     "--out", str(ref_path)]) == 0
        ref, got = read_results(ref_path), read_results(tmp_path / "batched" / f"method-{folder.name}.json")
        assert got["runs"] == [f"policy:{r}" for r in runs] and got["kind"] == "method"
        assert got.pop("run_with") == ["lee_buss:tuned", "gains", "resid"]
        for key in ("created_utc", "wall_time_s", "workers", "machine", "_path"):
            ref.pop(key), got.pop(key)
        assert got == ref
        for a, b in zip(load_traces(ref_path), load_traces(tmp_path / "batched" / f"method-{folder.name}.json")):
            assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)


def test_bad_methods_are_refused_before_any_work(tmp_path, capsys, monkeypatch):
    import re

    from fti.cli import main

    def work(*args, **kwargs):
        raise AssertionError("evaluated before the bad --methods was refused")

    monkeypatch.setattr("fti.evaluation.evaluate_each", work)
    two = {"0": "gain_v1/seed0", "1": "gain_v1/seed1"}
    one = _method_folder(tmp_path, "one", {"0": "gain_v1/seed0"})
    good = _method_folder(tmp_path, "good", two)
    same_a, same_b = _method_folder(tmp_path / "a", "same", two), _method_folder(tmp_path / "b", "same", two)
    empty = _method_folder(tmp_path, "empty", two)
    (empty / "seed1" / "model.zip").unlink()
    out = ["--suite", "paper", "--quiet", "--out-dir", str(tmp_path / "out")]
    for argv, match in (
            (["--methods", str(tmp_path / "none")], r"--methods: '.*none' is neither a shipped method .* nor a folder"),
            (["--methods", str(one)], r"--methods: '.*one' holds 1 training run folders seed<k>/; a method is two"),
            (["--methods", str(empty)], r"--methods: \['.*empty/seed1'\] hold no model.zip"),
            (["--methods", str(same_a), str(same_b)], r"--methods: a method is named by its folder; \['same'\] named"),
            (["--methods", str(good), "--method", "x"], r"without \['--method'\]"),
            (["--policy", "ppo", "--methods", str(good)], r"without \['--policy'\]"),
    ):
        assert main(["eval", *argv, *out]) == 2, argv
        err = capsys.readouterr().err.strip()
        assert "\n" not in err and re.search(match, err), (argv, err)
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())
