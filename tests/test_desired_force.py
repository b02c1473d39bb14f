"""Desired-force kinds (fti_env.desired_force): f_d(t) against hand values, the registry's errors, the family
draws against their YAML ranges, and the shipped suites redrawn from their families bit for bit."""

from __future__ import annotations

import dataclasses
import math
import shlex
from typing import ClassVar

import numpy as np
import pytest
import yaml

from fti_env import desired_force
from fti_env.config_files import config_path, read_yaml
from fti_env.desired_force import DesiredForce, force_kinds
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError


def _cfg(force: dict) -> dict:
    cfg = load_scenario("paper/fig6").to_config()
    cfg["force"] = force
    return cfg


@pytest.mark.parametrize("force, samples", [
    ({"kind": "constant", "f_d_n": 30.0}, [(0.0, 30.0), (9.9, 30.0)]),
    # right-continuous at the switch: 20 N before 2 s, 40 N from 2 s, 10 N from 5 s
    ({"kind": "step", "f_d_n": [20.0, 40.0, 10.0], "switch_times_s": [2.0, 5.0]},
     [(1.999, 20.0), (2.0, 40.0), (4.9, 40.0), (5.0, 10.0)]),
    # 20 -> 60 N over [1, 3] s: 20 before, 40 at the midpoint 2 s, 60 after
    ({"kind": "ramp", "from_n": 20.0, "to_n": 60.0, "start_s": 1.0, "end_s": 3.0},
     [(0.5, 20.0), (2.0, 40.0), (2.5, 50.0), (4.0, 60.0)]),
    # 50 + 10 sin(2 pi 0.5 t): 60 at t = 0.5 s (a quarter period), 40 at 1.5 s
    ({"kind": "sine", "mean_n": 50.0, "amplitude_n": 10.0, "frequency_hz": 0.5},
     [(0.0, 50.0), (0.5, 60.0), (1.5, 40.0)]),
])
def test_each_kind_against_hand_values_and_round_trip(force, samples):
    f = DesiredForce.from_config(force)
    for t, expected in samples:
        assert f(t) == pytest.approx(expected, abs=1e-12), t
    assert f.max_n() == pytest.approx(max(f(t) for t in np.linspace(0.0, 10.0, 20001)), abs=1e-6)
    assert f.to_config() == force
    assert DesiredForce.from_config(f.to_config()) == f
    sc = Scenario.from_config(_cfg(force))
    assert sc.force == f and Scenario.from_config(sc.to_config()) == sc


@pytest.mark.parametrize("force, match", [
    ({"kind": "triangle", "f_d_n": 3.0},
     r"^force\.kind: 'triangle' is not one of \['constant', 'step', 'ramp', 'sine'\]"),
    ({"f_d_n": 3.0}, r"^force: expected a mapping with 'kind' \(one of \['constant', 'step', 'ramp', 'sine'\]\)"),
    ({"kind": "constant"}, r"f_d_n"),
    ({"kind": "constant", "f_d_n": 3.0, "f_dn": 4.0}, r"f_dn"),
    ({"kind": "step", "f_d_n": [1.0, 2.0], "switch_times_s": [1.0, 2.0]}, r"one more f_d_n value"),
    ({"kind": "ramp", "from_n": 1.0, "to_n": 2.0, "start_s": 2.0, "end_s": 1.0}, r"force\.end_s: must be > start_s"),
    ({"kind": "sine", "mean_n": 10.0, "amplitude_n": 10.0, "frequency_hz": 1.0}, r"force\.amplitude_n: must be <"),
])
def test_bad_force_configs_name_the_field(force, match):
    with pytest.raises(ConfigError, match=match):
        DesiredForce.from_config(force)


def _family(tmp_path, name="train", **family):
    cfg = read_yaml(config_path("scenarios") / "random" / f"{name}.yaml")
    cfg["family"].update(family)
    path = tmp_path / "fam.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


