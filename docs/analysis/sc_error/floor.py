"""Lower bound of the rise error: full push (x_c = x0 + D, torque-saturated) until the true force first reaches f_d,
zero error after. Gives a per-scenario score ceiling for ANY controller on this arm."""
import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from fti.score import reference_rms_n
from probe import Const
env = h.shared_env(); out = {}
seen = set()
for sc, seed in h.PLAN:
    if sc.name in seen: continue
    seen.add(sc.name)
    best = None
    for D in (0.05, 0.1, 0.15):
        tr = h.run_episode(env, Const(D), seed=seed, scenario=sc)
        f, fd = tr['f_true_n'], tr['f_d_n']
        hit = np.where(f >= fd)[0]
        if not hit.size:
            print("  no hit", sc.name, D, tr.termination_reason); continue
        k = hit[0]; sse = float(((fd[:k] - f[:k])**2).sum())
        if best is None or sse < best[0]: best = (sse, int(k), D)
    N = sc.n_control_steps + 1; rms = reference_rms_n(sc)
    ceil = 100 * (1 - np.sqrt(best[0] / N) / rms)
    t0only = 100 * (1 - abs(sc.force(0.0)) / np.sqrt(N) / rms)
    out[sc.name] = dict(ceiling=ceil, t_reach_ms=2*best[1], D=best[2], t0_only=t0only, sse=best[0])
    print(sc.name, f"ceiling {ceil:.2f}  (t0-only {t0only:.2f})  t_reach {2*best[1]} ms  D {best[2]}", flush=True)
json.dump(out, open('/tmp/r13/floor.json', 'w'))
print('headline ceiling', np.mean([v['ceiling'] for v in out.values()]), 't0-only ceiling', np.mean([v['t0_only'] for v in out.values()]))
