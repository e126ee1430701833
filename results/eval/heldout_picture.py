"""Picture of the held-out stereo pairs: frame 1, ground truth, the int8 network (2x2, no overlap) and DIS medium.

Usage: python results/eval/heldout_picture.py [MODELS_DIR ...] --out results/eval/heldout-stereo.jpg
(after `efn-pilot eval --fetch-heldout runs/heldout`). One row per pair, one flow column per model dir; every
flow of a row uses the same colour scale (the ground truth's largest motion), unknown ground truth in black, and
each panel carries its EPE over the known pixels.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np

from efn_pilot.evaluate import EvalConfig, _Runner
from efn_pilot.flow import endpoint_error, flow_to_colour
from efn_pilot.model.datasets import detect_datasets

PANEL_W = 300


def _panel(img: np.ndarray, text: str) -> np.ndarray:
    h = int(round(img.shape[0] * PANEL_W / img.shape[1]))
    out = cv2.resize(img, (PANEL_W, h), interpolation=cv2.INTER_AREA)
    cv2.putText(out, text, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 3, cv2.LINE_AA)
    cv2.putText(out, text, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("models", nargs="*", type=Path, default=[Path("models")])
    ap.add_argument("--data", type=Path, default=Path("runs/heldout"))
    ap.add_argument("--labels", default=None, help="comma-separated column labels for the model dirs")
    ap.add_argument("--out", type=Path, default=Path("results/eval/heldout-stereo.jpg"))
    a = ap.parse_args()
    labels = a.labels.split(",") if a.labels else [str(m) for m in a.models]
    backends: dict = {}
    runners = [(lab, _Runner(EvalConfig(lab, "onnx", str(m / "edgeflownet-int8.onnx"), "2x2", 0), backends, 2))
               for lab, m in zip(labels, a.models)]
    runners.append(("DIS medium", _Runner(EvalConfig("dis-medium", "dis", "medium"), backends, 2)))
    rows = []
    (ds,) = detect_datasets(a.data / "pairs.csv")
    for s in ds.samples:
        pair = s.load()
        vmax = float(np.abs(pair.flow[pair.valid]).max())
        gt = flow_to_colour(pair.flow, vmax)
        gt[~pair.valid] = 0
        panels = [_panel(pair.img1, s.id), _panel(gt, f"ground truth, up to {vmax:.0f} px")]
        for lab, r in runners:
            flow = r(pair.img1, pair.img2)
            panels.append(_panel(flow_to_colour(flow, vmax), f"{lab}: EPE {endpoint_error(flow, pair.flow, pair.valid):.2f}"))
        rows.append(np.concatenate(panels, 1))
    width = max(r.shape[1] for r in rows)
    sheet = np.concatenate([np.pad(r, ((0, 4), (0, width - r.shape[1]), (0, 0))) for r in rows], 0)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(a.out), sheet, [cv2.IMWRITE_JPEG_QUALITY, 85])
    print(f"wrote {a.out} ({sheet.shape[1]}x{sheet.shape[0]})")


if __name__ == "__main__":
    main()
