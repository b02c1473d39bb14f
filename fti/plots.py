"""Figures: an episode in the paper's layout (position tracking left, contact
force right, as Lee & Buss 2008 Figs. 5-11) with the target stiffness k(t)
below when the controller reports it; and bar charts comparing metrics."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path: str | Path) -> Path:
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_episode(traces: dict, path: str | Path, title: str = "") -> Path:
    """``traces``: {label: Trace} of the same scenario; writes a PNG and returns its path."""
    has_k = any("ctrl_k_t_n_per_m" in tr.signals for tr in traces.values())
    fig, axes = plt.subplots(2 if has_k else 1, 2, figsize=(11, 6.5 if has_k else 3.8), squeeze=False)
    ax_pos, ax_f = axes[0]
    first = next(iter(traces.values()))
    t0 = first["t_s"]
    ax_pos.plot(t0, first["x_e_m"] * 1e3, "k:", lw=1.2, label="x_e (wall at the tool)")
    ax_pos.axhline(first.x_d_m * 1e3, color="k", ls="--", lw=1.0, label="x_d")
    ax_f.plot(t0, first["f_d_n"], "k--", lw=1.0, label="f_d")
    for label, tr in traces.items():
        t = tr["t_s"]
        line, = ax_pos.plot(t, tr["x_c_m"] * 1e3, lw=0.9, alpha=0.6, label=f"x_c {label}")
        ax_pos.plot(t, tr["x_m"] * 1e3, lw=1.4, color=line.get_color(), label=f"x {label}")
        end = f" ({tr.termination_reason})" if tr.termination_reason else ""
        ax_f.plot(t, tr["f_true_n"], lw=1.3, color=line.get_color(), label=f"f {label}{end}")
    ax_pos.set(xlabel="t [s]", ylabel="position along the wall normal [mm]", title="position tracking")
    ax_f.set(xlabel="t [s]", ylabel="contact force [N]", title="contact force")
    fmax = max(np.nanmax(first["f_d_n"]) * 1.6, 1.0)
    ax_f.set_ylim(-0.05 * fmax, fmax)
    lo = min(np.nanmin(first["x_e_m"]), first.x_d_m) * 1e3 - 15
    ax_pos.set_ylim(lo, lo + 60)
    ax_pos.legend(fontsize=7, loc="best")
    ax_f.legend(fontsize=7, loc="best")
    if has_k:
        ax_k, ax_e = axes[1]
        for label, tr in traces.items():
            if "ctrl_k_t_n_per_m" in tr.signals:
                ax_k.plot(tr["t_s"], tr["ctrl_k_t_n_per_m"], lw=1.0, label=label)
            ax_e.plot(tr["t_s"], tr["f_d_n"] - tr["f_true_n"], lw=1.0, label=label)
        ax_k.set(xlabel="t [s]", ylabel="k(t) [N/m]", title="target stiffness k(t) = k0 alpha / x_dc")
        ax_k.set_yscale("symlog", linthresh=1e3)
        ax_e.set(xlabel="t [s]", ylabel="e_f [N]", title="force error e_f = f_d - f")
        ax_e.set_yscale("symlog", linthresh=0.1)
        ax_k.legend(fontsize=7)
    fig.suptitle(title or first.scenario)
    return _save(fig, path)


def plot_metric_bars(rows: list[dict], metrics: list[str], path: str | Path, title: str = "") -> Path:
    """``rows``: [{"controller": name, metric: value, ...}]; one panel per metric."""
    fig, axes = plt.subplots(1, len(metrics), figsize=(3.2 * len(metrics), 3.6), squeeze=False)
    names = [r["controller"] for r in rows]
    for ax, metric in zip(axes[0], metrics):
        values = [np.nan if r.get(metric) is None else float(r[metric]) for r in rows]
        ax.barh(names, values, color="tab:blue")
        ax.set_title(metric, fontsize=9)
        ax.tick_params(labelsize=7)
        if metric in ("force_rmse", "steady_state_error", "peak_force") and np.nanmin(values) > 0:
            ax.set_xscale("log")
    fig.suptitle(title)
    return _save(fig, path)


def plot_results(result_paths: list[str | Path], out: Path, max_scenarios: int = 12) -> list[Path]:
    """Episode figures (first seed, every controller overlaid) and a metric chart from results files."""
    from fti.evaluation import load_traces
    from fti.leaderboard import read_results
    from fti.rollout import Trace

    results = [read_results(p) for p in result_paths]
    by_scenario: dict[str, dict] = {}
    for r in results:
        for ep, tr in zip(r["episodes"], load_traces(r["_path"])):
            if ep["seed"] != r["seeds"][0]:
                continue
            x_d = float(tr["x_c_m"][0] + tr["x_dc_m"][0])
            by_scenario.setdefault(ep["scenario"], {})[r["controller"]] = Trace(
                scenario=ep["scenario"], signals=tr, termination_reason=ep["termination_reason"], x_d_m=x_d,
                reward=float("nan"))  # the results file keeps no episode return
    written = []
    for name, traces in sorted(by_scenario.items())[:max_scenarios]:
        written.append(plot_episode(traces, out / f"{name.replace('/', '_')}.png", title=name))
    rows = [{"controller": r["controller"], "score": r["aggregate"]["score"]["iqm"], **r["aggregate"]["metrics_iqm"]}
            for r in results]
    metrics = ["score", "force_rmse", "steady_state_error", "peak_force", "settling_time", "failed"]
    written.append(plot_metric_bars(rows, metrics, out / "metrics.png", title=f"suite {results[0]['suite']}"))
    return written
