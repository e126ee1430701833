"""Tune perception.prealign's gates on training-stream pairs (not on dev): per pair whose measured shift is 4 px or
more, the gate statistics and the fp32 network's EPE without and with the shift applied (edge-replicated, as the
training stream's prealign_pair does), then the summed EPE gain and loss of each gate rule.

Why the training stream: the dev sets have 14 pairs (56 chunks); the stream is the distribution the network was
trained on, seeded, and as many pairs as asked for. Usage, from the repository root (~1 s per batch of 8, 1 thread):
    python results/eval/prealign_gate_tune.py CHECKPOINT --batches 50 --report OUT.json
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import cv2
import numpy as np
import torch

from efn_pilot.model.stream import prealign_pair
from efn_pilot.model.train import load_network, load_train_config, predict_torch, training_stream
from efn_pilot.prealign import PreAlignment, ShiftEstimator, mean_abs_diff_at

STREAM_SEED = 12345  # not the training seed: pairs the network was not trained on


def _grey(img: np.ndarray, k: int, blur: float) -> np.ndarray:
    g = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY).astype(np.float32)
    g = cv2.resize(g, (g.shape[1] // k, g.shape[0] // k), interpolation=cv2.INTER_AREA) if k > 1 else g
    return cv2.GaussianBlur(g, (0, 0), blur)


def _normalised_diff(a: np.ndarray, b: np.ndarray, dx: int, dy: int) -> float:
    """The brightness-invariant variant of the difference (zero mean, unit deviation over the overlap)."""
    h, w = a.shape
    hh, ww = h - abs(dy), w - abs(dx)
    p = a[max(0, -dy):max(0, -dy) + hh, max(0, -dx):max(0, -dx) + ww]
    q = b[max(0, dy):max(0, dy) + hh, max(0, dx):max(0, dx) + ww]
    return float(np.abs((p - p.mean()) / max(p.std(), 1e-3) - (q - q.mean()) / max(q.std(), 1e-3)).mean())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--batches", type=int, default=50)
    ap.add_argument("--report", type=Path, required=True)
    ap.add_argument("--downsample", type=int, default=2, choices=(1, 2, 4), help="perception.prealign_downsample")
    a = ap.parse_args()
    torch.set_num_threads(1)
    net, _ = load_network(a.checkpoint)
    net.eval()
    # the pairs as sourced: the main run pre-aligns its pairs (prealign_fraction), this probe applies the shifts itself
    cfg = dataclasses.replace(load_train_config("params/train.yaml"), prealign_fraction=0.0)
    it = iter(training_stream(cfg, cfg.stage_list(), STREAM_SEED, 0))
    ungated = PreAlignment(min_response=0.0, max_sad_ratio=10.0, downsample=a.downsample)  # every shift >= 4 px
    k = a.downsample
    est = ShiftEstimator(ungated)
    rows = []
    for _ in range(a.batches):
        x, f, v = next(it)
        for i in range(x.shape[0]):
            img1 = np.ascontiguousarray(x[i, :3].numpy().transpose(1, 2, 0)).astype(np.uint8)
            img2 = np.ascontiguousarray(x[i, 3:].numpy().transpose(1, 2, 0)).astype(np.uint8)
            gt, valid = f[i].numpy().transpose(1, 2, 0), v[i, 0].numpy() > 0
            h, w = img1.shape[:2]
            s = est.shifts(img1, img2, ((slice(0, h), slice(0, w)),), min(h, w) // 2)[0]
            if not s.any():
                continue
            e0 = float(np.linalg.norm(predict_torch(net, img1, img2) - gt, axis=-1)[valid].mean())
            _, moved, _ = prealign_pair(ShiftEstimator(ungated), img1, img2, gt)
            e1 = float(np.linalg.norm(predict_torch(net, img1, moved) + s - gt, axis=-1)[valid].mean())
            g1, g2 = _grey(img1, k, 1.0), _grey(img2, k, 1.0)
            sx, sy = int(round(s[0] / k)), int(round(s[1] / k))
            rows.append({"dx": int(s[0]), "dy": int(s[1]), "response": est.last[0].response, "epe_px": e0,
                         "epe_aligned_px": e1, "diff_shift": mean_abs_diff_at(g1, g2, sx, sy),
                         "diff_zero": mean_abs_diff_at(g1, g2, 0, 0),
                         "norm_diff_shift": _normalised_diff(g1, g2, sx, sy),
                         "norm_diff_zero": _normalised_diff(g1, g2, 0, 0)})
    rules: dict = {"every shift": lambda r: True}
    for t in (1.0, 0.9, 0.85, 0.8, 0.75, 0.7, 0.6):
        rules[f"difference ratio < {t}"] = lambda r, t=t: r["diff_shift"] < t * r["diff_zero"]
    for t in (0.9, 0.8, 0.7):
        rules[f"normalised difference ratio < {t}"] = lambda r, t=t: r["norm_diff_shift"] < t * r["norm_diff_zero"]
    for rm in (0.1, 0.2, 0.3):
        rules[f"response >= {rm}"] = lambda r, rm=rm: r["response"] >= rm
    rules["the shifts that helped (oracle)"] = lambda r: r["epe_aligned_px"] < r["epe_px"]
    table = {}
    for name, rule in rules.items():
        sel = [r for r in rows if rule(r)]
        table[name] = {"applied": len(sel), "epe_sum_gain_px": sum(r["epe_px"] - r["epe_aligned_px"] for r in sel),
                       "epe_sum_lost_px": sum(max(r["epe_aligned_px"] - r["epe_px"], 0.0) for r in sel)}
        print(f"{name:<36} applied {len(sel):3d}  EPE sum gain {table[name]['epe_sum_gain_px']:8.1f} px  "
              f"lost on pairs made worse {table[name]['epe_sum_lost_px']:6.1f} px")
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps({"checkpoint": a.checkpoint, "downsample": k, "pairs": a.batches * cfg.batch_size,
                                    "pairs_with_shift": len(rows), "rules": table, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
