"""int8 ONNX export of a checkpoint with the prefilter folded into enc1 (a probe, not the shipped exporter).

Why: prefilter_fold_probe.py shows enc1's learned deblurring kernels lose accuracy when rounded to int8 and the
folded kernel does not. This runs the real export path (equalisation, calibration choice, QDQ quantisation; no
TFLite) on a net whose prefilter is replaced by edge replication of 5 px and whose enc1 is the folded 11x11
stride-2 conv without padding, so `efn-pilot eval --models-dir OUT` measures the int8 file the daemon would run.
The border differs from training's in a 3 px band (enc1's zero padding on the blurred frame becomes replicated
blurred content).

Usage, from the repository root:
    python results/train/fold_export_probe.py CHECKPOINT OUT_DIR
    efn-pilot eval --data ../shared/data/flow-dev --models-dir OUT_DIR --report OUT_DIR/flow-dev.json
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import torch
from torch import nn

from efn_pilot.model import export as E
from efn_pilot.model.network import gaussian_taps

_load = E.load_for_export


class ReplicatePad(nn.Module):
    """Edge replication by r px on every side, as slices + concatenation (the Prefilter's own padding)."""

    def __init__(self, r: int) -> None:
        super().__init__()
        self.r = r

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        r = self.r
        x = torch.cat([x[..., :1]] * r + [x] + [x[..., -1:]] * r, dim=3)
        return torch.cat([x[..., :1, :]] * r + [x] + [x[..., -1:, :]] * r, dim=2)


def fold(net: nn.Module) -> nn.Module:
    """In place: enc1 <- enc1 * Gaussian (k+2r square, no padding); prefilter <- ReplicatePad((k+2r)//2)."""
    g = torch.from_numpy(gaussian_taps(net.spec.prefilter_sigma_px)).float()
    r = (g.numel() - 1) // 2
    w = net.enc1.weight.data
    o, i, k, _ = w.shape
    wf = nn.functional.conv2d(nn.functional.pad(w.reshape(-1, 1, k, k), (2 * r,) * 4),
                              (g[:, None] * g[None, :])[None, None]).reshape(o, i, k + 2 * r, k + 2 * r)
    conv = nn.Conv2d(i, o, k + 2 * r, stride=net.enc1.stride, padding=0)
    conv.weight.data, conv.bias.data = wf, net.enc1.bias.data.clone()
    net.enc1 = conv
    net.prefilter = ReplicatePad((k + 2 * r) // 2)
    return net


def load_folded(*args, **kwargs):
    net, blob, eq = _load(*args, **kwargs)
    return fold(net), blob, {**eq, "folded": "prefilter into enc1 (probe)"}


def main() -> int:
    ck, out = Path(sys.argv[1]), Path(sys.argv[2])
    E.load_for_export = load_folded
    report = E.export_all(ck, out, tflite=False)
    (out / "export.json").write_text(json.dumps(report, indent=1, default=str))
    print(json.dumps(report["int8"]["method"]), report["fp32_max_abs_diff_px"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
