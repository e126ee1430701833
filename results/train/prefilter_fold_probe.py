"""fp32 dev EPE with enc1's weights rounded to int8, as trained (prefilter, then enc1) and with the prefilter folded
into enc1 (one 11x11 stride-2 conv on the raw frames, zero padding).

Why: weight_rounding_probe.py found enc1 alone carrying the step-130000 int8 loss (Yosemite 0.847 -> 0.998 px when
only its weights are rounded). Behind a fixed Gaussian low-pass, enc1 learned high-gain kernels that undo the
blur; their taps cancel, so per-channel rounding (step max|w|/127) leaves a large relative error. The folded kernel
enc1 * Gaussian computes the same function (up to the border padding) with ~0.3x the largest tap.

Usage, from the repository root (~1 min per checkpoint, 1 thread):
    python results/train/prefilter_fold_probe.py --report OUT.json CHECKPOINT [CHECKPOINT ...]
"""
from __future__ import annotations

import argparse
import copy
import json
from pathlib import Path

import torch
import torch.nn.functional as F

from efn_pilot.model.network import gaussian_taps
from efn_pilot.model.train import dev_epe, load_network

DEV = "../shared/data/flow-dev/pairs.csv"
SETS = ["Middlebury", "Yosemite"]


def rounded_int8(w: torch.Tensor) -> torch.Tensor:
    """Symmetric int8 per output channel, scale max|w|/127."""
    s = w.abs().amax(dim=(1, 2, 3), keepdim=True).clamp_min(1e-12) / 127
    return torch.round(w / s) * s


def folded_enc1(net: torch.nn.Module, sigma_px: float) -> torch.Tensor:
    """enc1's (O,6,k,k) kernels convolved with the prefilter's 2D Gaussian -> (O,6,k+2r,k+2r)."""
    g = torch.from_numpy(gaussian_taps(sigma_px)).float()
    r = (g.numel() - 1) // 2
    w = net.enc1.weight.data
    o, i, k, _ = w.shape
    return F.conv2d(F.pad(w.reshape(-1, 1, k, k), (2 * r,) * 4), (g[:, None] * g[None, :])[None, None]).reshape(
        o, i, k + 2 * r, k + 2 * r)


def with_folded(net: torch.nn.Module, weight: torch.Tensor) -> torch.nn.Module:
    t = copy.deepcopy(net)
    t.prefilter = None
    k = weight.shape[-1]
    conv = torch.nn.Conv2d(weight.shape[1], weight.shape[0], k, stride=net.enc1.stride, padding=k // 2)
    conv.weight.data, conv.bias.data = weight.clone(), net.enc1.bias.data.clone()
    t.enc1 = conv
    return t


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+", type=Path)
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    report: dict = {"rounding": "enc1 weights only, symmetric int8 per output channel", "checkpoints": {}}
    for ck in a.checkpoints:
        net, blob = load_network(ck)
        net.eval()
        sigma = net.spec.prefilter_sigma_px
        if sigma <= 0:
            raise SystemExit(f"{ck}: no prefilter to fold")
        wf = folded_enc1(net, sigma)
        sep = copy.deepcopy(net)
        sep.enc1.weight.data = rounded_int8(net.enc1.weight.data)
        r = {"as_trained": dev_epe(net, DEV, SETS, "cpu"), "as_trained_enc1_int8": dev_epe(sep, DEV, SETS, "cpu"),
             "folded": dev_epe(with_folded(net, wf), DEV, SETS, "cpu"),
             "folded_enc1_int8": dev_epe(with_folded(net, rounded_int8(wf)), DEV, SETS, "cpu"),
             "max_tap_folded_over_enc1_median": float((wf.abs().amax(dim=(1, 2, 3))
                                                       / net.enc1.weight.data.abs().amax(dim=(1, 2, 3))).median())}
        report["checkpoints"][f"step-{blob.get('step')}"] = r
        print(ck, json.dumps(r), flush=True)
    a.report.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
