"""dodge: detect a thrown object as a connected region of high background-compensated flow and evade it.

watch -> (N-frame confirmation) -> dodge (acceleration normal to the obstacle's image motion, away from its
line of travel, for dodge_s) -> hold (zero velocity = brake, for hold_s) -> watch again (when rearm).
N = ceil(log(1-DR_s)/log(1-DR)) from the governor's detection rates; the object is confirmed when it was seen
in at least ceil(confirm_fraction*N) of the last N frames. A committed dodge is finished even if frames turn bad.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from enum import Enum

import cv2
import numpy as np

from ..flow import FlowField
from ..params_schema import param
from ..types import Command, VehicleState
from .common import (BadFlow, CleanFlow, clean_flow, perception_latency_s, safe_command, state_or_default,
                     sub_median)
from .derotation import Derotator
from .governor import LatencyGovernor

ESCAPE_DIRS = {"up": (0.0, -1.0), "down": (0.0, 1.0), "left": (-1.0, 0.0), "right": (1.0, 0.0)}


class DodgeState(str, Enum):
    WATCH = "watch"
    DODGE = "dodge"
    HOLD = "hold"


@dataclass(frozen=True)
class DodgeParams:
    """Section "dodge": dynamic obstacle evasion."""

    residual_min_px_s: float = param(60.0, "obstacle pixels: flow minus the background median above this", "px/s", 1.0, 1e5)
    residual_mad_k: float = param(4.0, "... and above k times the residual's median absolute deviation", "", 0.0, 50.0)
    min_area_frac: float = param(0.002, "smallest obstacle region, fraction of the image", "", 1e-5, 0.5)
    max_area_frac: float = param(0.6, "regions larger than this are ego-motion, not an obstacle", "", 0.01, 1.0)
    use_uncertainty: bool = param(True, "lower the threshold where the predicted uncertainty is high (object boundaries)")
    uncertainty_hi_px: float = param(1.5, "uncertainty above which a pixel counts as uncertain", "px", 0.01, 100.0)
    uncertainty_relax: float = param(0.5, "threshold multiplier at uncertain pixels", "", 0.05, 1.0)
    confirm_fraction: float = param(0.5, "confirmed when seen in ceil(fraction*N) of the last N frames", "", 0.01, 1.0)
    accel_m_s2: float = param(6.0, "dodge acceleration (clamped to the governor's A_max)", "m/s^2", 0.1, 100.0)
    dodge_s: float = param(0.4, "duration of the acceleration", "s", 0.02, 5.0)
    hold_s: float = param(2.0, "zero-velocity brake and hold after the dodge", "s", 0.0, 60.0)
    rearm: bool = param(True, "watch again after the hold (False: stay in hold until reset)")
    motion_min_px_s: float = param(30.0, "obstacle motion below this: escape straight away from it", "px/s", 0.0, 1e4)
    default_escape: str = param("up", "escape direction when the obstacle sits on the image centre",
                                choices=tuple(ESCAPE_DIRS))
    max_flow_px: float = param(500.0, "flow magnitudes above this are clipped", "px", 1.0, 1e5)
    min_valid_frac: float = param(0.3, "hold when less of the flow than this is finite", "", 0.0, 1.0)
    grid_width_px: int = param(120, "flow is box-averaged to about this width first (0 = full resolution)", "px", 0, 4096)
    command_validity_s: float = param(0.2, "validity of each command", "s", 0.02, 3.0)


@dataclass(frozen=True)
class Obstacle:
    """One frame's obstacle: (h,w) bool grid mask; bbox, centroid px, mean residual motion (2,) px/s: input px."""

    mask: np.ndarray
    bbox: tuple[int, int, int, int]
    centroid_px: tuple[float, float]
    motion_px_s: tuple[float, float]
    area_frac: float


