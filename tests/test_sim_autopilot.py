"""QuadDynamics (pure) and SimArduCopter's GUIDED semantics, driven by a raw pymavlink client over loopback UDP."""
from __future__ import annotations

import math

import numpy as np
import pytest

from efn_pilot.mavlink_link import mavlink, mavutil
from efn_pilot.sim.autopilot import BRAKE, GUIDED, LAND, STABILIZE
from efn_pilot.sim.dynamics import GRAVITY_M_S2, QuadDynamics, QuadParams, QuadTarget

DT_S = 0.01
VEL_MASK, ACC_MASK = 3527, 3135


def run(dyn: QuadDynamics, target: QuadTarget, duration_s: float) -> None:
    for _ in range(int(round(duration_s / DT_S))):
        dyn.step(DT_S, target)


# ------------------------------------------------------------------ dynamics
def test_first_order_velocity_response_after_latency() -> None:
    p = QuadParams(tau_s=0.25, latency_s=0.03, attitude_tau_s=0.0)  # the plain first-order law
    dyn = QuadDynamics(p)
    run(dyn, QuadTarget((1.0, 0.0, 0.0)), 0.03)
    assert abs(dyn.state.vel_ned_m_s[0]) < 1e-9  # nothing before the latency has passed
    run(dyn, QuadTarget((1.0, 0.0, 0.0)), 0.25)
    assert dyn.state.vel_ned_m_s[0] == pytest.approx(1 - math.exp(-1), abs=0.03)  # one tau after the latency
    run(dyn, QuadTarget((1.0, 0.0, 0.0)), 2.0)
    assert dyn.state.vel_ned_m_s == pytest.approx([1.0, 0.0, 0.0], abs=1e-3)
    st = dyn.state
    assert st.roll_rad == pytest.approx(0.0, abs=1e-3) and st.pitch_rad == pytest.approx(0.0, abs=1e-3)


def test_deterministic_and_pure() -> None:
    targets = [QuadTarget((1.0, -0.5, 0.2), None, 0.3), QuadTarget(None, (2.0, 1.0, 0.0)), QuadTarget.hover()]
    runs = []
    for _ in range(2):
        dyn = QuadDynamics(QuadParams(), pos_ned_m=(0.0, 0.0, -2.0))
        for tgt in targets:
            run(dyn, tgt, 0.5)
        runs.append(dyn.state)
    assert np.array_equal(runs[0].pos_ned_m, runs[1].pos_ned_m) and runs[0].yaw_rad == runs[1].yaw_rad


def test_accel_and_tilt_limits_and_attitude_sign() -> None:
    dyn = QuadDynamics(QuadParams(tilt_max_deg=30.0, accel_max_m_s2=2 * GRAVITY_M_S2, latency_s=0.0,
                                  attitude_tau_s=0.0), pos_ned_m=(0.0, 0.0, -5.0))
    max_h = 0.0
    for _ in range(20):
        st = dyn.step(DT_S, QuadTarget((20.0, 0.0, 0.0)))
        max_h = max(max_h, float(np.hypot(*st.accel_ned_m_s2[:2])))
    assert max_h == pytest.approx(GRAVITY_M_S2 * math.tan(math.radians(30.0)), rel=1e-6)  # tilt binds before 2 g
    assert st.pitch_rad == pytest.approx(-math.radians(30.0), abs=1e-3)  # nose down to accelerate forward
    assert abs(st.roll_rad) < 1e-6
    right = QuadDynamics(QuadParams(latency_s=0.0), pos_ned_m=(0.0, 0.0, -5.0))
    st = right.step(DT_S, QuadTarget((0.0, 1.0, 0.0)))
    assert st.roll_rad > 0.0 and st.rates_frd_rad_s[0] > 0.0  # right roll to go east at yaw 0


def test_accel_only_is_tracked_with_lag_and_yaw_rate_is_limited() -> None:
    dyn = QuadDynamics(QuadParams(tau_s=0.25, latency_s=0.0, yaw_rate_max_rad_s=1.0), pos_ned_m=(0, 0, -5.0))
    run(dyn, QuadTarget(None, (1.0, 0.0, 0.0), 5.0), 0.25)
    assert dyn.state.accel_ned_m_s2[0] == pytest.approx(1 - math.exp(-1), abs=0.02)
    run(dyn, QuadTarget(None, (1.0, 0.0, 0.0), 5.0), 0.75)
    assert dyn.state.accel_ned_m_s2[0] == pytest.approx(1.0, abs=0.03)
    assert dyn.state.yaw_rad == pytest.approx(1.0, abs=0.02)  # 1 s at the 1 rad/s limit, not 5 rad/s


