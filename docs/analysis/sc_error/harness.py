"""Run counterfactual controller variants on the test suite (episode plan as fti eval), print headline + paired vs base."""
import sys, json, math, time, numpy as np
sys.path.insert(0, '/work/main')
import fti_env  # noqa
from fti.suites import load_suite
from fti.evaluation import episode_plan, shared_env, episode_record
from fti.rollout import run_episode
from fti.score import aggregate, paired
from baselines.registry import make_controller
from baselines.seraji_colbaugh import SerajiColbaugh
from fti_env.observation import IDX


def obs_value(obs, name):
    """One field of the one observation row a law's compute_x_dc gets in a single episode."""
    return float(obs[0, IDX[name]])

SUITE = load_suite('test')
PLAN = episode_plan(SUITE, SUITE.seeds if hasattr(SUITE, 'seeds') else [100, 101])

def sc_tuned_gains():
    return make_controller('seraji_colbaugh:tuned').gains

class Boost(SerajiColbaugh):
    """SC, but until the measured force first reaches frac*f_d, x_c = x0 + B f_d / k_ref (k_ref: oracle k_e or SC's k_e_hat)."""
    def __init__(self, gains, B, frac, k_true=None, hold_steps=0):
        super().__init__(gains); self.B, self.frac, self.k_true, self.hold = B, frac, k_true, hold_steps
    def _reset_rows(self, ids):
        super()._reset_rows(ids); self.boost_on = True; self.k = 0
    def compute_x_dc(self, ids, obs, first):
        x_dc = super().compute_x_dc(ids, obs, first); self.k += 1
        f, fd = obs_value(obs, 'f_n'), obs_value(obs, 'f_d_n')
        if self.boost_on and (f >= self.frac * fd) and self.k > self.hold:
            self.boost_on = False
            # bumpless: restart SC's filter so that x_c continues from the last boosted command? keep SC as is
        if self.boost_on:
            k = self.k_true if self.k_true is not None else float(self.k_e_hat[0])
            x_c = float(self.x0[0]) + self.B * fd / k
            return np.array([obs_value(obs, 'x_d_m') - x_c])
        return x_dc

def run(make, label, plan=PLAN, keep=False):
    env = shared_env(); recs = []; t0 = time.time()
    for sc, seed in plan:
        ctrl = make(sc)
        tr = run_episode(env, ctrl, seed=seed, scenario=sc)
        r = episode_record(label, sc, seed, tr)
        if not keep: r.pop('trace')
        recs.append(r)
    agg = aggregate([r['scenario'] for r in recs], [r['score'] for r in recs], [r['metrics']['failed'] for r in recs])
    return recs, agg, time.time() - t0

def by_scen(recs):
    out = {}
    for r in recs: out.setdefault(r['scenario'], []).append(r['score'])
    return out

def k_e0(sc):
    st = sc.wall.stiffness
    for name in ('k_e_n_per_m',):
        v = getattr(st, name, None)
        if v is not None: return float(v if np.isscalar(v) else v[0])
    vals = getattr(st, 'values_n_per_m', None) or getattr(st, 'k_e_n_per_m_list', None)
    return float(vals[0])

class MinTime(SerajiColbaugh):
    """SC with a minimum-time approach: full push (x_c = x0 + D_big) while the braking distance v^2/(2 a_brake)
    is short of the target depth x_t = x0 + f_d/k_ref + f_d/K_ARM, then x_c = x_t until f >= 0.95 f_d (or t_max),
    then SC (its filter set so x_c is continuous when bumpless). Only when f_d/k_ref > min_travel_m."""
    K_ARM = 6.9e4
    def __init__(self, gains, a_brake=65.0, k_true=None, bumpless=True, d_big=0.15, min_travel_m=0.003, t_max_s=0.15):
        super().__init__(gains); self.a, self.k_true, self.bumpless, self.d_big = a_brake, k_true, bumpless, d_big
        self.min_travel, self.t_max = min_travel_m, t_max_s
    def _reset_rows(self, ids):
        super()._reset_rows(ids); self.mode = 'start'; self.k = 0
    def compute_x_dc(self, ids, obs, first):
        x_dc_sc = super().compute_x_dc(ids, obs, first); self.k += 1
        x, v = obs_value(obs, 'x_m'), obs_value(obs, 'xdot_m_per_s')
        f, fd, xd = obs_value(obs, 'f_n'), obs_value(obs, 'f_d_n'), obs_value(obs, 'x_d_m')
        k = self.k_true if self.k_true is not None else float(self.k_e_hat[0])
        x0 = float(self.x0[0])
        if self.mode == 'start':
            self.mode = 'push' if fd / k > self.min_travel else 'sc'
        if self.mode in ('push', 'brake'):
            x_t = x0 + fd / k + fd / self.K_ARM
            if self.mode == 'push' and v > 0 and v * v / (2 * self.a) >= x_t - x:
                self.mode = 'brake'
            if f >= 0.95 * fd or self.k * self.dt_s > self.t_max:
                if self.bumpless:
                    x_c_now = xd - float(self.x_dc[0])
                    self.filter.reset(ids, x_c_now - float(self.x_r[0]), 0.0)
                    x_dc_sc = np.array([xd - x_c_now])
                self.mode = 'sc'
                return x_dc_sc
            x_c = x0 + self.d_big if self.mode == 'push' else x_t
            return np.array([xd - x_c])
        return x_dc_sc

class SwitchOracle(SerajiColbaugh):
    """SC that is told the k_e switch times and new values: at the first step at/after each switch,
    k_e_hat := the new k_e and c_hat := f - k_e (x - x0) (exact at the current point), P reset."""
    def __init__(self, gains, switches, inner=None):
        super().__init__(gains); self.switches = list(switches)  # [(t, k_new)]
    def _reset_rows(self, ids):
        super()._reset_rows(ids); self.k = 0; self.pending = list(self.switches)
    def compute_x_dc(self, ids, obs, first):
        t = self.k * self.dt_s; self.k += 1
        if self.pending and t >= self.pending[0][0] and not math.isnan(self.x0[0]):
            _, k_new = self.pending.pop(0)
            x, f = obs_value(obs, 'x_m'), obs_value(obs, 'f_n')
            self.theta[0] = [k_new, f - k_new * (x - self.x0[0])]; self.P[0] = np.diag(self.p0_diag)
        return super().compute_x_dc(ids, obs, first)
