"""The continuous-time 1-DoF reproduction against the paper's own numbers (Lee & Buss 2008).

Expected values are derived in fti/studies/paper_continuous.py's docstring:
e_ss = f_d/(1 + k0 k_f), tau = (b + k0 k_v k_e)/((1 + k0 k_f) k_e), k_ss = f_ss/x_dc_ss.
"""

import dataclasses

import numpy as np
import pytest

from baselines.lee_buss import PAPER_GAINS
from fti.studies.continuous_solver import simulate
from fti.studies.paper_case import PaperCase, case_from_scenario, closed_loop_poles, paper_case
from fti.studies.paper_continuous import format_table, plot_case, rise_time_s, summarize
from fti_env.motion import Motion
from fti_env.validation import ConfigError
from fti_env.wall_profile import WallProfile
from fti_env.wall_stiffness import StiffnessSchedule

F_D = 50.0
K0_KF = 1.0e3 * 1.0e3
K0_KV = 1.0e3 * 26.0
E_SS = F_D / (K0_KF + 1.0)  # 4.99995e-5 N, eq. (13)


@pytest.fixture(scope="module")
def runs():
    return {name: simulate(paper_case(name)) for name in ("fig5", "fig6", "fig7", "fig8", "fig9")}


def test_presets_read_the_paper_yaml():
    c = paper_case("fig11")
    assert (c.x_d_m, c.x_e_m, c.f_d_n) == (0.42, 0.4, 50.0)
    assert c.k_e.values_n_per_m == (2.0e4, 1.0e4) and c.k_e.switch_times_s == (5.0,)
    assert c.profile.kind == "burr" and c.motion == Motion(0.4, 0.5, 9.5, 0.3)
    assert paper_case("fig5").law == "pure_impedance" and paper_case("fig6").law == "lee_buss"
    assert c.initial_x_dc_m() == pytest.approx(0.02)  # just contact: x(0) = x_e


def test_fig5_pure_impedance_steady_force_and_error(runs):
    # eq. (5): f_ss = k k_e/(k + k_e) (x_d - x_e) = 1e3 * 1e4 / 1.1e4 * 0.02 = 18.18 N
    f_ss = 1.0e3 * 1.0e4 / 1.1e4 * 0.02
    r = runs["fig5"]
    assert r.f_n[-1] == pytest.approx(18.18, rel=5e-3)
    assert r.f_n[-1] == pytest.approx(f_ss, rel=1e-9)
    assert F_D - r.f_n[-1] == pytest.approx(31.82, rel=5e-3)


@pytest.mark.parametrize("name", ["fig6", "fig7", "fig8"])
def test_steady_state_error_is_f_d_over_k0kf_plus_1(runs, name):
    r = runs[name]
    assert r.e_f_n[-1] == pytest.approx(4.99995e-5, rel=1e-2)
    assert r.e_f_n[-1] == pytest.approx(E_SS, rel=1e-6)  # what the exact solution actually achieves


def test_fig8_same_error_before_and_long_after_the_switch(runs):
    r = runs["fig8"]
    assert r.e_f_n[r.at(4.999)] == pytest.approx(E_SS, rel=1e-6)  # k_e = 2e4 before the switch
    # z = m x_dc' + k0 k_v e_f is continuous, so the fast pole (-2.6e8 1/s) restores e_f within ~100 ns
    assert abs(r.e_f_n[r.at(5.0 + 1e-6)]) < 1.2 * E_SS
    assert r.e_f_n[-1] == pytest.approx(E_SS, rel=1e-6)


@pytest.fixture(scope="module")
def early_switch():
    """fig8 with its k_e switch (2e4 -> 1e4 N/m) at 0.2 s, solved exactly and by Radau."""
    case = dataclasses.replace(paper_case("fig8"), k_e=StiffnessSchedule((2.0e4, 1.0e4), (0.2,)), duration_s=0.3)
    return simulate(case), simulate(case, method="radau")


def test_the_switch_jump_agrees_with_radau(early_switch):
    """Radau integrates x_dc and forms f = k_e max(0, x - x_e) itself: the jump is not set by hand there."""
    exact, radau = early_switch
    i = exact.at(0.2)
    assert exact.t_s[i - 1] == exact.t_s[i] == radau.t_s[i] == 0.2
    np.testing.assert_allclose(exact.f_n, radau.f_n, rtol=0.0, atol=1e-7)


