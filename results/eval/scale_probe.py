"""Per-scale error of pure translations (results/eval/shift_probe.py's cases): the 1/4, 1/2 and full-resolution
outputs of the fp32 network, inner median EPE px. usage: python runs/s46/scale_probe.py CKPT"""
import sys
import numpy as np, torch
sys.path.insert(0, "results/eval")
import shift_probe as sp
from efn_pilot.model.train import load_network
torch.set_num_threads(1)
net, blob = load_network(sys.argv[1]); net.eval()
cs = sp.cases()
print(sys.argv[1], blob["step"])
for mag in (10, 20, 25, 30):
    errs = [[], [], []]
    for m, a, b, dx, dy in [c for c in cs if c[0] == mag]:
        x = torch.from_numpy(np.concatenate([a, b], 2).transpose(2, 0, 1)[None].astype(np.float32))
        with torch.no_grad():
            outs = net(x)
        for k, o in enumerate(outs):
            f = o[0, :2].numpy()
            s = f.shape[1] / a.shape[0]
            bd = int(max(24, mag) * s)
            e = np.hypot(f[0] - dx, f[1] - dy)[bd:-bd, bd:-bd]
            errs[k].append(np.median(e))
    print(f"  {mag:2d} px: median EPE 1/4 {np.mean(errs[0]):.2f}  1/2 {np.mean(errs[1]):.2f}  full {np.mean(errs[2]):.2f}")
