"""Strict suite and scenario YAML: distinct seeds, f_d and k_e switches one control period apart and
strictly inside the episode, a number is a number and a name a non-empty string, bounded nesting and
size; every refusal a one-line ConfigError that shows the offending value unrounded (the CLI: exit 2)."""

import json
import math
import re
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from conftest import scenario_dict
from fti import suites
from fti.cli import main
from fti.suites import MAX_SUITE_SEEDS, load_suite
from fti_env import config_files
from fti_env.config_files import MAX_YAML_DEPTH, MAX_YAML_NODES, read_yaml
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import MAX_LIST_LENGTH, ConfigError, exact


def _suite_file(tmp_path, text: str, name="s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _suite_text(seeds="[0]", name='"t"', scenarios='["paper/fig6"]', extra="") -> str:
    return f"name: {name}\nversion: 1\nseeds: {seeds}\nscenarios: {scenarios}\n{extra}"


def _refused(argv, capsys, *patterns):
    """``fti argv`` exits 2 with one line on stderr holding every pattern."""
    capsys.readouterr()
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err and "\n" not in err, err
    for pattern in patterns:
        assert re.search(pattern, err), (pattern, err)
    return err


def _step(times):
    """An f_d step schedule switching between 40 N and 41 N at ``times``."""
    return {"kind": "step", "f_d_n": [40.0 + i % 2 for i in range(len(times) + 1)], "switch_times_s": times}


def _piecewise(times):
    """A wall whose k_e switches between 1e4 and 2e4 N/m at ``times``."""
    k_e = [1e4 * (1 + i % 2) for i in range(len(times) + 1)]
    return {"x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": k_e, "switch_times_s": times}}


# ---------------------------------------------------------------------- seeds
def test_repeated_suite_seed_is_refused(tmp_path):
    path = _suite_file(tmp_path, _suite_text(seeds="[3, 0, 3]"))
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(path))}: seeds\[2\]: seed 3 repeats seeds\[0\]; "
                                          r"seeds must be distinct$"):
        load_suite(path)
    assert load_suite(_suite_file(tmp_path, _suite_text(seeds="[3, 0]"), "ok.yaml")).seeds == (3, 0)


def test_repeated_suite_seed_exits_2_before_any_episode(tmp_path, capsys):
    path = _suite_file(tmp_path, _suite_text(seeds="[0, 0]"))
    out = tmp_path / "r.json"
    _refused(["eval", "pure_impedance:paper", "--suite", str(path), "--quiet", "--out", str(out)], capsys,
             r"seeds\[1\]: seed 0 repeats seeds\[0\]")
    assert not out.exists()


def test_suite_seed_count_is_bounded(tmp_path):
    path = _suite_file(tmp_path, _suite_text(seeds=str(list(range(MAX_SUITE_SEEDS + 1)))))
    with pytest.raises(ConfigError, match=rf"seeds: expected at most {MAX_SUITE_SEEDS} seeds, got {MAX_SUITE_SEEDS + 1}"):
        load_suite(path)


@pytest.mark.parametrize("seeds, match", [
    ('["0"]', r"seeds\[0\]: expected an integer, got '0'"),
    ("[true]", r"seeds\[0\]: expected an integer, got True"),
    ("[1.0]", r"seeds\[0\]: expected an integer, got 1\.0"),
    ("[1e2]", r"seeds\[0\]: expected an integer, got 100\.0"),  # YAML 1.2: 1e2 is a float
    ("[4_0]", r"seeds\[0\]: expected an integer, got '4_0'"),   # YAML 1.2: no digit separators
    ("[yes]", r"seeds\[0\]: expected an integer, got 'yes'"),   # YAML 1.2: only true/false are bools
    ("[-1]", r"seeds\[0\]: must be >= 0, got -1"),
    ("[]", r"seeds: expected a non-empty list of integers, got \[\]"),
    ("7", r"seeds: expected a non-empty list of integers, got 7"),
])
def test_suite_seeds_are_integers(tmp_path, seeds, match):
    with pytest.raises(ConfigError, match=match):
        load_suite(_suite_file(tmp_path, _suite_text(seeds=seeds)))


