import json, numpy as np, sys
out = json.load(open(sys.argv[1]))
labels = list(out)
base = out['base']['scores']
keys = sorted(base)
M = np.array([[np.mean(out[l]['scores'][s]) for s in keys] for l in labels])
b = M[0]
print("per-variant: #scen better than base, mean gain where better, worst loss")
for i, l in enumerate(labels):
    d = M[i] - b
    print(f"{l:28s} better {int((d>0.01).sum()):2d}  mean {d.mean():+6.2f}  median {np.median(d):+.2f}  min {d.min():+7.2f} at {keys[int(d.argmin())]}")
best = M.max(axis=0)
print("oracle per-scenario choice over all variants:", best.mean(), "gain", (best - b).mean())
for s, bb, be, li in zip(keys, b, best, M.argmax(axis=0)): print(s, f"{bb:.1f} -> {be:.1f} {labels[li]}")