@pytest.mark.parametrize("force_kinds_cfg, match", [
    ({"sawtooth": {}}, r"family\.force_kinds: 'sawtooth' is not one of \['constant', 'step', 'ramp', 'sine'\]"),
    ({"step": {"ratio": [0.5, 1.5]}}, r"family\.force_kinds\.step.*switch_time_fraction"),
    ({"sine": {"amplitude_ratio": 1.0, "frequency_hz": [0.2, 1.0]}},
     r"family\.force_kinds\.sine\.amplitude_ratio: must be < 1"),
    ({"step": {"ratio": [1.5, 0.5], "switch_time_fraction": 0.5}}, r"family\.force_kinds\.step\.ratio: .*low <= high"),
    ({"ramp": {"ratio": 1.0, "start_fraction": [0.2, 0.6], "end_fraction": [0.5, 0.9]}},
     r"family\.force_kinds\.ramp\.end_fraction: every end must be after every start"),
    ([], r"family\.force_kinds: expected a non-empty mapping"),
])
def test_bad_family_force_ranges_are_clear_errors(tmp_path, force_kinds_cfg, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(_family(tmp_path, force_kinds=force_kinds_cfg))


@pytest.mark.parametrize("family", ["train", "test"])
def test_family_draws_stay_inside_the_yaml_ranges(family):
    """Each drawn force, read back, against the family file's own ranges (read here from the YAML)."""
    raw = read_yaml(config_path("scenarios") / "random" / f"{family}.yaml")["family"]
    ranges, (f_lo, f_hi) = raw["force_kinds"], raw["f_d_n"]
    fam = load_scenario(f"random/{family}")
    duration = fam.sample(np.random.default_rng(0)).duration_s

    def inside(value, r, tol=0.0):
        lo, hi = (r, r) if not isinstance(r, list) else r
        return lo - tol <= value <= hi + tol

    rng, seen = np.random.default_rng(3), set()
    for _ in range(400):
        sc = fam.sample(rng)
        f, r = sc.force, ranges[sc.force.kind]
        seen.add(f.kind)
        if f.kind == "constant":
            assert f_lo <= f.f_d_n <= f_hi
        elif f.kind == "step":
            a, b = f.f_d_n
            assert f_lo <= a <= f_hi and inside(b / a, r["ratio"], 1e-12)
            assert inside(f.switch_times_s[0] / duration, r["switch_time_fraction"], 0.0005 / duration)
        elif f.kind == "ramp":
            assert f_lo <= f.from_n <= f_hi and inside(f.to_n / f.from_n, r["ratio"], 1e-12)
            assert inside(f.start_s / duration, r["start_fraction"], 1e-12)
            assert inside(f.end_s / duration, r["end_fraction"], 1e-12)
        else:
            assert f_lo <= f.mean_n <= f_hi and inside(f.amplitude_n / f.mean_n, r["amplitude_ratio"], 1e-12)
            assert inside(f.frequency_hz, r["frequency_hz"])
        if sc.wall.stiffness.switch_times_s:
            assert inside(sc.wall.stiffness.switch_times_s[0] / duration, raw["stiffness_switch_time_fraction"],
                          0.0005 / duration)
    assert seen == set(ranges)


@pytest.mark.parametrize("suite", ["dev", "test"])
def test_shipped_suites_are_what_their_families_draw(suite):
    """The v2 suites were drawn from the families by ``fti suite build`` (their ``generated_by`` line): the same
    command today draws the same scenarios, bit for bit, so the families' draws have not changed."""
    from fti.suites import build_suite

    shipped = read_yaml(config_path("suites") / f"{suite}.yaml")
    words = shlex.split(shipped["generated_by"].split(" (")[0])
    assert words[:3] == ["fti", "suite", "build"]
    opts, key = {}, None
    for w in words[4:]:
        if w.startswith("--"):
            key = w[2:]
            opts[key] = []
        else:
            opts[key].append(w)
    rebuilt = build_suite(words[3], opts["family"][0], int(opts["n"][0]), int(opts["seed"][0]),
                          [int(s) for s in opts["seeds"]], int(opts["version"][0]), shipped["description"])
    assert rebuilt["scenarios"] == shipped["scenarios"]


def test_adding_a_kind_is_one_class_and_its_yaml_ranges(tmp_path):
    """A square wave registered here (and removed after) works in scenarios and families."""

    @dataclasses.dataclass(frozen=True)
    class Square(DesiredForce):
        mean_n: float
        amplitude_n: float
        period_s: float

        kind: ClassVar[str] = "square"
        DRAW_LIMITS: ClassVar = {"period_s": {"low": 0.1, "high": 10.0}}

        @classmethod
        def _parse(cls, c, f):
            return cls(float(c["mean_n"]), float(c["amplitude_n"]), float(c["period_s"]))

        def __call__(self, t_s):
            return self.mean_n + (self.amplitude_n if math.fmod(t_s, self.period_s) < self.period_s / 2
                                  else -self.amplitude_n)

        def max_n(self):
            return self.mean_n + self.amplitude_n

        @classmethod
        def draw(cls, ranges, f_d_n, duration_s, rng):
            period = float(rng.uniform(*ranges["period_s"]))
            return {"kind": cls.kind, "mean_n": f_d_n, "amplitude_n": 0.1 * f_d_n, "period_s": period}

    desired_force.register_force(Square)
    try:
        fam = load_scenario(_family(tmp_path, force_kinds={"square": {"period_s": [0.5, 2.0]}}))
        sc = fam.sample(np.random.default_rng(0))
        assert sc.force.kind == "square" and 0.5 <= sc.force.period_s <= 2.0
        assert sc.force(0.0) == pytest.approx(1.1 * sc.force.mean_n)
        assert Scenario.from_config(sc.to_config()) == sc
    finally:
        desired_force._FORCES.pop("square")
    assert "square" not in force_kinds()
