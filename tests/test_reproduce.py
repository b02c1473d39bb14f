"""``fti reproduce`` and ``fti validate`` (fti/reproduce.py), and submissions (fti/submissions.py).

A fresh results file re-runs identically; an edited file is refused by the checks when its numbers do not add
up (exit 2) and reported as a difference by the re-run when they do (exit 1); the example submission
validates and is ranked by ``fti leaderboard`` and ``make leaderboard``.
"""

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from fti import results_check
from fti.cli import main
from fti.evaluation import summarize
from fti.reproduce import SCORE_ABS_TOL, _same, sample_indices
from fti.score import episode_score, reference_rms_n
from fti_env.scenario_catalog import load_scenario

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "submissions" / "seraji_colbaugh-default"


@pytest.fixture(scope="module")
def paper_file(tmp_path_factory):
    """A fresh ``fti eval lee_buss:tuned --suite paper`` (7 episodes, each scenario deterministic)."""
    path = tmp_path_factory.mktemp("reproduce") / "lb.json"
    assert main(["eval", "lee_buss:tuned", "--suite", "paper", "--quiet", "--no-traces", "--out", str(path)]) == 0
    return path


def _edited(src: Path, dst: Path, edit, recompute: bool) -> Path:
    """``src`` with ``edit(data)`` applied; ``recompute``: its aggregate recomputed from the edited episodes, so
    the file adds up and passes every check that reads the file alone."""
    data = json.loads(src.read_text())
    edit(data)
    if recompute:
        data["aggregate"] = summarize(data["episodes"], data["runs"])
    dst.write_text(json.dumps(data))
    return dst


def _first_sampled() -> int:
    """The episode ``--episodes 1 --seed 0`` re-runs in a file of 7."""
    return sample_indices(7, 1, 0)[0]


def test_a_fresh_results_file_reproduces_identically(paper_file, capsys):
    assert main(["reproduce", str(paper_file), "--episodes", "2"]) == 0
    out = capsys.readouterr().out
    chosen = sample_indices(7, 2, 0)
    assert f"re-ran 2 of 7 episodes (drawn with --seed 0): episodes[{chosen[0]}], episodes[{chosen[1]}]" in out
    assert out.count(" re-run, difference 0: identical") == 2
    assert "versions that differ: none" in out
    assert "recorded with: python" in out and "re-run with:   python" in out
    assert out.strip().splitlines()[-1].endswith("reproduced: 2 of 2 re-run episodes within tolerance (2 identical)")


def test_the_sample_is_reproducible_and_all_means_every_episode():
    assert sample_indices(36, 5, 3) == sample_indices(36, 5, 3)
    assert sample_indices(36, 5, 3) != sample_indices(36, 5, 4)
    assert sample_indices(7, 7, 0) == list(range(7))
    picked = sample_indices(100, 10, 0)
    assert picked == sorted(set(picked)) and len(picked) == 10


def test_an_edited_metric_that_adds_up_is_reported_as_a_difference(paper_file, tmp_path, capsys):
    k = _first_sampled()

    def edit(data):
        data["episodes"][k]["metrics"]["peak_force"] += 1.0

    forged = _edited(paper_file, tmp_path / "forged.json", edit, recompute=True)
    results_check.read_results(forged)  # the file alone cannot tell: only force_rmse and failed are checkable
    assert main(["reproduce", str(forged), "--episodes", "1"]) == 1
    out = capsys.readouterr().out
    assert "difference 0: BEYOND TOLERANCE" in out  # the score is the same, a metric is not
    assert "peak_force -1 (" in out  # re-run - recorded, with both values unrounded
    assert out.strip().splitlines()[-1].endswith(f"DIFFERS: 1 of 1 re-run episodes beyond tolerance: episodes[{k}] "
                                                 f"({json.loads(paper_file.read_text())['episodes'][k]['scenario']} "
                                                 "seed 0): peak_force")


