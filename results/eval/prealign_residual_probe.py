"""Dev diagnostic (session 39): in the worst FlyingChairs chunks with perception.prealign, EPE and the median share of the motion kept, by speed relative to the applied shift. Usage: python results/eval/prealign_residual_probe.py"""
import sys, numpy as np
from pathlib import Path
from efn_pilot.backends import make_backend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator
from efn_pilot.prealign import PreAlignment
from efn_pilot.model.datasets import detect_datasets
be = make_backend("onnx", "models/edgeflownet-int8.onnx", 2)
al = FlowEstimator(be, ChunkLayout.parse("2x2", 0), None, prealign=PreAlignment())
ds = [d for d in detect_datasets(Path("../shared/data/flow-dev")) if d.name == "FlyingChairs"][0]
for pid, ci in [("chairs_5", 3), ("chairs_5", 1), ("chairs_0", 0), ("chairs_0", 2), ("chairs_2", 0), ("chairs_7", 0), ("chairs_6", 0)]:
    s = [x for x in ds.samples if x.id == pid][0]; p = s.load()
    f, _ = al.estimate(p.img1, p.img2)
    h, w = p.flow.shape[:2]
    ys = slice(0, h//2) if ci < 2 else slice(h//2, h); xs = slice(0, w//2) if ci % 2 == 0 else slice(w//2, w)
    c = al._shift_estimator.last[ci]
    sh = np.array([round(c.dx_px), round(c.dy_px)]) if c.applied else np.zeros(2)
    g = p.flow[ys, xs].reshape(-1, 2); pr = f[ys, xs].reshape(-1, 2)
    rel = np.linalg.norm(g - sh, axis=1); err = np.linalg.norm(pr - g, axis=1)
    print(pid, ci, "shift", sh, "chunk epe %.2f" % err.mean())
    for lo, hi in [(0, 5), (5, 10), (10, 20), (20, 40), (40, 80), (80, 1e9)]:
        m = (rel >= lo) & (rel < hi)
        if m.any():
            along = ((pr[m] - sh) * (g[m] - sh)).sum(1) / np.maximum((rel[m]) ** 2, 1e-6)
            print(f"   rel {lo}-{hi}: share {m.mean():.3f} epe {err[m].mean():.2f} contrib {err[m].sum()/len(err):.2f} along {np.median(along):.2f}")
