import sys, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import phases
a = phases.main(sys.argv[1]); b = phases.main(sys.argv[2])
for p in phases.PHASES + ['total']:
    key = (lambda r: r['nmse_total']) if p == 'total' else (lambda r, p=p: r['nmse'][p])
    ma = phases.scen_mean(a, key); mb = phases.scen_mean(b, key)
    d = np.mean([ma[s] - mb[s] for s in ma]); tb = np.mean(list(phases.scen_mean(b, lambda r: r['nmse_total']).values()))
    print(f"{p:14s} delta nMSE (A-B) {1e4*d:+8.2f}e-4  = {100*d/tb:+6.1f}% of B's total")
