"""EdgeFlowNet in PyTorch: the paper's 3-scale encoder-decoder, laid out for int8 inference.

Deviations from the released TensorFlow layout (all recorded in models/edgeflownet.yaml):
- every stride-2 transposed conv is a conv -> PixelShuffle(2) (ONNX DepthToSpace CRD), because onnxruntime
  has no int8 ConvTranspose; a 3x3 conv to 4*Cout covers a 3x3 or 5x5 stride-2 transposed conv exactly.
  The T4 -> T2 upsampling (the paper's 5x5 transposed conv) is a 1x1 conv -> PixelShuffle, i.e. a 2x2 stride-2
  transposed conv (the 3x3 version cost 0.7 GMAC per 480x352 frame; the 3x3 head after it restores spatial mixing).
  The paper's T2 -> T1 upsampling (7x7 transposed conv) is gone: see the sub-pixel finest scale below.
- the three 7x7 heads are 3x3: 4-output-channel 7x7 heads took ~70% of int8 time (reference section 4).
- the finest scale is a sub-pixel head: T2 (1/2 res) -> 3x3 conv to 16 ch, plus a fixed 3x3 conv that is the
  bilinear x2 upsampling of scale 2 written per output phase, -> DepthToSpace(2). It replaces the T2 -> T1
  upsampling, the full-resolution head and the full-resolution bilinear resize + add, which cost ~5 of 16 ms
  in LiteRT int8 (results/bench/README.md section 4). Scale 3 is still up(scale 2) + increment (eq. 3); the
  fixed upsampling pads with zeros, so it differs from a clamped bilinear resize on the 1-px image border only.
- no BatchNorm: BN ran in inference mode in the release, i.e. a fixed affine already folded into conv bias.
- input scaling (1/255) and the head output scale are constant multiplies folded into the first conv and the
  heads at export, so the exported graph takes raw 0-255 BGR like the release.
- with NetworkSpec.prefilter_sigma_px > 0 (training from 930k samples: 1 px) a fixed Gaussian low-pass of the six
  input channels comes first (Prefilter: edge-replicated borders, separable depthwise, not trained), in training and
  in both exported graphs: real cameras' frames are sharper than any training frame and the network shrank their flow.
- with NetworkSpec.enc1_int8_weights the first conv computes with its weights rounded to the int8 grid (symmetric,
  per output channel, the exporters' rounding) and passes gradients straight through to the float weights: behind
  the prefilter enc1 learned high-gain deblurring kernels whose rounding alone cost int8 Yosemite 0.85 -> 1.00 px
  at step 130000 (results/train/weight-rounding-130000.json). The exports round the same way, so the int8 file's
  enc1 equals the trained one.
- with NetworkSpec.enc1_int8_activations enc1's output (after its ReLU) is rounded to 256 levels per channel over
  [0, the channel's running maximum] in training and evaluation, straight-through gradients: with the weights
  trained rounded, this tensor's int8 rounding was most of what int8 still lost (step 139000, 2x2: Middlebury
  1.789 px int8, 1.671 with only this tensor in float, 1.616 fp32; results/train/activation_quant_probe.py). The
  export equalises enc1's channels to a common range (equalize.py), so its one per-tensor scale is a per-channel
  step there too.
- with NetworkSpec.trunk_int8_activations two more tensors are rounded the same way, per tensor (one range, as the
  int8 graphs quantise them): enc2's output (after its ReLU) and res2's second conv output (signed, before the skip
  add), each to 256 levels with a zero point over [running minimum, running maximum], straight-through gradients.
  With enc1's output trained rounded, these two were what int8 still lost most on (step 143750, 2x2 Middlebury:
  int8 1.785 px; 1.753 with only enc2's output in float, 1.727 with only res2's second conv in float; every other
  tensor within 0.01 of the int8 file). Neither can be equalised: enc2's output also feeds the skip add.
- with NetworkSpec.context_dilations (not in the paper; empty = the paper's layout) one ContextBlock per entry sits
  after res4 at 1/16 resolution: a dilated 3x3 conv and a 1x1 conv with an identity skip, the 1x1 zero-initialised
  so that adding the blocks to trained weights leaves the function unchanged. Why: on its own training mix the
  network kept 0.84 of 40-60 px motion and 0.38 of 60+ px (along the true direction; 10-40 px: 0.98; step 254000), and those
  pixels carry most of dev FlyingChairs' error; the trunk's effective reach at 1/16 is a few cells (~50 px), and a
  dilation-d block adds +-16*d px of context for 7% more MACs per block (results/train/train_bands_probe.py, results/train/context-blocks.md).
- with NetworkSpec.decoder_skips (not in the paper, whose decoder has no encoder-decoder skips) two 1x1 convs
  carry encoder features into the decoder: res3's output (1/8) is added to up3's output before dres3 and res2's
  output (1/4) to up2's output (trunk T4), each followed by a ReLU; both 1x1 convs start at zero, so adding them
  to trained weights leaves the function unchanged (both sums are post-ReLU). Why: on pure translations of real
  photos the 1/2 and full-resolution heads add nothing to the 1/4 scale's flow (EPE 1.83 / 1.81 / 1.81 px at
  25 px, step 288000; results/train/decoder-skips.md): the decoder sees the image only through the 1/16
  bottleneck, so the finer scales have nothing to refine against. +20.7k parameters, two adds.
- with NetworkSpec.frame2_shifts_px = s > 0 (not in the paper; 0 = off, an experimental training branch from
  session 44 that the exporters refuse) frame 2 also enters the first layer as 8 copies displaced by s px
  ((+-s, 0), (0, +-s), (+-s, +-s); edge-replicated), through a zero-initialised 3x3 stride-2 conv whose output is
  added to enc1's before its ReLU (Frame2Shifts), so adding it to trained weights leaves the function unchanged.
  Why: the network stacks both frames as input channels (early fusion, no correlation of separate features), so a
  far match is resolved only at its coarse scales: on pure translations of real frames it misses 20-30 px by
  0.8-1.6 px (median, 192x256 crops; DIS medium 0.07; results/eval/s44-shift-probe.txt), which is the gap between
  plain and pre-aligned 2x2 chunks on dev FlyingChairs (pairs 4-5, whole backgrounds moving 24-27 px). A displaced
  copy brings a 25 px match within ~9 px of one copy, where the first layers match well. +6.9k parameters, +4.0 %
  MACs (7.34 -> 7.63 GMAC per 480x352 frame as 2x2 chunks of 176x240, counted over the conv layers). Tried at 16 px
  for 4500 steps and dropped: the far-shift error did not move (results/train/frame2-shifts.md).
- with NetworkSpec.cost_radius = r > 0 (not in the paper; 0 = off, an experimental training branch from session 46
  that the exporters refuse) a small siamese feature stack (CostVolume: four 3x3 convs, 3 -> 32 -> 48 -> 64 -> 64
  channels, three of stride 2) maps each frame, after the prefilter, to unit-length 64-channel features at 1/8
  resolution, and their correlation over every displacement of up to +-r cells ((2r+1)^2 channels; r = 4: +-32 px)
  enters the trunk twice through zero-initialised 1x1 convs: added to enc3's pre-activation (so res3, res4 and the
  context blocks see it) and to the decoder at 1/8 before dres3 (a short path to the 1/4 head). Adding it to trained
  weights leaves the function unchanged. Why: Frame2Shifts handed the first layer displaced copies and its
  weights still found no far matches in 4500 steps; a cost volume is the explicit matching that PWC-Net and RAFT
  are built on, and with an auxiliary loss on its soft-argmax (train.yaml cost_aux_weight; CostVolume.soft_argmax)
  its features learn to match from the first step instead of waiting for the zero-initialised path to open.
  Tried for 9400 steps and dropped: the 25 px translation probe moved 1.34 -> 1.14 px median, not the 0.7 the
  branch needed; the error is in the 1/4 head's precision, not a coarse match (results/train/cost-volume.md).
- with NetworkSpec.cost_fine_radius = R > 0 as well (not in the paper; an experimental branch from session 47,
  results/train/cost-fine.md) the same stack's 1/4 features (after its second conv) go through one more 3x3 conv to
  unit-length 32-channel features, correlated at 1/4 over +-R cells of 4 px (R = 8: +-32 px, 289 channels); the
  volume and its soft-argmax enter T4, which all three heads read, through a zero-initialised 1x1 conv. Why: the
  1/8 volume quantised the match to 8 px; a 4 px grid read right before the 1/4 head is the finest full-range
  matching that needs no per-pixel warp (a gather, not an EdgeTPU op). Tried for 5650 steps and dropped: the 25 px
  translation probe moved 1.13 -> 1.09 px median (bar 0.7); the volume finds the right 4 px cell but its features
  were not yet sharp enough for sub-cell precision (results/eval/fine_oracle.py, results/train/cost-fine.md).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn


MAX_FRAME2_SHIFT_PX = 64  # NetworkSpec.frame2_shifts_px, px: well inside the smallest chunk side in use (176 px)
MAX_COST_RADIUS = 6  # NetworkSpec.cost_radius, cells at 1/8: +-48 px, (2*6+1)^2 = 169 correlation channels
COST_STRIDE_PX = 8  # CostVolume's grid: one cell is 8 px of the input
MAX_COST_FINE_RADIUS = 8  # NetworkSpec.cost_fine_radius, cells at 1/4: +-32 px, (2*8+1)^2 = 289 correlation channels
COST_FINE_STRIDE_PX = 4  # the fine volume's grid: one cell is 4 px of the input


@dataclass(frozen=True)
class NetworkSpec:
    """Hyper-parameters of the network; the defaults are the shipped model."""

    width: int = 32  # channels after the first conv; the trunk doubles it per stride
    flow_scale: float = 4.0  # px per unit of head output; folded into the heads at export
    input_scale: float = 1.0 / 255.0  # raw 0-255 -> 0-1; folded into conv1 at export
    prefilter_sigma_px: float = 0.0  # fixed Gaussian low-pass of the input frames, sigma px (0 = none; see Prefilter)
    enc1_int8_weights: bool = False  # enc1 computes with int8-rounded weights, straight-through gradients
    enc1_int8_activations: bool = False  # enc1's output rounded to 256 levels per channel, straight-through
    trunk_int8_activations: bool = False  # enc2's output and res2's conv2 output rounded per tensor, straight-through
    context_dilations: tuple[int, ...] = ()  # one ContextBlock after res4 per entry, its dilation (cells at 1/16)
    decoder_skips: bool = False  # res3 -> before dres3 and res2 -> T4 through zero-initialised 1x1 convs
    frame2_shifts_px: int = 0  # > 0: 8 copies of frame 2 displaced by this many px join enc1 (Frame2Shifts); 0 = off
    cost_radius: int = 0  # > 0: a 1/8-resolution cost volume of +-this many cells joins the trunk (CostVolume); 0 = off
    cost_fine_radius: int = 0  # > 0 (needs cost_radius): a 1/4 volume of +-this many 4 px cells feeds T4; 0 = off

    def __post_init__(self) -> None:
        # a checkpoint's spec comes back from torch.save as a list; frozen dataclass: set through object
        object.__setattr__(self, "context_dilations", tuple(int(d) for d in self.context_dilations))
        if any(d < 1 or d > 8 for d in self.context_dilations):
            raise ValueError(f"context_dilations {self.context_dilations}: each dilation must be 1-8")
        object.__setattr__(self, "frame2_shifts_px", int(self.frame2_shifts_px))
        if not 0 <= self.frame2_shifts_px <= MAX_FRAME2_SHIFT_PX:
            raise ValueError(f"frame2_shifts_px {self.frame2_shifts_px}: must be 0-{MAX_FRAME2_SHIFT_PX} px")
        object.__setattr__(self, "cost_radius", int(self.cost_radius))
        if not 0 <= self.cost_radius <= MAX_COST_RADIUS:
            raise ValueError(f"cost_radius {self.cost_radius}: must be 0-{MAX_COST_RADIUS} cells at 1/8")
        object.__setattr__(self, "cost_fine_radius", int(self.cost_fine_radius))
        if not 0 <= self.cost_fine_radius <= MAX_COST_FINE_RADIUS:
            raise ValueError(f"cost_fine_radius {self.cost_fine_radius}: must be 0-{MAX_COST_FINE_RADIUS} cells at 1/4")
        if self.cost_fine_radius and not self.cost_radius:
            raise ValueError(f"cost_fine_radius {self.cost_fine_radius}: needs cost_radius > 0 (it reads the 1/8 "
                             "volume's feature stack at 1/4)")


def _conv(cin: int, cout: int, k: int, stride: int = 1) -> nn.Conv2d:
    return nn.Conv2d(cin, cout, k, stride=stride, padding=k // 2)


class ResidualBlock(nn.Module):
    """Two 3x3 convs with an identity skip: relu(x + conv(relu(conv(x))))."""

    def __init__(self, ch: int) -> None:
        super().__init__()
        self.conv1 = _conv(ch, ch, 3)
        self.conv2 = _conv(ch, ch, 3)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(x + self.conv2(F.relu(self.conv1(x))))


class ContextBlock(nn.Module):
    """relu(x + conv1x1(relu(conv3x3_dilated(x)))): long-range context at 1/16 resolution (see the module doc).

    The 1x1 conv starts at zero, so on x >= 0 (res4's output is post-ReLU) the block starts as the identity."""

    def __init__(self, ch: int, dilation: int) -> None:
        super().__init__()
        self.conv = nn.Conv2d(ch, ch, 3, padding=dilation, dilation=dilation)
        self.mix = nn.Conv2d(ch, ch, 1)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(x + self.mix(F.relu(self.conv(x))))


class DecoderSkip(nn.Conv2d):
    """relu(x + conv1x1(feature)): an encoder feature carried into the decoder (see the module doc).

    A Conv2d subclass so that its weights keep the plain names skip3.weight / skip3.bias, and a module of its own so
    that the exported ONNX names its ops /net/skip3/...: the quantiser finds the flow tail by the net-level node
    names (/net/Add, /net/Add_1: quantize.FLOW_TAIL_PRODUCERS), which net-level adds here would renumber."""

    def __init__(self, ch: int) -> None:
        super().__init__(ch, ch, 1)

    def forward(self, x: torch.Tensor, feature: torch.Tensor) -> torch.Tensor:  # type: ignore[override]
        return F.relu(x + super().forward(feature))


def shift_replicate(x: torch.Tensor, dx: int, dy: int) -> torch.Tensor:
    """out[..., y, x] = x[..., clamp(y + dy), clamp(x + dx)]: the image moved by (-dx, -dy) px with edge-replicated
    borders, written as slices and concatenations (plain graph ops, like Prefilter's padding)."""
    if dx > 0:
        x = torch.cat([x[..., dx:]] + [x[..., -1:]] * dx, dim=3)
    elif dx < 0:
        x = torch.cat([x[..., :1]] * -dx + [x[..., :dx]], dim=3)
    if dy > 0:
        x = torch.cat([x[..., dy:, :]] + [x[..., -1:, :]] * dy, dim=2)
    elif dy < 0:
        x = torch.cat([x[..., :1, :]] * -dy + [x[..., :dy, :]], dim=2)
    return x


def frame2_offsets(shift_px: int) -> tuple[tuple[int, int], ...]:
    """The 8 (dx, dy) displacements of Frame2Shifts: the axes and the diagonals of a square of half-side shift_px."""
    s = int(shift_px)
    return ((s, 0), (-s, 0), (0, s), (0, -s), (s, s), (-s, s), (s, -s), (-s, -s))


class Frame2Shifts(nn.Module):
    """enc1's pre-activation plus a 3x3 stride-2 conv over 8 displaced copies of frame 2 (see the module doc).

    Copy k holds frame 2 sampled at x + d_k, so a pixel of frame 1 that moves by about d_k lines up with its match
    in copy k; the conv's weights start at zero (identity when added to trained weights). A 3x3 stride-2 conv with
    padding 1 samples the same output grid as enc1's 7x7 stride-2 conv with padding 3. A module of its own so that
    its ops are named /net/shift2/... and the net-level node names the quantiser looks for stay as they are."""

    def __init__(self, width: int, shift_px: int) -> None:
        super().__init__()
        self.offsets = frame2_offsets(shift_px)
        self.conv = nn.Conv2d(3 * len(self.offsets), width, 3, stride=2, padding=1)

    def copies(self, enc1_input: torch.Tensor) -> torch.Tensor:
        """(B,6,H,W) enc1 input -> (B,24,H,W): frame 2 (channels 3-5) displaced by each offset."""
        f2 = enc1_input[:, 3:6]
        return torch.cat([shift_replicate(f2, dx, dy) for dx, dy in self.offsets], dim=1)

    def forward(self, pre: torch.Tensor, enc1_input: torch.Tensor, int8_weights: bool = False) -> torch.Tensor:
        w = int8_weights_straight_through(self.conv.weight) if int8_weights else self.conv.weight
        return pre + F.conv2d(self.copies(enc1_input), w, self.conv.bias, stride=2, padding=1)


def correlate(f1: torch.Tensor, f2: torch.Tensor, radius: int) -> torch.Tensor:
    """(B,C,h,w) features of frame 1 and frame 2 -> (B,(2r+1)^2,h,w): channel k = (dy + r) * (2r+1) + (dx + r) holds
    sum_c f1[c, y, x] * f2[c, y + dy, x + dx], zero where (x + dx, y + dy) falls outside frame 2 (zero padding).

    Computed as one batched matrix product per output row against the 2r+1 padded rows of frame 2 it can reach,
    from which the band |x' - x| <= r is read out: 10x faster in training than one product and channel sum per
    displacement (17x17 at 48x64 cells: 0.29 against 3.2 s forward + backward, bf16, 2 threads), with the same
    values. The graph builders would write it as slices, products and channel sums (the exporters refuse the
    volume for now)."""
    r = int(radius)
    b, c, h, w = f1.shape
    n, wp = 2 * r + 1, w + 2 * r
    f2p = F.pad(f2, (r, r, r, r))
    rows = f2p.unfold(2, h, 1).permute(0, 4, 1, 2, 3).reshape(b * h, c, n * wp)  # [y][c, dy * wp + x']
    full = torch.bmm(f1.permute(0, 2, 3, 1).reshape(b * h, w, c), rows)  # [y][x, dy * wp + x']
    band = full.as_strided((b * h, w, n, n), (w * n * wp, n * wp + 1, wp, 1))  # [y][x, dy, dx] at x' = x + dx
    return band.reshape(b, h, w, n * n).permute(0, 3, 1, 2)


def cost_displacements_px(radius: int, cell_px: int = COST_STRIDE_PX) -> torch.Tensor:
    """((2r+1)^2, 2) [dx, dy] px of correlate's channels, in its channel order (one cell = cell_px)."""
    r = int(radius)
    d = torch.arange(-r, r + 1, dtype=torch.float32) * cell_px
    dy, dx = torch.meshgrid(d, d, indexing="ij")
    return torch.stack([dx.reshape(-1), dy.reshape(-1)], dim=1)


def soft_argmax_px(cost: torch.Tensor, log_temperature: torch.Tensor, radius: int, cell_px: int) -> torch.Tensor:
    """(B,(2r+1)^2,h,w) correlation -> (B,2,h,w) flow px: correlate's displacements (cells of cell_px) weighted by
    softmax(cost * exp(log_temperature)) over the channels."""
    p = torch.softmax(cost.float() * log_temperature.exp(), dim=1)
    d = cost_displacements_px(radius, cell_px).to(p.device)
    return torch.einsum("bkhw,kc->bchw", p, d)


class CostVolume(nn.Module):
    """Siamese features at 1/8 and their correlation over +-radius cells, injected into the trunk (see the module doc).

    A module of its own so that its ops are named /net/cost/... and the net-level node names the quantiser looks
    for stay as they are. The injections start at zero (identity when added to trained weights); the features
    train from scratch, pulled by the auxiliary soft-argmax loss (train.cost_aux_loss) before the injections open."""

    def __init__(self, trunk_ch: int, radius: int, fine_radius: int = 0) -> None:
        super().__init__()
        self.radius = int(radius)
        self.fine_radius = int(fine_radius)
        self.feat = nn.ModuleList([_conv(3, 32, 3, 2), _conv(32, 48, 3, 2), _conv(48, 64, 3, 2), _conv(64, 64, 3)])
        n = (2 * self.radius + 1) ** 2
        self.inject_enc = nn.Conv2d(n, trunk_ch, 1)  # into enc3's pre-activation (1/8)
        self.inject_dec = nn.Conv2d(n, trunk_ch, 1)  # into the decoder at 1/8, before dres3
        self.log_temperature = nn.Parameter(torch.tensor(float(np.log(10.0))))  # soft-argmax sharpness
        if self.fine_radius:  # the 1/4 volume (session 47, results/train/cost-fine.md)
            self.fine_feat = _conv(48, 32, 3)  # on the stack's 1/4 features (after feat[1])
            nf = (2 * self.fine_radius + 1) ** 2
            self.inject_fine = nn.Conv2d(nf + 2, trunk_ch // 2, 1)  # volume + its soft-argmax -> T4 (1/4)
            self.log_temperature_fine = nn.Parameter(torch.tensor(float(np.log(10.0))))

    def features(self, frames: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """(N,3,H,W) prefiltered 0-1 frames -> (N,64,H/8,W/8) unit-length features (cosine correlation), and with a
        fine volume (N,32,H/4,W/4) unit-length features at 1/4 (else None)."""
        y = frames
        fine = None
        for i, conv in enumerate(self.feat):
            y = conv(y)
            if i < len(self.feat) - 1:
                y = F.relu(y)
            if i == 1 and self.fine_radius:
                fine = self.fine_feat(y)
                fine = F.normalize(fine.float(), dim=1, eps=1e-6).to(fine.dtype)
        return F.normalize(y.float(), dim=1, eps=1e-6).to(y.dtype), fine

    def volumes(self, enc1_input: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor | None]:
        """(B,6,H,W) enc1 input (both frames, prefiltered) -> (B,(2r+1)^2,H/8,W/8) correlation in [-1, 1], and with
        a fine volume (B,(2R+1)^2,H/4,W/4) over +-R cells of COST_FINE_STRIDE_PX (else None)."""
        b = enc1_input.shape[0]
        f, fine = self.features(torch.cat([enc1_input[:, :3], enc1_input[:, 3:6]], dim=0))
        cost_fine = correlate(fine[:b], fine[b:], self.fine_radius) if fine is not None else None
        return correlate(f[:b], f[b:], self.radius), cost_fine

    def forward(self, enc1_input: torch.Tensor) -> torch.Tensor:
        """(B,6,H,W) enc1 input -> the 1/8 volume (B,(2r+1)^2,H/8,W/8) (volumes() has both)."""
        return self.volumes(enc1_input)[0]

    def soft_argmax(self, cost: torch.Tensor) -> torch.Tensor:
        """(B,(2r+1)^2,h,w) correlation -> (B,2,h,w) flow px: the displacements weighted by softmax(cost * t)."""
        return soft_argmax_px(cost, self.log_temperature, self.radius, COST_STRIDE_PX)

    def soft_argmax_fine(self, cost_fine: torch.Tensor) -> torch.Tensor:
        """The fine volume's soft-argmax, (B,2,H/4,W/4) flow px (its own temperature and 4 px cells)."""
        return soft_argmax_px(cost_fine, self.log_temperature_fine, self.fine_radius, COST_FINE_STRIDE_PX)

    def into_t4(self, t4: torch.Tensor, cost_fine: torch.Tensor) -> torch.Tensor:
        """T4 (the decoder at 1/4, which all three heads read) plus the fine volume and its soft-argmax (in units
        of its reach, so both inputs are O(1)) through a zero-initialised 1x1 conv."""
        reach = float(COST_FINE_STRIDE_PX * self.fine_radius)
        x = torch.cat([cost_fine, self.soft_argmax_fine(cost_fine) / reach], dim=1).to(t4.dtype)
        return F.relu(t4 + self.inject_fine(x))

    def into_encoder(self, pre: torch.Tensor, cost: torch.Tensor) -> torch.Tensor:
        return pre + self.inject_enc(cost.to(pre.dtype))

    def into_decoder(self, x: torch.Tensor, cost: torch.Tensor) -> torch.Tensor:
        return F.relu(x + self.inject_dec(cost.to(x.dtype)))


class UpConv(nn.Module):
    """Stride-2 upsampling: conv kxk to 4*cout, PixelShuffle(2), ReLU (int8-friendly transposed conv)."""

    def __init__(self, cin: int, cout: int, k: int = 3) -> None:
        super().__init__()
        self.conv = _conv(cin, 4 * cout, k)
        self.shuffle = nn.PixelShuffle(2)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(self.shuffle(self.conv(x)))


def gaussian_taps(sigma_px: float) -> np.ndarray:
    """Normalised 1-D Gaussian taps of radius ceil(2 sigma) px (at least 1): 5 taps at sigma 1."""
    r = max(1, int(np.ceil(2.0 * sigma_px)))
    x = np.arange(-r, r + 1, dtype=np.float64)
    g = np.exp(-x * x / (2.0 * sigma_px * sigma_px))
    return (g / g.sum()).astype(np.float32)


class Prefilter(nn.Module):
    """Fixed Gaussian low-pass of the 6 input channels (separable depthwise conv, edge-replicated borders, not
    trained; the ONNX int8 export keeps it fp32: quantize.PREFILTER_PREFIX).

    Why: the training frames (magnified photo crops, compressed video, rendered scenes) are all smoother than
    the dev benchmark's: the Laplacian/gradient ratio is 0.12-0.18 there against 0.23-0.26 on flow-dev's FlyingChairs,
    Middlebury and Yosemite frames, and the network shrinks the flow of sharper frames: on Yosemite's slow
    pixels it returned 0.49 of the motion, 0.90 once both frames were blurred with sigma 1.5 px and 0.29 once
    sharpened (results/train/prefilter_probe.py, 922k samples). A fixed low-pass in front makes every input as
    smooth as the training frames, whatever the camera's optics and sharpening; measured on the same weights
    (fp32 full, sigma 1 px, edge-replicated): dev Middlebury 2.29 -> 1.64 px, Yosemite 1.08 -> 0.87,
    FlyingChairs 3.41 -> 3.33, held-out parallax 1.137 -> 1.147. Edge replication rather than zero padding: a
    zero border is a dark static frame edge in both images (FlyingChairs 3.40 with it). The weights are a
    non-persistent buffer, rebuilt from the spec, so checkpoints without a prefilter load unchanged.
    """

    def __init__(self, sigma_px: float, channels: int = 6) -> None:
        super().__init__()
        g = torch.from_numpy(gaussian_taps(sigma_px))
        self.radius = (g.numel() - 1) // 2
        # separable: a 1xk then a kx1 pass (2k taps instead of k*k; the same Gaussian)
        self.register_buffer("weight_x", g[None, None, None, :].repeat(channels, 1, 1, 1), persistent=False)
        self.register_buffer("weight_y", g[None, None, :, None].repeat(channels, 1, 1, 1), persistent=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        r = self.radius  # replicate padding as slices + concatenation: a plain ONNX graph, like the TFLite one
        x = torch.cat([x[..., :1]] * r + [x] + [x[..., -1:]] * r, dim=3)
        x = torch.cat([x[..., :1, :]] * r + [x] + [x[..., -1:, :]] * r, dim=2)
        x = F.conv2d(x, self.weight_x.to(x.dtype), groups=x.shape[1])
        return F.conv2d(x, self.weight_y.to(x.dtype), groups=x.shape[1])


def round_to_int8_grid(w: torch.Tensor) -> torch.Tensor:
    """Conv weights (Cout,Cin,k,k) -> nearest of 255 levels per output channel, step max|w|/127: the symmetric
    per-channel int8 rounding of the ONNX and TFLite exports (the largest weight of each channel is kept exactly,
    so rounding twice changes nothing)."""
    s = w.detach().abs().amax(dim=(1, 2, 3), keepdim=True).clamp_min(1e-12) / 127.0
    return torch.round(w.detach() / s) * s


def int8_weights_straight_through(w: torch.Tensor) -> torch.Tensor:
    """round_to_int8_grid(w) in the forward pass, the identity in the backward pass (straight-through estimator)."""
    return w + (round_to_int8_grid(w) - w).detach()


ACT_RANGE_DECAY = 0.001  # per training batch: the running range is max(this batch's maximum, range * (1 - this))


def uint8_activations_straight_through(y: torch.Tensor, range_c: torch.Tensor) -> torch.Tensor:
    """(B,C,H,W) non-negative y -> nearest of 256 levels on [0, range_c] per channel (values above clip to it) in the
    forward pass, the identity in the backward pass; computed in fp32 (bf16 cannot hold 256 levels exactly)."""
    step = (range_c.float().clamp_min(1e-6) / 255.0)[None, :, None, None]
    yf = y.float()
    q = torch.minimum(torch.round(yf.detach() / step), torch.full_like(step, 255.0)) * step
    return (yf + (q - yf.detach())).to(y.dtype)


def uint8_per_tensor_straight_through(y: torch.Tensor, lo_hi: torch.Tensor) -> torch.Tensor:
    """y -> nearest of 256 levels of the asymmetric uint8 grid over [lo, hi] (widened to contain 0, zero point
    rounded so that 0 is exact: onnxruntime's and LiteRT's per-tensor activation rounding; values outside clip) in
    the forward pass, the identity in the backward pass; computed in fp32."""
    lo = lo_hi[0].double().clamp(max=0.0)  # the scale and zero point in float64, as onnxruntime computes them
    hi = lo_hi[1].double().clamp(min=0.0)
    scale64 = ((hi - lo) / 255.0).clamp_min(1e-8)
    zero_point = torch.round(-lo / scale64).clamp(0.0, 255.0).float()
    scale = scale64.float()
    yf = y.float()
    q = (torch.clamp(torch.round(yf.detach() / scale) + zero_point, 0.0, 255.0) - zero_point) * scale
    return (yf + (q - yf.detach())).to(y.dtype)


TRUNK_ROUNDED_TENSORS = ("enc2", "res2_conv2")  # spec.trunk_int8_activations: buffers <name>_act_range = [lo, hi]


class EdgeFlowNet(nn.Module):
    """(B,6,H,W) raw 0-255 BGR pair, H,W % 16 == 0 -> list of 3 (B,4,h,w) [flow x, flow y, unc x, unc y] in px.

    Scales are 1/4, 1/2, 1 of the input; each is the bilinear upsampling of the previous plus an increment
    (paper eq. 2-3). Flow values are full-resolution px at every scale.
    """

    def __init__(self, spec: NetworkSpec = NetworkSpec()) -> None:
        super().__init__()
        self.spec = spec
        c = spec.width
        self.enc1 = _conv(6, c, 7, 2)  # /2, 32
        self.enc2 = _conv(c, 2 * c, 5, 2)  # /4, 64
        self.res2 = ResidualBlock(2 * c)
        self.enc3 = _conv(2 * c, 4 * c, 3, 2)  # /8, 128
        self.res3 = ResidualBlock(4 * c)
        self.enc4 = _conv(4 * c, 8 * c, 3, 2)  # /16, 256
        self.res4 = ResidualBlock(8 * c)
        self.context = nn.ModuleList(ContextBlock(8 * c, d) for d in spec.context_dilations)
        self.up3 = UpConv(8 * c, 4 * c)  # /8, 128
        if spec.decoder_skips:  # zero-initialised in _init_weights: identity when added to trained weights
            self.skip3 = DecoderSkip(4 * c)  # res3 (/8) -> the decoder at /8
            self.skip2 = DecoderSkip(2 * c)  # res2 (/4) -> T4
        self.dres3 = ResidualBlock(4 * c)
        self.up2 = UpConv(4 * c, 2 * c)  # /4, 64: trunk T4
        self.head1 = _conv(2 * c, 4, 3)
        self.up1 = UpConv(2 * c, c, k=1)  # /2, 32: T2
        self.head2 = _conv(c, 4, 3)
        self.head3 = _conv(c, 16, 3)  # /2 -> 4 ch at /1 through DepthToSpace: the scale-3 increment
        self.head3_up = _bilinear_subpixel_conv(4)  # fixed: bilinear x2 of scale 2 as 16 phase channels at /2
        self.prefilter = Prefilter(spec.prefilter_sigma_px) if spec.prefilter_sigma_px > 0 else None
        if spec.frame2_shifts_px:  # zero-initialised in _init_weights
            self.shift2 = Frame2Shifts(c, spec.frame2_shifts_px)
        if spec.cost_radius:  # injections zero-initialised in _init_weights
            self.cost = CostVolume(4 * c, spec.cost_radius, spec.cost_fine_radius)
        if spec.enc1_int8_activations:  # saved with the weights: evaluation and resumes use the trained range
            self.register_buffer("enc1_act_range", torch.zeros(c))
        if spec.trunk_int8_activations:
            for name in TRUNK_ROUNDED_TENSORS:
                self.register_buffer(f"{name}_act_range", torch.zeros(2))
        self._init_weights()

    def _init_weights(self) -> None:
        """He init for every conv: PyTorch's default init shrinks the signal ~2x per layer in this BN-free trunk
        (measured: std 0.29 after conv1, 0.015 at the bottleneck), which kept the first run at zero flow."""
        for m in self.modules():
            if isinstance(m, nn.Conv2d) and m.weight.requires_grad:
                nn.init.kaiming_normal_(m.weight, mode="fan_in", nonlinearity="relu")
                nn.init.zeros_(m.bias)
        for block in (self.res2, self.res3, self.res4, self.dres3):
            with torch.no_grad():
                block.conv2.weight.mul_(0.2)  # near-identity residuals
        for head in (self.head1, self.head2, self.head3):
            nn.init.zeros_(head.bias)
            with torch.no_grad():
                head.weight.mul_(0.1)
        for block in self.context:
            with torch.no_grad():
                block.mix.weight.zero_()  # identity at start: trained weights keep their function
        if self.spec.decoder_skips:
            for skip in (self.skip3, self.skip2):
                nn.init.zeros_(skip.weight)  # no contribution at start: trained weights keep their function
                nn.init.zeros_(skip.bias)
        if self.spec.frame2_shifts_px:
            nn.init.zeros_(self.shift2.conv.weight)  # no contribution at start: trained weights keep their function
            nn.init.zeros_(self.shift2.conv.bias)
        if self.spec.cost_radius:
            injections = [self.cost.inject_enc, self.cost.inject_dec]
            if self.spec.cost_fine_radius:
                injections.append(self.cost.inject_fine)
            for inj in injections:
                nn.init.zeros_(inj.weight)  # no contribution at start: trained weights keep their function
                nn.init.zeros_(inj.bias)

    def enc1_input(self, x: torch.Tensor) -> torch.Tensor:
        """What enc1 sees of raw (B,6,H,W) frames: the input scale, then the prefilter when there is one."""
        if self.spec.input_scale != 1.0:  # Python-level: an exported net with folded scales traces no multiply
            x = x * self.spec.input_scale
        return self.prefilter(x) if self.prefilter is not None else x

    def _enc1(self, x: torch.Tensor) -> torch.Tensor:
        """enc1's pre-activation of its input x (enc1_input), with Frame2Shifts' term when the spec has one."""
        if not self.spec.enc1_int8_weights:
            y = self.enc1(x)
        else:
            y = F.conv2d(x, int8_weights_straight_through(self.enc1.weight), self.enc1.bias,
                         stride=self.enc1.stride, padding=self.enc1.padding)
        if self.spec.frame2_shifts_px:
            y = self.shift2(y, x, int8_weights=self.spec.enc1_int8_weights)
        return y

    def _enc1_activations(self, y: torch.Tensor) -> torch.Tensor:
        """relu(enc1) as the int8 graph sees it: with enc1_int8_activations, rounded per channel over the running
        range: the largest per-channel value of recent training batches, forgotten at ACT_RANGE_DECAY per batch.

        Why a decaying maximum and not an average of batch maxima: the export's range is the maximum over 64
        calibration pairs; an average of batch maxima came to 0.61-0.89x of it (median 0.79) at step 140250, a
        finer step than the int8 file's."""
        if not self.spec.enc1_int8_activations:
            return y
        r = self.enc1_act_range
        if self.training:
            with torch.no_grad():
                m = y.detach().float().amax(dim=(0, 2, 3))
                r.copy_(torch.maximum(m, r * (1.0 - ACT_RANGE_DECAY)))
        if not bool((r > 0).any()):  # never trained with it: nothing to round to (a dead channel stays at 0)
            return y
        return uint8_activations_straight_through(y, r)

    def _round_per_tensor(self, name: str, y: torch.Tensor) -> torch.Tensor:
        """y rounded as the int8 graph rounds that tensor (spec.trunk_int8_activations): over its running range,
        [min, max] of recent training batches, both forgotten at ACT_RANGE_DECAY per batch (as enc1's)."""
        r = getattr(self, f"{name}_act_range")
        if self.training:
            with torch.no_grad():
                yd = y.detach().float()
                r[0] = torch.minimum(yd.amin(), r[0] * (1.0 - ACT_RANGE_DECAY))
                r[1] = torch.maximum(yd.amax(), r[1] * (1.0 - ACT_RANGE_DECAY))
        if not bool(r[1] > r[0]):  # never trained with it: nothing to round to
            return y
        return uint8_per_tensor_straight_through(y, r)

    def _res2(self, x: torch.Tensor) -> torch.Tensor:
        if not self.spec.trunk_int8_activations:
            return self.res2(x)
        h = self.res2.conv2(F.relu(self.res2.conv1(x)))
        return F.relu(x + self._round_per_tensor("res2_conv2", h))

    def forward(self, x: torch.Tensor) -> list[torch.Tensor]:
        return self.forward_with_cost(x)[0]

    def forward_with_cost(self, x: torch.Tensor) -> tuple[list[torch.Tensor], torch.Tensor | None]:
        """forward's 3 scales, and the cost volume (B,(2r+1)^2,H/8,W/8) when the spec has one (else None): the
        trainer's auxiliary loss reads its soft-argmax (CostVolume.soft_argmax)."""
        outs, cost, _ = self.forward_with_costs(x)
        return outs, cost

    def forward_with_costs(self, x: torch.Tensor) -> tuple[list[torch.Tensor], torch.Tensor | None,
                                                            torch.Tensor | None]:
        """forward_with_cost's, and the fine volume (B,(2R+1)^2,H/4,W/4) when the spec has one (else None)."""
        xin = self.enc1_input(x)
        cost, cost_fine = self.cost.volumes(xin) if self.spec.cost_radius else (None, None)
        x = self._enc1_activations(F.relu(self._enc1(xin)))
        x = F.relu(self.enc2(x))
        if self.spec.trunk_int8_activations:
            x = self._round_per_tensor("enc2", x)
        x = s2 = self._res2(x)
        pre3 = self.enc3(x)
        if cost is not None:
            pre3 = self.cost.into_encoder(pre3, cost)
        x = s3 = self.res3(F.relu(pre3))
        x = self.res4(F.relu(self.enc4(x)))
        for block in self.context:
            x = block(x)
        x = self.up3(x)
        if self.spec.decoder_skips:
            x = self.skip3(x, s3)
        if cost is not None:
            x = self.cost.into_decoder(x, cost)
        x = self.dres3(x)
        t4 = self.up2(x)
        if self.spec.decoder_skips:
            t4 = self.skip2(t4, s2)
        if cost_fine is not None:
            t4 = self.cost.into_t4(t4, cost_fine)
        out1 = self._head(self.head1, t4)
        t2 = self.up1(t4)
        out2 = _up2(out1) + self._head(self.head2, t2)
        out3 = F.pixel_shuffle(self.head3_up(out2) + self._head(self.head3, t2), 2)
        return [out1, out2, out3], cost, cost_fine

    def _head(self, head: nn.Conv2d, t: torch.Tensor) -> torch.Tensor:
        y = head(t)
        return y * self.spec.flow_scale if self.spec.flow_scale != 1.0 else y


def _bilinear_subpixel_conv(ch: int) -> nn.Conv2d:
    """Frozen 3x3 conv ch -> 4*ch whose PixelShuffle(2) is the bilinear x2 upsampling (half-pixel centres).

    Output phase (ry, rx) of channel c (PixelShuffle order c*4 + 2*ry + rx) mixes rows i-1, i (ry=0) or i, i+1
    (ry=1) with weights 0.25/0.75, and the same for columns.
    """
    conv = nn.Conv2d(ch, 4 * ch, 3, padding=1)
    taps = (torch.tensor([0.25, 0.75, 0.0]), torch.tensor([0.0, 0.75, 0.25]))
    with torch.no_grad():
        conv.weight.zero_()
        conv.bias.zero_()
        for c in range(ch):
            for ry in range(2):
                for rx in range(2):
                    conv.weight[c * 4 + 2 * ry + rx, c] = torch.outer(taps[ry], taps[rx])
    conv.weight.requires_grad_(False)
    conv.bias.requires_grad_(False)
    return conv


def _up2(x: torch.Tensor) -> torch.Tensor:
    """Bilinear x2 upsampling, half-pixel centres; values are not rescaled (already full-res px)."""
    return F.interpolate(x, scale_factor=2.0, mode="bilinear", align_corners=False)


class ExportWrapper(nn.Module):
    """Inference graph for ONNX/TFLite: (B,6,H,W) 0-255 float -> (B,4,H,W) finest scale only.

    Constant multiplies are folded into conv weights so the graph has none at full resolution.
    """

    def __init__(self, net: EdgeFlowNet) -> None:
        super().__init__()
        import copy

        self.net = copy.deepcopy(net).eval()
        s = self.net.spec
        with torch.no_grad():
            if s.enc1_int8_weights:  # what the net computed in training; the int8 exporters' rounding is then a no-op
                self.net.enc1.weight.copy_(round_to_int8_grid(self.net.enc1.weight))
            self.net.enc1.weight.mul_(s.input_scale)  # zero padding: folding the scale is exact
            for head in (self.net.head1, self.net.head2, self.net.head3):
                head.weight.mul_(s.flow_scale)
                head.bias.mul_(s.flow_scale)
        self.net.spec = NetworkSpec(width=s.width, flow_scale=1.0, input_scale=1.0,
                                    prefilter_sigma_px=s.prefilter_sigma_px,
                                    context_dilations=s.context_dilations,
                                    decoder_skips=s.decoder_skips)  # enc1 already rounded: plain conv
        for name in ("enc1", *TRUNK_ROUNDED_TENSORS):  # the int8 graphs' calibration rounds those tensors
            self.net._buffers.pop(f"{name}_act_range", None)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net(x)[-1]


def count_parameters(net: nn.Module) -> int:
    """Number of trainable parameters."""
    return sum(p.numel() for p in net.parameters() if p.requires_grad)
