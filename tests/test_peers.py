"""The classical peers of the Lee & Buss law on the ideal sampled 1-DoF plant.

Each peer's steady state is derived in its module docstring; here it is checked
on :class:`fti_env.ideal_plant.IdealPlant` (500 Hz, x_e = 0.4 m, f_d = 50 N,
x_d = 0.41 m) for soft, medium and stiff walls, across a stiffness switch, and
(for the laws whose docstring derives it) on a wall receding at constant speed.

Tolerance. All four laws have integral action, so the analytic steady-state
error is zero; what remains is the float32 interface. The action is float32:
|a| < 0.25 here, so x_dc has a resolution of 0.2 m * 2**-26 = 3e-9 m, which is
3e-4 N at k_e = 1e5 N/m; the observed force is float32 too (ulp 4e-6 N at
50 N). ``TOL_N = 1e-3`` N is about three times that floor at the stiffest wall.
"""

import math
import re

import numpy as np
import pytest

from baselines.admittance_pi import AdmittancePI, AdmittancePIGains
from baselines.duan_variable_damping import DuanVariableDamping, DuanVariableDampingGains
from baselines.jung_hsia_bonitz import JungHsiaBonitz, JungHsiaBonitzGains
from baselines.registry import CONTROLLERS, make_controller
from baselines.seraji_colbaugh import SerajiColbaugh, SerajiColbaughGains
from fti_env.ideal_plant import IdealPlant
from fti_env.validation import ConfigError

PEERS = [AdmittancePI, SerajiColbaugh, JungHsiaBonitz, DuanVariableDamping]
F_D, X_D, X_E = 50.0, 0.41, 0.4
N_STEPS = 5000  # 10 s at 500 Hz
TOL_N = 1e-3


def switch(t: float) -> float:
    return 2e4 if t < 5 else 1e4


class RecedingWallPlant(IdealPlant):
    """The ideal plant with the wall moving away along +x at ``v`` m/s."""

    v = 0.002

    def force_n(self, x_m: float, t_s: float) -> float:
        p = x_m - (self.x_e_m + self.v * t_s)
        return self.k_e(t_s) * p if p > 0 else 0.0


def run(ctrl, k_e, n_steps=N_STEPS, plant_cls=IdealPlant):
    plant = plant_cls(k_e_n_per_m=k_e, f_d_n=F_D, x_d_m=X_D, x_e_m=X_E)
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    forces = np.empty(n_steps)
    for k in range(n_steps):
        action = ctrl.act(obs)
        assert np.all(np.isfinite(action)), f"{ctrl.name}: non-finite action at step {k}"
        obs = plant.step(action)
        assert np.all(np.isfinite(obs)), f"{ctrl.name}: non-finite observation at step {k}"
        forces[k] = obs[0]
    return forces


@pytest.mark.parametrize("k_e", [1e3, 1e4, 1e5])
@pytest.mark.parametrize("cls", PEERS, ids=lambda c: c.name)
def test_steady_state_force_is_f_d(cls, k_e):
    forces = run(cls.from_preset("default"), k_e)
    assert abs(forces[-1] - F_D) < TOL_N
    assert np.all(np.abs(forces[-250:] - F_D) < TOL_N)  # settled over the last 0.5 s, not passing through
    assert forces.max() < 2 * F_D  # no violent transient from the just-contact start


@pytest.mark.parametrize("cls", PEERS, ids=lambda c: c.name)
def test_stiffness_switch(cls):
    forces = run(cls.from_preset("default"), switch)
    before = forces[int(4.99 / 0.002) - 1]
    assert abs(before - F_D) < TOL_N  # settled on the 2e4 wall
    assert abs(forces[2500] - F_D) > 1.0  # the switch does disturb the force
    assert abs(forces[-1] - F_D) < TOL_N  # and it settles again on the 1e4 wall


