"""No command writes over a file it reads, none writes into the shipped data by default, an existing output
is replaced only with --force (or where replacing is the command's job), and a name too long for the file
system is refused naming the flag: each refused before any work, one line on stderr, exit code 2."""

import hashlib
import os
import re
from pathlib import Path

import pytest
import yaml

from conftest import fails_one_line, no_work, scenario_dict
from fti.cli import main
from fti_env.config_files import config_path

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def short_scenario(tmp_path):
    """A 0.1 s copy of fig6: an evaluation of it takes well under a second."""
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump({**scenario_dict("paper/fig6", duration_s=0.1), "name": "short"}))
    return path


@pytest.fixture
def results(tmp_path, short_scenario):
    """A results file (with its traces and episodes table) of the short scenario."""
    out = tmp_path / "r.json"
    assert main(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet", "--out", str(out)]) == 0
    return out


class _Reached(Exception):
    """Raised by a stand-in for a command's work: every check before it passed."""


def _reached(monkeypatch, target: str) -> list:
    """Replace ``target`` with a function that records its arguments and raises :class:`_Reached`."""
    calls = []

    def work(*args, **kwargs):
        calls.append((args, kwargs))
        raise _Reached

    monkeypatch.setattr(target, work)
    return calls


def _digests(folder: Path) -> dict[str, str]:
    """SHA-256 of every file under ``folder``, by relative path."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


# ---------------------------------------------------------------------- an output is never an input
def test_leaderboard_never_replaces_its_input(results, capsys, monkeypatch):
    before = results.read_bytes()
    no_work(monkeypatch, "fti.leaderboard.render")
    fails_one_line(["leaderboard", str(results), "--out", str(results)],
           r"--out: '.*r\.json' is the input '.*r\.json' \(the same file\)", capsys)
    assert results.read_bytes() == before


@pytest.mark.parametrize("link", [os.symlink, os.link], ids=["symlink", "hard link"])
def test_leaderboard_refuses_another_name_of_its_input(results, link, capsys):
    before = results.read_bytes()
    board = results.with_name("board.md")
    link(results, board)
    fails_one_line(["leaderboard", str(results), "--out", str(board)],
           r"--out: '.*board\.md' is the input '.*r\.json'", capsys)
    assert results.read_bytes() == before


def test_leaderboard_refuses_a_file_of_its_input_folder(results, capsys):
    before = results.read_bytes()
    fails_one_line(["leaderboard", str(results.parent), "--out", str(results)], r"--out: .* is the input", capsys)
    assert results.read_bytes() == before


def test_leaderboard_regenerates_its_board(results, capsys):
    """Replacing the board is the command's job (`make leaderboard`): no --force needed."""
    board = results.with_name("LEADERBOARD.md")
    board.write_text("the old board\n")
    assert main(["leaderboard", str(results), "--out", str(board)]) == 0
    assert board.read_text().startswith("# fti leaderboard")


def test_merge_never_replaces_a_shard(tmp_path, short_scenario, capsys, monkeypatch):
    shard = tmp_path / "shard.json"  # a shard whose name ends in .json, as a results file does
    assert main(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet",
                 "--shard", "0/1", "--jsonl", str(shard), "--no-traces"]) == 0
    before = shard.read_bytes()
    no_work(monkeypatch, "fti.evaluation.evaluate")
    fails_one_line(["merge", str(shard), "--out", str(shard)], r"--out: '.*shard\.json' is the input '.*shard\.json'", capsys)
    fails_one_line(["merge", str(shard), "--out", str(shard), "--force"], r"--out: .* is the input", capsys)  # never
    assert shard.read_bytes() == before


def test_eval_never_writes_over_what_it_reads(tmp_path, short_scenario, capsys, monkeypatch):
    before = short_scenario.read_bytes()
    out = tmp_path / "r.json"
    out.symlink_to(short_scenario)
    no_work(monkeypatch, "fti.evaluation.evaluate")
    for extra in ([], ["--force"]):
        fails_one_line(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet", "--out", str(out),
                *extra], r"--out: '.*r\.json' is the input '.*short\.yaml'", capsys)
    companion = tmp_path / "s.episodes.csv"  # a file written beside the results
    os.link(short_scenario, companion)
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet",
            "--out", str(tmp_path / "s.json")], r"--out: '.*s\.episodes\.csv' is the input '.*short\.yaml'", capsys)
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet",
            "--shard", "0/1", "--jsonl", str(short_scenario)], r"--jsonl: .* is the input", capsys)
    assert short_scenario.read_bytes() == before


