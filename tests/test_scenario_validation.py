"""The feasibility validator (fti_env.feasibility): the stiffness bound checked against MuJoCo's own
integration of the arm, and each rule's error naming the field, the value and the bound."""

import dataclasses
import math
import re

import gymnasium as gym
import mujoco
import numpy as np
import pytest
import yaml

from conftest import scenario_dict
from fti_env import feasibility
from fti_env.arm import load_model, solve_start_pose
from fti_env.config_files import config_path
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import available_scenarios, load_scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.validation import ConfigError
from fti_env.wall_stiffness import StiffnessSchedule


# ---------------------------------------------------------------------- rule 1 on the arm itself
def _press(k_ratio: float, physics_hz: int, steps: int = 4000, f_n: float = 50.0):
    """The arm at the paper's start pose pressing f_n on a spring wall of stiffness
    k_ratio * stability_limit, torques held (gravity + J^T f), started 1 % off equilibrium.
    Returns (largest force deviation over the first 200 steps, over the last 200) in N, inf
    once the state runs away."""
    model = load_model()
    model.opt.timestep = 1.0 / physics_hz
    d = mujoco.MjData(model)
    site, act = model.site("tool_tip").id, model.actuator("wall_spring").id
    q0 = solve_start_pose(model, np.array([0.4, 0.0, 0.3]))
    a = feasibility.tool_inverse_mass(model, q0)
    k = k_ratio * feasibility.stability_limit_n_per_m(a[0, 0], physics_hz)
    d.qpos[:7] = q0
    mujoco.mj_forward(model, d)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, d, jac, None, site)
    x0 = d.site_xpos[site][0]
    c = x0 - 0.99 * f_n / k  # the wall, so that the static penetration f_n / k starts 1 % short
    model.actuator_gear[act] = [1, 0, 0, 0, 0, 0]
    model.actuator_biasprm[act, :3] = [k * c, -k, 0.0]
    d.ctrl[:7] = d.qfrc_bias[:7] + jac[0, :7] * f_n
    dev = []
    for _ in range(steps):
        mujoco.mj_step(model, d)
        p = d.site_xpos[site][0] - c
        if not math.isfinite(p) or abs(p) > 1.0:
            return math.inf, math.inf
        dev.append(abs(k * p - f_n))
    return max(dev[:200]), max(dev[-200:])


@pytest.mark.parametrize("physics_hz", [2000, 20000])
def test_stability_limit_holds_on_the_arm(physics_hz):
    """omega h < 2 with omega^2 = k_e / m_eff: just inside the limit the press stays bounded,
    just beyond it runs away, at 2 kHz and 20 kHz alike (the h^2 scaling)."""
    first, last = _press(0.99, physics_hz)
    assert last < 20 * 0.5, (first, last)  # 1 % of 50 N, magnified by 1/sqrt(1 - 0.99) = 10
    first, last = _press(1.01, physics_hz)
    assert last > 1e3 * 0.5, (first, last)


def test_force_swing_magnified_as_derived():
    """Inside the limit the discrete swing is the continuous one (0.5 N here) times
    1 / sqrt(1 - (omega h / 2)^2): 3.16 at 0.9 of the limit, 1.033 at the rule's omega h = 1/2."""
    for ratio in (0.9, feasibility.OMEGA_H_MAX**2 / 4):
        first, _ = _press(ratio, 2000, steps=200)
        assert first / 0.5 == pytest.approx(1.0 / math.sqrt(1.0 - ratio), rel=0.03)


def test_stiffness_bound_is_the_rule_at_the_worst_pose():
    """The validator's bound is (omega h)^2 = 1/4 for the smallest effective mass over the workspace
    grid; an independent look at the paper's start pose finds a heavier tool there."""
    bound = feasibility.stiffness_bound_n_per_m(2000)
    model = load_model()
    m_paper = 1.0 / feasibility.tool_inverse_mass(model, solve_start_pose(model, np.array([0.4, 0.0, 0.3])))[0, 0]
    assert bound <= 0.25 * m_paper * 2000.0**2  # (omega h)^2 = k h^2 / m <= 1/4
    worst = feasibility.worst_inverse_mass_per_kg(0.0)
    assert bound == pytest.approx(feasibility.stability_limit_n_per_m(worst, 2000) / 16.0)
    assert feasibility.stiffness_bound_n_per_m(20000) == pytest.approx(100 * bound)
    # a sloped surface presses along (1, -slope): a larger inverse mass, a lower bound
    assert feasibility.stiffness_bound_n_per_m(2000, 0.5) < bound


def _load(cfg):
    """Load through the catalogue: Scenario.from_config runs check_feasible."""
    return load_scenario(cfg)


def _fig6(**changes):
    return scenario_dict("paper/fig6", **changes)