def _residual_px_s(flow_px: np.ndarray, bg0: np.float32, bg1: np.float32, dt_s: float) -> np.ndarray:
    """(h,w,2) flow px/frame minus the background (bg0, bg1) px/frame, per second -> new (h,w,2) float32.

    The same values as (flow_px - np.array([bg0, bg1])) / dt_s, channel by channel: broadcasting a (2,)
    vector over the last axis runs a length-2 inner loop per px and costs several times as much.
    """
    out = np.empty(flow_px.shape, np.result_type(flow_px, bg0))
    np.subtract(flow_px[..., 0], bg0, out=out[..., 0])
    np.subtract(flow_px[..., 1], bg1, out=out[..., 1])
    out /= dt_s
    return out


def detect_obstacle(cf: CleanFlow, flow_px: np.ndarray, params: DodgeParams) -> Obstacle | None:
    """(h,w,2) grid px flow -> the largest connected region moving against the median background, or None."""
    ok = None if cf.all_valid else cf.valid  # None: every px valid (the medians skip the mask)
    bg0, bg1 = sub_median(flow_px[..., 0], ok), sub_median(flow_px[..., 1], ok)
    resid = _residual_px_s(flow_px, np.float32(bg0), np.float32(bg1), cf.dt_s)  # grid px/s
    rmag = np.hypot(resid[..., 0], resid[..., 1])
    mad = sub_median(rmag, ok)
    thr0 = max(cf.px(params.residual_min_px_s), params.residual_mad_k * mad)
    if params.use_uncertainty and cf.unc_px is not None:
        thr = np.where(cf.unc_px > cf.px(params.uncertainty_hi_px), np.float32(thr0 * params.uncertainty_relax),
                       np.float32(thr0))
        mask = rmag > thr
    else:
        mask = rmag > thr0
    if ok is not None:
        mask &= ok
    h, w = mask.shape
    # no region can be larger than all mask px together: below the smallest area, skip the labelling
    if not mask.any() or float(np.count_nonzero(mask)) / (h * w) < params.min_area_frac:
        return None
    n, labels, stats, cents = cv2.connectedComponentsWithStats(mask.view(np.uint8), connectivity=8)
    if n <= 1:
        return None
    i = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    area = float(stats[i, cv2.CC_STAT_AREA]) / (h * w)
    if not (params.min_area_frac <= area <= params.max_area_frac):
        return None
    region = labels == i
    x, y, bw, bh = (int(v) for v in stats[i, :4])
    motion = resid[region].mean(axis=0)
    sx, sy = cf.scale_xy
    return Obstacle(region, cf.to_input_bbox(x, y, x + bw, y + bh), cf.to_input_xy(float(cents[i][0]), float(cents[i][1])),
                    (float(motion[0]) * sx, float(motion[1]) * sy), area)


def escape_direction(obs: Obstacle, cx: float, cy: float, params: DodgeParams) -> tuple[float, float]:
    """Unit image-plane direction (right, down) normal to the obstacle's motion, away from its line of travel."""
    mx, my = obs.motion_px_s
    ox, oy = obs.centroid_px[0] - cx, obs.centroid_px[1] - cy  # obstacle relative to the camera axis
    speed = math.hypot(mx, my)
    if speed >= params.motion_min_px_s:
        nx, ny = -my / speed, mx / speed
        side = nx * ox + ny * oy
        if abs(side) > 1e-6:
            return (nx, ny) if side < 0 else (-nx, -ny)
        # the line passes through the centre: either normal, prefer the configured side
        dx, dy = ESCAPE_DIRS[params.default_escape]
        return (nx, ny) if nx * dx + ny * dy >= 0 else (-nx, -ny)
    r = math.hypot(ox, oy)
    if r > 1.0:
        return -ox / r, -oy / r
    return ESCAPE_DIRS[params.default_escape]


