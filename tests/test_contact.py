"""The wall: static press against k_e, the stiffness switch, the profiles' penetration."""

import math

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from conftest import scenario_dict
from fti.plant_checks import static_press
from fti_env.wall_profile import WallProfile


@pytest.mark.parametrize("z_m", [0.3, 0.5, 0.7])  # the paper's path: start, middle, top
@pytest.mark.parametrize("k_e", [1e3, 1e4, 1e5])
def test_static_press_spring_force_and_inner_loop_stiffness(k_e, z_m):
    r = static_press(k_e, "spring", z_m=z_m)
    assert r["penetration_m"] > 0 and not r["terminated"]
    # the force that the arm's joint torques balance is k_e times the penetration (independent of the wall model)
    assert abs(r["rel_error_torques"]) < 0.005
    # the inner loop yields as a spring of stiffness Lambda K_x K_v (derived in fti/plant_checks.py; Lambda from
    # MuJoCo's mass matrix at the final pose); left: the slow null-space posture settling (k_null = 5 1/s), 1e-4
    assert r["static_stiffness_n_per_m"] == pytest.approx(r["predicted_static_stiffness_n_per_m"], rel=1e-3)
    # and with it the penetration of two springs in series, k_arm (x_c - x_e) / (k_arm + k_e), x_e = 0.4 m
    k_arm = r["predicted_static_stiffness_n_per_m"]
    assert r["penetration_m"] == pytest.approx(k_arm * (r["x_c_m"] - 0.4) / (k_arm + k_e), rel=1e-3)


@pytest.mark.parametrize("gains", [{"k_x_per_s": 30.0, "k_v_per_s": 120.0}, {"k_x_per_s": 120.0}])
def test_static_stiffness_follows_the_inner_loop_gains(gains):
    """Issue 10.5: the inner loop's gains are plant parameters; a softer (K_x K_v / 4) and a stiffer (K_x x 2,
    K_v = 2 K_x) robot still yield Lambda K_x K_v, with the gains the env was given."""
    r = static_press(1e4, "spring", z_m=0.5, inner_loop=gains)
    k_x, k_v = gains["k_x_per_s"], gains.get("k_v_per_s", 240.0)  # 240 1/s: InnerLoopGains' documented default
    assert not r["terminated"]
    assert r["predicted_static_stiffness_n_per_m"] == pytest.approx(r["lambda_kg"] * k_x * k_v, rel=1e-12)
    assert r["static_stiffness_n_per_m"] == pytest.approx(r["predicted_static_stiffness_n_per_m"], rel=1e-3)


def test_static_press_after_a_stiffness_switch_balances_the_new_k_e():
    """2e4 -> 1e4 N/m at 1 s, measured 2 s later: the physics applies the new k_e (joint-torque balance)
    and the arm settles at the series-spring penetration of the new wall, deeper than on the old one."""
    sched = {"kind": "piecewise", "k_e_n_per_m": [2.0e4, 1.0e4], "switch_times_s": [1.0]}
    after = static_press(1.0e4, "spring", stiffness=sched)
    before = static_press(2.0e4, "spring")
    assert after["k_e_n_per_m"] == 1.0e4 and abs(after["rel_error_torques"]) < 0.005
    k_arm = after["predicted_static_stiffness_n_per_m"]
    for r, k_e in ((before, 2.0e4), (after, 1.0e4)):
        assert r["penetration_m"] == pytest.approx(k_arm * (r["x_c_m"] - 0.4) / (k_arm + k_e), rel=1e-3)


@pytest.mark.parametrize("k_e", [1e3, 1e4, 1e5])
def test_static_press_mujoco_contact_matches_k_e(k_e):
    r = static_press(k_e, "mujoco")
    assert r["penetration_m"] > 0 and not r["terminated"]
    assert abs(r["rel_error_reported"]) < 0.01  # documented tolerance of the calibration
    assert abs(r["rel_error_torques"]) < 0.01


def test_stiffness_switch_at_5s_shows_in_info():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig8")
    env.reset(seed=0)
    seen = {}
    for _ in range(int(5.2 * 500)):
        _, _, term, _, info = env.step(np.array([(0.41 - 0.404) / 0.2], np.float32))
        assert not term
        seen[round(info["t_s"], 3)] = (info["k_e_n_per_m"], info["f_true_n"], info["penetration_m"])
    assert seen[4.998][0] == 2e4 and seen[5.0][0] == 1e4
    # the force drops at the switch: the tool moves by micrometres in a period, the stiffness halves
    (_, f_old, p_old), (_, f_new, p_new) = seen[4.998], seen[5.0]
    assert abs(p_new - p_old) < 0.02 * p_old and f_new / f_old == pytest.approx(0.5, rel=0.03)


