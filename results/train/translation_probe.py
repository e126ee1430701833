"""fp32 EPE of checkpoints on pure background translations (no objects, clean real-photo textures) by speed.

Why: dev FlyingChairs pairs 4 and 5, whose whole background moves 24-27 px, carry 1.5 px of the 3.4 px mean
EPE, with a median background error of 2.5 px where DIS medium has 1.7. A global translation is the easiest flow
there is, so this isolates how precisely the network measures a large motion at all, with nothing else in the
frame, and, over checkpoints, whether more training is what improves it.

Usage, from the repository root (fp32 full frame at 480x352, 1 thread; ~1 min per checkpoint):
    python results/train/translation_probe.py --report OUT.json CHECKPOINT [CHECKPOINT ...]
Checkpoints can come from git: `git show COMMIT:models/checkpoint-fp16.pt > ck.pt`. Pairs are seeded, so every
checkpoint sees the same frames; the error is measured 40 px inside the border (content that enters the frame
has no match).
"""
from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
import torch

from efn_pilot.model.generator import GeneratorParams, generate_pair
from efn_pilot.model.textures import TextureBank, load_photos
from efn_pilot.model.train import load_network, load_train_config, predict_torch

SPEEDS_PX = (2, 10, 18, 25, 35, 50)
HEIGHT, WIDTH, BORDER_PX = 352, 480, 40


def translation_pairs(photo_dirs: list[str], per_speed: int, seed: int) -> dict[int, list]:
    """{speed px: pairs} of a real-photo texture translated by exactly that many px in a random direction."""
    rng = np.random.default_rng(seed)
    bank = TextureBank(rng, count=24, photos=load_photos(photo_dirs, np.random.default_rng([seed, 7])),
                       photo_fraction=1.0, flat_fraction=0.0)
    out = {}
    for speed in SPEEDS_PX:
        p = replace(GeneratorParams(), min_objects=0, max_objects=0, max_bg_rot_deg=0.0, max_bg_scale=0.0,
                    max_bg_shift_px=speed, large_shift_fraction=1.0, max_large_shift_px=speed + 1e-3,
                    clean_fraction=1.0)
        out[speed] = [generate_pair(rng, bank, HEIGHT, WIDTH, p) for _ in range(per_speed)]
    return out


def interior_epe(pred: np.ndarray, gt: np.ndarray) -> float:
    """Mean EPE px at least BORDER_PX inside the frame."""
    e = np.linalg.norm(pred - gt, axis=-1)
    return float(e[BORDER_PX:-BORDER_PX, BORDER_PX:-BORDER_PX].mean())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--config", default="params/train.yaml")
    ap.add_argument("--per-speed", type=int, default=8)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    pairs = translation_pairs(load_train_config(a.config).photo_dirs, a.per_speed, a.seed)
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    grey = lambda im: cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)  # noqa: E731
    report: dict = {"per_speed": a.per_speed, "seed": a.seed, "size": [HEIGHT, WIDTH], "border_px": BORDER_PX,
                    "epe_px": {"dis-medium": {str(s): float(np.mean([interior_epe(dis.calc(grey(p.img1), grey(p.img2),
                                                                                            None), p.flow)
                                                                      for p in ps])) for s, ps in pairs.items()}}}
    for ck in a.checkpoints:
        net, blob = load_network(ck)
        net.eval()
        name = f"step-{blob.get('step')} ({blob.get('samples')} samples)"
        report["epe_px"][name] = {str(s): float(np.mean([interior_epe(predict_torch(net, p.img1, p.img2), p.flow)
                                                         for p in ps])) for s, ps in pairs.items()}
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    print(f"{'':<28}" + "".join(f"{s:>7} px" for s in SPEEDS_PX) + "   (EPE px, pure translation)")
    for name, row in report["epe_px"].items():
        print(f"{name:<28}" + "".join(f"{row[str(s)]:>10.2f}" for s in SPEEDS_PX))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