@pytest.mark.parametrize("k_e", [1e3, 1e4, 1e5])
def test_seraji_estimates_converge(k_e):
    """Noise-free contact transient = excitation: k_e_hat, x_e_hat reach the true wall, x_r the reference."""
    ctrl = SerajiColbaugh.from_preset("default")
    run(ctrl, k_e)
    tr = ctrl.trace()
    assert abs(tr["k_e_hat_n_per_m"] - k_e) / k_e < 1e-3
    assert abs(tr["x_e_hat_m"] - X_E) < 1e-3 * F_D / k_e  # 0.1 % of the penetration
    assert abs(tr["x_r_m"] - (X_E + F_D / k_e)) < 1e-3 * F_D / k_e
    assert abs(tr["e_m"]) < 1e-6


def test_seraji_tracks_across_switch_without_losing_contact():
    ctrl = SerajiColbaugh.from_preset("default")
    forces = run(ctrl, switch)
    assert forces[2500:].min() > 0.0
    assert abs(ctrl.trace()["x_r_m"] - (X_E + F_D / 1e4)) < 1e-5


@pytest.mark.parametrize("cls", [JungHsiaBonitz, DuanVariableDamping], ids=lambda c: c.name)
def test_adaptive_term_tracks_a_receding_wall(cls):
    """Docstrings: on a wall receding at v, e_f,ss = 0 and x_dc' = -v; Jung: b (x_dc' + Phi) = 0, Phi_ss = v;
    Duan: the damping b + b Phi / (x_dc' - eps) = 0, Phi_ss = v + eps."""
    ctrl = cls.from_preset("default")
    forces = run(ctrl, 1e4, plant_cls=RecedingWallPlant)
    assert abs(forces[-1] - F_D) < TOL_N
    phi_ss = RecedingWallPlant.v + (ctrl.gains.eps_m_per_s if cls is DuanVariableDamping else 0.0)
    assert ctrl.trace()["phi_m_per_s"] == pytest.approx(phi_ss, rel=1e-3)


def test_admittance_pi_ramp_error_on_a_receding_wall():
    """Docstring: one integrator leaves e_f,ss = v / k_i on a wall receding at v."""
    ctrl = AdmittancePI.from_preset("default")
    forces = run(ctrl, 1e4, plant_cls=RecedingWallPlant)
    assert F_D - forces[-1] == pytest.approx(RecedingWallPlant.v / ctrl.gains.k_i_m_per_n_s, rel=1e-3)


def test_duan_period_is_the_held_damping_ode_solved_by_scipy():
    """One period of Duan's filter: m v' + b_n v = w with b_n = b + b Phi / (v + eps sgn v) held, w = f - f_d.

    Checked against solve_ivp of that ODE (not the closed form the module uses), for a positive and a
    negative held damping, and against Jung's period (damping b, the product b Phi held), which differs.
    """
    from scipy.integrate import solve_ivp

    g = DuanVariableDampingGains(m_kg=1.0, b_n_s_per_m=400.0, sigma=0.01, eps_m_per_s=1e-3)
    dt = 0.002
    for phi, v0 in ((2e-3, 4e-3), (-1e-2, 4e-3)):  # b_n = 400 (1 + phi / 5e-3): 560 and -400 N s/m
        ctrl = DuanVariableDamping(g)
        ctrl.reset(dt, 0.2)
        row = np.zeros(1, np.int64)
        ctrl.started[0], ctrl.phi_m_per_s[0], ctrl.e_f_prev[0] = True, phi, 0.0  # mid-episode: Phi, no update
        ctrl.filter.reset(row, 0.01, v0)
        obs = IdealPlant(1e4, F_D, X_D, x_e_m=X_E).reset()[None, :]  # just contact: f = 0, e_f = 50 N
        ctrl.act_rows(row, obs)
        x_dc = ctrl.x_dc[0]
        b_n = 400.0 + 400.0 * phi / (v0 + 1e-3)
        w = -F_D
        sol = solve_ivp(lambda t, y: [y[1], (w - b_n * y[1]) / 1.0], (0.0, dt), [0.01, v0], rtol=1e-12, atol=1e-15)
        assert ctrl.b_t[0] == pytest.approx(b_n, rel=1e-12)
        assert x_dc == pytest.approx(sol.y[0, -1], rel=1e-9)
        assert ctrl.filter.v[0] == pytest.approx(sol.y[1, -1], rel=1e-9)
        jung = JungHsiaBonitz(JungHsiaBonitzGains(m_kg=1.0, b_n_s_per_m=400.0, eta=0.01))
        jung.reset(dt, 0.2)
        jung.started[0], jung.phi_m_per_s[0], jung.e_f_prev[0] = True, phi, 0.0
        jung.filter.reset(row, 0.01, v0)
        jung.act_rows(row, obs)
        assert abs(jung.x_dc[0] - x_dc) > 1e-6  # 1 um apart after one period: a different law


