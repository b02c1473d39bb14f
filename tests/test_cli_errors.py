"""Issue 11 on the command line: every bad flag, path or file is one line on stderr and exit code 2,
before any work (a bad --out costs no evaluation and leaves nothing behind); results and their traces
are one unit; default out paths stay inside their folder."""

import json
import os
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import fails_one_line, no_work, scenario_dict
from fti import cli_args
from fti.cli import main
from fti_env.validation import ConfigError


@pytest.fixture
def short_scenario(tmp_path):
    """A 0.1 s copy of fig6: an evaluation of it takes well under a second."""
    path = tmp_path / "short.yaml"
    cfg = {**scenario_dict("paper/fig6", duration_s=0.1), "name": "short"}
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


def _files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.name != "short.yaml")


# ---------------------------------------------------------------------- 11.1: bad --out before any work
@pytest.mark.parametrize("out, match", [
    ("/proc/r.json", r"--out: cannot write under '/proc'"),
    ("{tmp}/is_a_dir.json", r"--out: '.*is_a_dir\.json' is a folder"),
    ("{tmp}/a_file/r.json", r"--out: '.*a_file/r\.json' lies under '.*a_file', which is not a folder"),
    ("{tmp}/r.txt", r"--out: '.*r\.txt' must end in '\.json'"),
])
def test_bad_out_fails_before_the_evaluation(tmp_path, short_scenario, out, match, capsys, monkeypatch):
    (tmp_path / "is_a_dir.json").mkdir()
    (tmp_path / "a_file").write_text("x")
    no_work(monkeypatch, "fti.evaluation.evaluate")
    before = _files(tmp_path)
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet",
            "--out", out.format(tmp=tmp_path)], match, capsys)
    assert _files(tmp_path) == before  # nothing orphaned


def test_companion_that_is_a_folder_is_refused(tmp_path, short_scenario, capsys):
    (tmp_path / "r.traces.npz").mkdir()
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet", "--out",
            str(tmp_path / "r.json")], r"--out: '.*r\.traces\.npz' is a folder", capsys)


