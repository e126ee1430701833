"""Commander against the simulated ArduCopter over real pymavlink UDP on 127.0.0.1 (lockstep and realtime)."""
from __future__ import annotations

import math
import socket
import time
from pathlib import Path
from typing import Callable, Optional

import pytest

from efn_pilot.mavlink import (MASK_ACCEL, MASK_ACCEL_YAW_RATE, MASK_VELOCITY, MASK_VELOCITY_ACCEL,
                               MASK_VELOCITY_ACCEL_YAW_RATE, MASK_VELOCITY_YAW_RATE, VALID_MASKS, Commander,
                               MavlinkParams, type_mask_for)
from efn_pilot.mavlink_link import load_signing_key, mavutil, open_connection
from efn_pilot.sim.autopilot import GUIDED, SimArduCopter, classify_mask
from efn_pilot.types import Command, ConfigError, LinkError

DT_S = 0.01


class Lockstep:
    """Drives a Commander and a SimArduCopter that share a ManualClock: one iteration = dt of simulated time."""

    def __init__(self, commander: Commander, sim: SimArduCopter, clock: Callable[[], float], wait_until) -> None:
        self.c, self.sim, self.clock, self.wait_until = commander, sim, clock, wait_until

    def run(self, duration_s: float, make_cmd: Optional[Callable[[float], Optional[Command]]] = None) -> None:
        for _ in range(int(round(duration_s / DT_S))):
            self.clock.advance(DT_S)
            if make_cmd is not None:
                cmd = make_cmd(self.clock())
                if cmd is not None:
                    self.c.submit(cmd)
            self.c.tick()
            self.sim.pump()
            self.sim.step(DT_S)
            time.sleep(0.0005)  # let the Commander's reader thread take the telemetry

    def connect(self) -> None:
        """Until the Commander has the vehicle's heartbeat (and the sim knows us as its peer)."""
        self.c.start()
        self.sim.pump(timeout_s=0.5)
        self.sim.step(DT_S)
        assert self.wait_until(self.c.link_ok, 3.0), "no vehicle heartbeat over loopback"


def velocity(now_s: float, v=(1.0, 0.0, 0.0), validity_s: float = 0.5) -> Command:
    return Command(v, None, None, now_s + validity_s, "test")


@pytest.fixture
def lockstep(sim_factory, manual_clock, wait_until):
    """make(**sim kwargs) -> Lockstep with a started Commander on a fresh lockstep sim; closed at teardown."""
    made: list[Commander] = []

    def make(params: Optional[MavlinkParams] = None, tlog_path: Optional[Path] = None, **sim_kwargs) -> Lockstep:
        sim = sim_factory(clock=manual_clock, **sim_kwargs)
        p = params or MavlinkParams()
        from dataclasses import replace
        c = Commander(replace(p, url=sim.peer_url), manual_clock, tlog_path=tlog_path)
        made.append(c)
        loop = Lockstep(c, sim, manual_clock, wait_until)
        loop.connect()
        return loop

    yield make
    for c in made:
        c.close(final_hold=False)


def test_mask_arithmetic_matches_arducopter_groups() -> None:
    assert (MASK_VELOCITY, MASK_VELOCITY_YAW_RATE, MASK_ACCEL, MASK_VELOCITY_ACCEL) == (3527, 1479, 3135, 3079)
    assert MASK_VELOCITY == 0x0DC7 and MASK_ACCEL == 0x0C3F and MASK_VELOCITY_ACCEL == 0x0C07
    for mask in VALID_MASKS:
        assert classify_mask(mask) is not None, mask
    assert classify_mask(3128) is None  # the wiki's acceleration mask leaves position enabled: invalid
    assert classify_mask(0x0FFF) is None
    with pytest.raises(ValueError):
        type_mask_for(Command(None, None, 0.3, 1.0))


KINDS = [
    ((1.0, 0.0, 0.0), None, None, MASK_VELOCITY, "vel"),
    ((1.0, 0.0, 0.0), None, 0.2, MASK_VELOCITY_YAW_RATE, "vel"),
    (None, (1.0, 0.0, 0.0), None, MASK_ACCEL, "accel"),
    (None, (1.0, 0.0, 0.0), 0.2, MASK_ACCEL_YAW_RATE, "accel"),
    ((1.0, 0.0, 0.0), (1.0, 0.0, 0.0), None, MASK_VELOCITY_ACCEL, "velaccel"),
    ((1.0, 0.0, 0.0), (1.0, 0.0, 0.0), 0.2, MASK_VELOCITY_ACCEL_YAW_RATE, "velaccel"),
]


