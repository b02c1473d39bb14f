"""Lee & Buss (2008) in continuous time, the 1-DoF case: the model, its closed loop and equilibrium.

The model
---------
The tool is where the impedance filter puts it (ideal inner loop, x = x_c =
x_d - x_dc) and presses on the paper's spring wall (eq. 4),

    f = k_e(t) max(0, x - x_e(t)),   x_e(t) = x_e + delta(s(t)),

with the wall profile delta(s) (:class:`fti_env.wall_profile.WallProfile`) read
along the motion s(t) (:class:`fti_env.motion.Motion`) and the stiffness
schedule k_e(t) (:class:`fti_env.wall_stiffness.StiffnessSchedule`), all taken
from the same YAML presets as the 7-DoF env (``configs/scenarios/paper/fig*.yaml``).
The law, eqs. (6)-(9), written with the product k(t) x_dc only (never divided by x_dc):

    m x_dc'' + b x_dc' = f - k(t) x_dc,   k(t) x_dc = k0 (k_f e_f + k_v de_f/dt),   e_f = f_d - f.

Pure impedance (Fig. 5) is the same filter with k(t) x_dc replaced by k x_dc.
Both are covered by one equation with K_f = k0 k_f, K_v = k0 k_v, a fixed k:

    m x_dc'' + b x_dc' = f - k x_dc - K_f e_f - K_v de_f/dt.            (*)

Derivation of the closed loop
-----------------------------
In contact, with k_e and f_d constant, f = k_e (x_d - x_e(t) - x_dc), so
de_f/dt = -df/dt = k_e (x_dc' + x_e'(t)). Substituted in (*):

    m x_dc'' + (b + K_v k_e) x_dc' + (k + (1 + K_f) k_e) x_dc = forcing(x_d, x_e(t), f_d),

a linear ODE with characteristic polynomial m s^2 + (b + K_v k_e) s + (k + (1 + K_f) k_e).
For the paper's gains (m, b, K_f, K_v k_e) = (1, 1e2, 1e6, 2.6e8) its poles are

    s_fast ~ -(b + K_v k_e)/m = -2.6e8 1/s,   s_slow ~ -(1 + K_f) k_e/(b + K_v k_e) = -38.46 1/s,

so the force settles as a first-order lag with time constant
tau = (b + K_v k_e)/((1 + K_f) k_e) ~ K_v/(1 + K_f) = 26 ms (independent of k_e up
to b/((1 + K_f) k_e) = 1e-8 s); the fast pole makes the system extremely stiff. At
rest (x_dc'' = x_dc' = 0, x_e constant) (*) gives f = K_f e_f, i.e. eq. (13):

    e_ss = f_d/(1 + K_f),   f_ss = f_d K_f/(1 + K_f),   x_dc,ss = x_d - x_e - f_ss/k_e,
    k_ss = f_ss / x_dc,ss   (negative when x_d - x_e < f_ss/k_e: Fig. 7).

Pure impedance (K_f = K_v = 0): f_ss = k k_e/(k + k_e) (x_d - x_e), eq. (5).

The solver: :mod:`fti.studies.continuous_solver`; the paper's figures and table:
:mod:`fti.studies.paper_continuous`. The gains are the presets of
:class:`baselines.lee_buss.LeeBuss` and :class:`baselines.pure_impedance.PureImpedance`
(``paper``), their one home.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from baselines.lee_buss import K_GUARD_M, PAPER_GAINS
from baselines.pure_impedance import PureImpedance
from fti_env.motion import Motion
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError, as_float, choice, exact, non_negative, positive
from fti_env.wall_profile import WallProfile
from fti_env.wall_stiffness import StiffnessSchedule

LAWS = ("lee_buss", "pure_impedance")
PAPER_CASES = ("fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11")
_PAPER_PURE = PureImpedance.PRESETS["paper"]


@dataclasses.dataclass(frozen=True)
class PaperCase:
    """One 1-DoF case: wall, desired force, law and gains, start, duration (SI units).

    ``law = "lee_buss"`` uses (m, b, k0, k_f, k_v); ``"pure_impedance"`` uses (m, b, k).
    ``x_dc0_m = None`` is the paper's just-contact start x_dc(0) = x_d - x_e(0).
    """

    name: str
    x_d_m: float
    k_e: StiffnessSchedule
    x_e_m: float = 0.4
    profile: WallProfile = dataclasses.field(default_factory=lambda: WallProfile.from_config({"kind": "flat"}))
    motion: Motion = dataclasses.field(default_factory=Motion)
    f_d_n: float = 50.0
    law: str = "lee_buss"
    m_kg: float = PAPER_GAINS.m_kg
    b_n_s_per_m: float = PAPER_GAINS.b_n_s_per_m
    k0_n_per_m: float = PAPER_GAINS.k0_n_per_m
    k_f: float = PAPER_GAINS.k_f
    k_v_s: float = PAPER_GAINS.k_v_s
    k_n_per_m: float = _PAPER_PURE.k_n_per_m
    duration_s: float = 10.0
    x_dc0_m: float | None = None
    v_dc0_m_per_s: float = 0.0
    sample_dt_s: float = 5.0e-4
    description: str = ""

    def __post_init__(self):
        if not isinstance(self.k_e, StiffnessSchedule):
            raise ConfigError(f"k_e: expected a StiffnessSchedule, got {type(self.k_e).__name__}")
        if not isinstance(self.profile, WallProfile):
            raise ConfigError(f"profile: expected a WallProfile, got {type(self.profile).__name__}")
        if not isinstance(self.motion, Motion):
            raise ConfigError(f"motion: expected a Motion, got {type(self.motion).__name__}")
        for s_k in self.profile.kinks():  # x_e(t) must be continuous (a kink is fine, a jump is not)
            jump = self.profile.offset(s_k + 1e-12) - self.profile.offset(s_k - 1e-12)
            if abs(jump) > 1e-9:
                raise ConfigError(f"profile.kind: {self.profile.kind!r} jumps by {exact(jump)} m at s = {exact(s_k)} m; "
                                  "the continuous-time model needs a continuous wall x_e(t)")
        choice("law", self.law, LAWS)
        as_float("x_d_m", self.x_d_m)
        as_float("x_e_m", self.x_e_m)
        positive("f_d_n", self.f_d_n)
        positive("m_kg", self.m_kg)
        positive("b_n_s_per_m", self.b_n_s_per_m)
        positive("k0_n_per_m", self.k0_n_per_m)
        non_negative("k_f", self.k_f)
        non_negative("k_v_s", self.k_v_s)
        non_negative("k_n_per_m", self.k_n_per_m)
        positive("duration_s", self.duration_s)
        if self.x_dc0_m is not None:
            as_float("x_dc0_m", self.x_dc0_m)
        as_float("v_dc0_m_per_s", self.v_dc0_m_per_s)
        as_float("sample_dt_s", self.sample_dt_s, low=1e-6, high=0.01)

    # ---- the law in the form (*) of the module docstring
    @property
    def k_fixed_n_per_m(self) -> float:
        """The fixed stiffness k of (*): k for pure impedance, 0 for Lee & Buss."""
        return self.k_n_per_m if self.law == "pure_impedance" else 0.0

    @property
    def big_k_f(self) -> float:
        """K_f = k0 k_f (dimensionless); 0 for pure impedance."""
        return self.k0_n_per_m * self.k_f if self.law == "lee_buss" else 0.0

    @property
    def big_k_v_s(self) -> float:
        """K_v = k0 k_v (s); 0 for pure impedance."""
        return self.k0_n_per_m * self.k_v_s if self.law == "lee_buss" else 0.0

    def x_e_at(self, t_s: float) -> float:
        """Wall position x_e(t) = x_e + delta(s(t)) under the tool (m)."""
        return self.x_e_m + self.profile.offset(self.motion(t_s)[0])

    def x_e_rate_at(self, t_s: float) -> float:
        """dx_e/dt = delta'(s) s'(t) (m/s)."""
        s, v, _ = self.motion(t_s)
        return self.profile.slope(s) * v

    def initial_x_dc_m(self) -> float:
        return self.x_d_m - self.x_e_at(0.0) if self.x_dc0_m is None else self.x_dc0_m


def case_from_scenario(scenario, law: str = "lee_buss", **overrides) -> PaperCase:
    """A :class:`PaperCase` from a scenario name (``"paper/fig9"``), YAML path, dict or Scenario.

    Reads x_d, the wall (x_e, profile, stiffness schedule), the motion, f_d and the
    duration; gains and start come from :class:`PaperCase` defaults or ``overrides``.
    """
    sc = load_scenario(scenario)
    if not isinstance(sc, Scenario):
        raise ConfigError("scenario: a randomized family has no single 1-DoF case; pass one scenario")
    if sc.force.kind != "constant":
        raise ConfigError(f"force.kind: the 1-DoF reproduction supports 'constant', got {sc.force.kind!r}")
    fields = dict(name=sc.name, description=sc.description, x_d_m=sc.x_d_m, k_e=sc.wall.stiffness,
                  x_e_m=sc.wall.x_e_m, profile=sc.wall.profile, motion=sc.motion, f_d_n=sc.force(0.0),
                  duration_s=sc.duration_s, law=law)
    fields.update(overrides)
    return PaperCase(**fields)


def paper_case(name: str) -> PaperCase:
    """The paper's case ``fig5`` .. ``fig11`` from ``configs/scenarios/paper/<name>.yaml``.

    ``fig5`` is pure impedance (m, b, k) = (1, 1e2, 1e3); the others use the
    paper's law with (m, b, k0, k_f, k_v) = (1, 1e2, 1e3, 1e3, 26).
    """
    choice("case", name, PAPER_CASES)
    if name == "fig5":
        g = _PAPER_PURE
        return case_from_scenario(f"paper/{name}", law="pure_impedance", m_kg=g.m_kg, b_n_s_per_m=g.b_n_s_per_m,
                                  k_n_per_m=g.k_n_per_m)
    return case_from_scenario(f"paper/{name}", law="lee_buss")


def closed_loop_poles(case: PaperCase, k_e_n_per_m: float) -> np.ndarray:
    """Roots of m s^2 + (b + K_v k_e) s + (k + (1 + K_f) k_e), slow one first (1/s)."""
    k_e = positive("k_e_n_per_m", k_e_n_per_m)
    a2, a1 = case.m_kg, case.b_n_s_per_m + case.big_k_v_s * k_e
    a0 = case.k_fixed_n_per_m + (1.0 + case.big_k_f) * k_e
    disc = a1 * a1 - 4.0 * a2 * a0
    if disc >= 0.0:  # real: the cancellation-free pair (q = -(a1 + sqrt(disc))/2)
        q = -0.5 * (a1 + math.sqrt(disc))
        return np.array([a0 / q, q / a2])
    r = np.roots([a2, a1, a0])
    return r[np.argsort(-r.real)]


def expected_steady_state(case: PaperCase, t_s: float | None = None) -> dict[str, float]:
    """The equilibrium at time t_s (default: the end) for the k_e and x_e of that time.

    Lee & Buss: e_ss = f_d/(1 + k0 k_f); pure impedance: f_ss = k k_e/(k + k_e) (x_d - x_e).
    Also the force time constant tau = -1/s_slow (for pure impedance, whose poles are
    complex, -1/Re(s): the decay time of the oscillation's envelope).
    """
    t = case.duration_s if t_s is None else t_s
    k_e = case.k_e(t)
    x_e = case.x_e_at(t)
    if case.law == "lee_buss":
        f_ss = case.f_d_n * case.big_k_f / (1.0 + case.big_k_f)
    else:
        k = case.k_n_per_m
        f_ss = k * k_e / (k + k_e) * (case.x_d_m - x_e)
    x_dc = case.x_d_m - x_e - f_ss / k_e
    return {"f_ss_n": f_ss, "e_ss_n": case.f_d_n - f_ss, "x_dc_ss_m": x_dc,
            "k_ss_n_per_m": f_ss / x_dc if abs(x_dc) > K_GUARD_M else math.nan,
            "tau_s": -1.0 / closed_loop_poles(case, k_e)[0].real}