def _stiff(k, **wall):
    return {"x_e_m": 0.4, "stiffness": {"kind": "constant", "k_e_n_per_m": k}, **wall}


def test_issue_stiffness_cases():
    """Issue 11.5: k_e = 1e7 at 2 kHz rejected (physics rate); 1e8 at 20 kHz rejected at the default
    500 Hz control (control rate) and accepted at 5 kHz control; 1e9 at 20 kHz rejected."""
    bound = feasibility.stiffness_bound_n_per_m(2000)
    with pytest.raises(ConfigError, match=rf"wall\.stiffness\.k_e_n_per_m: 1e\+07 N/m exceeds {re.escape(repr(bound))} N/m, "
                                          r"the bound at physics_hz = 2000"):
        _load(_fig6(wall=_stiff(1e7)))
    with pytest.raises(ConfigError, match=r"k_e_n_per_m: 1e\+08 N/m exceeds 43752\d\d\.\d+ N/m, the bound at control_hz = 500 "
                                          r"\(omega T <= 2"):
        _load(_fig6(wall=_stiff(1e8), physics_hz=20000))
    assert _load(_fig6(wall=_stiff(1e8), physics_hz=20000, control_hz=5000)).wall.stiffness(0.0) == 1e8
    with pytest.raises(ConfigError, match=r"k_e_n_per_m: 1e\+09 N/m exceeds .* the bound at physics_hz = 20000"):
        _load(_fig6(wall=_stiff(1e9), physics_hz=20000, control_hz=5000))


def _press_in_env(k_e, physics_hz, steps=200):
    """fig6 with k_e (validator bypassed: a Scenario object is taken as is), a constant command
    that presses about 50 N; (mean, std) of the true force over the last 50 steps."""
    base = load_scenario("paper/fig6")
    sc = dataclasses.replace(base, wall=dataclasses.replace(base.wall, stiffness=StiffnessSchedule((k_e,))),
                             physics_hz=physics_hz, duration_s=steps / base.control_hz)
    env = gym.make("FTI/ForceTracking-v0", scenario=sc)
    env.reset(seed=0)
    # the inner loop's static stiffness at the start pose is about 6.9e4 N/m (fti.plant_checks)
    a = np.array([(sc.x_d_m - (sc.wall.x_e_m + 50.0 / k_e + 50.0 / 6.9e4)) / 0.2], dtype=np.float32)
    f = []
    for _ in range(steps):
        obs, r, terminated, truncated, info = env.step(a)
        f.append(info["f_true_n"])
        assert np.all(np.isfinite(obs)) and not terminated, info.get("termination_reason")
    return float(np.mean(f[-50:])), float(np.std(f[-50:]))


def test_control_rate_bound_on_the_arm():
    """The contact mode against the inner loop's 500 Hz sampling, at 20 kHz physics (omega h <= 0.23
    here, so the integrator is not the limit): a press holds at omega T = 2 (the rule) and swings
    by newtons at omega T = 3, short of the pi where the held velocity feedback stops damping."""
    model = load_model()
    m = 1.0 / feasibility.tool_inverse_mass(model, solve_start_pose(model, np.array([0.4, 0.0, 0.3])))[0, 0]
    T = 1.0 / 500
    mean, std = _press_in_env(m * (2.0 / T) ** 2, 20000)
    assert std < 0.05 and mean == pytest.approx(50.0, abs=1.0)
    mean, std = _press_in_env(m * (3.0 / T) ** 2, 20000)
    assert std > 1.0


def test_env_runs_at_the_stiffness_bound():
    """At the validator's bound the env presses to about 50 N without a swing; 1 % above it the
    scenario is refused."""
    bound = feasibility.stiffness_bound_n_per_m(2000)
    mean, std = _press_in_env(bound, 2000)
    assert std < 0.05 and mean == pytest.approx(50.0, abs=1.0)
    with pytest.raises(ConfigError, match=r"exceeds .* N/m, the bound"):
        _load(_fig6(wall=_stiff(1.01 * bound)))