@pytest.mark.parametrize("vel,acc,yaw_rate,mask,kind", KINDS)
def test_each_command_kind_goes_out_body_ned_with_its_mask(lockstep, vel, acc, yaw_rate, mask, kind) -> None:
    loop = lockstep(start_armed_guided=True, start_alt_m=1.5, yaw_rad=math.pi / 2)
    assert loop.wait_until(lambda: loop.c.state().guided and loop.c.state().armed)
    loop.run(0.1, lambda now: Command(vel, acc, yaw_rate, now + 0.5, "kind"))
    sp = loop.sim.last_setpoint
    assert sp is not None and not loop.sim.rejected
    assert (sp.type_mask, sp.frame, sp.kind) == (mask, 8, kind)
    assert sp.yaw_rate_rad_s == pytest.approx(yaw_rate or 0.0)
    # BODY_NED rotates by heading only: body forward at yaw 90 deg is NED east
    rotated = sp.vel_ned_m_s if vel is not None else sp.accel_ned_m_s2
    assert rotated == pytest.approx((0.0, 1.0, 0.0), abs=0.02)  # yaw rate turns it a little


def test_nothing_sent_unless_armed_and_guided_then_streams(lockstep) -> None:
    loop = lockstep()  # on the ground, disarmed, STABILIZE
    loop.run(1.5, velocity)
    assert loop.sim.setpoints_received == 0 and loop.c.sent_setpoints == 0
    loop.c.set_mode(GUIDED)
    loop.run(1.5, velocity)
    assert loop.sim.mode == GUIDED and loop.c.state().guided and not loop.c.state().armed
    assert loop.sim.setpoints_received == 0  # GUIDED but disarmed: still nothing
    loop.sim.armed = True
    loop.c.submit(velocity(loop.clock(), validity_s=10.0))  # one command: the keep-alive stream repeats it
    loop.run(3.0)
    times = [sp.time_s for sp in loop.sim.accepted]
    assert len(times) >= 10
    rate_hz = (len(times) - 1) / (times[-1] - times[0])  # over simulated time
    assert 10.0 <= rate_hz <= 20.0 + 0.5
    assert loop.c.state().armed and loop.c.state().has_position and loop.c.state().has_attitude
    assert loop.sim.intervals_s == {30: pytest.approx(0.05), 32: pytest.approx(0.05)}


def test_fresh_commands_go_out_at_once_up_to_their_rate_cap(lockstep) -> None:
    loop = lockstep(start_armed_guided=True, start_alt_m=1.5)
    assert loop.wait_until(lambda: loop.c.state().guided and loop.c.state().armed)
    loop.run(0.2)
    sent0 = loop.c.sent_setpoints
    for _ in range(30):  # a new command every 40 ms (25 fps camera): each goes out on the tick that follows it
        loop.clock.advance(0.04)
        loop.c.submit(velocity(loop.clock()))
        before = loop.c.sent_setpoints
        loop.c.tick()
        assert loop.c.sent_setpoints == before + 1
    assert loop.c.sent_setpoints - sent0 == 30
    loop.run(1.0, velocity)  # a new command every 10 ms: capped at fresh_max_rate_hz (60 Hz)
    times = [sp.time_s for sp in loop.sim.accepted if sp.time_s > loop.clock() - 0.9]
    rate_hz = (len(times) - 1) / (times[-1] - times[0])
    assert 40.0 <= rate_hz <= 60.0 + 0.5


def test_expired_command_is_never_resent(lockstep) -> None:
    loop = lockstep(start_armed_guided=True, start_alt_m=1.5)
    assert loop.wait_until(lambda: loop.c.state().armed)
    start = loop.clock()
    cmd = Command((0.5, 0.0, 0.0), None, None, start + 0.2, "short")
    loop.c.submit(cmd)
    loop.run(1.5)
    times = [sp.time_s for sp in loop.sim.accepted]
    assert 2 <= len(times) <= 6
    assert max(times) < cmd.valid_until_s
    assert loop.c.expired_drops == 1
    loop.c.submit(Command((0.5, 0.0, 0.0), None, None, loop.clock() - 0.01, "already late"))
    loop.run(0.3)
    assert len(loop.sim.accepted) == len(times) and loop.c.expired_drops == 2


