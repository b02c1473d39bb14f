"""What gains does a learned schedule choose? ``python -m fti.inspect_schedule ppo``.

``python -m fti.inspect_schedule SPEC [SPEC ...] --out FIG.png`` also draws, for each policy, the loop
speed (1 + k0 k_f)/b it picks on each dev wall against that wall's k_e, beside the sampled-stability
rule 2 / (k_e T) (the exact ZOH limit is 1 to 2.05 times the rule, docs/sampled_stability.md).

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


def plot_schedules(specs: list[str], out) -> "Path":
    """One figure: each spec's median loop speed per dev wall against k_e, with the rule 2 / (k_e T)."""
    from fti.plots import plt, save_figure

    fig, ax = plt.subplots(figsize=(7, 4.5))
    k_all = []
    for spec in specs:
        rows = schedule_table(spec)
        k_e = np.array([r[0] for r in rows])
        speed = np.array([(1 + k0 * k_f) / b for _, k_f, b, _, k0, _ in rows])
        ax.loglog(k_e, speed, "o", ms=4, alpha=0.7, label=spec)
        k_all += list(k_e)
        period_s = rows[0][5]
    k = np.geomspace(min(k_all), max(k_all), 50)
    ax.loglog(k, 2 / (k * period_s), "k--", label="rule 2 / (k_e T)")
    ax.set_xlabel("wall stiffness k_e [N/m] (dev suite, seed 0)")
    ax.set_ylabel("loop speed (1 + k0 k_f) / b [m/(N s)]")
    ax.set_title("What the learned gain schedules pick")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return save_figure(fig, out)


def main(argv: list[str] | None = None) -> int:
    import argparse

    from fti_env.validation import ConfigError

    p = argparse.ArgumentParser(prog="python -m fti.inspect_schedule", description=__doc__.splitlines()[0])
    p.add_argument("spec", nargs="*", default=["ppo"], help="policy names or run dirs [ppo]")
    p.add_argument("--out", help="also draw every spec's schedule into this PNG")
    args = p.parse_args(argv)
    try:
        for spec in args.spec:
            print_table(spec)
        if args.out:
            print(f"wrote {plot_schedules(args.spec, args.out)}")
    except ConfigError as exc:
        print(f"inspect_schedule: error: {exc}", file=sys.stderr)
        return 2
    return 0


def print_table(spec: str) -> None:
    rows = schedule_table(spec)
    print(f"{spec}:")
    print("k_e [N/m]   median k_f   median b [N s/m]   median k_v [s]   (1+k0 k_f)/b [m/(N s)]   "
          "limit ~2/(k_e T)")
    for k_e, k_f, b, k_v, k0, dt in rows:
        print(f"{k_e:9.0f}   {k_f:10.3g}   {b:16.3g}   {k_v:14.3g}   {(1 + k0 * k_f) / b:12.3g}   "
              f"{2 / (k_e * dt):10.3g}")
    ke = np.log([r[0] for r in rows])
    ratio = np.log([(1 + k0 * k_f) / b for _, k_f, b, _, k0, _ in rows])
    print(f"correlation of log k_e with log (1 + k0 k_f)/b over {len(rows)} dev scenarios: "
          f"{np.corrcoef(ke, ratio)[0, 1]:.2f}")


if __name__ == "__main__":
    sys.exit(main())