def test_closed_loop_poles_are_the_decay_rates_of_the_simulation(runs, early_switch):
    s_slow, s_fast = closed_loop_poles(paper_case("fig6"), 1.0e4)
    # slow pole: the rise of fig6 (k_e = 1e4), e_f - e_ss = A exp(s_slow t) on 50 .. 200 ms
    r = runs["fig6"]
    sel = (r.t_s > 0.05) & (r.t_s < 0.2)
    slope = np.polyfit(r.t_s[sel], np.log(np.abs(r.e_f_n[sel] - E_SS)), 1)[0]
    assert s_slow == pytest.approx(slope, rel=1e-5)
    # fast pole: right after the switch to k_e = 1e4, e_f decays from +25 N onto the slow manifold in ns
    exact, _ = early_switch
    t, e = exact.t_s - 0.2, exact.e_f_n
    i = exact.at(0.2)
    settled = e[exact.at(0.2 + 1e-7)]  # the fast mode is gone (exp(-26)); the slow one has not moved yet
    t1, t2 = (i + int(np.argmin(np.abs(t[i:i + 20] - dt))) for dt in (1e-9, 10**-8.5))  # log-spaced nodes
    assert t[t1] == pytest.approx(1e-9, rel=1e-6) and t[t2] == pytest.approx(10**-8.5, rel=1e-6)
    rate = np.log((e[t2] - settled) / (e[t1] - settled)) / (t[t2] - t[t1])
    assert s_fast == pytest.approx(rate, rel=1e-3)
    assert s_fast * s_slow == pytest.approx((1.0 + K0_KF) * 1e4 / 1.0, rel=1e-9)  # Vieta: product = a0/a2


@pytest.mark.parametrize("name", ["fig6", "fig7", "fig8"])
def test_force_time_constant_is_k0kv_over_k0kf_plus_1(runs, name):
    tau = K0_KV / (K0_KF + 1.0)  # 26 ms, independent of k_e (fig8 starts at k_e = 2e4)
    assert rise_time_s(runs[name]) == pytest.approx(0.026, rel=2e-2)
    assert rise_time_s(runs[name]) == pytest.approx(tau, rel=1e-3)


def test_fig7_steady_stiffness_is_negative(runs):
    # f_ss = f_d k0k_f/(1 + k0k_f); x_dc,ss = (x_d - x_e) - f_ss/k_e = 0.001 - 0.005 < 0; k_ss = f_ss/x_dc,ss
    f_ss = F_D * K0_KF / (K0_KF + 1.0)
    k_ss = f_ss / (0.001 - f_ss / 1.0e4)  # -12500.003 N/m
    r = runs["fig7"]
    assert r.k_n_per_m[-1] == pytest.approx(k_ss, rel=1e-5)
    assert r.x_m[-1] == pytest.approx(0.4 + f_ss / 1.0e4, abs=1e-12)  # x_c beyond x_d = 0.401


def test_indent_error_follows_the_quasi_static_formula(runs):
    # m f''/k_e + (b/k_e + k0 k_v) f' + (1 + k0 k_f) f = k0 k_f f_d - m x_e'' - b x_e'  (in contact), so
    # on the slopes e_f - e_ss = (m x_e'' + b x_e')/(1 + k0 k_f): about +-8e-7 N, invisible in the paper
    c, r = paper_case("fig9"), runs["fig9"]
    for t in (4.0, 4.5, 5.5, 6.0):
        s, v, a = c.motion(t)
        slope = c.profile.slope(s)
        expected = (c.m_kg * slope * a + c.b_n_s_per_m * slope * v) / (1.0 + K0_KF)
        assert r.e_f_n[r.at(t)] - E_SS == pytest.approx(expected, rel=2e-2)
    assert np.max(r.x_e_m) == pytest.approx(0.41, abs=1e-9)  # the 10 mm indent is traversed


def test_exact_solution_agrees_with_radau():
    case = dataclasses.replace(paper_case("fig10"), motion=Motion(0.4, 0.0, 1.0, 0.3), duration_s=1.2)
    exact, radau = simulate(case), simulate(case, method="radau")
    assert np.array_equal(exact.t_s, radau.t_s)
    assert np.max(np.abs(exact.f_n - radau.f_n)) < 1e-7
    assert np.max(np.abs(exact.x_m - radau.x_m)) < 1e-11


