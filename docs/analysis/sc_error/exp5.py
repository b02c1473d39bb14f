import sys, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
from fti.score import reference_rms_n
G = h.sc_tuned_gains()
res = {}
for label, make in (('base', lambda sc: SerajiColbaugh(G)), ('boost', lambda sc: h.Boost(G, 3.0, 0.5))):
    env = h.shared_env(); per = {}
    for sc, seed in h.PLAN:
        tr = h.run_episode(env, make(sc), seed=seed, scenario=sc)
        f, fd, t = tr['f_true_n'], tr['f_d_n'], tr['t_s']
        e2 = (fd - f)**2 / reference_rms_n(sc)**2 / len(f)
        hit = np.where(f >= fd)[0]; kr = hit[0] if hit.size else len(f)
        per.setdefault(sc.name, []).append((e2[:kr].sum(), e2[kr:][t[kr:] < 0.25].sum(), e2[t >= 0.25].sum(), 2*kr, f[:150].max()/fd[0]))
    res[label] = np.array([np.mean(v, axis=0) for s, v in sorted(per.items())])
for i, n in enumerate(['nMSE rise (to first f>=f_d)', 'nMSE reach..0.25 s', 'nMSE after 0.25 s', 'rise time ms', 'peak/f_d (first 0.3 s)']):
    print(f"{n:30s} base {res['base'][:, i].mean():.5f}  boost {res['boost'][:, i].mean():.5f}")