def test_eval_never_writes_over_its_suite(tmp_path, short_scenario, capsys, monkeypatch):
    suite = tmp_path / "s.yaml"
    suite.write_text(yaml.safe_dump({"name": "s", "version": 1, "seeds": [0], "scenarios": [str(short_scenario)]}))
    before = suite.read_bytes(), short_scenario.read_bytes()
    (tmp_path / "out").mkdir()
    os.symlink(suite, tmp_path / "out" / "pure_impedance-paper.json")
    os.symlink(short_scenario, tmp_path / "out" / "lee_buss-paper.traces.npz")  # a scenario the suite lists
    no_work(monkeypatch, "fti.evaluation.evaluate")
    no_work(monkeypatch, "fti.evaluation.evaluate_each")
    fails_one_line(["eval", "pure_impedance:paper", "--suite", str(suite), "--quiet", "--out-dir", str(tmp_path / "out")],
           r"--out-dir: '.*pure_impedance-paper\.json' is the input '.*s\.yaml'", capsys)
    fails_one_line(["eval", "lee_buss:paper", "pure_impedance:paper", "--suite", str(suite), "--quiet",
            "--out-dir", str(tmp_path / "out"), "--force"],
           r"--out-dir: '.*lee_buss-paper\.traces\.npz' is the input '.*short\.yaml'", capsys)
    assert (suite.read_bytes(), short_scenario.read_bytes()) == before


def test_run_never_writes_over_its_scenario(tmp_path, short_scenario, capsys, monkeypatch):
    before = short_scenario.read_bytes()
    (tmp_path / "out").mkdir()
    os.symlink(short_scenario, tmp_path / "out" / "short.yaml.png")  # the figure's name for this scenario
    no_work(monkeypatch, "fti.rollout.run_episode")
    monkeypatch.chdir(tmp_path)
    fails_one_line(["run", "short.yaml", "--out", "out"], r"--out: 'out/short\.yaml\.png' is the input 'short\.yaml'", capsys)
    assert short_scenario.read_bytes() == before


# ---------------------------------------------------------------------- replacing an output needs --force
def test_eval_replaces_results_only_with_force(results, short_scenario, capsys, monkeypatch):
    files = [results, results.with_name("r.traces.npz"), results.with_name("r.episodes.csv")]
    before = [f.read_bytes() for f in files]
    with monkeypatch.context() as m:
        no_work(m, "fti.evaluation.evaluate")
        fails_one_line(["eval", "lee_buss:paper", "--scenario", str(short_scenario), "--quiet", "--out", str(results)],
               r"--out: '.*r\.json' exists; pass --force to replace it", capsys)
    assert [f.read_bytes() for f in files] == before
    assert main(["eval", "lee_buss:paper", "--scenario", str(short_scenario), "--quiet", "--out", str(results),
                 "--force"]) == 0
    assert '"lee_buss:paper"' in results.read_text()


def test_eval_out_dir_replaces_only_with_force(tmp_path, short_scenario, capsys, monkeypatch):
    out = tmp_path / "out"
    out.mkdir()
    (out / "lee_buss-paper.json").write_text("{}")
    no_work(monkeypatch, "fti.evaluation.evaluate_each")
    fails_one_line(["eval", "pure_impedance:paper", "lee_buss:paper", "--scenario", str(short_scenario), "--quiet",
            "--out-dir", str(out)], r"--out-dir: '.*lee_buss-paper\.json' exists; pass --force", capsys)
    assert (out / "lee_buss-paper.json").read_text() == "{}"


