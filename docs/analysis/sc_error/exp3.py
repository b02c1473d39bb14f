import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
suite = h.load_suite(sys.argv[1]); plan = h.episode_plan(suite, list(suite.seeds))
G = h.sc_tuned_gains(); out = {}
variants = [('base', None)] + [(f'boost_khat_B{B}_f{f}', (B, f)) for B, f in [tuple(map(float, v.split(':'))) for v in sys.argv[2].split(',')]]
for label, bf in variants:
    make = (lambda sc: SerajiColbaugh(G)) if bf is None else (lambda sc, bf=bf: h.Boost(G, bf[0], bf[1]))
    recs, agg, dt = h.run(make, label, plan=plan)
    out[label] = {'agg': agg, 'scores': h.by_scen(recs)}
    p = h.paired(out[label]['scores'], out['base']['scores'])
    print(f"{sys.argv[1]} {label:24s} mean {agg['mean']:6.2f} [{agg['ci_low']:.2f},{agg['ci_high']:.2f}] fail {agg['failure_rate']:.3f} paired {p['mean_difference']:+.2f} [{p['ci_low']:+.2f},{p['ci_high']:+.2f}] PoI {p['probability_of_improvement']:.2f} ({dt:.0f}s)", flush=True)
    json.dump(out, open(f'/tmp/r13/exp3_{sys.argv[1]}.json', 'w'))
