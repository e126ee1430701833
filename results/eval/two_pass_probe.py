"""Probe: does a second pass on a warped frame 2 (residual flow) cut dev EPE? fp32 torch, full and 2x2 no-overlap.

Why: on dev FlyingChairs the network's error grows with the motion (results/eval/shift_probe.py); warping frame 2
by the first estimate leaves a small residual for a second run of the same network, at twice the inference cost.
The final flow is r + f1(x + r) (the first flow sampled where the residual points). Frame 2 is warped at full frame,
so in 2x2 mode the second pass also sees content from across the chunk seams.
Measured in session 21 (average of steps 173000-177500): results/eval/s21-two-pass-probe.txt.
usage: python results/eval/two_pass_probe.py CKPT"""
import sys, numpy as np, torch, cv2
from efn_pilot.model.train import load_network, predict_torch
from efn_pilot.model.datasets import pairs_csv
torch.set_num_threads(1)
net, _ = load_network(sys.argv[1]); net.eval()
sets = [d for d in pairs_csv("../shared/data/flow-dev/pairs.csv") if d.name in ("FlyingChairs", "Middlebury", "Yosemite")]
def chunked(a, b):
    H, W = a.shape[:2]; out = np.zeros((H, W, 2), np.float32)
    for r in range(2):
        for c in range(2):
            ys, xs = slice(r*H//2, (r+1)*H//2), slice(c*W//2, (c+1)*W//2)
            out[ys, xs] = predict_torch(net, np.ascontiguousarray(a[ys, xs]), np.ascontiguousarray(b[ys, xs]))
    return out
def full(a, b): return predict_torch(net, a, b)
def warp(img, f):
    H, W = f.shape[:2]; yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    return cv2.remap(img, xx + f[..., 0], yy + f[..., 1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
def twopass(fn, a, b, smooth=0):
    f1 = fn(a, b)
    if smooth: f1 = cv2.GaussianBlur(f1, (0, 0), smooth)
    r = fn(a, warp(b, f1))
    return r + warp(f1, r)
for ds in sets:
    res = {}
    for i in range(len(ds)):
        p = ds[i]; g = p.flow; ok = np.isfinite(g).all(-1); g = np.nan_to_num(g)
        for name, fn in (("full", full), ("2x2", chunked)):
            for k, f in ((name, fn(p.img1, p.img2)), (name + "-2pass", twopass(fn, p.img1, p.img2))):
                res.setdefault(k, []).append(np.hypot(*(f - g).transpose(2, 0, 1))[ok].mean())
    print(ds.name, {k: round(float(np.mean(v)), 3) for k, v in res.items()}, flush=True)
    if ds.name == "FlyingChairs": print("  per pair 2x2 / 2x2-2pass", [f"{a:.2f}/{b:.2f}" for a, b in zip(res["2x2"], res["2x2-2pass"])])