def test_an_edited_score_is_refused_first_and_a_consistent_one_is_a_difference(paper_file, tmp_path, capsys):
    k = _first_sampled()

    def bump_score(data):
        data["episodes"][k]["score"] += 0.5

    # the score alone edited: the checks refuse the file before anything is re-run
    naive = _edited(paper_file, tmp_path / "naive.json", bump_score, recompute=True)
    assert main(["reproduce", str(naive), "--episodes", "1"]) == 2
    err = capsys.readouterr().err
    assert f"fti reproduce: error: {naive}: episodes[{k}].score:" in err and "scores" in err

    # force_rmse, score and aggregate edited together: the file adds up, the re-run tells
    def bump_rmse(data):
        ep = data["episodes"][k]
        ep["metrics"]["force_rmse"] *= 0.9
        rms = reference_rms_n(load_scenario(ep["scenario"]))
        ep["score"] = episode_score(ep["metrics"]["force_rmse"], rms, ep["metrics"]["failed"])

    forged = _edited(paper_file, tmp_path / "forged.json", bump_rmse, recompute=True)
    results_check.read_results(forged)
    assert main(["reproduce", str(forged), "--episodes", "1"]) == 1
    out = capsys.readouterr().out
    assert "BEYOND TOLERANCE" in out
    assert out.strip().splitlines()[-1].endswith("score, force_rmse")


def test_a_difference_within_the_tolerance_passes_but_is_not_identical(paper_file, tmp_path, capsys):
    k = _first_sampled()

    def nudge(data):
        data["episodes"][k]["metrics"]["peak_force"] *= 1 + 1e-9

    forged = _edited(paper_file, tmp_path / "nudged.json", nudge, recompute=True)
    assert main(["reproduce", str(forged), "--episodes", "1"]) == 0
    out = capsys.readouterr().out
    assert "re-run, difference 0: within tolerance" in out and "difference 0: identical" not in out
    assert out.strip().splitlines()[-1].endswith("(0 identical, 1 within the tolerance)")


def test_the_tolerance_bounds():
    assert _same("score", 90.0, 90.0 + 0.9 * SCORE_ABS_TOL)
    assert not _same("score", 90.0, 90.0 + 1.1 * SCORE_ABS_TOL)
    assert _same("peak_force", 50.0, 50.0 * (1 + 0.9e-6)) and not _same("peak_force", 50.0, 50.0 * (1 + 1.1e-6))
    assert _same("overshoot", 0.0, 0.9e-9) and not _same("overshoot", 0.0, 1.1e-9)
    assert not _same("safety_events", 1, 2) and not _same("failed", False, True)
    assert not _same("settling_time", None, 1.5) and _same("settling_time", None, None)
    assert not _same("termination_reason", None, "safety_limit")


@pytest.mark.parametrize("value, why", [("0", "must be an integer >= 1, got 0"),
                                        ("-1", "must be an integer >= 1, got -1"),
                                        ("8", "8, but"), ("x", "must be an integer >= 1 or 'all', got 'x'"),
                                        ("1.5", "must be an integer >= 1 or 'all', got '1.5'")])
def test_episodes_out_of_bounds_is_refused_naming_the_flag(paper_file, capsys, value, why):
    assert main(["reproduce", str(paper_file), "--episodes", value]) == 2
    err = capsys.readouterr().err
    assert f"fti reproduce: error: --episodes: {why}" in err
    if value == "8":
        assert "holds 7 episodes; give at most 7, or 'all'" in err


def test_bad_flags_of_validate_and_reproduce(paper_file, capsys):
    assert main(["validate", str(paper_file), "--reproduce", "0"]) == 2
    assert "fti validate: error: --reproduce: must be an integer >= 1, got 0" in capsys.readouterr().err
    assert main(["validate", str(paper_file), "--reproduce", "9"]) == 2
    assert "--reproduce: 9, but" in capsys.readouterr().err
    assert main(["reproduce", str(paper_file), "--seed", "-1"]) == 2
    assert "--seed: must be an integer >= 0, got -1" in capsys.readouterr().err
    assert main(["reproduce", str(paper_file.with_name("missing.json"))]) == 2
    assert "no such results file" in capsys.readouterr().err


