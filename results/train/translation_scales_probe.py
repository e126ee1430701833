"""Per-scale fp32 error of checkpoints on pure translations: EPE, the frame-mean error vector (bias) and the share
of the motion kept along its direction, at each of the network's three output scales (1/4, 1/2, 1).

Why: the network's error on a pure translation of a real photo grows fast with the motion (translation_probe.py:
1.53 px at 25 px, 3.39 at 35, step 288000; DIS medium 0.07). This shows at which scale that error is made and
whether the 1/2 and full-resolution heads refine it. In the paper's decoder they see the image only through the
1/16 bottleneck; with decoder_skips they also see res3's (1/8) and res2's (1/4) features.

Usage, from the repository root (full frame 480x352, 1 thread, ~20 s per checkpoint):
    python results/train/translation_scales_probe.py CHECKPOINT [CHECKPOINT ...]
Same seeded pairs as translation_probe.py (4 per speed); errors 40 px inside the border.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from translation_probe import BORDER_PX, translation_pairs  # noqa: E402

from efn_pilot.model.train import load_network, load_train_config  # noqa: E402

SPEEDS_PX = (10, 18, 25, 35)


def scale_errors(net: torch.nn.Module, pairs: list) -> np.ndarray:
    """(3 scales, 3) mean over pairs of [EPE px, |mean error vector| px, motion kept along its direction]."""
    rows = []
    for p in pairs:
        x = torch.from_numpy(np.concatenate([p.img1, p.img2], -1)).permute(2, 0, 1)[None].float()
        with torch.no_grad():
            outs = net(x)
        per_scale = []
        for o in outs:
            f = o[0, :2].permute(1, 2, 0).numpy()
            k = p.flow.shape[0] // f.shape[0]
            g = p.flow[::k, ::k][: f.shape[0], : f.shape[1]]
            b = BORDER_PX // k
            e, gi, fi = (f - g)[b:-b, b:-b], g[b:-b, b:-b].reshape(-1, 2), f[b:-b, b:-b].reshape(-1, 2)
            gm = gi.mean(0)
            per_scale.append((np.linalg.norm(e, axis=-1).mean(), np.linalg.norm(e.reshape(-1, 2).mean(0)),
                              (fi @ gm / (gm @ gm)).mean()))
        rows.append(per_scale)
    return np.array(rows).mean(0)


def main() -> int:
    torch.set_num_threads(1)
    pairs = translation_pairs(load_train_config("params/train.yaml").photo_dirs, 4, 11)
    for ck in sys.argv[1:]:
        net, blob = load_network(ck)
        net.eval()
        print(f"step {blob.get('step')} ({ck})")
        for s in SPEEDS_PX:
            r = scale_errors(net, pairs[s])
            print(f"  {s:>3} px: " + " | ".join(f"scale {i + 1} EPE {a:.2f} bias {b:.2f} along {c:.3f}"
                                               for i, (a, b, c) in enumerate(r)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
