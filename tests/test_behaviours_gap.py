"""gap: safe point of a wall with a hole, alignment signs, and every row of the transition table."""
from __future__ import annotations

import dataclasses

import cv2
import numpy as np
import pytest

from efn_pilot.behaviours import GapBehaviour, GapParams, GapState, make_behaviour
from efn_pilot.behaviours.common import clean_flow
from efn_pilot.behaviours.gap import TRANSITIONS, detect_gap, next_state
from efn_pilot.types import Mode, VehicleState

from test_behaviours_fields import DT, H, INTR, W, field, motion_flow, wall_with_hole

LATERAL = (0.0, 0.8, 0.0)  # exploratory motion that produced the test flow, m/s FRD
CENTRE = (INTR.cx, INTR.cy)


def hole_flow(centre_px, radius_px=30.0) -> np.ndarray:
    depth, _ = wall_with_hole(centre_px, radius_px)
    return motion_flow(depth, LATERAL)


def plain_wall_flow() -> np.ndarray:
    return motion_flow(np.full((H, W), 2.0), LATERAL)


class Driver:
    """Feeds frames to a GapBehaviour with a stepped clock."""

    def __init__(self, params: GapParams | None = None) -> None:
        self.b = GapBehaviour(params or GapParams())
        self.t = 0.0

    def feed(self, flow, frames=1, dt=DT):
        cmd = None
        for _ in range(frames):
            cmd = self.b.update(field(flow, t_s=self.t), VehicleState(), self.t)
            self.t += dt
        return cmd

    def until(self, flow, state: GapState, max_frames=400):
        for _ in range(max_frames):
            cmd = self.feed(flow)
            if self.b.state == state:
                return cmd
        raise AssertionError(f"never reached {state}, stuck in {self.b.state}")


@pytest.mark.parametrize("centre", [(150.0, 70.0), (80.0, 110.0), CENTRE])
def test_safe_point_is_the_hole_centre(centre):
    depth, hole = wall_with_hole(centre, 30.0)
    cf = clean_flow(field(motion_flow(depth, LATERAL)), 500.0, 0.3)
    det = detect_gap(cf, cf.flow_px, GapParams())
    assert det is not None
    assert np.hypot(det.safe_point_px[0] - centre[0], det.safe_point_px[1] - centre[1]) < 2.0
    mask = cv2.resize(det.mask.astype(np.uint8), (W, H), interpolation=cv2.INTER_NEAREST) > 0  # grid -> input px
    iou = (mask & hole).sum() / (mask | hole).sum()
    assert iou > 0.7
    x0, y0, x1, y1 = det.bbox
    assert x0 <= centre[0] <= x1 and y0 <= centre[1] <= y1


def test_no_gap_in_a_plain_wall_or_without_parallax():
    cf = clean_flow(field(plain_wall_flow()), 500.0, 0.3)
    assert detect_gap(cf, cf.flow_px, GapParams()) is None
    still = clean_flow(field(np.zeros((H, W, 2), np.float32)), 500.0, 0.3)
    assert detect_gap(still, still.flow_px, GapParams()) is None


def test_high_uncertainty_pixels_are_not_gap():
    flow = hole_flow((150.0, 70.0))
    unc = np.full((H, W, 2), 0.1, np.float32)
    unc[:, :] = 10.0  # nothing is trustworthy
    cf = clean_flow(field(flow, unc), 500.0, 0.3)
    assert detect_gap(cf, cf.flow_px, GapParams(use_uncertainty=True)) is None
    assert detect_gap(cf, cf.flow_px, GapParams(use_uncertainty=False)) is not None


def _to_align(d: Driver, flow) -> None:
    d.until(flow, GapState.ALIGN)


@pytest.mark.parametrize("centre,sy,sz", [((190.0, 130.0), 1, 1), ((50.0, 45.0), -1, -1), ((190.0, 45.0), 1, -1)])
def test_alignment_command_signs(centre, sy, sz):
    """GapFlyt law in FRD: gap right -> +vy, gap below -> +vz."""
    d = Driver()
    flow = hole_flow(centre, 25.0)
    _to_align(d, flow)
    cmd = d.feed(flow, frames=round(1.0 / DT))  # 1 s: past the slew limit's ramp from the explore velocity
    assert d.b.state == GapState.ALIGN
    vx, vy, vz = cmd.velocity_frd_m_s
    assert np.sign(vy) == sy and np.sign(vz) == sz and vx == 0.0
    assert max(abs(vy), abs(vz)) <= GapParams().max_align_m_s


def test_explore_is_lateral_and_alternates():
    d = Driver(GapParams(explore_period_s=2.0, give_up_s=100.0))
    vys = [d.feed(plain_wall_flow()).velocity_frd_m_s for _ in range(round(3.0 / DT))]
    assert all(v[0] == 0.0 and v[2] == 0.0 for v in vys)
    assert {np.sign(v[1]) for v in vys} >= {-1.0, 1.0}
    assert max(v[1] for v in vys) == pytest.approx(GapParams().explore_speed_m_s)