def test_yaml_integers_are_read_as_yaml_1_2_says(tmp_path):
    """``010`` is ten (YAML 1.1: eight), ``0o10`` eight, ``0x10`` sixteen."""
    suite = load_suite(_suite_file(tmp_path, _suite_text(seeds="[010, 0o10, 0x10, +3]")))
    assert suite.seeds == (10, 8, 16, 3)


# ---------------------------------------------------------------------- switches
def test_the_issue_step_schedule_is_refused_at_once():
    """20,000 f_d switches 45 us apart (a 2 ms control period): refused by their count, in well under a second;
    500 of them by their spacing."""
    times = [1.0 + 45e-6 * i for i in range(20_000)]
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"force\.f_d_n: expected at most {MAX_LIST_LENGTH} numbers, got 20001"):
        load_scenario(scenario_dict(force=_step(times)))
    with pytest.raises(ConfigError, match=r"force\.switch_times_s\[1\]: 1\.000045 s is .* at least one control period"):
        load_scenario(scenario_dict(force=_step(times[:500])))
    assert time.perf_counter() - t0 < 1.0


@pytest.mark.parametrize("times, match", [
    ([5.0, 5.000045], r"force\.switch_times_s\[1\]: 5\.000045 s is [0-9.e-]+ s after force\.switch_times_s\[0\] = "
                      r"5 s; switches must be at least one control period \(1 / control_hz = 0\.002 s\) apart$"),
    ([5.0, 5.0019], r"force\.switch_times_s\[1\]: 5\.0019 s is"),
    ([10.0], r"force\.switch_times_s\[0\]: 10 s is not strictly inside the episode \(0, duration_s = 10\) s"),
    ([0.0], r"force\.switch_times_s\[0\]: 0 s is not strictly inside the episode"),
    ([5.0, 4.0], r"force\.switch_times_s: must be strictly increasing, got force\.switch_times_s\[0\] = 5 then "
                 r"force\.switch_times_s\[1\] = 4"),
])
def test_f_d_switches_one_control_period_apart_strictly_inside(times, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(scenario_dict(force=_step(times)))


def test_f_d_switches_exactly_one_control_period_apart_are_accepted():
    """5.002 - 5.0 is 0.0019999999999997797 in floats: still one period; at 1 kHz control 1 ms is too."""
    assert load_scenario(scenario_dict(force=_step([5.0, 5.002, 5.004]))).force(5.003) == 40.0
    assert load_scenario(scenario_dict(force=_step([1e-9, 9.9999999]))).force(10.0) == 40.0  # just inside
    sc = load_scenario(scenario_dict(force=_step([5.0, 5.001]), control_hz=1000))
    assert sc.force.switch_times_s == (5.0, 5.001)
    with pytest.raises(ConfigError, match=r"control period \(1 / control_hz = 0\.002 s\)"):
        load_scenario(scenario_dict(force=_step([5.0, 5.001])))


@pytest.mark.parametrize("times, match", [
    ([5.0, 5.0005], r"wall\.stiffness\.switch_times_s\[1\]: 5\.0005 s is 0\.000499999\d* s after "
                    r"wall\.stiffness\.switch_times_s\[0\] = 5 s; switches must be at least one control period"),
    ([10.0], r"wall\.stiffness\.switch_times_s\[0\]: 10 s is not strictly inside the episode \(0, duration_s = 10\) s"),
    ([1.0 + 1e-4 * i for i in range(MAX_LIST_LENGTH + 1)],
     rf"wall\.stiffness\.(k_e_n_per_m|switch_times_s): expected at most {MAX_LIST_LENGTH} numbers"),
])
def test_stiffness_switches_follow_the_same_rule(times, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(scenario_dict(wall=_piecewise(times)))
    assert load_scenario(scenario_dict(wall=_piecewise([3.0, 6.0]))).wall.stiffness(7.0) == 1e4


@pytest.mark.parametrize("family, match", [
    ({"force_kinds": {"step": {"ratio": 1.2, "switch_time_fraction": 1.0}}},
     r"family\.force_kinds\.step\.switch_time_fraction: must be < 1, got 1"),
    ({"force_kinds": {"step": {"ratio": 1.2, "switch_time_fraction": [0.0, 0.5]}}},
     r"family\.force_kinds\.step\.switch_time_fraction\[0\]: must be > 0, got 0"),
    ({"stiffness_switch_time_fraction": [0.5, 1.0]}, r"family\.stiffness_switch_time_fraction\[1\]: must be < 1, got 1"),
])
def test_family_switch_fractions_lie_inside_the_episode(family, match):
    cfg = read_yaml(config_files.config_path("scenarios", "random", "train.yaml"))
    cfg["family"].update(family)
    with pytest.raises(ConfigError, match=match):
        load_scenario(cfg)


# ---------------------------------------------------------------------- a number is a number
@pytest.mark.parametrize("value, match", [
    ('"40"', r"force\.f_d_n: expected a number, got the string '40' \(write numbers unquoted\)"),
    ('"4_0"', r"force\.f_d_n: expected a number, got the string '4_0'"),
    ("4_0", r"force\.f_d_n: expected a number, got the string '4_0'"),
    ("true", r"force\.f_d_n: expected a number, got True"),
    ("yes", r"force\.f_d_n: expected a number, got the string 'yes'"),
    ("[40]", r"force\.f_d_n: expected a number, got \[40\]"),
    ("1" * 5000, r"an integer of 5000 digits is too long"),
])
def test_quoted_numbers_and_bools_are_not_numbers(tmp_path, value, match):
    path = tmp_path / "sc.yaml"
    path.write_text("wall: {x_e_m: 0.4, stiffness: {kind: constant, k_e_n_per_m: 1e4}}\n"
                    f"force: {{kind: constant, f_d_n: {value}}}\nx_d_m: 0.42\n")
    with pytest.raises(ConfigError, match=match) as exc:
        load_scenario(str(path))
    assert str(exc.value).startswith(f"{path}: ") and "\n" not in str(exc.value)


def test_unquoted_exponents_are_numbers(tmp_path):
    """YAML 1.2: ``1e4`` (no dot, no sign) is a float, where PyYAML's YAML 1.1 read it as a string."""
    path = tmp_path / "sc.yaml"
    path.write_text("wall: {x_e_m: 0.4, stiffness: {kind: constant, k_e_n_per_m: 1e4}}\n"
                    "force: {kind: constant, f_d_n: 5e1}\nx_d_m: .42\n")
    sc = load_scenario(str(path))
    assert (sc.wall.stiffness(0.0), sc.force(0.0), sc.x_d_m) == (1e4, 50.0, 0.42)


def test_a_number_in_a_dict_is_a_number():
    with pytest.raises(ConfigError, match=r"^paper/fig6: x_d_m: expected a number, got the string '0\.42'"):
        load_scenario(scenario_dict(x_d_m="0.42"))
    with pytest.raises(ConfigError, match=r"control_hz: expected an integer, got '500'"):
        load_scenario(scenario_dict(control_hz="500"))
    with pytest.raises(ConfigError, match=r"duration_s: expected a number, got False"):
        load_scenario(scenario_dict(duration_s=False))


def test_integer_keys_are_unknown_keys_not_a_type_error(tmp_path):
    path = tmp_path / "sc.yaml"
    path.write_text("wall: {x_e_m: 0.4, 1: 2, stiffness: {kind: constant, k_e_n_per_m: 1e4}}\n"
                    "force: {kind: constant, f_d_n: 50}\nx_d_m: 0.42\n")
    with pytest.raises(ConfigError, match=r"wall: unknown key\(s\) \[1\]"):
        load_scenario(str(path))


# ---------------------------------------------------------------------- a name is a non-empty string
@pytest.mark.parametrize("name, match", [
    ("[a, b]", r"name: expected a non-empty string, got \['a', 'b'\]"),
    ('""', r"name: expected a non-empty string, got ''"),
    ('"  "', r"name: expected a non-empty string, got '  '"),
    ("7", r"name: expected a non-empty string, got 7"),
    ("null", r"name: expected a non-empty string, got None"),
    ('"a\\nb"', r"name: expected a string of printable characters on one line, got 'a\\nb'"),
])
def test_suite_name_is_a_non_empty_string(tmp_path, name, match):
    with pytest.raises(ConfigError, match=match):
        load_suite(_suite_file(tmp_path, _suite_text(name=name)))


def test_empty_suite_name_exits_2(tmp_path, capsys):
    path = _suite_file(tmp_path, _suite_text(name='""'))
    _refused(["eval", "pure_impedance:paper", "--suite", str(path), "--quiet", "--out", str(tmp_path / "r.json")],
             capsys, r"s\.yaml: name: expected a non-empty string, got ''")


@pytest.mark.parametrize("field, value, match", [
    ("description", 5, r"description: expected a string, got 5"),
    ("generated_by", ["x"], r"generated_by: expected a string, got \['x'\]"),
    ("version", '"1"', r"version: expected an integer, got '1'"),
    ("version", "true", r"version: expected an integer, got True"),
])
def test_suite_fields_have_their_types(tmp_path, field, value, match):
    text = _suite_text() if field != "version" else _suite_text().replace("version: 1", f"version: {value}")
    if field != "version":
        text += f"{field}: {json.dumps(value)}\n"
    with pytest.raises(ConfigError, match=match):
        load_suite(_suite_file(tmp_path, text))


@pytest.mark.parametrize("name, match", [
    (["a", "b"], r"^<dict>: name: expected a non-empty string, got \['a', 'b'\]$"),
    ("", r"^<dict>: name: expected a non-empty string, got ''$"),
])
def test_scenario_name_is_a_non_empty_string(name, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario({**scenario_dict(), "name": name})
    with pytest.raises(ConfigError, match=r"description: expected a string, got \[1\]"):
        load_scenario({**scenario_dict(), "description": [1]})


def test_build_suite_refuses_an_empty_name():
    with pytest.raises(ConfigError, match=r"^name: expected a non-empty string, got ''$"):
        suites.build_suite("", "random/train", 1, 0, [0], 1, "")


def test_repeated_scenario_name_names_both_entries(tmp_path):
    path = _suite_file(tmp_path, _suite_text(scenarios='["paper/fig6", "paper/fig7", "paper/fig6"]'))
    with pytest.raises(ConfigError, match=r"scenarios\[2\]: name 'paper/fig6' repeats scenarios\[0\]"):
        load_suite(path)


# ---------------------------------------------------------------------- nesting and size
def test_deep_nesting_is_a_one_line_error(tmp_path):
    depth = MAX_YAML_DEPTH + 8
    path = _suite_file(tmp_path, _suite_text(extra=f"description: {'[' * depth}x{']' * depth}\n"))
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(path))}: line 5, column {MAX_YAML_DEPTH + 13}: nested "
                                          rf"too deeply \(more than {MAX_YAML_DEPTH} levels of lists and mappings\)$"):
        load_suite(path)
    ok = MAX_YAML_DEPTH - 1  # under the document's own mapping
    assert read_yaml(_suite_file(tmp_path, f"d: {'[' * ok}1{']' * ok}\n", "ok.yaml"))["d"] is not None


