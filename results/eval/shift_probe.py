"""EPE of pure translations of sharp real frames, by shift magnitude: fp32 network (full frame, 192x256 crops, the
training crop and the 2x2 chunk of a 384x512 frame) beside OpenCV DIS medium.

Why: dev FlyingChairs pairs 4 and 5 move their whole (photographic) background 24-27 px, and the network's error
on those backgrounds (median 2.5 px) was about twice DIS's; a translation of a real frame has an exact label and no
occlusion, so this separates "cannot match far" from "objects and occlusions are hard".
Frames: first frames of dev FlyingChairs pairs 2, 4, 5 and Middlebury pair 0 (never trained on); 3 random crops and
directions per frame and shift, seed 0; the error of pixels whose match lies outside the crop counts in "mean" and
not in "inner median" (pixels at least max(24, shift) px from the border).
usage: python results/eval/shift_probe.py CKPT [CKPT...]
"""
import sys

import cv2
import numpy as np
import torch

from efn_pilot.backends.dis_backend import DisBackend
from efn_pilot.model.datasets import pairs_csv
from efn_pilot.model.train import load_network, predict_torch

SHIFTS_PX = (2, 5, 10, 15, 20, 25, 30, 40, 50)
CROP_HW = (192, 256)


def cases() -> list[tuple[int, np.ndarray, np.ndarray, float, float]]:
    """(shift px, crop of frame 1, crop of frame 2, dx, dy) with frame2(x + d) = frame1(x)."""
    ds = {d.name: d for d in pairs_csv("../shared/data/flow-dev/pairs.csv")}
    imgs = [ds["FlyingChairs"][i].img1 for i in (4, 5, 2)] + [ds["Middlebury"][0].img1]
    rng = np.random.default_rng(0)
    out = []
    ch, cw = CROP_HW
    for mag in SHIFTS_PX:
        for img in imgs:
            h, w = img.shape[:2]
            for _ in range(3):
                ang = rng.uniform(0, 2 * np.pi)
                dx, dy = mag * np.cos(ang), mag * np.sin(ang)
                y0, x0 = rng.integers(0, h - ch + 1), rng.integers(0, w - cw + 1)
                moved = cv2.warpAffine(img, np.float32([[1, 0, dx], [0, 1, dy]]), (w, h), flags=cv2.INTER_LINEAR,
                                       borderMode=cv2.BORDER_REFLECT)
                out.append((mag, np.ascontiguousarray(img[y0:y0 + ch, x0:x0 + cw]),
                            np.ascontiguousarray(moved[y0:y0 + ch, x0:x0 + cw]), dx, dy))
    return out


def score(flow_fn, all_cases) -> dict[int, tuple[float, float]]:
    """shift px -> (mean EPE px, mean of the per-case inner median EPE px)."""
    per: dict[int, list[tuple[float, float]]] = {}
    for mag, a, b, dx, dy in all_cases:
        f = flow_fn(a, b)
        e = np.hypot(f[..., 0] - dx, f[..., 1] - dy)
        m = max(24, mag)
        per.setdefault(mag, []).append((float(e.mean()), float(np.median(e[m:-m, m:-m]))))
    return {k: tuple(np.mean(v, axis=0)) for k, v in per.items()}


def main() -> None:
    torch.set_num_threads(1)
    all_cases = cases()
    dis = DisBackend("medium")
    grey = lambda im: cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)  # noqa: E731
    rows = {"DIS medium": score(lambda a, b: dis.flow_grey(grey(a), grey(b)), all_cases)}
    for path in sys.argv[1:]:
        net, blob = load_network(path)
        net.eval()
        rows[f"{path} (step {blob.get('step')})"] = score(lambda a, b: predict_torch(net, a, b), all_cases)
    print("EPE px of a pure translation (mean / inner median), 12 crops per shift")
    print(f"{'shift px':>10s} " + " ".join(f"{k:>11d}" for k in SHIFTS_PX))
    for name, r in rows.items():
        print(name)
        print(f"{'':>10s} " + " ".join(f"{r[k][0]:5.2f}/{r[k][1]:5.2f}" for k in SHIFTS_PX))


if __name__ == "__main__":
    main()