@pytest.mark.parametrize("argv, work, match", [
    (["run", "paper/fig6", "--out", "/proc/run"], "fti.rollout.run_episode", r"--out: cannot write under '/proc'"),
    (["run", "paper/fig6", "--video", "--out", "/proc/run"], "fti.video.record_episode",
     r"--out: cannot write under '/proc'"),
    (["plot", "{results}", "--out", "/proc/plots"], "fti.plots.plot_results", r"--out: cannot write under '/proc'"),
    (["leaderboard", "{results}", "--out", "/proc/LEADERBOARD.md"], "fti.leaderboard.render",
     r"--out: cannot write under '/proc'"),
    (["bench", "--json", "/proc/b.json"], "fti.bench.measure", r"--json: cannot write under '/proc'"),
    (["suite", "build", "x", "--family", "random/train", "--seed", "1", "--out", "/proc/x.yaml"],
     "fti.suites.build_suite", r"--out: cannot write under '/proc'"),
])
def test_other_commands_check_outputs_first(tmp_path, short_scenario, argv, work, match, capsys, monkeypatch):
    results = tmp_path / "r.json"
    assert main(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet", "--out", str(results)]) == 0
    capsys.readouterr()
    no_work(monkeypatch, work)
    fails_one_line([a.format(results=results) for a in argv], match, capsys)


# ---------------------------------------------------------------------- 11.3: results and traces are one unit
def test_traces_named_from_the_full_results_name_and_checked_by_plot(tmp_path, short_scenario, capsys):
    a, b = tmp_path / "o" / "run.1.json", tmp_path / "o" / "run.2.json"
    assert main(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet", "--out", str(a)]) == 0
    assert main(["eval", "lee_buss:paper", "--scenario", short_scenario, "--quiet", "--out", str(b)]) == 0
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == [
        "run.1.episodes.csv", "run.1.json", "run.1.traces.npz", "run.2.episodes.csv", "run.2.json", "run.2.traces.npz"]
    capsys.readouterr()
    assert main(["plot", str(a), "--out", str(tmp_path / "plots")]) == 0
    # B's traces beside A's results: refused, naming both
    os.replace(tmp_path / "o" / "run.2.traces.npz", tmp_path / "o" / "run.1.traces.npz")
    fails_one_line(["plot", str(a), "--out", str(tmp_path / "plots")],
           r"run\.1\.traces\.npz: traces of another results file, not of .*run\.1\.json", capsys)
    (tmp_path / "o" / "run.1.traces.npz").unlink()
    fails_one_line(["plot", str(a), "--out", str(tmp_path / "plots")], r"run\.1\.traces\.npz: no traces file beside", capsys)


# ---------------------------------------------------------------------- 11.2: leaderboard never writes nothing
def test_empty_results_folder_keeps_the_leaderboard(tmp_path, capsys):
    (tmp_path / "e").mkdir()
    board = tmp_path / "LEADERBOARD.md"
    board.write_text("the old board\n")
    fails_one_line(["leaderboard", str(tmp_path / "e"), "--out", str(board)], r"no results JSON files", capsys)
    assert board.read_text() == "the old board\n"


# ---------------------------------------------------------------------- 11.8: default out paths stay inside
def test_suite_name_cannot_leave_the_results_folder(tmp_path, short_scenario, capsys, monkeypatch):
    suite = tmp_path / "evil.yaml"
    cfg = {**scenario_dict("paper/fig6", duration_s=0.1), "name": "evil/00"}
    suite.write_text(yaml.safe_dump({"name": "../../../x", "version": 1, "seeds": [0], "scenarios": [cfg]}))
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    assert main(["eval", "pure_impedance:paper", "--suite", str(suite), "--quiet"]) == 0
    written = [p for p in work.rglob("*.json")]
    assert len(written) == 1 and written[0].parent == work / "runs" / "results", written
    assert ".." not in written[0].name[:2]
    assert main(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet"]) == 0
    assert {p.parent for p in work.rglob("*.json")} == {work / "runs" / "results"}


@pytest.mark.parametrize("text, expected", [
    ("../../../x", "_.._.._x"), ("/abs/path/a.yaml", "_abs_path_a.yaml"), ("lee_buss:tuned", "lee_buss-tuned"),
    ("dev", "dev"), ("a b\nc", "a_b_c"), ("...", "unnamed"),
])
def test_slug(text, expected):
    assert cli_args.slug(text) == expected
    assert "/" not in cli_args.slug(text) and not cli_args.slug(text).startswith(".")


# ---------------------------------------------------------------------- 11.9 / 11.10: numbers and conflicts
@pytest.mark.parametrize("extra, match", [
    (["--workers", "0"], r"--workers: must be an integer in 1\.\.\d+ \(this machine's CPUs\), got 0"),
    (["--workers", "-1"], r"--workers: must be an integer in 1\.\.\d+"),
    (["--workers", "100000"], r"--workers: must be an integer in 1\.\.\d+"),
    (["--seeds", "0", "0"], r"--seeds: seeds must be distinct, \[0\] repeated"),
    (["--seeds", "-5"], r"--seeds: seeds must be integers >= 0, got \[-5\]"),
    (["--suite", "dev"], r"give either --suite or --scenario, not both"),
])
def test_bad_eval_numbers(short_scenario, extra, match, capsys):
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet", *extra], match, capsys)


def test_duplicated_scenario_refused(short_scenario, capsys):
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", short_scenario, short_scenario, "--quiet"],
           r"--scenario: '.*short\.yaml' is given twice", capsys)


def test_workers_capped_at_the_jobs(tmp_path, short_scenario):
    out = tmp_path / "r.json"
    assert main(["eval", "pure_impedance:paper", "--scenario", short_scenario, "--quiet", "--out", str(out),
                 "--workers", str(min(2, os.cpu_count() or 1))]) == 0
    assert json.loads(out.read_text())["workers"] == 1  # one job: one process


@pytest.mark.parametrize("argv, match", [
    (["suite", "build", "x", "--family", "random/train", "--seed", "-1"], r"--seed: must be an integer >= 0, got -1"),
    (["suite", "build", "x", "--family", "random/train", "--seed", "1", "--seeds", "-1"],
     r"--seeds: seeds must be integers >= 0, got \[-1\]"),
    (["suite", "build", "x", "--family", "random/train", "--seed", "1", "--n", "0"], r"--n: must be an integer >= 1"),
    (["bench", "--steps", "0"], r"steps: must be >= 1, got 0"),
    (["run", "paper/fig6", "--seed", "-3"], r"--seed: must be an integer >= 0, got -3"),
    (["plot", "{tmp}/none.json"], r"no such results file"),
])
def test_bad_numbers_elsewhere(tmp_path, argv, match, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a command that wrongly went ahead would write its default paths here
    fails_one_line([a.format(tmp=tmp_path) for a in argv], match, capsys)


def test_non_utf8_scenario_is_one_line(tmp_path, capsys):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", str(path), "--quiet"], r"not UTF-8 text", capsys)


@pytest.mark.parametrize("edit, match", [
    (lambda d: d["aggregate"].pop("score"), r"aggregate: 'score' is a required property"),
    (lambda d: d["aggregate"]["score"].pop("ci_low"), r"aggregate\.score: 'ci_low' is a required property"),
    (lambda d: d["aggregate"]["score"].update(iqm="high"), r"aggregate\.score\.iqm: expected number, got 'high'"),
    (lambda d: d["episodes"][0].update(score="1"), r"episodes\[0\]\.score: expected number, got '1'"),
    (lambda d: d["seeds"].__setitem__(0, "0"), r"seeds\[0\]: expected integer, got '0'"),
], ids=["no-aggregate.score", "no-ci_low", "string-iqm", "string-episode-score", "string-seed"])
def test_malformed_results_are_one_line(tmp_path, custom_file, edit, match, capsys):
    """Issue 11.10: a results file missing aggregate.score or with a string IQM was a traceback. Each case is
    the real results file of an ``fti eval --scenario`` run (conftest.py) with the one defect."""
    out = tmp_path / "r.json"
    data = json.loads(custom_file.read_text())
    edit(data)
    out.write_text(json.dumps(data))
    capsys.readouterr()
    for argv in (["leaderboard", str(out)], ["compare", str(out), str(out)], ["plot", str(out), "--out",
                                                                              str(tmp_path / "p")]):
        fails_one_line(argv, rf"{re.escape(str(out))}: {match}", capsys)


def test_video_of_an_episode_without_frames_is_a_config_error(tmp_path):
    """Issue 11.10: fti run --video on an episode that ends before its first frame."""
    from fti.video import write_video

    with pytest.raises(ConfigError, match=r"the episode ended before its first video frame"):
        write_video([], tmp_path / "v.mp4", fps=25)
    assert not (tmp_path / "v.mp4").exists()


def test_compare_without_episodes_is_one_line(tmp_path, short_scenario, capsys):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    for spec, out in (("pure_impedance:paper", a), ("lee_buss:paper", b)):
        assert main(["eval", spec, "--scenario", short_scenario, "--quiet", "--out", str(out)]) == 0
    data = json.loads(b.read_text())
    del data["episodes"]
    b.write_text(json.dumps(data))
    capsys.readouterr()
    fails_one_line(["compare", str(a), str(b)], r"episodes", capsys)


def test_unit_helpers():
    with pytest.raises(ConfigError, match=r"--seeds: give at least one seed"):
        cli_args.seeds("--seeds", [])
    assert cli_args.workers("--workers", 1, n_jobs=5) == 1
    assert cli_args.seeds("--seeds", None) is None
    assert np.array_equal(cli_args.seeds("--seeds", [3, 1]), [3, 1])
