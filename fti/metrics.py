"""Per-episode metrics of force tracking, version ``METRICS_VERSION``. The names are public interface.

All are computed from the true contact force f (not the sensor's reading), on
every control sample of one episode (t = 0 .. the last sample recorded),
e_f = f_d - f. A value that does not exist for an episode is ``None`` (``null``
in the results JSON) and is counted as missing by the aggregates, never dropped.

- ``force_rmse`` (N): RMS of e_f over the whole episode, in contact or not (a
  tool hovering off the wall has ``force_rmse`` = RMS(f_d)). The score's input.
- ``tracking_error`` (N): mean |e_f| over the samples at least ``TRANSIENT_S``
  = 1 s after the start and after every event (an f_d step, a k_e switch, the
  tool's planned crossing of a wall step): the steady-state error for a
  constant f_d, the tracking error of a ramp or sine f_d. The window is the same
  for every controller. ``None`` if no sample qualifies (an episode ended early).
- ``peak_force`` (N): the largest f.
- ``overshoot`` (N), per f_d step: the f_d steps split the episode into
  segments (the first starts at t = 0, its "step" is from the initial force to
  f_d(0)); in each, the largest excursion of f beyond f_d in the direction of
  the step (above f_d after a step up, below after a step down), at least 0.
  The episode's value is the largest over its steps.
- ``settling_time`` (s), per f_d step: the time from the segment's start to the
  first sample after which |e_f| stays within the band
  ``max(BAND_FRACTION |f_d|, BAND_MIN_N)`` = max(2 % of f_d, 0.5 N) until the
  segment ends (the last time the force is outside the band); 0 if it never
  leaves the band; ``None`` if the force is outside the band at the segment's
  last sample (it never settled). The episode's value is the largest over its
  steps, ``None`` if any step never settled.
- ``contact_loss_fraction``: fraction of the samples after first contact with
  f = 0; 1 if the tool never touched the wall.
- ``position_rmse`` (m): RMS of s - s_d, the tool's distance along the wall
  minus the planned motion's, over the whole episode.
- ``safety_events``: upward crossings of ``SAFETY_FACTOR`` x f_d (1.5 f_d, the
  comfort limit of a force-controlled task), plus 1 if the episode ended on the
  scenario's hard ``safety_force_n``.
- ``failed``: the episode terminated early (any ``termination_reason``:
  diverged, safety limit, contact lost for too long, ...) or, after first
  contact, had no contact on more than half of its samples (chatter). A tool
  that never touches the wall has not failed: it applies no force, which the
  score rates 0 by construction.
"""

from __future__ import annotations

import numpy as np

from fti_env.motion import on_grid as motion_on_grid
from fti_env.safety import SAFETY_FACTOR
from fti_env.scenario import once_per_scenario

METRICS_VERSION = "2"
TRANSIENT_S = 1.0
BAND_FRACTION = 0.02
BAND_MIN_N = 0.5
METRIC_NAMES = ("force_rmse", "tracking_error", "peak_force", "overshoot", "settling_time",
                "contact_loss_fraction", "position_rmse", "safety_events", "failed")


def episode_metrics(t_s, f_n, f_d_n, s_m, s_d_m, f_d_steps_s=(), disturbances_s=(),
                    termination_reason: str | None = None) -> dict:
    """The metrics above from equal-length arrays of one episode (t from 0).

    ``f_d_steps_s``: times of the f_d steps; ``disturbances_s``: times of the other
    events (k_e switches, wall steps); both only shape the windows above.
    """
    t = np.asarray(t_s, dtype=float)
    f = np.asarray(f_n, dtype=float)
    f_d = np.asarray(f_d_n, dtype=float)
    e = f_d - f
    touching = np.flatnonzero(f > 0)
    loss = float(np.mean(f[touching[0]:] == 0.0)) if touching.size else 1.0
    pos_err = np.asarray(s_m, dtype=float) - np.asarray(s_d_m, dtype=float)
    steps = sorted(float(x) for x in f_d_steps_s)
    overshoot, settling = _per_step(t, f, f_d, steps)
    return {
        "force_rmse": float(np.sqrt(np.mean(e**2))),
        "tracking_error": _tracking_error(t, e, steps + sorted(float(x) for x in disturbances_s)),
        "peak_force": float(f.max()),
        "overshoot": overshoot,
        "settling_time": settling,
        "contact_loss_fraction": loss,
        "position_rmse": float(np.sqrt(np.mean(pos_err**2))),
        "safety_events": _crossings(f > SAFETY_FACTOR * f_d) + int(termination_reason == "safety_limit"),
        "failed": bool(termination_reason is not None or (touching.size > 0 and loss > 0.5)),
    }


