"""Where the 2x2 no-overlap chunk layout (the first bar's) costs EPE against the full frame on dev FlyingChairs.

python results/train/chunk_penalty_probe.py CKPT [--report OUT.json]

fp32 torch forward of the checkpoint (rounded trunk, as the trainer evaluates), full frame and 2x2 chunks of the
same pair. The per-pixel difference (2x2 EPE - full EPE) is split into three groups whose contributions add up to
the whole penalty: pixels whose match (p + gt flow) lies in another chunk (the chunk cannot contain it), pixels
whose match stays but that lie within 32 px of an inner chunk boundary, and the rest (interior). Why: fp32 full
frame FlyingChairs fell from ~3.2 to ~3.1 px over steps 288000-317000 while the 2x2 layout stayed at 3.51-3.57,
so the question is whether the chunk penalty is a border effect or lost context everywhere. Replaces
chunk_border_probe.py (session 30: the first group only), with the same definition of a match in another chunk.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.model.datasets import pairs_csv
from efn_pilot.model.train import load_network, predict_torch

BORDER_PX = 32  # "near an inner chunk boundary", px


def chunked(net: torch.nn.Module, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """2x2 no-overlap flow (H,W,2) px, the chunks run as one batch."""
    ck = Chunker(ChunkLayout(2, 2, 0), *a.shape[:2])
    x = torch.from_numpy(ck.split(a, b).astype(np.float32).transpose(0, 3, 1, 2).copy())
    with torch.no_grad():
        o = net(x)[-1][:, :2].permute(0, 2, 3, 1).numpy()
    return ck.stitch(o, None)[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--pairs", default="../shared/data/flow-dev/pairs.csv")
    ap.add_argument("--report", type=Path)
    args = ap.parse_args()
    torch.set_num_threads(2)
    net, blob = load_network(args.checkpoint)
    net.eval()
    rows = []
    for d in pairs_csv(Path(args.pairs)):
        if d.name != "FlyingChairs":
            continue
        for i in range(len(d)):
            s = d[i]
            a, b, g = s.img1, s.img2, s.flow
            h, w = a.shape[:2]
            e_full = np.linalg.norm(predict_torch(net, a, b) - g, axis=-1)
            e_2x2 = np.linalg.norm(chunked(net, a, b) - g, axis=-1)
            yy, xx = np.mgrid[0:h, 0:w]
            dist = np.minimum(np.abs(xx - w / 2 + 0.5), np.abs(yy - h / 2 + 0.5))
            tx, ty = xx + g[..., 0], yy + g[..., 1]
            inside = (tx >= 0) & (tx < w) & (ty >= 0) & (ty < h)  # a match off the frame is no chunk's
            leaves = (((xx < w // 2) != (tx < w // 2)) | ((yy < h // 2) != (ty < h // 2))) & inside
            groups = {"match_in_other_chunk": leaves, "near_boundary": ~leaves & (dist < BORDER_PX),
                      "interior": ~leaves & (dist >= BORDER_PX)}
            diff = e_2x2 - e_full
            row = {"pair": i, "epe_full": float(e_full.mean()), "epe_2x2": float(e_2x2.mean()),
                   "share": {k: float(m.mean()) for k, m in groups.items()},
                   "penalty_px": {k: float(diff[m].sum() / diff.size) for k, m in groups.items()}}
            rows.append(row)
            print(f"chairs_{i}: full {row['epe_full']:.2f} 2x2 {row['epe_2x2']:.2f} penalty "
                  + " ".join(f"{k} {v:+.3f}" for k, v in row["penalty_px"].items()), flush=True)
    mean = {k: float(np.mean([r["penalty_px"][k] for r in rows])) for k in rows[0]["penalty_px"]}
    summary = {"checkpoint_step": blob.get("step"), "epe_full": float(np.mean([r["epe_full"] for r in rows])),
               "epe_2x2": float(np.mean([r["epe_2x2"] for r in rows])), "penalty_px": mean,
               "share": {k: float(np.mean([r["share"][k] for r in rows])) for k in rows[0]["share"]}}
    print("mean:", json.dumps(summary))
    if args.report:
        args.report.write_text(json.dumps({"summary": summary, "pairs": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
