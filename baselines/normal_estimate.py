"""The classical estimate of a contact surface's normal from the wrist force and the tool's velocity.

Method (after Yoshikawa & Sudou 1993, "Dynamic hybrid position/force control of robot manipulators: on-line
estimation of unknown constraint", IEEE Trans. Robotics and Automation 9(2), and Karayiannidis & Doulgeri
2009, "Adaptive control of robot contact tasks with on-line learning of planar surfaces", Automatica 45(10)):
on a surface the contact force is the normal force
along the outward normal n plus Coulomb friction along -v_t, and the sliding velocity v_t is tangent to the
surface. So the force with its component along the velocity removed points along n:

    f_c = f - w                                    the contact force (w: the tool's static weight, see below)
    g   = f_c - (f_c . v_hat) v_hat                friction removed (v_hat = v / |v|, only while sliding)
    n_raw = g / |g|
    n_hat <- n_hat + alpha (n_raw - n_hat),  alpha = 1 - exp(-T / tau_s),  then renormalised

and out of contact (|f_c| below ``contact_threshold_n``, or n_raw more than ``max_angle_rad`` from the
nominal normal: a reading no surface near the nominal one can give, e.g. an impact's inertia) the target
n_raw is the nominal normal, so the estimate returns to it with the same filter. The first update starts
the filter at its target (no lag at the start); ``tau_s = 0`` is no filter (n_hat = n_raw).

What we changed: Yoshikawa & Sudou estimate an unknown frictionless constraint's normal on line from the
measured force and the motion along the constraint; Karayiannidis & Doulgeri learn a planar surface's
normal on line with friction present, from the motion's direction. We keep only the part both rest on
(the normal is the force direction with the sliding direction's share removed), filter it with a
first-order low-pass instead of an adaptive law for one plane (the surfaces here are curved), and fall
back to the path's nominal normal (which the task gives) where the force says nothing.

Friction removal runs only while the tool slides: |v| above ``v_slide_m_s`` (below it the regularised
friction is small and its direction is noise) and v within 60 degrees of the nominal tangent plane
(``|v_hat . n_nominal| < 0.5``; an approach or an impact moves the tool along the normal, where removing
the force's component along v would remove the normal force itself). Removing it along the measured v
assumes v is tangent to the true surface (sliding in sustained contact): it makes n_raw perpendicular to v,
so a normal velocity component v_n (the penetration changing) tilts it by about asin(|v_n| / |v|).

The wrist reading and the tool's weight: ``FTI/SurfaceTracking-v0`` reads, in the world frame, contact +
weight - inertia, and subtracts the static weight only with ``gravity_compensation=True``; the observation
does not say which. Assumption: the env's default, not compensated: ``w = (0, 0, -m g)`` with m the tool's
mass in the model (:func:`model_tool_weight_n`); pass ``tool_weight_n=0`` for a compensated env. The tool's
inertia (m times its acceleration: tens of N at an impact, several N where a raster stroke turns) is not
removed: the acceleration is not observed and differencing the velocity would add noise.

Everything is written on arrays of N rows: state (N, 3), inputs (N, 3); a row never depends on another.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from fti_env.validation import ConfigError, non_negative, positive

GRAVITY_M_S2 = 9.81


@functools.cache
def model_tool_weight_n() -> float:
    """The static weight m g (N) of what the wrist sensor carries in the surface task's model (0.8 kg)."""
    from fti_env.surface_model import load_surface_model, tool_mass_kg

    return tool_mass_kg(load_surface_model()) * GRAVITY_M_S2


def _unit(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x / |x| row by row, |x|); a zero row stays zero."""
    norm = np.sqrt(np.sum(x * x, axis=1))
    return x / np.where(norm > 0.0, norm, 1.0)[:, None], norm


class NormalEstimate:
    """The filtered normal estimate of N rows (see the module docstring). ``update`` once per control period."""

    def __init__(self, num_rows: int, dt_s: float, tau_s: float = 0.02, contact_threshold_n: float = 3.0,
                 v_slide_m_s: float = 0.005, max_angle_rad: float = math.radians(45.0),
                 tool_weight_n: float | None = None):
        if not isinstance(num_rows, int) or num_rows < 1:
            raise ConfigError(f"num_rows: expected a positive int, got {num_rows!r}")
        self.num_rows = num_rows
        self.dt_s = positive("dt_s", dt_s)
        self.tau_s = non_negative("tau_s", tau_s)
        self.contact_threshold_n = non_negative("contact_threshold_n", contact_threshold_n)
        self.v_slide_m_s = positive("v_slide_m_s", v_slide_m_s)
        self.max_angle_rad = positive("max_angle_rad", max_angle_rad)
        w = model_tool_weight_n() if tool_weight_n is None else non_negative("tool_weight_n", tool_weight_n)
        self.weight = np.array([0.0, 0.0, -w])  # the weight's force in the reading (world frame)
        self.alpha = 1.0 if tau_s == 0.0 else 1.0 - math.exp(-self.dt_s / tau_s)
        self.n_hat = np.full((num_rows, 3), np.nan)
        self.in_contact = np.zeros(num_rows, bool)
        self.reset()

    def reset(self, rows=None) -> None:
        """Forget the estimate of ``rows`` (all by default): their next update starts at its target."""
        rows = slice(None) if rows is None else rows
        self.n_hat[rows] = np.nan
        self.in_contact[rows] = False

    def contact_force(self, force_n: np.ndarray) -> np.ndarray:
        """The contact force (N, 3): the reading with the tool's static weight removed."""
        return np.asarray(force_n, dtype=np.float64) - self.weight

    def target(self, force_n: np.ndarray, velocity_m_s: np.ndarray, nominal_normal: np.ndarray) -> np.ndarray:
        """The unfiltered estimate n_raw (N, 3), the nominal normal where the force says nothing; sets
        ``in_contact``."""
        f_c = self.contact_force(force_n)
        v = np.asarray(velocity_m_s, dtype=np.float64)
        n_nom, _ = _unit(np.asarray(nominal_normal, dtype=np.float64))
        v_hat, speed = _unit(v)
        sliding = (speed > self.v_slide_m_s) & (np.abs(np.sum(v_hat * n_nom, axis=1)) < 0.5)
        along_v = np.where(sliding, np.sum(f_c * v_hat, axis=1), 0.0)
        n_raw, g_norm = _unit(f_c - along_v[:, None] * v_hat)
        _, f_norm = _unit(f_c)
        plausible = np.sum(n_raw * n_nom, axis=1) > math.cos(self.max_angle_rad)
        self.in_contact = (f_norm > self.contact_threshold_n) & (g_norm > 0.0) & plausible
        return np.where(self.in_contact[:, None], n_raw, n_nom)

    def update(self, force_n: np.ndarray, velocity_m_s: np.ndarray, nominal_normal: np.ndarray) -> np.ndarray:
        """One control period: the wrist force (N, 3) in the world frame, the tool's velocity (N, 3), the
        nominal outward normal (N, 3); returns the estimate n_hat (N, 3), unit rows (a view of the state)."""
        target = self.target(force_n, velocity_m_s, nominal_normal)
        fresh = np.isnan(self.n_hat[:, 0])
        n = np.where(fresh[:, None], target, self.n_hat + self.alpha * (target - self.n_hat))
        self.n_hat[:], _ = _unit(n)
        # a filtered step between two opposite targets can pass through zero: take the target there
        zero = np.sum(self.n_hat * self.n_hat, axis=1) == 0.0
        if zero.any():
            self.n_hat[zero] = target[zero]
        return self.n_hat
