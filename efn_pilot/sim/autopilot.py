"""SimArduCopter: a MAVLink endpoint (pymavlink udpin) that behaves like ArduCopter 4.x in GUIDED, over QuadDynamics.

What it reproduces (reference.md sec. 6): SET_POSITION_TARGET_LOCAL_NED obeyed only in GUIDED, frames 1/7/8/9 only,
ignore bits per group (pos 0x007, vel 0x038, accel 0x1C0), any other frame or combination stops the vehicle;
BODY frames rotate by heading only; velocity/accel targets zeroed GUID_TIMEOUT after the last setpoint; DO_SET_MODE,
arm/disarm (disarm refused in flight unless p2=21196), NAV_TAKEOFF (GUIDED + armed only), SET_MESSAGE_INTERVAL, each
with COMMAND_ACK; HEARTBEAT 1 Hz and ATTITUDE / LOCAL_POSITION_NED at the requested rates by the injected clock.
Lockstep: the simulator calls pump() + step(dt_s) with its own clock. Realtime: start_realtime() runs both on a thread.
"""
from __future__ import annotations

import math
import socket
import threading
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from .. import mavlink_link
from ..mavlink_link import mavlink
from ..types import Clock, LinkError
from .dynamics import QuadDynamics, QuadTarget

GUIDED, BRAKE, LAND, LOITER, STABILIZE, ALT_HOLD, POSHOLD, RTL = 4, 17, 9, 5, 0, 2, 16, 6
KNOWN_MODES = {STABILIZE: "STABILIZE", ALT_HOLD: "ALT_HOLD", GUIDED: "GUIDED", LOITER: "LOITER", RTL: "RTL",
               LAND: "LAND", POSHOLD: "POSHOLD", BRAKE: "BRAKE"}
FORCE_DISARM_MAGIC = 21196
ACCEPTED_FRAMES = (mavlink.MAV_FRAME_LOCAL_NED, mavlink.MAV_FRAME_LOCAL_OFFSET_NED, mavlink.MAV_FRAME_BODY_NED,
                   mavlink.MAV_FRAME_BODY_OFFSET_NED)
POS_P_PER_S = 1.0  # position error -> velocity gain for position targets and position holds
MAX_SPEED_XY_M_S, MAX_CLIMB_M_S, MAX_DESCENT_M_S, LAND_SPEED_M_S = 5.0, 2.5, 1.5, 0.5


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that was free a moment ago (bind port 0, read it, close)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass(frozen=True)
class AcceptedSetpoint:
    """A SET_POSITION_TARGET_LOCAL_NED the vehicle obeyed: receive time (s, sim clock), mask, frame, raw values."""

    time_s: float
    type_mask: int
    frame: int
    kind: str  # "vel", "accel", "velaccel", "pos", "posvelaccel"
    pos_m: tuple[float, float, float]
    vel_m_s: tuple[float, float, float]
    accel_m_s2: tuple[float, float, float]
    yaw_rad: float
    yaw_rate_rad_s: float
    vel_ned_m_s: Optional[tuple[float, float, float]]  # after heading rotation (None when ignored)
    accel_ned_m_s2: Optional[tuple[float, float, float]]


@dataclass(frozen=True)
class PeerHeartbeat:
    """A HEARTBEAT heard from the companion/GCS side: time (s, sim clock), ids, MAV_TYPE, MAV_AUTOPILOT, MAV_STATE."""

    time_s: float
    sysid: int
    compid: int
    mav_type: int
    autopilot: int
    system_status: int


@dataclass(frozen=True)
class GuidedTarget:
    """Current GUIDED target in NED: position (m), velocity (m/s), accel (m/s^2) each optional, yaw / yaw rate."""

    pos_ned_m: Optional[tuple[float, float, float]] = None
    vel_ned_m_s: Optional[tuple[float, float, float]] = None
    accel_ned_m_s2: Optional[tuple[float, float, float]] = None
    yaw_rad: Optional[float] = None
    yaw_rate_rad_s: float = 0.0
    timed: bool = False  # velocity/accel target subject to GUID_TIMEOUT


