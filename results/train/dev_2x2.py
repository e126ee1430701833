"""fp32 dev EPE, full frame / 2x2 no-overlap chunks (the bar's layout), of torch checkpoints (rounded trunk, as the
trainer evaluates): python results/train/dev_2x2.py CKPT...  (PAIRS=1: FlyingChairs 2x2 EPE per pair too)"""
import os
import sys
import numpy as np
import torch
from pathlib import Path
from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.model.train import load_network, _dev_rows, _load_dev_pair, predict_torch
torch.set_num_threads(2)
csv = Path("../shared/data/flow-dev/pairs.csv")
rows = [r for _, r in _dev_rows(csv, None) if r["dataset"] in ("FlyingChairs", "Middlebury", "Yosemite")]
pairs = [(r["dataset"], *_load_dev_pair(csv.parent, r)) for r in rows]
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
        print(" ".join(f"{x:.2f}" for x in res["FlyingChairs"]["2x2"]))
    print(p, blob.get("step"), " ".join(f"{ds} {np.mean(v['full']):.3f}/{np.mean(v['2x2']):.3f}" for ds, v in res.items()), flush=True)
