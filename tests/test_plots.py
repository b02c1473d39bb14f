"""The episode figures draw the wall x_e and f_d from the scenario over the whole episode, not from the first
trace (which may have failed within 0.15 s), and set the axes from every trace."""

import numpy as np
import pytest

import fti.plots
from fti.cli import main
from fti.rollout import Trace
from fti_env.scenario_catalog import load_scenario


@pytest.fixture
def figures(monkeypatch):
    """The figures fti.plots makes, kept open instead of written: [(figure, path)]."""
    made = []
    monkeypatch.setattr(fti.plots, "save_figure", lambda fig, path: made.append((fig, path)) or path)
    yield made
    for fig, _ in made:
        fti.plots.plt.close(fig)


def _trace(scenario, t_end_s: float, force_n: float, reason=None) -> Trace:
    """A made-up trace of ``scenario`` up to ``t_end_s``: the tool 5 mm into a flat wall, a constant force."""
    t = np.arange(int(round(t_end_s * scenario.control_hz)) + 1) / scenario.control_hz
    x = np.full(t.size, scenario.wall.x_e_m + 0.005)
    return Trace(scenario=scenario.name, termination_reason=reason, x_d_m=scenario.x_d_m, reward=0.0,
                 signals={"t_s": t, "x_e_m": np.full(t.size, scenario.wall.x_e_m), "f_d_n": np.full(t.size, 50.0),
                          "f_true_n": np.full(t.size, force_n), "x_m": x, "x_c_m": x, "x_dc_m": np.zeros(t.size)})


def _line(ax, prefix: str):
    lines = [ln for ln in ax.get_lines() if ln.get_label().startswith(prefix)]
    assert len(lines) == 1, [ln.get_label() for ln in ax.get_lines()]
    return lines[0]


def _check_episode_lines(fig, scenario) -> None:
    """x_e and f_d span the episode and are the scenario's; every panel's time axis holds the episode."""
    ax_pos, ax_f = fig.axes[:2]
    x_e, f_d = _line(ax_pos, "x_e"), _line(ax_f, "f_d")
    for line in (x_e, f_d):
        t = np.asarray(line.get_xdata())
        assert t[0] == 0.0 and t[-1] == pytest.approx(scenario.duration_s)
    t = np.asarray(x_e.get_xdata())
    wall = [1e3 * scenario.wall.surface_m(scenario.motion(tk)[0]) for tk in t]
    assert np.allclose(x_e.get_ydata(), wall)
    assert np.allclose(f_d.get_ydata(), [scenario.force(tk) for tk in t])
    for ax in fig.axes:
        lo, hi = ax.get_xlim()
        assert lo <= 0.0 and hi >= scenario.duration_s


def test_wall_and_f_d_span_the_episode_when_the_first_trace_fails_at_once(figures, tmp_path):
    sc = load_scenario("paper/fig11")  # a burr at mid-move, 10 s
    traces = {"fails": _trace(sc, 0.15, 300.0, "safety_limit"), "tracks": _trace(sc, sc.duration_s, 50.0)}
    fti.plots.plot_episode(traces, tmp_path / "fig11.png", scenario=sc)
    (fig, _), = figures
    _check_episode_lines(fig, sc)
    ax_pos, ax_f = fig.axes[:2]
    # the burr is drawn: 5 mm toward the tool at mid-move
    x_e = np.asarray(_line(ax_pos, "x_e").get_ydata())
    assert x_e.max() - x_e.min() == pytest.approx(5.0)
    # the limits hold the wall, x_d and the full-length trace; the failing trace's 300 N spike may leave them
    lo, hi = ax_pos.get_ylim()
    assert lo <= x_e.min() and hi >= 1e3 * sc.x_d_m
    lo, hi = ax_f.get_ylim()
    assert lo < 0 and 80.0 <= hi < 300.0


def test_without_a_scenario_the_lines_come_from_the_longest_trace(figures, tmp_path):
    sc = load_scenario("paper/fig6")
    short, full = _trace(sc, 0.15, 300.0, "safety_limit"), _trace(sc, sc.duration_s, 50.0)
    fti.plots.plot_episode({"fails": short, "tracks": full}, tmp_path / "fig6.png")
    (fig, _), = figures
    t = np.asarray(_line(fig.axes[0], "x_e").get_xdata())
    assert t[-1] == pytest.approx(sc.duration_s)


def test_fti_plot_takes_the_scenario_from_the_results_suite(figures, tmp_path):
    # the paper's gains fail every paper case within 0.15 s: their traces alone would draw 0.15 s of wall
    out = tmp_path / "lb.json"
    assert main(["eval", "lee_buss:paper", "--suite", "paper", "--quiet", "--out", str(out)]) == 0
    fti.plots.plot_results([out], tmp_path / "figures", max_scenarios=7)
    by_name = {path.stem: fig for fig, path in figures}
    assert len(by_name) == 8  # seven scenarios and the metric chart
    for n in range(5, 12):
        _check_episode_lines(by_name[f"paper_fig{n}"], load_scenario(f"paper/fig{n}"))
