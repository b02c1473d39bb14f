"""read_yaml, the one YAML reader of every layer: size limit, no anchors or aliases, no duplicated
keys, UTF-8 only; every failure a one-line ConfigError naming the file."""

import os
import time

import pytest
import yaml

from fti_env import config_files
from fti_env.config_files import MAX_YAML_BYTES, read_yaml
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError


def _write(tmp_path, data: bytes, name="c.yaml"):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def test_plain_yaml_reads(tmp_path):
    assert read_yaml(_write(tmp_path, b"a: 1\nb: [1.5, x]\nc: {d: null}\n")) == {"a": 1, "b": [1.5, "x"],
                                                                                "c": {"d": None}}


def test_alias_bomb_in_description_fails_at_once(tmp_path):
    """Issue 11.7: nine levels of nine aliases expand to 9^9 strings; refused at the first anchor."""
    lines = ['a0: &a0 "lol"']
    for i in range(1, 10):
        lines.append(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]")
    body = "\n".join(lines)
    path = _write(tmp_path, f"name: bomb\ndescription:\n  {body.replace(chr(10), chr(10) + '  ')}\n".encode())
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"^{path}: malformed YAML: line \d+, column \d+: YAML anchor 'a0' refused"):
        load_scenario(str(path))
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("text, match", [
    (b"a: &x 1\nb: 2\n", r"YAML anchor 'x' refused"),
    (b"a: {k: 1}\nb: {<<: *x}\n", r"found undefined alias 'x'|alias 'x' refused"),
    (b"a: 1\nb: 2\na: 3\n", r"line 3, column 1: while constructing a mapping: duplicated key 'a' \(first at line 1\)"),
    (b"w:\n  x: 1\n  x: 1\n", r"duplicated key 'x' \(first at line 2\)"),
    (b"a: [1, 2\n", r"malformed YAML: line \d+, column \d+"),
    (b"[" * 50000 + b"]" * 50000, r"nested too deeply|exceeded maximum nesting depth"),  # ours or libyaml's
])
def test_refused_yaml(tmp_path, text, match):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError, match=match) as exc:
        read_yaml(path)
    assert str(exc.value).startswith(f"{path}: ") and "\n" not in str(exc.value)


def test_non_utf8_is_a_config_error(tmp_path):
    """Issue 11.10: a UnicodeDecodeError traceback before."""
    path = _write(tmp_path, b"name: caf\xe9\n")
    with pytest.raises(ConfigError, match=rf"^{path}: not UTF-8 text \(byte 9: b'\\xe9'\)$"):
        load_scenario(str(path))


def test_size_limit(tmp_path, monkeypatch):
    path = _write(tmp_path, b"# " + b"x" * 1000 + b"\na: 1\n")
    monkeypatch.setattr(config_files, "MAX_YAML_BYTES", 1000)
    with pytest.raises(ConfigError, match=rf"^{path}: larger than the 1000 bytes a config may have$"):
        read_yaml(path)
    monkeypatch.setattr(config_files, "MAX_YAML_BYTES", 2000)
    assert read_yaml(path) == {"a": 1}
    assert MAX_YAML_BYTES >= 100 * (config_files.config_path("suites", "dev.yaml").stat().st_size)


def test_unreadable_paths(tmp_path):
    with pytest.raises(ConfigError, match=rf"^{tmp_path}: cannot read: Is a directory$"):
        read_yaml(tmp_path)
    with pytest.raises(ConfigError, match=r"cannot read: No such file or directory"):
        read_yaml(tmp_path / "missing.yaml")


def test_every_shipped_config_reads():
    """No shipped YAML uses anchors, aliases or a duplicated key."""
    files = sorted(config_files.CONFIG_ROOT.rglob("*.y*ml"))
    assert len(files) >= 15
    for path in files:
        read_yaml(path)


def test_a_tuned_preset_rewritten_is_read_again(tmp_path, monkeypatch):
    """The tuned presets are read once per file version (a controller is made per evaluated episode): a file
    that ``fti tune`` rewrites gives its new gains at once, and a gains object never shares the cache's."""
    import baselines.tuned_gains as tuned_gains
    from baselines.lee_buss import LeeBuss
    from baselines.registry import make_controller

    monkeypatch.setattr(tuned_gains, "TUNED_DIR", tmp_path)
    path = tmp_path / "lee_buss.yaml"
    path.write_text(yaml.safe_dump({"controller": "lee_buss", "gains": {"k_f": 7.0, "k_v_s": 0.5}}))
    assert make_controller("lee_buss:tuned").gains.k_f == 7.0
    assert LeeBuss.presets()["tuned"].k_v_s == 0.5
    path.write_text(yaml.safe_dump({"controller": "lee_buss", "gains": {"k_f": 3.0, "k_v_s": 0.25, "m_kg": 2.0}}))
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 1_000_000))  # a later write
    got = make_controller("lee_buss:tuned").gains
    assert (got.k_f, got.k_v_s, got.m_kg) == (3.0, 0.25, 2.0)
    path.unlink()
    assert "tuned" not in LeeBuss.presets()
