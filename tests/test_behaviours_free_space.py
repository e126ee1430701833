"""free_space on exactly projected flow: a translating camera over depth maps with near obstacles."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from efn_pilot.behaviours import (DerotationParams, Derotator, FreeSpaceBehaviour, FreeSpaceParams, GovernorParams,
                                  LatencyGovernor, make_behaviour)
from efn_pilot.types import Command, Mode, VehicleState

from test_behaviours_fields import DT, H, W, field, motion_flow

U, V = np.meshgrid(np.arange(W), np.arange(H))


def _run(b, flow, frames=20, unc=None, state=VehicleState(), latency_s=0.01) -> Command:
    cmd = None
    for i in range(frames):
        cmd = b.update(field(flow, unc, t_s=i * DT), state, i * DT + latency_s)
    return cmd


def _obstacle_scene(side: str, near_m=1.5, far_m=15.0, speed=1.0) -> np.ndarray:
    depth = np.full((H, W), far_m)
    depth[(U < 0.4 * W) if side == "left" else (U >= 0.6 * W)] = near_m
    return motion_flow(depth, (speed, 0.0, 0.0))


@pytest.mark.parametrize("side,sign", [("left", 1.0), ("right", -1.0)])
def test_steers_laterally_away_from_a_near_obstacle(side, sign):
    b = FreeSpaceBehaviour()
    cmd = _run(b, _obstacle_scene(side))
    vx, vy, vz = cmd.velocity_frd_m_s
    assert sign * vy > 0.2 and vz == 0.0
    assert sign * b.debug["target_bearing_rad"] > 0.1
    assert vx > 0.5 and not cmd.is_hold


def test_yaw_steering_turns_away_from_the_obstacle():
    b = FreeSpaceBehaviour(FreeSpaceParams(steer="yaw"))
    cmd = _run(b, _obstacle_scene("left"))
    assert cmd.yaw_rate_rad_s > 0.1 and cmd.velocity_frd_m_s[1] == 0.0


def test_goal_direction_wins_when_the_view_is_clear():
    b = FreeSpaceBehaviour(FreeSpaceParams(goal_bearing_rad=-0.4))
    cmd = _run(b, motion_flow(np.full((H, W), 30.0), (1.0, 0.0, 0.0)))
    assert cmd.velocity_frd_m_s[1] < -0.2


def test_outputs_are_rate_limited_and_bounded():
    p = FreeSpaceParams(lateral_slew_m_s2=1.0, max_lateral_m_s=0.5, lateral_gain_m_s_rad=50.0)
    b = FreeSpaceBehaviour(p)
    flow = _obstacle_scene("left")
    vys = [b.update(field(flow, t_s=i * DT), VehicleState(), i * DT).velocity_frd_m_s[1] for i in range(60)]
    steps = np.abs(np.diff(vys))
    assert steps.max() <= 1.0 * DT + 1e-9
    assert 0.45 < max(vys) <= 0.5


def test_looming_wall_stops_and_far_wall_cruises():
    near = _run(FreeSpaceBehaviour(), motion_flow(np.full((H, W), 1.0), (1.5, 0.0, 0.0)))
    assert near.velocity_frd_m_s[0] == 0.0
    far = _run(FreeSpaceBehaviour(), motion_flow(np.full((H, W), 20.0), (1.5, 0.0, 0.0)))
    assert far.velocity_frd_m_s[0] > 0.8


def test_high_latency_lowers_the_forward_speed_through_the_governor():
    flow = motion_flow(np.full((H, W), 20.0), (1.0, 0.0, 0.0))
    p = FreeSpaceParams(cruise_speed_m_s=5.0)
    gp = GovernorParams(speed_cap_m_s=10.0)
    fast = _run(FreeSpaceBehaviour(p, governor=LatencyGovernor(gp)), flow, frames=40, latency_s=0.01)
    slow_b = FreeSpaceBehaviour(p, governor=LatencyGovernor(gp))
    slow = _run(slow_b, flow, frames=40, latency_s=0.4)
    assert slow.velocity_frd_m_s[0] < 0.7 * fast.velocity_frd_m_s[0]
    assert slow.velocity_frd_m_s[0] <= slow_b.debug["speed_cap_m_s"] + 1e-9


def test_uncertain_flow_is_weighted_down():
    """A spurious high-flow patch on the left with high uncertainty: ignored only when use_uncertainty."""
    flow = motion_flow(np.full((H, W), 15.0), (1.0, 0.0, 0.0))
    patch = U < 0.4 * W
    flow[patch] += 6.0
    unc = np.full((H, W, 2), 0.1, np.float32)
    unc[patch] = 20.0
    with_unc = _run(FreeSpaceBehaviour(FreeSpaceParams(use_uncertainty=True)), flow, unc=unc)
    without = _run(FreeSpaceBehaviour(FreeSpaceParams(use_uncertainty=False)), flow, unc=unc)
    assert abs(with_unc.velocity_frd_m_s[1]) < 0.05
    assert without.velocity_frd_m_s[1] > 0.2


def test_derotation_removes_yaw_flow_that_would_look_like_an_obstacle():
    rates = (0.0, 0.0, 1.5)
    depth = np.full((H, W), 20.0)
    flow = motion_flow(depth, (1.0, 0.0, 0.0), rates)
    state = VehicleState(rates_frd_rad_s=rates, has_attitude=True)
    on = FreeSpaceBehaviour()
    off = FreeSpaceBehaviour(derotator=Derotator(DerotationParams(enabled=False)))
    cmd_on, cmd_off = _run(on, flow, state=state), _run(off, flow, state=state)
    assert on.debug["derotated"] and not off.debug["derotated"]
    assert on.debug["inv_ttc_1_s"] < 0.5 * off.debug["inv_ttc_1_s"]
    assert cmd_on.velocity_frd_m_s[0] >= cmd_off.velocity_frd_m_s[0]
    assert abs(cmd_on.velocity_frd_m_s[1]) < 0.05


def test_make_behaviour_wires_sections():
    p = dataclasses.replace(FreeSpaceParams(), cruise_speed_m_s=0.3)
    b = make_behaviour(Mode.FREE_SPACE, {"free_space": p, "governor": GovernorParams(speed_cap_m_s=0.2),
                                         "derotation": {"enabled": False}})
    assert isinstance(b, FreeSpaceBehaviour) and b.params is p
    assert b.governor.params.speed_cap_m_s == 0.2 and not b.derotator.params.enabled
    cmd = _run(b, motion_flow(np.full((H, W), 20.0), (1.0, 0.0, 0.0)), frames=40)
    assert 0.0 < cmd.velocity_frd_m_s[0] <= 0.2 + 1e-9


def test_focus_of_expansion_follows_the_direction_of_travel():
    """Sliding left while flying forward over a uniform 4 m plane: with the FOE at the direction of travel every
    column reads the true Tz/Z; with the FOE at the centre the left (travel side) looks falsely free."""
    flow = motion_flow(np.full((H, W), 4.0), (1.0, -0.6, 0.0))
    state = VehicleState(velocity_ned_m_s=(1.0, -0.6, 0.0), has_position=True)
    true_1_s = 1.0 / (4.0 - 1.0 * DT)  # Tz/Z at the second frame's depth
    on, off = FreeSpaceBehaviour(), FreeSpaceBehaviour(FreeSpaceParams(foe_from_velocity=False))
    on.update(field(flow), state, 0.0)
    off.update(field(flow), state, 0.0)
    assert on.debug["foe"] == pytest.approx((-0.6, 0.0))
    # columns (a column is as near as its nearest cell; cells at the FOE itself read low: eccentricity floor)
    np.testing.assert_allclose(on.debug["nearness_grid"].max(axis=0), true_1_s, rtol=0.05)
    cols_off = off.debug["nearness_grid"].max(axis=0)
    assert cols_off[0] < 0.6 * true_1_s < 1.5 * true_1_s < cols_off.max()
    assert off.foe(state) == (0.0, 0.0) and on.foe(VehicleState()) == (0.0, 0.0)  # no telemetry: image centre