def test_validate_exit_codes(paper_file, tmp_path, capsys):
    k = _first_sampled()
    assert main(["validate", str(paper_file)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"{paper_file}: valid: `lee_buss:tuned` on suite 'paper' v")

    def bump_score(data):
        data["episodes"][k]["score"] += 0.5

    naive = _edited(paper_file, tmp_path / "naive.json", bump_score, recompute=True)
    assert main(["validate", str(naive), str(paper_file)]) == 2  # every path gets its verdict
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith(f"{naive}: INVALID: {naive}: episodes[{k}].score:")
    assert lines[1].startswith(f"{paper_file}: valid:")

    def bump_peak(data):
        data["episodes"][k]["metrics"]["peak_force"] += 1.0

    forged = _edited(paper_file, tmp_path / "forged.json", bump_peak, recompute=True)
    assert main(["validate", str(forged)]) == 0  # the checks read the file alone
    capsys.readouterr()
    assert main(["validate", str(forged), "--reproduce", "1"]) == 1
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith(f"{forged}: valid:")
    assert "DIFFERS: 1 of 1 re-run episodes beyond tolerance" in lines[1] and f"`fti reproduce {forged}`" in lines[1]


def test_a_suite_that_is_not_shipped_needs_its_suite_file(custom_file, tmp_path, capsys):
    assert main(["reproduce", str(custom_file), "--episodes", "1"]) == 2
    assert "is not a shipped suite; give the suite file it was run on with --suite PATH" in capsys.readouterr().err
    scenarios = sorted(str(p) for p in custom_file.parent.glob("*.yaml"))  # a.yaml, b.yaml: the order run
    suite = tmp_path / "suite.yaml"
    suite.write_text(json.dumps({"name": "custom", "version": 1, "seeds": [0], "scenarios": scenarios}))
    assert main(["reproduce", str(custom_file), "--episodes", "all", "--suite", str(suite)]) == 0
    assert "reproduced: 3 of 3 re-run episodes within tolerance (3 identical)" in capsys.readouterr().out
    other = tmp_path / "other.yaml"
    other.write_text(json.dumps({"name": "custom", "version": 1, "seeds": [0], "scenarios": scenarios[:1]}))
    assert main(["reproduce", str(custom_file), "--suite", str(other)]) == 2  # the default: 5, or all 3 here
    assert "has content hash" in capsys.readouterr().err


# ---------------------------------------------------------------- submissions


def test_the_example_submission_validates_and_is_ranked(capsys):
    assert main(["validate", str(EXAMPLE)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0] == f"{EXAMPLE}: valid submission 'seraji_colbaugh-default' by fti maintainers: 1 results file(s)"
    assert lines[1].startswith(f"{EXAMPLE / 'paper.json'}: valid: `seraji_colbaugh:default` on suite 'paper'")
    assert main(["leaderboard", str(EXAMPLE)]) == 0
    assert "| `seraji_colbaugh:default` |" in capsys.readouterr().out
    assert main(["leaderboard", str(EXAMPLE), "--format", "csv"]) == 0
    assert "seraji_colbaugh:default" in capsys.readouterr().out


def test_the_example_submission_reproduces(capsys):
    assert main(["validate", str(EXAMPLE), "--reproduce", "1"]) == 0
    assert "reproduced: 1 of 1 re-run episodes within tolerance" in capsys.readouterr().out


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_make_leaderboard_ranks_every_submission():
    out = subprocess.run(["make", "-n", "leaderboard"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    boards = [line for line in out.splitlines() if " leaderboard " in line and "--out LEADERBOARD" in line]
    assert len(boards) == 2  # LEADERBOARD.md and LEADERBOARD.html
    for line in boards:
        assert "submissions/seraji_colbaugh-default/" in line.split()


def _copy_example(tmp_path: Path) -> Path:
    folder = tmp_path / "seraji_colbaugh-default"
    shutil.copytree(EXAMPLE, folder)
    return folder


@pytest.mark.parametrize("change, message", [
    (lambda m: m.pop("authors"), "missing required key(s) ['authors']"),
    (lambda m: m.update(authors=[]), "authors: expected a non-empty list of names"),
    (lambda m: m.update(name="other"), "name: 'other', but the folder is 'seraji_colbaugh-default'"),
    (lambda m: m.update(controller="lee_buss:tuned"), "controller: 'seraji_colbaugh:default', but"),
    (lambda m: m.update(results=["../paper.json"]), "expected the name of a .json file in the folder"),
    (lambda m: m.update(results=["dev.json"]), "does not exist"),
    (lambda m: m.update(budget="1e6"), "unknown key(s) ['budget']"),
])
def test_a_submission_with_bad_metadata_is_refused(tmp_path, capsys, change, message):
    import yaml

    folder = _copy_example(tmp_path)
    meta = yaml.safe_load((folder / "submission.yaml").read_text())
    change(meta)
    (folder / "submission.yaml").write_text(yaml.safe_dump(meta))
    assert main(["validate", str(folder)]) == 2
    out = capsys.readouterr().out
    assert out.startswith(f"{folder}: INVALID: ") and message in out
    assert main(["leaderboard", str(folder)]) == 2  # the leaderboard reads it at the same boundary
    assert message in capsys.readouterr().err


def test_a_submission_ranks_only_the_files_it_lists(tmp_path, capsys):
    folder = _copy_example(tmp_path)
    shutil.copy(folder / "paper.json", folder / "extra.json")
    assert main(["validate", str(folder)]) == 2
    assert "results: ['extra.json'] in the folder are not listed" in capsys.readouterr().out


def test_a_submission_of_a_suite_that_is_not_published_is_refused(custom_file, tmp_path, capsys):
    import yaml

    folder = _copy_example(tmp_path)
    (folder / "paper.json").unlink()
    shutil.copy(custom_file, folder / "custom.json")
    meta = yaml.safe_load((folder / "submission.yaml").read_text())
    meta.update(results=["custom.json"], controller="lee_buss:tuned")
    (folder / "submission.yaml").write_text(yaml.safe_dump(meta))
    assert main(["validate", str(folder)]) == 2
    assert "a submission is scored on a published suite at its current version" in capsys.readouterr().out


def test_a_copied_results_file_is_not_changed_by_validate(paper_file):
    before = paper_file.read_bytes()
    assert main(["validate", str(paper_file)]) == 0
    assert paper_file.read_bytes() == before


def test_a_method_of_several_runs_re_runs_each_run_with_its_own_spec(tmp_path, capsys):
    """Two training runs of one method (two classical specs stand in for two policies) on a short suite."""
    import yaml
    from conftest import shard_suite

    from fti.evaluation import evaluate, write_results

    suite = shard_suite()
    results, _ = evaluate(["lee_buss:tuned", "seraji_colbaugh:tuned"], suite, label="two", progress=False)
    path = write_results(results, None, tmp_path / "two.json")
    suite_file = tmp_path / "suite.yaml"
    suite_file.write_text(yaml.safe_dump({"name": suite.name, "version": suite.version, "seeds": list(suite.seeds),
                                          "scenarios": [sc.to_config() for sc in suite.scenarios]}))
    assert main(["reproduce", str(path), "--episodes", "all", "--suite", str(suite_file)]) == 0
    out = capsys.readouterr().out
    assert "run 0 `lee_buss:tuned`" in out and "run 1 `seraji_colbaugh:tuned`" in out
    assert out.strip().endswith("reproduced: 6 of 6 re-run episodes within tolerance (6 identical)")
