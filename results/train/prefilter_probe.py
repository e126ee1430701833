"""Why the network has an input low-pass (network.Prefilter): sharpness of each domain, and the flow it returns on
sharp vs blurred frames.

Why: dev Middlebury and Yosemite stayed far behind DIS medium while the network beat it on generated pairs, and the
shrinkage probe showed it returned well under the true motion on those real frames (slope 0.5-0.7). Three
measurements separate a texture-sharpness cause from a motion-size one:
1. sharpness (mean |Laplacian| / mean |Sobel gradient|) of flow-dev's frames against every training source;
2. on Middlebury's and Yosemite's slow pixels (< 8 px, Yosemite without its sky), the median share of the true
   motion the network returns ("along") with both frames blurred (sigma > 0) or unsharp-masked (sigma < 0):
   the motion is the same, only the appearance changes;
3. dev EPE (fp32 full frame) of every flow-dev dataset and of 24 held-out rendered parallax pairs (the sim
   domain) with a Gaussian prefilter in front of the same weights, zero-padded or edge-replicated.

Usage, from the repository root (fp32, 1 thread; ~4 min per checkpoint):
    python results/train/prefilter_probe.py --report OUT.json CHECKPOINT
"""
from __future__ import annotations

import argparse
import csv
import glob
import json
import sys
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import torch
import torch.nn.functional as F

from efn_pilot.flow import read_flo
from efn_pilot.model.generator import GeneratorParams, generate_pair
from efn_pilot.model.network import Prefilter, gaussian_taps
from efn_pilot.model.parallax_cache import _render_shard
from efn_pilot.model.sharpen import sharpness
from efn_pilot.model.textures import TextureBank, load_photos
from efn_pilot.model.train import load_network, pad16

sys.path.insert(0, str(Path(__file__).parent))
from shrinkage_probe import domains  # noqa: E402


def predict(net, a: np.ndarray, b: np.ndarray, prefilter: str = "none", sigma: float = 1.0) -> np.ndarray:
    """fp32 full frame with an optional prefilter: none, zero (zero-padded depthwise Gaussian) or edge (Prefilter)."""
    x = torch.from_numpy(np.concatenate([a, b], 2).transpose(2, 0, 1)[None].astype(np.float32))
    x, (h, w) = pad16(x)
    if prefilter == "edge":
        x = Prefilter(sigma)(x)
    elif prefilter == "zero":
        g = torch.from_numpy(gaussian_taps(sigma))
        k = torch.outer(g, g)[None, None].repeat(6, 1, 1, 1)
        x = F.conv2d(x, k, padding=(g.numel() - 1) // 2, groups=6)
    with torch.no_grad():
        return net(x)[-1][0, :2, :h, :w].permute(1, 2, 0).numpy()


def appearance(img: np.ndarray, sigma: float) -> np.ndarray:
    """Both frames get this: Gaussian blur (sigma > 0), unsharp mask img + (img - blur) (sigma < 0), or nothing."""
    if sigma == 0:
        return img
    b = cv2.GaussianBlur(img, (0, 0), abs(sigma))
    return b if sigma > 0 else np.clip(2.0 * img.astype(np.float32) - b, 0, 255).astype(np.uint8)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--data", type=Path, default=Path("../shared/data/flow-dev"))
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    net, blob = load_network(a.checkpoint)
    if blob.get("spec", {}).get("prefilter_sigma_px", 0.0):
        net.prefilter = None  # measure the bare weights; the prefilter is applied here explicitly
        net.spec = replace(net.spec, prefilter_sigma_px=0.0)
    net.eval()
    report: dict = {"checkpoint": f"step-{blob.get('step')} ({blob.get('samples')} samples)"}

    rows = list(csv.DictReader(open(a.data / "pairs.csv")))
    dev = [(r["dataset"], cv2.imread(str(a.data / r["img1"])), cv2.imread(str(a.data / r["img2"])),
            read_flo(a.data / r["flow"])) for r in rows]
    sh = _render_shard(999, 0, 24, 176, 240, 24, 512, lambda: None)
    parallax = [("parallax", sh["img1"][i], sh["img2"][i],
                 np.where(sh["valid"][i][..., None], sh["flow"][i].astype(np.float32), np.nan)) for i in range(24)]
    rng = np.random.default_rng(1)
    bank = TextureBank(rng, count=24, photos=load_photos(["../shared/data/video"], np.random.default_rng(7)),
                       photo_fraction=0.6, flat_fraction=0.08)
    gen = [generate_pair(rng, bank, 192, 256, replace(GeneratorParams(), clean_fraction=0.5)).img1 for _ in range(24)]
    video = [im for f in sorted(glob.glob("runs/video-cache/*.npz"))[:1] for im in np.load(f)["img1"][:40]]
    sharp: dict = {}
    for name, imgs in [(d, [im for ds, im, _, _ in dev if ds == d]) for d in ("FlyingChairs", "Middlebury", "Yosemite")] \
            + [("parallax renders", [im for _, im, _, _ in parallax]), ("generator", gen), ("video cache", video)]:
        if imgs:
            sharp[name] = float(np.mean([sharpness(im) for im in imgs]))
    report["sharpness_laplacian_over_gradient"] = sharp

    doms = domains(a.data, 0)
    along: dict = {}
    for d in ("Middlebury", "Yosemite"):
        along[d] = {}
        for s in (-1.0, 0.0, 0.7, 1.0, 1.5):
            gt = np.concatenate([g[m] for _, _, g, m in doms[d]])
            pr = np.concatenate([predict(net, appearance(x, s), appearance(y, s))[m] for x, y, _, m in doms[d]])
            sp = np.linalg.norm(gt, axis=-1)
            ratio = (pr * gt).sum(-1) / np.maximum(sp, 1e-6) ** 2
            along[d][f"{s:+.1f}"] = {"along_median": float(np.median(ratio[sp > 1])),
                                     "epe_px": float(np.linalg.norm(pr - gt, axis=-1).mean())}
    report["slow_pixels_by_appearance"] = along

    dev_epe: dict = {}
    for name, mode, s in (("none", "none", 0.0), ("zero-padded sigma 1", "zero", 1.0),
                          ("edge sigma 1 (Prefilter)", "edge", 1.0), ("edge sigma 1.5", "edge", 1.5)):
        res: dict = {}
        for ds, x, y, g in dev + parallax:
            p = predict(net, x, y, mode, s)
            k = np.isfinite(g).all(-1) & (np.abs(g) < 1e9).all(-1)
            res.setdefault(ds, []).append(float(np.linalg.norm(p - np.nan_to_num(g), axis=-1)[k].mean()))
        dev_epe[name] = {ds: float(np.mean(v)) for ds, v in res.items()}
    report["dev_epe_fp32_full_px"] = dev_epe
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    print("sharpness: " + ", ".join(f"{k} {v:.3f}" for k, v in sharp.items()))
    for d, row in along.items():
        print(f"{d} slow pixels, along / EPE by appearance sigma: "
              + ", ".join(f"{s}: {v['along_median']:.2f} / {v['epe_px']:.2f}" for s, v in row.items()))
    for name, row in dev_epe.items():
        print(f"{name:<26} " + "  ".join(f"{d} {v:.3f}" for d, v in row.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
