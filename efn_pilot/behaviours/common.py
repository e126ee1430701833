"""Flow statistics shared by the behaviours: input checks, sanitising, pooling, smoothing, safe commands."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import cv2
import numpy as np

from ..flow import MIN_SIDE_PX, FlowField, Intrinsics, grid_shape, is_working_grid
from ..types import Command, VehicleState



class BadFlow(ValueError):
    """The flow field cannot be used this frame; the message is the hold reason."""


GRID_WIDTH_PX = 120  # default working width: 480x352 -> 120x88, 240x176 -> 120x88, 160x128 -> 160x128


@dataclass(frozen=True)
class CleanFlow:
    """A checked flow field on the behaviours' working grid (area-averaged from the input resolution).

    flow_px (h,w,2) float32 finite grid px per frame, valid (h,w) bool, unc_px (h,w) float32 grid px or None,
    intrinsics of the grid; scale_xy = input px per grid px, input_intrinsics/input_hw those of the input flow.
    Thresholds given in input px become grid px with px(); results go back with to_input_xy()/to_input_bbox().
    """

    flow_px: np.ndarray
    valid: np.ndarray
    unc_px: np.ndarray | None
    dt_s: float
    timestamp_s: float
    intrinsics: Intrinsics
    scale_xy: tuple[float, float] = (1.0, 1.0)
    input_intrinsics: Intrinsics | None = None
    input_hw: tuple[int, int] | None = None
    all_valid: bool = False  # True when every grid px is valid (lets statistics skip their masks)

    @property
    def shape(self) -> tuple[int, int]:
        return int(self.flow_px.shape[0]), int(self.flow_px.shape[1])

    @property
    def scale(self) -> float:
        """Mean input px per grid px (the x and y factors differ only by rounding)."""
        return 0.5 * (self.scale_xy[0] + self.scale_xy[1])

    def px(self, input_px: float) -> float:
        """A length or speed in input px (or px/s) -> grid px (or px/s)."""
        return float(input_px) / self.scale

    def to_input_xy(self, x: float, y: float) -> tuple[float, float]:
        """Grid pixel-centre coordinates -> input pixel coordinates (a grid px averages sx x sy input px)."""
        sx, sy = self.scale_xy
        return (x + 0.5) * sx - 0.5, (y + 0.5) * sy - 0.5

    def to_input_bbox(self, x0: int, y0: int, x1: int, y1: int) -> tuple[int, int, int, int]:
        """Grid bbox (x0,y0,x1,y1) px, exclusive end -> input bbox px."""
        sx, sy = self.scale_xy
        return (int(round(x0 * sx)), int(round(y0 * sy)), int(round(x1 * sx)), int(round(y1 * sy)))


def _area(a: np.ndarray, gh: int, gw: int) -> np.ndarray:
    """(H,W[,C]) float32 -> (gh,gw[,C]) box average (cv2 INTER_AREA); identity at the same size."""
    if a.shape[:2] == (gh, gw):
        return a
    return cv2.resize(a, (gw, gh), interpolation=cv2.INTER_AREA)


_SQRT2_UP = 1.415  # sqrt(2) rounded up with margin for float32 rounding of the scaled values and of hypot


def _scale_xy(grid: np.ndarray, kx: np.float32, ky: np.float32, in_place: bool) -> np.ndarray:
    """(h,w,2) float32 * (kx, ky) per channel; a new C-contiguous array unless in_place.

    Same float32 products as grid * np.array([kx, ky]), but broadcasting over a last axis of 2 costs ~15x a
    scalar multiply, so equal factors (the usual integer pooling) take one scalar multiply.
    """
    out = grid if in_place else np.empty(grid.shape, np.float32)
    if kx == ky:
        return np.multiply(grid, kx, out=out)
    np.multiply(grid[..., 0], kx, out=out[..., 0])
    np.multiply(grid[..., 1], ky, out=out[..., 1])
    return out


def clean_flow(ff: FlowField, max_flow_px: float, min_valid_frac: float,
               grid_width_px: int = GRID_WIDTH_PX) -> CleanFlow:
    """FlowField (H,W,2) px -> CleanFlow on the working grid: NaN/inf -> invalid, |flow| clipped. Raises BadFlow."""
    flow = getattr(ff, "flow", None)
    if not isinstance(flow, np.ndarray) or flow.ndim != 3 or flow.shape[2] != 2:
        raise BadFlow(f"flow must be (H,W,2), got {getattr(flow, 'shape', type(flow).__name__)}")
    fh, fw = flow.shape[:2]
    if fh < MIN_SIDE_PX or fw < MIN_SIDE_PX:
        raise BadFlow(f"flow too small ({fh}x{fw} px)")
    h, w = _image_hw(ff, (fh, fw))
    dt = _finite_float(getattr(ff, "dt_s", None))
    if dt is None or dt <= 0:
        raise BadFlow(f"bad dt_s {getattr(ff, 'dt_s', None)!r}")
    intr = getattr(ff, "intrinsics", None)
    vals = [_finite_float(getattr(intr, k, None)) for k in ("fx", "fy", "cx", "cy")]
    if any(v is None for v in vals) or vals[0] <= 0 or vals[1] <= 0:  # type: ignore[operator]
        raise BadFlow("bad intrinsics")
    in_intr = Intrinsics(*vals)  # type: ignore[arg-type]
    # a pooled field on a working grid of its own (the perception's, e.g. of its work size) is kept as it is
    pooled = getattr(ff, "image_hw", None) is not None
    gh, gw = (fh, fw) if pooled and is_working_grid((fh, fw), (h, w), grid_width_px) else grid_shape(h, w, grid_width_px)
    sx, sy = w / gw, h / gh
    if flow.dtype == np.float32:
        f32 = flow
    else:
        with np.errstate(over="ignore", invalid="ignore"):
            f32 = flow.astype(np.float32)
    grid = _area(f32, gh, gw)
    # min/max propagate NaN and show +-inf: both finite <=> every value finite (cheaper than isfinite().all())
    lo, hi = float(grid.min()), float(grid.max())
    finite = math.isfinite(lo) and math.isfinite(hi)
    kx, ky = np.float32(1.0 / sx), np.float32(1.0 / sy)
    if finite:  # fast path: a finite box average means every input value was finite
        valid = np.ones((gh, gw), bool)
        all_valid = True
        grid = _scale_xy(grid, kx, ky, in_place=grid is not flow)
    else:
        ok = np.isfinite(f32).all(axis=-1)
        frac = float(ok.mean())
        if frac < min_valid_frac:
            raise BadFlow(f"only {frac:.0%} of the flow is finite (need {min_valid_frac:.0%})")
        f32 = np.where(ok[..., None], f32, np.float32(0.0))
        cover = _area(ok.astype(np.float32), gh, gw)
        valid = cover >= 0.5
        all_valid = bool(valid.all())
        grid = _area(f32, gh, gw) / np.maximum(cover, 1e-6)[..., None]
        grid[~valid] = 0.0
        grid = _scale_xy(grid, kx, ky, in_place=True)
    limit = max_flow_px / (0.5 * (sx + sy))
    # |(u, v)| <= sqrt(2) * max(|u|, |v|): when even that bound is under the limit nothing is clipped, so the
    # magnitude (a slow per-element libm hypot) is only computed when some vector may be over it
    if not (finite and max(-lo, hi) * float(max(kx, ky)) * _SQRT2_UP <= limit):
        mag = np.hypot(grid[..., 0], grid[..., 1])
        over = mag > limit
        if over.any():
            grid[over] *= (limit / mag[over])[:, None]
    unc = _clean_unc(getattr(ff, "uncertainty", None), (fh, fw), (gh, gw), (sx, sy))
    ts = _finite_float(getattr(ff, "timestamp_s", None))
    g_intr = Intrinsics(in_intr.fx / sx, in_intr.fy / sy, (in_intr.cx + 0.5) / sx - 0.5, (in_intr.cy + 0.5) / sy - 0.5)
    return CleanFlow(grid, valid, unc, dt, ts if ts is not None else float("nan"), g_intr, (sx, sy), in_intr, (h, w),
                     all_valid)


def _image_hw(ff: FlowField, flow_hw: tuple[int, int]) -> tuple[int, int]:
    """(H, W) px of the image the flow values refer to: ff.image_hw when set (a pooled field), else flow_hw."""
    hw = getattr(ff, "image_hw", None)
    if hw is None:
        return flow_hw
    try:
        h, w = int(hw[0]), int(hw[1])
    except (TypeError, ValueError, IndexError):
        raise BadFlow(f"bad image_hw {hw!r}") from None
    if h < flow_hw[0] or w < flow_hw[1]:
        raise BadFlow(f"image_hw {h}x{w} is smaller than the flow grid {flow_hw[0]}x{flow_hw[1]}")
    return h, w


def _clean_unc(unc: object, hw: tuple[int, int], ghw: tuple[int, int],
               scale_xy: tuple[float, float]) -> np.ndarray | None:
    """(H,W,2) or (H,W) input px uncertainty -> (h,w) float32 grid px magnitude, non-finite -> +inf; bad shape -> None."""
    if not isinstance(unc, np.ndarray) or unc.shape not in ((*hw, 2), hw):
        return None
    with np.errstate(over="ignore", invalid="ignore"):
        g = _area(unc.astype(np.float32, copy=False), *ghw)
        k = np.float32(2.0 / (scale_xy[0] + scale_xy[1]))
        u = np.hypot(g[..., 0], g[..., 1]) if g.ndim == 3 else np.abs(g)
        u *= k
    # u >= 0 or NaN, so its max is finite exactly when every value is
    if not math.isfinite(float(u.max())):
        u[~np.isfinite(u)] = np.inf
    return u


def _finite_float(v: object) -> float | None:
    try:
        f = float(v)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def confidence_weights(unc_px: np.ndarray | None, valid: np.ndarray, scale_px: float) -> np.ndarray:
    """(H,W) unc px -> (H,W) float32 weights in [0,1]: 1/(1+(u/scale)^2), 0 where invalid."""
    w = valid.astype(np.float32)
    if unc_px is not None:
        with np.errstate(over="ignore", invalid="ignore"):
            d = np.divide(unc_px, max(scale_px, 1e-6))
            np.square(d, out=d)
            np.add(d, 1.0, out=d)
            w = np.divide(w, d, out=d)
        # the clean uncertainty (>= 0, never NaN) gives weights in [0, 1]: skip nan_to_num's full-grid passes
        if not (math.isfinite(float(w.min())) and math.isfinite(float(w.max()))):
            w = np.nan_to_num(w, nan=0.0, posinf=0.0)
    return w


@dataclass(frozen=True)
class PoolEdges:
    """Cell layout of pool_grid for one (H,W,rows,cols): reduceat start indices and px per cell."""

    row_starts: np.ndarray
    col_starts: np.ndarray
    counts: np.ndarray  # (rows,cols) float32


def pool_edges(h: int, w: int, rows: int, cols: int) -> PoolEdges:
    """The (constant per shape) cell layout of pool_grid; cache it per shape to skip linspace per frame."""
    rows, cols = max(1, min(rows, h)), max(1, min(cols, w))
    re = np.linspace(0, h, rows + 1).astype(int)[:-1]
    ce = np.linspace(0, w, cols + 1).astype(int)[:-1]
    counts = np.add.reduceat(np.add.reduceat(np.ones((h, w), np.float32), re, axis=0), ce, axis=1)
    return PoolEdges(re, ce, counts)


def pool_grid(values: np.ndarray, weights: np.ndarray, rows: int, cols: int,
              edges: PoolEdges | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(H,W) values, (H,W) weights -> ((rows,cols) weighted means, (rows,cols) weight fraction per cell).

    edges: pool_edges(H, W, rows, cols), precomputed (must match the shape; None computes it).
    """
    h, w = values.shape
    e = pool_edges(h, w, rows, cols) if edges is None else edges
    re, ce = e.row_starts, e.col_starts
    sw = np.add.reduceat(np.add.reduceat(weights, re, axis=0), ce, axis=1)
    svw = np.add.reduceat(np.add.reduceat(values * weights, re, axis=0), ce, axis=1)
    counts = e.counts if e.counts.dtype == weights.dtype else e.counts.astype(weights.dtype)
    means = np.where(sw > 1e-9, svw / np.maximum(sw, 1e-9), 0.0)
    return means.astype(np.float32, copy=False), (sw / counts).astype(np.float32, copy=False)


