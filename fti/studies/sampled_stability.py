"""The sampled Lee & Buss loop checked against the 7-DoF arm, and the study's report.

The ideal-plant analysis (the loop's matrix, the closed-form limit, the rule of
thumb and how far it is off) is :mod:`fti.studies.sampled_loop`; the 1-DoF
inner-loop model is :mod:`fti.studies.inner_loop_model`.

:func:`sweep_k_e_on_arm` runs the law on ``FTI/ForceTracking-v0`` (a fig6 press
with k_e replaced, 2 s) and classifies each episode. The arm is not the ideal
plant: its inner loop (differential IK + computed torque, gains K_x = 60 1/s,
K_v = 240 1/s, :class:`fti_env.arm.InnerLoop`) follows x_c with a lag, torques are
held over the control period and limited. :func:`fti.studies.inner_loop_model.inner_loop_closed_loop_matrix`
adds a 1-DoF model of it (effective mass Lambda along the normal,
x'' = K_v (K_x (x_c - x) - x') - f/Lambda, the acceleration command held over T,
the wall acting continuously), which the sweep also reports. Findings and the
figure: ``docs/sampled_stability.md``; regenerate with
``python -m fti.studies.sampled_stability``.
"""

from __future__ import annotations

import argparse
import copy
import math
from pathlib import Path

import numpy as np

from baselines.lee_buss import LeeBuss, LeeBussGains, paper_wall_k_e_n_per_m, sampled_equivalent_gains
from fti.plant_checks import arm_normal_mass_kg
from fti.studies import FIGURE_DIR, new_figure
from fti.studies.inner_loop_model import inner_loop_max_stable_k0kf, inner_loop_spectral_radius
from fti.studies.sampled_loop import (_gains, k0kf_limit_formula, limits_table, max_stable_k0kf, paper_dt_s,
                                      plot_limit_ratio, spectral_radius, steps_to_exceed, zoh_limit_ratio_peak)
from fti_env.validation import positive

K_V_VALUES_S = (0.0, 1.0e-4, 1.0e-3, 1.0e-2, 0.1)
OSCILLATION_RMS_N = 1.0  # RMS step-to-step force change over the last quarter above this: "oscillating"


def arm_scenario(k_e_n_per_m: float, control_hz: int, duration_s: float = 2.0, physics_hz: int = 2000,
                 base: str = "paper/fig6") -> dict:
    """``base`` as a dict with a constant k_e, a shorter duration and the given rates."""
    from fti_env.scenario_catalog import load_scenario

    cfg = copy.deepcopy(load_scenario(base).to_config())
    cfg["wall"]["stiffness"] = {"kind": "constant", "k_e_n_per_m": positive("k_e_n_per_m", k_e_n_per_m)}
    cfg.update(duration_s=duration_s, control_hz=control_hz, physics_hz=physics_hz)
    return cfg



def _make_env(scenario_cfg: dict):
    import gymnasium as gym

    import fti_env

    gym.register_envs(fti_env)
    return gym.make("FTI/ForceTracking-v0", scenario=scenario_cfg)


def run_controller_on_arm(controller, scenario_cfg: dict, seed: int = 0, env=None) -> dict:
    """One episode of ``controller`` on ``FTI/ForceTracking-v0`` (:func:`fti.rollout.run_episode`): steps,
    termination and the force trace.

    ``env``: an env to reuse (reset with ``options={"scenario": scenario_cfg}``); by default a
    new one. ``first_saturated_step``: the first step whose x_dc (the controller's, before the
    env's clip) reached the action limit ``x_dc_scale_m`` (None if none).
    """
    from fti.rollout import run_episode

    own = env is None
    if own:
        env = _make_env(scenario_cfg)
    try:
        tr = run_episode(env, controller, seed=seed, scenario=scenario_cfg)
        u = env.unwrapped
        clipped = np.nonzero(np.abs(tr["ctrl_x_dc_m"][1:]) >= u.x_dc_scale_m)[0]
        reason = tr.termination_reason
        return {"steps": len(tr["t_s"]) - 1, "n_steps_max": u.scenario.n_control_steps,
                "terminated": reason is not None, "reason": reason, "f_n": tr["f_true_n"][1:],
                "first_saturated_step": int(clipped[0]) + 1 if len(clipped) else None}
    finally:
        if own:
            env.close()