def test_telemetry_fills_vehicle_state_and_heartbeat_reports_health(lockstep) -> None:
    loop = lockstep(start_armed_guided=True, start_alt_m=1.5, yaw_rad=0.3)
    loop.c.set_health(4)
    loop.run(2.5, lambda now: velocity(now, (1.0, 0.0, 0.0)))
    assert loop.wait_until(lambda: loop.c.state().velocity_ned_m_s[0] > 0.5)
    st = loop.c.state()
    assert st.yaw_rad == pytest.approx(0.3, abs=0.01)
    assert st.position_ned_m[2] == pytest.approx(-1.5, abs=0.05)
    assert st.velocity_ned_m_s[1] == pytest.approx(math.sin(0.3) * st.velocity_ned_m_s[0] / math.cos(0.3), abs=0.05)
    hb = loop.sim.peer_heartbeat
    assert hb is not None and (hb.mav_type, hb.autopilot, hb.compid, hb.system_status) == (18, 8, 191, 4)


def test_invalid_command_becomes_hold_and_close_sends_final_hold(lockstep) -> None:
    loop = lockstep(start_armed_guided=True, start_alt_m=1.5)
    assert loop.wait_until(lambda: loop.c.state().armed)
    loop.run(0.2, lambda now: Command((float("nan"), 0.0, 0.0), None, None, now + 0.5, "nan"))
    assert loop.c.invalid_commands > 0
    sp = loop.sim.last_setpoint
    # a hold is zero velocity and zero yaw rate
    assert sp is not None and sp.type_mask == MASK_VELOCITY_YAW_RATE and sp.vel_m_s == (0.0, 0.0, 0.0)
    assert sp.yaw_rate_rad_s == 0.0
    before = len(loop.sim.accepted)
    loop.run(0.2, lambda now: velocity(now, (2.0, 0.0, 0.0)))
    assert loop.sim.last_setpoint.vel_m_s == (2.0, 0.0, 0.0)
    n = len(loop.sim.accepted)
    assert n > before
    loop.c.close(final_hold=True)
    loop.sim.pump(timeout_s=0.5)
    assert len(loop.sim.accepted) == n + 1 and loop.sim.last_setpoint.vel_m_s == (0.0, 0.0, 0.0)


def test_commands_outside_the_envelope_are_scaled_into_it_and_nan_deadlines_become_holds(lockstep) -> None:
    params = MavlinkParams(max_speed_m_s=2.0, max_accel_m_s2=5.0, max_yaw_rate_rad_s=1.0)
    loop = lockstep(params=params, start_armed_guided=True, start_alt_m=1.5)
    loop.run(0.1, lambda now: Command((30.0, 40.0, 0.0), None, 9.0, now + 0.5, "runaway"))
    sp = loop.sim.last_setpoint
    assert sp.vel_m_s == pytest.approx((1.2, 1.6, 0.0), abs=1e-5)  # length 2 m/s, direction of (3, 4, 0)
    assert sp.yaw_rate_rad_s == pytest.approx(1.0)
    loop.run(0.1, lambda now: Command(None, (0.0, -50.0, 0.0), None, now + 0.5, "dodge"))
    assert loop.sim.last_setpoint.accel_m_s2 == pytest.approx((0.0, -5.0, 0.0), abs=1e-5)
    assert loop.c.clamped_commands >= 2
    loop.run(0.1, lambda now: velocity(now, (1.0, 0.0, 0.0)))
    assert loop.sim.last_setpoint.vel_m_s == (1.0, 0.0, 0.0)  # inside the envelope: untouched
    invalid = loop.c.invalid_commands
    loop.run(0.1, lambda now: Command((1.0, 0.0, 0.0), None, None, float("nan"), "nan deadline"))
    assert loop.c.invalid_commands > invalid and loop.sim.last_setpoint.vel_m_s == (0.0, 0.0, 0.0)


def test_statustext_reaches_the_vehicle(lockstep) -> None:
    loop = lockstep()
    loop.c.statustext("efn-pilot: perception stale", severity=4)
    assert loop.wait_until(lambda: bool(loop.sim.statustexts), poll=loop.sim.pump)
    assert loop.sim.statustexts[-1] == (4, "efn-pilot: perception stale")