class DodgeBehaviour:
    """watch/dodge/hold over flow fields; commands body acceleration while dodging, zero velocity otherwise."""

    def __init__(self, params: DodgeParams | None = None, derotator: Derotator | None = None,
                 governor: LatencyGovernor | None = None) -> None:
        self.params = params or DodgeParams()
        self.derotator = derotator or Derotator()
        self.governor = governor or LatencyGovernor()
        self.reset()

    @property
    def window_frames(self) -> int:
        """N of the (1-DR)^N rule."""
        return self.governor.detections_needed

    @property
    def hits_needed(self) -> int:
        return max(1, math.ceil(self.params.confirm_fraction * self.window_frames - 1e-9))

    def reset(self) -> None:
        self.state = DodgeState.WATCH
        self._window: deque[bool] = deque(maxlen=self.window_frames)
        self._first_s: float | None = None
        self._entered_s = 0.0
        self._accel: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.reaction_s: float | None = None
        self.governor.reset()
        self.debug: dict = {"state": self.state.value, "detected": False, "reaction_s": None}

    def update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        """One frame -> Command; debug is refreshed every call (its "reason" is the command's)."""
        cmd = self._update(flow, state, now_s)
        self.debug["reason"] = cmd.reason
        return cmd

    def _update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        p = self.params
        now = now_s if math.isfinite(now_s) else 0.0
        state = state_or_default(state)
        obs: Obstacle | None = None
        reason = ""
        try:
            cf = clean_flow(flow, p.max_flow_px, p.min_valid_frac, p.grid_width_px)
        except BadFlow as exc:
            cf, reason = None, str(exc)
        if cf is not None:
            self.governor.observe(perception_latency_s(cf, now))
            flow_t, _ = self.derotator.apply(cf.flow_px, cf.intrinsics, cf.dt_s, state)
            obs = detect_obstacle(cf, flow_t, p)  # every frame: debug and detection-rate metrics need it
        if self.state == DodgeState.WATCH and cf is not None:
            self._watch(obs, cf, now)
        elif self.state == DodgeState.DODGE and now - self._entered_s >= p.dodge_s:
            self.state, self._entered_s = DodgeState.HOLD, now
        elif self.state == DodgeState.HOLD and p.rearm and now - self._entered_s >= p.hold_s:
            self.state, self._entered_s = DodgeState.WATCH, now
            self._window.clear()
            self._first_s = None
        self.debug = {
            "state": self.state.value, "detected": obs is not None, "hits": sum(self._window),
            "window_frames": self.window_frames, "region_mask": obs.mask if obs is not None else None,
            "bbox": obs.bbox if obs is not None else None, "reaction_s": self.reaction_s,
            "motion_px_s": obs.motion_px_s if obs is not None else None, "accel_frd_m_s2": self._accel,
            "latency_s": self.governor.latency_s,
        }
        if self.state == DodgeState.DODGE:
            return safe_command(None, self._accel, None, now, p.command_validity_s,
                                f"dodge {self._accel_name()}" + (f" (bad frame: {reason})" if reason else ""),
                                max_accel_m_s2=p.accel_m_s2)
        if cf is None:
            return Command.hold(now, p.command_validity_s, f"hold: {reason}")
        if self.state == DodgeState.HOLD:
            return Command.hold(now, p.command_validity_s, "dodge: brake and hold")
        return safe_command((0.0, 0.0, 0.0), None, 0.0, now, p.command_validity_s, "dodge watch")

    def _watch(self, obs: Obstacle | None, cf: CleanFlow, now: float) -> None:
        if self._window.maxlen != self.window_frames:
            self._window = deque(self._window, maxlen=self.window_frames)
        self._window.append(obs is not None)
        if not any(self._window):
            self._first_s = None
        elif obs is not None and self._first_s is None:
            self._first_s = now
        if obs is None or sum(self._window) < self.hits_needed:
            return
        intr = cf.input_intrinsics or cf.intrinsics
        ex, ey = escape_direction(obs, intr.cx, intr.cy, self.params)
        a = min(self.params.accel_m_s2, self.governor.params.a_max_m_s2)
        self._accel = (0.0, a * ex, a * ey)  # image right = body +y, image down = body +z
        self.reaction_s = now - (self._first_s if self._first_s is not None else now)
        self.state, self._entered_s = DodgeState.DODGE, now

    def _accel_name(self) -> str:
        _, ay, az = self._accel
        return ("right" if ay > 0 else "left") if abs(ay) >= abs(az) else ("down" if az > 0 else "up")
