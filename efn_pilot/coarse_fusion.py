"""Chunked flow fused with one whole-frame pass at a chunk's size: large motion from the coarse pass, the rest
from the chunks.

Why: in 2x2 chunks the network sees a quarter of the frame at full resolution. Where the image moves far, content
leaves the chunk and the network's precision falls with the motion (pure translations of real frames, 192x256,
session 27: EPE 0.77 px at 15 px, 1.07 at 20, 1.83 at 25, 7.2 at 40), while the same frames at half resolution,
where that motion is half as many px, give 0.80 / 0.97 / 1.10 / 2.65: the crossover is at about 16 px of motion in
the network's own px. So a fifth pass runs the whole frame resized to one chunk's size (the same fixed-shape
model takes it: one more batch item, +25% inference) and the output is, per pixel,

    w * coarse + (1 - w) * chunks,  w = clip((|coarse flow| - lo) / (hi - lo), 0, 1)

with |coarse flow| in px of the chunked pass's input (the work frame), lo/hi 12/24 px around that crossover.
The same blend applies to the uncertainty. A blend rather than a switch: at the crossover both are as good,
and a hard edge would draw a contour into the flow field.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .types import ConfigError, ModelError

DEFAULT_BLEND_LO_PX = 12.0  # below this coarse speed (work-frame px) the chunks' flow is used alone
DEFAULT_BLEND_HI_PX = 24.0  # from this coarse speed on the coarse pass's flow is used alone


def speed_ramp(flow: np.ndarray, lo_px: float, hi_px: float, px_scale: float = 1.0) -> np.ndarray:
    """(H,W,2) flow -> (H,W,1) float32 weight rising linearly from 0 at speed lo_px to 1 at hi_px (speed in px of
    the flow times px_scale). The band of the coarse fusion and the gate of the warp refinement (warp_refine.py)."""
    speed = np.hypot(flow[..., 0], flow[..., 1]) * np.float32(px_scale)
    w = (speed - np.float32(lo_px)) / np.float32(hi_px - lo_px)
    return np.clip(w, 0.0, 1.0, out=w)[..., None].astype(np.float32, copy=False)


@dataclass(frozen=True)
class CoarseFusion:
    """The blend band, px of the chunked pass's input frame (the work frame, or the input frame without one)."""

    blend_lo_px: float = DEFAULT_BLEND_LO_PX
    blend_hi_px: float = DEFAULT_BLEND_HI_PX

    def __post_init__(self) -> None:
        lo, hi = self.blend_lo_px, self.blend_hi_px
        if not (np.isfinite(lo) and np.isfinite(hi) and 0.0 <= lo < hi <= 1000.0):
            raise ConfigError(f"coarse fusion band {lo}-{hi} px: need 0 <= blend_lo_px < blend_hi_px <= 1000")

    def weight(self, coarse_flow: np.ndarray, px_scale: float = 1.0) -> np.ndarray:
        """(H,W,2) coarse flow px of the output frame -> (H,W,1) float32 weight of the coarse pass in [0, 1].

        px_scale: work-frame px per output px (the work width over the input width; 1 without a work size), so
        the band is in the px the network saw whatever the output resolution."""
        return speed_ramp(coarse_flow, self.blend_lo_px, self.blend_hi_px, px_scale)

    def fuse(self, fine_flow: np.ndarray, fine_unc: np.ndarray, coarse_flow: np.ndarray, coarse_unc: np.ndarray,
             px_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """Both passes at the output resolution (H,W,2) px -> the blended (flow, unc) (H,W,2) float32 px."""
        if not (fine_flow.shape == fine_unc.shape == coarse_flow.shape == coarse_unc.shape):
            raise ValueError(f"coarse fusion: shapes differ: fine {fine_flow.shape}/{fine_unc.shape}, "
                             f"coarse {coarse_flow.shape}/{coarse_unc.shape}")
        w = self.weight(coarse_flow, px_scale)
        flow = fine_flow + w * (coarse_flow - fine_flow)
        unc = fine_unc + w * (coarse_unc - fine_unc)
        return flow.astype(np.float32, copy=False), unc.astype(np.float32, copy=False)


COARSE_SUFFIX = "-b1"  # edgeflownet-int8.tflite -> edgeflownet-int8-b1.tflite (its _edgetpu.tflite likewise)


def coarse_tflite_path(path: str | Path) -> Path:
    """The batch-1 sibling of a TFLite file (`efn-pilot export --coarse-tflite` writes it; edgetpu_compiler keeps
    the name: edgeflownet-int8-b1.tflite -> edgeflownet-int8-b1_edgetpu.tflite)."""
    p = Path(path)
    if p.stem.endswith("_edgetpu"):
        return p.with_name(p.stem[: -len("_edgetpu")] + COARSE_SUFFIX + "_edgetpu.tflite")
    return p.with_name(p.stem + COARSE_SUFFIX + ".tflite")


def coarse_backend_for(backend: object) -> object | None:
    """A batch-1 interpreter of the same model for the coarse pass, or None (use the backend itself).

    Only a TFLite backend with a batch over 1 gets one: an ONNX session takes any batch and DIS never chunks. On the
    CPU it is the same file with its input resized to batch 1; an EdgeTPU-compiled file cannot be resized, so there
    it is the compiled batch-1 sibling (coarse_tflite_path) when that file exists, else None and the coarse frame
    is zero-padded to the compiled batch (4x the work of one frame)."""
    from .backends.tflite_backend import TfliteBackend

    if not isinstance(backend, TfliteBackend) or backend.input_shape[0] == 1:
        return None
    if not backend.delegate:
        return TfliteBackend(backend.path, backend.threads, name=f"{backend.name}-b1", batch=1)
    sibling = coarse_tflite_path(backend.path)
    if not sibling.is_file():
        return None
    b1 = TfliteBackend(sibling, backend.threads, delegate=backend.delegate)
    if b1.input_shape != (1, *backend.input_shape[1:]):
        raise ModelError(f"{sibling}: input {b1.input_shape}, expected (1, {', '.join(map(str, backend.input_shape[1:]))}) "
                         f"as the batch-1 copy of {backend.path} (re-run `efn-pilot export --coarse-tflite` and "
                         "compile both files together)")
    return b1


class CoarseFusedEstimator:
    """A FlowEstimator's chunked flow fused with a whole-frame pass at its chunk size (see the module docstring).

    Same interface as FlowEstimator (estimate, working_grid, backend, layout, last_timings_ms). The coarse input
    has the chunks' shape, so the fine pass's own backend takes it (a fixed-batch TFLite file zero-pads it to a
    whole batch: 4x the work); coarse_backend, when given, runs it instead (a batch-1 interpreter of the same
    file: TfliteBackend(batch=1)). last_timings_ms sums both passes.
    """

    def __init__(self, fine: "FlowEstimator", fusion: CoarseFusion = CoarseFusion(),
                 coarse_backend: object | None = None) -> None:
        from .chunker import ChunkLayout

        self.fine = fine
        self.fusion = fusion
        self.coarse_backend = coarse_backend if coarse_backend is not None else fine.backend
        self.backend = fine.backend
        self.layout = fine.layout
        self._single = ChunkLayout(1, 1)
        self._coarse: dict[tuple[int, int], "FlowEstimator"] = {}  # by chunk size (ch, cw) px
        self.last_timings_ms: dict[str, float] = dict(fine.last_timings_ms)

    def _coarse_for(self, chunk_hw: tuple[int, int]) -> "FlowEstimator":
        """The whole-frame estimator whose work size is one chunk of the fine pass (cached per chunk size)."""
        from .estimator import FlowEstimator

        est = self._coarse.get(chunk_hw)
        if est is None:
            if len(self._coarse) >= 8:
                self._coarse.clear()
            est = self._coarse[chunk_hw] = FlowEstimator(self.coarse_backend, self._single, chunk_hw,  # type: ignore[arg-type]
                                                         interpolation="area")
        return est

    @property
    def work_hw(self) -> tuple[int, int] | None:
        """The fine pass's work size (H, W) px, None = input resolution."""
        return self.fine.work_hw

    def working_grid(self, height: int, width: int, grid_width_px: int) -> tuple[int, int]:
        """The grid the behaviours get (the fine pass's; the fused flow is box-averaged onto it)."""
        return self.fine.working_grid(height, width, grid_width_px)

    def estimate(self, img1_u8: np.ndarray, img2_u8: np.ndarray,
                 out_hw: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(H,W,3) u8 x2 -> (flow, unc) (H,W,2) float32 px, or on an out_hw grid (values px of (H,W)).

        With out_hw both passes are decoded onto that grid (box averages, pooled in the backend where it can) and
        fused there: the behaviours only see the grid, and a full-resolution fusion followed by a box average cost
        ~18 ms more host work per frame on a 2-core EPYC (bench, session 27) for the same grid up to the blend's
        nonlinearity inside a cell."""
        h, w = img1_u8.shape[:2]
        fine_flow, fine_unc = self.fine.estimate(img1_u8, img2_u8, out_hw=out_hw)
        t_fine = dict(self.fine.last_timings_ms)
        work_h, work_w = self.fine.work_hw or (h, w)
        chunker = self.fine.chunker_for(work_h, work_w)
        coarse = self._coarse_for(chunker.chunk_hw)
        coarse_flow, coarse_unc = coarse.estimate(img1_u8, img2_u8, out_hw=out_hw)
        flow, unc = self.fusion.fuse(fine_flow, fine_unc, coarse_flow, coarse_unc, px_scale=work_w / w)
        self.last_timings_ms = {k: t_fine.get(k, 0.0) + coarse.last_timings_ms.get(k, 0.0) for k in t_fine}
        return flow, unc