def test_link_loss_stops_sending_and_recovers_on_same_port(sim_factory, wait_until, free_port) -> None:
    sim = sim_factory(port=free_port, realtime=True, start_armed_guided=True, start_alt_m=1.5)
    c = Commander(MavlinkParams(url=sim.peer_url, vehicle_timeout_s=0.5), time.monotonic)
    c.start()
    try:
        def feed() -> None:
            c.submit(velocity(time.monotonic()))
            c.tick()

        assert wait_until(lambda: c.link_ok() and c.state().armed and sim.setpoints_received > 3, 5.0, feed)
        sim.stop()
        assert wait_until(lambda: not c.link_ok(), 5.0, feed)
        sent = c.sent_setpoints
        for _ in range(20):
            feed()
            time.sleep(0.01)
        assert c.sent_setpoints == sent  # no vehicle, no setpoints
        sim2 = sim_factory(port=free_port, realtime=True, start_armed_guided=True, start_alt_m=1.5)
        assert wait_until(lambda: c.link_ok() and sim2.setpoints_received > 3, 8.0, feed)
        assert wait_until(lambda: sim2.intervals_s[30] == pytest.approx(0.05), 5.0, feed)  # streams re-requested
        assert c.link_losses == 1
    finally:
        c.close(final_hold=False)


def test_garbage_bytes_do_not_kill_the_reader(free_port, wait_until) -> None:
    c = Commander(MavlinkParams(url=f"udpin:127.0.0.1:{free_port}"), time.monotonic)
    c.start()
    vehicle = mavutil.mavlink_connection(f"udpout:127.0.0.1:{free_port}", source_system=1, source_component=1)
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as junk:
            for payload in (b"\x00" * 10, b"\xfd\xff" + bytes(range(200)), b"\xfe\x09garbage", bytes(300)):
                junk.sendto(payload, ("127.0.0.1", free_port))

        def vehicle_heartbeat() -> None:
            vehicle.mav.heartbeat_send(2, 3, 0x80 | 1, 4, 4)
            c.tick()
            time.sleep(0.02)

        assert wait_until(lambda: c.link_ok() and c.state().guided and c.state().armed, 5.0, vehicle_heartbeat)
        assert c.parse_errors > 0
    finally:
        vehicle.close()
        c.close(final_hold=False)


def test_signed_link(sim_factory, wait_until, tmp_path) -> None:
    key = bytes(range(32))
    key_file = tmp_path / "signing.key"
    key_file.write_text(key.hex() + "\n")
    assert load_signing_key(key_file) == key
    sim = sim_factory(realtime=True, start_armed_guided=True, start_alt_m=1.5, signing_key=key, allow_unsigned=False)
    good = Commander(MavlinkParams(url=sim.peer_url, signing_key_file=str(key_file)), time.monotonic)
    good.start()
    try:
        assert wait_until(lambda: good.link_ok() and sim.setpoints_received >= 5, 5.0,
                          lambda: (good.submit(velocity(time.monotonic())), good.tick()))
    finally:
        good.close(final_hold=False)
    sim2 = sim_factory(realtime=True, start_armed_guided=True, start_alt_m=1.5, signing_key=key,
                       allow_unsigned=False)
    plain = Commander(MavlinkParams(url=sim2.peer_url), time.monotonic)
    plain.start()
    try:
        for _ in range(40):
            plain.submit(velocity(time.monotonic()))
            plain.tick()
            time.sleep(0.01)
        assert sim2.setpoints_received == 0 and sim2.peer_heartbeat is None  # unsigned traffic refused
    finally:
        plain.close(final_hold=False)


@pytest.mark.parametrize("content", [b"short", b"z" * 64, bytes(33)])
def test_bad_signing_key_names_the_file(tmp_path, content) -> None:
    path = tmp_path / "bad.key"
    path.write_bytes(content)
    with pytest.raises(ConfigError, match="bad.key"):
        load_signing_key(path)
    with pytest.raises(ConfigError, match="missing.key"):
        load_signing_key(tmp_path / "missing.key")


@pytest.mark.parametrize("url", ["udp:nohost", "http://x:1", "udpout:127.0.0.1:99999", "/dev/ttyX,fast"])
def test_bad_urls_raise_link_error(url) -> None:
    with pytest.raises(LinkError, match="mavlink url"):
        open_connection(url, 1, 191)


