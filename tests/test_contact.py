"""The wall: static press against k_e, the stiffness switch, the profiles' penetration."""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from conftest import scenario_dict
from fti.plant_checks import free_space_tracking, static_press
from fti_env.wall_profile import WallProfile


@pytest.mark.parametrize("k_e", [1e3, 1e4, 1e5])
def test_static_press_spring_reads_k_e_times_penetration(k_e):
    r = static_press(k_e, "spring")
    assert r["penetration_m"] > 0 and not r["terminated"]
    assert abs(r["rel_error_reported"]) < 0.005
    # the force that the arm's joint torques balance agrees, independently of the wall model
    assert abs(r["rel_error_torques"]) < 0.005
    # and the inner loop yields in proportion to the force (arm stiffness about 8e4 N/m)
    assert 5e4 < -r["f_reported_n"] / r["inner_loop_error_m"] < 1.2e5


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
    k, f, p = seen[5.0]
    assert f == pytest.approx(k * p)
    assert seen[4.998][1] > 1.5 * f  # the force drops at the switch: same penetration, half the stiffness


@pytest.mark.parametrize("cfg, points", [
    ({"kind": "flat"}, [(0.0, 0.0), (0.3, 0.0)]),
    ({"kind": "indent", "depth_m": 0.01, "center_m": 0.2, "half_width_m": 0.1},
     [(0.05, 0.0), (0.1, 0.0), (0.15, 0.005), (0.2, 0.01), (0.25, 0.005), (0.35, 0.0)]),
    ({"kind": "burr", "height_m": 0.005, "center_m": 0.2, "half_width_m": 0.1},
     [(0.1, 0.0), (0.15, -0.0025), (0.2, -0.005), (0.3, 0.0)]),
    ({"kind": "tilt", "slope": 0.05}, [(0.0, 0.0), (0.2, 0.01), (0.4, 0.02)]),
    ({"kind": "sinusoid", "amplitude_m": 0.002, "wavelength_m": 0.1, "phase_rad": 0.0},
     [(0.0, 0.0), (0.025, 0.002), (0.075, -0.002)]),
    ({"kind": "step", "height_m": 0.003, "position_m": 0.2}, [(0.19, 0.0), (0.2, -0.003), (0.3, -0.003)]),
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
    prof = WallProfile.from_config(profile)
    checked = 0
    for k in range(3000):
        _, _, term, trunc, info = env.step(np.array([0.1], np.float32))  # x_c = 0.41
        assert not term
        if k % 250 == 0:
            x_e = 0.4 + prof.offset(info["s_m"])
            assert info["x_e_m"] == pytest.approx(x_e, abs=1e-12)
            assert info["penetration_m"] == pytest.approx(info["x_m"] - x_e, abs=1e-12)
            if info["penetration_m"] > 0:
                # MuJoCo's force at this state, from the tangent line taken at the step's start, matches
                # the exact profile's k_e * p to within slope * (distance moved in one step) * k_e
                u = env.unwrapped
                mujoco.mj_forward(u.model, u.data)
                applied = -u.data.actuator_force[u.model.actuator("wall_spring").id]
                assert applied == pytest.approx(1e4 * info["penetration_m"], abs=0.3)
                checked += 1
    assert checked >= 8


def test_free_space_tracking_error_is_small():
    """The paper's 0.4 m upward move in free space: the inner loop tracks X_c to a few micrometres."""
    r = free_space_tracking()
    assert r["max_force_n"] == 0.0
    assert r["max_error_m"] < 2e-5  # measured 5.1 um along the motion, 1.1 um along the normal
