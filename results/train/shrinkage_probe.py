"""Does the network under-estimate flow? Regression slope of predicted on true flow, per component, by domain.

Why: dev Middlebury stays at 2.3-2.6 px EPE against DIS medium's 0.95 while the network beats DIS on its own
generated pairs. An EPE says how far off the flow is, not in which way; the slope of pred = a * gt + b over the
slow pixels (under 8 px, most of Middlebury and all of Yosemite) tells a network that shrinks real-image flow
(a < 1) apart from one that is merely noisy (a ~ 1). Domains: flow-dev Middlebury (4 real pairs), Yosemite (1
rendered pair, the ground below the top 30% of rows), and 24 held-out rendered 3D parallax pairs (seed 999, the
simulator's scenes). DIS medium is measured beside the checkpoints.

Usage, from the repository root (fp32 full frame, 1 thread; ~40 s per checkpoint):
    python results/train/shrinkage_probe.py --report OUT.json CHECKPOINT [CHECKPOINT ...]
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
from efn_pilot.model.parallax_cache import _render_shard
from efn_pilot.model.train import load_network, predict_torch

SLOW_PX = 8.0


def domains(data: Path, n_parallax: int) -> dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]]:
    """{domain: [(img1, img2, gt flow, mask of slow known pixels)]}."""
    out: dict[str, list] = {"Middlebury": [], "Yosemite": [], "parallax": []}
    with open(data / "pairs.csv") as f:
        for r in csv.DictReader(f):
            if r["dataset"] not in ("Middlebury", "Yosemite"):
                continue
            a, b = cv2.imread(str(data / r["img1"])), cv2.imread(str(data / r["img2"]))
            g = read_flo(data / r["flow"])
            known = np.isfinite(g).all(-1) & (np.abs(g) < 1e9).all(-1)
            g = np.where(known[..., None], g, 0.0).astype(np.float32)
            m = known & (np.linalg.norm(g, axis=-1) < SLOW_PX)
            if r["dataset"] == "Yosemite":
                m[: int(0.3 * m.shape[0])] = False  # the sky: cloud motion, no texture to match
            out[r["dataset"]].append((a, b, g, m))
    sh = _render_shard(999, 0, n_parallax, 176, 240, 24, 512, lambda: None)
    for i in range(n_parallax):
        g = sh["flow"][i].astype(np.float32)
        out["parallax"].append((sh["img1"][i], sh["img2"][i], g, sh["valid"][i] & (np.linalg.norm(g, axis=-1) < SLOW_PX)))
    return out


def slopes(preds: list[np.ndarray], items: list) -> dict[str, float]:
    """Least-squares slope and offset of pred on gt per component over the masked pixels, and their EPE."""
    gt = np.concatenate([g[m] for _, _, g, m in items])
    pr = np.concatenate([p[m] for p, (_, _, _, m) in zip(preds, items)])
    fit = [np.polyfit(gt[:, c], pr[:, c], 1) for c in (0, 1)]
    return {"slope_x": float(fit[0][0]), "slope_y": float(fit[1][0]), "offset_x_px": float(fit[0][1]),
            "offset_y_px": float(fit[1][1]), "epe_px": float(np.linalg.norm(pr - gt, axis=-1).mean())}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--data", type=Path, default=Path("../shared/data/flow-dev"))
    ap.add_argument("--parallax-pairs", type=int, default=24)
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    doms = domains(a.data, a.parallax_pairs)
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    grey = lambda im: cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)  # noqa: E731
    report: dict = {"slow_px": SLOW_PX, "pixels": {d: int(sum(m.sum() for *_, m in it)) for d, it in doms.items()},
                    "fits": {"dis-medium": {d: slopes([dis.calc(grey(x), grey(y), None) for x, y, _, _ in it], it)
                                            for d, it in doms.items()}}}
    for ck in a.checkpoints:
        net, blob = load_network(ck)
        net.eval()
        report["fits"][f"step-{blob.get('step')} ({blob.get('samples')} samples)"] = {
            d: slopes([predict_torch(net, x, y) for x, y, _, _ in it], it) for d, it in doms.items()}
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    print(f"{'':<30}" + "".join(f"{d:>26}" for d in doms) + "   (slope x / y, EPE px; pixels under 8 px)")
    for name, row in report["fits"].items():
        print(f"{name:<30}" + "".join(f"{r['slope_x']:>10.2f} /{r['slope_y']:5.2f} {r['epe_px']:6.2f}   "
                                      for r in row.values()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
