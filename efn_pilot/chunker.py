"""Split a frame pair into an MxN grid of equal chunks with overlap (one batch), and stitch the flow back.

Why: the int8 network runs faster on a batch of small chunks than on one large frame (paper table V), and a
fixed-shape TFLite/EdgeTPU model only accepts one chunk size. Layout (per axis, n parts):
- the (padded) frame is cut into n equal cores; every chunk is its core extended by the overlap d past each
  interior seam, so for 2 parts a chunk is core+d (the paper's 240x176 + 16 -> 256x192), for 3+ parts all
  chunks are core+2d (edge chunks reach 2d inwards instead) so they stack into one batch;
- chunk sizes are multiples of 16 (the network's stride): the core grows and the frame is edge-padded on the
  bottom/right as needed, and the padding is cropped off again when stitching;
- stitching is a hard cut at the seams: each chunk gives back only its core, the overlap is discarded.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import cv2
import numpy as np

from .types import BackendError, ConfigError

NETWORK_MULTIPLE_PX = 16  # EdgeFlowNet downsamples by 16: H and W of every chunk must be multiples of it

_LAYOUT_RE = re.compile(r"^\s*(\d+)\s*[xX]\s*(\d+)\s*$")


@dataclass(frozen=True)
class ChunkLayout:
    """Chunk grid: rows x cols chunks, each extended overlap_px past the interior seams."""

    rows: int
    cols: int
    overlap_px: int = 0

    def __post_init__(self) -> None:
        if self.rows < 1 or self.cols < 1 or self.rows > 64 or self.cols > 64:
            raise ConfigError(f"chunk layout {self.rows}x{self.cols}: rows and cols must be in [1, 64]")
        if self.overlap_px < 0:
            raise ConfigError(f"chunk overlap_px {self.overlap_px}: must be >= 0")

    @staticmethod
    def parse(text: str, overlap_px: int = 0) -> "ChunkLayout":
        """'RxC' (e.g. '2x2'; '1x1' = full frame) -> ChunkLayout; ConfigError for anything else."""
        m = _LAYOUT_RE.match(str(text))
        if not m:
            raise ConfigError(f"chunks {text!r}: expected ROWSxCOLS such as '2x2' or '1x1'")
        return ChunkLayout(int(m.group(1)), int(m.group(2)), int(overlap_px))

    @property
    def n_chunks(self) -> int:
        return self.rows * self.cols

    def __str__(self) -> str:
        return f"{self.rows}x{self.cols}" + (f"+{self.overlap_px}" if self.overlap_px else "")


@dataclass(frozen=True)
class AxisPlan:
    """One axis of the grid (px): core length, chunk (window) length, window starts and core offsets."""

    core: int
    window: int
    starts: tuple[int, ...]
    core_offsets: tuple[int, ...]

    @property
    def padded(self) -> int:
        return self.core * len(self.starts)


def plan_axis(size_px: int, parts: int, overlap_px: int, multiple_px: int = NETWORK_MULTIPLE_PX) -> AxisPlan:
    """Cut an axis of size_px into `parts` equal cores; windows = core + overlap past each interior seam."""
    if size_px < 1:
        raise ConfigError(f"image size {size_px} px: must be >= 1")
    ext = min(parts - 1, 2) * overlap_px
    core = -(-size_px // parts)
    while (core + ext) % multiple_px:
        core += 1
    window = core + ext
    padded = core * parts
    if window > padded:
        raise ConfigError(f"chunk overlap {overlap_px} px is too large for {parts} chunks over {size_px} px "
                          f"(core {core} px); use overlap <= {(parts - 1) * core // max(min(parts - 1, 2), 1)}")
    starts = tuple(min(max(i * core - overlap_px, 0), padded - window) for i in range(parts))
    offsets = tuple(i * core - s for i, s in enumerate(starts))
    return AxisPlan(core, window, starts, offsets)


class Chunker:
    """Splits (H,W,3) u8 pairs of one fixed size into a (rows*cols, ch, cw, 6) u8 batch and stitches flow back.

    The geometry (window and core rectangles) is computed once. When no window needs edge padding (the frame is
    already a multiple of the grid) a u8 split is one cv2.merge per chunk straight from the two frames into the
    caller's buffer (the backend's input tensor): no intermediate pair, no block copies. Otherwise the padded
    [frame1, frame2] pair lives in one preallocated buffer and each chunk is a block copy of it. A stitch is one
    block copy per chunk (no per-frame Python arithmetic, no temporaries beyond the returned arrays).
    """

    def __init__(self, layout: ChunkLayout, height: int, width: int, multiple_px: int = NETWORK_MULTIPLE_PX) -> None:
        self.layout = layout
        self.height, self.width = int(height), int(width)
        self.rows_plan = plan_axis(self.height, layout.rows, layout.overlap_px, multiple_px)
        self.cols_plan = plan_axis(self.width, layout.cols, layout.overlap_px, multiple_px)
        ch, cw = self.chunk_hw
        self.windows: tuple[tuple[slice, slice], ...] = tuple(
            (slice(y0, y0 + ch), slice(x0, x0 + cw)) for y0 in self.rows_plan.starts for x0 in self.cols_plan.starts)
        cores = []  # (chunk index, frame rows, frame cols, chunk rows, chunk cols) of every non-empty core
        rp, cp = self.rows_plan, self.cols_plan
        for r in range(layout.rows):
            y0, y1 = r * rp.core, min((r + 1) * rp.core, self.height)
            for c in range(layout.cols):
                x0, x1 = c * cp.core, min((c + 1) * cp.core, self.width)
                if y1 > y0 and x1 > x0:
                    oy, ox = rp.core_offsets[r], cp.core_offsets[c]
                    cores.append((r * layout.cols + c, slice(y0, y1), slice(x0, x1),
                                  slice(oy, oy + y1 - y0), slice(ox, ox + x1 - x0)))
        self.cores: tuple[tuple[int, slice, slice, slice, slice], ...] = tuple(cores)
        # every window lies inside the unpadded frame: split_into can merge chunks straight from the frames
        self.windows_inside = self.padded_hw == (self.height, self.width)
        self._pair: np.ndarray | None = None  # padded pair buffer, only made when a split needs it (internal)

    @property
    def chunk_hw(self) -> tuple[int, int]:
        """(ch, cw) px of every chunk."""
        return self.rows_plan.window, self.cols_plan.window

    @property
    def padded_hw(self) -> tuple[int, int]:
        """(H, W) px of the edge-padded frame the grid covers."""
        return self.rows_plan.padded, self.cols_plan.padded

    @property
    def batch_shape(self) -> tuple[int, int, int, int]:
        """(rows*cols, ch, cw, 6): what the backend receives."""
        return (self.layout.n_chunks, *self.chunk_hw, 6)

    @property
    def tiles(self) -> tuple[int, int] | None:
        """(rows, cols) when the chunks tile the frame exactly (no overlap, no padding), else None.

        Then chunk i = r*cols + c is the frame block [r*ch:(r+1)*ch, c*cw:(c+1)*cw] and its core is the whole
        chunk, so a stitch is a pure rearrangement: a backend may reduce each chunk (e.g. pool it onto a grid
        whose cells do not straddle chunks) and place the results, instead of stitching the full frame first."""
        if self.layout.overlap_px or not self.windows_inside:
            return None
        return self.layout.rows, self.layout.cols

    def _check(self, img1: np.ndarray, img2: np.ndarray) -> None:
        for name, img in (("img1", img1), ("img2", img2)):
            if img.shape != (self.height, self.width, 3) or img.dtype != np.uint8:
                raise BackendError(f"chunker for {self.height}x{self.width}x3 u8 got {name} "
                                   f"{'x'.join(map(str, img.shape))} {img.dtype}")

    def pair(self, img1: np.ndarray, img2: np.ndarray) -> np.ndarray:
        """(H,W,3) u8 x2 -> the edge-padded (pH,pW,6) u8 pair in the internal buffer (valid until the next call)."""
        self._check(img1, img2)
        h, w = self.height, self.width
        pair = self._pair
        if pair is None:
            pair = self._pair = np.empty((*self.padded_hw, 6), np.uint8)
        if pair.shape[:2] == (h, w):
            cv2.merge([img1, img2], dst=pair)
            return pair
        pair[:h, :w, :3] = img1
        pair[:h, :w, 3:] = img2
        pair[h:, :w] = pair[h - 1:h, :w]  # edge padding, bottom then right (corner included)
        pair[:, w:] = pair[:, w - 1:w]
        return pair

    def split_into(self, img1: np.ndarray, img2: np.ndarray, out: np.ndarray, channels_first: bool = False) -> None:
        """(H,W,3) u8 x2 -> out (B,ch,cw,6) [frame1 BGR, frame2 BGR], or (B,6,ch,cw) when channels_first; out's
        dtype (u8, f32, ...) is the caller's: the cast happens in the copy."""
        want = (self.layout.n_chunks, 6, *self.chunk_hw) if channels_first else self.batch_shape
        if out.shape != want:
            raise BackendError(f"chunker output buffer {out.shape}, expected {want}")
        if (self.windows_inside and not channels_first and out.dtype == np.uint8
                and out.flags.c_contiguous and out.flags.writeable):
            # cv2.merge writes each (ch,cw,6) chunk in place from ROIs of the frames (out[i] is contiguous, so the
            # dst is used as is): no 1 MB pair buffer to fill and copy out of, only the interleave itself
            self._check(img1, img2)
            for i, (ys, xs) in enumerate(self.windows):
                cv2.merge((img1[ys, xs], img2[ys, xs]), dst=out[i])
            return
        pair = self.pair(img1, img2)
        for i, (ys, xs) in enumerate(self.windows):
            src = pair[ys, xs]
            np.copyto(out[i], src.transpose(2, 0, 1) if channels_first else src, casting="unsafe")

    @property
    def max_shift_px(self) -> int:
        """Longest frame-2 window shift split_shifted_into takes per axis (px): half the longer chunk side, the
        most a phase correlation of one chunk can measure."""
        return max(self.chunk_hw) // 2

    def split_shifted_into(self, img1: np.ndarray, img2: np.ndarray, shifts: np.ndarray, out: np.ndarray,
                           channels_first: bool = False) -> None:
        """split_into with chunk i's frame-2 window moved by shifts[i] = (dx, dy) int px (prealign.py): frame 1's
        windows as always, frame 2's read at window + shift from the whole frame, edge-replicated beyond it.

        One edge-replicated copy of frame 2 with a max_shift_px margin per call (~0.2 ms at 480x352)."""
        want = (self.layout.n_chunks, 6, *self.chunk_hw) if channels_first else self.batch_shape
        if out.shape != want:
            raise BackendError(f"chunker output buffer {out.shape}, expected {want}")
        shifts = np.asarray(shifts)
        m = self.max_shift_px
        if shifts.shape != (self.layout.n_chunks, 2) or np.abs(shifts).max(initial=0) > m:
            raise BackendError(f"chunk shifts {shifts.shape} (max {np.abs(shifts).max(initial=0)} px): expected "
                               f"({self.layout.n_chunks}, 2) with |shift| <= {m} px")
        self._check(img1, img2)
        (ph, pw), (h, w) = self.padded_hw, (self.height, self.width)
        frame1 = img1 if self.windows_inside else self.pair(img1, img2)[..., :3]
        frame2 = cv2.copyMakeBorder(img2, m, m + ph - h, m, m + pw - w, cv2.BORDER_REPLICATE)
        for i, (ys, xs) in enumerate(self.windows):
            dx, dy = int(shifts[i, 0]), int(shifts[i, 1])
            src1 = frame1[ys, xs]
            src2 = frame2[ys.start + m + dy:ys.stop + m + dy, xs.start + m + dx:xs.stop + m + dx]
            if channels_first:
                np.copyto(out[i, :3], src1.transpose(2, 0, 1), casting="unsafe")
                np.copyto(out[i, 3:], src2.transpose(2, 0, 1), casting="unsafe")
            elif out.dtype == np.uint8 and out.flags.c_contiguous and out.flags.writeable:
                cv2.merge((np.ascontiguousarray(src1), src2), dst=out[i])
            else:
                np.copyto(out[i, ..., :3], src1, casting="unsafe")
                np.copyto(out[i, ..., 3:], src2, casting="unsafe")

    def shift_field(self, shifts: np.ndarray, grid_hw: tuple[int, int] | None = None) -> np.ndarray:
        """(H,W,2) float32 px: every chunk's core filled with its (dx, dy) shift, the flow split_shifted_into took
        out of that chunk and the stitched flow gets back; with grid_hw (h, w) its box average on that grid.

        A grid whose cells never straddle two cores (the pooled tiles of the daemon's layout) is filled per core at
        its own size, exactly what the box average gives, without the full-size field (0.5 ms at 480x352)."""
        h, w = self.height, self.width
        gh, gw = (h, w) if grid_hw is None else (int(grid_hw[0]), int(grid_hw[1]))
        cells = []
        for i, ys, xs, _, _ in self.cores:
            y0, y1, x0, x1 = ys.start * gh / h, ys.stop * gh / h, xs.start * gw / w, xs.stop * gw / w
            cells.append((i, y0, y1, x0, x1))
        if all(float(v).is_integer() for c in cells for v in c[1:]):
            field = np.zeros((gh, gw, 2), np.float32)
            for i, y0, y1, x0, x1 in cells:
                field[int(y0):int(y1), int(x0):int(x1)] = shifts[i]
            return field
        field = np.zeros((h, w, 2), np.float32)
        for i, ys, xs, _, _ in self.cores:
            field[ys, xs] = shifts[i]
        return cv2.resize(field, (gw, gh), interpolation=cv2.INTER_AREA)

    def split(self, img1: np.ndarray, img2: np.ndarray) -> np.ndarray:
        """(H,W,3) u8 x2 -> (rows*cols, ch, cw, 6) u8 [frame1 BGR, frame2 BGR], row-major chunk order (new array)."""
        out = np.empty(self.batch_shape, np.uint8)
        self.split_into(img1, img2, out)
        return out

    def stitch_into(self, chunks: np.ndarray, out: np.ndarray, channels_first: bool = False) -> np.ndarray:
        """(B,ch,cw,...) chunks -> out (H,W,...): each chunk's core, hard cut at the seams; with channels_first
        (B,C,ch,cw) -> (C,H,W). Any dtype (raw quantised outputs too). Returns out."""
        n, (ch, cw) = self.layout.n_chunks, self.chunk_hw
        got = (chunks.shape[0], *chunks.shape[2:4]) if channels_first else chunks.shape[:3]
        if chunks.ndim < (4 if channels_first else 3) or tuple(got) != (n, ch, cw):
            raise BackendError(f"stitch expected {n} chunks of {ch}x{cw}, got {chunks.shape}")
        if channels_first:
            for i, ys, xs, cys, cxs in self.cores:
                out[:, ys, xs] = chunks[i, :, cys, cxs]
        else:
            for i, ys, xs, cys, cxs in self.cores:
                out[ys, xs] = chunks[i, cys, cxs]
        return out

    def stitch(self, flow_b: np.ndarray, unc_b: np.ndarray | None) -> tuple[np.ndarray, np.ndarray | None]:
        """(rows*cols, ch, cw, 2) x2 -> (flow (H,W,2), unc (H,W,2)): each chunk's core, hard cut at the seams."""
        expect = (self.layout.n_chunks, *self.chunk_hw)
        if flow_b.shape[:3] != expect or (unc_b is not None and unc_b.shape[:3] != expect):
            raise BackendError(f"stitch expected chunks {expect}, got flow {flow_b.shape}"
                               + ("" if unc_b is None else f", unc {unc_b.shape}"))
        hw = (self.height, self.width)
        flow = self.stitch_into(flow_b, np.empty((*hw, *flow_b.shape[3:]), flow_b.dtype))
        unc = None if unc_b is None else self.stitch_into(unc_b, np.empty((*hw, *unc_b.shape[3:]), unc_b.dtype))
        return flow, unc