def median_divergence(flow_px: np.ndarray, valid: np.ndarray, stride: int = 2, all_valid: bool = False) -> float:
    """(H,W,2) px -> median du/dx + dv/dy (per frame; 2/TTC in frames for a frontal wall) on a stride grid.

    all_valid: every px is valid (CleanFlow.all_valid), so the neighbour mask is skipped.
    """
    f, ok = flow_px[::stride, ::stride], valid[::stride, ::stride]
    if min(ok.shape) < 3:
        return 0.0
    # central differences at interior points whose four neighbours are valid (np.gradient's interior, no copies)
    div = (f[1:-1, 2:, 0] - f[1:-1, :-2, 0] + f[2:, 1:-1, 1] - f[:-2, 1:-1, 1]) * np.float32(0.5 / stride)
    if all_valid:
        return median_inplace(div.reshape(-1))
    m = ok[1:-1, 1:-1] & ok[1:-1, 2:] & ok[1:-1, :-2] & ok[2:, 1:-1] & ok[:-2, 1:-1]
    return median_inplace(div[m]) if m.any() else 0.0


def sub_median(values: np.ndarray, mask: np.ndarray | None, stride: int = 2) -> float:
    """Median of values[mask] over a stride x stride subsample (robust statistics need not see every px).

    mask None: every px (the same as an all-True mask, without building or indexing one).
    """
    v = values[::stride, ::stride]
    if mask is None:
        return median_inplace(v.flatten())  # flatten always copies, so partitioning it in place is safe
    m = mask[::stride, ::stride]
    if not m.any():
        v, m = values, mask
    return median_inplace(v[m]) if m.any() else 0.0


