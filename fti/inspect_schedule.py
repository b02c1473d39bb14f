"""What gains does a learned schedule choose? ``python -m fti.inspect_schedule ppo``.

Runs the policy on every scenario of the ``dev`` suite (seed 0) and prints, per
scenario sorted by its initial k_e, the median scheduled k_f, b, k_v and the
loop-speed ratio (1 + k0 k_f) / b (k0 from the controller's gains), which the
sampled stability limit bounds by about 2 / (k_e T) (T the scenario's control
period); then the correlation of log k_e with the log ratio.
"""

from __future__ import annotations

import sys

import gymnasium as gym
import numpy as np

from agents.policy_controller import load_policy_controller
from fti.rollout import run_episode
from fti.suites import load_suite


def schedule_table(spec: str) -> list[tuple[float, float, float, float, float, float]]:
    """Per dev scenario, sorted by k_e: (k_e, median k_f, median b, median k_v, k0, T) in SI units."""
    import fti_env  # noqa: F401

    env = gym.make("FTI/ForceTracking-v0")
    ctrl = load_policy_controller(spec)
    rows = []
    for sc in load_suite("dev").scenarios:
        tr = run_episode(env, ctrl, seed=0, scenario=sc)
        rows.append((sc.wall.stiffness.values_n_per_m[0], float(np.median(tr["ctrl_k_f"][1:])),
                     float(np.median(tr["ctrl_b_n_s_per_m"][1:])), float(np.median(tr["ctrl_k_v_s"][1:])),
                     ctrl.schedule.gains.k0_n_per_m, sc.control_period_s))
    return sorted(rows)


if __name__ == "__main__":
    rows = schedule_table(sys.argv[1] if len(sys.argv) > 1 else "ppo")
    print("k_e [N/m]   median k_f   median b [N s/m]   median k_v [s]   (1+k0 k_f)/b [m/(N s)]   "
          "limit ~2/(k_e T)")
    for k_e, k_f, b, k_v, k0, dt in rows:
        print(f"{k_e:9.0f}   {k_f:10.3g}   {b:16.3g}   {k_v:14.3g}   {(1 + k0 * k_f) / b:12.3g}   "
              f"{2 / (k_e * dt):10.3g}")
    ke = np.log([r[0] for r in rows])
    ratio = np.log([(1 + k0 * k_f) / b for _, k_f, b, _, k0, _ in rows])
    print(f"correlation of log k_e with log (1 + k0 k_f)/b over {len(rows)} dev scenarios: "
          f"{np.corrcoef(ke, ratio)[0, 1]:.2f}")
