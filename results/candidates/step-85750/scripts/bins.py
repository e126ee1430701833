# Diagnostic for results/candidates/step-85750/README.md; run from the repository root after crit.py made runs/soup/genval.npz.
"""Held-out generated EPE by |gt| bin (px) for checkpoints."""
import sys, numpy as np, torch
sys.path.insert(0, '.')
from efn_pilot.model.train import load_network
torch.set_num_threads(1)
val = dict(np.load('runs/soup/genval.npz'))
bins = [0, 2, 5, 10, 20, 40, 60, 1000]
g = torch.from_numpy(val['g']); mag = torch.linalg.norm(g, dim=1)
print('share of pixels per bin', [round(float(((mag >= a) & (mag < b)).float().mean()), 3) for a, b in zip(bins, bins[1:])])
for ck in sys.argv[1:]:
    net, _ = load_network(ck); net.eval(); preds = []
    with torch.no_grad():
        for i in range(0, len(g), 8):
            preds.append(net(torch.from_numpy(val['x'][i:i + 8].astype(np.float32)))[-1][:, :2])
    p = torch.cat(preds); e = torch.linalg.norm(p - g, dim=1)
    out = []
    for a, b in zip(bins, bins[1:]):
        m = (mag >= a) & (mag < b)
        # slope of predicted magnitude along gt direction
        proj = ((p * g).sum(1) / mag.clamp(min=1e-6))[m]
        out.append(f"[{a},{b}) epe {float(e[m].mean()):.2f} along/|gt| {float(proj.mean() / mag[m].mean()):.2f}")
    print(ck, f"all {float(e.mean()):.2f}", '; '.join(out), flush=True)
