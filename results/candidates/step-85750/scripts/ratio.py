# Diagnostic for results/candidates/step-85750/README.md; run from the repository root after crit.py made runs/soup/genval.npz.
import sys, numpy as np, torch
sys.path.insert(0, '.')
from efn_pilot.model.train import load_network
torch.set_num_threads(1)
val = dict(np.load('runs/soup/genval.npz'))
g = torch.from_numpy(val['g']); mag = torch.linalg.norm(g, dim=1)
net, _ = load_network(sys.argv[1]); net.eval(); preds = []
with torch.no_grad():
    for i in range(0, len(g), 8):
        preds.append(net(torch.from_numpy(val['x'][i:i + 8].astype(np.float32)))[-1][:, :2])
p = torch.cat(preds)
r = ((p * g).sum(1) / mag.clamp(min=1e-6) ** 2)
e = torch.linalg.norm(p - g, dim=1)
for a, b in [(2, 5), (5, 10), (10, 20), (20, 40), (40, 60), (60, 1000)]:
    m = (mag >= a) & (mag < b); rr = r[m]; ee = e[m]
    q = torch.quantile(rr[torch.randperm(len(rr))[:200000]], torch.tensor([0.1, 0.25, 0.5, 0.75, 0.9]))
    print(f"[{a},{b}) ratio quantiles 10/25/50/75/90 % {[round(float(x), 2) for x in q]}  share ratio<0.5 {float((rr < 0.5).float().mean()):.2f}  "
          f"median epe {float(ee.median()):.2f} mean {float(ee.mean()):.2f}")
H, W = g.shape[-2:]
yy, xx = torch.meshgrid(torch.arange(H), torch.arange(W), indexing='ij')
tx = xx + g[:, 0]; ty = yy + g[:, 1]
out = (tx < 0) | (tx > W - 1) | (ty < 0) | (ty > H - 1)
fail = (r < 0.5) & (mag >= 2)
print(f"out-of-frame share of all pixels {float(out.float().mean()):.3f}; of failing pixels (mag>=2, ratio<0.5) {float(out[fail].float().mean()):.3f}; "
      f"failure rate inside frame {float(fail[~out].float().mean()):.3f} vs out of frame {float(fail[out].float().mean()):.3f}")
# failures vs local image gradient (texture)
x1 = torch.from_numpy(val['x'][:, :3].astype(np.float32)).mean(1)
gx = (x1[:, :, 2:] - x1[:, :, :-2]).abs()[:, 1:-1, :]; gy = (x1[:, 2:, :] - x1[:, :-2, :]).abs()[:, :, 1:-1]
gm = torch.nn.functional.avg_pool2d((gx + gy)[:, None], 9, 1, 4)[:, 0]
flat = gm < 2.0
f2 = fail[:, 1:-1, 1:-1]; o2 = out[:, 1:-1, 1:-1]
print(f"flat (9x9 mean |grad| < 2 grey levels) share {float(flat.float().mean()):.3f}; failure rate flat {float(f2[flat].float().mean()):.3f} textured in-frame {float(f2[~flat & ~o2].float().mean()):.3f}")
# distance to a motion boundary (gt flow jump > 1 px between neighbours), via max-pool dilation
jump = ((g[:, :, :, 1:] - g[:, :, :, :-1]).abs().sum(1)[:, 1:-1, :-1] > 1.0) | ((g[:, :, 1:, :] - g[:, :, :-1, :]).abs().sum(1)[:, :-1, 1:-1] > 1.0)
jump = torch.nn.functional.pad(jump.float(), (1, 1, 1, 1))[:, :H, :W]
prev = torch.zeros_like(jump)
for d in [2, 4, 8, 16, 1000]:
    near = torch.nn.functional.max_pool2d(jump[:, None], 2 * d + 1, 1, d)[:, 0] > 0 if d < 1000 else torch.ones_like(jump, dtype=torch.bool)
    band = near & ~(prev > 0) & ~out & (mag >= 2)
    print(f"distance to motion boundary <= {d} px (band): share {float(band.float().mean()):.3f} failure rate {float(fail[band].float().mean()):.3f} mean epe {float(e[band].mean()):.2f}")
    prev = near.float()
