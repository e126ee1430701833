"""Remove the rotational part of the flow using the gyro body rates (Longuet-Higgins & Prazdny).

For a pinhole camera with normalised coords (x, y) and camera angular velocity w = (wx, wy, wz), static
points move by  dx = (x*y*wx - (1+x^2)*wy + y*wz) dt,  dy = ((1+y^2)*wx - x*y*wy - x*wz) dt  (first order
in w*dt, independent of depth). Forward camera: camera (x, y, z) = body FRD (y, z, x), so w_cam = (q, r, p).
"""
from __future__ import annotations

import collections
import math
from dataclasses import dataclass

import numpy as np

from ..flow import Intrinsics
from ..params_schema import param
from ..types import VehicleState


@dataclass(frozen=True)
class DerotationParams:
    """Section "derotation": gyro-based removal of rotational flow."""

    enabled: bool = param(True, "subtract the rotational flow predicted from the body rates")
    max_rate_rad_s: float = param(10.0, "body rates above this are treated as bad telemetry (no derotation)",
                                  "rad/s", 0.1, 100.0)


def camera_rates_rad_s(rates_frd_rad_s: tuple[float, float, float]) -> tuple[float, float, float]:
    """Body FRD rates (p, q, r) rad/s -> forward-camera optical-frame rates (wx, wy, wz) = (q, r, p)."""
    p, q, r = (float(v) for v in rates_frd_rad_s)
    return q, r, p


def rotation_basis_px(intrinsics: Intrinsics, height: int, width: int) -> np.ndarray:
    """(3,H,W,2) float32 px flow per rad of camera rotation about x, y, z (the field is linear in w*dt)."""
    x = ((np.arange(width, dtype=np.float32) - intrinsics.cx) / intrinsics.fx)[None, :]
    y = ((np.arange(height, dtype=np.float32) - intrinsics.cy) / intrinsics.fy)[:, None]
    xy = x * y
    b = np.empty((3, height, width, 2), np.float32)
    b[0, ..., 0], b[0, ..., 1] = intrinsics.fx * xy, intrinsics.fy * (1 + y * y)
    b[1, ..., 0], b[1, ..., 1] = -intrinsics.fx * (1 + x * x), -intrinsics.fy * xy
    b[2, ..., 0], b[2, ..., 1] = intrinsics.fx * y, -intrinsics.fy * x
    return b


def rotational_flow_px(intrinsics: Intrinsics, height: int, width: int,
                       rates_frd_rad_s: tuple[float, float, float], dt_s: float,
                       basis: np.ndarray | None = None) -> np.ndarray:
    """Intrinsics, image size, body rates rad/s, dt s -> (H,W,2) float32 px flow a pure rotation would cause."""
    b = rotation_basis_px(intrinsics, height, width) if basis is None else basis
    wx, wy, wz = (np.float32(w * dt_s) for w in camera_rates_rad_s(rates_frd_rad_s))
    out = b[0] * wx
    out += b[1] * wy
    out += b[2] * wz
    return out


class Derotator:
    """(H,W,2) px flow + VehicleState -> translational (H,W,2) px flow; no-op without attitude telemetry."""

    def __init__(self, params: DerotationParams | None = None) -> None:
        self.params = params or DerotationParams()
        self._basis_key: tuple | None = None
        self._basis: np.ndarray | None = None
        # body rates of the last calls (newest last): a flow pair spanning k frame intervals rotates by the sum of
        # the k intervals' rotations, so its rates are the mean of the last k samples (see apply's span_frames)
        self._recent_rates: collections.deque[tuple[float, float, float] | None] = collections.deque(maxlen=10)

    def _basis_for(self, intrinsics: Intrinsics, h: int, w: int) -> np.ndarray:
        key = (intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy, h, w)
        if key != self._basis_key or self._basis is None:
            self._basis, self._basis_key = rotation_basis_px(intrinsics, h, w), key
        return self._basis

    def usable_rates(self, state: VehicleState | None) -> tuple[float, float, float] | None:
        """The state's body rates when derotation applies, else None (disabled, no telemetry, bad values)."""
        if not self.params.enabled or state is None or not state.has_attitude:
            return None
        try:
            rates = tuple(float(v) for v in state.rates_frd_rad_s)
        except (TypeError, ValueError):
            return None
        if len(rates) != 3 or not all(math.isfinite(v) and abs(v) <= self.params.max_rate_rad_s for v in rates):
            return None
        return rates  # type: ignore[return-value]

    def reset(self) -> None:
        self._recent_rates.clear()

    def apply(self, flow_px: np.ndarray, intrinsics: Intrinsics, dt_s: float,
              state: VehicleState | None, span_frames: int = 1) -> tuple[np.ndarray, bool]:
        """Returns (derotated flow (H,W,2) px, whether a correction was applied).

        span_frames: frame intervals the flow covers (perception.pair_stride), one call per frame: the rotation is
        taken from the mean of the last span_frames calls' rates (this one included); 1 = this call's rates.
        """
        rates = self.usable_rates(state)
        self._recent_rates.append(rates)
        k = min(max(int(span_frames), 1), len(self._recent_rates))
        if k > 1 and rates is not None:
            recent = list(self._recent_rates)[-k:]
            if all(r is not None for r in recent):
                rates = tuple(float(np.mean([r[i] for r in recent])) for i in range(3))  # type: ignore[index]
        if rates is None or not (math.isfinite(dt_s) and dt_s > 0):
            return flow_px, False
        h, w = flow_px.shape[:2]
        rot = rotational_flow_px(intrinsics, h, w, rates, dt_s, self._basis_for(intrinsics, h, w))
        return np.subtract(flow_px, rot, out=rot), True
