"""Where the 2x2 chunk penalty on dev FlyingChairs sits (fp32, 1 thread): EPE full frame vs 2x2 for pixels whose
true match lies in another chunk ("leave") and the rest. usage: python results/train/chunk_border_probe.py CKPT"""
import sys, numpy as np, torch
from pathlib import Path
from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.model.datasets import pairs_csv
from efn_pilot.model.train import load_network, predict_torch
torch.set_num_threads(1)
net, blob = load_network(sys.argv[1]); net.eval()
agg = {}
for d in pairs_csv(Path("../shared/data/flow-dev/pairs.csv")):
    if d.name != "FlyingChairs": continue
    for i in range(len(d)):
        s = d[i]; a, b = s.img1, s.img2; g = s.flow; ok = s.valid
        H, W = a.shape[:2]
        full = predict_torch(net, a, b)
        ck = Chunker(ChunkLayout(2, 2, 0), H, W)
        x = torch.from_numpy(ck.split(a, b).astype(np.float32).transpose(0, 3, 1, 2).copy())
        with torch.no_grad(): o = net(x)[-1][:, :2].permute(0, 2, 3, 1).numpy()
        fl, _ = ck.stitch(o, None)
        yy, xx = np.mgrid[0:H, 0:W]
        tx, ty = xx + g[..., 0], yy + g[..., 1]
        cx, cy = xx >= W // 2, yy >= H // 2
        leave = ((tx >= W // 2) != cx) | ((ty >= H // 2) != cy)
        inside = (tx >= 0) & (tx < W) & (ty >= 0) & (ty < H)
        leave &= inside
        mag = np.linalg.norm(g, axis=-1)
        ef = np.linalg.norm(full - g, axis=-1); e2 = np.linalg.norm(fl - g, axis=-1)
        n = ok.sum()
        for name, m in (("leave", leave & ok), ("stay", ~leave & ok)):
            r = agg.setdefault(name, [0, 0.0, 0.0])
            r[0] += m.sum(); r[1] += ef[m].sum(); r[2] += e2[m].sum()
        print(f"pair {i}: full {ef[ok].mean():.2f} 2x2 {e2[ok].mean():.2f} leave {100*leave[ok].mean():.1f}% "
              f"contrib full {ef[leave&ok].sum()/n:.2f} 2x2 {e2[leave&ok].sum()/n:.2f} median mag {np.median(mag):.1f}")
tot = sum(r[0] for r in agg.values())
for k, (c, sf, s2) in agg.items():
    print(f"{k}: {100*c/tot:.1f}% of px, EPE full {sf/c:.2f} 2x2 {s2/c:.2f}, share of mean full {sf/tot:.3f} 2x2 {s2/tot:.3f}")
