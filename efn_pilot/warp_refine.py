"""A second pass on the frame pair with frame 2 warped by the first pass's flow: the residual motion it measures is
small, where the network is precise, and is added back where the first flow is fast.

Why: the network's error grows with the motion it has to find in one go (pure translations of real frames, session
27: 0.77 px EPE at 15 px, 1.83 at 25, 7.2 at 40), while on small motion it beats DIS medium (held-out real stereo
pairs, pixels under 10 px: 2.0 vs 2.6 px). Warping frame 2 back by the first estimate leaves only its error to find,
which is mostly small. Per pixel the result is

    F = F0 + w * R,   R = network(frame1, frame2 sampled at x + F0),   w = clip((|F0| - lo) / (hi - lo), 0, 1)

with |F0| in px of the work frame. The gate keeps the first flow where it is slow: there the residual pass only adds
the network's own noise twice (flow-dev Yosemite, slow motion and a black sky: 0.73 -> 0.91 px ungated, 0.73 gated
at 4-8 px). Measured on the shipped int8 ONNX, 2x2 chunks, session 28 (runs of efn-pilot eval, "+refine" configs):
see results/eval/ and models/README.md. Cost: one more chunked inference per frame (2x the network time) plus one
remap of the work frame.

The uncertainty is blended with the same weight (the residual pass's uncertainty where its flow is used).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np

from .coarse_fusion import speed_ramp
from .types import ConfigError, SourceError

if TYPE_CHECKING:
    from .estimator import FlowEstimator

DEFAULT_GATE_LO_PX = 4.0  # below this first-pass speed (work-frame px) the first flow is kept as is
DEFAULT_GATE_HI_PX = 8.0  # from this first-pass speed on the residual is added in full


@dataclass(frozen=True)
class WarpRefinement:
    """The gate band, px of the work frame (the frame the network's chunks are cut from)."""

    gate_lo_px: float = DEFAULT_GATE_LO_PX
    gate_hi_px: float = DEFAULT_GATE_HI_PX

    def __post_init__(self) -> None:
        lo, hi = self.gate_lo_px, self.gate_hi_px
        if not (np.isfinite(lo) and np.isfinite(hi) and 0.0 <= lo < hi <= 1000.0):
            raise ConfigError(f"warp refinement gate {lo}-{hi} px: need 0 <= refine_gate_lo_px < refine_gate_hi_px "
                              "<= 1000")

    def weight(self, flow_px: np.ndarray) -> np.ndarray:
        """(H,W,2) first-pass flow, work px -> (H,W,1) float32 weight of the residual in [0, 1]."""
        return speed_ramp(flow_px, self.gate_lo_px, self.gate_hi_px)


def pixel_grid(h: int, w: int) -> np.ndarray:
    """(h, w, 2) float32 pixel coordinates (x, y) of every pixel: the identity map for cv2.remap."""
    gx, gy = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    return np.ascontiguousarray(np.stack([gx, gy], axis=-1))


def scale_xy(field: np.ndarray, sx: float, sy: float) -> np.ndarray:
    """(H,W,2) float32 field with x times sx and y times sy, as a new array (cv2.multiply by a per-channel scalar:
    0.06 ms at 480x352 where numpy's broadcast over the last axis of 2 took 1.3 ms on a 2-core EPYC)."""
    return cv2.multiply(np.ascontiguousarray(field, np.float32), (float(sx), float(sy), 0.0, 0.0))


def warp_backward(img: np.ndarray, flow_px: np.ndarray, grid: np.ndarray | None = None) -> np.ndarray:
    """img sampled at x + flow(x) (bilinear, edge-replicated): frame 2 brought back onto frame 1 by the flow.

    grid: pixel_grid of img's shape, reused between calls (one (H,W,2) map: one add and one remap, no per-axis
    copies)."""
    h, w = flow_px.shape[:2]
    if img.shape[:2] != (h, w):
        raise ValueError(f"warp: image {img.shape[:2]} and flow {flow_px.shape[:2]} differ in size")
    if grid is None or grid.shape[:2] != (h, w):
        grid = pixel_grid(h, w)
    return cv2.remap(img, grid + flow_px, None, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)


class WarpRefinedEstimator:
    """A FlowEstimator (or CoarseFusedEstimator) followed by the warped residual pass (see the module docstring).

    Same interface as FlowEstimator (estimate, working_grid, work_hw, backend, layout, last_timings_ms). The residual
    pass runs the first pass's backend and chunk layout on the work-size frames, so a fixed-shape TFLite file takes
    it as it takes the first, on the work-size frames the first pass made. last_timings_ms sums both passes; the warp
    goes to "chunk"."""

    def __init__(self, first: "FlowEstimator", refinement: WarpRefinement = WarpRefinement()) -> None:
        from .estimator import FlowEstimator

        self.first = first
        self.refinement = refinement
        self.backend = first.backend
        self.layout = first.layout
        self._base = getattr(first, "fine", first)  # a CoarseFusedEstimator's chunked pass
        self.residual = FlowEstimator(first.backend, first.layout, None, interpolation=self._base.interpolation)
        self._grid: np.ndarray | None = None  # pixel_grid of the work size
        self.last_timings_ms: dict[str, float] = dict(first.last_timings_ms)

    @property
    def work_hw(self) -> tuple[int, int] | None:
        """The first pass's work size (H, W) px, None = input resolution."""
        return self.first.work_hw

    def working_grid(self, height: int, width: int, grid_width_px: int) -> tuple[int, int]:
        """The grid the behaviours get (the first pass's; the refined flow is box-averaged onto it)."""
        return self.first.working_grid(height, width, grid_width_px)

    def estimate(self, img1_u8: np.ndarray, img2_u8: np.ndarray,
                 out_hw: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(H,W,3) u8 x2 -> (flow, unc) (H,W,2) float32 px, or box-averaged onto an out_hw grid (px of (H,W))."""
        from .estimator import _resize_pair, as_bgr

        a, b = as_bgr(img1_u8, "img1"), as_bgr(img2_u8, "img2")
        if a.shape != b.shape:
            raise SourceError(f"frames differ in size: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]} (WxH)")
        h, w = a.shape[:2]
        work = tuple(self.first.work_hw or (h, w))
        flow0, unc0 = self.first.estimate(img1_u8, img2_u8, out_hw=work)  # on the work grid, px of the input
        t_first = dict(self.first.last_timings_ms)
        t0 = time.perf_counter() * 1e3
        kx, ky = work[1] / w, work[0] / h  # input px -> work px
        flow0 = scale_xy(flow0, kx, ky)
        wa, wb = self._base.last_work_pair or (a, b)  # the work-size copies the first pass made (no resize again)
        if self._grid is None or self._grid.shape[:2] != work:
            self._grid = pixel_grid(*work)
        warped = warp_backward(wb, flow0, self._grid)
        t_warp = time.perf_counter() * 1e3 - t0
        target = tuple(out_hw) if out_hw is not None else (h, w)
        on_grid = out_hw is not None and target != work
        # on a behaviours' grid: the residual is decoded straight onto it (pooled in the backend) and blended there,
        # as the coarse pass is, with the gate taken from the first flow's box average (a second full-size decode, a
        # full-size blend and a box average cost ~5 ms more host work per frame in a session-29 probe, TFLite 2x2 at
        # 480x352 on a 2-core EPYC; the per-axis scaling by cv2.multiply took the rest of the 20 -> 5.7 ms)
        res, res_unc = self.residual.estimate(wa, warped, out_hw=target if on_grid else None)
        t1 = time.perf_counter() * 1e3
        if on_grid:
            flow0, unc0 = _resize_pair(flow0, unc0, target, area=True)  # type: ignore[arg-type]
        unc0 = scale_xy(unc0, kx, ky)
        g = self.refinement.weight(flow0)
        flow = scale_xy(flow0 + g * res, 1.0 / kx, 1.0 / ky)  # back to px of the input
        unc = scale_xy(unc0 + g * (res_unc - unc0), 1.0 / kx, 1.0 / ky)
        if flow.shape[:2] != target:
            flow, unc = _resize_pair(flow, unc, target, area=out_hw is not None)  # type: ignore[arg-type]
        t_res = self.residual.last_timings_ms
        self.last_timings_ms = {k: t_first.get(k, 0.0) + t_res.get(k, 0.0) for k in t_first}
        self.last_timings_ms["chunk"] = self.last_timings_ms.get("chunk", 0.0) + t_warp
        self.last_timings_ms["stitch"] = self.last_timings_ms.get("stitch", 0.0) + (time.perf_counter() * 1e3 - t1)
        return flow.astype(np.float32, copy=False), unc.astype(np.float32, copy=False)