@pytest.mark.parametrize("deep", [2000, 200_000])
def test_nesting_far_beyond_the_bound_is_refused(tmp_path, deep):
    path = _suite_file(tmp_path, "a: " + "{b: " * deep + "1" + "}" * deep + "\n")
    with pytest.raises(ConfigError, match=r"nested too deeply|exceeded maximum nesting depth"):
        load_suite(path)


def test_a_huge_list_fails_in_seconds_not_minutes(tmp_path):
    """A 4 MiB file of seeds (about 1.4 million values): refused at MAX_YAML_NODES, quickly."""
    n = (config_files.MAX_YAML_BYTES - 100) // 3
    path = _suite_file(tmp_path, _suite_text(seeds="[" + ", ".join(["0"] * n) + "]"))
    assert path.stat().st_size <= config_files.MAX_YAML_BYTES
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"more than {MAX_YAML_NODES} values \(lists, mappings and scalars\)$"):
        load_suite(path)
    assert time.perf_counter() - t0 < 20.0  # about 1 s with libyaml; it took minutes before


def test_a_file_over_the_size_bound_is_refused_unread(tmp_path):
    path = _suite_file(tmp_path, "# " + "x" * config_files.MAX_YAML_BYTES + "\n" + _suite_text())
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"larger than the {config_files.MAX_YAML_BYTES} bytes a config may have$"):
        load_suite(path)
    assert time.perf_counter() - t0 < 1.0


