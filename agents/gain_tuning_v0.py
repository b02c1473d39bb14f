"""``FTI/GainTuning-v0``: an agent schedules the Lee & Buss gains; the law runs inside ``step``.

## Description

Wraps ``FTI/ForceTracking-v0``: the Lee & Buss (2008) law
(:class:`baselines.lee_buss.LeeBuss`) runs at the scenario's control rate (``control_hz``, 500 Hz by default) inside
each ``step``, and the agent chooses its gains once per decision, every
``control_steps_per_decision`` control steps (default 10): the decision rate
``decision_hz = control_hz / control_steps_per_decision``, 50 Hz at 500 Hz. The
loop is :class:`agents.gain_schedule.GainScheduler`, the one the policy
controller runs at evaluation. The
sampled-loop analysis (``docs/sampled_stability.md``) shows that the stable
range of k0 k_f scales with the damping b over k_e T, so the agent sets b too.

## Action Space

``Box(-1, 1, (3,), float32)``: (k_f, k_v, b) on the log scale tabulated in
:mod:`agents.gain_schedule` (centre = the tuned preset frozen for v0, ends
reaching the paper preset). Out-of-range actions are clipped; an action that is not real finite
numbers of shape (3,) raises ``ValueError``; ``step`` before ``reset`` or after the episode ended
raises ``RuntimeError`` (:mod:`agents.decision_env`, which also says how the env pickles).

## Observation Space

``Box(low, high, (17,), float32)``: what the law sees, a short history of e_f
and the current gains; table and bounds in :mod:`agents.gain_schedule`. Never NaN.

## Rewards

Per decision, each term a mean over the window's control steps, true force f:
``reward = reward_tracking + reward_safety + reward_contact + reward_terminal`` with
``reward_tracking = -mean(min(|f_d - f| / f_d, 2))``,
``reward_safety = -mean(f > 1.5 f_d)``,
``reward_contact = -mean(f == 0 after first contact)`` and
``reward_terminal = -50`` on the decision that terminates. Terms in ``info``.

## Episode End

As the wrapped env: terminations carry ``info["termination_reason"]``;
truncation at the scenario's duration. ``reset(options={"scenario": ...})``
swaps the scenario for one episode.

## Arguments

``gymnasium.make("FTI/GainTuning-v0", scenario="random/train", control_steps_per_decision=10)``

## Version History

- v0, metadata, not a new version (no number the env produces changed): finite observation bounds (the
  features' own clip), ``render_fps`` the decision rate from construction on, ``human`` and ``depth_array``
  rendering.
- v0: first release.
"""

from __future__ import annotations

from typing import Any

from agents.decision_env import DecisionEnv
from agents.gain_schedule import GainScheduler

TERMINAL_PENALTY = 50.0


class GainTuningEnv(DecisionEnv):
    """:class:`agents.decision_env.DecisionEnv` over :class:`agents.gain_schedule.GainScheduler`,
    with v0's fixed terminal penalty and the gains in ``info["gains"]`` (frozen)."""

    def __init__(self, scenario: Any = "random/train", control_steps_per_decision: int = 10,
                 render_mode: str | None = None):
        super().__init__(GainScheduler(control_steps_per_decision), scenario, None, render_mode,
                         ezpickle_args=(scenario, control_steps_per_decision, render_mode))

    def _terminal_reward(self, decisions_left: int) -> float:
        return -TERMINAL_PENALTY

    def _step_info(self) -> dict:
        return {"gains": self.schedule.gains.to_dict()}