# ---------------------------------------------------------------------- rules 2-9: field, value, bound
_INVALID = [
    (_fig6(force={"kind": "constant", "f_d_n": 350.0}),
     r"force: max f_d 350 N must be below safety_force_n = 300 N"),
    (_fig6(force={"kind": "sine", "mean_n": 250.0, "amplitude_n": 60.0, "frequency_hz": 1.0}),
     r"force: max f_d 310 N must be below safety_force_n = 300 N"),
    (_fig6(force={"kind": "constant", "f_d_n": 60.0}, safety_force_n=50.0),
     r"max f_d 60 N must be below safety_force_n = 50 N"),
    (_fig6(wall={"x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [1e4, 1e5],
                                             "switch_times_s": [5.0]}},
           force={"kind": "constant", "f_d_n": 50.0}),
     r"wall\.stiffness\.k_e_n_per_m\[1\]: the switch 10000 -> 100000 N/m at t = 5 s scales f_d = 50 N by 10 "
     r"to 500 N, not below safety_force_n = 300 N"),
    (_fig6(force={"kind": "sine", "mean_n": 50.0, "amplitude_n": 10.0, "frequency_hz": 250.0}),
     r"force\.frequency_hz: 250 Hz exceeds control_hz / 10 = 50 Hz \(control Nyquist rate 250 Hz\)"),
    (_fig6(force={"kind": "step", "f_d_n": [40.0, 50.0], "switch_times_s": [-1.0]}),
     r"force\.switch_times_s\[0\]: -1 s is not strictly inside the episode \(0, duration_s = 10\) s"),
    (_fig6(force={"kind": "step", "f_d_n": [40.0, 50.0], "switch_times_s": [11.0]}),
     r"force\.switch_times_s\[0\]: 11 s is not strictly inside the episode"),
    (_fig6(force={"kind": "ramp", "from_n": 40.0, "to_n": 50.0, "start_s": 1.0, "end_s": 20.0}),
     r"force\.end_s: 20 s is outside the episode"),
    (_fig6(wall={"x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [1e4, 2e4],
                                             "switch_times_s": [12.0]}}),
     r"wall\.stiffness\.switch_times_s\[0\]: 12 s is not strictly inside the episode \(0, duration_s = 10\) s"),
    (_fig6(duration_s=1e9), r"duration_s: must be <= 60, got 1e\+09"),
    (_fig6(duration_s=1e308), r"duration_s: must be <= 60, got 1e\+308"),
    (_fig6(duration_s=61.0), r"duration_s: must be <= 60, got 61"),
    (_fig6(physics_hz=1_000_000), r"physics_hz: must be <= 100000, got 1000000"),
    (_fig6(control_hz=10**400), r"physics_hz: must be a multiple of control_hz"),
    (_fig6(sensor={"resolution_n": 5e-324}), r"sensor\.resolution_n: 4\.94066e-324 N is below 1e-06 N"),
    (_fig6(force={"kind": "constant", "f_d_n": 290.0}, safety_force_n=1000.0),
     r"force: max f_d 290 N exceeds 27\d\.?\d* N, what the arm's motors can press"),
    (_fig6(motion={"length_m": 0.4, "start_s": 0.0, "end_s": 1e-300, "z_start_m": 0.3}),
     r"motion: peak speed 7\.5e\+299 m/s .* exceeds 1 m/s"),
    (_fig6(motion={"length_m": 0.05, "start_s": 0.5, "end_s": 0.6, "z_start_m": 0.3}),
     r"motion: peak acceleration 28\.8675134594813\d* m/s\^2 exceeds 10 m/s\^2"),
    (_fig6(wall=_stiff(1e4, profile={"kind": "sinusoid", "amplitude_m": 0.002, "wavelength_m": 1e-320})),
     r"wall\.profile\.wavelength_m: must be >= 0\.01, got 9\.99989e-321"),  # the profile's own bound
    (_fig6(wall=_stiff(1e4, profile={"kind": "sinusoid", "amplitude_m": 0.002, "wavelength_m": 1e-6})),
     r"wall\.profile\.wavelength_m: must be >= 0\.01, got 1e-06"),
    (_fig6(wall=_stiff(1e4, profile={"kind": "indent", "depth_m": 10.0})), r"wall\.profile\.depth_m: must be <= 0\.05, got 10"),
    (_fig6(wall=_stiff(1e4, profile={"kind": "burr", "height_m": 1e300})),
     r"wall\.profile\.height_m: must be <= 0\.05, got 1e\+300"),
    (_fig6(wall=_stiff(1e4, profile={"kind": "sinusoid", "amplitude_m": 0.005, "wavelength_m": 0.05})),
     r"wall\.profile: the 'sinusoid' surface's steepest slope \|dx_e/ds\| is 0\.62831853\d* .* above the bound 0\.5"),
    (_fig6(wall={**_stiff(1e4, profile={"kind": "tilt", "slope": 0.5}), "x_e_m": 0.45}),
     r"wall\.profile: the surface spans up to x = \[0\.25, 0\.65\] m over the motion \(x_e_m 0\.45 -\+ 0\.2\), "
     r"outside the workspace \[0\.25, 0\.6\] m"),
    (_fig6(wall=_stiff(10.0)),
     r"wall\.stiffness\.k_e_n_per_m: pressing f_d = 50 N into k_e = 10 N/m puts the tool at x = 5\.4 m, "
     r"beyond the workspace bound 0\.6 m"),
    (_fig6(wall=_stiff(2e5, profile={"kind": "sinusoid", "amplitude_m": 0.004, "wavelength_m": 0.06}),
           motion={"length_m": 0.4, "start_s": 0.5, "end_s": 2.5, "z_start_m": 0.3}),
     r"wall\.profile: the surface moves along the normal .*K_x = 60 1/s"),
    (_fig6(force={"kind": "constant", "f_d_n": 10**400}), r"force\.f_d_n: must be finite, got an integer of 401 digits"),
    (_fig6(sensor={"noise_std_n": 1e300}), r"sensor\.noise_std_n: \|1e\+300\| N must be below safety_force_n"),
    (_fig6(sensor={"bias_n": -400.0}), r"sensor\.bias_n: \|400\| N must be below safety_force_n = 300 N"),
]