def test_commanded_velocity_is_slew_limited_and_holds_are_not():
    """Velocity steps tilt the vehicle within a frame (rates of several rad/s, useless flow): ramp them."""
    p = GapParams(explore_period_s=2.0, give_up_s=100.0, max_accel_m_s2=1.5)
    d = Driver(p)
    vys = [d.feed(plain_wall_flow()).velocity_frd_m_s[1] for _ in range(round(2.0 / DT))]
    steps = np.abs(np.diff(vys))
    assert vys[0] == 0.0  # from rest
    assert steps.max() <= p.max_accel_m_s2 * DT + 1e-9
    assert min(vys) < 0.0 < max(vys)  # the reversal still happens, ramped
    nan = plain_wall_flow().copy()
    nan[...] = np.nan
    hold = d.feed(nan)
    assert hold.is_hold and hold.velocity_frd_m_s == (0.0, 0.0, 0.0)


# One scenario per table row: drive the behaviour into the row's source state, then make its event happen.
def _explore_timeout(d):
    d.b = GapBehaviour(GapParams(min_explore_s=5.0, give_up_s=1.0))
    d.until(plain_wall_flow(), GapState.HOLD)


def _explore_explored(d):
    d.until(plain_wall_flow(), GapState.DETECT)
    assert d.t >= GapParams().min_explore_s


def _detect_timeout(d):
    d.b = GapBehaviour(GapParams(give_up_s=2.0))
    d.until(plain_wall_flow(), GapState.DETECT)
    d.until(plain_wall_flow(), GapState.HOLD)


def _detect_gap_found(d):
    d.until(plain_wall_flow(), GapState.DETECT)
    d.feed(hole_flow((150.0, 70.0)), GapParams().confirm_frames - 1)
    assert d.b.state == GapState.DETECT
    d.feed(hole_flow((150.0, 70.0)))


def _align_timeout(d):
    d.b = GapBehaviour(GapParams(give_up_s=3.0))
    _to_align(d, hole_flow((190.0, 130.0)))
    d.until(hole_flow((190.0, 130.0)), GapState.HOLD)  # never centred: the flow does not move with us


def _align_gap_lost(d):
    _to_align(d, hole_flow((190.0, 130.0)))
    d.feed(plain_wall_flow(), GapParams().lost_frames - 1)
    assert d.b.state == GapState.ALIGN
    # the running average of the ratio map forgets the hole within a few frames, then lost_frames misses lose it
    d.until(plain_wall_flow(), GapState.DETECT, max_frames=GapParams().lost_frames)


def _align_centred(d):
    _to_align(d, hole_flow(CENTRE))
    d.until(hole_flow(CENTRE), GapState.TRAVERSE, max_frames=GapParams().settle_frames + 1)


def _traverse_traversed(d):
    _align_centred(d)
    t0 = d.t
    cmd = d.feed(hole_flow(CENTRE))
    assert cmd.velocity_frd_m_s[0] > 0.0 and cmd.velocity_frd_m_s[0] <= d.b.governor.cap_m_s() + 1e-9
    d.until(hole_flow(CENTRE), GapState.DONE)
    assert d.t - t0 >= GapParams().traverse_s - 2 * DT


SCENARIOS = {
    (GapState.EXPLORE, "timeout"): _explore_timeout,
    (GapState.EXPLORE, "explored"): _explore_explored,
    (GapState.DETECT, "timeout"): _detect_timeout,
    (GapState.DETECT, "gap_found"): _detect_gap_found,
    (GapState.ALIGN, "timeout"): _align_timeout,
    (GapState.ALIGN, "gap_lost"): _align_gap_lost,
    (GapState.ALIGN, "centred"): _align_centred,
    (GapState.TRAVERSE, "traversed"): _traverse_traversed,
}


def test_every_table_row_has_a_scenario():
    assert set(SCENARIOS) == {(src, ev) for src, ev, _ in TRANSITIONS}


@pytest.mark.parametrize("src,event,dst", TRANSITIONS, ids=[f"{s.value}-{e}" for s, e, _ in TRANSITIONS])
def test_transition(src, event, dst):
    d = Driver()
    SCENARIOS[(src, event)](d)
    assert d.b.state == dst
    assert event in d.b.debug["events"]
    cmd = d.feed(plain_wall_flow()) if dst in (GapState.HOLD, GapState.DONE) else None
    if cmd is not None:
        assert cmd.is_hold and cmd.velocity_frd_m_s == (0.0, 0.0, 0.0)


def test_terminal_states_stay_and_reset_restarts():
    assert next_state(GapState.DONE, {"timeout", "gap_found", "centred"}) == GapState.DONE
    assert next_state(GapState.HOLD, {"explored", "gap_found"}) == GapState.HOLD
    assert next_state(GapState.EXPLORE, {"timeout", "explored"}) == GapState.HOLD  # timeout row comes first
    d = Driver(GapParams(give_up_s=1.0))
    d.until(plain_wall_flow(), GapState.HOLD)
    d.b.reset()
    assert d.b.state == GapState.EXPLORE


