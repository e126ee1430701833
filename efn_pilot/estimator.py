"""The network perception path: frame pair -> (resize to the work size) -> chunks -> backend -> stitched flow.

FlowEstimator returns flow at the input resolution for any input size: without a work size the chunker pads the
frame to its grid; with one (work_hw = (H, W) px) frames are resized to it and the flow is resized back with
x/y rescaled by the resize factors. NetworkPerception wraps it as a Perception (two Frames -> FlowField).
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Callable, Optional

import cv2
import numpy as np

from .backends import BACKEND_KINDS, DEFAULT_ONNX, DisBackend, make_backend
from .backends.dis_backend import DIS_PRESETS
from .chunker import NETWORK_MULTIPLE_PX, Chunker, ChunkLayout
from .flow import FlowField, Intrinsics, grid_shape, is_working_grid
from .params_schema import param
from .prealign import (DEFAULT_DOWNSAMPLE, DEFAULT_MAX_SAD_RATIO, DEFAULT_MIN_RESPONSE, DEFAULT_MIN_SHIFT_PX,
                       PreAlignment, ShiftEstimator)
from .types import Backend, ConfigError, Frame, ModelError, SourceError

log = logging.getLogger(__name__)

WORK_INTERPOLATIONS = ("auto", "area", "linear")
AREA_FROM_SHRINK = 2.0  # auto: box-average only from this shrink factor on (below it bilinear taps see every px)
DEFAULT_HFOV_DEG = 90.0  # used only when neither the config nor the frame gives intrinsics
Timer = Callable[[], float]  # seconds; stage timings are measurements, not logic, so perf_counter by default


@dataclass(frozen=True)
class PerceptionParams:
    """Config section "perception": which backend runs the flow, on what model, with which chunking."""

    backend: str = param("auto", "flow engine; auto = tflite if available, else onnx, else dis",
                         choices=BACKEND_KINDS)
    model_path: str = param(DEFAULT_ONNX, "flow model file (.onnx; tflite/edgetpu use the .tflite beside it "
                            "or models/edgeflownet-int8.tflite)")
    chunks: str = param("2x2", "chunk grid ROWSxCOLS run as one batch; 1x1 = full frame")
    overlap_px: int = param(0, "each chunk extends this far past the interior seams (hard cut when stitching)",
                            unit="px", lo=0, hi=128)
    threads: int = param(2, "intra-op threads of the backend", lo=1, hi=64)
    work_width: int = param(480, "frames are resized to this width before inference; 0 = input width",
                            unit="px", lo=0, hi=4096)
    work_height: int = param(352, "frames are resized to this height before inference; 0 = input height",
                             unit="px", lo=0, hi=4096)
    flow_grid_width_px: int = param(120, "flow handed to the behaviours is box-averaged to about this width "
                                    "(an integer reduction, see grid_shape; the behaviours' grid_width_px should "
                                    "match); 0 = full input resolution", unit="px", lo=0, hi=4096)
    pair_stride: int = param(1, "flow runs from the frame this many frames back to the newest one: a longer "
                             "parallax baseline (the flow grows with it, the estimator's px error does not) at the "
                             "same latency; 1 = consecutive frames", unit="frames", lo=1, hi=10)
    work_interpolation: str = param("auto", "how frames are resized to the work size: area (box average when "
                                    "shrinking), linear (bilinear), auto = area only when shrinking 2x or more "
                                    "(a 640x480 camera -> 480x352: linear, 0.3 ms instead of 1.5 ms per frame; flow-dev "
                                    "Middlebury 640x480 EPE 4.99 vs 4.96 with area)",
                                    choices=WORK_INTERPOLATIONS)
    dis_preset: str = param("medium", "OpenCV DIS preset when backend is dis (or auto falls back to it)",
                            choices=tuple(DIS_PRESETS))
    coarse_pass: bool = param(False, "also run the whole frame resized to one chunk's size and take large motion "
                              "from it (coarse_fusion.py; +25% inference with a batch-1 interpreter, which the "
                              "tflite backend opens itself; edgetpu opens the compiled batch-1 file "
                              "models/edgeflownet-int8-b1_edgetpu.tflite when it exists (`efn-pilot export "
                              "--coarse-tflite`, then edgetpu_compiler on both files), else pads the coarse frame to "
                              "the compiled batch of 4 with a warning). Measured (session 27, "
                              "efn-pilot eval): flow-dev int8 2x2 FlyingChairs 3.66 -> 3.24 px, Middlebury 1.35 -> "
                              "1.27; TFLite 2x2 at 480x352 3.70 -> 3.34, 1.52 -> 1.50; but the held-out real stereo "
                              "pairs at 480x352 3.85 -> 4.04 (native-size 2x2 4.20 -> 3.94); closed loop: dodge 47/50 -> 47/50 "
                              "(in-loop flow EPE 0.20 -> 0.13 px), gap 46/50 -> 46/50, static not run: off until "
                              "a candidate-style comparison says otherwise")
    coarse_blend_lo_px: float = param(12.0, "coarse_pass: below this coarse-pass speed the chunks' flow is kept",
                                      unit="px of the work frame", lo=0, hi=1000)
    coarse_blend_hi_px: float = param(24.0, "coarse_pass: from this coarse-pass speed on its flow is used alone "
                                      "(linear blend in between; must be > coarse_blend_lo_px)",
                                      unit="px of the work frame", lo=0, hi=1000)
    refine_pass: bool = param(False, "run the chunks a second time on frame 1 and frame 2 warped back by the first "
                              "flow, and add the residual flow where the first flow is fast (warp_refine.py; 2x the "
                              "network time). Measured (session 28, efn-pilot eval, shipped int8 files): held-out real "
                              "stereo pairs TFLite 2x2 at 480x352 3.85 -> 3.05 px (DIS medium 3.43; 2.76 with "
                              "coarse_pass too); flow-dev FlyingChairs 3.70 -> 3.57, Middlebury 1.52 -> 1.43; closed loop (lockstep sim, "
                              "results/sim/s28-refine-*.json): static 25/25 of seeds 1-25, dodge 47/50 -> 48/50, gap "
                              "46/50 -> 48/50. On a behaviours' grid the residual is decoded onto the grid and blended "
                              "there (session 29: host work 5.7 ms p50 vs 1.7 plain, bench-s29-refine-grid.json); with "
                              "that path and +10 ms control latency charged: dodge 1-50 48/50, gap 101-150 46/50 (as "
                              "without it; s29-refine-grid-*.json). "
                              "Off by default: it doubles the network time per frame (on a Coral ~10 -> ~20 ms: "
                              "efn-pilot maxspeed V_max 15.9 -> 13.4 m/s at the same per-frame DR; it does not raise DR "
                              "in the sim)")
    refine_gate_lo_px: float = param(4.0, "refine_pass: below this first-pass speed the first flow is kept as is",
                                     unit="px of the work frame", lo=0, hi=1000)
    refine_gate_hi_px: float = param(8.0, "refine_pass: from this first-pass speed on the residual is added in full "
                                     "(linear in between; must be > refine_gate_lo_px)",
                                     unit="px of the work frame", lo=0, hi=1000)
    prealign: bool = param(True, "move each chunk's frame-2 window by the chunk's dominant translation (phase "
                           "correlation of the grey chunks) before the network, and add the shift back to its flow "
                           "(prealign.py; host work only, the network runs once). On by default from session 39. Measured (session "
                           "38, efn-pilot eval, the session-35 int8 files, 2x2 chunks, no overlap): flow-dev FlyingChairs "
                           "3.476 -> 3.021 px (DIS medium 3.699), Middlebury 1.184 -> 1.054, Yosemite 0.619 -> 0.619; "
                           "held-out real stereo pairs 3.998 -> 2.806 (DIS medium 3.425); TFLite at 480x352 "
                           "FlyingChairs 3.584 -> 3.138, held-out 3.688 -> 2.788; the session-40 files (average of 421000-423000, trained on "
                           "pre-aligned pairs): FlyingChairs 3.404 -> 2.981, held-out 3.983 -> 2.655; the average of "
                           "432000-434000: 3.432 -> 2.917, held-out 4.035 -> 2.684; the average of 447000-449000 "
                           "(session 42): 3.428 -> 2.938, held-out 3.999 -> 2.679; the shipped average of 479000-481000 "
                           "(session 45): 3.452 -> 2.887, held-out 3.914 -> 2.635; closed loop (session 39, TFLite "
                           "240x176, results/sim/s39-*.json): static 50/50 and dodge 45/50 as without it, gap 44/50 "
                           "against 48/50 without (the gap's small flow becomes a large residual behind the wall's "
                           "shift), so params/gap.yaml turns it off. Cost: "
                           "about +0.5 ms p50 host work per frame at 480x352 (results/eval/prealign.md); false = the "
                           "network sees the chunks as they are")
    prealign_min_shift_px: float = param(DEFAULT_MIN_SHIFT_PX, "prealign: a measured shift shorter than this is not applied",
                                         unit="px of the work frame", lo=0, hi=1000)
    prealign_min_response: float = param(DEFAULT_MIN_RESPONSE, "prealign: a shift whose phase-correlation peak response is below "
                                         "this is not applied (no clear dominant translation)", lo=0, hi=1)
    prealign_max_sad_ratio: float = param(DEFAULT_MAX_SAD_RATIO, "prealign: a shift is applied only where the chunks' mean absolute "
                                          "grey difference at it is under this times the one at zero shift (most of "
                                          "the chunk moves by it; prealign.py)", lo=0, hi=10)
    prealign_downsample: int = param(DEFAULT_DOWNSAMPLE, "prealign: the grey chunks are box-averaged by this factor before the "
                                     "phase correlation (the shift is still applied in whole work px)",
                                     choices=(1, 2, 4))

    def work_hw(self) -> tuple[int, int] | None:
        """(H, W) px to run at, or None for the input resolution."""
        if self.work_width == 0 and self.work_height == 0:
            return None
        if self.work_width <= 0 or self.work_height <= 0:
            raise ConfigError(f"perception.work_width {self.work_width} / work_height {self.work_height}: "
                              "set both > 0, or both 0 for the input resolution")
        return self.work_height, self.work_width


def as_bgr(img: np.ndarray, what: str) -> np.ndarray:
    """(H,W) grey, (H,W,3) BGR or (H,W,4) BGRA u8 -> (H,W,3) u8 BGR."""
    img = np.asarray(img)
    if img.dtype != np.uint8:
        raise SourceError(f"{what}: expected u8 pixels, got {img.dtype}")
    if img.ndim == 2:
        return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    if img.ndim == 3 and img.shape[2] == 3:
        return img
    if img.ndim == 3 and img.shape[2] == 4:
        return np.ascontiguousarray(img[..., :3])
    raise SourceError(f"{what}: expected an (H,W), (H,W,3) or (H,W,4) image, got shape {img.shape}")


class FlowEstimator:
    """Chunker + Backend: (H,W,3) u8 pair -> (flow (H,W,2) px, unc (H,W,2) px) at the input resolution."""

    def __init__(self, backend: Backend, layout: ChunkLayout, work_hw: tuple[int, int] | None = None,
                 timer: Timer = time.perf_counter, history_frames: int = 1, interpolation: str = "auto",
                 prealign: PreAlignment | None = None) -> None:
        """history_frames: how many of the latest img2 frames keep their work-size copy for a later call that
        passes the same object as img1 (the daemon's perception.pair_stride: its img1 is the frame that many
        calls back), so each frame is resized once. interpolation: one of WORK_INTERPOLATIONS (_to_work).
        prealign: move each chunk's frame-2 window by its measured dominant shift first (prealign.py); None = off."""
        if interpolation not in WORK_INTERPOLATIONS:
            raise ConfigError(f"perception.work_interpolation {interpolation!r}: one of {', '.join(WORK_INTERPOLATIONS)}")
        self.interpolation = interpolation
        self.prealign = prealign
        self._shift_estimator = ShiftEstimator(prealign) if prealign is not None else None
        self.last_shifts: np.ndarray | None = None  # (n_chunks, 2) [dx, dy] work px of the last call; None = none applied
        self.backend = backend
        self.layout = layout
        self.work_hw = (int(work_hw[0]), int(work_hw[1])) if work_hw else None
        self._timer = timer
        self._multiple = int(getattr(backend, "size_multiple_px", NETWORK_MULTIPLE_PX))
        self._chunkers: dict[tuple[int, int], Chunker] = {}
        self.last_timings_ms: dict[str, float] = {"chunk": 0.0, "infer": 0.0, "stitch": 0.0}
        self._history = max(1, int(history_frames))
        self._work_bufs: list[np.ndarray] = []  # history_frames + 1 reused work-size frames (made on first use)
        # (img2 object given, index of the buffer with its work copy), oldest first, at most history_frames
        self._work_cache: list[tuple[np.ndarray, int]] = []
        # the (img1, img2) work-size copies of the last estimate call (None when it ran at the input size); valid
        # until the next call, for a pass that runs after this one on the same frames (warp_refine.py)
        self.last_work_pair: tuple[np.ndarray, np.ndarray] | None = None
        if self.work_hw:
            self.chunker_for(*self.work_hw)  # a fixed-shape model that cannot take these chunks fails now

    def chunker_for(self, height: int, width: int) -> Chunker:
        """The (cached) Chunker for frames of height x width px; ModelError if the backend cannot take its chunks."""
        chunker = self._chunkers.get((height, width))
        if chunker is None:
            chunker = Chunker(self.layout, height, width, self._multiple)
            want = tuple(self.backend.input_shape[1:3])
            if any(w != -1 and w != g for w, g in zip(want, chunker.chunk_hw)):
                raise ModelError(f"{self.backend.name} takes fixed {want[0]}x{want[1]} (HxW) chunks, but layout "
                                 f"{self.layout} at {height}x{width} makes {chunker.chunk_hw[0]}x"
                                 f"{chunker.chunk_hw[1]}: use chunks/work size that match, or an onnx model")
            if len(self._chunkers) >= 8:
                self._chunkers.clear()
            self._chunkers[(height, width)] = chunker
        return chunker

    def working_grid(self, height: int, width: int, grid_width_px: int) -> tuple[int, int]:
        """(h, w) grid to pool the flow of height x width px frames onto for the behaviours.

        grid_shape of the frame, except when frames are resized to a work size whose chunks tile it exactly and
        the model pools in its graph by k: then the work size / k (e.g. a 640x480 camera at work size 480x352
        -> 120x88 instead of 128x96), so the pooled output is used as is instead of a non-integer pool of the
        work-size flow on the host. Both are grids the behaviours accept (is_working_grid)."""
        image_grid = grid_shape(height, width, grid_width_px)
        k = int(getattr(self.backend, "graph_pool_factor", 0) or 0)
        if k < 2 or self.work_hw is None or self.work_hw == (height, width) or grid_width_px <= 0:
            return image_grid
        wh, ww = self.work_hw
        chunker = self.chunker_for(wh, ww)
        ch, cw = chunker.chunk_hw
        if chunker.tiles is None or ch % k or cw % k or not self._fast_path(chunker):
            return image_grid
        grid = (wh // k, ww // k)
        return grid if is_working_grid(grid, (height, width), grid_width_px) else image_grid

    def _fast_path(self, chunker: Chunker) -> bool:
        """True when the backend can fill/stitch in place (infer_stitched) for this chunker's batch."""
        if getattr(self.backend, "infer_stitched", None) is None:
            return False
        want_b = int(self.backend.input_shape[0])
        return want_b in (-1, chunker.layout.n_chunks)

    def _to_work(self, img: np.ndarray, dst: np.ndarray) -> np.ndarray:
        """(h,w,3) u8 -> dst (H,W,3) u8 at the work size: a box average when shrinking both ways (area; auto
        only from AREA_FROM_SHRINK on), else bilinear.

        Why auto: a non-integer INTER_AREA (640x480 -> 480x352) cost 1.5 ms p50 per frame against 0.3 ms
        bilinear, and on flow-dev's 640x480 Middlebury pairs the int8 2x2 EPE was 4.96 (area) vs 4.99 (linear),
        FlyingChairs (512x384) 4.577 vs 4.573; at 2x and beyond bilinear skips pixels and aliases."""
        h, w = img.shape[:2]
        wh, ww = dst.shape[:2]
        shrink = min(w / ww, h / wh)
        area = ww < w and wh < h and (self.interpolation == "area"
                                      or (self.interpolation == "auto" and shrink >= AREA_FROM_SHRINK))
        interp = cv2.INTER_AREA if area else cv2.INTER_LINEAR
        cv2.resize(img, (ww, wh), dst=dst, interpolation=interp)
        return dst

    def _work_pair(self, a: np.ndarray, b: np.ndarray, img1_u8: np.ndarray,
                   img2_u8: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(a, b) BGR at the work size. a's copy is reused when img1_u8 is the very object that exactly one of
        the last history_frames calls got as img2 (its copy was made from that object's pixels then); b is always
        resized afresh, so an img2 buffer refilled in place (same object, new pixels) is never mistaken for the
        frame it held before. Identity that is ambiguous (one object passed as img2 by several of those calls: a
        source reusing one buffer) is not trusted: img1 is then resized from its pixels now, as without a cache."""
        bufs = self._work_bufs
        if not bufs:
            wh, ww = self.work_hw  # type: ignore[misc]
            bufs.extend(np.empty((wh, ww, 3), np.uint8) for _ in range(self._history + 1))
        cache = self._work_cache
        hits = [i for src, i in cache if src is img1_u8]
        # buffers still holding cached frames after this call (the oldest entry leaves when the cache is full)
        held = [i for _, i in (cache[1:] if len(cache) >= self._history else cache)]
        if len(hits) == 1:
            ia = hits[0]
        else:
            ia = next(i for i in range(len(bufs)) if i not in held)
            self._to_work(a, bufs[ia])
        ib = next(i for i in range(len(bufs)) if i not in held and i != ia)
        self._to_work(b, bufs[ib])
        cache.append((img2_u8, ib))
        del cache[:-self._history]
        return bufs[ia], bufs[ib]

    def estimate(self, img1_u8: np.ndarray, img2_u8: np.ndarray,
                 out_hw: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(H,W,3) u8 x2 -> (flow (H,W,2) float32 px, unc (H,W,2) float32 px); timings in last_timings_ms.

        out_hw (h, w): return the flow box-averaged onto an h x w grid instead (values still px of the
        (H,W) input), decoded at that size where the backend can (LiteRT pools the raw int8 output), so no
        full-resolution float flow is made only to be averaged by the behaviours.
        The work-size copy of img2 is kept for the next history_frames calls: when such a call's img1 is the same
        array object (the daemon passes that frame again), it is not resized twice (see _work_pair). The
        returned arrays are new every call and never written to again.
        """
        a, b = as_bgr(img1_u8, "img1"), as_bgr(img2_u8, "img2")
        if a.shape != b.shape:
            raise SourceError(f"frames differ in size: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]} (WxH)")
        h, w = a.shape[:2]
        t0 = self._timer()
        resized = self.work_hw is not None and self.work_hw != (h, w)
        if resized:
            a, b = self._work_pair(a, b, img1_u8, img2_u8)
        self.last_work_pair = (a, b) if resized else None
        chunker = self.chunker_for(*a.shape[:2])
        scale_xy = (w / self.work_hw[1], h / self.work_hw[0]) if resized else (1.0, 1.0)  # type: ignore[index]
        shifts = None
        if self._shift_estimator is not None:
            shifts = self._shift_estimator.shifts(a, b, chunker.windows, chunker.max_shift_px)
            shifts = shifts if shifts.any() else None
        self.last_shifts = shifts
        if self._fast_path(chunker):
            t_fill = [0.0]
            channels_first = bool(getattr(self.backend, "input_channels_first", False))

            def fill(buf: np.ndarray) -> None:
                tf = self._timer()
                if shifts is None:
                    chunker.split_into(a, b, buf, channels_first=channels_first)
                else:
                    chunker.split_shifted_into(a, b, shifts, buf, channels_first=channels_first)
                t_fill[0] = self._timer() - tf

            t1 = self._timer()
            work_hw = (chunker.height, chunker.width)
            pool = out_hw is not None and tuple(out_hw) != work_hw and getattr(self.backend, "can_pool", False)
            extra: dict[str, tuple[int, int]] = {"pool_hw": tuple(out_hw)} if pool else {}  # type: ignore[arg-type]
            if pool and chunker.tiles is not None and getattr(self.backend, "pools_tiles", False):
                extra["tiles"] = chunker.tiles  # exact tiling: the backend may pool chunk by chunk, unstitched
            flow, unc = self.backend.infer_stitched(chunker.batch_shape, fill, chunker.stitch_into,  # type: ignore[attr-defined]
                                                    work_hw, scale_xy, **extra)
            if shifts is not None:
                flow = flow + _shift_field_like(chunker, shifts, flow.shape[:2], scale_xy)
            target = tuple(out_hw) if out_hw is not None else (h, w)
            if flow.shape[:2] != target:
                flow, unc = _resize_pair(flow, unc, target, area=out_hw is not None)
            t3 = self._timer()
            infer_ms = float(getattr(self.backend, "last_invoke_ms", 0.0))
            chunk_ms = (t1 - t0 + t_fill[0]) * 1e3
            self.last_timings_ms = {"chunk": chunk_ms, "infer": infer_ms,
                                    "stitch": max((t3 - t0) * 1e3 - chunk_ms - infer_ms, 0.0)}
            return flow, unc
        if shifts is None:
            batch = chunker.split(a, b)
        else:
            batch = np.empty(chunker.batch_shape, np.uint8)
            chunker.split_shifted_into(a, b, shifts, batch)
        t1 = self._timer()
        flow_b, unc_b = self.backend.infer(batch)
        t2 = self._timer()
        flow, unc = chunker.stitch(flow_b, unc_b)
        if shifts is not None:
            flow += chunker.shift_field(shifts)
        target = tuple(out_hw) if out_hw is not None else (h, w)
        if flow.shape[:2] != target:
            flow, unc = _resize_pair(flow, unc, target, area=out_hw is not None)
        if resized:
            scale = np.array(scale_xy, np.float32)
            flow, unc = flow * scale, unc * scale
        t3 = self._timer()
        self.last_timings_ms = {"chunk": (t1 - t0) * 1e3, "infer": (t2 - t1) * 1e3, "stitch": (t3 - t2) * 1e3}
        return flow, unc


def chunked_pass(est: object) -> object:
    """The FlowEstimator inside a refine / coarse wrapper (the pass whose chunks are pre-aligned); est itself when
    it is not wrapped."""
    est = getattr(est, "first", est)
    return getattr(est, "fine", est)


def _shift_field_like(chunker: Chunker, shifts: np.ndarray, hw: tuple[int, int],
                      scale_xy: tuple[float, float]) -> np.ndarray:
    """The chunks' pre-alignment shifts as flow (px of the input) on an hw grid: the work-size shift field, box
    averaged onto hw as the backend pools the flow, x/y times scale_xy."""
    field = chunker.shift_field(shifts, tuple(hw))
    if scale_xy != (1.0, 1.0):
        field = cv2.multiply(field, (float(scale_xy[0]), float(scale_xy[1]), 0.0, 0.0))
    return field


def _resize_pair(flow: np.ndarray, unc: np.ndarray, hw: tuple[int, int], area: bool) -> tuple[np.ndarray, np.ndarray]:
    """Resample flow and unc (values unchanged) to hw: box average onto a coarser grid, else bilinear."""
    interp = cv2.INTER_AREA if area and hw[0] <= flow.shape[0] and hw[1] <= flow.shape[1] else cv2.INTER_LINEAR
    size = (int(hw[1]), int(hw[0]))
    return cv2.resize(flow, size, interpolation=interp), cv2.resize(unc, size, interpolation=interp)


class NetworkPerception:
    """Perception over a FlowEstimator: two Frames -> FlowField (flow from prev to cur, unc, intrinsics)."""

    def __init__(self, estimator: FlowEstimator, intrinsics: Optional[Intrinsics] = None,
                 name: str | None = None, grid_width_px: int = 0) -> None:
        self.estimator = estimator
        self.grid_width_px = int(grid_width_px)  # > 0: hand the behaviours flow pooled to their working grid
        self.intrinsics = intrinsics
        self.name = name or f"{estimator.backend.name} {estimator.layout}"
        self._warned_intrinsics = False

    def _intrinsics_for(self, cur: Frame) -> Intrinsics:
        if self.intrinsics is not None:
            return self.intrinsics
        meta = cur.meta.get("intrinsics")
        if isinstance(meta, Intrinsics):
            return meta
        if not self._warned_intrinsics:
            log.warning("%s: no camera intrinsics given: assuming a %.0f deg horizontal FOV", self.name,
                        DEFAULT_HFOV_DEG)
            self._warned_intrinsics = True
        h, w = cur.image.shape[:2]
        return Intrinsics.from_hfov(w, h, DEFAULT_HFOV_DEG)

    def perceive(self, prev: Frame, cur: Frame) -> FlowField:
        """prev, cur (H,W,3) u8 -> FlowField of px of the (H,W) image; dt_s = cur.timestamp_s - prev.timestamp_s.

        With grid_width_px > 0 the arrays sample the image on the behaviours' working grid
        (FlowEstimator.working_grid), else they are (H,W)."""
        h, w = cur.image.shape[:2]
        grid = self.estimator.working_grid(h, w, self.grid_width_px) if self.grid_width_px > 0 else (h, w)
        pooled = grid != (h, w)
        flow, unc = self.estimator.estimate(prev.image, cur.image, out_hw=grid if pooled else None)
        meta = {"timings_ms": dict(self.estimator.last_timings_ms), "backend": self.estimator.backend.name,
                "layout": str(self.estimator.layout)}
        return FlowField(flow, unc, cur.timestamp_s, cur.timestamp_s - prev.timestamp_s,
                         self._intrinsics_for(cur), meta, image_hw=(h, w) if pooled else None)


def make_perception(params: PerceptionParams, intrinsics: Intrinsics | None = None,
                    timer: Timer = time.perf_counter) -> NetworkPerception:
    """PerceptionParams -> NetworkPerception; ModelError for a missing/corrupt/wrong-shape model.

    DIS (chosen, or the auto fallback) always runs on the full frame: chunk seams only cost it accuracy.
    """
    layout = ChunkLayout.parse(params.chunks, params.overlap_px)
    work_hw = params.work_hw()
    chunk_hw = Chunker(layout, *work_hw).chunk_hw if work_hw else None
    kind = f"dis-{params.dis_preset}" if params.backend == "dis" else params.backend
    backend = make_backend(kind, params.model_path, params.threads, chunk_hw=chunk_hw)
    if isinstance(backend, DisBackend):
        if params.backend == "auto" and params.dis_preset != backend.preset:
            backend = DisBackend(params.dis_preset)
        layout = ChunkLayout(1, 1, 0)
    prealign = None
    if params.prealign and not isinstance(backend, DisBackend):
        prealign = PreAlignment(params.prealign_min_shift_px, params.prealign_min_response,
                                params.prealign_downsample, params.prealign_max_sad_ratio)
    estimator = FlowEstimator(backend, layout, work_hw, timer, history_frames=params.pair_stride,
                              interpolation=params.work_interpolation, prealign=prealign)
    if params.coarse_pass and not isinstance(backend, DisBackend):
        from .coarse_fusion import CoarseFusedEstimator, CoarseFusion, coarse_backend_for, coarse_tflite_path

        if not params.coarse_blend_lo_px < params.coarse_blend_hi_px:
            raise ConfigError(f"perception.coarse_blend_lo_px {params.coarse_blend_lo_px} must be below "
                              f"perception.coarse_blend_hi_px {params.coarse_blend_hi_px}")
        fusion = CoarseFusion(params.coarse_blend_lo_px, params.coarse_blend_hi_px)
        coarse_backend = coarse_backend_for(backend)
        if coarse_backend is None and getattr(backend, "delegate", None) and int(backend.input_shape[0]) > 1:
            log.warning("perception.coarse_pass on %s: no compiled batch-1 file %s, so the coarse frame is padded "
                        "to the compiled batch of %d (4x the work of one frame; `efn-pilot export --coarse-tflite` "
                        "and edgetpu_compiler make it +25%%)", backend.name,
                        coarse_tflite_path(backend.path).name, int(backend.input_shape[0]))
        estimator = CoarseFusedEstimator(estimator, fusion, coarse_backend)  # type: ignore[assignment]
    if params.refine_pass and not isinstance(backend, DisBackend):
        from .warp_refine import WarpRefinedEstimator, WarpRefinement

        if not params.refine_gate_lo_px < params.refine_gate_hi_px:
            raise ConfigError(f"perception.refine_gate_lo_px {params.refine_gate_lo_px} must be below "
                              f"perception.refine_gate_hi_px {params.refine_gate_hi_px}")
        estimator = WarpRefinedEstimator(estimator, WarpRefinement(params.refine_gate_lo_px,  # type: ignore[assignment]
                                                                   params.refine_gate_hi_px))
    return NetworkPerception(estimator, intrinsics, grid_width_px=params.flow_grid_width_px)
