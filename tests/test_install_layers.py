"""`pip install fti` without extras: the env, the classical laws and evaluation never import torch, and the
learned commands say in one line which extra they need; shipped runs and configs are found by name; the
README's commands (what `make check-wheel` runs from a wheel, `.ci/readme_commands.py`) are well formed."""

from __future__ import annotations

import fnmatch
import importlib.util
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from fti_env.validation import ConfigError

ROOT = Path(__file__).resolve().parents[1]
RL = ("torch", "stable_baselines3", "tensorboard")

# a sitecustomize that makes the rl extra's packages unimportable, as if not installed
_NO_RL = f"""
import importlib.abc, sys
class _NotInstalled(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {RL!r}:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
sys.meta_path.insert(0, _NotInstalled())
"""

_IMPORTS = f"""
import sys
import gymnasium as gym
import fti, fti_env, baselines
from baselines.registry import make_controller
ids = sorted(i for i in gym.registry if i.startswith("FTI/"))
for i in ids:
    env = gym.make(i)
    env.reset(seed=0)
    env.close()
make_controller("lee_buss:tuned")
loaded = sorted(m for m in sys.modules if m.split(".")[0] in {RL!r})
assert not loaded, loaded
print(len(ids), "ids")
"""


def _run(args: list[str], tmp_path: Path, no_rl: bool) -> subprocess.CompletedProcess:
    env_dir = tmp_path / "site"
    env_dir.mkdir(exist_ok=True)
    if no_rl:
        (env_dir / "sitecustomize.py").write_text(_NO_RL)
    import os

    env = {**os.environ, "PYTHONPATH": str(env_dir)}
    return subprocess.run([sys.executable, "-W", "ignore::DeprecationWarning", *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("no_rl", [False, True], ids=["rl-installed", "rl-unimportable"])
def test_import_fti_makes_every_id_and_imports_no_torch(tmp_path, no_rl):
    r = _run(["-c", _IMPORTS], tmp_path, no_rl)
    assert r.returncode == 0, r.stderr[-3000:]
    assert int(r.stdout.split()[0]) >= 7  # ForceTracking v0/v1, GainTuning v0/v1, Residual v0/v1, ...


def test_the_blocker_blocks(tmp_path):
    r = _run(["-c", "import torch"], tmp_path, no_rl=True)
    assert r.returncode != 0 and "No module named 'torch'" in r.stderr


_CLI = """
import contextlib, io, json, sys
from fti.cli import main
out = []
for args in json.loads(sys.argv[1]):
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = main(args)
    out.append([rc, err.getvalue().strip()])
print(json.dumps(out))
"""


def test_without_the_rl_extra_classical_eval_runs_and_learned_commands_say_which_extra(tmp_path):
    """The `fti` commands in one interpreter where torch and stable-baselines3 are unimportable."""
    import json

    out = tmp_path / "lb.json"
    extra = 'needs the rl extra: pip install "fti[rl]"'
    cases = [(["eval", "lee_buss:tuned", "--suite", "paper", "--quiet", "--out", str(out)], None),
             (["eval", "--policy", "ppo", "--suite", "paper"], f"fti eval: error: --policy {extra}"),
             (["eval", "policy:ppo", "--suite", "paper"], f"fti eval: error: policy:ppo {extra}"),
             (["eval", "lee_buss:tuned", "--methods", "residual_v1", "--suite", "paper"],
              f"fti eval: error: --methods {extra}"),
             (["train", "--algo", "ppo", "--config", "residual_v1_ppo"], f"fti train: error: training {extra}")]
    r = _run(["-c", _CLI, json.dumps([args for args, _ in cases])], tmp_path, no_rl=True)
    assert r.returncode == 0, r.stderr[-3000:]
    done = json.loads(r.stdout.strip().splitlines()[-1])
    assert done[0][0] == 0 and out.is_file(), done[0]  # the classical law's evaluation ran
    assert done[1:] == [[2, line] for _, line in cases[1:]]


def test_shipped_methods_and_runs_are_found_by_name():
    from agents.policy_controller import TRAINED_DIR, method_runs, policy_files, trained_methods

    assert {"residual_v1", "gain_v1", "direct", "residual_sc", "residual_sc_dr", "residual_lb"} <= set(
        trained_methods())
    assert method_runs("residual_v1") == [TRAINED_DIR / "residual_v1" / f"seed{k}" for k in range(5)]
    assert policy_files("gain_v1/seed3")[0] == TRAINED_DIR / "gain_v1" / "seed3" / "model.zip"
    assert policy_files("nothing/seed0")[0] == Path("nothing/seed0")  # not a shipped name: a path (a .zip)
    with pytest.raises(ConfigError, match=r"'nothing' is neither a shipped method \(direct, gain_v1, .*\) nor a"):
        method_runs("nothing")


def test_shipped_configs_are_found_by_name(tmp_path):
    from fti.training import config_file
    from fti_env.config_files import config_path

    assert config_file("residual_v1_ppo", "ppo") == config_path("agents", "residual_v1_ppo.yml")
    assert config_file(None, "sac") == config_path("agents", "sac.yml")
    mine = tmp_path / "mine.yml"
    mine.write_text("{}")
    assert config_file(str(mine), "ppo") == mine
    with pytest.raises(ConfigError, match=r"'residual_v9' is not a shipped config \(direct_ppo, gain_v1_ppo, "):
        config_file("residual_v9", "ppo")
    with pytest.raises(ConfigError, match="does not exist"):
        config_file(str(tmp_path / "missing.yml"), "ppo")


def test_the_zoo_module_is_the_shipped_ppo_config():
    from agents.zoo_ppo import hyperparams

    on_disk = yaml.safe_load((ROOT / "configs" / "agents" / "ppo.yml").read_text())  # as RL Zoo reads a .yml
    assert hyperparams == {k: v for k, v in on_disk.items() if k != "fti"}


def test_the_wheel_ships_what_evaluating_a_trained_run_reads():
    """pyproject's package-data globs for agents/ cover every file a shipped run is evaluated from."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["agents"]
    needed = [p.relative_to(ROOT / "agents").as_posix() for folder in ("trained", "pretrained")
              for p in (ROOT / "agents" / folder).glob("*/**/*")
              if p.name in ("model.zip", "vecnormalize.pkl", "config.yml")]
    assert len(needed) > 90
    missing = [p for p in needed if not any(fnmatch.fnmatch(p, g) for g in globs)]
    assert not missing


def _readme_commands():
    spec = importlib.util.spec_from_file_location("readme_commands", ROOT / ".ci" / "readme_commands.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_readme_commands_run_from_a_wheel():
    """Each README command that runs names shipped things by name, never a checkout path, and each `fti` command
    (as the README writes it and as CI runs it) parses; every short-run rewrite is of a command the README has."""
    from fti.cli import build_parser

    rc = _readme_commands()
    commands = rc.readme_commands((ROOT / "README.md").read_text())
    assert rc.main([str(ROOT / "README.md"), "--list"]) == 0  # no stale rewrite
    shell = [(readme, run) for kind, readme, run in commands if kind == "shell" and run is not None]
    assert len(shell) >= 8 and any(kind == "python" for kind, _, _ in commands)
    for readme, run in shell:
        for text in (readme, run):
            assert "agents/trained/" not in text and "configs/" not in text, text
            if text.startswith("fti "):
                try:
                    build_parser().parse_args(shlex.split(text)[1:])
                except SystemExit:
                    pytest.fail(f"the README command does not parse: {text}")


def test_readme_command_extraction(tmp_path):
    rc = _readme_commands()
    text = "x\n```shell\nfti eval a \\\n    --suite b   # why\n# alone\n\nfti merge s.*.jsonl\n```\n```text\nout\n```\n"
    assert rc.readme_commands(text) == [("shell", "fti eval a --suite b", "fti eval a --suite b"),
                                        ("shell", "fti merge s.*.jsonl", "fti merge s.*.jsonl")]
    with pytest.raises(ValueError, match="tagged ''"):
        rc.readme_commands("```\nfti eval\n```\n")
    failing = tmp_path / "README.md"
    failing.write_text("```shell\nfalse\n```\n")
    assert rc.main([str(failing), "--bin", str(Path(sys.executable).parent), "--cwd", str(tmp_path)]) == 1