def run_arm_episode(gains: LeeBussGains, scenario_cfg: dict, seed: int = 0, env=None) -> dict:
    """:func:`run_controller_on_arm` for LeeBuss with ``gains`` (it starts its filter at the tool,
    x_c(0) = x(0) = x_e, the just-contact start)."""
    return run_controller_on_arm(LeeBuss(_gains(gains)), scenario_cfg, seed=seed, env=env)


def classify_episode(ep: dict) -> str:
    """``diverged`` (terminated: diverged, safety_limit, joint_limit, contact_lost), ``oscillating``
    (RMS step-to-step force change over the last quarter above OSCILLATION_RMS_N), else ``stable``."""
    if ep["terminated"]:
        return "diverged"
    f = ep["f_n"]
    tail = f[-max(4, len(f) // 4):]
    return "oscillating" if float(np.sqrt(np.mean(np.diff(tail) ** 2))) > OSCILLATION_RMS_N else "stable"


def sweep_k_e_on_arm(gains: LeeBussGains, k_e_values, control_hz: int, duration_s: float = 2.0,
                     physics_hz: int = 2000, lambda_kg: float | None = None) -> list[dict]:
    """Run ``gains`` on the arm for each k_e; each record holds the outcome next to the predictions.

    ``predicted_stable_ideal``: spectral radius of the ideal-plant loop < 1;
    ``predicted_stable_inner``: the same with the 1-DoF inner-loop model (Lambda measured at
    the start pose unless ``lambda_kg`` is given; K_x, K_v from the env's inner loop).
    """
    g = _gains(gains)
    dt = 1.0 / positive("control_hz", control_hz)
    k_e_values = [positive("k_e_values[]", k) for k in k_e_values]
    env = _make_env(arm_scenario(k_e_values[0], control_hz, duration_s, physics_hz))
    try:
        env.reset(seed=0)
        lam = arm_normal_mass_kg(env) if lambda_kg is None else positive("lambda_kg", lambda_kg)
        inner = {"k_x_per_s": env.unwrapped.inner.k_x, "k_v_per_s": env.unwrapped.inner.k_v}
        out = []
        for k_e in k_e_values:
            ep = run_arm_episode(g, arm_scenario(k_e, control_hz, duration_s, physics_hz), env=env)
            f = ep["f_n"]
            rho_ideal = spectral_radius(g, k_e, dt)
            rho_inner = inner_loop_spectral_radius(g, k_e, dt, lam, **inner)
            out.append({"k_e_n_per_m": float(k_e), "k0_k_f": g.k0_n_per_m * g.k_f, "b_n_s_per_m": g.b_n_s_per_m,
                        "control_hz": control_hz, "steps": ep["steps"], "n_steps_max": ep["n_steps_max"],
                        "reason": ep["reason"], "outcome": classify_episode(ep),
                        "final_f_n": float(f[-1]) if len(f) else math.nan,
                        "rho_ideal": rho_ideal, "predicted_stable_ideal": rho_ideal < 1.0,
                        "rho_inner": rho_inner, "predicted_stable_inner": rho_inner < 1.0, "lambda_kg": lam,
                        **inner})
        return out
    finally:
        env.close()


def arm_grid(b_n_s_per_m: float, k0kf_values, k_e_values, control_hz_values=(500, 1000),
             duration_s: float = 2.0, m_kg: float = 1.0, k0_n_per_m: float = 1.0e3) -> list[dict]:
    """:func:`sweep_k_e_on_arm` over a grid of k0 k_f (k_v = 0, ZOH) and control rates."""
    records = []
    for hz in control_hz_values:
        for k0kf in k0kf_values:
            g = LeeBussGains(m_kg=m_kg, b_n_s_per_m=b_n_s_per_m, k0_n_per_m=k0_n_per_m, k_f=k0kf / k0_n_per_m,
                             k_v_s=0.0)
            records += sweep_k_e_on_arm(g, k_e_values, hz, duration_s)
    return records


def paper_gains_on_arm(control_hz_values=(500, 1000), k_e_n_per_m: float = 1.0e4) -> list[dict]:
    """The paper's gains on the arm (fig6 press with k_e): steps until termination, and on the ideal plant."""
    g = LeeBuss.PRESETS["paper"]
    out = []
    for hz in control_hz_values:
        ep = run_arm_episode(g, arm_scenario(k_e_n_per_m, hz))
        out.append({"control_hz": hz, "steps": ep["steps"], "reason": ep["reason"],
                    "time_s": ep["steps"] / hz, "max_f_n": float(np.max(ep["f_n"])),
                    "first_saturated_step": ep["first_saturated_step"],
                    "rho_ideal": spectral_radius(g, k_e_n_per_m, 1.0 / hz),
                    "ideal_steps_to_300_n": steps_to_exceed(g, k_e_n_per_m, 1.0 / hz)})
    return out


def gains_report(gains: LeeBussGains, k_e_values=(1.0e3, 1.0e4, 1.0e5), control_hz: int | None = None,
                 duration_s: float = 2.0) -> list[dict]:
    """For one set of gains: ideal-plant and inner-loop spectral radii and the arm's outcome per k_e
    (``control_hz``: the paper's by default)."""
    control_hz = round(1.0 / paper_dt_s()) if control_hz is None else control_hz
    recs = sweep_k_e_on_arm(gains, k_e_values, control_hz, duration_s)
    for r in recs:
        r["final_e_f_n"] = 50.0 - r["final_f_n"]  # the fig6 press: f_d = 50 N
    return recs


# ---------------------------------------------------------------------------- figure and report
def plot_stability_sweep(records: list[dict], path, b_n_s_per_m: float, k_e_range=(1.0e3, 1.0e5),
                         m_kg: float = 1.0, lambda_kg: float | None = None) -> Path:
    """k_e (log) against k0 k_f (log): the ideal-plant boundary for 500 Hz and 1 kHz, the
    inner-loop model's boundary, and the arm's outcomes, one panel per control rate."""
    from fti.plots import save_figure

    rates = sorted({r["control_hz"] for r in records})
    k_grid = np.logspace(math.log10(k_e_range[0]), math.log10(k_e_range[1]), 40)
    fig = new_figure((6.0 * len(rates), 5.0))
    axes = [fig.add_subplot(1, len(rates), i + 1) for i in range(len(rates))]
    lam = lambda_kg if lambda_kg is not None else next((r["lambda_kg"] for r in records if r.get("lambda_kg")), None)
    style = {"stable": ("o", "C2"), "oscillating": ("^", "C1"), "diverged": ("x", "C3")}
    for ax, hz in zip(axes, rates):
        for other in (500, 1000):
            lim = [k0kf_limit_formula(b_n_s_per_m, k, 1.0 / other, "zoh", m_kg) for k in k_grid]
            ax.plot(k_grid, lim, color="k", lw=2.0 if other == hz else 0.8, ls="-" if other == hz else ":",
                    label=f"ideal plant, {other} Hz" + (" (this panel)" if other == hz else ""))
        if lam is not None:
            g = LeeBussGains(m_kg=m_kg, b_n_s_per_m=b_n_s_per_m, k_f=0.0, k_v_s=0.0)
            lim = [inner_loop_max_stable_k0kf(g, k, 1.0 / hz, lam) for k in k_grid]
            ax.plot(k_grid, lim, color="C0", lw=1.6, ls="--", label=f"1-DoF inner-loop model, {hz} Hz")
        for outcome, (marker, color) in style.items():
            sel = [r for r in records if r["control_hz"] == hz and r["outcome"] == outcome]
            if sel:
                ax.scatter([r["k_e_n_per_m"] for r in sel], [r["k0_k_f"] for r in sel], marker=marker, c=color,
                           s=36, label=f"arm: {outcome}", zorder=3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ks = [r["k0_k_f"] for r in records]
        ax.set_ylim(0.7 * min(ks), 1.5 * max(ks))
        ax.set(xlabel="wall stiffness k_e [N/m]", ylabel="k0 k_f",
               title=f"{hz} Hz control: b = {b_n_s_per_m:g} N s/m, m = {m_kg:g} kg, k_v = 0, ZOH")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.suptitle("Sampled Lee & Buss loop: stable below the lines (analytic), arm episodes of 2 s (markers)",
                 fontsize=10)
    return save_figure(fig, path)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description="Stability limit of the sampled Lee & Buss loop; arm sweep.")
    parser.add_argument("--out", default=str(FIGURE_DIR / "stability_sweep.png"), help="sweep figure path")
    parser.add_argument("--ratio-out", default=str(FIGURE_DIR / "sampled_limit_ratio.png"),
                        help="figure of the limit over the rule 2b/(k_e T) against beta T")
    parser.add_argument("--b", type=float, default=3.0e4, help="target damping b of the arm sweep [N s/m]")
    args = parser.parse_args(argv)
    dt = paper_dt_s()
    k_e_paper = paper_wall_k_e_n_per_m()
    x_star, r_star = zoh_limit_ratio_peak()
    print(f"ZOH limit over the rule 2b/(k_e T): peak R = {r_star:.6g} at beta T = {x_star:.6g} "
          f"(b = {x_star / dt:.6g} N s/m at m = 1 kg, T = {dt * 1e3:g} ms); wrote {plot_limit_ratio(args.ratio_out)}")
    print("Largest stable k0 k_f on the ideal plant, k_e = 1e4 N/m, m = 1 kg, k_v = 0:")
    print("| rate [Hz] | b [N s/m] | ZOH (bisection) | ZOH (formula) | 2b/(k_e T) - 1 | Euler (bisection) "
          "| Euler (formula) |")
    print("|---|---|---|---|---|---|---|")
    table = limits_table()
    for r in table:
        print(f"| {r['control_hz']} | {r['b_n_s_per_m']:g} | {r['zoh']:.6g} | {r['zoh_formula']:.6g} "
              f"| {r['rule_2b_over_keT']:.6g} | {r['euler']:.6g} | {r['euler_formula']:.6g} |")
    print("\nLargest stable k0 k_f with the filtered derivative, 500 Hz, k_e = 1e4 N/m (nan: none):")
    print("| b [N s/m] | " + " | ".join(f"k_v = {kv:g} s" for kv in K_V_VALUES_S) + " |")
    print("|---|" + "---|" * len(K_V_VALUES_S))
    for b in (1.0e2, 3.0e4):
        lims = [max_stable_k0kf(b, k_e_paper, dt, "zoh", k_v_s=kv) for kv in K_V_VALUES_S]
        print(f"| {b:g} | " + " | ".join(f"{v:.4g}" for v in lims) + " |")
    paper = LeeBuss.PRESETS["paper"]
    print("\nThe paper's gains (m, b, k0, k_f, k_v) = (1, 100, 1e3, 1e3, 26), k_e = 1e4 N/m:")
    print("| rate [Hz] | spectral radius ZOH | spectral radius Euler | ideal plant: steps to |f| > 300 N "
          "| arm: steps to termination | arm: reason | arm: max f [N] |")
    print("|---|---|---|---|---|---|---|")
    on_arm = paper_gains_on_arm()
    for r in on_arm:
        rho_e = spectral_radius(paper.replace(discretization="euler"), k_e_paper, 1.0 / r["control_hz"])
        print(f"| {r['control_hz']} | {r['rho_ideal']:.4g} | {rho_e:.4g} | {r['ideal_steps_to_300_n']} "
              f"| {r['steps']} | {r['reason']} | {r['max_f_n']:.4g} |")
    print("\nGains a 500 Hz loop can use (arm: fig6 press, 2 s, k_e constant):")
    print("| gains | k_e [N/m] | spectral radius, ideal plant | spectral radius, inner-loop model | arm outcome "
          "| arm e_f at 2 s [N] |")
    print("|---|---|---|---|---|---|")
    candidates = {"paper, derivative moved into b (b' = b + k0 k_v 1e4)": sampled_equivalent_gains(paper, k_e_paper),
                  "k0 k_f = 1e3, b = 2.6e5, k_v = 0 (same (1 + k0 k_f)/b)":
                      LeeBussGains(b_n_s_per_m=2.6e5, k_f=1.0, k_v_s=0.0)}
    tuned = LeeBuss.presets().get("tuned") if hasattr(LeeBuss, "presets") else None
    if tuned is not None:
        candidates["tuned (configs/tuned/lee_buss.yaml)"] = tuned
    reports = {}
    for label, g in candidates.items():
        reports[label] = gains_report(g)
        for r in reports[label]:
            print(f"| {label} | {r['k_e_n_per_m']:g} | {r['rho_ideal']:.4f} | {r['rho_inner']:.4f} "
                  f"| {r['outcome']} {r['reason'] or ''} | {r['final_e_f_n']:.3g} |")
    k_e_values = np.logspace(3.0, 5.0, 9)
    k0kf_values = np.round(np.logspace(1.0, 4.5, 15), 1)
    records = arm_grid(args.b, k0kf_values, k_e_values)
    path = plot_stability_sweep(records, args.out, args.b)
    print(f"\nArm sweep at b = {args.b:g} N s/m ({len(records)} episodes of 2 s), wrote {path}")
    for hz in sorted({r["control_hz"] for r in records}):
        sel = [r for r in records if r["control_hz"] == hz]
        agree_ideal = sum((r["outcome"] == "stable") == r["predicted_stable_ideal"] for r in sel)
        agree_inner = sum((r["outcome"] == "stable") == r["predicted_stable_inner"] for r in sel)
        unstable_but_ideal_ok = sum(r["outcome"] != "stable" and r["predicted_stable_ideal"] for r in sel)
        stable_but_ideal_not = sum(r["outcome"] == "stable" and not r["predicted_stable_ideal"] for r in sel)
        print(f"{hz} Hz: {agree_ideal}/{len(sel)} agree with the ideal-plant prediction "
              f"({unstable_but_ideal_ok} unstable on the arm though predicted stable, {stable_but_ideal_not} "
              f"stable though predicted unstable); {agree_inner}/{len(sel)} with the inner-loop model")
        print("| k_e [N/m] | largest stable k0 k_f on the arm (grid) | smallest unstable | ideal-plant limit "
              "| inner-loop model limit |")
        print("|---|---|---|---|---|")
        lam = sel[0]["lambda_kg"]
        for k_e in k_e_values:
            rs = sorted((r for r in sel if r["k_e_n_per_m"] == k_e), key=lambda r: r["k0_k_f"])
            st = [r["k0_k_f"] for r in rs if r["outcome"] == "stable"]
            un = [r["k0_k_f"] for r in rs if r["outcome"] != "stable"]
            g = LeeBussGains(b_n_s_per_m=args.b, k_f=0.0, k_v_s=0.0)
            print(f"| {k_e:.4g} | {max(st) if st else '-'} | {min(un) if un else '-'} "
                  f"| {k0kf_limit_formula(args.b, k_e, 1.0 / hz):.4g} "
                  f"| {inner_loop_max_stable_k0kf(g, k_e, 1.0 / hz, lam):.4g} |")
    return {"limits": table, "paper_on_arm": on_arm, "candidates": reports, "sweep": records}


if __name__ == "__main__":
    main()
