"""How precise could a readout of the fine volume be? On shift_probe's translations: inner median EPE of its hard
argmax (4 px grid) and of a per-axis parabola through the peak and its two neighbours (sub-cell), against the 1/4
head. usage: python results/eval/fine_oracle.py CKPT (a checkpoint with cost_fine_radius > 0)"""
import sys
import numpy as np, torch
sys.path.insert(0, "results/eval")
import shift_probe as sp
from efn_pilot.model.train import load_network
torch.set_num_threads(1)
net, blob = load_network(sys.argv[1]); net.eval()
R = net.spec.cost_fine_radius; n = 2 * R + 1
cs = sp.cases()
print(sys.argv[1], blob["step"])
for mag in (10, 20, 25, 30):
    e1, eh, ep = [], [], []
    for m, a, b, dx, dy in [c for c in cs if c[0] == mag]:
        x = torch.from_numpy(np.concatenate([a, b], 2).transpose(2, 0, 1)[None].astype(np.float32))
        with torch.no_grad():
            outs, cost, cf = net.forward_with_costs(x)
        v = cf[0].numpy().reshape(n, n, *cf.shape[-2:])  # [dy, dx, y, x]
        flat = v.reshape(n * n, -1)
        k = flat.argmax(0); iy, ix = k // n, k % n
        cols = np.arange(flat.shape[1])
        def at(jy, jx):
            jy = np.clip(jy, 0, n - 1); jx = np.clip(jx, 0, n - 1)
            return flat[jy * n + jx, cols]
        c0 = at(iy, ix)
        def sub(cm, cp):
            den = cm - 2 * c0 + cp
            return np.where(den < -1e-6, 0.5 * (cm - cp) / np.where(den < -1e-6, den, -1), 0.0).clip(-0.5, 0.5)
        ox = sub(at(iy, ix - 1), at(iy, ix + 1)); oy = sub(at(iy - 1, ix), at(iy + 1, ix))
        hx, hy = (ix - R) * 4.0, (iy - R) * 4.0
        px, py = hx + 4 * ox, hy + 4 * oy
        h, w = cf.shape[-2:]
        bd = int(max(24, mag) / 4)
        inner = lambda f: f.reshape(h, w)[bd:-bd, bd:-bd]
        eh.append(np.median(inner(np.hypot(hx - dx, hy - dy))))
        ep.append(np.median(inner(np.hypot(px - dx, py - dy))))
        f = outs[0][0, :2].numpy()
        e1.append(np.median(np.hypot(f[0] - dx, f[1] - dy)[bd:-bd, bd:-bd]))
    print(f"  {mag:2d} px: 1/4 head {np.mean(e1):.2f}  fine hard argmax {np.mean(eh):.2f}  parabola {np.mean(ep):.2f}")