def test_an_alias_bomb_suite_is_refused(tmp_path):
    path = _suite_file(tmp_path, _suite_text(scenarios="&s [paper/fig6]", extra="description: *s\n"))
    with pytest.raises(ConfigError, match=r"YAML anchor 's' refused"):
        load_suite(path)


def test_node_bound_leaves_room_for_large_suites():
    shipped = read_yaml(config_files.config_path("suites", "dev.yaml"))

    def count(node):
        inner = node.values() if isinstance(node, dict) else node if isinstance(node, list) else ()
        return 1 + sum(count(v) + isinstance(node, dict) for v in inner)
    assert MAX_YAML_NODES >= 50 * count(shipped)


def test_shipped_configs_read_as_before():
    """Every shipped YAML reads to the same values, of the same types, as PyYAML's own safe loader: the
    YAML 1.2 reading changes nothing shipped (and so no suite's content hash)."""
    def same(a, b):
        if type(a) is not type(b):
            return False
        if isinstance(a, dict):
            return list(a) == list(b) and all(same(a[k], b[k]) for k in a)
        if isinstance(a, list):
            return len(a) == len(b) and all(map(same, a, b))
        return a == b
    files = sorted(config_files.CONFIG_ROOT.rglob("*.y*ml"))
    assert len(files) >= 15
    for path in files:
        assert same(read_yaml(path), yaml.safe_load(path.read_text())), path