def test_contact_loss_and_return_are_handled():
    # pure impedance starting 5 mm in front of the wall with x_d = x_e: never touches (f = 0 throughout);
    # with x_d 10 mm into the wall it reaches it and settles at the eq. (5) force
    base = PaperCase(name="gap", x_d_m=0.4, k_e=StiffnessSchedule((1.0e4,)), law="pure_impedance",
                     x_dc0_m=0.005, duration_s=1.0, motion=Motion(0.0, 0.0, 1.0, 0.3))
    assert np.all(simulate(base).f_n == 0.0)
    r = simulate(dataclasses.replace(base, x_d_m=0.41, x_dc0_m=0.015))
    assert r.f_n[0] == 0.0 and r.f_n[-1] == pytest.approx(1e3 * 1e4 / 1.1e4 * 0.01, rel=1e-6)


def test_summary_table(runs):
    row = summarize(runs["fig8"])
    assert row["e_ss_n"] == pytest.approx(E_SS, rel=1e-6) and row["e_ss_expected_n"] == pytest.approx(E_SS, rel=1e-12)
    assert row["switch_recovery_s"] < 1e-6
    assert "| fig8 | lee_buss |" in format_table({"fig8": row})


def test_figure_shows_the_papers_values(tmp_path, runs, monkeypatch):
    """The fig7 figure as drawn: its force line ends at f_ss = f_d k0k_f/(1 + k0k_f), its position line at
    x_e + f_ss/k_e, its k(t) line at k_ss = f_ss/x_dc,ss (test_fig7_steady_stiffness_is_negative), and the
    inset marks the 63 % rise at tau = k0k_v/(k0k_f + 1) = 26 ms; the PNG is written."""
    import fti.plots

    drawn, save = [], fti.plots.save_figure
    monkeypatch.setattr(fti.plots, "save_figure", lambda fig, path: drawn.append(fig) or save(fig, path))
    path = plot_case(runs["fig7"], tmp_path / "fig7.png")
    assert path.stat().st_size > 10_000 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    (fig,) = drawn
    ax_x, ax_f, ax_k = fig.axes
    lines = {ax: {ln.get_label(): ln for ln in ax.get_lines()} for ax in (ax_x, ax_f, ax_k)}
    f_ss = F_D * K0_KF / (K0_KF + 1.0)
    assert lines[ax_f]["$f$"].get_ydata()[-1] == pytest.approx(f_ss, rel=1e-9)
    assert lines[ax_f]["$f_d$"].get_ydata()[-1] == F_D
    assert lines[ax_x]["$x$"].get_ydata()[-1] == pytest.approx(0.4 + f_ss / 1.0e4, abs=1e-12)
    (k_line,) = ax_k.get_lines()[:1]
    assert k_line.get_ydata()[-1] == pytest.approx(f_ss / (0.001 - f_ss / 1.0e4), rel=1e-5)
    (inset,) = ax_f.child_axes
    marks = [ln.get_xdata()[0] for ln in inset.get_lines() if len(set(ln.get_xdata())) == 1]
    assert marks == [pytest.approx(1e3 * K0_KV / (K0_KF + 1.0), rel=1e-3)]  # ms


def test_the_gains_are_the_baselines_presets():
    c = paper_case("fig6")
    assert (c.m_kg, c.b_n_s_per_m, c.k0_n_per_m, c.k_f, c.k_v_s) == (
        PAPER_GAINS.m_kg, PAPER_GAINS.b_n_s_per_m, PAPER_GAINS.k0_n_per_m, PAPER_GAINS.k_f, PAPER_GAINS.k_v_s)
    assert (c.big_k_f, c.big_k_v_s) == (K0_KF, K0_KV)  # the paper's (1, 1e2, 1e3, 1e3, 26)


class _Jump(WallProfile):
    """A wall 3 mm nearer from s = 0.2 m on, with no ramp: x_e(s) jumps."""

    kind = "jump"

    def offset(self, s):
        return -0.003 if s >= 0.2 else 0.0

    def slope(self, s):
        return 0.0

    def kinks(self):
        return (0.2,)


def test_bad_input_is_rejected():
    with pytest.raises(ConfigError, match="law"):
        dataclasses.replace(paper_case("fig6"), law="admittance")
    with pytest.raises(ConfigError, match="profile.kind"):  # a wall that jumps makes x_e(t) jump
        dataclasses.replace(paper_case("fig6"), profile=_Jump())
    with pytest.raises(ConfigError, match="k_e"):
        dataclasses.replace(paper_case("fig6"), k_e=1.0e4)
    with pytest.raises(ConfigError, match="case"):
        paper_case("fig12")
    with pytest.raises(ConfigError, match="family"):
        case_from_scenario("random/train")
    with pytest.raises(ConfigError, match="method"):
        simulate(paper_case("fig6"), method="rk4")
