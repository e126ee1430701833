"""How good the video-pair teacher's labels are: DIS (medium preset, and the finer TeacherParams setting) on
flow-dev, EPE over all pixels and over the pixels its forward-backward check keeps, and the share kept.

Why: the real video pairs of the training mix (efn_pilot/model/video_pairs.py) are labelled by that teacher;
the network can learn from them only what the labels get right, so their error where they are kept bounds it.

Usage, from the repository root (1 OpenCV thread, ~2 min):
    python results/train/teacher_probe.py --data ../shared/data/flow-dev --report results/train/video-teacher.json
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import cv2
import numpy as np

from efn_pilot.flow import read_flo
from efn_pilot.model.video_pairs import TeacherParams, forward_backward_valid, make_teacher


def medium_teacher() -> "cv2.DISOpticalFlow":
    return cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="../shared/data/flow-dev")
    ap.add_argument("--report", required=True)
    a = ap.parse_args()
    cv2.setNumThreads(1)
    root = Path(a.data)
    rows = [r for r in csv.DictReader(open(root / "pairs.csv")) if r["flow_format"] == "flo"]
    p = TeacherParams()
    out: dict = {"command": f"python results/train/teacher_probe.py --data {a.data} --report {a.report}",
                 "fb_check": {"abs_px": p.fb_abs_px, "rel": p.fb_rel}, "teachers": {}}
    for name, make in (("dis-medium", medium_teacher), ("teacher (TeacherParams)", make_teacher)):
        dis = make()
        per: dict[str, list[tuple[float, float, float]]] = {}
        for r in rows:
            img1 = cv2.cvtColor(cv2.imread(str(root / r["img1"])), cv2.COLOR_BGR2GRAY)
            img2 = cv2.cvtColor(cv2.imread(str(root / r["img2"])), cv2.COLOR_BGR2GRAY)
            gt = read_flo(str(root / r["flow"]))
            known = np.isfinite(gt).all(-1) & (np.abs(gt) < 1e9).all(-1)
            fwd, bwd = dis.calc(img1, img2, None), dis.calc(img2, img1, None)
            kept = forward_backward_valid(fwd, bwd, p.fb_abs_px, p.fb_rel) & known
            err = np.linalg.norm(fwd - np.where(known[..., None], gt, 0), axis=-1)
            per.setdefault(r["dataset"], []).append((float(err[known].mean()), float(err[kept].mean()),
                                                     float(kept.sum() / max(known.sum(), 1))))
        out["teachers"][name] = {ds: {"pairs": len(v), "epe_all_px": round(float(np.mean([x[0] for x in v])), 3),
                                      "epe_kept_px": round(float(np.mean([x[1] for x in v])), 3),
                                      "kept_share": round(float(np.mean([x[2] for x in v])), 3)}
                                 for ds, v in per.items()}
        for ds, s in out["teachers"][name].items():
            print(f"{name:24s} {ds:12s} EPE all {s['epe_all_px']:.3f}  kept {s['epe_kept_px']:.3f}  "
                  f"kept share {s['kept_share']:.2f}")
    Path(a.report).write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