@pytest.mark.parametrize("text", [
    "a: " + "[" * 40 + "]" * 40, "a: &x 1\n", "a: 1\na: 2\n", "a: [" + ", ".join(["0"] * 1001) + "]\n",
    "a: [1e4, 010, 0x1f, 4_0, yes, ~, '7', 1:30]\n",
])
def test_pure_python_and_libyaml_loaders_agree(text, monkeypatch):
    """Where PyYAML is built without libyaml, its own parser gives the same values and the same errors."""
    monkeypatch.setattr(config_files, "MAX_YAML_NODES", 1000)  # the pure Python parser is slow
    def load(loader):
        try:
            return yaml.load(text, Loader=loader)  # noqa: S506 - the strict SafeConstructor loaders
        except yaml.YAMLError as exc:
            return config_files._one_line(exc)
    got = load(config_files._PyStrictLoader)
    assert got == load(config_files._StrictLoader)
    if text.startswith("a: [1e4"):
        assert got == {"a": [1e4, 10, 31, "4_0", "yes", None, "7", "1:30"]}
    else:
        assert isinstance(got, str) and re.search(r"nested too deeply|refused|duplicated key|more than", got)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.one_of(st.text(), st.from_regex(r"[-+]?(0o|0x)?[0-9]*\.?[0-9]*([eE][-+]?[0-9]+)?", fullmatch=True)))
