import sys, json, numpy as np, yaml
sys.path.insert(0,'/work/main')
from fti.evaluation import load_traces
path=sys.argv[1]
d=json.load(open(path)); trs=load_traces(path)
seen=set()
print("scen   k_e      fd0   travel_mm  t95_ms  peak/fd  rise_loss  score")
for ep,t in zip(d['episodes'],trs):
    if ep['scenario'] in seen: continue
    seen.add(ep['scenario'])
    f=t['f_true_n']; fd=t['f_d_n']; ts=t['t_s']
    k=np.argmax(f>=0.95*fd); ke=t['k_e_n_per_m'][0]
    e2=(fd-f)**2; N=len(e2); rms2=np.mean(fd**2)
    rl=100*np.sqrt(e2[:k].sum()/N/rms2)
    print(f"{ep['scenario']} {ke:9.0f} {fd[0]:5.1f} {1000*fd[0]/ke:8.2f} {1000*ts[k]:7.0f} {f[:150].max()/fd[0]:6.2f} {rl:6.2f} {ep['score']:6.1f}")