def fast_median(a: np.ndarray) -> float:
    """Median of a 1-D array by one partition (np.median's overhead dominates on the working grid's sizes)."""
    return median_inplace(np.array(a, copy=True))


def median_inplace(a: np.ndarray) -> float:
    """fast_median of a 1-D array the caller owns (a fresh copy): partitions it in place instead of copying it."""
    n = a.size
    if n == 0:
        return 0.0
    k = n // 2
    a.partition(k)
    if n % 2:
        return float(a[k])
    # a[:k] holds the k smallest values, so the (k-1)-th is their max: one partition instead of two
    return 0.5 * (float(a[:k].max()) + float(a[k]))


def perception_latency_s(cf: CleanFlow, now_s: float) -> float:
    """Capture -> behaviour latency (s) of this flow; NaN when the capture time is unknown."""
    if not math.isfinite(cf.timestamp_s) or not math.isfinite(now_s):
        return float("nan")
    return max(0.0, now_s - cf.timestamp_s)


def clampf(x: float, lo: float, hi: float) -> float:
    """Clamp, mapping NaN to 0 (then clamped)."""
    x = float(x)
    if math.isnan(x):
        x = 0.0
    return min(max(x, lo), hi)


class SlewFilter:
    """Scalar first-order low-pass (tau s) followed by a rate limit (units per s); dt from successive now_s."""

    def __init__(self, tau_s: float, max_rate_per_s: float) -> None:
        self.tau_s, self.max_rate = float(tau_s), float(max_rate_per_s)
        self.reset()

    def reset(self, value: float = 0.0) -> None:
        self.value, self._last_s = float(value), None  # type: ignore[assignment]

    def update(self, target: float, now_s: float) -> float:
        dt = 0.0 if self._last_s is None or not math.isfinite(now_s) else min(max(now_s - self._last_s, 0.0), 0.5)
        if math.isfinite(now_s):
            self._last_s = now_s
        target = float(target) if math.isfinite(target) else 0.0
        if dt <= 0.0:
            return self.value
        lp = self.value + (target - self.value) * (dt / (self.tau_s + dt))
        step = self.max_rate * dt
        self.value = min(max(lp, self.value - step), self.value + step)
        return self.value


