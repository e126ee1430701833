"""gap: flight through an unknown gap (GapFlyt): explore -> detect -> align -> traverse -> done (+ hold).

An exploratory lateral manoeuvre makes the wall's flow larger than the farther background's; the gap is the
largest connected region whose flow magnitude is well below the wall's (median), the safe point its deepest
pixel (distance transform). GapFlyt's law in FRD: vy = K2*(x_safe-cx)/fx, vz = K1*(y_safe-cy)/fy, vx = K3*V;
when centred, fly forward through it. Between detections the safe point moves with the wall's median flow
(the gap's contour is painted on the wall). Gives up (hold) when no gap is centred within give_up_s.
"""
from __future__ import annotations

import math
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


class GapState(str, Enum):
    EXPLORE = "explore"
    DETECT = "detect"
    ALIGN = "align"
    TRAVERSE = "traverse"
    DONE = "done"
    HOLD = "hold"


# Declarative transition table: (state, event, next state); per state the first event that fires wins.
TRANSITIONS: tuple[tuple[GapState, str, GapState], ...] = (
    (GapState.EXPLORE, "timeout", GapState.HOLD),
    (GapState.EXPLORE, "explored", GapState.DETECT),
    (GapState.DETECT, "timeout", GapState.HOLD),
    (GapState.DETECT, "gap_found", GapState.ALIGN),
    (GapState.ALIGN, "timeout", GapState.HOLD),
    (GapState.ALIGN, "gap_lost", GapState.DETECT),
    (GapState.ALIGN, "centred", GapState.TRAVERSE),
    (GapState.TRAVERSE, "traversed", GapState.DONE),
)


def next_state(state: GapState, events: set[str]) -> GapState:
    """Apply the transition table: the first row for `state` whose event is in `events`, else stay."""
    for src, event, dst in TRANSITIONS:
        if src == state and event in events:
            return dst
    return state


@dataclass(frozen=True)
class GapParams:
    """Section "gap": GapFlyt-style flight through an unknown gap."""

    explore_speed_m_s: float = param(0.4, "lateral speed of the exploratory manoeuvre", "m/s", 0.0, 3.0)
    explore_period_s: float = param(2.0, "period of the left/right exploratory square wave", "s", 0.2, 20.0)
    min_explore_s: float = param(0.5, "exploration before detection starts", "s", 0.0, 10.0)
    give_up_s: float = param(20.0, "hold when no gap is centred within this time from the start", "s", 1.0, 600.0)
    min_parallax_px_s: float = param(20.0, "wall flow below this cannot separate the gap", "px/s", 0.1, 1e4)
    gap_flow_ratio: float = param(0.6, "gap pixels: flow magnitude below this times the wall's", "", 0.05, 0.95)
    blur_px: int = param(5, "box blur of the flow magnitude before thresholding (odd, 1 = none)", "px", 1, 31)
    min_gap_area_frac: float = param(0.01, "smallest gap region, fraction of the image", "", 0.0001, 0.9)
    min_clearance_px: float = param(4.0, "smallest distance from safe point to the gap's edge", "px", 0.0, 500.0)
    allow_border_gap: bool = param(False, "accept regions touching the image border (e.g. above the wall)")
    confirm_frames: int = param(3, "consecutive detections that confirm the gap", "", 1, 100)
    lost_frames: int = param(10, "consecutive failed detections (with parallax) that lose it", "", 1, 1000)
    safe_point_blend: float = param(0.5, "weight of a new detection in the tracked safe point", "", 0.0, 1.0)
    k_lateral_m_s_rad: float = param(1.5, "K2: lateral speed per rad of horizontal safe-point error", "m/s/rad", 0.0, 20.0)
    k_vertical_m_s_rad: float = param(1.5, "K1: vertical speed per rad of vertical safe-point error", "m/s/rad", 0.0, 20.0)
    max_align_m_s: float = param(0.6, "lateral/vertical speed limit while aligning", "m/s", 0.0, 5.0)
    align_forward_m_s: float = param(0.0, "K3*V: forward speed while aligning", "m/s", 0.0, 3.0)
    centre_tol_rad: float = param(0.03, "safe point within this of the image centre counts as centred", "rad", 0.001, 0.5)
    settle_frames: int = param(5, "consecutive centred frames before traversing", "", 1, 100)
    traverse_speed_m_s: float = param(1.0, "forward speed through the gap (capped by the governor)", "m/s", 0.0, 10.0)
    traverse_s: float = param(3.0, "duration of the forward flight through the gap", "s", 0.1, 60.0)
    use_uncertainty: bool = param(True, "exclude high-uncertainty pixels (flow boundaries) from the gap region")
    uncertainty_max_px: float = param(2.0, "pixels with more uncertainty than this are not gap", "px", 0.01, 100.0)
    max_flow_px: float = param(500.0, "flow magnitudes above this are clipped", "px", 1.0, 1e5)
    min_valid_frac: float = param(0.3, "hold when less of the flow than this is finite", "", 0.0, 1.0)
    command_validity_s: float = param(0.3, "validity of each command", "s", 0.02, 3.0)