def test_a_string_written_reads_back_a_string(text):
    """What :func:`dump_yaml` writes (suites, by ``fti suite build``) reads back equal: ``yaml.safe_dump`` writes
    ``1e4`` or ``0o17`` plain, which YAML 1.2 reads as numbers."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.yaml"
        path.write_text(config_files.dump_yaml({"a": [text]}), encoding="utf-8")
        assert read_yaml(path) == {"a": [text]}


def test_a_built_suite_reads_back(tmp_path):
    """A suite named and described like numbers, written by write_suite, loads with its name and text."""
    cfg = {"name": "1e4", "version": 1, "description": "0o17", "seeds": [0], "scenarios": ["paper/fig6"]}
    suite = load_suite(suites.write_suite(cfg, tmp_path / "n.yaml"))
    assert (suite.name, suite.description) == ("1e4", "0o17")


def test_shipped_suite_hashes_are_unchanged():
    """The content hashes of the shipped suites as published (every results file names one)."""
    for name, expected in (("paper", "910693302adc830a"), ("dev", "f01e9e974163232e"), ("test", "2e4aec26c1914c02")):
        suite = load_suite(name)
        assert suites.suite_hash(suite.scenarios, suite.seeds) == expected, name


# ---------------------------------------------------------------------- exact values in messages
def test_exact_shows_every_digit():
    assert [exact(v) for v in (0.5000001, 50.0, 1e9, 0.1, np.float64(0.30000000000000004), 7, -0.0)] == [
        "0.5000001", "50", "1e+09", "0.1", "0.30000000000000004", "7", "-0"]
    assert exact(10**5000).startswith("an integer of more than")
    assert float(exact(math.pi)) == math.pi


@pytest.mark.parametrize("changes, match", [
    ({"x_d_m": 0.6000001}, r"x_d_m: must be <= 0\.6, got 0\.6000001$"),
    ({"initial": {"kind": "approach", "gap_m": 0.0500001}}, r"initial\.gap_m: must be <= 0\.05, got 0\.0500001$"),
    ({"force": {"kind": "constant", "f_d_n": 300.0000001}},
     r"force: max f_d 300\.0000001 N must be below safety_force_n = 300 N$"),
    ({"force": {"kind": "sine", "mean_n": 50.0, "amplitude_n": 10.0, "frequency_hz": 50.0000001}},
     r"force\.frequency_hz: 50\.0000001 Hz exceeds control_hz / 10 = 50 Hz"),
    ({"sensor": {"bias_n": 300.0000001}}, r"sensor\.bias_n: \|300\.0000001\| N must be below safety_force_n = 300 N"),
    ({"duration_s": 60.0000001}, r"duration_s: must be <= 60, got 60\.0000001$"),
])
def test_messages_show_the_value_unrounded(changes, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(scenario_dict(**changes))


def test_cli_shows_the_field_and_the_exact_value(tmp_path, capsys):
    path = tmp_path / "near.yaml"
    path.write_text(yaml.safe_dump({**scenario_dict(x_d_m=0.6000001), "name": "near"}))
    _refused(["eval", "pure_impedance:paper", "--scenario", str(path), "--quiet", "--out", str(tmp_path / "r.json")],
             capsys, rf"{re.escape(str(path))}: x_d_m: must be <= 0\.6, got 0\.6000001$")


def test_gains_errors_show_the_value_unrounded():
    from baselines.lee_buss import LeeBuss

    with pytest.raises(ConfigError, match=r"^gains\.k_f: must be >= 0, got -5e-07$"):
        LeeBuss.PRESETS["paper"].replace(k_f=-0.0000005)
    with pytest.raises(ConfigError, match=r"^gains\.m_kg: must be > 0, got -0\.5000001$"):
        LeeBuss.PRESETS["paper"].replace(m_kg=-0.5000001)


# ---------------------------------------------------------------------- property: suite YAML
_GOOD_ENTRIES = {  # entry (as YAML text) -> the scenario name it gives
    '"paper/fig6"': "paper/fig6", '"paper/fig7"': "paper/fig7",
    "paper/fig8": "paper/fig8",
    "custom": "c/9",  # a full mapping, replaced below
}
_BAD_ENTRIES = ['"random/train"', '"paper/nope"', "12", "[paper/fig6]", "quoted", "close", "unnamed"]


def _entry_text(key: str) -> str:
    """A suite entry as YAML flow text (JSON is YAML 1.2 flow text)."""
    fig9 = scenario_dict("paper/fig9")
    if key == "custom":
        return json.dumps({**fig9, "name": "c/9"})
    if key == "quoted":  # a quoted number inside an otherwise valid mapping
        return json.dumps({**fig9, "name": "c/q", "x_d_m": "0.42"})
    if key == "close":  # f_d switches 1 ms apart at a 2 ms control period
        return json.dumps({**fig9, "name": "c/c", "force": _step([4.0, 4.001])})
    if key == "unnamed":
        return json.dumps({**fig9, "name": ""})
    return key


_SEED_TOKENS = {  # a seed as written -> its value, or None where it is not an integer >= 0
    "0": 0, "1": 1, "7": 7, "010": 10, "0x10": 16, "0o7": 7, "+2": 2, "10": 10,
    "-1": None, '"3"': None, "4_0": None, "1e2": None, "2.0": None, "true": None, "yes": None, "null": None,
}
_GOOD_SEEDS = [t for t, v in _SEED_TOKENS.items() if v is not None]
_any_names = st.one_of(st.text(st.characters(max_codepoint=0xFFFF, exclude_categories=("Cs",)), max_size=8),
                       st.sampled_from(["", " ", "x\ty", "a\nb"]), st.lists(st.text(max_size=3), max_size=2),
                       st.integers(-2, 2), st.none())
_FIELDS = {  # field -> (a strategy of valid values, a strategy of any values), both as YAML text
    "name": (st.sampled_from(["dev", "paper/x", "a b", "\u00e9t\u00e9", "x" * 40]).map(json.dumps),
             _any_names.map(json.dumps)),
    "version": (st.sampled_from(["1", "3", "12"]), st.sampled_from(["1", "3", "0", "-1", '"1"', "true", "1.0", "[1]"])),
    "seeds": (st.lists(st.sampled_from(_GOOD_SEEDS), min_size=1, max_size=4, unique_by=_SEED_TOKENS.get),
              st.lists(st.sampled_from(sorted(_SEED_TOKENS)), max_size=5)),
    "scenarios": (st.lists(st.sampled_from(sorted(_GOOD_ENTRIES)), min_size=1, max_size=3, unique=True),
                  st.lists(st.sampled_from(sorted(_GOOD_ENTRIES) + _BAD_ENTRIES), max_size=3)),
    "description": (st.sampled_from(['""', '"d"', "plain text", '"40"']),  # the description nested in lists:
                    st.integers(0, MAX_YAML_DEPTH + 20).map(lambda n: "[" * n + '"d"' + "]" * n)),
}
_PROPERTY = settings(max_examples=150, deadline=None, derandomize=True,
                     suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _is_valid(field: str, value) -> bool:
    """The oracle: is this field's YAML text valid?"""
    if field == "name":
        name = json.loads(value)
        return isinstance(name, str) and bool(name.strip()) and name.isprintable()
    if field == "version":
        return value in ("1", "3", "12")
    if field == "seeds":
        values = [_SEED_TOKENS[t] for t in value]
        return bool(values) and None not in values and len(set(values)) == len(values)
    if field == "scenarios":
        names = [_GOOD_ENTRIES.get(e) for e in value]
        return bool(names) and None not in names and len(set(names)) == len(names)
    return not value.startswith("[")  # a description is a string


