"""Quantisation-aware fine-tuning: a short run with the int8 rounding of the exported graph simulated in PyTorch.

Why: post-training int8 of the later checkpoints loses up to 13-37% on dev Yosemite against fp32 (the int8 flow
is biased by about -0.4 px in y there), while FlyingChairs and Middlebury lose 1-5%. The loss comes from the early
encoder (enc1-res2): its activations are quantised per tensor, and enc1's channel maxima range from 0.8 to 6.6, so
the small channels keep only a few int8 steps. Training a few hundred steps with that rounding in the forward pass
(straight-through gradients) lets the weights move to where the rounding costs less; the export then calibrates and
quantises the fine-tuned weights as usual.

What is simulated, as in the onnxruntime QDQ / LiteRT full-int8 graphs the exporter writes: every conv's input
activation per tensor in uint8 with an asymmetric range (min/max observed on calibration batches, then frozen), and
every conv's weight per output channel, symmetric int8 (+-127). Adds, DepthToSpace and the head outputs stay float
here (their int8 error was measured small: results/candidates/step-82500/README.md).

Measured (session 8, step 83750, 250 steps at lr 1e-5, batch 8, 2-vCPU AMD EPYC, 1.5 samples/s): the simulated
int8 full-frame dev EPE vs fp32 went from FlyingChairs +1.8 / Middlebury +1.2 / Yosemite +8.0% to +1.9 / +2.0 /
+8.9%, while fp32 moved by itself (Yosemite 0.932 -> 1.018, Middlebury 2.530 -> 2.478): no gain, not used for a
shipped model. The simulation tracks the real export (Yosemite +8.0% here, +9.6% in onnxruntime at step 82500).
Switching single quantisers off in it located Yosemite's loss: res2's input (enc2's output, shared by the residual
skip, so it cannot be equalised like enc1's) takes it from +8.1% to +3.5%; no other single one moves it by more
than 2.5 points.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn
from torch.nn.utils import parametrize


@dataclass(frozen=True)
class QatReport:
    """What a fine-tune did: steps, the learning rate, and the calibration batches of the activation ranges."""

    steps: int
    lr: float
    calib_batches: int
    start_samples: int


class WeightFakeQuant(nn.Module):
    """Parametrisation: the weight as the exporter stores it, per output channel symmetric int8 (+-127)."""

    def forward(self, w: torch.Tensor) -> torch.Tensor:
        amax = w.detach().abs().amax(dim=tuple(range(1, w.dim()))).clamp_min(1e-8)
        scale = (amax / 127.0).float()
        zero = torch.zeros_like(scale, dtype=torch.int32)
        return torch.fake_quantize_per_channel_affine(w, scale, zero, 0, -127, 127)


class ActFakeQuant(nn.Module):
    """uint8 per-tensor fake quantisation of a conv's input, range observed while `observing`, then frozen.

    The range always contains 0 (as in onnxruntime's calibration), so zero padding and ReLU zeros stay exact."""

    def __init__(self) -> None:
        super().__init__()
        self.register_buffer("lo", torch.tensor(float("inf")))
        self.register_buffer("hi", torch.tensor(float("-inf")))
        self.observing = True

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if self.observing:
            with torch.no_grad():
                self.lo.copy_(torch.minimum(self.lo, x.min().float().clamp_max(0.0)))
                self.hi.copy_(torch.maximum(self.hi, x.max().float().clamp_min(0.0)))
            return x
        lo, hi = float(self.lo), float(self.hi)
        scale = max(hi - lo, 1e-8) / 255.0
        zero = int(min(max(round(-lo / scale), 0), 255))
        return torch.fake_quantize_per_tensor_affine(x, scale, zero, 0, 255)


def _convs(net: nn.Module) -> list[tuple[str, nn.Conv2d]]:
    return [(name, m) for name, m in net.named_modules() if isinstance(m, nn.Conv2d)]


def prepare(net: nn.Module) -> dict[str, ActFakeQuant]:
    """Attach weight and input fake quantisation to every conv of `net` (in place); returns the input quantisers.

    The quantisers start observing: run calibration batches through the net, then call `freeze`."""
    quants: dict[str, ActFakeQuant] = {}
    for name, conv in _convs(net):
        parametrize.register_parametrization(conv, "weight", WeightFakeQuant())
        q = ActFakeQuant().to(next(conv.parameters()).device)
        conv.add_module("input_quant", q)
        conv.register_forward_pre_hook(lambda mod, args: (mod.input_quant(args[0]),))
        quants[name] = q
    return quants


def freeze(quants: dict[str, ActFakeQuant]) -> None:
    """Stop observing: from now on every conv input is rounded to its uint8 grid."""
    for name, q in quants.items():
        if not torch.isfinite(q.lo) or not torch.isfinite(q.hi):
            raise RuntimeError(f"QAT: no calibration batch reached conv {name}")
        q.observing = False


def float_state(net: nn.Module) -> dict[str, torch.Tensor]:
    """The plain EdgeFlowNet state dict of a prepared net: the float weights (which trained under the rounding),
    without the quantisers, so that `load_network` and the exporter read it like any checkpoint."""
    state: dict[str, torch.Tensor] = {}
    for k, v in net.state_dict().items():
        if ".input_quant." in k:
            continue
        state[k.replace(".parametrizations.weight.original", ".weight")] = v.detach().clone()
    return state
