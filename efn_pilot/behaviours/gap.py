"""gap: flight through an unknown gap (GapFlyt): explore -> detect -> align -> traverse -> done (+ hold).

An exploratory lateral manoeuvre makes the wall's flow larger than the farther background's; the gap is the
largest connected region whose flow magnitude is well below the wall's (median), the safe point its deepest
pixel (distance transform). GapFlyt's law in FRD: vy = K2*(x_safe-cx)/fx, vz = K1*(y_safe-cy)/fy, vx = K3*V;
when centred, fly forward through it. Between detections the safe point moves with the wall's median flow
(the gap's contour is painted on the wall). With telemetry, frames are used for detection only while the
vehicle translates across the view and barely rotates (parallax needs translation; derotation residue at
the reversals of the manoeuvre would look like a low-flow disc around the centre), and the wall distance
Z = v_perp * f / |wall flow| sets how far to fly. Gives up (hold) when no gap is centred within give_up_s.
"""
from __future__ import annotations

import dataclasses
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

    explore_speed_m_s: float = param(0.6, "lateral speed of the exploratory manoeuvre", "m/s", 0.0, 3.0)
    explore_period_s: float = param(2.4, "period of the left/right exploratory square wave", "s", 0.2, 20.0)
    min_explore_s: float = param(0.5, "exploration before detection starts", "s", 0.0, 10.0)
    give_up_s: float = param(20.0, "hold when no gap is centred within this time from the start", "s", 1.0, 600.0)
    min_parallax_rad_s: float = param(0.06, "wall flow (angular, |flow|/f) below this cannot separate the gap",
                                      "rad/s", 0.001, 10.0)
    min_translation_m_s: float = param(0.12, "with velocity telemetry: detect only while translating at least this "
                                       "fast across the view", "m/s", 0.0, 5.0)
    max_detect_rate_rad_s: float = param(0.35, "with attitude telemetry: detect only while body rates are below this "
                                         "(derotation residue looks like parallax)", "rad/s", 0.01, 20.0)
    gap_flow_ratio: float = param(0.65, "gap core: flow magnitude below this times the wall's", "", 0.05, 0.95)
    gap_extent_ratio: float = param(0.8, "gap extent (hysteresis): connected pixels below this ratio around a core "
                                    "(flow estimators blur the gap's edge)", "", 0.05, 0.99)
    ratio_alpha: float = param(0.35, "weight of each usable frame in the running average of the flow-ratio map "
                               "(1 = this frame only; averaging beats flow noise on sub-pixel parallax)", "", 0.01, 1.0)
    blur_px: int = param(5, "box blur of the flow magnitude before thresholding (odd, 1 = none)", "px", 1, 31)
    min_gap_area_frac: float = param(0.01, "smallest gap region, fraction of the image", "", 0.0001, 0.9)
    min_clearance_px: float = param(4.0, "smallest distance from safe point to the gap's edge", "px", 0.0, 500.0)
    allow_border_gap: bool = param(False, "accept regions touching the image border (e.g. above the wall)")
    confirm_frames: int = param(3, "consecutive detections that confirm the gap", "", 1, 100)
    lost_frames: int = param(10, "consecutive failed detections (with parallax) that lose it", "", 1, 1000)
    miss_min_speed_m_s: float = param(0.3, "with velocity telemetry: a failed detection counts toward lost_frames only "
                                      "while moving across the view at least this fast (aligning is slow, and a "
                                      "learned estimator's gap fades below its noise well before exact flow's)",
                                      "m/s", 0.0, 5.0)
    align_gate_rad: float = param(0.1, "while aligning, a detection whose safe point is farther than this from the "
                                  "tracked one is a miss, not an update (a wrong region must not yank the target)",
                                  "rad", 0.005, 3.0)
    safe_point_blend: float = param(0.5, "weight of a new detection in the tracked safe point", "", 0.0, 1.0)
    k_lateral_m_s_rad: float = param(1.5, "K2: lateral speed per rad of horizontal safe-point error", "m/s/rad", 0.0, 20.0)
    k_vertical_m_s_rad: float = param(1.5, "K1: vertical speed per rad of vertical safe-point error", "m/s/rad", 0.0, 20.0)
    max_align_m_s: float = param(0.6, "lateral/vertical speed limit while aligning", "m/s", 0.0, 5.0)
    align_forward_m_s: float = param(0.0, "K3*V: forward speed while aligning", "m/s", 0.0, 3.0)
    centre_tol_rad: float = param(0.03, "safe point within this of the image centre counts as centred", "rad", 0.001, 0.5)
    settle_frames: int = param(5, "consecutive centred frames before traversing", "", 1, 100)
    settle_speed_m_s: float = param(0.15, "with velocity telemetry: a frame counts as centred only while the speed "
                                    "across the view is below this (the drift while braking would carry the "
                                    "vehicle off the safe point)", "m/s", 0.01, 5.0)
    traverse_speed_m_s: float = param(1.0, "forward speed through the gap (capped by the governor)", "m/s", 0.0, 10.0)
    traverse_s: float = param(3.0, "forward flight through the gap when the wall distance is unknown", "s", 0.1, 60.0)
    traverse_margin_m: float = param(1.0, "flight past the wall distance estimated from parallax and speed", "m", 0.0, 20.0)
    traverse_max_s: float = param(10.0, "longest forward flight through the gap", "s", 0.1, 120.0)
    use_uncertainty: bool = param(True, "exclude high-uncertainty pixels (flow boundaries) from the gap region")
    uncertainty_max_px: float = param(2.0, "pixels with more uncertainty than this are not gap", "px", 0.01, 100.0)
    max_flow_px: float = param(500.0, "flow magnitudes above this are clipped", "px", 1.0, 1e5)
    min_valid_frac: float = param(0.3, "hold when less of the flow than this is finite", "", 0.0, 1.0)
    grid_width_px: int = param(120, "flow is box-averaged to about this width first (0 = full resolution)", "px", 0, 4096)
    command_validity_s: float = param(0.3, "validity of each command", "s", 0.02, 3.0)
    max_accel_m_s2: float = param(1.5, "slew limit of the commanded velocity (holds are immediate): a velocity step "
                                  "tilts the vehicle in one frame, and the flow of that frame (rates of several "
                                  "rad/s) is useless for detection and for tracking the gap", "m/s^2", 0.1, 50.0)