def _max_pitch_step_deg(p: QuadParams, frame_s: float = 1 / 30) -> tuple[float, QuadDynamics]:
    """Brake from 1 m/s forward to hover; the largest pitch change between camera frames (deg)."""
    dyn = QuadDynamics(p)
    dyn.reset((0.0, 0.0, -2.0), vel_ned_m_s=(1.0, 0.0, 0.0))
    run(dyn, QuadTarget((1.0, 0.0, 0.0)), 1.0)  # settled cruise (and settled lag state)
    pitches = []
    for _ in range(30):
        run(dyn, QuadTarget.hover(), frame_s)
        pitches.append(dyn.state.pitch_rad)
    return float(np.degrees(np.abs(np.diff([0.0] + pitches)).max())), dyn


def test_attitude_lag_turns_the_camera_at_a_finite_rate() -> None:
    stepped, _ = _max_pitch_step_deg(QuadParams(latency_s=0.0, attitude_tau_s=0.0))
    lagged, dyn = _max_pitch_step_deg(QuadParams(latency_s=0.0, attitude_tau_s=0.15))
    assert stepped > 10.0  # at attitude_tau_s 0 the nose comes up ~20 deg within one 33 ms frame
    assert 1.0 < lagged < 0.4 * stepped  # a lagged lean angle spreads the same braking over several frames
    run(dyn, QuadTarget.hover(), 3.0)
    assert np.linalg.norm(dyn.state.vel_ned_m_s) < 0.01 and abs(dyn.state.pitch_rad) < 1e-3  # settles to hover


def test_attitude_lag_keeps_the_tilt_limit_and_leaves_accel_targets_alone() -> None:
    dyn = QuadDynamics(QuadParams(tilt_max_deg=30.0, latency_s=0.0, attitude_tau_s=0.2), pos_ned_m=(0, 0, -5.0))
    tilt = [abs(dyn.step(DT_S, QuadTarget((20.0, 0.0, 0.0))).pitch_rad) for _ in range(200)]
    assert max(tilt) <= math.radians(30.0) + 1e-9 and tilt[-1] == pytest.approx(math.radians(30.0), abs=1e-3)
    assert tilt[0] < 0.1 * tilt[-1]  # the first 10 ms step is a small part of the lean
    a = QuadDynamics(QuadParams(latency_s=0.0, attitude_tau_s=0.2), pos_ned_m=(0, 0, -5.0))
    b = QuadDynamics(QuadParams(latency_s=0.0, attitude_tau_s=0.0), pos_ned_m=(0, 0, -5.0))
    run(a, QuadTarget(None, (1.0, 0.0, 0.0)), 0.5)
    run(b, QuadTarget(None, (1.0, 0.0, 0.0)), 0.5)
    assert np.array_equal(a.state.accel_ned_m_s2, b.state.accel_ned_m_s2)  # accel targets keep their own lag


def test_sim_vehicle_section_reaches_the_sim_source() -> None:
    from efn_pilot.config import load_config, standard_param_files
    from efn_pilot.types import ConfigError

    assert load_config(standard_param_files("free_space")).sim_vehicle.attitude_tau_s == QuadParams().attitude_tau_s
    cfg = load_config(standard_param_files("free_space"), ["sim_vehicle.attitude_tau_s=0.12"])
    assert cfg.sim_vehicle.attitude_tau_s == 0.12
    from efn_pilot.camera import open_source

    src = open_source("sim:static?seed=1", cfg.camera, lambda: 0.0, cfg.sim_vehicle)
    try:
        assert src.dynamics.params.attitude_tau_s == 0.12  # what the daemon's sim: source flies
    finally:
        src.stop()
    with pytest.raises(ConfigError, match="attitude_tau_s"):
        load_config(standard_param_files("free_space"), ["sim_vehicle.attitude_tau_s=3"])


