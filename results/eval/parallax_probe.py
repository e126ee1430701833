"""EPE of flow model files (ONNX fp32/int8, TFLite) on held-out rendered 3D parallax pairs, by speed.

Why: flow-dev has no scene like the ones the drone flies in; the simulator's renderer does, with exact flow.
These pairs are held out (seed 999, never used by the training cache or the exporter's calibration choice), at
one 176x240 chunk, the operating point's chunk size. Measured this way in session 14: the percentile-99.99 int8
file at step 111250 was +18% over its fp32 (1.254 vs 1.064 px) while flow-dev showed +0.4%.

With --upscale K the pairs are rendered at 1/K of that size and resized up to it (bilinear; flow scaled by K,
nearest): the sim's 240x176 camera reaches the daemon's 480x352 work size this way, so its frames are smoother
than any native render.

With --kind wide the pairs are the wide-baseline ones (sim.training_pairs.generate_wide_baseline_pair: a stereo-like
camera step, the nearest surfaces moving 5-100 px), scored in the bands 0-10 / 10-40 / 40+ px: held out from the
wide training cache by the seed, as the parallax pairs are. Every run scores OpenCV DIS medium on the same pairs too.

Usage, from the repository root (~1 min per file, 1 thread):
    python results/eval/parallax_probe.py --report OUT.json [--upscale 2] [--kind wide] MODEL.onnx|MODEL.tflite [...]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import cv2
import numpy as np

from efn_pilot.backends.dis_backend import DisBackend
from efn_pilot.model.export import ort_session, run_onnx
from efn_pilot.model.parallax_cache import PARALLAX_PREFIX, WIDE_PREFIX, _render_shard
from efn_pilot.model.tflite_export import run_tflite

BANDS_PX = {PARALLAX_PREFIX: ((0, 2), (2, 5), (5, 1e9)), WIDE_PREFIX: ((0, 10), (10, 40), (40, 1e9))}


def band(lo: float, hi: float) -> str:
    """'s0-2', 's2-5', 's5+'."""
    return f"s{lo:g}+" if hi >= 1e9 else f"s{lo:g}-{hi:g}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("models", nargs="+", type=Path)
    ap.add_argument("--pairs", type=int, default=60)
    ap.add_argument("--seed", type=int, default=999)
    ap.add_argument("--upscale", type=float, default=1.0, help="render at 1/K size and resize up (1-4)")
    ap.add_argument("--report", type=Path, required=True)
    ap.add_argument("--kind", choices=(PARALLAX_PREFIX, WIDE_PREFIX), default=PARALLAX_PREFIX,
                    help="parallax: the flying camera's pairs (default); wide: wide-baseline pairs")
    a = ap.parse_args()
    if not 1.0 <= a.upscale <= 4.0:
        ap.error(f"--upscale {a.upscale}: must be in [1, 4]")
    n = a.pairs - a.pairs % 4  # the TFLite file takes batches of 4
    k = a.upscale
    sh = _render_shard(a.seed, 0, n, round(176 / k), round(240 / k), 24, 512, lambda: None, a.kind)
    bands = BANDS_PX[a.kind]
    if k != 1.0:
        up = lambda im, how: cv2.resize(im, (240, 176), interpolation=how)  # noqa: E731
        sh = {"img1": np.stack([up(im, cv2.INTER_LINEAR) for im in sh["img1"]]),
              "img2": np.stack([up(im, cv2.INTER_LINEAR) for im in sh["img2"]]),
              "flow": np.stack([up(f.astype(np.float32), cv2.INTER_NEAREST) for f in sh["flow"]])
              * np.float32([240 / round(240 / k), 176 / round(176 / k)]),
              "valid": np.stack([up(v.astype(np.uint8), cv2.INTER_NEAREST) > 0 for v in sh["valid"]])}
    gt, valid = sh["flow"].astype(np.float32), sh["valid"]
    speed = np.linalg.norm(gt, axis=-1)
    x = np.concatenate([sh["img1"], sh["img2"]], -1)
    report: dict = {"kind": a.kind, "pairs": n, "seed": a.seed, "size": [176, 240], "upscale": k, "valid_share": float(valid.mean()),
                    "speed_px": {"median": float(np.median(speed[valid])), "p90": float(np.percentile(speed[valid], 90))},
                    "share": {band(lo, hi): float(((speed >= lo) & (speed < hi))[valid].mean()) for lo, hi in bands},
                    "epe_px": {}}
    for path in [*a.models, Path("dis-medium")]:
        if str(path) == "dis-medium":  # the baseline, on the same pairs
            cv2.setNumThreads(1)
            pred = DisBackend("medium").infer(x)[0]
        elif path.suffix == ".onnx":
            s = ort_session(path, threads=1)
            pred = np.concatenate([run_onnx(s, x[i:i + 4].transpose(0, 3, 1, 2).astype(np.float32))
                                   for i in range(0, n, 4)]).transpose(0, 2, 3, 1)
        else:
            pred = np.concatenate([run_tflite(path, x[i:i + 4], threads=1) for i in range(0, n, 4)])
        e = np.linalg.norm(pred[..., :2] - gt, axis=-1)
        row = {"all": float(e[valid].mean())}
        row |= {band(lo, hi): float(e[valid & (speed >= lo) & (speed < hi)].mean()) for lo, hi in bands}
        report["epe_px"][str(path)] = row
        print(f"{str(path):<48}" + "  ".join(f"{k} {v:.3f}" for k, v in row.items()), flush=True)
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