@dataclass(frozen=True)
class GapDetection:
    """One frame's gap: (h,w) bool grid mask; safe point, clearance, bbox (x0,y0,x1,y1), wall flow/frame: input px."""

    mask: np.ndarray
    safe_point_px: tuple[float, float]
    clearance_px: float
    bbox: tuple[int, int, int, int]
    wall_flow_px: tuple[float, float]


def wall_flow_px(cf: CleanFlow, flow_px: np.ndarray, mag: np.ndarray | None = None) -> tuple[float, float, float]:
    """Median flow vector (grid px/frame) and median magnitude (grid px/s) over valid px: the wall dominates.

    mag: np.hypot of flow_px's channels when the caller has it (only its stride-2 subsample is used).
    """
    ok = cf.valid
    if not cf.all_valid and not ok.any():
        return 0.0, 0.0, 0.0
    mag2 = np.hypot(flow_px[::2, ::2, 0], flow_px[::2, ::2, 1]) if mag is None else mag[::2, ::2]
    m = None if cf.all_valid else ok  # None: every px valid (the medians skip the mask)
    return (sub_median(flow_px[..., 0], m), sub_median(flow_px[..., 1], m),
            sub_median(mag2, None if m is None else m[::2, ::2], 1) / cf.dt_s)


def _ratio_and_wall(cf: CleanFlow, flow_px: np.ndarray,
                    params: GapParams) -> tuple[np.ndarray | None, tuple[float, float, float]]:
    """flow_ratio_map's ratio map (None without parallax) and the wall stats, which are returned either way."""
    mag = np.hypot(flow_px[..., 0], flow_px[..., 1])  # full grid first: the wall stats use its subsample
    wall = wall_flow_px(cf, flow_px, mag)
    if wall[2] < params.min_parallax_rad_s * cf.intrinsics.fx:
        return None, wall
    mag = mag.astype(np.float32, copy=False)
    k = int(round(params.blur_px / cf.scale)) | 1
    if k > 1:
        mag = cv2.blur(mag, (k, k))
    mag *= np.float32(1.0 / (wall[2] * cf.dt_s))  # mag is this function's own array
    return mag, wall


