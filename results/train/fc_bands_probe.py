"""Where dev FlyingChairs' error sits: per pair, pixels by true speed band, EPE there, and how much of the motion
the prediction carries.

Why: the mean EPE over 9 pairs says nothing about which motions the network misses. Per band (0-10, 10-40,
40+ px) this prints the pixel share, the mean true speed, the network's and DIS medium's EPE, the median of the
predicted motion projected on the true direction over its length ("along": 1 = full motion, 0 = none), and the
band's contribution to the pair's mean EPE.

Usage, from the repository root (fp32 full frame, 1 thread; ~20 s per checkpoint):
    python results/train/fc_bands_probe.py --report OUT.json CHECKPOINT
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import cv2
import numpy as np
import torch

from efn_pilot.flow import read_flo
from efn_pilot.model.train import load_network, predict_torch

BANDS_PX = ((0.0, 10.0), (10.0, 40.0), (40.0, float("inf")))


def band_rows(pred: np.ndarray, gt: np.ndarray, dis: np.ndarray) -> dict:
    """{band name: numbers} of one pair; bands with no pixels are left out."""
    speed = np.linalg.norm(gt, axis=-1)
    e_net, e_dis = np.linalg.norm(pred - gt, axis=-1), np.linalg.norm(dis - gt, axis=-1)
    out = {}
    for lo, hi in BANDS_PX:
        k = (speed >= lo) & (speed < hi)
        if not k.any():
            continue
        along = (pred[k] * gt[k]).sum(-1) / np.maximum(speed[k], 1e-6) ** 2
        out[f"s{lo:g}-{hi:g}" if np.isfinite(hi) else f"s{lo:g}+"] = {
            "share": float(k.mean()), "mean_speed_px": float(speed[k].mean()),
            "epe_px": float(e_net[k].mean()), "dis_medium_epe_px": float(e_dis[k].mean()),
            "along_median": float(np.median(along)), "contribution_px": float(e_net[k].sum() / e_net.size)}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--pairs", default="../shared/data/flow-dev/pairs.csv")
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    net, blob = load_network(a.checkpoint)
    net.eval()
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    root = Path(a.pairs).parent
    report: dict = {"checkpoint": f"step-{blob.get('step')} ({blob.get('samples')} samples)", "pairs": {}}
    with open(a.pairs, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["dataset"] == "FlyingChairs"]
    for r in rows:
        im1, im2 = cv2.imread(str(root / r["img1"])), cv2.imread(str(root / r["img2"]))
        gt = read_flo(root / r["flow"])
        pred = predict_torch(net, im1, im2)
        d = dis.calc(cv2.cvtColor(im1, cv2.COLOR_BGR2GRAY), cv2.cvtColor(im2, cv2.COLOR_BGR2GRAY), None)
        report["pairs"][r["id"]] = {"epe_px": float(np.linalg.norm(pred - gt, axis=-1).mean()),
                                    "dis_medium_epe_px": float(np.linalg.norm(d - gt, axis=-1).mean()),
                                    "bands": band_rows(pred, gt, d)}
    names = [n for lo, hi in BANDS_PX for n in ([f"s{lo:g}-{hi:g}"] if np.isfinite(hi) else [f"s{lo:g}+"])]
    report["contribution_to_mean_px"] = {n: float(np.mean([p["bands"].get(n, {}).get("contribution_px", 0.0)
                                                           for p in report["pairs"].values()])) for n in names}
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    for pid, p in report["pairs"].items():
        print(f"{pid:<9} EPE {p['epe_px']:5.2f} (DIS {p['dis_medium_epe_px']:5.2f}) " + " ".join(
            f"| {n}: {b['share'] * 100:4.1f}% {b['mean_speed_px']:5.1f} px, EPE {b['epe_px']:5.2f} "
            f"(DIS {b['dis_medium_epe_px']:5.2f}), along {b['along_median']:.2f}" for n, b in p["bands"].items()))
    print("contribution to the mean EPE, px: " + ", ".join(f"{n} {v:.2f}"
                                                          for n, v in report["contribution_to_mean_px"].items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
