"""How much of the context blocks' gain survives the 2x2 no-overlap chunk layout (the first bar's) on dev FlyingChairs.

python results/train/context_share_probe.py CKPT [--report OUT.json]   (~15 s)

fp32 torch forward of the checkpoint, full frame and 2x2 chunks (chunk_penalty_probe.chunked), three ways: the
blocks as trained; their dilated convs padded by replicating the edge instead of zeros (does the chunk lose to
zero padding at 1/16 resolution, where a 256x192 chunk is 16x12 cells?); the blocks switched off (their 1x1 mix
zeroed: relu(x) on post-ReLU x, the paper's layout with the same other weights). Why: from the shipped weights
(step 309000) to the session-34 candidate (367000) the full frame fell 3.12 -> 3.01 px while the 2x2 penalty grew
0.37 -> 0.48 px (chunk-penalty-*.json), so the question is whether the gain is context a chunk does not hold.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from chunk_penalty_probe import chunked  # noqa: E402

from efn_pilot.model.datasets import pairs_csv  # noqa: E402
from efn_pilot.model.network import ContextBlock  # noqa: E402
from efn_pilot.model.train import load_network, predict_torch  # noqa: E402


def epe(net: torch.nn.Module, pairs) -> dict[str, float]:
    """Mean EPE px over the pairs, full frame and 2x2 no-overlap."""
    full, c2 = [], []
    for i in range(len(pairs)):
        s = pairs[i]
        full.append(float(np.linalg.norm(predict_torch(net, s.img1, s.img2) - s.flow, axis=-1).mean()))
        c2.append(float(np.linalg.norm(chunked(net, s.img1, s.img2) - s.flow, axis=-1).mean()))
    return {"full": float(np.mean(full)), "2x2": float(np.mean(c2)), "penalty": float(np.mean(c2) - np.mean(full))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--pairs", default="../shared/data/flow-dev/pairs.csv")
    ap.add_argument("--report", type=Path)
    args = ap.parse_args()
    torch.set_num_threads(1)
    net, blob = load_network(args.checkpoint)
    net.eval()
    blocks = [m for m in net.modules() if isinstance(m, ContextBlock)]
    if not blocks:
        sys.exit(f"error: {args.checkpoint} has no context blocks")
    pairs = next(d for d in pairs_csv(Path(args.pairs)) if d.name == "FlyingChairs")
    out = {"checkpoint_step": blob.get("step"), "blocks": len(blocks)}
    out["as_trained"] = epe(net, pairs)
    for b in blocks:
        b.conv.padding_mode = "replicate"
    out["replicate_padded"] = epe(net, pairs)
    for b in blocks:
        b.conv.padding_mode = "zeros"
        b.mix.weight.data.zero_()
        b.mix.bias.data.zero_()
    out["blocks_off"] = epe(net, pairs)
    out["block_gain_px"] = {k: out["blocks_off"][k] - out["as_trained"][k] for k in ("full", "2x2")}
    print(json.dumps(out, indent=1))
    if args.report:
        args.report.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
