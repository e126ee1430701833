"""How hard the paper's loss pulls on each pixel's flow, by ground-truth speed, on the dev pairs.

Why: the uncertainty term |F - G| / sigma of the loss (reference section 2) weights the flow gradient by
1 + 1/sigma in all, so pixels the network is already sure of pull harder than the fast ones it gets wrong.
This measures that weight (full-resolution scale, fp32, full frame) and the per-component error beside it.

    python results/train/unc_weight_probe.py CHECKPOINT OUT.json [DATASET ...]
"""
from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import cv2
import numpy as np
import torch

from efn_pilot.flow import read_flo
from efn_pilot.model.train import load_network, pad16

DEV = Path("../shared/data/flow-dev")
BANDS_PX = ((0.0, 10.0), (10.0, 40.0), (40.0, float("inf")))


def probe(checkpoint: str, datasets: list[str]) -> dict:
    net, meta = load_network(checkpoint)
    net.eval()
    rows = [r for r in csv.DictReader(open(DEV / "pairs.csv")) if r["dataset"] in datasets]
    out: dict = {"checkpoint_step": meta.get("step"), "datasets": {}}
    for ds in datasets:
        weights: dict = {b: [] for b in BANDS_PX}
        errors: dict = {b: [] for b in BANDS_PX}
        for r in (r for r in rows if r["dataset"] == ds):
            a, b = cv2.imread(str(DEV / r["img1"])), cv2.imread(str(DEV / r["img2"]))
            gt = read_flo(DEV / r["flow"])
            x = torch.from_numpy(np.concatenate([a, b], 2).transpose(2, 0, 1)[None].astype(np.float32))
            x, (h, w) = pad16(x)
            with torch.no_grad():
                o = net(x)[-1][0, :, :h, :w].numpy()
            sigma = np.log1p(np.exp(o[2:] + 1e-3))  # softplus, as in the loss
            weight = (1 + 1 / sigma).mean(0)
            err = np.abs(o[:2] - gt.transpose(2, 0, 1)).mean(0)
            speed = np.linalg.norm(gt, axis=-1)
            for lo, hi in BANDS_PX:
                m = (speed >= lo) & (speed < hi) & np.isfinite(err)
                weights[(lo, hi)].append(weight[m])
                errors[(lo, hi)].append(err[m])
        bands = {}
        for lo, hi in BANDS_PX:
            wv, ev = np.concatenate(weights[(lo, hi)]), np.concatenate(errors[(lo, hi)])
            if wv.size:
                bands[f"s{lo:g}-{hi:g}"] = {"pixels": int(wv.size), "flow_weight_median": float(np.median(wv)),
                                            "abs_error_per_component_px": float(ev.mean())}
        out["datasets"][ds] = bands
    return out


if __name__ == "__main__":
    res = probe(sys.argv[1], sys.argv[3:] or ["FlyingChairs", "Middlebury"])
    Path(sys.argv[2]).write_text(json.dumps(res, indent=1))
    print(json.dumps(res, indent=1))
