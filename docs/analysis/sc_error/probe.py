import sys, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from fti_env.observation import IDX
class Const:
    def __init__(self, D): self.D = D
    def reset(self, dt, scale): self.scale = scale; self.x0 = None
    def act(self, obs):
        if self.x0 is None: self.x0 = float(obs[IDX['x_m']])
        x_dc = float(obs[IDX['x_d_m']]) - (self.x0 + self.D)
        return np.array([np.clip(x_dc / self.scale, -1, 1)], dtype=np.float32)
if __name__ == "__main__":
    plan = {sc.name: (sc, seed) for sc, seed in h.PLAN}
    env = h.shared_env()
    for name in sys.argv[1].split(','):
        sc, seed = plan[name]
        need = sc.force(0.0) / h.k_e0(sc)
        print(name, 'k_e', h.k_e0(sc), 'needed travel mm', 1000*need)
        for D in (need, 1.5*need, 2*need, 4*need, 0.15):
            tr = h.run_episode(env, Const(D), seed=seed, scenario=sc)
            x = tr['x_m'] - tr['x_m'][0]; f = tr['f_true_n']; t = tr['t_s']
            k = np.argmax(x >= 0.95 * need) if (x >= 0.95*need).any() else -1
            v = np.diff(x)/np.diff(t)
            print(f"  D={1000*D:6.1f}mm  t(x>=0.95 need)={1000*t[k] if k>=0 else float('nan'):5.0f}ms  vmax={v[:100].max():.2f} m/s  amax={np.diff(v[:100]).max()/0.002:.0f} m/s2  term={tr.termination_reason}")
