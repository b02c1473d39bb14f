"""The wall as one object: profile kinds from a registry, their draws from the family YAML,
one contact model built at a time."""

import math

import gymnasium as gym
import numpy as np
import pytest
import yaml

from conftest import scenario_dict
from fti_env import observation
from fti_env.config_files import config_path, read_yaml
from fti_env.contact import CONTACT_MODELS, MujocoWallContact, SpringWallContact
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError
from fti_env.wall_profile import WallProfile, profile_class, profile_kinds

KINDS = profile_kinds()


def test_registry_holds_the_documented_kinds():
    assert set(KINDS) == {"flat", "indent", "burr", "tilt", "sinusoid", "step"}
    for kind in KINDS:
        assert profile_class(kind).kind == kind


@pytest.mark.parametrize("kind", KINDS)
def test_defaults_round_trip_and_slope_is_the_derivative_away_from_kinks(kind):
    prof = WallProfile.from_config({"kind": kind})
    assert WallProfile.from_config(prof.to_config()) == prof
    assert set(prof.to_config()) == {"kind", *profile_class(kind).param_names()}
    kinks = np.array(prof.kinks())
    assert np.all(np.diff(kinks) > 0)
    h = 1e-6
    for s in np.linspace(-0.05, 0.45, 501):
        if kinks.size and np.min(np.abs(kinks - s)) < 10 * h:
            continue
        numeric = (prof.offset(s + h) - prof.offset(s - h)) / (2 * h)  # central difference, error O(h^2)
        assert prof.slope(s) == pytest.approx(numeric, abs=1e-6), s
    for k in kinks:  # at a kink the one-sided slopes (or the offsets) differ
        left = (prof.offset(k - h) - prof.offset(k - 2 * h)) / h
        right = (prof.offset(k + 2 * h) - prof.offset(k + h)) / h
        assert abs(left - right) > 1e-3 or abs(prof.offset(k + h) - prof.offset(k - h)) > 1e-6


@pytest.mark.parametrize("make", [
    lambda: WallProfile.from_config({"kind": "bump"}),
    lambda: Scenario.from_config(scenario_dict("paper/fig6", wall={
        "x_e_m": 0.4, "profile": {"kind": "bump"}, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}})),
])
def test_unknown_kind_is_a_config_error_naming_the_kinds(make):
    with pytest.raises(ConfigError, match=r"wall\.profile\.kind: 'bump' is not one of \['flat', 'indent'"):
        make()


def _family(tmp_path, profiles):
    cfg = read_yaml(config_path("scenarios") / "random" / "train.yaml")
    cfg["family"]["profiles"] = profiles
    path = tmp_path / "fam.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


@pytest.mark.parametrize("profiles, match", [
    ({"bump": {}}, r"family\.profiles: 'bump' is not one of"),
    (["flat", "step"], r"family\.profiles: expected a non-empty mapping"),
    ({"indent": {"depth": [0.001, 0.002]}}, r"family\.profiles\.indent: unknown key\(s\) \['depth'\]"),
    ({"indent": {"depth_m": [0.002, 0.001]}}, r"family\.profiles\.indent\.depth_m: expected \[low, high\]"),
])
def test_bad_family_profiles(tmp_path, profiles, match):
    with pytest.raises(ConfigError, match=match):
        load_scenario(_family(tmp_path, profiles))


def test_family_draws_follow_the_yaml_ranges(tmp_path):
    """Draws stay inside the ranges written in the file; a fixed value is kept; a missing one is the default."""
    path = _family(tmp_path, {"indent": {"depth_m": [0.003, 0.004], "center_m": 0.15},
                              "tilt": {"slope": [-0.01, 0.02]}})
    fam = load_scenario(path)
    rng = np.random.default_rng(5)
    seen = set()
    for _ in range(60):
        p = fam.sample(rng).wall.profile
        seen.add(p.kind)
        if p.kind == "indent":
            assert 0.003 <= p.depth_m <= 0.004 and p.center_m == 0.15
            assert p.half_width_m == WallProfile.from_config({"kind": "indent"}).half_width_m
        else:
            assert -0.01 <= p.slope(0.0) <= 0.02
    assert seen == {"indent", "tilt"}


def test_shipped_families_draw_every_kind_they_list():
    for name in ("random/train", "random/test"):
        fam = load_scenario(name)
        ranges = read_yaml(config_path("scenarios") / f"{name}.yaml")["family"]["profiles"]
        rng = np.random.default_rng(0)
        drawn = [fam.sample(rng).wall.profile for _ in range(120)]
        assert {p.kind for p in drawn} == set(ranges)
        for p in drawn:
            for key, value in p.to_config().items():
                if key != "kind" and isinstance(ranges[p.kind].get(key), list):
                    lo, hi = ranges[p.kind][key]
                    assert lo <= value <= hi