def test_merge_replaces_results_only_with_force(tmp_path, short_scenario, results, capsys, monkeypatch):
    shard = tmp_path / "s.jsonl"
    assert main(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet",
                 "--shard", "0/1", "--jsonl", str(shard), "--no-traces"]) == 0
    before = results.read_bytes()
    with monkeypatch.context() as m:
        no_work(m, "fti.evaluation.evaluate")
        fails_one_line(["merge", str(shard), "--out", str(results), "--no-traces"], r"--out: '.*r\.json' exists", capsys)
    assert results.read_bytes() == before
    assert main(["merge", str(shard), "--out", str(results), "--no-traces", "--force"]) == 0


def test_suite_build_replaces_a_suite_only_with_force(tmp_path, capsys, monkeypatch):
    out = tmp_path / "x.yaml"
    out.write_text("the old suite\n")
    no_work(monkeypatch, "fti.suites.build_suite")
    fails_one_line(["suite", "build", "x", "--family", "random/train", "--seed", "1", "--out", str(out)],
           r"--out: '.*x\.yaml' exists; pass --force to replace it", capsys)
    assert out.read_text() == "the old suite\n"


# ---------------------------------------------------------------------- shipped data: never by default
def test_suite_build_default_leaves_the_shipped_suites(capsys, monkeypatch):
    """Run from the project's root, as in the report: the draw goes to runs/suites/, usable as --suite PATH."""
    shipped = _digests(config_path("suites"))
    name = f"test-output-safety-{os.getpid()}"
    written = ROOT / "runs" / "suites" / f"{name}.yaml"
    made = [p for p in (ROOT / "runs", ROOT / "runs" / "suites") if not p.exists()]
    monkeypatch.chdir(ROOT)
    try:
        assert main(["suite", "build", name, "--family", "random/train", "--seed", "1", "--n", "8"]) == 0
        assert written.is_file()
        assert _digests(config_path("suites")) == shipped
        calls = _reached(monkeypatch, "fti.evaluation.evaluate")
        with pytest.raises(_Reached):  # the written suite loads by its path
            main(["eval", "pure_impedance:paper", "--suite", f"runs/suites/{name}.yaml", "--quiet"])
        suite = calls[0][0][1]
        assert suite.name == name and len(suite.scenarios) == 8
    finally:
        written.unlink(missing_ok=True)
        for p in reversed(made):  # the folders this test made, if nothing else has been put in them meanwhile
            try:
                p.rmdir()
            except OSError:
                pass


def test_shipped_suites_need_an_explicit_path_and_force(capsys, monkeypatch):
    shipped = _digests(config_path("suites"))
    target = config_path("suites") / "paper.yaml"
    calls = _reached(monkeypatch, "fti.suites.build_suite")
    for out in (target, ROOT / "configs" / "suites" / "x.yaml", ROOT / "fti" / "x.yaml"):
        fails_one_line(["suite", "build", "paper", "--family", "random/train", "--seed", "1", "--out", str(out)],
               r"--out: '.*' lies in the shipped data '.*'.*give the path explicitly with --force", capsys)
    assert not calls
    with pytest.raises(_Reached):  # explicit and --force: on purpose
        main(["suite", "build", "paper", "--family", "random/train", "--seed", "1", "--out", str(target), "--force"])
    assert _digests(config_path("suites")) == shipped


def test_tune_default_leaves_the_shipped_presets(capsys, monkeypatch):
    shipped = _digests(config_path("tuned"))
    calls = _reached(monkeypatch, "fti.tuning.tune")
    monkeypatch.chdir(ROOT)
    name = f"no_such_controller_{os.getpid()}"  # never a file already under runs/tuned
    with pytest.raises(_Reached):
        main(["tune", name])
    assert Path(calls[0][1]["out_dir"]).resolve() == ROOT / "runs" / "tuned"
    # the folder `make tune` writes, without --force
    fails_one_line(["tune", "lee_buss", "--out-dir", "configs/tuned"], r"--out-dir: 'configs/tuned' lies in the shipped data",
           capsys)
    monkeypatch.chdir(ROOT / "configs")  # here the default runs/tuned is shipped data: --force needs an explicit path
    fails_one_line(["tune", "lee_buss", "--force"], r"--out-dir: 'runs/tuned' lies in the shipped data", capsys)
    with pytest.raises(_Reached):  # `make tune`: explicit and --force
        main(["tune", "lee_buss", "--out-dir", str(config_path("tuned")), "--force"])
    assert _digests(config_path("tuned")) == shipped


