"""Figures: an episode in the paper's layout (position tracking left, contact
force right, as Lee & Buss 2008 Figs. 5-11) with the target stiffness k(t)
below when the controller reports it; and the metric chart comparing results files."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save_figure(fig, path: str | Path) -> Path:
    """Write ``fig`` as a PNG at 110 dpi (making the folder) and close it; the one figure writer of fti.

    A figure without a layout engine (pyplot's default) is laid out with ``tight_layout`` first; one made
    with its own (``layout="constrained"``, as the studies' figures) keeps it."""
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def scenario_lines(scenario) -> dict[str, np.ndarray]:
    """The scenario's own reference lines on its control grid t_k = k / control_hz over the whole episode:
    the wall surface x_e(s(t)) along the planned motion and the desired force f_d(t) (SI units)."""
    t = np.arange(scenario.n_control_steps + 1) / scenario.control_hz
    s = np.array([scenario.motion(float(tk))[0] for tk in t])
    x_e = np.array([scenario.wall.surface_m(float(sk)) for sk in s])
    f_d = np.array([scenario.force(float(tk)) for tk in t])
    return {"t_s": t, "x_e_m": x_e, "f_d_n": f_d}


def _span(values: list[np.ndarray], pad: float, min_span: float) -> tuple[float, float]:
    """(low, high) holding every finite value with ``pad`` on each side, at least ``min_span`` wide."""
    finite = np.concatenate([v[np.isfinite(v)] for v in values])
    lo, hi = float(finite.min()) - pad, float(finite.max()) + pad
    if hi - lo < min_span:
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 0.5 * min_span, mid + 0.5 * min_span
    return lo, hi


def plot_episode(traces: dict, path: str | Path, title: str = "", scenario=None) -> Path:
    """``traces``: {label: Trace} of the same scenario; writes a PNG and returns its path.

    The wall x_e and f_d are drawn from ``scenario`` (else from the first trace's ``spec``) over the whole
    episode, so they do not stop where a trace that failed early stops; without a scenario they come from
    the longest trace. The time axis spans the episode; the position and force axes hold the reference lines
    and every trace that ran the whole episode (a trace that ended early, whose last samples are the failure,
    may leave them)."""
    if scenario is None:
        scenario = next((tr.spec for tr in traces.values() if tr.spec is not None), None)
    longest = max(traces.values(), key=lambda tr: tr["t_s"].size)
    if scenario is not None:
        ref = scenario_lines(scenario)
        x_d, where = scenario.x_d_m, "along the planned motion"
    else:
        ref = {k: longest[k] for k in ("t_s", "x_e_m", "f_d_n")}
        x_d, where = longest.x_d_m, "at the tool, longest trace"
    t_end = max([float(ref["t_s"][-1])] + [float(tr["t_s"][-1]) for tr in traces.values()])
    full = [tr for tr in traces.values() if float(tr["t_s"][-1]) >= t_end - 1e-9]

    has_k = any("ctrl_k_t_n_per_m" in tr.signals for tr in traces.values())
    fig, axes = plt.subplots(2 if has_k else 1, 2, figsize=(11, 6.5 if has_k else 3.8), squeeze=False)
    ax_pos, ax_f = axes[0]
    # the reference lines on top of the traces (a chattering trace would hide them)
    ax_pos.plot(ref["t_s"], ref["x_e_m"] * 1e3, "k:", lw=1.2, zorder=3, label=f"x_e (wall {where})")
    ax_pos.axhline(x_d * 1e3, color="k", ls="--", lw=1.0, zorder=3, label="x_d")
    ax_f.plot(ref["t_s"], ref["f_d_n"], "k--", lw=1.0, zorder=3, label="f_d")
    for label, tr in traces.items():
        t = tr["t_s"]
        line, = ax_pos.plot(t, tr["x_c_m"] * 1e3, lw=0.9, alpha=0.6, label=f"x_c {label}")
        ax_pos.plot(t, tr["x_m"] * 1e3, lw=1.4, color=line.get_color(), label=f"x {label}")
        end = f" ({tr.termination_reason})" if tr.termination_reason else ""
        ax_f.plot(t, tr["f_true_n"], lw=1.3, color=line.get_color(), label=f"f {label}{end}")
    ax_pos.set(xlabel="t [s]", ylabel="position along the wall normal [mm]", title="position tracking")
    ax_f.set(xlabel="t [s]", ylabel="contact force [N]", title="contact force")
    # force: 0, f_d with 60 % headroom (the paper's view), and every full-length trace
    f_max = float(np.nanmax(ref["f_d_n"]))
    lo, hi = _span([np.array([0.0, 1.6 * f_max])] + [tr["f_true_n"] for tr in full], 0.0, 1.0)
    ax_f.set_ylim(lo - 0.05 * (hi - lo), hi)
    # position: the wall, x_d and every full-length trace's tool position, 10 mm around them, 60 mm at least,
    # in the lower 70 % of the panel (the legend above)
    lo, hi = _span([ref["x_e_m"] * 1e3, np.array([x_d * 1e3])] + [tr["x_m"] * 1e3 for tr in full], 10.0, 60.0)
    ax_pos.set_ylim(lo, lo + (hi - lo) / 0.7)
    ax_pos.legend(fontsize=7, loc="upper right", ncol=2)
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
    t0 = float(ref["t_s"][0])
    for ax in axes.flat:
        ax.set_xlim(t0 - 0.02 * (t_end - t0), t_end + 0.02 * (t_end - t0))
    fig.suptitle(title or (scenario.name if scenario is not None else longest.scenario))
    return save_figure(fig, path)


CHART_METRICS = ("force_rmse", "tracking_error", "peak_force", "settling_time")
CHART_UNITS = {"force_rmse": "N", "tracking_error": "N", "peak_force": "N", "settling_time": "s"}


def plot_metric_chart(results: list[dict], path: str | Path, title: str = "") -> Path:
    """Results files of one suite side by side: the headline score with its 95 % CI as error bars, the failure
    rate with its Wilson CI, and the metric summaries; a missing value is marked "n/a" (and missing episodes
    counted), never left out. Axes are linear, except a metric spanning more than two decades, which gets a
    log axis labelled at whole decades only."""
    from matplotlib.ticker import LogLocator, NullFormatter

    rows = sorted(results, key=lambda r: r["aggregate"]["score"]["mean"])
    names = [r["controller"] for r in rows]
    y = np.arange(len(rows))
    panels = 2 + len(CHART_METRICS)
    fig, axes = plt.subplots(1, panels, figsize=(2.9 * panels + 1.5, 0.45 * len(rows) + 1.8), sharey=True,
                             squeeze=False)
    axes = axes[0]
    s = [r["aggregate"]["score"] for r in rows]
    mean = np.array([x["mean"] for x in s])
    err = np.array([[m - x["ci_low"] for m, x in zip(mean, s)], [x["ci_high"] - m for m, x in zip(mean, s)]])
    axes[0].barh(y, mean, xerr=err, color="tab:blue", capsize=3)
    axes[0].set(title="score (mean, 95% CI)", xlabel="score (0 = no force, 100 = exact)")
    axes[0].axvline(0, color="k", lw=0.8)
    rate = np.array([100 * x["failure_rate"] for x in s])
    ferr = np.array([[r - 100 * x["failure_ci_low"] for r, x in zip(rate, s)],
                     [100 * x["failure_ci_high"] - r for r, x in zip(rate, s)]])
    axes[1].barh(y, rate, xerr=ferr, color="tab:red", capsize=3)
    axes[1].set(title="failed (mean over scenarios, Wilson 95% CI)", xlabel="failed [%]", xlim=(0, 100))
    for ax, metric in zip(axes[2:], CHART_METRICS):
        cells = [r["aggregate"]["metrics"][metric] for r in rows]
        values = np.array([np.nan if c["value"] is None else c["value"] for c in cells], dtype=float)
        ax.barh(y, values, color="tab:gray")
        finite = values[np.isfinite(values) & (values > 0)]
        log = finite.size > 1 and finite.max() / finite.min() > 100
        if log:
            ax.set_xscale("log")
            ax.xaxis.set_major_locator(LogLocator(base=10, numticks=5))
            ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set(title=metric + (" (log axis)" if log else ""), xlabel=f"{metric} [{CHART_UNITS[metric]}]")
        xmax = ax.get_xlim()[1]
        for yi, v, c in zip(y, values, cells):
            text = "n/a" if not np.isfinite(v) else f"{v:.3g}"
            if c["n_missing"]:
                text += f" ({c['n_missing']} n/a)"
            x = v if np.isfinite(v) else (ax.get_xlim()[0] if log else 0.0)
            ax.text(x, yi, " " + text,
                    va="center", fontsize=7, color="tab:red" if c["n_missing"] or not np.isfinite(v) else "k")
        ax.set_xlim(right=xmax * (3 if log else 1.35))
    for ax in axes:
        ax.tick_params(labelsize=8)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(y, names)
    fig.suptitle(title)
    return save_figure(fig, path)


def suite_scenarios(result: dict) -> dict:
    """{scenario name: Scenario} of the shipped suite a results file was run on, when that suite's content
    hash is the file's (the same scenarios and seeds); {} otherwise (a suite file elsewhere, or changed since),
    and the figures then take the wall and f_d from the traces."""
    from fti.suites import load_suite, suite_hash
    from fti_env.validation import ConfigError

    try:
        suite = load_suite(result["suite"])
    except ConfigError:
        return {}
    if suite_hash(suite.scenarios, result["seeds"]) != result["suite_hash"]:
        return {}
    return {sc.name: sc for sc in suite.scenarios}


def plot_results(result_paths: list[str | Path], out: Path, max_scenarios: int = 12) -> list[Path]:
    """Episode figures (first seed, first run, every controller overlaid) and a metric chart from results
    files of one suite."""
    from fti.evaluation import load_traces
    from fti.leaderboard import group_by_suite, read_results
    from fti.rollout import Trace

    results = [read_results(p) for p in result_paths]
    groups = group_by_suite(results)
    if len(groups) > 1:
        from fti_env.validation import ConfigError

        raise ConfigError(f"fti plot: give results of one suite, got {sorted(groups)}")
    specs = suite_scenarios(results[0])
    by_scenario: dict[str, dict] = {}
    for r in results:
        for ep, tr in zip(r["episodes"], load_traces(r["_path"])):
            if ep["seed"] != r["seeds"][0] or ep["run"] != 0:
                continue
            x_d = float(tr["x_c_m"][0] + tr["x_dc_m"][0])
            by_scenario.setdefault(ep["scenario"], {})[r["controller"]] = Trace(
                scenario=ep["scenario"], signals=tr, termination_reason=ep["termination_reason"], x_d_m=x_d,
                reward=float("nan"), spec=specs.get(ep["scenario"]))  # the results file keeps no episode return
    written = []
    for name, traces in sorted(by_scenario.items())[:max_scenarios]:
        written.append(plot_episode(traces, out / f"{name.replace('/', '_')}.png", title=name))
    written.append(plot_metric_chart(results, out / "metrics.png",
                                     title=f"suite {results[0]['suite']} (hash {results[0]['suite_hash']})"))
    return written
