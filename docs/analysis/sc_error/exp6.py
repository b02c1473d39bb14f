import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
G = h.sc_tuned_gains(); out = {}
def sw(sc):
    st = sc.wall.stiffness
    return list(zip(st.switch_times_s, st.values_n_per_m[1:]))
for label, make in (('base', lambda sc: SerajiColbaugh(G)), ('switch_oracle', lambda sc: h.SwitchOracle(G, sw(sc))),
                    ('boost+switch_oracle', None)):
    if make is None:
        class BS(h.SwitchOracle, h.Boost):
            pass
        def make(sc):
            c = h.Boost(G, 3.0, 0.5); c.__class__ = type('BS', (h.SwitchOracle, h.Boost), {}); c.switches = sw(sc); return c
    recs, agg, dt = h.run(make, label)
    out[label] = h.by_scen(recs)
    p = h.paired(out[label], out['base'])
    print(f"{label:22s} mean {agg['mean']:6.2f} fail {agg['failure_rate']:.3f} paired {p['mean_difference']:+.2f} [{p['ci_low']:+.2f},{p['ci_high']:+.2f}] PoI {p['probability_of_improvement']:.2f}", flush=True)
