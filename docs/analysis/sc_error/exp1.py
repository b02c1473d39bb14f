import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
G = h.sc_tuned_gains()
out = {}
def go(label, make):
    recs, agg, dt = h.run(make, label)
    out[label] = {'agg': agg, 'scores': h.by_scen(recs), 'failed': [r['scenario'] for r in recs if r['metrics']['failed']]}
    base = out.get('base')
    p = h.paired(out[label]['scores'], base['scores']) if base else None
    print(f"{label:28s} mean {agg['mean']:6.2f} [{agg['ci_low']:.2f},{agg['ci_high']:.2f}] fail {agg['failure_rate']:.3f}"
          + (f"  paired {p['mean_difference']:+.2f} [{p['ci_low']:+.2f},{p['ci_high']:+.2f}] PoI {p['probability_of_improvement']:.2f}" if p else "") + f"  ({dt:.0f}s)", flush=True)
    json.dump(out, open('/tmp/r13/exp1.json', 'w'))
go('base', lambda sc: SerajiColbaugh(G))
go('oracle_ke0', lambda sc: SerajiColbaugh(G.replace(k_e0_n_per_m=h.k_e0(sc))))
for B in (1.5, 2.0, 3.0):
    for frac in (0.6, 0.85):
        go(f'boost_oracle_B{B}_f{frac}', lambda sc, B=B, frac=frac: h.Boost(G, B, frac, k_true=h.k_e0(sc)))
for B in (1.5, 2.0, 3.0):
    for frac in (0.6, 0.85):
        go(f'boost_khat_B{B}_f{frac}', lambda sc, B=B, frac=frac: h.Boost(G, B, frac))