def _tracking_error(t: np.ndarray, e: np.ndarray, events: list[float]) -> float | None:
    keep = t >= TRANSIENT_S
    for ev in events:
        keep &= ~((t >= ev) & (t < ev + TRANSIENT_S))
    return float(np.mean(np.abs(e[keep]))) if keep.any() else None


def _per_step(t: np.ndarray, f: np.ndarray, f_d: np.ndarray, steps: list[float]):
    """(overshoot, settling_time) over the segments between f_d steps."""
    starts = [0] + [int(np.searchsorted(t, s, side="left")) for s in steps if s < t[-1]]
    bounds = [*starts, t.size]
    band = np.maximum(BAND_FRACTION * np.abs(f_d), BAND_MIN_N)
    overshoot, settling = 0.0, 0.0
    for j in range(len(starts)):
        a, b = bounds[j], bounds[j + 1]
        if b <= a:
            continue
        before = f[a] if j == 0 else f_d[a - 1]  # the first "step" rises from the initial force
        direction = 1.0 if f_d[a] >= before else -1.0
        overshoot = max(overshoot, float(max(0.0, (direction * (f[a:b] - f_d[a:b])).max())))
        outside = np.flatnonzero(np.abs(f_d[a:b] - f[a:b]) > band[a:b])
        if outside.size == 0:
            continue
        last = outside[-1]
        if last == b - a - 1 or settling is None:
            settling = None
            continue
        settling = max(settling, float(t[a + last + 1] - t[a]))
    return overshoot, settling


def _crossings(above: np.ndarray) -> int:
    """Number of False -> True transitions (a run starting at sample 0 counts)."""
    a = np.asarray(above, dtype=bool)
    return int(a[0]) + int(np.count_nonzero(a[1:] & ~a[:-1]))


def f_d_steps(scenario) -> list[float]:
    """Times (s) of the scenario's f_d steps."""
    return list(scenario.force.params["switch_times_s"]) if scenario.force.kind == "step" else []


def disturbances(scenario) -> list[float]:
    """Times (s) of the scenario's other events: k_e switches and the planned crossings of the wall's steps
    (the profile's ``disturbance_positions_m``, reached by the planned motion s_d(t) on the control grid)."""
    return list(_disturbances(scenario))


@once_per_scenario
def _disturbances(scenario) -> tuple[float, ...]:
    events = list(scenario.wall.stiffness.switch_times_s)
    positions = scenario.wall.profile.disturbance_positions_m()
    if positions:
        t = np.arange(scenario.n_control_steps + 1) / scenario.control_hz
        s_d = np.array([scenario.motion(float(tk))[0] for tk in t])
        for position in positions:
            crossed = np.flatnonzero(s_d >= position)
            if crossed.size:
                events.append(float(t[crossed[0]]))
    return tuple(sorted(events))


def trace_metrics(trace, scenario) -> dict:
    """:func:`episode_metrics` of a :class:`fti.rollout.Trace` of ``scenario``."""
    t = trace["t_s"]
    n, period = len(t) - 1, scenario.control_period_s
    if n <= scenario.n_control_steps and np.array_equal(t, np.arange(n + 1) * period):  # the env's t_k = k T
        s_d = np.array(motion_on_grid(scenario.motion, period, scenario.n_control_steps)[0][: n + 1])
    else:
        s_d = np.array([scenario.motion(tk)[0] for tk in t])
    return episode_metrics(trace["t_s"], trace["f_true_n"], trace["f_d_n"], trace["s_m"], s_d,
                           f_d_steps(scenario), disturbances(scenario), trace.termination_reason)