@pytest.mark.parametrize("url", ["udpout:999.1.1.1:14550", "tcp:no-such-host.invalid:5760"])
def test_outgoing_link_to_a_host_without_address_is_a_link_error(url) -> None:
    """pymavlink would accept these and swallow every failed send: the daemon would hold forever, unheard."""
    with pytest.raises(LinkError, match="has no address"):
        open_connection(url, 1, 191)


def test_outgoing_link_to_localhost_by_name_opens(free_port) -> None:
    conn = open_connection(f"udpout:localhost:{free_port}", 1, 191)
    try:
        conn.mav.heartbeat_send(18, 8, 0, 0, 0)
    finally:
        conn.close()


def test_missing_serial_device_is_a_link_error_naming_it() -> None:
    with pytest.raises(LinkError, match="ttyNOPE0"):
        open_connection("/dev/ttyNOPE0,57600", 1, 191)


def test_commander_rejects_nonpositive_rates() -> None:
    with pytest.raises(ConfigError, match="setpoint_rate_hz"):
        Commander(MavlinkParams(setpoint_rate_hz=0.0), time.monotonic)


def test_arm_and_takeoff_against_realtime_sim(sim_factory, wait_until) -> None:
    sim = sim_factory(realtime=True)
    c = Commander(MavlinkParams(url=sim.peer_url, sitl_arm_takeoff=True), time.monotonic)
    with pytest.raises(ConfigError):
        Commander(MavlinkParams(url=sim.peer_url), time.monotonic).arm_and_takeoff(1.0)
    c.start()
    try:
        assert c.wait_vehicle(5.0)
        c.arm_and_takeoff(1.0, climb_timeout_s=15.0)
        assert sim.armed and sim.mode == GUIDED
        assert sim.dynamics.state.pos_ned_m[2] < -0.85
        assert [cmd for cmd, _ in sim.commands if cmd != 511] == [176, 400, 22]
    finally:
        c.close(final_hold=False)


def test_tlog_replays_through_mavutil(lockstep, tmp_path) -> None:
    path = tmp_path / "out.tlog"
    loop = lockstep(tlog_path=path, start_armed_guided=True, start_alt_m=1.5)
    loop.run(0.5, velocity)
    loop.c.close(final_hold=False)
    log = mavutil.mavlink_connection(str(path))
    types: dict[str, int] = {}
    masks = set()
    while (msg := log.recv_match()) is not None:
        types[msg.get_type()] = types.get(msg.get_type(), 0) + 1
        if msg.get_type() == "SET_POSITION_TARGET_LOCAL_NED":
            masks.add(msg.type_mask)
    log.close()
    assert types.get("HEARTBEAT", 0) >= 2 and types.get("SET_POSITION_TARGET_LOCAL_NED", 0) >= 5
    assert masks == {MASK_VELOCITY} and types.get("COMMAND_LONG", 0) >= 2


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs Linux /dev/full (every write fails: disk full)")
def test_a_full_disk_stops_the_tlog_not_the_telemetry_or_the_setpoints(lockstep) -> None:
    loop = lockstep(tlog_path=Path("/dev/full"), start_armed_guided=True, start_alt_m=1.5)
    loop.run(3.0, velocity)  # tens of kB of records: the file buffer flushes, and fails, several times
    tlog = loop.c._tlog
    assert tlog is not None and tlog.failed
    sent_before = loop.c.sent_setpoints
    loop.run(1.0, velocity)
    assert loop.c.link_ok()  # the reader thread survived the failed writes
    assert loop.c.sent_setpoints > sent_before
    loop.c.close(final_hold=True)  # the final flush fails too, quietly


def test_a_stopped_attitude_stream_reads_as_no_attitude_while_heartbeats_go_on(lockstep) -> None:
    loop = lockstep(params=MavlinkParams(telemetry_stale_s=0.3), start_armed_guided=True, start_alt_m=1.5)
    loop.run(0.3, velocity)
    assert loop.c.state().has_attitude and loop.c.state().has_position
    from efn_pilot.mavlink_link import mavlink
    loop.sim.intervals_s[mavlink.MAVLINK_MSG_ID_ATTITUDE] = None  # the FC stops streaming ATTITUDE only
    loop.run(1.5, velocity)
    st = loop.c.state()
    assert loop.c.link_ok() and st.has_position  # heartbeats and position still arrive
    assert not st.has_attitude  # its last body rates must not be used for derotation any more