def test_empty_target_means_hover() -> None:
    dyn = QuadDynamics(QuadParams(latency_s=0.0), pos_ned_m=(0.0, 0.0, -3.0))
    run(dyn, QuadTarget((2.0, 0.0, 0.0)), 1.0)
    run(dyn, QuadTarget(None, None), 2.0)
    assert np.linalg.norm(dyn.state.vel_ned_m_s) < 0.01


def test_ground_stops_a_descent() -> None:
    dyn = QuadDynamics(QuadParams(), pos_ned_m=(0.0, 0.0, -0.2))
    run(dyn, QuadTarget((0.0, 0.0, 2.0)), 1.0)
    assert dyn.state.pos_ned_m[2] == 0.0 and dyn.state.vel_ned_m_s[2] == 0.0 and dyn.state.on_ground


# ------------------------------------------------------------------ simulated autopilot
@pytest.fixture
def rig(sim_factory, manual_clock, wait_until):
    """(sim in lockstep on the manual clock, raw GCS-like client it already heard from, step(duration))."""
    made = []

    def make(**kwargs):
        sim = sim_factory(clock=manual_clock, **kwargs)
        gcs = mavutil.mavlink_connection(sim.peer_url, source_system=255, source_component=190)
        made.append(gcs)
        gcs.mav.heartbeat_send(6, 8, 0, 0, 4)
        assert wait_until(lambda: sim.peer_heartbeat is not None, 2.0, sim.pump)

        def step(duration_s: float) -> None:
            for _ in range(int(round(duration_s / DT_S))):
                manual_clock.advance(DT_S)
                sim.pump()
                sim.step(DT_S)

        return sim, gcs, step

    yield make
    for gcs in made:
        gcs.close()


def send_sp(gcs, frame: int, mask: int, vel=(0.0, 0.0, 0.0), acc=(0.0, 0.0, 0.0), yaw_rate=0.0) -> None:
    gcs.mav.set_position_target_local_ned_send(0, 1, 1, frame, mask, 0, 0, 0, *vel, *acc, 0.0, yaw_rate)


def command(gcs, sim, wait_until, cmd: int, *params: float) -> int:
    """COMMAND_LONG -> the COMMAND_ACK result (the sim is pumped meanwhile)."""
    args = list(params) + [0.0] * (7 - len(params))
    gcs.mav.command_long_send(1, 1, cmd, 0, *args)
    box = []
    assert wait_until(lambda: bool(box.append(gcs.recv_match(type="COMMAND_ACK")) or box[-1]), 2.0, sim.pump)
    ack = box[-1]
    assert ack.command == cmd
    return int(ack.result)


def test_body_velocity_rotated_by_heading_and_obeyed(rig) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0, yaw_rad=math.pi / 2)
    for _ in range(150):
        send_sp(gcs, 8, VEL_MASK, vel=(1.0, 0.0, 0.0))
        step(0.01)
    v = sim.dynamics.state.vel_ned_m_s
    assert v == pytest.approx([0.0, 1.0, 0.0], abs=0.05)  # body forward = east at yaw 90 deg
    assert sim.accepted[-1].kind == "vel" and not sim.rejected


@pytest.mark.parametrize("frame,mask,why", [(12, VEL_MASK, "frame 12"), (8, 0x0FFF, "invalid type_mask"),
                                            (8, 3128, "invalid type_mask")])
def test_bad_frame_or_mask_stops_the_vehicle(rig, frame, mask, why) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0)
    for _ in range(100):
        send_sp(gcs, 8, VEL_MASK, vel=(2.0, 0.0, 0.0))
        step(0.01)
    assert sim.dynamics.state.vel_ned_m_s[0] > 1.5
    send_sp(gcs, frame, mask, vel=(2.0, 0.0, 0.0))
    step(3.0)
    assert any(why in r for r in sim.rejected)
    assert np.linalg.norm(sim.dynamics.state.vel_ned_m_s) < 0.1


def test_setpoints_ignored_outside_guided(rig) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0)
    sim.mode = STABILIZE
    for _ in range(50):
        send_sp(gcs, 8, VEL_MASK, vel=(2.0, 0.0, 0.0))
        step(0.01)
    assert sim.setpoints_received == 50 and not sim.accepted
    assert np.linalg.norm(sim.dynamics.state.vel_ned_m_s) < 1e-6