@pytest.mark.parametrize("cfg, points", [
    ({"kind": "flat"}, [(0.0, 0.0), (0.3, 0.0)]),
    ({"kind": "indent", "depth_m": 0.01, "center_m": 0.2, "half_width_m": 0.1},
     [(0.05, 0.0), (0.1, 0.0), (0.15, 0.005), (0.2, 0.01), (0.25, 0.005), (0.35, 0.0)]),
    ({"kind": "burr", "height_m": 0.005, "center_m": 0.2, "half_width_m": 0.1},
     [(0.1, 0.0), (0.15, -0.0025), (0.2, -0.005), (0.3, 0.0)]),
    ({"kind": "tilt", "slope": 0.05}, [(0.0, 0.0), (0.2, 0.01), (0.4, 0.02)]),
    ({"kind": "sinusoid", "amplitude_m": 0.002, "wavelength_m": 0.1, "phase_rad": 0.0},
     [(0.0, 0.0), (0.025, 0.002), (0.075, -0.002)]),
    ({"kind": "step", "height_m": 0.003, "position_m": 0.2},  # a ramp at slope 0.1 (default) from 0.2 to 0.23
     [(0.19, 0.0), (0.2, 0.0), (0.215, -0.0015), (0.23, -0.003), (0.3, -0.003)]),
])
def test_profile_offsets(cfg, points):
    prof = WallProfile.from_config(cfg)
    for s, delta in points:
        assert prof.offset(s) == pytest.approx(delta, abs=1e-12)
    # the slope is the derivative of the offset away from kinks and steps
    for s in (0.03, 0.12, 0.27, 0.33):
        h = 1e-6
        numeric = (prof.offset(s + h) - prof.offset(s - h)) / (2 * h)
        assert prof.slope(s) == pytest.approx(numeric, abs=1e-6)


def _offset_by_hand(cfg: dict, s: float) -> float:
    """delta(s) from each kind's definition (configs/scenarios/README or the module docstring), not its code:
    the triangles by linear interpolation through their three corners."""
    if cfg["kind"] == "indent":
        c, hw = cfg["center_m"], cfg["half_width_m"]
        return float(np.interp(s, [c - hw, c, c + hw], [0.0, cfg["depth_m"], 0.0]))
    if cfg["kind"] == "burr":
        c, hw = cfg["center_m"], cfg["half_width_m"]
        return float(np.interp(s, [c - hw, c, c + hw], [0.0, -cfg["height_m"], 0.0]))
    if cfg["kind"] == "tilt":
        return cfg["slope"] * s
    return cfg["amplitude_m"] * math.sin(2.0 * math.pi * s / cfg["wavelength_m"] + cfg["phase_rad"])


@pytest.mark.parametrize("profile", [
    {"kind": "indent", "depth_m": 0.01, "center_m": 0.2, "half_width_m": 0.1},
    {"kind": "burr", "height_m": 0.005, "center_m": 0.2, "half_width_m": 0.1},
    {"kind": "tilt", "slope": -0.02},
    {"kind": "sinusoid", "amplitude_m": 0.002, "wavelength_m": 0.1, "phase_rad": 0.0},
])
def test_penetration_along_profile_in_env(profile):
    """Moving up the wall with x_c fixed, the spring force follows x - x_e(s) at every checked point."""
    cfg = scenario_dict("paper/fig6", wall={"x_e_m": 0.4, "profile": profile,
                                            "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}},
                        x_d_m=0.43, duration_s=6.0, motion={"length_m": 0.4, "start_s": 0.5, "end_s": 5.5,
                                                             "z_start_m": 0.3})
    env = gym.make("FTI/ForceTracking-v0", scenario=cfg)
    env.reset(seed=0)
    u = env.unwrapped
    checked = 0
    for k in range(3000):
        _, _, term, trunc, info = env.step(np.array([0.1], np.float32))  # x_c = 0.41
        assert not term
        if k % 250 == 0:
            tip = u.data.site_xpos[u.model.site("tool_tip").id]  # the tool where MuJoCo has it
            x_e = 0.4 + _offset_by_hand(profile, tip[2] - 0.3)  # s = z - z_start
            assert info["x_e_m"] == pytest.approx(x_e, abs=1e-12)
            assert info["penetration_m"] == pytest.approx(tip[0] - x_e, abs=1e-12)
            if info["penetration_m"] > 0:
                # the wall is refreshed at the sample to the true profile at the tool (issue 10.4), so the
                # force MuJoCo applies from this state is k_e p up to rounding: 1e4 N/m x ~1e-16 m
                mujoco.mj_forward(u.model, u.data)
                applied = -u.data.actuator_force[u.model.actuator("wall_spring").id]
                assert applied == pytest.approx(1e4 * info["penetration_m"], abs=1e-9)
                checked += 1
    assert checked >= 8
