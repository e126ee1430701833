"""free_space: steer toward the region of lowest translational flow near the goal direction.

Per pixel, nearness = |flow| / (dt * max(r, r_min)) with r the normalised distance from the principal point:
for forward flight this is V/Z (1/s, inverse time to contact), so the centre of the view is not mistaken for
free space just because forward flow vanishes at the focus of expansion. Nearness (weighted down where the
uncertainty is high) is pooled over a coarse grid; each column gets cost = nearness + goal_weight*|bearing -
goal|, and lateral velocity and/or yaw rate steer toward the cheapest column (low-passed, rate-limited).
Forward speed = min(cruise, governor cap), reduced when the whole view looms (median nearness or divergence).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..flow import FlowField, Intrinsics
from ..params_schema import param
from ..types import Command, VehicleState
from .common import (BadFlow, PoolEdges, SlewFilter, clean_flow, confidence_weights, median_divergence,
                     perception_latency_s, pool_edges, pool_grid, safe_command, state_or_default, sub_median)
from .derotation import Derotator
from .governor import LatencyGovernor


@dataclass(frozen=True)
class FreeSpaceParams:
    """Section "free_space": static obstacle avoidance by flow magnitude."""

    cruise_speed_m_s: float = param(1.0, "forward speed when the view is clear (capped by the governor)", "m/s", 0.0, 20.0)
    goal_bearing_rad: float = param(0.0, "goal direction relative to the heading (+ = right)", "rad", -1.5, 1.5)
    goal_weight: float = param(0.5, "column cost per rad away from the goal (nearness cost is 0..1)", "1/rad", 0.0, 10.0)
    grid_rows: int = param(4, "rows of the pooling grid over the band", "", 1, 32)
    grid_cols: int = param(9, "columns of the pooling grid (steering resolution)", "", 2, 64)
    band_top_frac: float = param(0.15, "top of the image band used (fraction of height; skips the ceiling)", "", 0.0, 0.9)
    band_bottom_frac: float = param(0.8, "bottom of the band (fraction of height; skips the floor)", "", 0.1, 1.0)
    eccentricity_min: float = param(0.15, "floor of the normalised radius in the nearness normalisation", "", 0.01, 2.0)
    foe_from_velocity: bool = param(True, "with velocity telemetry: normalise by the distance from the focus of "
                                    "expansion at the direction of travel (else the image centre)")
    max_foe_offset: float = param(1.0, "the focus of expansion is clamped to this normalised offset (1 = 45 deg)",
                                  "", 0.0, 5.0)
    nearness_ref_1_s: float = param(0.5, "nearness at which a column costs 1 (costs scale with max(this, max column))", "1/s", 0.01, 100.0)
    steer: str = param("lateral", "how to steer: lateral velocity, yaw rate or both", choices=("lateral", "yaw", "both"))
    lateral_gain_m_s_rad: float = param(2.0, "lateral speed per rad of target bearing", "m/s/rad", 0.0, 20.0)
    max_lateral_m_s: float = param(1.0, "lateral speed limit", "m/s", 0.0, 10.0)
    lateral_slew_m_s2: float = param(2.0, "lateral speed rate limit", "m/s^2", 0.01, 50.0)
    yaw_gain_1_s: float = param(1.5, "yaw rate per rad of target bearing", "1/s", 0.0, 20.0)
    max_yaw_rate_rad_s: float = param(1.0, "yaw rate limit", "rad/s", 0.0, 6.0)
    yaw_slew_rad_s2: float = param(3.0, "yaw rate rate limit", "rad/s^2", 0.01, 100.0)
    smoothing_tau_s: float = param(0.15, "low-pass time constant of the steering outputs", "s", 0.0, 5.0)
    deadband_rad: float = param(0.03, "target bearings inside this steer straight", "rad", 0.0, 0.5)
    loom_slow_1_s: float = param(0.5, "inverse time to contact where forward speed starts to drop", "1/s", 0.01, 100.0)
    loom_stop_1_s: float = param(1.0, "inverse time to contact where forward speed reaches zero", "1/s", 0.02, 200.0)
    use_uncertainty: bool = param(True, "weight pixels down by their predicted flow uncertainty")
    uncertainty_scale_px: float = param(1.0, "uncertainty at which a pixel's weight halves", "px", 0.01, 100.0)
    min_cell_weight: float = param(0.2, "cells with less valid weight than this count as blocked", "", 0.0, 1.0)
    max_flow_px: float = param(500.0, "flow magnitudes above this are clipped", "px", 1.0, 1e5)
    min_valid_frac: float = param(0.3, "hold when less of the flow than this is finite", "", 0.0, 1.0)
    grid_width_px: int = param(120, "flow is box-averaged to about this width first (0 = full resolution)", "px", 0, 4096)
    command_validity_s: float = param(0.3, "validity of each command", "s", 0.02, 3.0)


_SMOOTH3 = np.array([0.25, 0.5, 0.25])  # read-only constant: the column cost smoothing kernel
_SMOOTH3.flags.writeable = False


def _smooth3(a: np.ndarray) -> np.ndarray:
    """(n,) -> (n,) float64 [0.25, 0.5, 0.25] smoothing with edge padding.

    np.convolve(np.pad(a, 1, mode="edge"), kernel, "valid") with the edge pad written directly: np.pad's
    generality costs more than the rest of the column arithmetic; the convolution itself is unchanged.
    """
    padded = np.empty(a.shape[0] + 2, np.float64)
    padded[1:-1] = a
    padded[0], padded[-1] = a[0], a[-1]
    return np.convolve(padded, _SMOOTH3, mode="valid")


class FreeSpaceBehaviour:
    """FlowField + VehicleState -> body velocity (vx forward, vy lateral) and yaw rate."""

    def __init__(self, params: FreeSpaceParams | None = None, derotator: Derotator | None = None,
                 governor: LatencyGovernor | None = None) -> None:
        self.params = params or FreeSpaceParams()
        self.derotator = derotator or Derotator()
        self.governor = governor or LatencyGovernor()
        p = self.params
        self._vy = SlewFilter(p.smoothing_tau_s, p.lateral_slew_m_s2)
        self._yaw = SlewFilter(p.smoothing_tau_s, p.yaw_slew_rad_s2)
        self._vx = SlewFilter(p.smoothing_tau_s, 2.0 * max(p.cruise_speed_m_s, 0.5))
        self._radius_key: tuple | None = None
        self._inv_radius = np.ones((1, 1), np.float32)
        self._edges_key: tuple | None = None
        self._edges: PoolEdges | None = None
        self._columns_key: tuple | None = None
        self._columns: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self.debug: dict = {}

    def reset(self) -> None:
        for f in (self._vy, self._yaw, self._vx):
            f.reset()
        self.governor.reset()
        self.debug = {}

    def nearness_1_s(self, flow_px: np.ndarray, dt_s: float, intr: Intrinsics, row0: int = 0,
                     foe: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """(h,w,2) px per frame (rows from row0 of the image), FOE (normalised x, y) -> (h,w) float32 nearness 1/s.

        Translation T over depth Z moves a point by (Tz/Z)*(p - foe) (normalised), so |flow|/|p - foe| = Tz/Z.
        """
        h, w = flow_px.shape[:2]
        key = (intr.fx, intr.fy, intr.cx, intr.cy, h, w, row0, foe)
        if key != self._radius_key:
            x = ((np.arange(w, dtype=np.float32) - intr.cx) / intr.fx - np.float32(foe[0]))[None, :]
            y = ((np.arange(row0, row0 + h, dtype=np.float32) - intr.cy) / intr.fy - np.float32(foe[1]))[:, None]
            self._inv_radius = 1.0 / np.maximum(np.sqrt(x * x + y * y), self.params.eccentricity_min)
            self._radius_key = key
        # flow in px -> normalised image units, per second, over eccentricity
        if intr.fx == intr.fy:  # square px: one division of the whole block instead of two strided ones
            q = flow_px / intr.fx
            fn = np.hypot(q[..., 0], q[..., 1])
        else:
            fn = np.hypot(flow_px[..., 0] / intr.fx, flow_px[..., 1] / intr.fy)
        return (fn * (self._inv_radius / dt_s)).astype(np.float32, copy=False)

    def _pool_edges(self, h: int, w: int) -> PoolEdges:
        """pool_grid's cell layout for an (h,w) band, cached while the band's shape holds."""
        key = (h, w, self.params.grid_rows, self.params.grid_cols)
        if key != self._edges_key or self._edges is None:
            self._edges, self._edges_key = pool_edges(*key), key
        return self._edges

    def _column_consts(self, w: int, cols: int, cx: float, fx: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-column constants for (grid width, columns, intrinsics), cached: centres (grid px), bearings (rad)
        and goal cost goal_weight * |bearing - goal|; they only change with the input size or intrinsics."""
        key = (w, cols, cx, fx)
        if key != self._columns_key or self._columns is None:
            p = self.params
            col_x = (np.arange(cols) + 0.5) * (w / cols) - 0.5  # column centres, grid pixel coordinates
            bearing = np.arctan((col_x - cx) / fx)
            self._columns = col_x, bearing, p.goal_weight * np.abs(bearing - p.goal_bearing_rad)
            self._columns_key = key
        return self._columns

    def foe(self, state: VehicleState) -> tuple[float, float]:
        """Focus of expansion (normalised image x right, y down) from velocity telemetry; (0, 0) without it."""
        p = self.params
        if not p.foe_from_velocity or not state.has_position:
            return 0.0, 0.0
        try:
            vn, ve, vd = (float(v) for v in state.velocity_ned_m_s)
            yaw = float(state.yaw_rad)
        except (TypeError, ValueError):
            return 0.0, 0.0
        vx = math.cos(yaw) * vn + math.sin(yaw) * ve
        vy = -math.sin(yaw) * vn + math.cos(yaw) * ve
        if not all(math.isfinite(v) for v in (vx, vy, vd)) or vx < 0.1:
            return 0.0, 0.0
        lim = p.max_foe_offset
        # quantised to 0.02 so the cached radius map is reused while the direction of travel holds
        return (round(min(max(vy / vx, -lim), lim) * 50) / 50, round(min(max(vd / vx, -lim), lim) * 50) / 50)

    def update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        """One frame -> Command; debug is refreshed every call (its "reason" is the command's)."""
        cmd = self._update(flow, state, now_s)
        self.debug["reason"] = cmd.reason
        return cmd

    def _update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        p = self.params
        state = state_or_default(state)
        try:
            cf = clean_flow(flow, p.max_flow_px, p.min_valid_frac, p.grid_width_px)
        except BadFlow as exc:
            self.debug = {"state": "hold", "reason": str(exc)}
            return Command.hold(now_s if math.isfinite(now_s) else 0.0, p.command_validity_s, f"hold: {exc}")
        self.governor.observe(perception_latency_s(cf, now_s))
        flow_t, derotated = self.derotator.apply(cf.flow_px, cf.intrinsics, cf.dt_s, state)
        h, w = cf.shape
        r0 = int(round(p.band_top_frac * h))
        r1 = max(r0 + 1, int(round(max(p.band_bottom_frac, p.band_top_frac) * h)))
        foe = self.foe(state)
        near = self.nearness_1_s(flow_t[r0:r1], cf.dt_s, cf.intrinsics, r0, foe)
        unc = cf.unc_px[r0:r1] if p.use_uncertainty and cf.unc_px is not None else None
        valid = cf.valid[r0:r1]
        weights = confidence_weights(unc, valid, cf.px(p.uncertainty_scale_px))
        cells, cell_w = pool_grid(near, weights, p.grid_rows, p.grid_cols, self._pool_edges(*near.shape))
        blocked = cell_w < p.min_cell_weight
        col_near = np.where(blocked, np.inf, cells).max(axis=0)  # a column is as near as its nearest cell
        known = np.isfinite(col_near)
        finite_near = col_near[known]
        ref = max(p.nearness_ref_1_s, float(finite_near.max()) if finite_near.size else 0.0)
        col_cost_near = np.where(known, col_near / ref, 2.0)
        cols = col_cost_near.shape[0]
        col_x, bearing, goal_cost = self._column_consts(w, cols, cf.intrinsics.cx, cf.intrinsics.fx)
        cost = _smooth3(col_cost_near) + goal_cost
        best = int(np.argmin(cost))
        target = float(bearing[best])
        if abs(target) < p.deadband_rad:
            target = 0.0
        # looming: the whole view approaches -> slow down (valid & (weights > 0); None: every px)
        if unc is None:  # weights are the valid mask itself
            ok = None if cf.all_valid else valid
        else:
            ok = weights > 0 if cf.all_valid else valid & (weights > 0)
        loom_near = sub_median(near, ok)
        loom_div = 0.5 * median_divergence(flow_t, cf.valid, all_valid=cf.all_valid) / cf.dt_s
        loom = max(loom_near, loom_div, 0.0)
        span = max(p.loom_stop_1_s - p.loom_slow_1_s, 1e-6)
        loom_factor = min(max((p.loom_stop_1_s - loom) / span, 0.0), 1.0)
        cap = self.governor.cap_m_s()
        vx_target = min(p.cruise_speed_m_s, cap) * loom_factor
        vy_target = p.lateral_gain_m_s_rad * target if p.steer in ("lateral", "both") else 0.0
        yaw_target = p.yaw_gain_1_s * target if p.steer in ("yaw", "both") else 0.0
        vy_target = min(max(vy_target, -p.max_lateral_m_s), p.max_lateral_m_s)
        yaw_target = min(max(yaw_target, -p.max_yaw_rate_rad_s), p.max_yaw_rate_rad_s)
        vx = self._vx.update(vx_target, now_s)
        if vx_target < vx:  # speed up smoothly, slow down at once
            vx = self._vx.value = vx_target
        vy = self._vy.update(vy_target, now_s)
        yaw = self._yaw.update(yaw_target, now_s)
        side = "right" if target > 0 else "left" if target < 0 else "straight"
        state_name = "cruise" if loom_factor >= 1.0 else "slow" if loom_factor > 0 else "stop"
        self.debug = {
            "state": state_name, "nearness_grid": cells, "column_cost": cost, "target_bearing_rad": target,
            "target_col": best, "inv_ttc_1_s": loom, "loom_factor": loom_factor, "speed_cap_m_s": cap,
            "latency_s": self.governor.latency_s, "derotated": derotated, "foe": foe,
            "safe_point_px": cf.to_input_xy(float(col_x[best]), 0.5 * (r0 + r1) - 0.5),
        }
        return safe_command((vx, vy, 0.0), None, yaw, now_s, p.command_validity_s,
                            f"free_space {state_name} {side}",
                            max_speed_m_s=math.hypot(p.cruise_speed_m_s, p.max_lateral_m_s),
                            max_yaw_rate_rad_s=p.max_yaw_rate_rad_s)