@pytest.mark.parametrize("cfg, match", _INVALID)
def test_infeasible_scenario_names_field_value_and_bound(cfg, match):
    with pytest.raises(ConfigError, match=match):
        _load(cfg)


def test_motion_peaks_match_a_dense_sample():
    """peak_speed_m_s and peak_acceleration_m_s2 (closed forms) against the motion sampled densely."""
    from fti_env.motion import Motion

    m = Motion(0.3, 0.2, 1.7, 0.3)
    v, a = zip(*[m(t)[1:] for t in np.linspace(0.2, 1.7, 300001)])
    assert m.peak_speed_m_s() == pytest.approx(max(v), rel=1e-9)
    assert m.peak_acceleration_m_s2() == pytest.approx(max(np.abs(a)), rel=1e-6)


def test_arm_press_limit_by_finite_difference():
    """The press limit: at that force the binding motor is exactly saturated in inverse dynamics
    (MuJoCo's mj_inverse with the tool pushed back by the wall), 1 % more needs more than its range."""
    model = load_model()
    q = solve_start_pose(model, np.array([0.4, 0.0, 0.3]))
    f = feasibility.max_press_force_n(model, q)
    d = mujoco.MjData(model)
    d.qpos[:7] = q
    site = model.site("tool_tip").id
    limits = model.actuator_ctrlrange[:7, 1]
    mujoco.mj_forward(model, d)
    d.qacc[:] = 0.0  # held at rest
    mujoco.mj_inverse(model, d)  # qfrc_inverse: the generalised force that holds the arm (gravity here)
    for scale, inside in ((1.0, True), (1.01, False)):
        wall = np.zeros(model.nv)  # the wall's reaction -f x at the tool tip, in joint space
        mujoco.mj_applyFT(model, d, np.array([-scale * f, 0.0, 0.0]), np.zeros(3), d.site_xpos[site],
                          model.site_bodyid[site], wall)
        ratio = np.max(np.abs(d.qfrc_inverse[:7] - wall[:7]) / limits)
        assert (ratio <= 1.0 + 1e-9) == inside, ratio


def test_errors_name_the_source(tmp_path):
    path = tmp_path / "hot.yaml"
    path.write_text(yaml.safe_dump(_fig6(force={"kind": "constant", "f_d_n": 400.0})))
    with pytest.raises(ConfigError, match=rf"^{path}: force: max f_d 400 N must be below"):
        load_scenario(str(path))


def test_a_ramp_at_the_switch_is_judged_by_f_d_before_the_switch():
    """f_d steps from 20 N to 100 N at the k_e switch (x2): the force at the switch is the 20 N before it."""
    cfg = _fig6(wall={"x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [1e4, 2e4],
                                                  "switch_times_s": [5.0]}},
                force={"kind": "step", "f_d_n": [20.0, 100.0], "switch_times_s": [5.0]})
    assert _load(cfg).force.max_n() == 100.0


def test_switches_within_the_reaction_window_compound():
    """x3 then x3 within 2 ms scales 50 N by 9 to 450 N (> 300 N): refused though each switch alone
    (50 -> 150 N) is fine; the same two switches 3 s apart are accepted (the force is back at f_d)."""
    def wall(times):
        return {"x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [1e4, 3e4, 9e4],
                                             "switch_times_s": times}}
    with pytest.raises(ConfigError, match=r"k_e_n_per_m\[2\].*by 9 to 450 N"):
        _load(_fig6(wall=wall([5.0, 5.002])))
    _load(_fig6(wall=wall([3.0, 6.0])))


def test_shipped_presets_and_family_draws_are_feasible():
    """Every preset is feasible (they are the paper's); 50 draws of each family are too."""
    for name in available_scenarios():
        src = _load(name)
        if isinstance(src, ScenarioFamily):
            rng = np.random.default_rng(0)
            for _ in range(50):
                assert isinstance(src.sample(rng), Scenario)  # sample() loads through from_config


@pytest.mark.parametrize("suite", ["paper", "dev", "test"])
def test_shipped_suites_are_feasible(suite):
    cfg = yaml.safe_load(config_path("suites", f"{suite}.yaml").read_text())
    for entry in cfg["scenarios"]:
        assert isinstance(_load(entry), Scenario)
