"""Lee & Buss (2008) reproduced in continuous time: the paper's Figs. 5-11 and their numbers.

The model and its closed loop: :mod:`fti.studies.paper_case`; the exact solver (and the
Radau check): :mod:`fti.studies.continuous_solver`. This module measures each run
(rise time, steady state, the error after a k_e switch), draws the paper's layout and
prints the table of ``docs/paper_reproduction.md``.

Run ``python -m fti.studies.paper_continuous`` to print the table of numbers and
write ``docs/figures/paper_fig5.png`` .. ``paper_fig11.png`` (``docs/paper_reproduction.md``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from fti.studies import FIGURE_DIR, new_figure
from fti.studies.continuous_solver import ContinuousResult, simulate
from fti.studies.paper_case import PAPER_CASES, expected_steady_state, paper_case



def rise_time_s(result: ContinuousResult, fraction: float = 1.0 - math.exp(-1.0)) -> float:
    """First time f reaches f(0) + fraction (f_end - f(0)) (linear interpolation between nodes).

    For a first-order response this is its time constant (fraction = 1 - 1/e = 63.2 %).
    """
    f = result.f_n
    target = f[0] + fraction * (f[-1] - f[0])
    sign = 1.0 if f[-1] >= f[0] else -1.0
    idx = np.nonzero(sign * (f - target) >= 0.0)[0]
    if len(idx) == 0 or idx[0] == 0:
        return math.nan
    i = idx[0]
    t0, t1, f0, f1 = result.t_s[i - 1], result.t_s[i], f[i - 1], f[i]
    return float(t0 + (target - f0) / (f1 - f0) * (t1 - t0))


def summarize(result: ContinuousResult) -> dict[str, float | str]:
    """Measured numbers next to the expected ones (:func:`expected_steady_state`).

    ``e_ss_n``, ``f_ss_n``, ``k_ss_n_per_m``: at the end of the run; ``tau_s``: 63.2 %
    rise time of f from the start; ``max_abs_e_f_n``: max |e_f| over [0.5 s, end]
    except the first microsecond after each k_e switch (the geometry's effect).
    """
    c = result.case
    exp = expected_steady_state(c)
    t = result.t_s
    mask = t >= 0.5
    for t_sw in c.k_e.switch_times_s:
        mask &= ~((t >= t_sw) & (t < t_sw + 1e-6))
    out = {
        "case": c.name, "law": c.law,
        "f_ss_n": float(result.f_n[-1]), "e_ss_n": float(result.e_f_n[-1]), "e_ss_expected_n": exp["e_ss_n"],
        "tau_s": rise_time_s(result), "tau_expected_s": exp["tau_s"] if c.law == "lee_buss" else math.nan,
        "k_ss_n_per_m": float(result.k_n_per_m[-1]), "k_ss_expected_n_per_m": exp["k_ss_n_per_m"],
        "max_abs_e_f_n": float(np.max(np.abs(result.e_f_n[mask]))),
    }
    for t_sw in c.k_e.switch_times_s:
        i = result.at(t_sw)
        out["e_f_after_switch_n"] = float(result.e_f_n[i])  # right limit: the jump
        j = np.nonzero((t > t_sw) & (np.abs(result.e_f_n) <= 2.0 * abs(exp["e_ss_n"])))[0]
        out["switch_recovery_s"] = float(t[j[0]] - t_sw) if len(j) else math.nan
    return out


# ---------------------------------------------------------------------------- figures
def plot_case(result: ContinuousResult, path) -> Path:
    """The paper's layout: position tracking (x_d, x_c, x, x_e) left, contact force (f, f_d)
    right, and the target stiffness k(t) (symlog) below. Written with matplotlib's Agg canvas."""
    from fti.plots import save_figure

    c = result.case
    t = result.t_s
    fig = new_figure((11.0, 6.0))
    gs = fig.add_gridspec(2, 2, height_ratios=[3.0, 1.2])
    ax_x, ax_f, ax_k = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, :])
    ax_x.plot(t, result.x_d_m, "k--", lw=1.0, label="$x_d$")
    ax_x.plot(t, result.x_e_m, color="0.5", lw=2.5, label="$x_e$ (wall)")
    ax_x.plot(t, result.x_m, "C0", lw=1.6, label="$x$")
    ax_x.plot(t, result.x_c_m, "C1:", lw=1.6, label="$x_c$ (= $x$, ideal inner loop)")
    ax_x.set(xlabel="t [s]", ylabel="position along the wall normal [m]", title="position tracking")
    ax_x.legend(loc="best", fontsize=8)
    ax_f.plot(t, result.f_d_n, "k--", lw=1.0, label="$f_d$")
    ax_f.plot(t, result.f_n, "C3", lw=1.4, label="$f$")
    ax_f.set(xlabel="t [s]", ylabel="contact force [N]",
             title=f"contact force: $e_{{f}}$(end) = {result.e_f_n[-1]:.6g} N")
    ax_f.legend(loc="lower left", bbox_to_anchor=(0.08, 0.02), fontsize=8)
    early = t <= 0.15  # inset: the first-order rise, time constant tau
    ins = ax_f.inset_axes([0.45, 0.12, 0.5, 0.45])
    ins.plot(t[early] * 1e3, result.f_n[early], "C3", lw=1.2)
    ins.plot(t[early] * 1e3, result.f_d_n[early], "k--", lw=0.8)
    tau = rise_time_s(result)
    if math.isfinite(tau):
        ins.axvline(tau * 1e3, color="0.5", lw=0.8)
        ins.text(tau * 1e3, 0.1 * result.f_d_n[0], f" 63% at {tau * 1e3:.3g} ms", fontsize=7)
    ins.set_xlabel("t [ms]", fontsize=7)
    ins.tick_params(labelsize=7)
    ax_k.plot(t, result.k_n_per_m, "C2", lw=1.2)
    ax_k.axhline(0.0, color="0.6", lw=0.6)
    # y range from the settled part: the start and each k_e switch drive k(t) to +-1e9 .. 1e16 for microseconds
    settled = (t >= 0.2) & np.isfinite(result.k_n_per_m)
    for t_sw in c.k_e.switch_times_s:
        settled &= ~((t >= t_sw) & (t < t_sw + 1e-3))
    k_lo, k_hi = np.min(result.k_n_per_m[settled]), np.max(result.k_n_per_m[settled])
    span = max(abs(k_lo), abs(k_hi), 1e3)
    ax_k.set_ylim(min(k_lo, 0.0) - 0.5 * span, max(k_hi, 0.0) + 0.5 * span)
    ax_k.set(xlabel="t [s]", ylabel="k(t) [N/m]",
             title="target stiffness k (fixed)" if c.law == "pure_impedance" else
             "target stiffness k(t) = k0 (k_f e_f + k_v de_f/dt) / x_dc  (the first 0.2 s and "
             "the instants after a k_e switch go off this scale)")
    gains = ("(m, b, k) = (%g, %g, %g)" % (c.m_kg, c.b_n_s_per_m, c.k_n_per_m) if c.law == "pure_impedance" else
             "(m, b, k0, k_f, k_v) = (%g, %g, %g, %g, %g)" % (c.m_kg, c.b_n_s_per_m, c.k0_n_per_m, c.k_f, c.k_v_s))
    sw = c.k_e.switch_times_s
    k_e_txt = ("k_e = %g N/m" % c.k_e.values_n_per_m[0] if not sw else
               "k_e = " + " -> ".join("%g" % v for v in c.k_e.values_n_per_m) + " N/m at t = " +
               ", ".join("%g" % s for s in sw) + " s")
    fig.suptitle(f"{c.name} ({c.law}, continuous time, ideal inner loop): x_d = {c.x_d_m:g} m, {k_e_txt}, "
                 f"{c.profile.kind} wall; {gains}", fontsize=9)
    return save_figure(fig, path)