def flow_ratio_map(cf: CleanFlow, flow_px: np.ndarray, params: GapParams) -> tuple[np.ndarray, tuple] | None:
    """(h,w,2) grid translational flow -> ((h,w) float32 |flow| / wall's median |flow|, wall stats) or None (no parallax)."""
    ratio, wall = _ratio_and_wall(cf, flow_px, params)
    return None if ratio is None else (ratio, wall)


def _zero_border_u8(mask: np.ndarray) -> np.ndarray:
    """(h,w) bool -> (h+2,w+2) uint8 0/1 with a zero border: np.pad(mask, 1).astype(np.uint8) without np.pad's
    per-call overhead (the border makes the distance transform measure to the image edge too)."""
    out = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), np.uint8)
    out[1:-1, 1:-1] = mask
    return out


def detect_gap(cf: CleanFlow, flow_px: np.ndarray, params: GapParams,
               ratio: np.ndarray | None = None, wall: tuple | None = None) -> GapDetection | None:
    """(h,w,2) grid translational flow -> the gap region and its safe point, or None (no parallax, no region).

    ratio, wall: a (h,w) flow-ratio map to use instead of this frame's (e.g. the behaviour's temporal average)
    and this frame's wall stats from flow_ratio_map (both given: nothing is recomputed).
    """
    if ratio is None or wall is None:
        found = flow_ratio_map(cf, flow_px, params)
        if found is None:
            return None
        ratio, wall = (found[0] if ratio is None else ratio), found[1]
    wx, wy, _ = wall
    r = ratio
    low = r < max(params.gap_extent_ratio, params.gap_flow_ratio)
    if not cf.all_valid:
        low &= cf.valid
    if params.use_uncertainty and cf.unc_px is not None:
        low &= cf.unc_px <= cf.px(params.uncertainty_max_px)
    n, labels, stats, _ = cv2.connectedComponentsWithStats(low.view(np.uint8), connectivity=4)
    h, w = low.shape
    if n <= 1:
        return None
    has_core = np.zeros(n, bool)
    has_core[labels[(r < params.gap_flow_ratio) & low]] = True
    st = stats[1:]
    ok = (st[:, cv2.CC_STAT_AREA] >= params.min_gap_area_frac * h * w) & has_core[1:]
    if not params.allow_border_gap:
        x, y = st[:, cv2.CC_STAT_LEFT], st[:, cv2.CC_STAT_TOP]
        ok &= (x > 0) & (y > 0) & (x + st[:, cv2.CC_STAT_WIDTH] < w) & (y + st[:, cv2.CC_STAT_HEIGHT] < h)
    if not ok.any():
        return None
    best = 1 + int(np.argmax(np.where(ok, st[:, cv2.CC_STAT_AREA], -1)))
    mask = labels == best
    dist = cv2.distanceTransform(_zero_border_u8(mask), cv2.DIST_L2, 5)[1:-1, 1:-1]
    # the distance is 0 outside the region, so its maximum and plateau lie in the region's bbox: search there
    x, y, bw, bh, _ = (int(v) for v in stats[best])
    box = (slice(y, y + bh), slice(x, x + bw))
    d, m = dist[box], mask[box]
    by, bx = np.unravel_index(int(np.argmax(d)), d.shape)  # row-major first maximum, as over the whole grid
    iy, ix = by + y, bx + x
    clearance = float(d[by, bx])
    if clearance * cf.scale < params.min_clearance_px:
        return None
    # centre of the plateau of maximal clearance (a symmetric hole has a ridge, not one pixel)
    ys, xs = np.nonzero((d >= clearance - 0.5) & m)
    sx, sy = float((xs + x).mean()), float((ys + y).mean())
    if not mask[int(round(sy)), int(round(sx))]:
        sx, sy = float(ix), float(iy)
    return GapDetection(mask, cf.to_input_xy(sx, sy), clearance * cf.scale, cf.to_input_bbox(x, y, x + bw, y + bh),
                        (wx * cf.scale_xy[0], wy * cf.scale_xy[1]))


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
        self._wall_m: float | None = None
        self._ratio: np.ndarray | None = None  # (h,w) running average of the flow-ratio map
        self._traverse_for_s = self.params.traverse_s
        self._last_frame_s: float | None = None  # timestamp of the previous call's newest frame
        self._frames_per_pair = 1.0  # share of this call's flow that one frame interval is (1 / pair stride)
        # last commanded velocity FRD m/s and its time s (slew limit); from rest at the start and after a hold
        self._last_vel: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._last_vel_s: float | None = None
        self.governor.reset()
        self.derotator.reset()
        self.debug: dict = {"state": self.state.value}

    def _enter(self, state: GapState, now_s: float) -> None:
        if state != self.state:
            self.state, self._entered_s = state, now_s
            self._hits = self._misses = self._centred = 0
            if state == GapState.TRAVERSE:
                self._traverse_for_s = self._traverse_duration_s()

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
            cf = clean_flow(flow, p.max_flow_px, p.min_valid_frac, p.grid_width_px)
        except BadFlow as exc:
            self.debug = {"state": self.state.value, "reason": str(exc)}
            return Command.hold(now, p.command_validity_s, f"hold: {exc}")
        self.governor.observe(perception_latency_s(cf, now))
        # the flow spans dt_s, the safe point is tracked per call: with a pair stride k > 1 one call moves the
        # view by 1/k of the flow (exactly 1 for consecutive frames)
        if self._last_frame_s is not None and cf.dt_s > 0.0:
            self._frames_per_pair = min(max((cf.timestamp_s - self._last_frame_s) / cf.dt_s, 0.0), 1.0)
        self._last_frame_s = cf.timestamp_s
        span = max(1, int(round(1.0 / self._frames_per_pair))) if self._frames_per_pair > 0.0 else 1
        flow_t, derotated = self.derotator.apply(cf.flow_px, cf.intrinsics, cf.dt_s, state, span)
        v_perp = self._cross_speed_m_s(state)
        usable = self._usable(state, v_perp)
        det = None
        wall = None  # this frame's wall stats, when computed for detection (reused by the ALIGN events)
        if usable and self.state in (GapState.DETECT, GapState.ALIGN):
            r, wall = _ratio_and_wall(cf, flow_t, p)
            if r is not None:
                if self._ratio is None or self._ratio.shape != r.shape or p.ratio_alpha >= 1.0:
                    self._ratio = r
                else:
                    self._ratio += np.float32(p.ratio_alpha) * (r - self._ratio)
                det = detect_gap(cf, flow_t, p, self._ratio, wall)
        if det is not None and v_perp is not None and v_perp > 0.0:
            z = v_perp * cf.intrinsics.fx * cf.dt_s / max(math.hypot(*det.wall_flow_px) / cf.scale, 1e-6)
            self._wall_m = z if self._wall_m is None else 0.7 * self._wall_m + 0.3 * z
        events = self._events(cf, flow_t, det, usable, now, wall, v_perp)
        self._enter(next_state(self.state, events), now)
        cmd = self._command(cf, now)
        self.debug = {
            "state": self.state.value, "events": sorted(events), "detected": det is not None,
            "region_mask": det.mask if det is not None else None, "bbox": det.bbox if det is not None else None,
            "safe_point_px": self._safe, "clearance_px": det.clearance_px if det is not None else 0.0,
            "derotated": derotated, "usable": usable, "wall_distance_m": self._wall_m,
            "speed_cap_m_s": self.governor.cap_m_s(), "latency_s": self.governor.latency_s,
        }
        return cmd

    @staticmethod
    def _cross_speed_m_s(state: VehicleState) -> float | None:
        """Speed (m/s) across the forward camera's view (body y and z) from NED velocity telemetry, None if unknown."""
        if not state.has_position:
            return None
        try:
            vn, ve, vd = (float(v) for v in state.velocity_ned_m_s)
            yaw = float(state.yaw_rad)
        except (TypeError, ValueError):
            return None
        vy = -math.sin(yaw) * vn + math.cos(yaw) * ve
        v = math.hypot(vy, vd)
        return v if math.isfinite(v) else None

    def _usable(self, state: VehicleState, v_perp: float | None) -> bool:
        """Whether this frame can show the gap: translating across the view, not rotating (when telemetry says so)."""
        p = self.params
        if v_perp is not None and v_perp < p.min_translation_m_s:
            return False
        if state.has_attitude:
            try:
                rate = max(abs(float(r)) for r in state.rates_frd_rad_s)
            except (TypeError, ValueError):
                return True
            if math.isfinite(rate) and rate > p.max_detect_rate_rad_s:
                return False
        return True

    def _traverse_duration_s(self) -> float:
        """Forward flight time (s): estimated wall distance + margin at the traverse speed, else traverse_s."""
        p = self.params
        v = min(p.traverse_speed_m_s, self.governor.cap_m_s())
        if self._wall_m is None or v <= 0.0:
            return p.traverse_s
        ramp_s = v / (2.0 * p.max_accel_m_s2)  # the slew limit's ramp from rest covers v*t/2: time lost to it
        return min(max((self._wall_m + p.traverse_margin_m) / v + ramp_s, p.traverse_s), p.traverse_max_s)

    def _events(self, cf: CleanFlow, flow_t: np.ndarray, det: GapDetection | None, usable: bool,
                now: float, wall: tuple[float, float, float] | None = None,
                v_perp: float | None = None) -> set[str]:
        """The events that hold this frame (only the current state's rows of the table can fire).

        wall: wall_flow_px(cf, flow_t) when already computed this frame (else computed here if needed).
        """
        p = self.params
        ev: set[str] = set()
        in_state_s = now - self._entered_s
        if self._start_s is not None and now - self._start_s >= p.give_up_s:
            ev.add("timeout")
        if self.state == GapState.EXPLORE and in_state_s >= p.min_explore_s:
            ev.add("explored")
        if self.state == GapState.DETECT:
            if det is not None:
                self._hits += 1
                pt = self._in_newest_frame(det)
                self._safe = self._blend(pt) if self._hits > 1 else pt
            elif usable:
                self._hits = 0
            if self._hits >= p.confirm_frames:
                ev.add("gap_found")
        if self.state == GapState.ALIGN:
            pt = self._in_newest_frame(det) if det is not None else None
            if pt is not None and self._within_gate(cf, pt):
                self._misses = 0
                self._safe = self._blend(pt)
            else:  # no detection, or one elsewhere (a frame with parallax either way, when one was found)
                wx, wy, wall_px_s = wall if wall is not None else wall_flow_px(cf, flow_t)
                if self._safe is not None:  # the gap moves with the wall (one call's share of the pair's flow)
                    f = self._frames_per_pair
                    self._safe = (self._safe[0] + f * wx * cf.scale_xy[0], self._safe[1] + f * wy * cf.scale_xy[1])
                fast = v_perp is None or v_perp >= p.miss_min_speed_m_s
                if pt is not None or (usable and fast and wall_px_s >= p.min_parallax_rad_s * cf.intrinsics.fx):
                    self._misses += 1
            if self._misses >= p.lost_frames:
                ev.add("gap_lost")
            ex, ey = self._error_rad(cf)
            slow = v_perp is None or v_perp <= p.settle_speed_m_s
            self._centred = self._centred + 1 if max(abs(ex), abs(ey)) <= p.centre_tol_rad and slow else 0
            if self._centred >= p.settle_frames:
                ev.add("centred")
        if self.state == GapState.TRAVERSE and in_state_s >= self._traverse_for_s:
            ev.add("traversed")
        return ev

    def _within_gate(self, cf: CleanFlow, pt: tuple[float, float]) -> bool:
        """Whether pt (input px) lies within align_gate_rad of the tracked safe point (always, with none yet)."""
        if self._safe is None:
            return True
        intr = cf.input_intrinsics or cf.intrinsics
        d = math.hypot((pt[0] - self._safe[0]) / intr.fx, (pt[1] - self._safe[1]) / intr.fy)
        return d <= self.params.align_gate_rad

    @staticmethod
    def _in_newest_frame(det: GapDetection) -> tuple[float, float]:
        """A detection lives on the pixels of the pair's first frame: move it by the pair's translational wall
        flow to the newest frame (input px). Rotation is left out on purpose, as in the tracking between
        detections: the safe point is steered to in a level frame, and the vehicle's own tilt while it
        accelerates (up to several rad/s for a frame) must not read as a gap offset. With
        perception.pair_stride 3 at 30 Hz the first frame is 0.1 s old: 3 px of lag at 0.6 m/s, 2.5 m."""
        return det.safe_point_px[0] + det.wall_flow_px[0], det.safe_point_px[1] + det.wall_flow_px[1]

    def _blend(self, pt: tuple[float, float]) -> tuple[float, float]:
        if self._safe is None:
            return pt
        a = self.params.safe_point_blend
        return ((1 - a) * self._safe[0] + a * pt[0], (1 - a) * self._safe[1] + a * pt[1])

    def _error_rad(self, cf: CleanFlow) -> tuple[float, float]:
        """Safe point's angular offset (rad) right/down of the image centre."""
        if self._safe is None:
            return 0.0, 0.0
        intr = cf.input_intrinsics or cf.intrinsics
        return (math.atan((self._safe[0] - intr.cx) / intr.fx), math.atan((self._safe[1] - intr.cy) / intr.fy))

    def _command(self, cf: CleanFlow, now: float) -> Command:
        """The state's command, its velocity slew-limited to max_accel_m_s2 from the last one (holds are not)."""
        cmd = self._state_command(cf, now)
        if cmd.velocity_frd_m_s is None or cmd.is_hold:
            self._last_vel, self._last_vel_s = (0.0, 0.0, 0.0), now
            return cmd
        v = tuple(float(x) for x in cmd.velocity_frd_m_s)
        dv = [a - b for a, b in zip(v, self._last_vel)]
        n = math.sqrt(sum(d * d for d in dv))
        step = self.params.max_accel_m_s2 * (max(now - self._last_vel_s, 0.0) if self._last_vel_s is not None else 0.0)
        if n > step:
            k = step / n
            v = tuple(b + k * d for b, d in zip(self._last_vel, dv))
            cmd = dataclasses.replace(cmd, velocity_frd_m_s=v)
        self._last_vel, self._last_vel_s = v, now  # type: ignore[assignment]
        return cmd

    def _state_command(self, cf: CleanFlow, now: float) -> Command:
        p = self.params
        lim = max(p.explore_speed_m_s, math.sqrt(p.align_forward_m_s ** 2 + 2.0 * p.max_align_m_s ** 2),
                  p.traverse_speed_m_s)  # m/s: the longest velocity any state commands
        if self.state in (GapState.EXPLORE, GapState.DETECT):
            phase = ((now - (self._start_s or 0.0)) / p.explore_period_s) % 1.0
            vy = p.explore_speed_m_s if phase < 0.5 else -p.explore_speed_m_s
            return safe_command((0.0, vy, 0.0), None, 0.0, now, p.command_validity_s,
                                f"gap {self.state.value}", max_speed_m_s=lim)
        if self.state == GapState.ALIGN:
            ex, ey = self._error_rad(cf)
            vy = min(max(p.k_lateral_m_s_rad * ex, -p.max_align_m_s), p.max_align_m_s)
            vz = min(max(p.k_vertical_m_s_rad * ey, -p.max_align_m_s), p.max_align_m_s)
            return safe_command((p.align_forward_m_s, vy, vz), None, 0.0, now, p.command_validity_s,
                                "gap align", max_speed_m_s=lim)
        if self.state == GapState.TRAVERSE:
            vx = min(p.traverse_speed_m_s, self.governor.cap_m_s())
            return safe_command((vx, 0.0, 0.0), None, 0.0, now, p.command_validity_s, "gap traverse",
                                max_speed_m_s=lim)
        if self.state == GapState.DONE:
            return Command.hold(now, p.command_validity_s, "gap: done, holding")
        return Command.hold(now, p.command_validity_s, f"hold: no gap centred within {p.give_up_s:g} s")
