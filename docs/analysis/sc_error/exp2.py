import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
G = h.sc_tuned_gains()
out = json.load(open('/tmp/r13/exp1.json'))
out = {'base': out['base']}
def go(label, make):
    recs, agg, dt = h.run(make, label)
    out[label] = {'agg': agg, 'scores': h.by_scen(recs), 'failed': [r['scenario'] for r in recs if r['metrics']['failed']]}
    p = h.paired(out[label]['scores'], out['base']['scores'])
    print(f"{label:28s} mean {agg['mean']:6.2f} [{agg['ci_low']:.2f},{agg['ci_high']:.2f}] fail {agg['failure_rate']:.3f}"
          f"  paired {p['mean_difference']:+.2f} [{p['ci_low']:+.2f},{p['ci_high']:+.2f}] PoI {p['probability_of_improvement']:.2f}  ({dt:.0f}s)", flush=True)
    json.dump(out, open('/tmp/r13/exp2.json', 'w'))
for a in [float(x) for x in sys.argv[1].split(',')]:
    for bl in (True,):
        go(f'mintime_oracle_a{a:.0f}_bl{int(bl)}', lambda sc, a=a, bl=bl: h.MinTime(G, a, k_true=h.k_e0(sc), bumpless=bl))
        go(f'mintime_khat_a{a:.0f}_bl{int(bl)}', lambda sc, a=a, bl=bl: h.MinTime(G, a, bumpless=bl))
