"""dodge: looming/translating discs against still and moving backgrounds; confirmation, direction, sequence."""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from efn_pilot.behaviours import DodgeBehaviour, DodgeParams, GovernorParams, LatencyGovernor, make_behaviour
from efn_pilot.behaviours.dodge import DodgeState
from efn_pilot.types import Mode, VehicleState

from test_behaviours_fields import DT, H, INTR, W, field, looming_disc


class Thrower:
    """A disc crossing the view: start centre, per-frame motion px and expansion; frames on a stepped clock."""

    def __init__(self, b: DodgeBehaviour, start, motion, expansion=0.04, radius=14.0, background=(0.0, 0.0)):
        self.b, self.c, self.m, self.e, self.r, self.bg = b, list(start), motion, expansion, radius, background
        self.t = 0.0

    def frame(self, with_ball=True, flow=None):
        if flow is None:
            if with_ball:
                flow, _ = looming_disc(tuple(self.c), self.r, self.m, self.e, self.bg)
                self.c[0] += self.m[0]
                self.c[1] += self.m[1]
                self.r *= 1 + self.e
            else:
                flow = np.zeros((H, W, 2), np.float32) + np.float32(self.bg)
        cmd = self.b.update(field(flow, t_s=self.t), VehicleState(), self.t)
        self.t += DT
        return cmd

    def until_dodge(self, max_frames=20):
        for _ in range(max_frames):
            cmd = self.frame()
            if self.b.state == DodgeState.DODGE:
                return cmd
        raise AssertionError("no dodge")


def _image_dir(accel_frd):
    """Body (y right, z down) -> image (x right, y down) unit vector."""
    _, ay, az = accel_frd
    n = math.hypot(ay, az)
    return ay / n, az / n


def test_ball_from_the_left_moving_right_is_dodged_normal_to_its_motion_and_away():
    """The ball crosses below the image centre from the left: accelerate up (normal to its motion, away)."""
    b = DodgeBehaviour()
    cmd = Thrower(b, (40.0, 115.0), (6.0, 0.0)).until_dodge()
    assert cmd.velocity_frd_m_s is None and cmd.accel_frd_m_s2 is not None
    ax, ay, az = cmd.accel_frd_m_s2
    assert ax == 0.0 and az < -5.0 and abs(ay) < 0.05 * abs(az)
    assert math.hypot(ay, az) == pytest.approx(DodgeParams().accel_m_s2)
    assert "up" in cmd.reason


@pytest.mark.parametrize("start,motion", [((40.0, 115.0), (6.0, 0.0)), ((200.0, 40.0), (-5.0, 3.0)),
                                          ((60.0, 20.0), (2.0, 5.0)), ((100.0, 150.0), (0.0, -6.0))])
def test_escape_is_normal_to_motion_and_away_from_the_line_of_travel(start, motion):
    b = DodgeBehaviour()
    th = Thrower(b, start, motion)
    cmd = th.until_dodge()
    ex, ey = _image_dir(cmd.accel_frd_m_s2)
    mx, my = np.array(motion) / np.hypot(*motion)
    assert abs(ex * mx + ey * my) < 0.1  # normal to the obstacle's image motion
    cx, cy = b.debug["bbox"][0] / 2 + b.debug["bbox"][2] / 2, b.debug["bbox"][1] / 2 + b.debug["bbox"][3] / 2
    assert ex * (cx - INTR.cx) + ey * (cy - INTR.cy) < 0  # away from the obstacle's side


def test_straight_approach_on_the_left_escapes_right():
    """Pure looming (no net image motion) left of centre: accelerate right, away from it."""
    b = DodgeBehaviour()
    cmd = Thrower(b, (60.0, INTR.cy), (0.0, 0.0), expansion=0.15, radius=20.0).until_dodge()
    _, ay, az = cmd.accel_frd_m_s2
    assert ay > 5.0 and abs(az) < 0.5


def test_confirmation_window_follows_the_detection_rate_rule():
    b = DodgeBehaviour()
    assert b.window_frames == 4 and b.hits_needed == 2  # DR 0.7, DR_s 0.99 -> N = 4
    fast = DodgeBehaviour(governor=LatencyGovernor(GovernorParams(detection_rate=0.9)))
    assert fast.window_frames == 2 and fast.hits_needed == 1
    strict = DodgeBehaviour(DodgeParams(confirm_fraction=1.0))
    th = Thrower(strict, (40.0, 115.0), (6.0, 0.0))
    states = [(th.frame(), strict.state)[1] for _ in range(4)]
    assert states == [DodgeState.WATCH] * 3 + [DodgeState.DODGE]


