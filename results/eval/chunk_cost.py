"""Where 2x2 no-overlap chunks lose accuracy on dev FlyingChairs: per pair full vs 2x2 EPE (fp32), and the 2x2
excess by distance to the interior seams and by whether the gt endpoint leaves the pixel's chunk."""
import sys, numpy as np, torch
from efn_pilot.model.train import load_network
from efn_pilot.model.datasets import pairs_csv
chairs = next(d for d in pairs_csv("../shared/data/flow-dev/pairs.csv") if d.name == "FlyingChairs")
net, _ = load_network(sys.argv[1]); net.eval()
def run(a, b):
    x = torch.from_numpy(np.concatenate([a, b], -1).astype(np.float32)).permute(2, 0, 1)[None]
    with torch.no_grad(): return net(x)[-1][0, :2].permute(1, 2, 0).numpy()
rows = []
dist_bins = [0, 8, 16, 32, 64, 1000]; agg = {}
for i in range(len(chairs)):
    p = chairs[i]; a, b, g = p.img1, p.img2, p.flow; H, W = g.shape[:2]
    full = run(a, b); ch = np.zeros_like(full)
    for r in range(2):
        for c in range(2):
            ys, xs = slice(r*H//2, (r+1)*H//2), slice(c*W//2, (c+1)*W//2)
            ch[ys, xs] = run(a[ys, xs], b[ys, xs])
    ef = np.hypot(*(full - g).transpose(2, 0, 1)); ec = np.hypot(*(ch - g).transpose(2, 0, 1))
    yy, xx = np.mgrid[0:H, 0:W]
    d = np.minimum(np.abs(yy - H/2 + 0.5), np.abs(xx - W/2 + 0.5))
    ey, ex = yy + g[..., 1], xx + g[..., 0]
    cy, cx = yy >= H//2, xx >= W//2
    leaves = ((ey >= H//2) != cy) | ((ex >= W//2) != cx) | (ey < 0) | (ey >= H) | (ex < 0) | (ex >= W)
    rows.append((i, ef.mean(), ec.mean(), np.hypot(*g.transpose(2,0,1)).mean(), leaves.mean(), ec[leaves].sum()/ec.size, ef[leaves].sum()/ef.size))
    for k in range(len(dist_bins)-1):
        m = (d >= dist_bins[k]) & (d < dist_bins[k+1])
        s = agg.setdefault(k, [0, 0., 0.]); s[0] += m.sum(); s[1] += ef[m].sum(); s[2] += ec[m].sum()
print("pair  full  2x2  |gt|  leaves-chunk-frac  2x2-err-share-from-leaving(px/pixel)  full-same")
for r in rows: print("%d  %.3f  %.3f  %.1f  %.3f  %.3f  %.3f" % r)
print("mean full %.3f 2x2 %.3f" % (np.mean([r[1] for r in rows]), np.mean([r[2] for r in rows])))
print("by distance to seam px: frac  full  2x2")
tot = sum(s[0] for s in agg.values())
for k, s in agg.items(): print(f"{dist_bins[k]}-{dist_bins[k+1]}: {s[0]/tot:.3f}  {s[1]/s[0]:.3f}  {s[2]/s[0]:.3f}")
