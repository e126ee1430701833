"""fp32 dev EPE of torch checkpoints, 2x2 no-overlap chunks (the bar's layout) without and with per-chunk
pre-alignment (efn_pilot/prealign.py, the daemon's defaults): python results/train/dev_2x2_align.py CKPT...
(CSV=runs/heldout/pairs.csv DATASETS=MiddleburyStereo: the held-out real stereo pairs of efn-pilot eval
--fetch-heldout). Why: to compare checkpoints of a run that trains on pre-aligned pairs (prealign_fraction) with
the main run's, on the layout the daemon would run them in."""
import os
import sys
from pathlib import Path

import numpy as np
import torch

from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.model.datasets import pairs_csv
from efn_pilot.model.train import load_network
from efn_pilot.prealign import PreAlignment, ShiftEstimator

torch.set_num_threads(int(os.environ.get("THREADS", "2")))
csv = Path(os.environ.get("CSV", "../shared/data/flow-dev/pairs.csv"))
sets = os.environ.get("DATASETS", "FlyingChairs,Middlebury,Yosemite").split(",")
pairs = []
for d in pairs_csv(csv):
    if d.name in sets:
        for i in range(len(d)):
            s = d[i]
            pairs.append((d.name, s.img1, s.img2, np.where(s.valid[..., None], s.flow, np.nan).astype(np.float32)))
aligner = ShiftEstimator(PreAlignment())
for p in sys.argv[1:]:
    net, blob = load_network(p); net.eval()
    res: dict = {}
    for ds, a, b, gt in pairs:
        ok = np.isfinite(gt).all(-1); g = np.nan_to_num(gt)
        ck = Chunker(ChunkLayout(2, 2, 0), *a.shape[:2])
        shifts = aligner.shifts(a, b, ck.windows, ck.max_shift_px)
        for k in ("2x2", "2x2+align"):
            batch = np.empty(ck.batch_shape, np.uint8)
            if k == "2x2":
                ck.split_into(a, b, batch)
            else:
                ck.split_shifted_into(a, b, shifts, batch)
            x = torch.from_numpy(batch.astype(np.float32).transpose(0, 3, 1, 2).copy())
            with torch.no_grad():
                o = net(x)[-1][:, :2].permute(0, 2, 3, 1).numpy()
            fl, _ = ck.stitch(o, None)
            if k != "2x2":
                fl = fl + ck.shift_field(shifts)
            res.setdefault(ds, {}).setdefault(k, []).append(float(np.linalg.norm(fl - g, axis=-1)[ok].mean()))
    print(p, blob.get("step"), " ".join(f"{ds} {np.mean(v['2x2']):.3f}/{np.mean(v['2x2+align']):.3f}"
                                        for ds, v in res.items()), flush=True)