@st.composite
def suite_texts(draw):
    """A suite YAML and whether it is valid: every field valid but at most one, drawn from anything (and
    perhaps valid all the same: the oracle says)."""
    odd = draw(st.sampled_from([None, *_FIELDS]))
    fields = {f: draw(strategies[f == odd]) for f, strategies in _FIELDS.items()}
    valid = all(_is_valid(f, v) for f, v in fields.items())
    seeds = [_SEED_TOKENS[t] for t in fields["seeds"]]
    text = (f"name: {fields['name']}\nversion: {fields['version']}\nseeds: [{', '.join(fields['seeds'])}]\n"
            f"scenarios: [{', '.join(_entry_text(e) for e in fields['scenarios'])}]\n"
            f"description: {fields['description']}\n")
    return text, valid, seeds


@_PROPERTY
@given(suite_texts())
def test_a_suite_yaml_is_accepted_iff_valid_and_refused_only_with_a_config_error(case):
    text, valid, seeds = case
    event("valid" if valid else "invalid")
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            suite = load_suite(path)
        except ConfigError as exc:
            assert not valid, (text, exc)
            assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
            return
    assert valid, text
    assert suite.seeds == tuple(seeds) and len(set(suite.seeds)) == len(suite.seeds)


@_PROPERTY
@given(st.lists(st.integers(0, 30), min_size=1, max_size=12), st.lists(st.booleans(), min_size=12, max_size=12))
def test_suite_seeds_as_numbers_or_strings(seeds, quoted):
    """Each seed written as a number or as a quoted number: accepted iff none is quoted and none repeats."""
    tokens = [f'"{s}"' if q else str(s) for s, q in zip(seeds, quoted)]
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "s.yaml"
        path.write_text(_suite_text(seeds=f"[{', '.join(tokens)}]"))
        valid = not any(quoted[:len(seeds)]) and len(set(seeds)) == len(seeds)
        try:
            assert load_suite(path).seeds == tuple(seeds) and valid
        except ConfigError as exc:
            assert not valid, exc
            assert re.search(r"seeds\[\d+\]: (expected an integer, got '\d+'|seed \d+ repeats)", str(exc)), exc
