"""FlowField value type, Middlebury .flo IO and the Middlebury colour-wheel visualisation."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FLO_MAGIC = 202021.25
UNKNOWN_FLOW_THRESH = 1e9  # Middlebury marks unknown flow with values above this


class FlowFileError(ValueError):
    """A .flo file is missing, truncated or not a .flo file."""


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in px for the image the flow belongs to."""

    fx: float
    fy: float
    cx: float
    cy: float

    @staticmethod
    def from_hfov(width: int, height: int, hfov_deg: float) -> "Intrinsics":
        f = 0.5 * width / np.tan(np.radians(hfov_deg) / 2)
        return Intrinsics(f, f, (width - 1) / 2, (height - 1) / 2)


MIN_SIDE_PX = 8  # smallest flow grid side the behaviours accept


def grid_shape(h: int, w: int, grid_width_px: int) -> tuple[int, int]:
    """Image (H,W) px -> working grid (h,w): an integer reduction W // grid_width_px (<= 0: full resolution).

    The perception pools its flow to this grid and the behaviours work on it, so both use this one rule.
    """
    if grid_width_px <= 0 or w < 2 * grid_width_px:
        return h, w
    k = w // grid_width_px
    return max(MIN_SIDE_PX, h // k), max(MIN_SIDE_PX, w // k)


GRID_ASPECT_TOLERANCE = 0.1  # a working grid's x and y reduction factors may differ by this fraction


def is_working_grid(grid_hw: tuple[int, int], image_hw: tuple[int, int], grid_width_px: int) -> bool:
    """True when a flow pooled onto grid_hw (h,w) from an image_hw (H,W) image can be worked on as it is.

    It must be as wide as grid_shape makes grids (grid_width_px <= w < 2 * grid_width_px), no larger than the
    image, and about the same reduction in x and y. Why a second rule: with a work size the perception may pool
    onto a grid of the work size (480x352 -> 120x88, the model's in-graph pool) instead of the camera's
    (640x480 -> 128x96, a non-integer pool of the work-size flow); behaviours then take that grid instead of
    resampling it to their own."""
    h, w = int(grid_hw[0]), int(grid_hw[1])
    big_h, big_w = int(image_hw[0]), int(image_hw[1])
    if grid_width_px <= 0 or not (grid_width_px <= w < 2 * grid_width_px):
        return False
    if not (MIN_SIDE_PX <= h <= big_h and w <= big_w):
        return False
    kx, ky = big_w / w, big_h / h
    return abs(kx - ky) <= GRID_ASPECT_TOLERANCE * max(kx, ky)


@dataclass
class FlowField:
    """Dense flow (h,w,2) float32 px from frame t-1 to frame t, uncertainty (h,w,2) px (larger = less sure).

    Values are always px of the camera image of size image_hw (H,W). The arrays may sample that image on a
    coarser grid (h,w) < (H,W): the daemon's perception box-averages its flow to the behaviours' working grid,
    because decoding full-resolution flow only for the behaviours to average it again cost more than 1 ms per
    frame. image_hw None means the arrays are at the image resolution. intrinsics are those of the image.
    timestamp_s is the monotonic capture time of the later frame; dt_s the time between the two frames.
    """

    flow: np.ndarray
    uncertainty: np.ndarray | None
    timestamp_s: float
    dt_s: float
    intrinsics: Intrinsics
    meta: dict = field(default_factory=dict)
    image_hw: tuple[int, int] | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """(h, w) of the flow array (grid samples)."""
        return int(self.flow.shape[0]), int(self.flow.shape[1])

    @property
    def pixel_hw(self) -> tuple[int, int]:
        """(H, W) px of the image whose px the values are in."""
        return (int(self.image_hw[0]), int(self.image_hw[1])) if self.image_hw else self.shape


def read_flo(path: str | Path) -> np.ndarray:
    """Middlebury .flo -> (H,W,2) float32 px; unknown values (>1e9) become NaN."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise FlowFileError(f"{path}: cannot read ({exc.strerror})") from None
    if len(data) < 12 or not np.isclose(np.frombuffer(data[:4], "<f4")[0], FLO_MAGIC):
        raise FlowFileError(f"{path}: not a Middlebury .flo file (bad magic)")
    w, h = (int(v) for v in np.frombuffer(data[4:12], "<i4"))
    if w <= 0 or h <= 0 or len(data) < 12 + w * h * 8:
        raise FlowFileError(f"{path}: truncated .flo (header says {w}x{h})")
    flow = np.frombuffer(data[12 : 12 + w * h * 8], "<f4").reshape(h, w, 2).copy()
    flow[np.abs(flow) > UNKNOWN_FLOW_THRESH] = np.nan
    return flow


def write_flo(path: str | Path, flow: np.ndarray) -> None:
    """(H,W,2) px -> Middlebury .flo."""
    flow = np.asarray(flow, np.float32)
    if flow.ndim != 3 or flow.shape[2] != 2:
        raise ValueError(f"flow must be (H,W,2), got {flow.shape}")
    h, w = flow.shape[:2]
    with open(path, "wb") as f:
        f.write(np.float32(FLO_MAGIC).tobytes())
        f.write(np.array([w, h], "<i4").tobytes())
        f.write(flow.astype("<f4").tobytes())


def _colour_wheel() -> np.ndarray:
    """(55,3) Middlebury colour wheel, RGB 0-255."""
    ry, yg, gc, cb, bm, mr = 15, 6, 4, 11, 13, 6
    cols = []
    cols += [(255, 255 * i / ry, 0) for i in range(ry)]
    cols += [(255 - 255 * i / yg, 255, 0) for i in range(yg)]
    cols += [(0, 255, 255 * i / gc) for i in range(gc)]
    cols += [(0, 255 - 255 * i / cb, 255) for i in range(cb)]
    cols += [(255 * i / bm, 0, 255) for i in range(bm)]
    cols += [(255, 0, 255 - 255 * i / mr) for i in range(mr)]
    return np.array(cols, np.float32)


def flow_to_colour(flow: np.ndarray, max_px: float | None = None) -> np.ndarray:
    """(H,W,2) px -> (H,W,3) u8 BGR Middlebury colour coding; saturation = magnitude / max_px."""
    u = np.nan_to_num(flow[..., 0].astype(np.float32))
    v = np.nan_to_num(flow[..., 1].astype(np.float32))
    mag = np.hypot(u, v)
    scale = float(max_px) if max_px else max(float(np.percentile(mag, 99)), 1e-3)
    u, v, mag = u / scale, v / scale, np.minimum(mag / scale, 1.0)
    wheel = _colour_wheel()
    n = len(wheel)
    a = np.arctan2(-v, -u) / np.pi
    fk = (a + 1) / 2 * (n - 1)
    k0 = np.floor(fk).astype(int) % n
    k1 = (k0 + 1) % n
    f = (fk - np.floor(fk))[..., None]
    col = (1 - f) * wheel[k0] + f * wheel[k1]
    col = 255 - mag[..., None] * (255 - col)
    return np.clip(col[..., ::-1], 0, 255).astype(np.uint8)


def endpoint_error(pred: np.ndarray, gt: np.ndarray, valid: np.ndarray | None = None) -> float:
    """Mean EPE in px over pixels where gt is known (and valid, if given)."""
    ok = _known(gt, valid)
    d = np.linalg.norm(pred[..., :2] - np.nan_to_num(gt), axis=-1)
    return float(d[ok].mean()) if ok.any() else float("nan")


def _known(gt: np.ndarray, valid: np.ndarray | None) -> np.ndarray:
    """(H,W) bool: ground truth finite in both components, and valid where a mask is given."""
    ok = np.isfinite(gt).all(axis=-1)
    if valid is not None:
        ok &= valid.astype(bool)
    return ok


SPEED_BANDS_PX = (("s0-10", 0.0, 10.0), ("s10-40", 10.0, 40.0), ("s40+", 40.0, float("inf")))
"""MPI-Sintel's speed bands: (name, lower px, upper px) of the ground-truth flow magnitude, lower <= |gt| < upper."""


def endpoint_error_sums_by_speed(pred: np.ndarray, gt: np.ndarray,
                                 valid: np.ndarray | None = None) -> dict[str, tuple[float, int]]:
    """{band: (sum of EPE px, pixel count)} over known (and valid) pixels, banded by ground-truth speed.

    Why sums, not means: a dataset's band EPE pools pixels over all its pairs (as Sintel's s0-10/s10-40/s40+ do),
    and a pair may have no pixel in a band. Why bands at all: one mean hides where a network fails; large
    displacements (s40+) are a few percent of pixels and can carry a third of the EPE.
    """
    d = np.linalg.norm(pred[..., :2] - np.nan_to_num(gt), axis=-1)
    return {name: (float(d[m].sum()), int(m.sum())) for name, m in speed_band_masks(gt, valid).items()}


def speed_band_masks(gt: np.ndarray, valid: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """{band: (H,W) bool} of the known (and valid) pixels whose ground-truth speed lies in each SPEED_BANDS_PX band."""
    ok = _known(gt, valid)
    speed = np.linalg.norm(np.nan_to_num(gt), axis=-1)
    return {name: ok & (speed >= lo) & (speed < hi) for name, lo, hi in SPEED_BANDS_PX}