def test_duan_diverges_where_jung_converges():
    """The held damping, not the held product: eps = 1e-6 m/s on a soft wall lets b_n go hugely negative
    near v = 0, and the filter grows by exp(|b_n| T / m) in a period; Jung's law settles on f_d."""
    jung = run(JungHsiaBonitz(JungHsiaBonitzGains(eta=0.005)), 1e3)
    assert abs(jung[-1] - F_D) < TOL_N
    duan_ctrl = DuanVariableDamping(DuanVariableDampingGains(sigma=0.005, eps_m_per_s=1e-6))
    plant = IdealPlant(k_e_n_per_m=1e3, f_d_n=F_D, x_d_m=X_D, x_e_m=X_E)
    obs = plant.reset()
    duan_ctrl.reset(plant.dt, plant.x_dc_scale_m)
    b_min, saturated = math.inf, 0
    for _ in range(N_STEPS):
        obs = plant.step(duan_ctrl.act(obs))
        b_min = min(b_min, duan_ctrl.b_t[0])
        saturated += abs(duan_ctrl.x_dc[0]) >= plant.x_dc_scale_m
    assert b_min < -1e4 and saturated > 0  # the filter left the action range


@pytest.mark.parametrize("cls", PEERS, ids=lambda c: c.name)
def test_reset_starts_a_fresh_episode(cls):
    ctrl = cls.from_preset("default")
    first = run(ctrl, switch, n_steps=600)
    second = run(ctrl, switch, n_steps=600)
    np.testing.assert_array_equal(first, second)


@pytest.mark.parametrize("cls", PEERS, ids=lambda c: c.name)
def test_registry_presets_and_search_space(cls):
    assert CONTROLLERS[cls.name] is cls
    assert isinstance(make_controller(f"{cls.name}:default"), cls)
    assert cls.PRESETS["default"] == cls.GAINS()
    assert "tuned" not in cls.PRESETS
    default = cls.PRESETS["default"].to_dict()
    for field, (low, high, scale) in cls.SEARCH_SPACE.items():
        assert field in default
        assert scale in ("log", "linear")
        assert low < high and (scale == "linear" or low > 0)
        assert low <= default[field] <= high, f"{cls.name}.{field}: default outside the search space"
        cls.GAINS(**{field: low})  # the bounds themselves are valid gains
        cls.GAINS(**{field: high})


@pytest.mark.parametrize("gains_cls, field, value", [
    (AdmittancePIGains, "k_i_m_per_n_s", 0.0),
    (AdmittancePIGains, "k_p_m_per_n", -1e-6),
    (SerajiColbaughGains, "b_n_s_per_m", -1.0),
    (SerajiColbaughGains, "sigma_f_n", 0.0),
    (SerajiColbaughGains, "k_e0_n_per_m", math.nan),
    (SerajiColbaughGains, "discretization", "rk4"),
    (JungHsiaBonitzGains, "m_kg", 0.0),
    (JungHsiaBonitzGains, "eta", -0.1),
    (DuanVariableDampingGains, "eps_m_per_s", 0.0),
    (DuanVariableDampingGains, "sigma", "fast"),
])
def test_invalid_gains_raise_config_error_naming_the_field(gains_cls, field, value):
    with pytest.raises(ConfigError, match=re.escape(f"gains.{field}")):
        gains_cls(**{field: value})


@pytest.mark.parametrize("cls", PEERS, ids=lambda c: c.name)
def test_unknown_gain_key_is_rejected(cls):
    with pytest.raises(ConfigError, match="not_a_gain"):
        cls.GAINS.from_dict({"not_a_gain": 1.0})