def test_bad_frame_holds_without_changing_state():
    b = make_behaviour(Mode.GAP, {})
    b.update(field(plain_wall_flow()), VehicleState(), 0.0)
    cmd = b.update(field(np.full((H, W, 2), np.nan, np.float32)), VehicleState(), 0.1)
    assert cmd.is_hold and "finite" in cmd.reason and b.state == GapState.EXPLORE


MOVING = VehicleState(velocity_ned_m_s=(0.0, 0.8, 0.0), has_position=True, has_attitude=True)  # = LATERAL
SETTLED = VehicleState(velocity_ned_m_s=(0.0, 0.05, 0.0), has_position=True, has_attitude=True)


def _detect_with(state: VehicleState, params: GapParams | None = None) -> GapBehaviour:
    b = GapBehaviour(params or GapParams())
    t = 0.0
    while b.state == GapState.EXPLORE:
        b.update(field(plain_wall_flow(), t_s=t), state, t)
        t += DT
    b.update(field(hole_flow((150.0, 70.0)), t_s=t), state, t)
    return b


def test_telemetry_gates_detection_to_translating_non_rotating_frames():
    """Parallax needs translation, and derotation residue while rotating looks like parallax: skip those frames."""
    assert _detect_with(MOVING).debug["detected"]
    assert not _detect_with(dataclasses.replace(MOVING, rates_frd_rad_s=(0.8, 0.0, 0.0))).debug["detected"]
    assert not _detect_with(dataclasses.replace(MOVING, velocity_ned_m_s=(0.0, 0.05, 0.0))).debug["detected"]
    assert _detect_with(VehicleState()).debug["detected"]  # no telemetry: the flow alone decides


def test_wall_distance_from_parallax_sets_the_traverse_duration():
    p = GapParams(traverse_margin_m=3.0)
    b = _detect_with(MOVING, p)
    assert b.debug["wall_distance_m"] == pytest.approx(2.0, rel=0.1)  # wall_with_hole's wall is 2 m away
    t, flow = 10.0, hole_flow(CENTRE)
    t = _align_then_settle(b, flow, t)
    assert b.state == GapState.TRAVERSE
    t0 = t
    for _ in range(2000):
        if b.state != GapState.TRAVERSE:
            break
        b.update(field(flow, t_s=t), SETTLED, t)
        t += DT
    assert b.state == GapState.DONE and t - t0 >= (2.0 + 3.0) / p.traverse_speed_m_s * 0.9 - 2 * DT


def _align_then_settle(b: GapBehaviour, flow, t: float, moving_frames: int = 60) -> float:
    """Detect and centre while translating (MOVING), then slow down (SETTLED, flow scaled to its speed)."""
    for _ in range(moving_frames):
        b.update(field(flow, t_s=t), MOVING, t)
        t += DT
    assert b.state == GapState.ALIGN  # centred, but still sliding sideways at 0.8 m/s: no traverse yet
    slow = flow * np.float32(0.05 / 0.8)
    for _ in range(60):
        if b.state != GapState.ALIGN:
            break
        b.update(field(slow, t_s=t), SETTLED, t)
        t += DT
    return t


def test_no_traverse_while_still_moving_across_the_view():
    """Braking from a sideways slide would carry the vehicle off the safe point: traverse only once slow."""
    b = _detect_with(MOVING)
    _align_then_settle(b, hole_flow(CENTRE), 10.0)
    assert b.state == GapState.TRAVERSE


def test_blurred_gap_edge_is_recovered_by_the_extent_threshold():
    """Estimators smear the far flow into the gap: only its core stays below gap_flow_ratio. Hysteresis grows the
    region out to gap_extent_ratio around such a core, so the gap keeps its size; a weak dip with no core is no gap."""
    centre = (150.0, 70.0)
    depth, hole = wall_with_hole(centre, 30.0, back_m=3.4)  # flow ratio 0.59 inside: close to the core threshold
    flow = cv2.GaussianBlur(motion_flow(depth, LATERAL), (0, 0), 8.0)
    cf = clean_flow(field(flow), 500.0, 0.3)

    def hole_iou(det) -> float:
        mask = cv2.resize(det.mask.astype(np.uint8), (W, H), interpolation=cv2.INTER_NEAREST) > 0
        return (mask & hole).sum() / (mask | hole).sum()

    core_only = detect_gap(cf, cf.flow_px, GapParams(gap_extent_ratio=0.05))
    det = detect_gap(cf, cf.flow_px, GapParams())
    assert det is not None and np.hypot(det.safe_point_px[0] - centre[0], det.safe_point_px[1] - centre[1]) < 2.0
    assert hole_iou(det) > 0.9 and (core_only is None or hole_iou(core_only) < 0.6)
    weak = plain_wall_flow() * np.where(hole, 0.75, 1.0)[..., None].astype(np.float32)  # dip to 0.75: no core
    cfw = clean_flow(field(weak), 500.0, 0.3)
    assert detect_gap(cfw, cfw.flow_px, GapParams()) is None