def classify_mask(type_mask: int) -> Optional[str]:
    """ArduCopter's reading of a type_mask (a group is ignored when any of its bits is set); None = invalid."""
    pos = not (type_mask & 0x007)
    vel = not (type_mask & 0x038)
    acc = not (type_mask & 0x1C0)
    if type_mask & 0x200 and acc:
        return None  # force setpoints are not supported
    if pos and vel:
        return "posvelaccel"
    if vel:
        return "velaccel" if acc else "vel"
    if acc:
        return None if pos else "accel"
    return "pos" if pos else None


def _rot_heading(v: tuple[float, float, float], yaw_rad: float) -> tuple[float, float, float]:
    """Body (heading-rotated) x/y -> NED north/east; z unchanged."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


class SimArduCopter:
    """Simulated ArduCopter on a udpin socket; see the module docstring for what it models."""

    def __init__(self, url_bind: str, dynamics: QuadDynamics, clock: Clock, start_armed_guided: bool = False,
                 start_alt_m: float = 0.0, sysid: int = 1, compid: int = 1, guid_timeout_s: float = 3.0,
                 default_stream_hz: float = 0.0, heartbeat_hz: float = 1.0, signing_key: Optional[bytes] = None,
                 allow_unsigned: bool = True, auto_disarm_s: float = 10.0) -> None:
        if not url_bind.startswith("udpin:"):
            raise LinkError(f"SimArduCopter url {url_bind!r}: must be udpin:HOST:PORT")
        self.url_bind = url_bind
        self.dynamics = dynamics
        self._clock = clock
        self.sysid, self.compid = sysid, compid
        self.guid_timeout_s = guid_timeout_s
        self.heartbeat_hz = heartbeat_hz
        self.auto_disarm_s = auto_disarm_s
        self._conn = mavlink_link.open_connection(url_bind, sysid, compid)
        if signing_key is not None:
            mavlink_link.setup_signing(self._conn, signing_key, allow_unsigned)
        self._lock = threading.RLock()
        self._t0 = clock()
        self.mode = GUIDED if start_armed_guided else STABILIZE
        self.armed = bool(start_armed_guided)
        if start_alt_m > 0:
            st = dynamics.state
            dynamics.reset((st.pos_ned_m[0], st.pos_ned_m[1], -float(start_alt_m)), yaw_rad=st.yaw_rad)
        self._flying = start_alt_m > 0
        self._armed_at_s = self._t0
        self._target = self._hold_here()
        self._last_setpoint_s = -math.inf
        self._next_hb_s = -math.inf
        default_interval = 1.0 / default_stream_hz if default_stream_hz > 0 else None
        self.intervals_s: dict[int, Optional[float]] = {mavlink.MAVLINK_MSG_ID_ATTITUDE: default_interval,
                                                        mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED: default_interval}
        self._next_due_s: dict[int, float] = {k: -math.inf for k in self.intervals_s}
        self.setpoints_received = 0  # every SET_POSITION_TARGET_LOCAL_NED that arrived, in any mode
        self.accepted: list[AcceptedSetpoint] = []
        self.rejected: list[str] = []
        self.commands: list[tuple[int, tuple[float, ...]]] = []
        self.statustexts: list[tuple[int, str]] = []  # (severity, text) received
        self.peer_heartbeat: Optional[PeerHeartbeat] = None  # newest HEARTBEAT from a companion / GCS
        self.guid_timeouts = 0
        self.bad_packets = 0
        self.telemetry_sent = 0
        self._thread: Optional[threading.Thread] = None
        self._stop = threading.Event()
        self._closed = False

    # ---------------------------------------------------------------- public
    @property
    def last_setpoint(self) -> Optional[AcceptedSetpoint]:
        with self._lock:
            return self.accepted[-1] if self.accepted else None

    @property
    def target(self) -> GuidedTarget:
        """The GUIDED target in force now (NED)."""
        with self._lock:
            return self._target

    @property
    def peer_url(self) -> str:
        """The "udpout:HOST:PORT" a Commander uses to reach this endpoint."""
        return "udpout:" + self.url_bind[len("udpin:"):]

    @property
    def time_s(self) -> float:
        """Seconds since this endpoint started, by its clock (ArduPilot's time_boot)."""
        return self._clock() - self._t0

    def pump(self, timeout_s: float = 0.0) -> int:
        """Handle every message waiting (blocking up to timeout_s for the first); returns how many were handled."""
        if self._closed:
            return 0
        n = 0
        msg = self._recv(blocking=timeout_s > 0, timeout_s=timeout_s)
        while msg is not None:
            n += 1
            self._handle(msg)
            msg = self._recv(blocking=False, timeout_s=0.0)
        return n

    def step(self, dt_s: float) -> None:
        """Advance dynamics by dt_s under the current mode/target, then send telemetry that is due by the clock."""
        if self._closed:
            return
        now = self._clock()
        with self._lock:
            self._apply_timeouts(now)
            self.dynamics.step(dt_s, self._quad_target())
            self._update_flight_state(now)
        self._send_due(now)

    def start_realtime(self, rate_hz: float = 100.0) -> None:
        """Run pump()+step() on a thread at rate_hz using the clock (give time.monotonic for realtime)."""
        if self._thread is not None:
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._realtime_loop, args=(rate_hz,), name="sim-arducopter",
                                        daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop the realtime thread (if any) and close the socket: the port is free again afterwards."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None
        self.close()

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            try:
                self._conn.close()
            except OSError:
                pass

    # ---------------------------------------------------------------- loop
    def _realtime_loop(self, rate_hz: float) -> None:
        period = 1.0 / rate_hz
        last = self._clock()
        while not self._stop.is_set():
            self.pump(timeout_s=period / 2)
            now = self._clock()
            dt = now - last
            if dt >= period:
                last = now
                self.step(min(dt, 0.1))
            else:
                self._stop.wait(max(period - dt, 0.0) / 2)

    def _recv(self, blocking: bool, timeout_s: float) -> Any:
        while True:
            try:
                msg = self._conn.recv_match(blocking=blocking, timeout=timeout_s if blocking else None)
            except Exception:  # noqa: BLE001 - a bad packet must not stop the vehicle's loop
                self.bad_packets += 1
                return None
            if msg is None or msg.get_type() != "BAD_DATA":
                return msg
            self.bad_packets += 1

    # ---------------------------------------------------------------- incoming
    def _handle(self, msg: Any) -> None:
        kind = msg.get_type()
        if kind == "COMMAND_LONG" and msg.target_system in (0, self.sysid):
            self._on_command(msg)
        elif kind == "SET_POSITION_TARGET_LOCAL_NED" and msg.target_system == self.sysid:
            self._on_setpoint(msg)
        elif kind == "HEARTBEAT":
            self.peer_heartbeat = PeerHeartbeat(self._clock(), msg.get_srcSystem(), msg.get_srcComponent(),
                                                int(msg.type), int(msg.autopilot), int(msg.system_status))
        elif kind == "STATUSTEXT":
            text = msg.text if isinstance(msg.text, str) else bytes(msg.text).decode("utf-8", "replace")
            self.statustexts.append((int(msg.severity), text.rstrip("\x00")))

    def _ack(self, command: int, result: int) -> None:
        self._send(lambda m: m.command_ack_send(command, result))

    def _on_command(self, msg: Any) -> None:
        cmd = int(msg.command)
        params = (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6, msg.param7)
        now = self._clock()
        with self._lock:
            self.commands.append((cmd, tuple(float(p) for p in params)))
            result = self._execute(cmd, params, now)
        self._ack(cmd, result)

    def _execute(self, cmd: int, p: tuple[float, ...], now: float) -> int:
        ok, failed = mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_FAILED
        if cmd == mavlink.MAV_CMD_DO_SET_MODE:
            mode = int(p[1])
            if not int(p[0]) & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED or mode not in KNOWN_MODES:
                return failed
            self._set_mode(mode)
            return ok
        if cmd == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            if p[0] >= 0.5:
                if not self.armed:
                    if self.mode in (LAND, RTL, BRAKE):
                        return failed
                    self.armed, self._armed_at_s = True, now
                return ok
            if self._flying and int(p[1]) != FORCE_DISARM_MAGIC:
                return failed  # ArduCopter refuses to disarm in flight unless forced
            self.armed = False
            return ok
        if cmd == mavlink.MAV_CMD_NAV_TAKEOFF:
            alt = float(p[6])
            if self.mode != GUIDED or not self.armed or self._flying or alt <= 0:
                return failed
            x, y, _ = self.dynamics.state.pos_ned_m
            self._target = GuidedTarget(pos_ned_m=(float(x), float(y), -alt))
            self._flying = True
            return ok
        if cmd == mavlink.MAV_CMD_NAV_LAND:
            self._set_mode(LAND)
            return ok
        if cmd == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            msg_id, interval_us = int(p[0]), float(p[1])
            if msg_id not in self.intervals_s:
                return mavlink.MAV_RESULT_UNSUPPORTED
            self.intervals_s[msg_id] = None if interval_us < 0 else (0.25 if interval_us == 0 else interval_us / 1e6)
            self._next_due_s[msg_id] = now
            return ok
        return mavlink.MAV_RESULT_UNSUPPORTED

    def _set_mode(self, mode: int) -> None:
        self.mode = mode
        self._target = self._hold_here()  # entering GUIDED (or a hold mode) holds the current position

    def _hold_here(self) -> GuidedTarget:
        """Hold at the stopping point (position + velocity / P gain), so the stop does not overshoot and return."""
        st = self.dynamics.state
        stop = st.pos_ned_m + st.vel_ned_m_s / POS_P_PER_S
        return GuidedTarget(pos_ned_m=tuple(float(v) for v in stop))  # type: ignore[arg-type]

    def _stop_vehicle(self, reason: str) -> None:
        self.rejected.append(reason)
        self._target = self._hold_here()

    def _on_setpoint(self, msg: Any) -> None:
        now = self._clock()
        with self._lock:
            self.setpoints_received += 1
            if self.mode != GUIDED:
                return  # silently ignored outside GUIDED, exactly like ArduCopter (no ACK)
            frame, mask = int(msg.coordinate_frame), int(msg.type_mask)
            if frame not in ACCEPTED_FRAMES:
                self._stop_vehicle(f"frame {frame} not accepted (mask {mask})")
                return
            kind = classify_mask(mask)
            if kind is None:
                if mask & 0x200 and not mask & 0x1C0:
                    self.rejected.append(f"force set mask {mask} ignored")
                    return
                self._stop_vehicle(f"invalid type_mask {mask} (frame {frame})")
                return
            st = self.dynamics.state
            yaw = st.yaw_rad
            body = frame in (mavlink.MAV_FRAME_BODY_NED, mavlink.MAV_FRAME_BODY_OFFSET_NED)
            pos_raw = (float(msg.x), float(msg.y), float(msg.z))
            vel_raw = (float(msg.vx), float(msg.vy), float(msg.vz))
            acc_raw = (float(msg.afx), float(msg.afy), float(msg.afz))
            pos = vel = acc = None
            if "pos" in kind:
                pos = _rot_heading(pos_raw, yaw) if body else pos_raw
                if frame != mavlink.MAV_FRAME_LOCAL_NED:
                    pos = tuple(float(a + b) for a, b in zip(pos, st.pos_ned_m))
            if "vel" in kind:
                vel = _rot_heading(vel_raw, yaw) if body else vel_raw
            if "acc" in kind and not mask & 0x1C0:
                acc = _rot_heading(acc_raw, yaw) if body else acc_raw
            yaw_abs = None if mask & 0x400 else float(msg.yaw) + (yaw if frame == mavlink.MAV_FRAME_BODY_OFFSET_NED
                                                                  else 0.0)
            yaw_rate = 0.0 if mask & 0x800 else float(msg.yaw_rate)
            self._target = GuidedTarget(pos, vel, acc, yaw_abs, yaw_rate, timed=pos is None)
            self._last_setpoint_s = now
            self.accepted.append(AcceptedSetpoint(now, mask, frame, kind, pos_raw, vel_raw, acc_raw, float(msg.yaw),
                                                  float(msg.yaw_rate), vel, acc))
            if len(self.accepted) > 200_000:
                del self.accepted[:100_000]

    # ---------------------------------------------------------------- vehicle logic
    def _apply_timeouts(self, now: float) -> None:
        if self.mode == GUIDED and self._target.timed and now - self._last_setpoint_s > self.guid_timeout_s:
            self._target = GuidedTarget(vel_ned_m_s=(0.0, 0.0, 0.0), yaw_rate_rad_s=0.0, timed=False)
            self.guid_timeouts += 1
        if self.armed and not self._flying and now - self._armed_at_s > self.auto_disarm_s:
            self.armed = False  # ArduCopter auto-disarms on the ground when no takeoff follows

    def _quad_target(self) -> QuadTarget:
        st = self.dynamics.state
        if not self.armed:
            return QuadTarget(None, (0.0, 0.0, 9.81), 0.0)  # motors off: fall (the ground stops it)
        if not self._flying:
            return QuadTarget.hover()
        if self.mode == LAND:
            return QuadTarget((0.0, 0.0, LAND_SPEED_M_S), None, 0.0)
        if self.mode == BRAKE:
            return QuadTarget.hover()
        tgt = self._target if self.mode == GUIDED else GuidedTarget(pos_ned_m=self._target.pos_ned_m)
        if tgt.pos_ned_m is not None:
            err = np.asarray(tgt.pos_ned_m) - st.pos_ned_m
            vel = POS_P_PER_S * err + (np.asarray(tgt.vel_ned_m_s) if tgt.vel_ned_m_s is not None else 0.0)
            h = float(np.hypot(vel[0], vel[1]))
            if h > MAX_SPEED_XY_M_S:
                vel[:2] *= MAX_SPEED_XY_M_S / h
            vel[2] = float(np.clip(vel[2], -MAX_CLIMB_M_S, MAX_DESCENT_M_S))
            return QuadTarget(tuple(vel), tgt.accel_ned_m_s2, tgt.yaw_rate_rad_s, tgt.yaw_rad)  # type: ignore
        return QuadTarget(tgt.vel_ned_m_s, tgt.accel_ned_m_s2, tgt.yaw_rate_rad_s, tgt.yaw_rad)

    def _update_flight_state(self, now: float) -> None:
        st = self.dynamics.state
        if self._flying and st.on_ground and (self.mode == LAND or not self.armed):
            self._flying = False
            if self.mode == LAND:
                self.armed = False  # landed: ArduCopter disarms
        elif not self._flying and self.armed and st.pos_ned_m[2] < -0.05:
            self._flying = True

    # ---------------------------------------------------------------- outgoing
    def _send(self, fn: Any) -> None:
        if self._closed:
            return
        try:
            fn(self._conn.mav)
        except OSError:
            pass

    def _send_due(self, now: float) -> None:
        boot_ms = int(max(now - self._t0, 0.0) * 1000) & 0xFFFFFFFF
        if now >= self._next_hb_s:
            self._next_hb_s = now + 1.0 / self.heartbeat_hz
            self._send_heartbeat()
        st = self.dynamics.state
        for msg_id, interval in self.intervals_s.items():
            if interval is None or now < self._next_due_s[msg_id]:
                continue
            due = self._next_due_s[msg_id] + interval
            self._next_due_s[msg_id] = due if due > now - interval else now + interval
            self.telemetry_sent += 1
            if msg_id == mavlink.MAVLINK_MSG_ID_ATTITUDE:
                p, q, r = (float(v) for v in st.rates_frd_rad_s)
                self._send(lambda m: m.attitude_send(boot_ms, st.roll_rad, st.pitch_rad, st.yaw_rad, p, q, r))
            else:
                x, y, z = (float(v) for v in st.pos_ned_m)
                vx, vy, vz = (float(v) for v in st.vel_ned_m_s)
                self._send(lambda m: m.local_position_ned_send(boot_ms, x, y, z, vx, vy, vz))

    def _send_heartbeat(self) -> None:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED
        if self.mode == GUIDED:
            base |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
        if self.armed:
            base |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
        status = mavlink.MAV_STATE_ACTIVE if self.armed else mavlink.MAV_STATE_STANDBY
        self._send(lambda m: m.heartbeat_send(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, base,
                                              self.mode, status))
