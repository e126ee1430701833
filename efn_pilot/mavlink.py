"""Commander: the daemon's one MAVLink link to an ArduPilot flight controller in GUIDED.

Out (main thread only, from tick()/submit()): companion HEARTBEAT 1 Hz (ONBOARD_CONTROLLER, our MAV_STATE),
SET_POSITION_TARGET_LOCAL_NED in BODY_NED at setpoint_rate_hz while the vehicle is armed + GUIDED and the command
is still valid, STATUSTEXT, COMMAND_LONG. In (one reader thread): HEARTBEAT, ATTITUDE, LOCAL_POSITION_NED,
COMMAND_ACK -> VehicleState stamped by the injected clock. Link loss = no vehicle heartbeat for vehicle_timeout_s:
sending stops, the connection stays open, and streams are re-requested when heartbeats return. With tlog_path,
every message sent and received is appended to a .tlog (replays through mavutil.mavlink_connection(path)).

type_mask values and their bit arithmetic: see efn_pilot.mavlink_link (MASK_*, type_mask_for).
"""
from __future__ import annotations

import dataclasses
import logging
import math
import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional

os.environ["MAVLINK20"] = "1"  # before pymavlink's mavutil is first imported (via mavlink_link): signing needs v2
from . import mavlink_link  # noqa: E402
from .mavlink_link import (MASK_ACCEL, MASK_ACCEL_YAW_RATE, MASK_VELOCITY, MASK_VELOCITY_ACCEL,  # noqa: F401,E402
                           MASK_VELOCITY_ACCEL_YAW_RATE, MASK_VELOCITY_YAW_RATE, VALID_MASKS, COPTER_MODE_GUIDED,
                           MavConnection, TlogWriter, apply_telemetry, mavlink, type_mask_for)
from .params_schema import param  # noqa: E402
from .types import Clock, Command, ConfigError, LinkError, VehicleState  # noqa: E402

COPTER_MODE_BRAKE = 17
COPTER_MODE_LAND = 9
INTERVAL_RETRY_S = 2.0  # re-request telemetry streams when none arrived this long after asking

log = logging.getLogger(__name__)


class CommandRejected(LinkError):
    """The vehicle refused (or never acknowledged) a COMMAND_LONG: names the command and the result."""


@dataclass(frozen=True)
class MavlinkParams:
    """Section "mavlink": how to reach the flight controller and how we talk to it."""

    url: str = param("udpout:127.0.0.1:14550", "udpin:HOST:PORT | udpout:HOST:PORT | tcp:HOST:PORT | "
                     "/dev/DEVICE,BAUD (udpin binds and answers peers it heard; udpout sends)")
    setpoint_rate_hz: float = param(20.0, "setpoint stream rate (ArduPilot needs >= 10 Hz for GUID_TIMEOUT)", "Hz",
                                    2.0, 100.0)
    fresh_max_rate_hz: float = param(60.0, "a new command goes out at once (no wait for the stream slot), at most "
                                     "this often; 0 = only at setpoint_rate_hz", "Hz", 0.0, 200.0)
    heartbeat_hz: float = param(1.0, "companion HEARTBEAT rate", "Hz", 0.2, 10.0)
    telemetry_rate_hz: float = param(20.0, "rate requested for ATTITUDE and LOCAL_POSITION_NED", "Hz", 1.0, 100.0)
    telemetry_stale_s: float = param(0.5, "an ATTITUDE / LOCAL_POSITION_NED older than this counts as absent: no "
                                     "derotation, no velocity-based logic (10 periods at 20 Hz)", "s", 0.05, 10.0)
    source_system: int = param(1, "our MAVLink system id (the vehicle's, for a companion computer)", "", 1, 255)
    source_component: int = param(191, "our component id (191 = MAV_COMP_ID_ONBOARD_COMPUTER)", "", 1, 255)
    target_system: int = param(1, "the flight controller's system id", "", 1, 255)
    target_component: int = param(1, "the flight controller's component id", "", 1, 255)
    vehicle_timeout_s: float = param(3.0, "no vehicle HEARTBEAT this long = link lost (stop sending)", "s", 0.5,
                                     30.0)
    signing_key_file: str = param("", "MAVLink2 signing key: 32 raw bytes or 64 hex chars; empty = unsigned")
    allow_unsigned_in: bool = param(False, "with signing: also accept unsigned incoming messages")
    sitl_arm_takeoff: bool = param(False, "allow the daemon to set GUIDED, arm and take off (SITL/sim only)")
    takeoff_alt_m: float = param(1.5, "takeoff altitude for sitl_arm_takeoff", "m", 0.3, 50.0)
    brake_after_s: float = param(2.0, "seconds of hold (failed health) before the pilot switches to BRAKE; 0 = "
                                 "never", "s", 0.0, 60.0)
    ack_timeout_s: float = param(3.0, "how long to wait for a COMMAND_ACK", "s", 0.1, 30.0)
    max_speed_m_s: float = param(10.0, "last-line envelope: a commanded velocity longer than this is scaled down to "
                                 "it, direction kept (the behaviours' own limits are lower; this catches a bug or a "
                                 "bad tune before it reaches the vehicle)", "m/s", 0.1, 50.0)
    max_accel_m_s2: float = param(30.0, "last-line envelope on the commanded acceleration vector (the dodge "
                                  "governor's A_max defaults to 19.62)", "m/s^2", 0.1, 100.0)
    max_yaw_rate_rad_s: float = param(6.0, "last-line envelope on the commanded yaw rate", "rad/s", 0.1, 20.0)