def reproduce_all(out_dir=FIGURE_DIR) -> dict[str, dict]:
    """Simulate fig5 .. fig11, write ``<out_dir>/paper_fig5.png`` .. ``paper_fig11.png``, return the summaries."""
    out_dir = Path(out_dir)
    table = {}
    for name in PAPER_CASES:
        res = simulate(paper_case(name))
        plot_case(res, out_dir / f"paper_{name}.png")
        table[name] = summarize(res)
    return table


def format_table(table: dict[str, dict]) -> str:
    """The summary as a Markdown table."""
    head = ("| case | law | f_ss [N] | e_ss [N] | expected e_ss [N] | tau [ms] | expected tau [ms] "
            "| k_ss [N/m] | expected k_ss [N/m] | max abs e_f, t >= 0.5 s [N] |")
    lines = [head, "|" + "---|" * 10]
    for name, r in table.items():
        tau_exp = "-" if math.isnan(r["tau_expected_s"]) else f"{1e3 * r['tau_expected_s']:.6g}"
        lines.append(f"| {name} | {r['law']} | {r['f_ss_n']:.7g} | {r['e_ss_n']:.7g} | {r['e_ss_expected_n']:.7g} "
                     f"| {1e3 * r['tau_s']:.6g} | {tau_exp} | {r['k_ss_n_per_m']:.7g} "
                     f"| {r['k_ss_expected_n_per_m']:.7g} | {r['max_abs_e_f_n']:.4g} |")
    sw = [(n, r) for n, r in table.items() if "e_f_after_switch_n" in r]
    if sw:
        lines.append("")
        lines.append("| case | e_f right after the k_e switch [N] "
                     "| first output node after it with abs e_f <= 2 e_ss [s] |")
        lines.append("|---|---|---|")
        lines += [f"| {n} | {r['e_f_after_switch_n']:.6g} | {r['switch_recovery_s']:.3g} |" for n, r in sw]
    return "\n".join(lines)


def main(argv=None) -> dict[str, dict]:
    parser = argparse.ArgumentParser(description="Reproduce Lee & Buss (2008) Figs. 5-11 in continuous time.")
    parser.add_argument("--out", default=str(FIGURE_DIR), help="figure folder [docs/figures]")
    args = parser.parse_args(argv)
    table = reproduce_all(args.out)
    print(format_table(table))
    return table


if __name__ == "__main__":
    main()
