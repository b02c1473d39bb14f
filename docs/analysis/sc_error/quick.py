import sys, json, numpy as np
sys.path.insert(0,'/work/main')
from fti.evaluation import load_traces
path=sys.argv[1]
d=json.load(open(path)); tr=load_traces(path)
tot=[];rows=[]
for ep,t in zip(d['episodes'],tr):
    e=t['f_d_n']-t['f_true_n']; ts=t['t_s']; fd=t['f_d_n']
    N=len(e); sse=np.sum(e**2); rmsfd=np.sqrt(np.mean(fd**2))
    cum=lambda T: np.sum(e[ts<T]**2)/sse
    rows.append((ep['scenario'],ep['seed'],ep['score'],cum(0.05),cum(0.1),cum(0.25),cum(0.5),cum(1.0), 100*np.sqrt(sse/N)/rmsfd, ts[np.argmax(t['f_true_n']>0)], t['f_true_n'].max()/fd[0]))
for r in rows: print("%s %d score %.1f  cumSSE<0.05 %.2f <0.1 %.2f <0.25 %.2f <0.5 %.2f <1 %.2f loss %.1f tcontact %.3f peak/fd0 %.2f"%r)