def test_guid_timeout_zeroes_the_target_after_3_s(rig) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0)
    send_sp(gcs, 8, VEL_MASK, vel=(1.0, 0.0, 0.0))
    step(2.9)
    assert sim.target.vel_ned_m_s == (1.0, 0.0, 0.0) and sim.guid_timeouts == 0
    assert sim.dynamics.state.vel_ned_m_s[0] == pytest.approx(1.0, abs=0.02)
    step(0.2)
    assert sim.target.vel_ned_m_s == (0.0, 0.0, 0.0) and sim.guid_timeouts == 1
    step(2.0)
    assert abs(sim.dynamics.state.vel_ned_m_s[0]) < 0.01


def test_accel_only_setpoint(rig) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0)
    for _ in range(100):
        send_sp(gcs, 8, ACC_MASK, acc=(1.0, 0.0, 0.0))
        step(0.01)
    assert sim.accepted[-1].kind == "accel"
    assert sim.dynamics.state.vel_ned_m_s[0] == pytest.approx(1.0 - 0.25 - 0.03, abs=0.1)  # integral of lagged 1 m/s^2


def test_modes_arming_and_takeoff(rig, wait_until) -> None:
    sim, gcs, step = rig()
    ok, failed = mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_FAILED
    assert command(gcs, sim, wait_until, 22, 0, 0, 0, 0, 0, 0, 2.0) == failed  # takeoff needs GUIDED + armed
    assert command(gcs, sim, wait_until, 176, 1, 99) == failed  # unknown mode
    assert command(gcs, sim, wait_until, 176, 1, GUIDED) == ok and sim.mode == GUIDED
    assert command(gcs, sim, wait_until, 22, 0, 0, 0, 0, 0, 0, 2.0) == failed  # still disarmed
    assert command(gcs, sim, wait_until, 400, 1) == ok and sim.armed
    assert command(gcs, sim, wait_until, 22, 0, 0, 0, 0, 0, 0, 2.0) == ok
    step(6.0)
    assert sim.dynamics.state.pos_ned_m[2] == pytest.approx(-2.0, abs=0.05)
    assert command(gcs, sim, wait_until, 400, 0) == failed and sim.armed  # no disarm in flight
    assert command(gcs, sim, wait_until, 176, 1, LAND) == ok
    step(6.0)
    assert sim.dynamics.state.on_ground and not sim.armed  # landed and disarmed itself


def test_force_disarm_and_brake(rig, wait_until) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=2.0)
    for _ in range(100):
        send_sp(gcs, 8, VEL_MASK, vel=(3.0, 0.0, 0.0))
        step(0.01)
    assert command(gcs, sim, wait_until, 176, 1, BRAKE) == mavlink.MAV_RESULT_ACCEPTED and sim.mode == BRAKE
    step(2.0)
    assert np.linalg.norm(sim.dynamics.state.vel_ned_m_s) < 0.05
    assert command(gcs, sim, wait_until, 400, 0, 21196) == mavlink.MAV_RESULT_ACCEPTED and not sim.armed


def test_message_intervals_set_telemetry_rate_by_sim_clock(rig, wait_until) -> None:
    sim, gcs, step = rig(start_armed_guided=True, start_alt_m=1.0)
    step(1.0)
    assert sim.telemetry_sent == 0  # nothing streams until asked
    assert command(gcs, sim, wait_until, 511, 30, 50_000) == mavlink.MAV_RESULT_ACCEPTED
    assert command(gcs, sim, wait_until, 511, 32, 100_000) == mavlink.MAV_RESULT_ACCEPTED
    assert command(gcs, sim, wait_until, 511, 999, 100_000) == mavlink.MAV_RESULT_UNSUPPORTED
    step(2.0)
    counts = {"ATTITUDE": 0, "LOCAL_POSITION_NED": 0}
    while (msg := gcs.recv_match(type=list(counts))) is not None:
        counts[msg.get_type()] += 1
    assert 39 <= counts["ATTITUDE"] <= 41 and 19 <= counts["LOCAL_POSITION_NED"] <= 21