def test_single_spurious_frame_does_not_trigger():
    b = DodgeBehaviour()
    th = Thrower(b, (40.0, 115.0), (6.0, 0.0))
    th.frame()
    assert b.debug["detected"]
    for _ in range(10):
        th.frame(with_ball=False)
        assert b.state == DodgeState.WATCH
    assert b.reaction_s is None


def test_reaction_time_is_measured_from_first_detection():
    b = DodgeBehaviour()
    th = Thrower(b, (40.0, 115.0), (6.0, 0.0))
    th.frame()  # first detection at t = 0
    th.frame(with_ball=False)
    th.frame()  # second hit in the window of 4 -> dodge at t = 2 DT
    assert b.state == DodgeState.DODGE
    assert b.debug["reaction_s"] == pytest.approx(2 * DT)


def test_region_mask_and_bbox_match_the_disc():
    b = DodgeBehaviour()
    flow, disc = looming_disc((150.0, 60.0), 18.0, (0.0, 5.0), 0.03)
    b.update(field(flow), VehicleState(), 0.0)
    mask = b.debug["region_mask"]  # on the coarser working grid: compare at the input resolution
    mask = cv2.resize(mask.astype(np.uint8), (W, H), interpolation=cv2.INTER_NEAREST) > 0
    assert (mask & disc).sum() / (mask | disc).sum() > 0.9
    x0, y0, x1, y1 = b.debug["bbox"]
    assert abs(x0 - 132) <= 2 and abs(x1 - 169) <= 2 and abs(y0 - 42) <= 2 and abs(y1 - 79) <= 2


def test_background_flow_is_compensated():
    """Camera drifting: uniform 4 px/frame background. No object -> nothing; object -> found."""
    b = DodgeBehaviour()
    bg = (4.0, -1.0)
    th = Thrower(b, (40.0, 115.0), (10.0, -1.0), background=bg)
    for _ in range(6):
        th.frame(with_ball=False)
        assert not b.debug["detected"]
    th.frame()
    assert b.debug["detected"]
    ex, ey = b.debug["motion_px_s"]
    assert ex == pytest.approx(6.0 / DT, rel=0.15)


def test_uncertainty_rescues_a_weak_obstacle():
    flow, disc = looming_disc((120.0, 90.0), 16.0, (1.4, 0.0), 0.0)  # 42 px/s: below the 60 px/s threshold
    unc = np.full((H, W, 2), 0.2, np.float32)
    unc[disc] = 3.0
    on = DodgeBehaviour(DodgeParams(use_uncertainty=True))
    off = DodgeBehaviour(DodgeParams(use_uncertainty=False))
    on.update(field(flow, unc), VehicleState(), 0.0)
    off.update(field(flow, unc), VehicleState(), 0.0)
    assert on.debug["detected"] and not off.debug["detected"]


def test_dodge_then_brake_and_hold_then_rearm():
    p = DodgeParams(dodge_s=0.3, hold_s=0.5)
    b = make_behaviour(Mode.DODGE, {"dodge": p})
    th = Thrower(b, (40.0, 115.0), (6.0, 0.0))
    th.until_dodge()
    t_dodge = th.t - DT
    seen = []
    for _ in range(40):
        cmd = th.frame(with_ball=False)
        seen.append((round(th.t - DT - t_dodge, 6), b.state, cmd))
    dodging = [s for s in seen if s[1] == DodgeState.DODGE]
    holding = [s for s in seen if s[1] == DodgeState.HOLD]
    assert dodging and max(s[0] for s in dodging) < p.dodge_s
    assert holding and all(c.is_hold and c.velocity_frd_m_s == (0.0, 0.0, 0.0) for _, _, c in holding)
    assert seen[-1][1] == DodgeState.WATCH and not seen[-1][2].is_hold


def test_committed_dodge_survives_a_bad_frame():
    b = DodgeBehaviour()
    th = Thrower(b, (40.0, 115.0), (6.0, 0.0))
    th.until_dodge()
    cmd = th.frame(flow=np.full((H, W, 2), np.nan, np.float32))
    assert b.state == DodgeState.DODGE and cmd.accel_frd_m_s2 is not None and "bad frame" in cmd.reason


def test_no_obstacle_hovers():
    b = DodgeBehaviour()
    cmd = b.update(field(np.zeros((H, W, 2), np.float32)), VehicleState(), 0.0)
    assert cmd.velocity_frd_m_s == (0.0, 0.0, 0.0) and cmd.accel_frd_m_s2 is None and not cmd.is_hold
