"""The inner-loop study (fti/studies/inner_loop.py) against computations it does not share.

- the arm's free-space response x/x_c against the sampled 1-DoF model x'' = K_v (K_x (x_c - x) - x')
  (a 2x2 expm discretization, no MuJoCo); tolerance 5 %: the model leaves out the four semi-implicit
  physics substeps per period and the arm's coupling to the other axes;
- the pure-impedance spectral radius on the ideal plant against the growth (decay) rate of a simulation
  of PureImpedance on IdealPlant;
- the claim of docs/inner_loop.md: pure impedance chatters on the arm at a k_e where the sampled ideal
  plant is stable and the inner-loop model is not.
"""

import math

import numpy as np
import pytest

from baselines.pure_impedance import PureImpedance
from fti.studies.inner_loop import (free_space_frequency_response, inner_loop_model_response,
                                    pure_impedance_onset, pure_impedance_spectral_radii, stiffness_along_path)
from fti_env.ideal_plant import IdealPlant

T = 0.002


def test_free_space_response_matches_the_sampled_inner_loop_model():
    rows = free_space_frequency_response(0.5, freqs_hz=(5.0, 20.0))
    model = inner_loop_model_response([2 * math.pi * r["f_hz"] for r in rows], rows[0]["k_x_per_s"],
                                      rows[0]["k_v_per_s"], rows[0]["dt_s"])["sampled"]
    for r, h in zip(rows, model):
        assert r["gain"] == pytest.approx(abs(h), rel=0.05)
        assert r["phase_deg"] == pytest.approx(math.degrees(np.angle(h)), abs=5.0)
    # the continuous model's -3 dB point for K_v = 4 K_x: sqrt(sqrt(2) - 1) * K_v / 2 (critically damped pair)
    kv = rows[0]["k_v_per_s"]
    w3 = math.sqrt(math.sqrt(2.0) - 1.0) * kv / 2.0
    cont = inner_loop_model_response([w3], kv / 4.0, kv, T)["continuous"][0]
    assert abs(cont) == pytest.approx(1.0 / math.sqrt(2.0), rel=1e-9)


@pytest.mark.parametrize("k_e, start_dev_n", [(5.0e4, 0.5), (2.0e5, 0.05)])
def test_pure_impedance_ideal_plant_radius_is_the_simulated_rate(k_e, start_dev_n):
    """Start start_dev_n off the eq. (5) force: the deviation's envelope grows (2e5) or decays (5e4) as rho^n.
    Sizes: above the float32 action's force resolution (0.2 m * 2^-27 * k_e, 3e-4 N at 2e5), in contact."""
    g = PureImpedance.PRESETS["paper"]
    rho, _ = pure_impedance_spectral_radii(g, k_e, T, lambda_kg=5.0, k_x_per_s=60.0, k_v_per_s=240.0)
    x_e, x_d = 0.4, 0.4 + 0.02
    f_ss = g.k_n_per_m * k_e / (g.k_n_per_m + k_e) * (x_d - x_e)  # eq. (5)
    plant = IdealPlant(k_e, 50.0, x_d, x_e_m=x_e, control_hz=1.0 / T, x0_m=x_e + (f_ss + start_dev_n) / k_e)
    ctrl = PureImpedance(g)
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    dev = []
    for _ in range(50):
        obs = plant.step(ctrl.act(obs))
        assert plant.f > 0.0  # stayed in contact: the linear model applies
        dev.append(abs(plant.f - f_ss))
    dev = np.array(dev)
    # envelopes (peaks over windows longer than one oscillation period, 14 steps at 5e4) 30 steps apart: rho^30
    env_a, env_b = dev[5:20].max(), dev[35:50].max()
    assert env_b / env_a == pytest.approx(rho ** 30, rel=0.1)


def test_pure_impedance_chatters_on_the_arm_where_the_ideal_plant_is_stable():
    soft, stiff = pure_impedance_onset([5.0e3, 3.0e4], duration_s=1.0)
    assert soft["outcome"] == "stable" and soft["rho_inner"] < 1.0
    assert stiff["outcome"] != "stable"
    assert stiff["rho_ideal"] < 1.0 < stiff["rho_inner"]  # sampling alone does not explain it; the inner loop does


def test_the_study_runs_a_stiffer_robot():
    """Inner-loop gains as a plant parameter: K_x, K_v doubled give four times the static stiffness
    Lambda K_x K_v (Lambda from MuJoCo's mass matrix at the pose, the gains from the request, not the env)."""
    row, = stiffness_along_path([0.5], inner_loop={"k_x_per_s": 120.0, "k_v_per_s": 480.0})
    assert row["measured_n_per_m"] == pytest.approx(row["lambda_kg"] * 120.0 * 480.0, rel=1e-3)
