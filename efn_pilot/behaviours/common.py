"""Flow statistics shared by the behaviours: input checks, sanitising, pooling, smoothing, safe commands."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..flow import FlowField, Intrinsics
from ..types import Command, VehicleState

MIN_SIDE_PX = 8


class BadFlow(ValueError):
    """The flow field cannot be used this frame; the message is the hold reason."""


@dataclass(frozen=True)
class CleanFlow:
    """A checked flow field: (H,W,2) float32 finite px, (H,W) bool valid, (H,W) float32 unc px or None."""

    flow_px: np.ndarray
    valid: np.ndarray
    unc_px: np.ndarray | None
    dt_s: float
    timestamp_s: float
    intrinsics: Intrinsics

    @property
    def shape(self) -> tuple[int, int]:
        return int(self.flow_px.shape[0]), int(self.flow_px.shape[1])


def clean_flow(ff: FlowField, max_flow_px: float, min_valid_frac: float) -> CleanFlow:
    """FlowField -> CleanFlow: NaN/inf -> invalid (zeroed), magnitude clipped to max_flow_px. Raises BadFlow."""
    flow = getattr(ff, "flow", None)
    if not isinstance(flow, np.ndarray) or flow.ndim != 3 or flow.shape[2] != 2:
        raise BadFlow(f"flow must be (H,W,2), got {getattr(flow, 'shape', type(flow).__name__)}")
    h, w = flow.shape[:2]
    if h < MIN_SIDE_PX or w < MIN_SIDE_PX:
        raise BadFlow(f"flow too small ({h}x{w} px)")
    dt = _finite_float(getattr(ff, "dt_s", None))
    if dt is None or dt <= 0:
        raise BadFlow(f"bad dt_s {getattr(ff, 'dt_s', None)!r}")
    intr = getattr(ff, "intrinsics", None)
    vals = [_finite_float(getattr(intr, k, None)) for k in ("fx", "fy", "cx", "cy")]
    if any(v is None for v in vals) or vals[0] <= 0 or vals[1] <= 0:  # type: ignore[operator]
        raise BadFlow("bad intrinsics")
    flow = flow.astype(np.float32, copy=True)
    with np.errstate(over="ignore", invalid="ignore"):
        all_finite = bool(np.isfinite(flow.sum(dtype=np.float64)))
    if all_finite:  # fast path: a finite sum means every value is finite
        valid = np.ones((h, w), bool)
    else:
        valid = np.isfinite(flow).all(axis=-1)
        frac = float(valid.mean())
        if frac < min_valid_frac:
            raise BadFlow(f"only {frac:.0%} of the flow is finite (need {min_valid_frac:.0%})")
        flow[~valid] = 0.0
    mag = np.hypot(flow[..., 0], flow[..., 1])
    over = mag > max_flow_px
    if over.any():
        flow[over] *= (max_flow_px / mag[over])[:, None]
    unc = _clean_unc(getattr(ff, "uncertainty", None), (h, w))
    ts = _finite_float(getattr(ff, "timestamp_s", None))
    return CleanFlow(flow, valid, unc, dt, ts if ts is not None else float("nan"), Intrinsics(*vals))  # type: ignore[arg-type]


def _clean_unc(unc: object, hw: tuple[int, int]) -> np.ndarray | None:
    """(H,W,2) or (H,W) uncertainty -> (H,W) float32 magnitude px, non-finite -> +inf; wrong shape -> None."""
    if not isinstance(unc, np.ndarray):
        return None
    if unc.shape == (*hw, 2):
        u = np.hypot(unc[..., 0].astype(np.float32), unc[..., 1].astype(np.float32))
    elif unc.shape == hw:
        u = np.abs(unc.astype(np.float32))
    else:
        return None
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
            w = w / (1.0 + np.square(unc_px / max(scale_px, 1e-6)))
        w = np.nan_to_num(w, nan=0.0, posinf=0.0)
    return w


def pool_grid(values: np.ndarray, weights: np.ndarray, rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """(H,W) values, (H,W) weights -> ((rows,cols) weighted means, (rows,cols) weight fraction per cell)."""
    h, w = values.shape
    rows, cols = max(1, min(rows, h)), max(1, min(cols, w))
    re = np.linspace(0, h, rows + 1).astype(int)[:-1]
    ce = np.linspace(0, w, cols + 1).astype(int)[:-1]
    sw = np.add.reduceat(np.add.reduceat(weights, re, axis=0), ce, axis=1)
    svw = np.add.reduceat(np.add.reduceat(values * weights, re, axis=0), ce, axis=1)
    counts = np.add.reduceat(np.add.reduceat(np.ones_like(weights), re, axis=0), ce, axis=1)
    means = np.where(sw > 1e-9, svw / np.maximum(sw, 1e-9), 0.0)
    return means.astype(np.float32), (sw / counts).astype(np.float32)


def median_divergence(flow_px: np.ndarray, valid: np.ndarray, stride: int = 2) -> float:
    """(H,W,2) px -> median du/dx + dv/dy (per frame; 2/TTC in frames for a frontal wall) on a stride grid."""
    f, ok = flow_px[::stride, ::stride], valid[::stride, ::stride].copy()
    if min(ok.shape) < 3:
        return 0.0
    div = np.gradient(f[..., 0], float(stride), axis=1) + np.gradient(f[..., 1], float(stride), axis=0)
    ok[0, :] = ok[-1, :] = ok[:, 0] = ok[:, -1] = False
    ok[1:, :] &= valid[::stride, ::stride][:-1, :]
    ok[:-1, :] &= valid[::stride, ::stride][1:, :]
    ok[:, 1:] &= valid[::stride, ::stride][:, :-1]
    ok[:, :-1] &= valid[::stride, ::stride][:, 1:]
    return float(np.median(div[ok])) if ok.any() else 0.0


def sub_median(values: np.ndarray, mask: np.ndarray, stride: int = 2) -> float:
    """Median of values[mask] over a stride x stride subsample (robust statistics need not see every px)."""
    v, m = values[::stride, ::stride], mask[::stride, ::stride]
    if not m.any():
        v, m = values, mask
    return float(np.median(v[m])) if m.any() else 0.0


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
                 now_s: float, validity_s: float, reason: str, limit: float) -> Command:
    """Build a Command with every value clamped to +-limit; non-finite now_s or values -> hold."""
    now = now_s if math.isfinite(now_s) else 0.0
    vals = list(vel or ()) + list(acc or ()) + ([yaw_rate] if yaw_rate is not None else [])
    if not math.isfinite(now_s) or not all(math.isfinite(float(v)) for v in vals):
        return Command.hold(now, validity_s, f"hold: non-finite command ({reason})")
    v = tuple(clampf(x, -limit, limit) for x in vel) if vel is not None else None
    a = tuple(clampf(x, -limit, limit) for x in acc) if acc is not None else None
    y = clampf(yaw_rate, -limit, limit) if yaw_rate is not None else None
    return Command(v, a, y, now + validity_s, reason)  # type: ignore[arg-type]
