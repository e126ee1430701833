"""EPE by ground-truth speed on generated training pairs (in distribution), for checkpoints, beside DIS medium.

Why: on flow-dev the network loses to DIS medium on pixels moving 10-40 px (`epe_by_speed` in results/eval/flow-dev.json; step 47500 at the time).
This tells whether that is a gap between the generator and real images (then the network would be precise on its
own training distribution) or a limit of the network and its training so far (imprecise there too).

Usage, from the repository root (fp32 full frame, 1 thread; ~2 min per checkpoint for 100 pairs):
    python results/train/speed_probe.py --pairs 100 --report OUT.json CHECKPOINT [CHECKPOINT ...]
Pairs come from the last stage of params/train.yaml (crop size, motion caps, large-motion tail), with real-photo
and textureless textures at the configured fractions, seeded: every checkpoint sees the same pairs.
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
from efn_pilot.model.train import TrainConfig, load_network, load_train_config, predict_torch

BINS_PX = ((0, 10), (10, 20), (20, 30), (30, 40), (40, 50), (50, 70), (70, 1000))


def generated_pairs(cfg: TrainConfig, n: int, seed: int) -> list:
    """n pairs of the config's last stage, the same for every call with the same seed."""
    st = cfg.stage_list()[-1]
    params = replace(GeneratorParams(), max_fg_shift_px=st.max_fg_shift_px, max_bg_shift_px=st.max_bg_shift_px,
                     large_shift_fraction=st.large_shift_fraction, max_large_shift_px=st.max_large_shift_px)
    rng = np.random.default_rng(seed)
    photos = load_photos(cfg.photo_dirs, np.random.default_rng([seed, 7])) if cfg.photo_fraction else []
    bank = TextureBank(rng, count=48, photos=photos, photo_fraction=cfg.photo_fraction,
                       flat_fraction=cfg.flat_fraction)
    return [generate_pair(rng, bank, st.height, st.width, params) for _ in range(n)]


def banded(errors: list[np.ndarray], speeds: list[np.ndarray]) -> dict[str, dict[str, float]]:
    """{bin: {"share": pixel share, "epe_mean": px, "epe_median": px}} pooled over pairs."""
    e, s = np.concatenate([x.ravel() for x in errors]), np.concatenate([x.ravel() for x in speeds])
    out = {}
    for lo, hi in BINS_PX:
        m = (s >= lo) & (s < hi)
        out[f"{lo}-{hi}"] = {"share": float(m.mean()), "epe_mean": float(e[m].mean()) if m.any() else None,
                             "epe_median": float(np.median(e[m])) if m.any() else None}
    out["all"] = {"share": 1.0, "epe_mean": float(e.mean()), "epe_median": float(np.median(e))}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--config", default="params/train.yaml")
    ap.add_argument("--pairs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    cfg = load_train_config(a.config)
    pairs = generated_pairs(cfg, a.pairs, a.seed)
    u8 = [(np.clip(p.img1, 0, 255).astype(np.uint8), np.clip(p.img2, 0, 255).astype(np.uint8)) for p in pairs]
    speeds = [np.linalg.norm(p.flow, axis=-1) for p in pairs]
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    grey = [(cv2.cvtColor(a1, cv2.COLOR_BGR2GRAY), cv2.cvtColor(b1, cv2.COLOR_BGR2GRAY)) for a1, b1 in u8]
    report = {"pairs": a.pairs, "seed": a.seed, "stage": cfg.stage_list()[-1].__dict__,
              "dis-medium": banded([np.linalg.norm(dis.calc(g1, g2, None) - p.flow, axis=-1)
                                    for (g1, g2), p in zip(grey, pairs)], speeds)}
    for ck in a.checkpoints:
        net, blob = load_network(ck)
        net.eval()
        errs = [np.linalg.norm(predict_torch(net, a1, b1, "cpu") - p.flow, axis=-1) for (a1, b1), p in zip(u8, pairs)]
        report[f"step-{blob.get('step')}"] = banded(errs, speeds)
    a.report.parent.mkdir(parents=True, exist_ok=True)
    a.report.write_text(json.dumps(report, indent=1) + "\n")
    names = [k for k in report if k.startswith(("step-", "dis-"))]
    print(f"{'speed px':<10}{'share':>7}" + "".join(f"{n:>22}" for n in names) + "   (EPE mean / median px)")
    for b in [f"{lo}-{hi}" for lo, hi in BINS_PX] + ["all"]:
        cells = "".join(f"{report[n][b]['epe_mean'] or float('nan'):>13.2f} / {report[n][b]['epe_median'] or float('nan'):<6.2f}"
                        for n in names)
        print(f"{b:<10}{report[names[0]][b]['share']:>7.3f}{cells}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
