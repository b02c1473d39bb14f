"""Does the agents' reward prefer the better-scoring transient? base vs boost (B3, f0.6) on a suite:
per scenario, paired difference of (a) score, (b) decision_env's reward_tracking summed over the episode
(-sum min(|f_d-f|/f_d, 2) per control step), (c) a score-aligned reward -sum (f_d-f)^2 / RMS(f_d)^2."""
import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
from fti.score import reference_rms_n
suite = h.load_suite(sys.argv[1]); plan = h.episode_plan(suite, list(suite.seeds))
G = h.sc_tuned_gains(); res = {}
B, fr = float(sys.argv[2]), float(sys.argv[3])
for label, make in (('base', lambda sc: SerajiColbaugh(G)), ('boost', lambda sc: h.Boost(G, B, fr))):
    env = h.shared_env(); per = {}
    for sc, seed in plan:
        tr = h.run_episode(env, make(sc), seed=seed, scenario=sc)
        r = h.episode_record(label, sc, seed, tr)
        f, fd = tr['f_true_n'][1:], tr['f_d_n'][1:]   # rewards are paid on steps 1..N (after each action)
        l1 = -np.minimum(np.abs(fd - f) / fd, 2).sum()
        l2 = -(((fd - f) / reference_rms_n(sc))**2).sum()
        early = -np.minimum(np.abs(fd - f) / fd, 2)[:50].sum()
        per.setdefault(sc.name, []).append((r['score'], l1, l2, early))
    res[label] = {s: np.mean(v, axis=0) for s, v in per.items()}
keys = sorted(res['base'])
D = np.array([res['boost'][s] - res['base'][s] for s in keys])
for i, name in enumerate(['score', 'L1 reward (decision_env)', 'L2 score-aligned reward', 'L1 reward first 0.1 s']):
    print(f"{sys.argv[1]} {name:28s} mean diff boost-base {D[:, i].mean():+9.3f}  boost better on {int((D[:, i] > 0).sum())}/{len(keys)} scenarios")
print("rank agreement with score (sign match):", [float(np.mean(np.sign(D[:, i]) == np.sign(D[:, 0]))) for i in (1, 2)])