def state_or_default(state: VehicleState | None) -> VehicleState:
    return state if isinstance(state, VehicleState) else VehicleState()


def safe_command(vel: Sequence[float] | None, acc: Sequence[float] | None, yaw_rate: float | None,
                 now_s: float, validity_s: float, reason: str, *, max_speed_m_s: float = 0.0,
                 max_accel_m_s2: float = 0.0, max_yaw_rate_rad_s: float = 0.0) -> Command:
    """A Command within the behaviour's own limits; non-finite now_s or values -> hold.

    The velocity vector is scaled to at most max_speed_m_s (m/s) and the acceleration vector to max_accel_m_s2
    (m/s^2), direction kept; |yaw rate| is clamped to max_yaw_rate_rad_s (rad/s). One limit per unit: a shared
    number let a yaw rate reach the cruise speed's value and a diagonal speed sqrt(3) times the limit.
    """
    now = now_s if math.isfinite(now_s) else 0.0
    vals = list(vel or ()) + list(acc or ()) + ([yaw_rate] if yaw_rate is not None else [])
    if not math.isfinite(now_s) or not all(math.isfinite(float(v)) for v in vals):
        return Command.hold(now, validity_s, f"hold: non-finite command ({reason})")
    v = _norm_clamped(vel, max_speed_m_s)
    a = _norm_clamped(acc, max_accel_m_s2)
    y = clampf(yaw_rate, -max_yaw_rate_rad_s, max_yaw_rate_rad_s) if yaw_rate is not None else None
    return Command(v, a, y, now + validity_s, reason)  # type: ignore[arg-type]


def _norm_clamped(vec: Sequence[float] | None, limit: float) -> tuple[float, float, float] | None:
    """vec as a 3-tuple of floats, scaled down to length `limit` when longer."""
    if vec is None:
        return None
    x, y, z = (float(c) for c in vec)
    norm = math.sqrt(x * x + y * y + z * z)
    k = limit / norm if norm > limit else 1.0
    return (x * k, y * k, z * k)
