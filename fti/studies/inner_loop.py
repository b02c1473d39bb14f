"""The arm's inner loop against the paper's assumption x = x_c: stiffness, bandwidth, chatter, error share.

The paper's analysis assumes an ideal inner loop, x = x_c. On the 7-DoF arm the
inner loop (differential IK + computed torque, gains K_x, K_v of
:class:`fti_env.arm.InnerLoop`) is a spring and a low-pass filter between x_c and x:

- **static stiffness** f/(x_c - x) = Lambda(q) K_x K_v (derived in
  :mod:`fti.plant_checks`), with Lambda = 1/(J_x M^-1 J_x^T) the effective mass along
  the wall normal, which grows along the paper's path (:func:`stiffness_along_path`);
- **bandwidth**: in free space x'' = K_v (K_x (x_c - x) - x'), a double pole at
  -K_v/2 = -120 1/s for K_v = 4 K_x (critical damping), -3 dB at
  sqrt(sqrt(2) - 1) 120 = 77 rad/s (:func:`free_space_frequency_response`, measured
  against that model and its sampled version, the acceleration command held over T);
- **chatter of pure impedance against k_e**: the sampled loop of the paper's
  pure-impedance gains on the ideal plant, on a 1-DoF model of the inner loop
  (:func:`pure_impedance_spectral_radii`) and on the arm (:func:`pure_impedance_onset`);
- **what part of each controller's force error comes from x != x_c**: in contact
  f = k_e (x - x_e), so e_f = [f_d - k_e (x_c - x_e)] + k_e (x_c - x): the first term is
  the error the same commands would leave with an ideal inner loop, the second the
  inner loop's share (:func:`error_share`). It is a decomposition of what happened,
  not a counterfactual run (with x = x_c a controller would command differently).

``python -m fti.studies.inner_loop`` prints the tables of ``docs/inner_loop.md`` and
writes its figures (``--out``, default ``docs/figures`` under the working directory).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from baselines.impedance_filter import zoh_matrices
from baselines.pure_impedance import PureImpedance, PureImpedanceGains
from fti.plant_checks import SineXc, arm_normal_mass_kg, static_press
from fti.rollout import run_episode
from fti.studies import FIGURE_DIR, new_figure
from fti.studies.sampled_loop import paper_dt_s
from fti.studies.sampled_stability import arm_scenario, classify_episode, run_controller_on_arm
from fti_env.ideal_plant import IdealPlant
from fti_env.validation import ConfigError, positive

PATH_Z_M = (0.3, 0.7)  # the paper's path: z from z_start = 0.3 m, 0.4 m up the wall (configs/scenarios/paper)
ERROR_SHARE_CONTROLLERS = ("pure_impedance:paper", "lee_buss:paper_sampled", "lee_buss:tuned", "admittance_pi:tuned",
                           "seraji_colbaugh:tuned", "jung_hsia_bonitz:tuned", "duan_variable_damping:tuned")


def _make_env(cfg, inner_loop: dict | None = None):
    import gymnasium as gym

    import fti_env

    gym.register_envs(fti_env)
    return gym.make("FTI/ForceTracking-v0", scenario=cfg, inner_loop=inner_loop)


# ---------------------------------------------------------------------------- static stiffness
def stiffness_along_path(z_values_m=None, k_e_n_per_m: float = 1.0e4, inner_loop: dict | None = None) -> list[dict]:
    """At each height z: a static press (x_c 6 mm into a flat wall) measures f/(x_c - x) and
    Lambda K_x K_v at the final pose (:func:`fti.plant_checks.static_press`). ``inner_loop``: the
    plant's inner-loop gains (:class:`fti_env.arm.InnerLoopGains` fields; None: the env's defaults)."""
    zs = np.linspace(*PATH_Z_M, 9) if z_values_m is None else [positive("z_values_m[]", z) for z in z_values_m]
    out = []
    for z in zs:
        r = static_press(positive("k_e_n_per_m", k_e_n_per_m), "spring", z_m=float(z), inner_loop=inner_loop)
        out.append({"z_m": float(z), "lambda_kg": r["lambda_kg"], "measured_n_per_m": r["static_stiffness_n_per_m"],
                    "predicted_n_per_m": r["predicted_static_stiffness_n_per_m"], "terminated": r["terminated"]})
    return out


# ---------------------------------------------------------------------------- bandwidth
FREE_SPACE_X_D_M = 0.40  # x_d of the free-space runs: x_c swings about it, the wall 5 cm beyond


def _free_space_cfg(z_m: float, duration_s: float) -> dict:
    return {"name": "inner-loop-free-space", "x_d_m": FREE_SPACE_X_D_M, "duration_s": duration_s,
            "wall": {"x_e_m": 0.45, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}},
            "force": {"kind": "constant", "f_d_n": 50}, "initial": {"kind": "approach", "gap_m": 0.05},
            "motion": {"length_m": 0.0, "start_s": 0.0, "end_s": 1.0, "z_start_m": z_m}}


def inner_loop_model_response(omega_rad_s, k_x_per_s: float, k_v_per_s: float, dt_s: float) -> dict:
    """|x/x_c| and phase of the 1-DoF inner loop: continuous x'' = K_v (K_x (x_c - x) - x'), and sampled
    (x_c and the acceleration command held over each period T, x(t_n) observed)."""
    w = np.asarray(omega_rad_s, dtype=float)
    kx, kv, t = positive("k_x_per_s", k_x_per_s), positive("k_v_per_s", k_v_per_s), positive("dt_s", dt_s)
    cont = kv * kx / ((1j * w) ** 2 + kv * (1j * w) + kv * kx)
    aug = np.zeros((3, 3))
    aug[0, 1], aug[1, 2] = 1.0, 1.0
    e = expm(aug * t)
    phi, gam = e[:2, :2], e[:2, 2]
    a_cl = phi - np.outer(gam, [kv * kx, kv])  # a_n = K_v (K_x (x_c,n - x_n) - x'_n)
    b_cl = gam * kv * kx
    z = np.exp(1j * w * t)
    # x_n+1 = A x_n + b x_c,n with x_c,n = x_c(t_n+1): X = z (zI - A)^-1 b U for x, x_c sampled at the same t
    samp = np.array([zi * np.linalg.solve(zi * np.eye(2) - a_cl, b_cl)[0] for zi in z])
    return {"continuous": cont, "sampled": samp}


def free_space_frequency_response(z_m: float, freqs_hz=(1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 50.0),
                                  amplitude_m: float = 1.0e-3, cycles: int = 6,
                                  inner_loop: dict | None = None) -> list[dict]:
    """x_c = 0.40 m + A sin(w t) along the wall normal in free space at height z; |x/x_c| and phase
    (least squares on sin/cos over the last ``cycles - 1`` periods) per frequency."""
    out = []
    for f_hz in freqs_hz:
        f_hz = positive("freqs_hz[]", f_hz)
        duration = max(0.5, cycles / f_hz)
        env = _make_env(_free_space_cfg(positive("z_m", z_m), duration), inner_loop)
        try:
            u = env.unwrapped
            w = 2.0 * math.pi * f_hz
            tr = run_episode(env, SineXc(FREE_SPACE_X_D_M, amplitude_m, w), seed=0)
            dt = u.dt
            t, x = tr["t_s"][1:], tr["x_m"][1:] - FREE_SPACE_X_D_M  # the rows after each step
            sel = t >= duration - (cycles - 1) / f_hz
            basis = np.column_stack([np.sin(w * t[sel]), np.cos(w * t[sel]), np.ones(sel.sum())])
            s, c, _ = np.linalg.lstsq(basis, x[sel], rcond=None)[0]
            h = complex(s, c) / amplitude_m  # x = A |H| sin(w t + phi) = s sin + c cos: |H| = |h|, phi = arg h
            out.append({"z_m": z_m, "f_hz": f_hz, "gain": abs(h), "phase_deg": math.degrees(math.atan2(c, s)),
                        "k_x_per_s": u.inner.k_x, "k_v_per_s": u.inner.k_v, "dt_s": dt})
        finally:
            env.close()
    return out


# ---------------------------------------------------------------------------- chatter of pure impedance
def pure_impedance_spectral_radii(gains: PureImpedanceGains, k_e_n_per_m: float, dt_s: float, lambda_kg: float,
                                  k_x_per_s: float, k_v_per_s: float) -> tuple[float, float]:
    """Spectral radius of the sampled pure-impedance loop in contact: (ideal plant x = x_c, 1-DoF inner loop).

    Deviations from the equilibrium; the law w_n = f_n = k_e x_n, the filter's exact update
    (Phi_f, Gamma_f: :func:`baselines.impedance_filter.zoh_matrices`). Ideal plant: x_n+1 = -x_dc,n+1,
    s = (x_dc, x_dc'), M = Phi_f - Gamma_f k_e [1, 0]. Inner loop: s = (x, x', x_dc, x_dc'), a_n =
    K_v (K_x (-x_dc,n+1 - x_n) - x'_n) held over T, the tool x'' = a - (k_e/Lambda) x exactly over T.
    """
    if not isinstance(gains, PureImpedanceGains):
        raise ConfigError(f"gains: expected PureImpedanceGains, got {type(gains).__name__}")
    k_e, t, lam = positive("k_e_n_per_m", k_e_n_per_m), positive("dt_s", dt_s), positive("lambda_kg", lambda_kg)
    kx, kv = positive("k_x_per_s", k_x_per_s), positive("k_v_per_s", k_v_per_s)
    phi_f, gam_f = zoh_matrices(gains.m_kg, gains.b_n_s_per_m, gains.k_n_per_m, t)
    ideal = phi_f - np.outer(gam_f, [k_e, 0.0])
    aug = np.zeros((3, 3))
    aug[:2, :2] = [[0.0, t], [-k_e / lam * t, 0.0]]
    aug[1, 2] = t
    e = expm(aug)
    phi_a, gam_a = e[:2, :2], e[:2, 2]
    filt = np.zeros((2, 4))
    filt[:, 2:4] = phi_f
    filt[:, 0] += gam_f * k_e  # w_n = k_e x_n
    acc = kv * (-kx * filt[0] - kx * np.eye(4)[0] - np.eye(4)[1])
    arm = np.zeros((2, 4))
    arm[:, 0:2] = phi_a
    arm += np.outer(gam_a, acc)
    inner = np.vstack([arm, filt])
    rho = [float(np.max(np.abs(np.linalg.eigvals(mm)))) for mm in (ideal, inner)]
    return rho[0], rho[1]


def pure_impedance_model_onsets(control_hz: int | None = None, lambda_kg: float | None = None,
                                inner_loop: dict | None = None) -> dict[str, float]:
    """The k_e (N/m) where each model's spectral radius reaches 1 for the paper's pure-impedance gains
    (bisection in log k_e on 1e3 .. 1e7; Lambda and the inner-loop gains from the env at the fig6 start)."""
    from scipy.optimize import brentq

    g = PureImpedance.PRESETS["paper"]
    control_hz = round(1.0 / paper_dt_s()) if control_hz is None else control_hz
    env = _make_env(arm_scenario(1.0e4, control_hz), inner_loop)
    try:
        env.reset(seed=0)
        lam = arm_normal_mass_kg(env) if lambda_kg is None else positive("lambda_kg", lambda_kg)
        kx, kv = env.unwrapped.inner.k_x, env.unwrapped.inner.k_v
    finally:
        env.close()
    out = {}
    for i, name in enumerate(("ideal_plant", "inner_loop_model")):
        def excess(log_k, i=i):
            return pure_impedance_spectral_radii(g, 10.0 ** log_k, 1.0 / control_hz, lam, kx, kv)[i] - 1.0

        out[name] = 10.0 ** brentq(excess, 3.0, 7.0, xtol=1e-6)
    return out


def pure_impedance_onset(k_e_values, control_hz: int | None = None, duration_s: float = 2.0,
                         inner_loop: dict | None = None) -> list[dict]:
    """Pure impedance (the paper's Fig. 5 gains) on the arm, a fig6 press with k_e replaced: the outcome
    (stable / oscillating / diverged, :func:`fti.studies.sampled_stability.classify_episode`) and the
    two models' spectral radii (Lambda measured at the start pose). ``control_hz``: the paper's by default."""
    g = PureImpedance.PRESETS["paper"]
    control_hz = round(1.0 / paper_dt_s()) if control_hz is None else control_hz
    out = []
    env = _make_env(arm_scenario(float(k_e_values[0]), control_hz, duration_s), inner_loop)
    try:
        env.reset(seed=0)
        lam = arm_normal_mass_kg(env)
        kx, kv = env.unwrapped.inner.k_x, env.unwrapped.inner.k_v
        for k_e in k_e_values:
            cfg = arm_scenario(positive("k_e_values[]", k_e), control_hz, duration_s)
            ep = run_controller_on_arm(PureImpedance(g), cfg, env=env)
            reason = ep["reason"]
            f = ep["f_n"]
            tail = f[-max(4, len(f) // 4):]
            rho_ideal, rho_inner = pure_impedance_spectral_radii(g, k_e, 1.0 / control_hz, lam, kx, kv)
            out.append({"k_e_n_per_m": float(k_e), "outcome": classify_episode(ep), "reason": reason,
                        "tail_rms_step_n": float(np.sqrt(np.mean(np.diff(tail) ** 2))),
                        "rho_ideal": rho_ideal, "rho_inner": rho_inner, "lambda_kg": lam})
    finally:
        env.close()
    return out


# ---------------------------------------------------------------------------- error share
class _ScenarioIdealPlant(IdealPlant):
    """:class:`fti_env.ideal_plant.IdealPlant` (x = x_c) on a scenario's wall: its profile read along its motion."""

    def __init__(self, sc):
        self._x_e_of_t = lambda t: sc.wall.x_e_m + sc.wall.profile.offset(sc.motion(t)[0])
        super().__init__(sc.wall.stiffness, sc.force, sc.x_d_m, x_e_m=sc.wall.x_e_m, control_hz=sc.control_hz,
                         x0_m=self._x_e_of_t(0.0))

    def force_n(self, x_m: float, t_s: float) -> float:
        p = x_m - self._x_e_of_t(t_s)
        return self.k_e(t_s) * p if p > 0 else 0.0


def _e_f_on_ideal_plant(spec: str, sc) -> np.ndarray:
    from baselines.registry import make_controller

    plant = _ScenarioIdealPlant(sc)
    ctrl = make_controller(spec)
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    e_f = [plant.f_d(0.0) - plant.f]  # the trace's row at t = 0, then one per step
    for _ in range(sc.n_control_steps):
        obs = plant.step(ctrl.act(obs))
        e_f.append(plant.f_d(plant.t) - plant.f)
    return np.array(e_f)


def error_share(controllers=ERROR_SHARE_CONTROLLERS, scenarios=("paper/fig6", "paper/fig8", "paper/fig9",
                                                                 "paper/fig11"),
                inner_loop: dict | None = None) -> list[dict]:
    """Per controller and scenario, over the steps after 0.5 s: RMS e_f on the arm; on the ideal plant
    (x = x_c, the same controller and wall); RMS of their difference (the inner loop's part); and, on the
    arm, the mean of e_f and of k_e (x_c - x) in contact (the inner loop's static deflection)."""
    from baselines.registry import make_controller
    from fti_env.scenario_catalog import load_scenario

    out = []
    for spec in controllers:
        for name in scenarios:
            sc = load_scenario(name)
            env = _make_env(name, inner_loop)
            try:
                tr = run_episode(env, make_controller(spec), seed=0)
            finally:
                env.close()
            t, f, f_d, k_e = tr["t_s"], tr["f_true_n"], tr["f_d_n"], tr["k_e_n_per_m"]
            x, x_c, x_e = tr["x_m"], tr["x_c_m"], tr["x_e_m"]
            e_arm = f_d - f
            e_ideal = _e_f_on_ideal_plant(spec, sc)[:len(e_arm)]
            assert len(e_ideal) == len(e_arm), (len(e_ideal), len(e_arm))
            late = t >= 0.5
            contact = late & (x > x_e)
            rms = lambda a, sel=late: float(np.sqrt(np.mean(a[sel] ** 2)))  # noqa: E731
            out.append({"controller": spec, "scenario": name, "rms_e_f_arm_n": rms(e_arm),
                        "rms_e_f_ideal_n": rms(e_ideal), "rms_difference_n": rms(e_arm - e_ideal),
                        "mean_e_f_arm_n": float(np.mean(e_arm[contact])),
                        "mean_lag_n": float(np.mean((k_e * (x_c - x))[contact])),
                        "terminated": tr.termination_reason})
    return out


# ---------------------------------------------------------------------------- figures and report
def plot_stiffness_and_bandwidth(stiff: list[dict], resp: list[dict], path) -> Path:
    from fti.plots import save_figure

    fig = new_figure((12.0, 4.6))
    ax1, ax2, ax3 = (fig.add_subplot(1, 3, i) for i in (1, 2, 3))
    z = [r["z_m"] for r in stiff]
    ax1.plot(z, [r["predicted_n_per_m"] for r in stiff], "k-", label="Lambda K_x K_v (analytic)")
    ax1.plot(z, [r["measured_n_per_m"] for r in stiff], "o", color="C3", label="static press: f / (x_c - x)")
    for k_e, ls in ((1e5, ":"), (2e5, "--")):
        ax1.axhline(k_e, color="0.5", lw=0.8, ls=ls, label=f"wall k_e = {k_e:.0e} N/m")
    ax1.set(xlabel="tool height z [m] (the paper's path: 0.3 .. 0.7)", ylabel="inner-loop stiffness [N/m]",
            title="static stiffness along the path")
    ax1.legend(fontsize=7)
    heights = sorted({r["z_m"] for r in resp})
    w = np.geomspace(2 * math.pi * 0.5, 2 * math.pi * 80.0, 300)
    r0 = resp[0]
    model = inner_loop_model_response(w, r0["k_x_per_s"], r0["k_v_per_s"], r0["dt_s"])
    for ax, key in ((ax2, "gain"), (ax3, "phase")):
        cont = np.abs(model["continuous"]) if key == "gain" else np.degrees(np.angle(model["continuous"]))
        samp = np.abs(model["sampled"]) if key == "gain" else np.degrees(np.unwrap(np.angle(model["sampled"])))
        ax.plot(w / (2 * math.pi), cont, "k-", lw=1.2, label="x'' = K_v (K_x (x_c - x) - x'), continuous")
        ax.plot(w / (2 * math.pi), samp, "k--", lw=1.0, label="same, sampled (command held over T)")
        for i, zz in enumerate(heights):
            sel = [r for r in resp if r["z_m"] == zz]
            ax.plot([r["f_hz"] for r in sel], [r["gain"] if key == "gain" else r["phase_deg"] for r in sel], "o",
                    color=f"C{i}", ms=9 - 3 * i, label=f"arm, z = {zz:g} m")  # sizes: the heights coincide
        ax.set_xscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("frequency [Hz]")
    ax2.set_yscale("log")
    ax2.axhline(1 / math.sqrt(2), color="0.6", lw=0.8)
    ax2.set(ylabel="|x / x_c|", title="free-space response along the wall normal")
    ax3.set(ylabel="phase [deg]", title="phase")
    ax2.legend(fontsize=7)
    return save_figure(fig, path)


def plot_chatter_and_share(onset: list[dict], share: list[dict], path) -> Path:
    from fti.plots import save_figure

    fig = new_figure((12.0, 4.8))
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    k = [r["k_e_n_per_m"] for r in onset]
    ax1.plot(k, [r["rho_ideal"] for r in onset], "k-", label="ideal plant (x = x_c)")
    ax1.plot(k, [r["rho_inner"] for r in onset], "C0--", label="1-DoF inner-loop model")
    style = {"stable": ("o", "C2"), "oscillating": ("^", "C1"), "diverged": ("x", "C3")}
    for outcome, (marker, color) in style.items():
        sel = [r for r in onset if r["outcome"] == outcome]
        if sel:
            ax1.scatter([r["k_e_n_per_m"] for r in sel], [1.0] * len(sel), marker=marker, color=color, s=50,
                        zorder=3, label=f"arm: {outcome}")
    ax1.axhline(1.0, color="0.5", lw=0.8)
    ax1.set_xscale("log")
    ax1.set(xlabel="wall stiffness k_e [N/m]", ylabel="spectral radius of the sampled loop",
            title="pure impedance (1, 1e2, 1e3) at 500 Hz: where it chatters")
    ax1.legend(fontsize=7)
    ctrls = list(dict.fromkeys(r["controller"] for r in share))
    y = np.arange(len(ctrls))
    for j, (key, label) in enumerate((("rms_e_f_arm_n", "RMS e_f on the arm"),
                                      ("rms_e_f_ideal_n", "RMS e_f on the ideal plant (x = x_c)"),
                                      ("rms_difference_n", "RMS of the difference: the inner loop's part"))):
        vals = [np.median([r[key] for r in share if r["controller"] == c]) for c in ctrls]
        ax2.barh(y + (j - 1) * 0.27, vals, height=0.26, label=label)
    ax2.set_yticks(y, ctrls, fontsize=7)
    ax2.set_xscale("log")
    ax2.set(xlabel="force [N], median over paper/fig6, fig8, fig9, fig11 (t >= 0.5 s)",
            title="where each controller's force error comes from")
    ax2.legend(fontsize=7)
    return save_figure(fig, path)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description="The arm's inner loop against x = x_c (docs/inner_loop.md).")
    parser.add_argument("--out", default=str(FIGURE_DIR), help="figure folder [docs/figures]")
    parser.add_argument("--k-x", type=float, default=None, help="inner-loop K_x [1/s] (default: the env's)")
    parser.add_argument("--k-v", type=float, default=None, help="inner-loop K_v [1/s] (default: the env's)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    il = {k: v for k, v in (("k_x_per_s", args.k_x), ("k_v_per_s", args.k_v)) if v is not None} or None
    stiff = stiffness_along_path(inner_loop=il)
    print("Static stiffness along the path (k_e = 1e4 N/m press, x_c 6 mm in):")
    print("| z [m] | Lambda [kg] | f/(x_c - x) measured [N/m] | Lambda K_x K_v [N/m] | rel. diff |")
    print("|---|---|---|---|---|")
    for r in stiff:
        print(f"| {r['z_m']:.2f} | {r['lambda_kg']:.3f} | {r['measured_n_per_m']:.4g} | {r['predicted_n_per_m']:.4g} "
              f"| {r['measured_n_per_m'] / r['predicted_n_per_m'] - 1:+.1e} |")
    resp = [row for z in (0.3, 0.5, 0.7) for row in free_space_frequency_response(z, inner_loop=il)]
    model = inner_loop_model_response([2 * math.pi * r["f_hz"] for r in resp[:8]], resp[0]["k_x_per_s"],
                                      resp[0]["k_v_per_s"], resp[0]["dt_s"])
    print("\nFree-space response |x/x_c| (phase deg) along the normal:")
    print("| f [Hz] | model, continuous | model, sampled | " + " | ".join(f"arm z = {z} m" for z in (0.3, 0.5, 0.7)) + " |")
    print("|---|---|---|---|---|---|")
    for i, f_hz in enumerate(r["f_hz"] for r in resp[:8]):
        cells = [f"{r['gain']:.3f} ({r['phase_deg']:.0f})" for r in resp if r["f_hz"] == f_hz]
        c, s = model["continuous"][i], model["sampled"][i]
        print(f"| {f_hz:g} | {abs(c):.3f} ({math.degrees(np.angle(c)):.0f}) | {abs(s):.3f} "
              f"({math.degrees(np.angle(s)):.0f}) | " + " | ".join(cells) + " |")
    print(f"wrote {plot_stiffness_and_bandwidth(stiff, resp, out / 'inner_loop_stiffness_bandwidth.png')}")
    onset = pure_impedance_onset(np.geomspace(1e3, 3e5, 16), inner_loop=il)
    onsets = pure_impedance_model_onsets(inner_loop=il)
    print(f"\nPure impedance (paper gains) at 500 Hz against k_e (fig6 press, 2 s); spectral radius 1 at "
          f"k_e = {onsets['ideal_plant']:.4g} N/m (ideal plant), {onsets['inner_loop_model']:.4g} N/m (inner-loop model):")
    print("| k_e [N/m] | arm outcome | RMS step-to-step f change, last 0.5 s [N] | spectral radius, ideal plant "
          "| spectral radius, inner-loop model |")
    print("|---|---|---|---|---|")
    for r in onset:
        outcome = " ".join(filter(None, (r["outcome"], r["reason"])))  # the termination reason, if any
        print(f"| {r['k_e_n_per_m']:.3g} | {outcome} | {r['tail_rms_step_n']:.3g} "
              f"| {r['rho_ideal']:.4f} | {r['rho_inner']:.4f} |")
    share = error_share(inner_loop=il)
    print("\nForce error on the arm and on the ideal plant (t >= 0.5 s; means: in contact, on the arm):")
    print("| controller | scenario | RMS e_f, arm [N] | RMS e_f, ideal plant [N] | RMS difference [N] "
          "| mean e_f, arm [N] | mean k_e (x_c - x), arm [N] |")
    print("|---|---|---|---|---|---|---|")
    for r in share:
        print(f"| {r['controller']} | {r['scenario']} | {r['rms_e_f_arm_n']:.3g} | {r['rms_e_f_ideal_n']:.3g} "
              f"| {r['rms_difference_n']:.3g} | {r['mean_e_f_arm_n']:.3g} | {r['mean_lag_n']:.3g} |")
    print(f"wrote {plot_chatter_and_share(onset, share, out / 'inner_loop_chatter_error_share.png')}")
    return {"stiffness": stiff, "response": resp, "onset": onset, "model_onsets": onsets, "share": share}


if __name__ == "__main__":
    main()