def test_only_the_scenarios_contact_model_is_built():
    spring = scenario_dict("paper/fig6")
    native = scenario_dict("paper/fig6", wall={**spring["wall"], "contact": "mujoco"})
    assert set(CONTACT_MODELS) == {"spring", "mujoco"}
    env = gym.make("FTI/ForceTracking-v0", scenario=spring).unwrapped
    env.reset(seed=0)
    assert isinstance(env.wall.contact, SpringWallContact)
    flag = int(__import__("mujoco").mjtDisableBit.mjDSBL_CONTACT)
    assert env.model.opt.disableflags & flag  # native contact stays off
    env.reset(seed=0, options={"scenario": native})
    assert isinstance(env.wall.contact, MujocoWallContact)
    assert not env.model.opt.disableflags & flag
    assert np.all(env.model.actuator_biasprm[env.model.actuator("wall_spring").id, :3] == 0.0)  # spring off
    for _ in range(200):
        *_, info = env.step(np.array([(0.41 - spring["x_d_m"]) / -0.2], np.float32))
    assert info["f_true_n"] > 0.0
    env.reset(seed=0, options={"scenario": spring})
    assert isinstance(env.wall.contact, SpringWallContact) and env.model.opt.disableflags & flag


def test_observation_is_written_by_name_through_one_layout():
    out = np.zeros(observation.SIZE, np.float32)
    values = {name: float(i) for i, name in enumerate(observation.FIELDS)}
    observation.write(out, values)
    assert observation.as_dict(out) == values
    with pytest.raises(KeyError, match="observation fields"):
        observation.write(out, {k: v for k, v in values.items() if k != "phase"})
    with pytest.raises(KeyError, match="observation fields"):
        observation.write(out, {**values, "f": 0.0})


def test_tilt_keeps_its_config_name():
    p = WallProfile.from_config({"kind": "tilt", "slope": -0.02})
    assert p.to_config() == {"kind": "tilt", "slope": -0.02}
    assert p.offset(0.1) == pytest.approx(-0.002) and p.slope(0.3) == -0.02
    assert math.isclose(p.params["slope"], -0.02)


def _record_applied_forces(monkeypatch, env):
    """Wrap mj_step2 to record, for every physics substep, its start time, the tool tip's (x, z) and
    the force the wall actuator applied during it (MuJoCo computes actuation at the substep's start)."""
    import mujoco

    act = env.model.actuator("wall_spring").id
    site = env.model.site("tool_tip").id
    rows = []
    orig = mujoco.mj_step2

    def step2(m, d):
        t, (x, _, z) = d.time, d.site_xpos[site].copy()
        orig(m, d)
        rows.append((t, x, z, -d.actuator_force[act]))

    monkeypatch.setattr(mujoco, "mj_step2", step2)
    return rows


def _moving_press(profile, stiffness):
    return scenario_dict("paper/fig6", wall={"x_e_m": 0.4, "profile": profile, "stiffness": stiffness},
                         x_d_m=0.43, duration_s=6.0,
                         motion={"length_m": 0.4, "start_s": 0.5, "end_s": 5.5, "z_start_m": 0.3})


