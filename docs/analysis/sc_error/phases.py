"""Decompose each episode's squared force error (true force) into phases; report shares and score upper bounds."""
import sys, json, numpy as np, yaml
sys.path.insert(0,'/work/main')
from fti.evaluation import load_traces

PHASES = ["t0", "rise", "impact_settle", "fd_event", "ke_switch", "motion_edge", "wall_feature", "sine_fd", "steady"]

def phase_labels(t, cfg, tr):
    ts = t['t_s']; f = t['f_true_n']; fd = t['f_d_n']; n = len(ts)
    lab = np.full(n, "steady", dtype=object)
    # priority low -> high: later assignments overwrite
    force = cfg['force']
    if force['kind'] == 'sine':
        lab[:] = "sine_fd"
    # wall feature: the wall under the tool moves (|dx_e/dt| > 1e-4 m/s), with a 0.2 s tail
    dxe = np.abs(np.gradient(t['x_e_m'], ts))
    moving = dxe > 1e-4
    tail = np.zeros(n, bool)
    idx = np.where(moving)[0]
    for i in idx:
        tail[i:i + 100] = True  # 0.2 s at 500 Hz
    lab[tail] = "wall_feature"
    m = cfg.get('motion') or {}
    for a, b in ((m.get('start_s', 0.25), m.get('start_s', 0.25) + 0.3), (m.get('end_s', 3.75), m.get('end_s', 3.75) + 0.25)):
        lab[(ts >= a) & (ts < b)] = "motion_edge"
    st = cfg['wall']['stiffness']
    if st['kind'] == 'piecewise':
        for sw in st['switch_times_s']:
            lab[(ts >= sw) & (ts < sw + 0.5)] = "ke_switch"
    if force['kind'] == 'ramp':
        lab[(ts >= force['start_s']) & (ts < force['end_s'] + 0.3)] = "fd_event"
    if force['kind'] == 'step':
        for sw in force['switch_times_s']:
            lab[(ts >= sw) & (ts < sw + 0.5)] = "fd_event"
    # first contact transient
    reach = np.where(f >= 0.95 * fd)[0]
    kr = reach[0] if reach.size else n
    settle_end = np.searchsorted(ts, 0.25)
    lab[:settle_end] = "impact_settle"
    lab[:kr] = "rise"
    lab[0] = "t0"
    return lab

def main(path):
    d = json.load(open(path)); trs = load_traces(path)
    cfgs = {s['name']: s for s in yaml.safe_load(open('/work/main/configs/suites/test.yaml'))['scenarios']}
    rows = []
    for ep, t in zip(d['episodes'], trs):
        cfg = cfgs[ep['scenario']]
        e2 = (t['f_d_n'] - t['f_true_n'])**2
        # normaliser from the scenario (the score's RMS(f_d)); trace f_d is that grid for a full-length episode
        N = len(e2); rms2 = np.mean(t['f_d_n'].astype(float)**2)
        lab = phase_labels(t, cfg, None)
        sse = {p: float(e2[lab == p].sum()) for p in PHASES}
        tot = sum(sse.values())
        loss = 100*np.sqrt(tot/N/rms2)
        gain = {p: loss - 100*np.sqrt(max(tot - sse[p], 0)/N/rms2) for p in PHASES}
        rows.append(dict(scenario=ep['scenario'], seed=ep['seed'], score=ep['score'], loss=loss, nmse_total=tot/N/rms2,
                         nmse={p: sse[p]/N/rms2 for p in PHASES}, gain=gain, cfg=cfg,
                         n={p: int((lab == p).sum()) for p in PHASES}))
    return rows

def scen_mean(rows, key):
    by = {}
    for r in rows: by.setdefault(r['scenario'], []).append(key(r))
    return {s: float(np.mean(v)) for s, v in by.items()}

if __name__ == '__main__':
    rows = main(sys.argv[1])
    sm = scen_mean(rows, lambda r: r['score']); print("headline", np.mean(list(sm.values())))
    lm = scen_mean(rows, lambda r: r['loss']); print("mean loss (100-score)", np.mean(list(lm.values())))
    print("\nphase   share_of_nMSE(pooled over scenarios, each scenario's nMSE weighted equally)  share_raw_SSE  headline gain if removed  #scen with phase")
    tot_n = np.mean(list(scen_mean(rows, lambda r: r['nmse_total']).values()))
    for p in PHASES:
        nm = np.mean(list(scen_mean(rows, lambda r: r['nmse'][p]).values()))
        g = np.mean(list(scen_mean(rows, lambda r: r['gain'][p]).values()))
        ns = len({r['scenario'] for r in rows if r['n'][p] > 0})
        print(f"{p:14s} {100*nm/tot_n:6.1f}%   gain {g:5.2f}  n_scen {ns}")
    # by scenario kind
    for kindkey, fn in (("force", lambda c: c['force']['kind']), ("profile", lambda c: c['wall']['profile']['kind']),
                        ("stiffness", lambda c: c['wall']['stiffness']['kind']),
                        ("k_e band", lambda c: "soft<3e3" if (c['wall']['stiffness']['k_e_n_per_m'] if c['wall']['stiffness']['kind']=='constant' else c['wall']['stiffness']['k_e_n_per_m'][0]) < 3e3 else ("mid<3e4" if (c['wall']['stiffness']['k_e_n_per_m'] if c['wall']['stiffness']['kind']=='constant' else c['wall']['stiffness']['k_e_n_per_m'][0]) < 3e4 else "stiff>=3e4")),
                        ("noise", lambda c: "noisy" if c['sensor']['noise_std_n'] > 0 else "ideal")):
        print(f"\n== by {kindkey}: kind  n_scen  mean_score  then per phase share of that group's nMSE %")
        groups = {}
        for r in rows: groups.setdefault(fn(r['cfg']), []).append(r)
        print(" " * 22 + " ".join(f"{p[:8]:>8s}" for p in PHASES))
        for g, rs in sorted(groups.items()):
            tn = np.mean(list(scen_mean(rs, lambda r: r['nmse_total']).values()))
            sh = [100*np.mean(list(scen_mean(rs, lambda r, p=p: r['nmse'][p]).values()))/tn for p in PHASES]
            print(f"{g:10s} n={len({r['scenario'] for r in rs}):2d} {np.mean(list(scen_mean(rs, lambda r: r['score']).values())):5.1f}  " + " ".join(f"{x:8.1f}" for x in sh))
