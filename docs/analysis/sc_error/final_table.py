import sys, json, numpy as np, yaml
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__))); sys.path.insert(0,'/work/main')
import phases
from fti.evaluation import load_traces
path = sys.argv[1]
floor = json.load(open('/tmp/r13/floor.json'))
d = json.load(open(path)); trs = load_traces(path)
cfgs = {s['name']: s for s in yaml.safe_load(open('/work/main/configs/suites/test.yaml'))['scenarios']}
P = ["rise_floor", "rise_excess", "impact_settle", "fd_event", "ke_switch", "motion_edge", "wall_feature", "sine_fd", "steady"]
rows = []
for ep, t in zip(d['episodes'], trs):
    cfg = cfgs[ep['scenario']]; fl = floor[ep['scenario']]
    f, fd = t['f_true_n'].astype(float), t['f_d_n'].astype(float)
    e2 = (fd - f)**2; N = len(e2); rms2 = np.mean(fd**2)
    lab = phases.phase_labels(t, cfg, None)
    hit = np.where(f >= fd)[0]; kr = hit[0] if hit.size else N
    lab[:kr] = "rise"; 
    sse = {p: float(e2[lab == q].sum()) for p, q in [(p, p) for p in P[2:]]}
    rise = float(e2[:kr].sum())
    sse["rise_floor"] = min(fl['sse'], rise); sse["rise_excess"] = rise - sse["rise_floor"]
    tot = sum(sse.values()); assert abs(tot - e2.sum()) < 1e-6 * e2.sum() + 1e-9
    loss = 100*np.sqrt(tot/N/rms2)
    gain = {p: loss - 100*np.sqrt(max(tot - sse[p], 0)/N/rms2) for p in P}
    gain_all_avoid = loss - 100*np.sqrt(sse["rise_floor"]/N/rms2)
    rows.append(dict(s=ep['scenario'], score=ep['score'], nm={p: sse[p]/N/rms2 for p in P}, tot=tot/N/rms2, gain=gain, gav=gain_all_avoid, cfg=cfg))
def sm(rs, key):
    by = {}
    for r in rs: by.setdefault(r['s'], []).append(key(r))
    return np.array([np.mean(v) for v in by.values()])
T = sm(rows, lambda r: r['tot']).mean()
print(f"headline {sm(rows, lambda r: r['score']).mean():.2f}; loss {100 - sm(rows, lambda r: r['score']).mean():.2f}; all avoidable removed (= SC + gain) gain {sm(rows, lambda r: r['gav']).mean():.2f}")
print(f"{'phase':14s} share_nMSE  gain_if_removed(headline pts)")
for p in P:
    print(f"{p:14s} {100*sm(rows, lambda r: r['nm'][p]).mean()/T:6.1f}%   {sm(rows, lambda r: r['gain'][p]).mean():5.2f}")
def kband(c):
    st = c['wall']['stiffness']; k = st['k_e_n_per_m'] if st['kind'] == 'constant' else st['k_e_n_per_m'][0]
    return "soft<3e3" if k < 3e3 else ("mid<3e4" if k < 3e4 else "stiff>=3e4")
for title, fn in (("force", lambda c: c['force']['kind']), ("profile", lambda c: c['wall']['profile']['kind']),
                  ("stiffness", lambda c: c['wall']['stiffness']['kind']), ("k_e", kband),
                  ("sensor", lambda c: "noisy" if c['sensor']['noise_std_n'] > 0 else "ideal")):
    print(f"\n-- by {title}: group n score avoidable_gain | share % of group's nMSE: " + " ".join(p[:9] for p in P))
    g = {}
    for r in rows: g.setdefault(fn(r['cfg']), []).append(r)
    for k, rs in sorted(g.items()):
        Tg = sm(rs, lambda r: r['tot']).mean()
        print(f"{k:10s} {len(set(r['s'] for r in rs)):2d} {sm(rs, lambda r: r['score']).mean():5.1f} {sm(rs, lambda r: r['gav']).mean():5.2f} | " +
              " ".join(f"{100*sm(rs, lambda r, p=p: r['nm'][p]).mean()/Tg:9.1f}" for p in P))
