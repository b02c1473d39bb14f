import sys, json, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import harness as h
from baselines.seraji_colbaugh import SerajiColbaugh
G = h.sc_tuned_gains()
for suite_name in sys.argv[1].split(','):
    suite = h.load_suite(suite_name); plan = h.episode_plan(suite, list(suite.seeds)); out = {}
    for label, k0 in (('base', None), ('k_e0=900', 900.0), ('k_e0=600', 600.0), ('k_e0=400', 400.0)):
        make = (lambda sc: SerajiColbaugh(G)) if k0 is None else (lambda sc, k0=k0: SerajiColbaugh(G.replace(k_e0_n_per_m=k0)))
        recs, agg, dt = h.run(make, label, plan=plan); out[label] = h.by_scen(recs)
        p = h.paired(out[label], out['base'])
        print(f"{suite_name} {label:10s} mean {agg['mean']:6.2f} fail {agg['failure_rate']:.3f} paired {p['mean_difference']:+.2f} [{p['ci_low']:+.2f},{p['ci_high']:+.2f}] PoI {p['probability_of_improvement']:.2f}", flush=True)
