"""Activation equalisation of enc1 -> enc2 before int8 export: the same fp32 function, better int8 resolution.

Why: int8 activations have one scale per tensor, so a channel whose values stay small gets few of the 256 steps.
enc1's 32 output channels ranged from 0.76 to 6.55 (median 1.8) on the calibration frames at training step 82500.
On low-contrast real images the resulting coarse steps biased the flow: Yosemite int8 y-flow -0.4 px against fp32.
Keeping enc1-res2 in float removed it, so it came from there.

How: ReLU is positively homogeneous (relu(s*x) = s*relu(x) for s > 0). Multiplying enc1's output channel c (weights
and bias) by s_c and dividing enc2's input channel c by s_c leaves the network's output unchanged in exact
arithmetic. enc1's output feeds enc2 only (no skip connections), so no other layer sees the scaled channels.
With s_c = (max_c' r_c' / r_c) ** alpha, r_c = channel c's maximum on the calibration frames, alpha = 1 gives every
channel the tensor's full range. enc2's weights are quantised per output channel, so scaling its input channels
down costs them nothing at the per-channel scale.

Measured at step 82500 through `efn-pilot export` + `efn-pilot eval` (flow-dev, onnxruntime int8 against fp32,
2x2 / full frame): Yosemite +18.2 / +15.3% with the percentile-99.99 calibration alone, +12.8 / +9.6% equalised;
FlyingChairs +1.9 / +3.0% -> +1.6 / +2.8%; Middlebury -0.7 / -0.2% -> -0.7 / -0.5%. fp32 output change 4e-5 px.
Yosemite is one pair and sensitive: scales from 32 instead of 64 calibration frames gave +5.3 / +6.5% there.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F

from .network import EdgeFlowNet


@dataclass(frozen=True)
class Equalisation:
    """What equalise_enc1 did: the alpha and the range of the per-channel scale-ups."""

    alpha: float
    scale_min: float
    scale_max: float
    channels: int

    def as_dict(self) -> dict:
        return {"layers": "enc1 -> enc2", "alpha": self.alpha, "scale_min": self.scale_min,
                "scale_max": self.scale_max, "channels": self.channels}


def enc1_channel_max(net: EdgeFlowNet, frames_nchw: np.ndarray) -> torch.Tensor:
    """Per-channel maximum of relu(enc1(x)) over (B,6,H,W) float32 0-255 frames (the int8 calibration inputs)."""
    with torch.no_grad():
        x = net.enc1_input(torch.from_numpy(np.ascontiguousarray(frames_nchw, np.float32)))
        return F.relu(net.enc1(x)).amax(dim=(0, 2, 3))


def equalise_enc1(net: EdgeFlowNet, frames_nchw: np.ndarray, alpha: float = 1.0) -> Equalisation:
    """Rescale enc1's output channels (and enc2's input channels inversely) in place; see the module docstring.

    alpha in [0, 1]: 0 = no change, 1 = every channel reaches the tensor's maximum on the frames.
    """
    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"equalisation alpha {alpha!r} is not in [0, 1]")
    r = enc1_channel_max(net, frames_nchw).float()
    floor = 1e-3 * float(r.max().clamp_min(1e-12))
    s = (r.max() / r.clamp_min(floor)) ** alpha  # a channel that never fires keeps a bounded scale
    with torch.no_grad():
        net.enc1.weight.mul_(s.to(net.enc1.weight.dtype)[:, None, None, None])
        net.enc1.bias.mul_(s.to(net.enc1.bias.dtype))
        net.enc2.weight.div_(s.to(net.enc2.weight.dtype)[None, :, None, None])
    return Equalisation(alpha, float(s.min()), float(s.max()), int(s.numel()))
