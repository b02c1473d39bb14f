"""Per-episode metrics of force tracking. The names are public interface.

All are computed from the true contact force f (not the sensor's reading), on
the samples of one episode at the control rate. Definitions:

- **contact phase**: from the first sample with f > 0 to the end of the episode.
- ``force_rmse`` (N): root mean square of e_f = f_d - f over the contact phase.
- ``steady_state_error`` (N): mean |e_f| over the *settled windows*: contact-phase
  samples at least ``SETTLE_S`` = 1.0 s after first contact and at least
  ``SETTLE_S`` after every event (a k_e switch or an f_d step). NaN if there are none.
- ``peak_force`` (N): the largest f.
- ``overshoot`` (N): the largest f - f_d over the contact phase, at least 0.
- ``settling_time`` (s): the first time at which |e_f| enters the band
  ``max(BAND_FRACTION f_d, BAND_MIN_N)`` = max(2% f_d, 0.5 N) and stays in it for
  ``HOLD_S`` = 0.5 s; the episode's duration if that never happens.
- ``contact_loss_fraction``: fraction of contact-phase samples with f = 0 (1 if never in contact).
- ``position_rmse`` (m): root mean square of s - s_d, the tool's distance along the
  wall minus the planned motion's, over the whole episode.
- ``safety_events``: number of upward crossings of ``SAFETY_FACTOR`` x f_d
  (= 1.5 f_d, the comfort limit of a force-controlled task) plus 1 if the episode
  ended on the scenario's hard ``safety_force_n``.
- ``failed``: the episode terminated early (any ``termination_reason``), never
  touched the wall, or lost contact for more than half of the contact phase.
"""

from __future__ import annotations

import math

import numpy as np

SETTLE_S = 1.0
BAND_FRACTION = 0.02
BAND_MIN_N = 0.5
HOLD_S = 0.5
SAFETY_FACTOR = 1.5
METRIC_NAMES = ("force_rmse", "steady_state_error", "peak_force", "overshoot", "settling_time",
                "contact_loss_fraction", "position_rmse", "safety_events", "failed")


def episode_metrics(t_s, f_n, f_d_n, s_m, s_d_m, events_s=(), termination_reason: str | None = None,
                    duration_s: float | None = None) -> dict:
    """The metrics above from equal-length arrays of one episode (t from 0)."""
    t = np.asarray(t_s, dtype=float)
    f = np.asarray(f_n, dtype=float)
    f_d = np.asarray(f_d_n, dtype=float)
    e = f_d - f
    duration = float(t[-1]) if duration_s is None else float(duration_s)
    touching = np.flatnonzero(f > 0)
    pos_err = np.asarray(s_m, dtype=float) - np.asarray(s_d_m, dtype=float)
    out = {
        "peak_force": float(f.max()),
        "position_rmse": float(np.sqrt(np.mean(pos_err**2))),
        "safety_events": _crossings(f > SAFETY_FACTOR * f_d) + int(termination_reason == "safety_limit"),
    }
    if touching.size == 0:
        out.update(force_rmse=float(np.sqrt(np.mean(e**2))), steady_state_error=math.nan,
                   overshoot=0.0, settling_time=duration, contact_loss_fraction=1.0, failed=True)
        return out
    c0 = touching[0]
    ec, fc = e[c0:], f[c0:]
    settled = t >= t[c0] + SETTLE_S
    for ev in events_s:
        settled &= ~((t >= ev) & (t < ev + SETTLE_S))
    settled[:c0] = False
    loss = float(np.mean(fc == 0.0))
    out.update(
        force_rmse=float(np.sqrt(np.mean(ec**2))),
        steady_state_error=float(np.mean(np.abs(e[settled]))) if settled.any() else math.nan,
        overshoot=float(max(0.0, (-ec).max())),
        settling_time=_settling_time(t, e, f_d, duration),
        contact_loss_fraction=loss,
        failed=bool(termination_reason is not None or loss > 0.5),
    )
    return out


def _crossings(above: np.ndarray) -> int:
    """Number of False -> True transitions (a run starting at sample 0 counts)."""
    a = np.asarray(above, dtype=bool)
    return int(a[0]) + int(np.count_nonzero(a[1:] & ~a[:-1]))


def _settling_time(t: np.ndarray, e: np.ndarray, f_d: np.ndarray, duration: float) -> float:
    inside = np.abs(e) <= np.maximum(BAND_FRACTION * f_d, BAND_MIN_N)
    dt = t[1] - t[0] if t.size > 1 else 1.0
    hold = max(1, int(round(HOLD_S / dt)))
    run = 0
    for i, ok in enumerate(inside):
        run = run + 1 if ok else 0
        if run >= hold:
            return float(t[i - hold + 1])
    return duration


def scenario_events(scenario) -> list[float]:
    """Times (s) of the scenario's discontinuities: k_e switches and f_d steps."""
    events = list(scenario.wall.stiffness.switch_times_s)
    if scenario.force.kind == "step":
        events += list(scenario.force.params["switch_times_s"])
    return sorted(events)


def trace_metrics(trace, scenario) -> dict:
    """:func:`episode_metrics` of a :class:`fti.rollout.Trace` of ``scenario``."""
    s_d = np.array([scenario.motion(t)[0] for t in trace["t_s"]])
    return episode_metrics(trace["t_s"], trace["f_true_n"], trace["f_d_n"], trace["s_m"], s_d,
                           scenario_events(scenario), trace.termination_reason, scenario.duration_s)