def test_tune_replaces_a_preset_only_with_force(tmp_path, capsys, monkeypatch):
    (tmp_path / "lee_buss.yaml").write_text("old\n")
    calls = _reached(monkeypatch, "fti.tuning.tune")
    fails_one_line(["tune", "lee_buss", "--out-dir", str(tmp_path)], r"--out-dir: '.*lee_buss\.yaml' exists; pass --force",
           capsys)
    assert not calls
    with pytest.raises(_Reached):
        main(["tune", "lee_buss", "--out-dir", str(tmp_path), "--force"])


@pytest.mark.parametrize("argv", [
    ["run", "paper/fig6", "--out", "{pkg}/fti/x"],
    ["plot", "{results}", "--out", "{pkg}/baselines/x"],
    ["leaderboard", "{results}", "--out", "{cfg}/x.md"],
    ["bench", "--json", "{pkg}/agents/x.json"],
])
def test_commands_without_force_never_write_shipped_data(results, argv, capsys):
    argv = [a.format(pkg=ROOT, cfg=config_path(), results=results) for a in argv]
    fails_one_line(argv, r"lies in the shipped data '[^']*' \(the package's configs and code\); write elsewhere, "
                 r"e\.g\. under runs/$", capsys)


# ---------------------------------------------------------------------- names too long for the file system
@pytest.mark.parametrize("argv, flag", [
    (["eval", "pure_impedance:paper", "--scenario", "{scenario}", "--quiet", "--out", "{tmp}/{long}.json"], "--out"),
    (["eval", "pure_impedance:paper", "--scenario", "{scenario}", "--quiet", "--out", "{tmp}/{long}/r.json"],
     "--out"),
    (["eval", "pure_impedance:paper", "--scenario", "{scenario}", "--quiet", "--out-dir", "{tmp}/{long}"],
     "--out-dir"),
    (["leaderboard", "{results}", "--out", "{tmp}/{long}.md"], "--out"),
    (["suite", "build", "x", "--family", "random/train", "--seed", "1", "--out", "{tmp}/{long}.yaml"], "--out"),
    (["tune", "lee_buss", "--out-dir", "{tmp}/{long}"], "--out-dir"),
    (["run", "paper/fig6", "--out", "{tmp}/{long}"], "--out"),
    (["bench", "--json", "{tmp}/{long}.json"], "--json"),
])
def test_a_name_too_long_names_the_flag(tmp_path, short_scenario, results, argv, flag, capsys, monkeypatch):
    for work in ("fti.evaluation.evaluate", "fti.suites.build_suite", "fti.tuning.tune", "fti.rollout.run_episode",
                 "fti.bench.measure", "fti.leaderboard.render"):
        no_work(monkeypatch, work)
    before = _digests(tmp_path)
    argv = [a.format(tmp=tmp_path, long="n" * 300, scenario=short_scenario, results=results) for a in argv]
    fails_one_line(argv, rf"^fti \w+: error: {flag}: '.*': the (file|folder) name 'n{{300}}[.a-z]*' is 30\d bytes long",
           capsys)
    assert _digests(tmp_path) == before


def test_a_name_too_long_for_the_temporary_file_is_refused(tmp_path, short_scenario, capsys, monkeypatch):
    """A name that fits but leaves no room for the temporary file it is written as first."""
    no_work(monkeypatch, "fti.evaluation.evaluate")
    name = "n" * 240 + ".json"
    fails_one_line(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet", "--out",
            str(tmp_path / name)], rf"--out: '.*': the file name '{re.escape(name)}' is 245 bytes long; at most 241 "
           r"allowed here \(the file system's 255, less 14", capsys)


def test_the_longest_name_allowed_is_written(tmp_path, short_scenario):
    """The limit is not stricter than the file system: the longest results name allowed (241 bytes, its
    temporary file 255) is written, with both companions."""
    out = tmp_path / ("n" * 236 + ".json")
    assert main(["eval", "pure_impedance:paper", "--scenario", str(short_scenario), "--quiet", "--out", str(out)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("n")) == [
        "n" * 236 + ".episodes.csv", "n" * 236 + ".json", "n" * 236 + ".traces.npz"]
