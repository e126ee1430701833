"""fp32 dev EPE, full frame / 2x2 no-overlap chunks (the bar's layout), of torch checkpoints (rounded trunk, as the
trainer evaluates): python results/train/dev_2x2.py CKPT...  (PAIRS=1: FlyingChairs 2x2 EPE per pair too;
CSV=runs/heldout/pairs.csv DATASETS=MiddleburyStereo: the held-out real stereo pairs of efn-pilot eval --fetch-heldout)"""
import os
import sys
import numpy as np
import torch
from pathlib import Path
from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.model.datasets import pairs_csv
from efn_pilot.model.train import load_network, predict_torch
torch.set_num_threads(2)
csv = Path(os.environ.get("CSV", "../shared/data/flow-dev/pairs.csv"))
sets = os.environ.get("DATASETS", "FlyingChairs,Middlebury,Yosemite").split(",")
pairs = []
for d in pairs_csv(csv):
    if d.name in sets:
        for i in range(len(d)):
            s = d[i]  # ground truth of any format (flo, pfm, KITTI png); unknown pixels NaN, as the scoring expects
            pairs.append((d.name, s.img1, s.img2, np.where(s.valid[..., None], s.flow, np.nan).astype(np.float32)))
for p in sys.argv[1:]:
    net, blob = load_network(p); net.eval()
    res = {}
    for ds, a, b, gt in pairs:
        ok = np.isfinite(gt).all(-1); g = np.nan_to_num(gt)
        full = predict_torch(net, a, b)
        ck = Chunker(ChunkLayout(2, 2, 0), *a.shape[:2])
        x = torch.from_numpy(ck.split(a, b).astype(np.float32).transpose(0, 3, 1, 2).copy())
        with torch.no_grad():
            o = net(x)[-1][:, :2].permute(0, 2, 3, 1).numpy()
        fl, _ = ck.stitch(o, None)
        for k, f in (("full", full), ("2x2", fl)):
            res.setdefault(ds, {}).setdefault(k, []).append(float(np.linalg.norm(f - g, axis=-1)[ok].mean()))
    if os.environ.get("PAIRS"):
        print(" ".join(f"{x:.2f}" for x in res[sets[0]]["2x2"]))
    print(p, blob.get("step"), " ".join(f"{ds} {np.mean(v['full']):.3f}/{np.mean(v['2x2']):.3f}" for ds, v in res.items()), flush=True)
