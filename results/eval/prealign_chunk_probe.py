"""Dev diagnostic (session 39): per FlyingChairs pair, int8 2x2+0 without and with perception.prealign, each chunk's measured shift, gate statistics and EPE, and a per-chunk ground-truth chooser between the two. Usage: python results/eval/prealign_chunk_probe.py"""
import sys
import numpy as np
from pathlib import Path
from efn_pilot.backends import make_backend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator
from efn_pilot.prealign import PreAlignment
from efn_pilot.model.datasets import detect_datasets
from efn_pilot.flow import endpoint_error

be = make_backend("onnx", "models/edgeflownet-int8.onnx", 2)
lay = ChunkLayout.parse("2x2", 0)
plain = FlowEstimator(be, lay, None)
al = FlowEstimator(be, lay, None, prealign=PreAlignment())
ds = [d for d in detect_datasets(Path("../shared/data/flow-dev")) if d.name == "FlyingChairs"][0]
tot = [0, 0, 0]
for s in ds.samples:
    p = s.load()
    f0, _ = plain.estimate(p.img1, p.img2)
    f1, _ = al.estimate(p.img1, p.img2)
    e0, e1 = endpoint_error(f0, p.flow, p.valid), endpoint_error(f1, p.flow, p.valid)
    h, w = p.flow.shape[:2]
    sh = al._shift_estimator.last
    best = np.zeros((h, w))
    per = []
    for i, (ys, xs) in enumerate([(slice(0, h//2), slice(0, w//2)), (slice(0, h//2), slice(w//2, w)),
                                  (slice(h//2, h), slice(0, w//2)), (slice(h//2, h), slice(w//2, w))]):
        a = np.linalg.norm(f0[ys, xs] - p.flow[ys, xs], axis=2).mean()
        b = np.linalg.norm(f1[ys, xs] - p.flow[ys, xs], axis=2).mean()
        gt = p.flow[ys, xs]; med = np.median(gt.reshape(-1, 2), 0)
        c = sh[i] if i < len(sh) else None
        per.append(f"  c{i} gtmed ({med[0]:.1f},{med[1]:.1f}) sh ({c.dx_px:.1f},{c.dy_px:.1f}) r {c.response:.2f} "
                   f"ratio {c.sad_shift/max(c.sad_zero,1e-6):.2f} app {int(c.applied)} epe {a:.2f}->{b:.2f}")
        best[ys, xs] = min(a, b)
    tot[0] += e0; tot[1] += e1; tot[2] += best.mean()
    print(f"{s.id} {h}x{w} plain {e0:.3f} align {e1:.3f} chunk-oracle {best.mean():.3f}")
    print("\n".join(per))
n = len(ds.samples)
print(f"mean plain {tot[0]/n:.3f} align {tot[1]/n:.3f} oracle {tot[2]/n:.3f}")