def _scaled_to(v: Optional[tuple[float, float, float]], limit: float) -> Optional[tuple[float, float, float]]:
    """v unchanged when its length is within limit, else v scaled to that length (same direction)."""
    if v is None:
        return None
    norm = math.sqrt(sum(float(x) * float(x) for x in v))
    if norm <= limit:
        return v
    k = limit / norm
    return (float(v[0]) * k, float(v[1]) * k, float(v[2]) * k)


def _vec3(v: Optional[tuple[float, float, float]]) -> tuple[float, float, float]:
    return (0.0, 0.0, 0.0) if v is None else (float(v[0]), float(v[1]), float(v[2]))


class Commander:
    """Telemetry in, setpoints out; see the module docstring. Not re-entrant: call tick()/submit() from one thread."""

    def __init__(self, params: MavlinkParams, clock: Clock, tlog_path: str | Path | None = None,
                 wall_clock: Callable[[], float] = time.time) -> None:
        for name in ("setpoint_rate_hz", "heartbeat_hz", "telemetry_rate_hz", "vehicle_timeout_s", "ack_timeout_s"):
            if not getattr(params, name) > 0:
                raise ConfigError(f"mavlink.{name} = {getattr(params, name)!r}: must be > 0")
        self.params = params
        self._clock = clock
        self._tlog_path = tlog_path
        self._wall_clock = wall_clock
        self._conn: Optional[MavConnection] = None
        self._tlog: Optional[TlogWriter] = None
        self._reader: Optional[threading.Thread] = None
        self._stop = threading.Event()
        self._state_lock = threading.Lock()
        self._send_lock = threading.Lock()
        self._ack_cv = threading.Condition()
        self._acks: dict[int, int] = {}
        self._vehicle_seen = threading.Event()
        self._state = VehicleState()
        self._last_vehicle_hb_s: Optional[float] = None
        self._last_telemetry_s: Optional[float] = None
        self._intervals_needed = False
        self._intervals_sent_s: Optional[float] = None
        self._was_link_ok = False
        self._health = 0  # MAV_STATE_UNINIT until set_health
        self._next_hb_s = -1.0e18
        self._next_sp_s = -1.0e18
        self._last_sp_sent_s = -1.0e18
        self._fresh = False  # a submitted command not yet sent: it may skip the stream slot (lower e2e latency)
        self._cmd: Optional[Command] = None
        self._cmd_expired_counted = False
        self.sent_setpoints = 0
        self.expired_drops = 0
        self.invalid_commands = 0
        self.clamped_commands = 0  # commands scaled into the envelope (max_speed_m_s, ...)
        self.parse_errors = 0
        self.link_losses = 0
        self.last_sent_mask: Optional[int] = None

    # ---------------------------------------------------------------- lifecycle
    def start(self) -> None:
        """Open the link (LinkError when it cannot be), start the reader thread, send the first heartbeat."""
        if self._conn is not None:
            return
        p = self.params
        key = mavlink_link.load_signing_key(p.signing_key_file) if p.signing_key_file else None
        tlog = TlogWriter(self._tlog_path, self._wall_clock) if self._tlog_path is not None else None
        try:
            conn = mavlink_link.open_connection(p.url, p.source_system, p.source_component)
        except LinkError:
            if tlog is not None:
                tlog.close()
            raise
        if key is not None:
            mavlink_link.setup_signing(conn, key, p.allow_unsigned_in)
        if tlog is not None:
            conn.mav.set_send_callback(tlog.write_msg)
        self._tlog = tlog
        self._conn = conn
        self._stop.clear()
        self._reader = threading.Thread(target=self._read_loop, name="efn-mavlink-reader", daemon=True)
        self._reader.start()
        self.tick()

    def close(self, final_hold: bool = True) -> None:
        """Optionally send one zero-velocity hold (only if armed + GUIDED + link ok), stop the reader, close."""
        if self._conn is None:
            return
        if final_hold and self._may_send_setpoints():
            now = self._clock()
            self._send_setpoint(Command.hold(now, 1.0, "final hold"))
        self._stop.set()
        if self._reader is not None:
            self._reader.join(timeout=2.0)
        try:
            self._conn.close()
        except OSError:
            pass
        self._conn = None
        if self._tlog is not None:
            self._tlog.close()

    # ---------------------------------------------------------------- state
    def state(self) -> VehicleState:
        """The latest telemetry; attitude / position older than telemetry_stale_s read as absent.

        Why: the state's timestamp is refreshed by every HEARTBEAT, so if only the ATTITUDE stream stopped, its last
        body rates would otherwise be subtracted from the flow (derotation) for the rest of the flight.
        """
        with self._state_lock:
            st = self._state
        now, stale_s = self._clock(), self.params.telemetry_stale_s
        if st.has_attitude and now - st.attitude_timestamp_s > stale_s:
            st = dataclasses.replace(st, has_attitude=False)
        if st.has_position and now - st.position_timestamp_s > stale_s:
            st = dataclasses.replace(st, has_position=False)
        return st

    def link_ok(self) -> bool:
        """True while the vehicle's last HEARTBEAT is younger than vehicle_timeout_s (by the injected clock)."""
        last = self._last_vehicle_hb_s
        return last is not None and self._clock() - last <= self.params.vehicle_timeout_s

    def link_age_s(self) -> float:
        """Seconds since the vehicle's last HEARTBEAT by the injected clock (inf before the first one)."""
        last = self._last_vehicle_hb_s
        return math.inf if last is None else max(self._clock() - last, 0.0)

    def wait_vehicle(self, timeout_s: float, poll: Optional[Callable[[], None]] = None) -> bool:
        """Block up to timeout_s wall seconds for a vehicle HEARTBEAT, ticking (and calling poll, e.g. a lockstep
        simulator's step) meanwhile; True when the link is up."""
        deadline = time.monotonic() + timeout_s
        while True:
            self.tick()
            if poll is not None:
                poll()
            if self._vehicle_seen.is_set() and self.link_ok():
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            (self._stop if self._vehicle_seen.is_set() else self._vehicle_seen).wait(min(0.02, left))

    # ---------------------------------------------------------------- out
    def set_health(self, mav_state: int) -> None:
        """MAV_STATE reported in our heartbeat (e.g. 3 STANDBY, 4 ACTIVE, 5 CRITICAL)."""
        self._health = int(mav_state)

    def submit(self, cmd: Command) -> None:
        """Make cmd the current setpoint (sent by tick()).

        Non-finite values (a NaN deadline included) or empty commands become a hold; a command outside the
        envelope (max_speed_m_s, max_accel_m_s2, max_yaw_rate_rad_s) is scaled into it, direction kept.
        """
        now = self._clock()
        if not cmd.is_finite() or (cmd.velocity_frd_m_s is None and cmd.accel_frd_m_s2 is None):
            self.invalid_commands += 1
            # a NaN deadline: the hold still goes out, for two setpoint periods (then the caller's next command)
            validity_s = (cmd.valid_until_s - now if math.isfinite(cmd.valid_until_s)
                          else 2.0 / self.params.setpoint_rate_hz)
            cmd = Command.hold(now, max(validity_s, 0.0), f"hold: invalid command ({cmd.reason})")
        cmd = self._within_envelope(cmd)
        if self._cmd is not None and not self._cmd_expired_counted and self._cmd.valid_until_s <= now:
            self.expired_drops += 1
        self._cmd = cmd
        self._fresh = True
        self._cmd_expired_counted = False
        if cmd.valid_until_s <= now:
            self.expired_drops += 1
            self._cmd_expired_counted = True

    def _within_envelope(self, cmd: Command) -> Command:
        """cmd with each vector no longer than its envelope limit and |yaw rate| within its own; counts changes."""
        p = self.params
        vel = _scaled_to(cmd.velocity_frd_m_s, p.max_speed_m_s)
        acc = _scaled_to(cmd.accel_frd_m_s2, p.max_accel_m_s2)
        yaw = cmd.yaw_rate_rad_s
        if yaw is not None and abs(yaw) > p.max_yaw_rate_rad_s:
            yaw = math.copysign(p.max_yaw_rate_rad_s, yaw)
        if vel == cmd.velocity_frd_m_s and acc == cmd.accel_frd_m_s2 and yaw == cmd.yaw_rate_rad_s:
            return cmd
        self.clamped_commands += 1
        if self.clamped_commands == 1 or self.clamped_commands % 100 == 0:
            log.warning("command %r outside the envelope (%.1f m/s, %.1f m/s^2, %.1f rad/s): scaled into it (%d so "
                        "far)", cmd.reason, p.max_speed_m_s, p.max_accel_m_s2, p.max_yaw_rate_rad_s,
                        self.clamped_commands)
        return dataclasses.replace(cmd, velocity_frd_m_s=vel, accel_frd_m_s2=acc, yaw_rate_rad_s=yaw)

    def tick(self) -> None:
        """Every loop iteration: heartbeat when due, stream requests after (re)connection, the setpoint when due."""
        if self._conn is None:
            return
        now = self._clock()
        p = self.params
        if now >= self._next_hb_s:
            self._send_heartbeat()
            period = 1.0 / p.heartbeat_hz
            self._next_hb_s = now + period if now - self._next_hb_s >= period else self._next_hb_s + period
        link = self.link_ok()
        if link and not self._was_link_ok:
            self._intervals_needed = True  # first contact or recovery: ask for the streams again
        if not link and self._was_link_ok:
            self.link_losses += 1
        self._was_link_ok = link
        if link and self._streams_needed(now):
            self._request_streams()
            self._intervals_sent_s = now
            self._intervals_needed = False
        fresh_due = (self._fresh and p.fresh_max_rate_hz > 0
                     and now - self._last_sp_sent_s >= 1.0 / p.fresh_max_rate_hz)
        if self._cmd is None or (now < self._next_sp_s and not fresh_due):
            return
        if self._cmd.valid_until_s <= now:
            if not self._cmd_expired_counted:
                self.expired_drops += 1
                self._cmd_expired_counted = True
            return
        if not self._may_send_setpoints():
            return
        self._send_setpoint(self._cmd)
        self._fresh = False
        self._last_sp_sent_s = now
        self._next_sp_s = now + 1.0 / p.setpoint_rate_hz  # keep-alive repeats count from the last send

    def statustext(self, text: str, severity: int = 6) -> None:
        """STATUSTEXT to the GCS (severity: 0 EMERGENCY .. 6 INFO .. 7 DEBUG); long text goes out in 50-char chunks."""
        data = text.encode("utf-8", "replace")[:50 * 8] or b" "
        chunks = [data[i:i + 50] for i in range(0, len(data), 50)]
        ident = (int(self._clock() * 1000) % 65535) + 1 if len(chunks) > 1 else 0
        for i, chunk in enumerate(chunks):
            self._send(lambda m, c=chunk, i=i: m.statustext_send(int(severity), c, ident, i))

    def set_mode(self, custom_mode: int, wait_ack: bool = False) -> bool:
        """MAV_CMD_DO_SET_MODE (176, p1=CUSTOM_MODE_ENABLED, p2=custom_mode); with wait_ack True iff accepted."""
        return self._command(mavlink.MAV_CMD_DO_SET_MODE, (1, custom_mode), wait_ack)

    def brake(self) -> None:
        """Switch the vehicle to BRAKE (17): it decelerates to a stop and holds position."""
        self.set_mode(COPTER_MODE_BRAKE, wait_ack=False)

    def arm_and_takeoff(self, alt_m: float, climb_timeout_s: float = 15.0,
                        poll: Optional[Callable[[], None]] = None) -> None:
        """SITL/sim only: GUIDED, arm, NAV_TAKEOFF to alt_m (each acknowledged), then wait up to climb_timeout_s
        wall seconds until 90 % of alt_m is reached (0 = do not wait); CommandRejected when refused or not reached."""
        if not self.params.sitl_arm_takeoff:
            raise ConfigError("arm_and_takeoff needs mavlink.sitl_arm_takeoff=true (SITL/simulator only)")
        if not self.link_ok():
            raise LinkError(f"arm_and_takeoff: no vehicle heartbeat on {self.params.url}")
        steps = [("set mode GUIDED", mavlink.MAV_CMD_DO_SET_MODE, (1, COPTER_MODE_GUIDED)),
                 ("arm", mavlink.MAV_CMD_COMPONENT_ARM_DISARM, (1,)),
                 ("takeoff", mavlink.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, float(alt_m)))]
        for name, cmd_id, args in steps:
            for attempt in range(3):  # ArduPilot refuses arming until its pre-arm checks pass: retry briefly
                if attempt:
                    self._idle(1.0, poll)
                if self._command(cmd_id, args, wait_ack=True, poll=poll):
                    break
            else:
                raise CommandRejected(f"arm_and_takeoff: vehicle refused '{name}' (MAV_CMD {cmd_id}): "
                                      f"{self._ack_text(cmd_id)}")
        if climb_timeout_s <= 0:
            return
        def climbed() -> bool:
            st = self.state()
            return st.has_position and -st.position_ned_m[2] >= 0.9 * alt_m

        if not self._idle(climb_timeout_s, poll, until=climbed):
            raise CommandRejected(f"arm_and_takeoff: altitude {alt_m} m not reached within {climb_timeout_s} s "
                              f"(at {-self.state().position_ned_m[2]:.2f} m)")

    # ---------------------------------------------------------------- internals
    def _idle(self, seconds: float, poll: Optional[Callable[[], None]],
              until: Optional[Callable[[], bool]] = None) -> bool:
        """Keep ticking (and polling) for up to `seconds` wall time; True as soon as until() holds."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if until is not None and until():
                return True
            self.tick()
            if poll is not None:
                poll()
            self._stop.wait(0.02)
        return until is not None and until()

    def _may_send_setpoints(self) -> bool:
        st = self.state()
        return self.link_ok() and st.armed and st.guided

    def _streams_needed(self, now: float) -> bool:
        if self._intervals_needed:
            return True
        stale = self._last_telemetry_s is None or now - self._last_telemetry_s > INTERVAL_RETRY_S
        return stale and (self._intervals_sent_s is None or now - self._intervals_sent_s >= INTERVAL_RETRY_S)

    def _send(self, fn: Callable[[Any], None]) -> None:
        conn = self._conn
        if conn is None:
            return
        with self._send_lock:
            try:
                fn(conn.mav)
            except OSError:
                pass  # a dead link shows up as missing heartbeats; never crash the main loop on a send

    def _send_heartbeat(self) -> None:
        self._send(lambda m: m.heartbeat_send(mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID,
                                              0, 0, self._health))

    def _request_streams(self) -> None:
        interval_us = int(round(1.0e6 / self.params.telemetry_rate_hz))
        for msg_id in (mavlink.MAVLINK_MSG_ID_ATTITUDE, mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED):
            self._command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, (msg_id, interval_us), wait_ack=False)

    def _send_setpoint(self, cmd: Command) -> None:
        mask = type_mask_for(cmd)
        vx, vy, vz = _vec3(cmd.velocity_frd_m_s)
        ax, ay, az = _vec3(cmd.accel_frd_m_s2)
        yaw_rate = float(cmd.yaw_rate_rad_s or 0.0)
        boot_ms = int(self._clock() * 1000) & 0xFFFFFFFF
        p = self.params
        self._send(lambda m: m.set_position_target_local_ned_send(
            boot_ms, p.target_system, p.target_component, mavlink.MAV_FRAME_BODY_NED, mask,
            0.0, 0.0, 0.0, vx, vy, vz, ax, ay, az, 0.0, yaw_rate))
        self.sent_setpoints += 1
        self.last_sent_mask = mask

    def _command(self, cmd_id: int, args: tuple[float, ...], wait_ack: bool,
                 poll: Optional[Callable[[], None]] = None) -> bool:
        params = [float(a) for a in args] + [0.0] * (7 - len(args))
        p = self.params
        with self._ack_cv:
            self._acks.pop(cmd_id, None)
        self._send(lambda m: m.command_long_send(p.target_system, p.target_component, cmd_id, 0, *params))
        if not wait_ack:
            return True
        deadline = time.monotonic() + p.ack_timeout_s
        while True:
            with self._ack_cv:
                if cmd_id in self._acks:
                    return self._acks[cmd_id] == mavlink.MAV_RESULT_ACCEPTED
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self.tick()  # keep our heartbeat going while we wait (tick never waits for an ack)
            if poll is not None:
                poll()
            with self._ack_cv:
                if cmd_id not in self._acks:
                    self._ack_cv.wait(min(left, 0.05))

    def _ack_text(self, cmd_id: int) -> str:
        with self._ack_cv:
            result = self._acks.get(cmd_id)
        if result is None:
            return f"no COMMAND_ACK within {self.params.ack_timeout_s} s"
        enum = mavlink.enums["MAV_RESULT"]
        return f"result {enum[result].name if result in enum else result}"

    # ---------------------------------------------------------------- reader thread
    def _read_loop(self) -> None:
        while not self._stop.is_set():
            conn = self._conn
            if conn is None:
                return
            try:
                msg = conn.recv_match(blocking=True, timeout=0.05)
            except Exception:  # garbage or a socket hiccup must never kill telemetry; count and go on
                self.parse_errors += 1
                self._stop.wait(0.005)  # a link that fails every read must not spin a core
                continue
            if msg is None:
                continue
            if msg.get_type() == "BAD_DATA":
                self.parse_errors += 1
                continue
            if self._tlog is not None:
                self._tlog.write_msg(msg)  # never raises: a failed write closes the tlog
            try:
                self._handle(msg)
            except Exception:  # a message with fields we cannot use must not end telemetry for the whole flight
                self.parse_errors += 1

    def _handle(self, msg: Any) -> None:
        p = self.params
        if msg.get_srcSystem() != p.target_system or msg.get_srcComponent() != p.target_component:
            return
        kind = msg.get_type()
        if kind == "COMMAND_ACK":
            with self._ack_cv:
                self._acks[int(msg.command)] = int(msg.result)
                self._ack_cv.notify_all()
            return
        now = self._clock()
        with self._state_lock:
            new = apply_telemetry(self._state, msg, now)
            if new is None:
                return
            self._state = new
        if kind == "HEARTBEAT":
            self._last_vehicle_hb_s = now
            self._vehicle_seen.set()
        else:
            self._last_telemetry_s = now
