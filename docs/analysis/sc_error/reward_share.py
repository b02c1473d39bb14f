import sys, numpy as np
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__))); sys.path.insert(0,'/work/main')
import phases, json, yaml
from fti.evaluation import load_traces
path=sys.argv[1]
d=json.load(open(path)); trs=load_traces(path)
cfgs={s['name']:s for s in yaml.safe_load(open('/work/main/configs/suites/test.yaml'))['scenarios']}
L1={p:[] for p in phases.PHASES}; L2={p:[] for p in phases.PHASES}
for ep,t in zip(d['episodes'],trs):
    lab=phases.phase_labels(t,cfgs[ep['scenario']],None)
    fd=t['f_d_n'].astype(float); f=t['f_true_n'].astype(float)
    r=np.minimum(np.abs(fd-f)/fd,2.0)   # decision_env reward_tracking per control step (negated)
    e2=(fd-f)**2/np.mean(fd**2)
    for p in phases.PHASES:
        L1[p].append(r[lab==p].sum()/r.sum()); L2[p].append(e2[lab==p].sum()/e2.sum())
print("phase        share of -reward_tracking (L1, per-step rel.)   share of score nMSE (per episode, mean)")
for p in phases.PHASES: print(f"{p:14s} {100*np.mean(L1[p]):6.1f}%   {100*np.mean(L2[p]):6.1f}%")