@dataclass(frozen=True)
class GapDetection:
    """One frame's gap: (H,W) bool mask, safe point px, clearance px, bbox px, wall flow (2,) px per frame."""

    mask: np.ndarray
    safe_point_px: tuple[float, float]
    clearance_px: float
    bbox: tuple[int, int, int, int]
    wall_flow_px: tuple[float, float]


def wall_flow_px(cf: CleanFlow, flow_px: np.ndarray) -> tuple[float, float, float]:
    """Median flow vector (px/frame) and median magnitude (px/s) over valid px: the wall dominates the view."""
    ok = cf.valid
    if not ok.any():
        return 0.0, 0.0, 0.0
    mag = np.hypot(flow_px[::2, ::2, 0], flow_px[::2, ::2, 1])
    return (sub_median(flow_px[..., 0], ok), sub_median(flow_px[..., 1], ok),
            sub_median(mag, ok[::2, ::2], 1) / cf.dt_s)


def detect_gap(cf: CleanFlow, flow_px: np.ndarray, params: GapParams) -> GapDetection | None:
    """(H,W,2) translational flow -> the gap region and its safe point, or None (no parallax, no region)."""
    wx, wy, wall_mag_px_s = wall_flow_px(cf, flow_px)
    if wall_mag_px_s < params.min_parallax_px_s:
        return None
    mag = np.hypot(flow_px[..., 0], flow_px[..., 1]).astype(np.float32)
    k = int(params.blur_px) | 1
    if k > 1:
        mag = cv2.blur(mag, (k, k))
    low = (mag < params.gap_flow_ratio * wall_mag_px_s * cf.dt_s) & cf.valid
    if params.use_uncertainty and cf.unc_px is not None:
        low &= cf.unc_px <= params.uncertainty_max_px
    n, labels, stats, _ = cv2.connectedComponentsWithStats(low.astype(np.uint8), connectivity=4)
    h, w = low.shape
    best, best_area = -1, params.min_gap_area_frac * h * w
    for i in range(1, n):
        x, y, bw, bh, area = (int(v) for v in stats[i])
        touches = x == 0 or y == 0 or x + bw >= w or y + bh >= h
        if (touches and not params.allow_border_gap) or area < best_area:
            continue
        best, best_area = i, area
    if best < 0:
        return None
    mask = labels == best
    dist = cv2.distanceTransform(np.pad(mask, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    iy, ix = np.unravel_index(int(np.argmax(dist)), dist.shape)
    clearance = float(dist[iy, ix])
    if clearance < params.min_clearance_px:
        return None
    # centre of the plateau of maximal clearance (a symmetric hole has a ridge, not one pixel)
    top = dist >= clearance - 0.5
    ys, xs = np.nonzero(top & mask)
    sx, sy = float(xs.mean()), float(ys.mean())
    if not mask[int(round(sy)), int(round(sx))]:
        sx, sy = float(ix), float(iy)
    x, y, bw, bh, _ = (int(v) for v in stats[best])
    return GapDetection(mask, (sx, sy), clearance, (x, y, x + bw, y + bh), (wx, wy))


class GapBehaviour:
    """The GapFlyt state machine over TRANSITIONS; commands body velocity (vx, vy, vz)."""

    def __init__(self, params: GapParams | None = None, derotator: Derotator | None = None,
                 governor: LatencyGovernor | None = None) -> None:
        self.params = params or GapParams()
        self.derotator = derotator or Derotator()
        self.governor = governor or LatencyGovernor()
        self.reset()

    def reset(self) -> None:
        self.state = GapState.EXPLORE
        self._start_s: float | None = None
        self._entered_s = 0.0
        self._hits = self._misses = self._centred = 0
        self._safe: tuple[float, float] | None = None
        self.governor.reset()
        self.debug: dict = {"state": self.state.value}

    def _enter(self, state: GapState, now_s: float) -> None:
        if state != self.state:
            self.state, self._entered_s = state, now_s
            self._hits = self._misses = self._centred = 0

    def update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        """One frame -> Command; debug is refreshed every call (its "reason" is the command's)."""
        cmd = self._update(flow, state, now_s)
        self.debug["reason"] = cmd.reason
        return cmd

    def _update(self, flow: FlowField, state: VehicleState, now_s: float) -> Command:
        p = self.params
        now = now_s if math.isfinite(now_s) else 0.0
        state = state_or_default(state)
        if self._start_s is None:
            self._start_s = self._entered_s = now
        try:
            cf = clean_flow(flow, p.max_flow_px, p.min_valid_frac)
        except BadFlow as exc:
            self.debug = {"state": self.state.value, "reason": str(exc)}
            return Command.hold(now, p.command_validity_s, f"hold: {exc}")
        self.governor.observe(perception_latency_s(cf, now))
        flow_t, derotated = self.derotator.apply(cf.flow_px, cf.intrinsics, cf.dt_s, state)
        det = detect_gap(cf, flow_t, p) if self.state in (GapState.DETECT, GapState.ALIGN) else None
        events = self._events(cf, flow_t, det, now)
        self._enter(next_state(self.state, events), now)
        cmd = self._command(cf, now)
        self.debug = {
            "state": self.state.value, "events": sorted(events), "detected": det is not None,
            "region_mask": det.mask if det is not None else None, "bbox": det.bbox if det is not None else None,
            "safe_point_px": self._safe, "clearance_px": det.clearance_px if det is not None else 0.0,
            "derotated": derotated, "speed_cap_m_s": self.governor.cap_m_s(), "latency_s": self.governor.latency_s,
        }
        return cmd

    def _events(self, cf: CleanFlow, flow_t: np.ndarray, det: GapDetection | None, now: float) -> set[str]:
        """The events that hold this frame (only the current state's rows of the table can fire)."""
        p = self.params
        ev: set[str] = set()
        in_state_s = now - self._entered_s
        if self._start_s is not None and now - self._start_s >= p.give_up_s:
            ev.add("timeout")
        if self.state == GapState.EXPLORE and in_state_s >= p.min_explore_s:
            ev.add("explored")
        if self.state == GapState.DETECT:
            self._hits = self._hits + 1 if det is not None else 0
            if det is not None:
                self._safe = self._blend(det.safe_point_px) if self._hits > 1 else det.safe_point_px
            if self._hits >= p.confirm_frames:
                ev.add("gap_found")
        if self.state == GapState.ALIGN:
            if det is not None:
                self._misses = 0
                self._safe = self._blend(det.safe_point_px)
            else:
                wx, wy, wall_px_s = wall_flow_px(cf, flow_t)
                if self._safe is not None:  # the gap moves with the wall
                    self._safe = (self._safe[0] + wx, self._safe[1] + wy)
                if wall_px_s >= p.min_parallax_px_s:
                    self._misses += 1
            if self._misses >= p.lost_frames:
                ev.add("gap_lost")
            ex, ey = self._error_rad(cf)
            self._centred = self._centred + 1 if max(abs(ex), abs(ey)) <= p.centre_tol_rad else 0
            if self._centred >= p.settle_frames:
                ev.add("centred")
        if self.state == GapState.TRAVERSE and in_state_s >= p.traverse_s:
            ev.add("traversed")
        return ev

    def _blend(self, pt: tuple[float, float]) -> tuple[float, float]:
        if self._safe is None:
            return pt
        a = self.params.safe_point_blend
        return ((1 - a) * self._safe[0] + a * pt[0], (1 - a) * self._safe[1] + a * pt[1])

    def _error_rad(self, cf: CleanFlow) -> tuple[float, float]:
        """Safe point's angular offset (rad) right/down of the image centre."""
        if self._safe is None:
            return 0.0, 0.0
        intr = cf.intrinsics
        return (math.atan((self._safe[0] - intr.cx) / intr.fx), math.atan((self._safe[1] - intr.cy) / intr.fy))

    def _command(self, cf: CleanFlow, now: float) -> Command:
        p = self.params
        lim = max(p.explore_speed_m_s, p.max_align_m_s, p.traverse_speed_m_s, p.align_forward_m_s)
        if self.state in (GapState.EXPLORE, GapState.DETECT):
            phase = ((now - (self._start_s or 0.0)) / p.explore_period_s) % 1.0
            vy = p.explore_speed_m_s if phase < 0.5 else -p.explore_speed_m_s
            return safe_command((0.0, vy, 0.0), None, 0.0, now, p.command_validity_s,
                                f"gap {self.state.value}", lim)
        if self.state == GapState.ALIGN:
            ex, ey = self._error_rad(cf)
            vy = min(max(p.k_lateral_m_s_rad * ex, -p.max_align_m_s), p.max_align_m_s)
            vz = min(max(p.k_vertical_m_s_rad * ey, -p.max_align_m_s), p.max_align_m_s)
            return safe_command((p.align_forward_m_s, vy, vz), None, 0.0, now, p.command_validity_s,
                                "gap align", lim)
        if self.state == GapState.TRAVERSE:
            vx = min(p.traverse_speed_m_s, self.governor.cap_m_s())
            return safe_command((vx, 0.0, 0.0), None, 0.0, now, p.command_validity_s, "gap traverse", lim)
        if self.state == GapState.DONE:
            return Command.hold(now, p.command_validity_s, "gap: done, holding")
        return Command.hold(now, p.command_validity_s, f"hold: no gap centred within {p.give_up_s:g} s")