@pytest.mark.parametrize("case", ["switch", "switch_on_sample", "indent_edges"])
def test_applied_force_follows_the_true_wall_every_substep_and_is_the_reported_one(monkeypatch, case):
    """Issue 10.4: the wall force MuJoCo applies in every substep is k_e(t) max(0, x - x_e(s)) of the
    true schedule and profile at that substep's start (written out here independently of the code),
    and the force the env reports at a sample is the one applied from that instant."""
    if case.startswith("switch"):  # between two samples and two substeps; or exactly on sample 1500
        t_sw = 3.00025 if case == "switch" else 3.0
        stiffness = {"kind": "piecewise", "k_e_n_per_m": [2e4, 1e4], "switch_times_s": [t_sw]}
        profile = {"kind": "flat"}

        def true_force(t, x, s):
            return (2e4 if t < t_sw else 1e4) * max(0.0, x - 0.4)
    else:  # kinks at s = 0.1, 0.2, 0.3, crossed mid-step as the tool moves up the wall
        stiffness = {"kind": "constant", "k_e_n_per_m": 1e4}
        profile = {"kind": "indent", "depth_m": 0.005, "center_m": 0.2, "half_width_m": 0.1}

        def true_force(t, x, s):
            x_e = 0.4 + 0.005 * max(0.0, 1.0 - abs(s - 0.2) / 0.1)
            return 1e4 * max(0.0, x - x_e)
    env = gym.make("FTI/ForceTracking-v0", scenario=_moving_press(profile, stiffness)).unwrapped
    env.reset(seed=0)
    rows = _record_applied_forces(monkeypatch, env)
    reported = {}
    for _ in range(int(5.0 * 500)):
        _, _, term, _, info = env.step(np.array([0.1], np.float32))  # x_c = 0.41: 10 mm into the wall
        assert not term
        reported[round(info["t_s"] / 0.0005)] = info["f_true_n"]
    rows = np.array(rows)
    assert len(rows) == 4 * len(reported)  # every physics substep (2 kHz / 500 Hz) went through mj_step2
    expected = np.array([true_force(t, x, z - 0.3) for t, x, z, _ in rows])
    assert np.all(expected[len(rows) // 10:] > 0)  # pressing throughout
    np.testing.assert_allclose(rows[:, 3], expected, rtol=0, atol=1e-6)
    by_substep = {round(t / 0.0005): f for t, _, _, f in rows}
    for n, f in reported.items():  # the force reported at a sample is the one applied from it on
        if n in by_substep:
            assert f == pytest.approx(by_substep[n], abs=1e-9)
    if case == "switch":  # the switch shows up at the first substep after it, not a sample later
        i = int(np.searchsorted(rows[:, 0], t_sw))
        assert rows[i, 0] > t_sw > rows[i - 1, 0]
        assert rows[i - 1, 3] > 1.8 * rows[i, 3]
    if case == "switch_on_sample":  # the substep starting at the switch applies the new k_e, and so does the
        n = round(t_sw / 0.0005)  # force reported at that sample (the old one belongs to the sample before)
        i = int(np.argmin(np.abs(rows[:, 0] - t_sw)))
        assert rows[i, 0] == pytest.approx(t_sw, abs=1e-9) and n in reported and n - 4 in reported
        assert rows[i - 1, 3] > 1.8 * rows[i, 3]
        assert reported[n] == pytest.approx(rows[i, 3], abs=1e-9)
        assert reported[n - 4] > 1.8 * reported[n]


@pytest.mark.parametrize("cfg, match", [
    ({"kind": "sinusoid", "wavelength_m": 1e-6}, r"wall\.profile\.wavelength_m: must be >= 0\.01, got 1e-06"),
    ({"kind": "sinusoid", "amplitude_m": 0.01, "wavelength_m": 0.1},
     r"wall\.profile: the 'sinusoid' surface's steepest slope \|dx_e/ds\| is 0\.62831853\d* .*bound 0\.5"),
    ({"kind": "indent", "depth_m": 10.0}, r"wall\.profile\.depth_m: must be <= 0\.05, got 10"),
    ({"kind": "indent", "depth_m": 0.04, "half_width_m": 0.05}, r"steepest slope \|dx_e/ds\| is 0\.7999999\d* .*bound 0\.5"),
    ({"kind": "burr", "center_m": 5.0}, r"wall\.profile\.center_m: must be <= 1, got 5"),
    ({"kind": "step", "height_m": 1e300}, r"wall\.profile\.height_m: must be <= 0\.05, got 1e\+300"),
    ({"kind": "step", "ramp_slope": 0.0}, r"wall\.profile\.ramp_slope: must be > 0, got 0"),
    ({"kind": "step", "ramp_slope": 2.0}, r"wall\.profile\.ramp_slope: must be <= 0\.5, got 2"),
    ({"kind": "tilt", "slope": 0.6}, r"wall\.profile\.slope: must be <= 0\.5, got 0\.6"),
])
def test_profile_sizes_are_bounded(cfg, match):
    with pytest.raises(ConfigError, match=match):
        WallProfile.from_config(cfg)


def test_step_is_a_ramp_of_bounded_slope():
    p = WallProfile.from_config({"kind": "step", "height_m": 0.004, "position_m": 0.1, "ramp_slope": 0.2})
    # by hand: the ramp runs from s = 0.1 to 0.1 + 0.004 / 0.2 = 0.12, falling 0.2 m per m
    for s, delta in [(0.0, 0.0), (0.1, 0.0), (0.11, -0.002), (0.12, -0.004), (0.3, -0.004)]:
        assert p.offset(s) == pytest.approx(delta, abs=1e-15)
    assert p.slope(0.105) == -0.2 and p.slope(0.125) == 0.0 and p.slope(0.09) == 0.0
    assert p.kinks() == pytest.approx((0.1, 0.12))
    assert WallProfile.from_config({"kind": "step"}).ramp_slope == 0.1  # the documented default


@pytest.mark.parametrize("cfg", [
    {"kind": "flat"}, {"kind": "indent", "center_m": 0.05}, {"kind": "burr", "center_m": 0.38, "half_width_m": 0.3},
    {"kind": "tilt", "slope": -0.3}, {"kind": "sinusoid", "wavelength_m": 0.9, "phase_rad": 0.4},
    {"kind": "sinusoid", "amplitude_m": 0.003, "wavelength_m": 0.05, "phase_rad": -2.0},
    {"kind": "step", "position_m": 0.39}, {"kind": "step", "height_m": 0.0},
])
def test_max_slope_and_offset_against_a_dense_sweep(cfg):
    p = WallProfile.from_config(cfg)
    s = np.linspace(0.0, 0.4, 400001)  # 1 um apart
    offsets = np.array([p.offset(x) for x in s])
    assert p.max_abs_offset_m(0.4) == pytest.approx(np.max(np.abs(offsets)), abs=1e-9)
    numeric = np.abs(np.diff(offsets)) / np.diff(s)
    assert p.max_abs_slope() >= np.max(numeric) - 1e-6
    if cfg["kind"] not in ("flat",) and np.max(numeric) > 0:  # and it is attained on [0, 0.4] here
        assert p.max_abs_slope() == pytest.approx(np.max(numeric), rel=1e-4)


def _family_with(tmp_path, **family):
    cfg = read_yaml(config_path("scenarios") / "random" / "train.yaml")
    cfg["family"].update(family)
    path = tmp_path / "fam.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


def test_family_redraws_what_the_feasibility_rules_refuse(tmp_path):
    """f_d drawn in [200, 320] N with force kind constant: draws at or above the 300 N safety limit are
    refused by the scenario checks and drawn again, so every member the family returns is below it."""
    fam = load_scenario(_family_with(tmp_path, f_d_n=[200.0, 320.0], force_kinds={"constant": {}}))
    rng = np.random.default_rng(1)
    levels = [fam.sample(rng).force.max_n() for _ in range(40)]
    assert max(levels) < 300.0 and min(levels) >= 200.0


def test_family_with_no_feasible_draw_is_a_clear_error(tmp_path):
    with pytest.raises(ConfigError, match=r"no valid draw in 100 tries; the last: .*f_d"):
        load_scenario(_family_with(tmp_path, f_d_n=[400.0, 500.0], force_kinds={"constant": {}}))


def test_adding_a_kind_is_one_class_and_its_yaml_ranges(tmp_path):
    """A raised-cosine bump registered here (and removed after) works in scenarios, families and the env."""
    import dataclasses
    from typing import ClassVar

    from fti_env import wall_profile

    @dataclasses.dataclass(frozen=True)
    class Bump(WallProfile):
        kind: ClassVar[str] = "bump"
        LIMITS: ClassVar[dict] = {"height_m": {"low": 0.0, "high": 0.01}, "width_m": {"low": 0.05, "high": 0.4}}
        height_m: float = 0.002
        width_m: float = 0.1

        def offset(self, s):
            return -self.height_m * 0.5 * (1 - math.cos(2 * math.pi * s / self.width_m)) if 0 <= s <= self.width_m else 0.0

        def slope(self, s):
            w = self.width_m
            return -self.height_m * math.pi / w * math.sin(2 * math.pi * s / w) if 0 <= s < w else 0.0

        def kinks(self):
            return ()

        def max_abs_slope(self):
            return self.height_m * math.pi / self.width_m

    wall_profile.register_profile(Bump)
    try:
        fam = load_scenario(_family(tmp_path, {"bump": {"height_m": [0.001, 0.003], "width_m": 0.2}}))
        sc = fam.sample(np.random.default_rng(0))
        assert sc.wall.profile.kind == "bump" and sc.wall.profile.width_m == 0.2
        assert 0.001 <= sc.wall.profile.height_m <= 0.003
        assert Scenario.from_config(sc.to_config()) == sc
        env = gym.make("FTI/ForceTracking-v0", scenario=sc)
        env.reset(seed=0)
        a = np.array([(sc.x_d_m - sc.wall.x_e_m - 0.001) / 0.2], np.float32)  # x_c 1 mm into the wall
        for _ in range(100):
            obs, _, term, _, info = env.step(a)
            assert not term and np.all(np.isfinite(obs))
        assert info["x_e_m"] == pytest.approx(sc.wall.x_e_m + sc.wall.profile.offset(info["s_m"]), abs=1e-12)
    finally:
        wall_profile._PROFILES.pop("bump")
    assert "bump" not in profile_kinds()
