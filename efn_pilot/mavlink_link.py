"""MAVLink plumbing for the Commander (and the simulated autopilot): URL -> connection, signing keys, .tlog,
Command -> type_mask, telemetry message -> VehicleState.

type_mask (POSITION_TARGET_TYPEMASK; ArduCopter ignores a whole group when any of its bits is set):
  bits 0-2 pos 0x007, 3-5 vel 0x038, 6-8 accel 0x1C0, 9 force 0x200, 10 yaw 0x400, 11 yaw rate 0x800.
  velocity only          = pos|acc|yaw|yaw_rate = 0x007|0x1C0|0x400|0x800 = 3527 (0x0DC7)
  velocity + yaw rate    = pos|acc|yaw          = 0x007|0x1C0|0x400       = 1479 (0x05C7)
  acceleration only      = pos|vel|yaw|yaw_rate = 0x007|0x038|0x400|0x800 = 3135 (0x0C3F)
  acceleration + yaw rate= pos|vel|yaw          = 0x007|0x038|0x400       = 1087 (0x043F)
  velocity + accel ff    = pos|yaw|yaw_rate     = 0x007|0x400|0x800       = 3079 (0x0C07)
  velocity + accel + yaw rate = pos|yaw         = 0x007|0x400             = 1031 (0x0407)
All six are valid in ArduCopter 4.x (pos ignored; vel and/or accel used; yaw rate used when its bit is clear).

Importing this module selects MAVLink2 (MAVLINK20=1 before pymavlink's mavutil is imported; if something imported
mavutil earlier as MAVLink1, the dialect is re-selected), which signing needs.
"""
from __future__ import annotations

import logging
import os
import re
import socket
import struct
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, BinaryIO, Callable, Optional

os.environ["MAVLINK20"] = "1"  # must precede the mavutil import: it picks the v20 dialect at import time
from pymavlink import mavutil  # noqa: E402

if getattr(mavutil.mavlink, "WIRE_PROTOCOL_VERSION", "1.0") != "2.0":
    mavutil.set_dialect(mavutil.current_dialect or "ardupilotmega")

from .types import Command, ConfigError, LinkError, VehicleState  # noqa: E402

log = logging.getLogger(__name__)

mavlink = mavutil.mavlink  # the selected (v2, ardupilotmega) dialect module
MavConnection = Any  # pymavlink's mavfile subclasses carry no type information

MASK_POS_IGNORE = 0x007
MASK_VEL_IGNORE = 0x038
MASK_ACC_IGNORE = 0x1C0
MASK_FORCE_SET = 0x200
MASK_YAW_IGNORE = 0x400
MASK_YAW_RATE_IGNORE = 0x800
MASK_VELOCITY = 3527
MASK_VELOCITY_YAW_RATE = 1479
MASK_ACCEL = 3135
MASK_ACCEL_YAW_RATE = 1087
MASK_VELOCITY_ACCEL = 3079
MASK_VELOCITY_ACCEL_YAW_RATE = 1031
VALID_MASKS = frozenset({MASK_VELOCITY, MASK_VELOCITY_YAW_RATE, MASK_ACCEL, MASK_ACCEL_YAW_RATE,
                         MASK_VELOCITY_ACCEL, MASK_VELOCITY_ACCEL_YAW_RATE})

COPTER_MODE_GUIDED = 4

URL_FORMS = ("udpin:HOST:PORT", "udpout:HOST:PORT", "udp:HOST:PORT", "tcp:HOST:PORT", "tcpin:HOST:PORT",
             "/dev/DEVICE,BAUD", "COMn,BAUD")
_NET_RE = re.compile(r"^(udpin|udpout|udp|tcp|tcpin):([^:]+):(\d{1,5})$")


def _check_resolvable(url: str, host: str, port: int) -> None:
    """LinkError when the destination host of an outgoing link has no address.

    pymavlink keeps such a host unresolved and every send then fails inside it, so without this a typo in
    the address (udpout:192.168.1.300:14550) would leave the daemon holding forever, talking to no one.
    """
    try:
        socket.getaddrinfo(host, port)
    except (socket.gaierror, UnicodeError) as exc:
        raise LinkError(f"mavlink url {url!r}: host {host!r} has no address ({exc})") from exc


def open_connection(url: str, source_system: int, source_component: int) -> MavConnection:
    """URL (see URL_FORMS) -> an open pymavlink connection; LinkError naming the URL when it cannot be opened."""
    url = url.strip()
    baud = 115200
    net = _NET_RE.match(url)
    if net:
        port = int(net.group(3))
        if not 0 < port < 65536:
            raise LinkError(f"mavlink url {url!r}: port {port} outside 1..65535")
        if net.group(1) in ("udpout", "tcp"):
            _check_resolvable(url, net.group(2), port)
        device = url
    elif url.startswith("/") or url.upper().startswith("COM"):
        device, _, baud_s = url.partition(",")
        if baud_s:
            if not baud_s.isdigit():
                raise LinkError(f"mavlink url {url!r}: baud {baud_s!r} is not an integer")
            baud = int(baud_s)
    else:
        raise LinkError(f"mavlink url {url!r} not understood; allowed forms: {', '.join(URL_FORMS)}")
    try:
        conn = mavutil.mavlink_connection(device, baud=baud, source_system=source_system,
                                          source_component=source_component, autoreconnect=True)
    except ModuleNotFoundError as exc:
        raise LinkError(f"cannot open mavlink url {url!r}: serial links need pyserial ({exc})") from exc
    except (OSError, ValueError) as exc:
        raise LinkError(f"cannot open mavlink url {url!r}: {exc}") from exc
    except Exception as exc:  # pyserial raises its own SerialException (not an OSError subclass everywhere)
        raise LinkError(f"cannot open mavlink url {url!r}: {type(exc).__name__}: {exc}") from exc
    return conn


def load_signing_key(path: str | os.PathLike[str]) -> bytes:
    """Key file -> 32-byte MAVLink2 signing secret; the file holds 32 raw bytes or 64 hex characters."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ConfigError(f"mavlink.signing_key_file {str(p)!r}: cannot read ({exc.strerror})") from exc
    if len(raw) == 32:
        return raw
    text = raw.strip()
    if len(text) == 64:
        try:
            return bytes.fromhex(text.decode("ascii"))
        except (UnicodeDecodeError, ValueError):
            pass
    raise ConfigError(f"mavlink.signing_key_file {str(p)!r}: expected 32 raw bytes or 64 hex characters, "
                      f"got {len(raw)} bytes")


def setup_signing(conn: MavConnection, key: bytes, allow_unsigned: bool = False) -> None:
    """Sign everything we send with key; accept unsigned incoming traffic only when allow_unsigned."""
    callback: Optional[Callable[[Any, int], bool]] = (lambda _mav, _msgid: True) if allow_unsigned else None
    conn.setup_signing(key, sign_outgoing=True, allow_unsigned_callback=callback)


class TlogWriter:
    """Appends MAVLink messages in the .tlog format: 8-byte big-endian wall-clock usec + the raw message bytes."""

    def __init__(self, path: str | os.PathLike[str], wall_clock: Callable[[], float] = time.time) -> None:
        self.path = Path(path)
        self._wall_clock = wall_clock
        self._lock = threading.Lock()
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fh: Optional[BinaryIO] = open(self.path, "ab")
        except OSError as exc:
            raise ConfigError(f"tlog path {str(self.path)!r}: cannot open for writing ({exc.strerror})") from exc
        self.messages = 0
        self.failed = False  # True after a write error closed the file

    def write_msg(self, msg: Any, *_args: Any) -> None:
        """Send/receive callback: one message -> one record (silently skipped once closed).

        A failed write (full disk, removed card) closes the tlog with one error line and never raises: the tlog
        is a record of the flight, and the reader thread and the setpoint sends that call this must go on.
        """
        buf = msg.get_msgbuf()
        if not buf:
            return
        usec = int(self._wall_clock() * 1.0e6)
        with self._lock:
            if self._fh is None:
                return
            try:
                self._fh.write(struct.pack(">Q", usec) + bytes(buf))
            except (OSError, ValueError) as exc:
                log.error("tlog %s: write failed (%s); MAVLink recording stopped", self.path, exc)
                self.failed = True
                try:
                    self._fh.close()
                except OSError:
                    pass
                self._fh = None
                return
            self.messages += 1

    def close(self) -> None:
        """Flush and close; a failing final flush (full disk) is logged, not raised, at shutdown too."""
        with self._lock:
            if self._fh is not None:
                try:
                    self._fh.close()
                except OSError as exc:
                    log.error("tlog %s: final write failed (%s)", self.path, exc)
                    self.failed = True
                self._fh = None


def type_mask_for(cmd: Command) -> int:
    """Command -> SET_POSITION_TARGET_LOCAL_NED type_mask (one of VALID_MASKS); ValueError when nothing is set."""
    mask = MASK_POS_IGNORE | MASK_YAW_IGNORE
    if cmd.velocity_frd_m_s is None and cmd.accel_frd_m_s2 is None:
        raise ValueError("command has neither velocity nor acceleration")
    if cmd.velocity_frd_m_s is None:
        mask |= MASK_VEL_IGNORE
    if cmd.accel_frd_m_s2 is None:
        mask |= MASK_ACC_IGNORE
    if cmd.yaw_rate_rad_s is None:
        mask |= MASK_YAW_RATE_IGNORE
    assert mask in VALID_MASKS, mask
    return mask


def apply_telemetry(state: VehicleState, msg: Any, now_s: float) -> Optional[VehicleState]:
    """Vehicle HEARTBEAT / ATTITUDE / LOCAL_POSITION_NED -> the updated VehicleState stamped now_s; None otherwise."""
    kind = msg.get_type()
    if kind == "HEARTBEAT":
        if msg.autopilot == mavlink.MAV_AUTOPILOT_INVALID:
            return None  # another companion / GCS using this system id
        mode = int(msg.custom_mode)
        return replace(state, timestamp_s=now_s, armed=bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED),
                       custom_mode=mode, guided=mode == COPTER_MODE_GUIDED)
    if kind == "ATTITUDE":
        return replace(state, timestamp_s=now_s, roll_rad=float(msg.roll), pitch_rad=float(msg.pitch),
                       yaw_rad=float(msg.yaw), has_attitude=True, attitude_timestamp_s=now_s,
                       rates_frd_rad_s=(float(msg.rollspeed), float(msg.pitchspeed), float(msg.yawspeed)))
    if kind == "LOCAL_POSITION_NED":
        return replace(state, timestamp_s=now_s, has_position=True, position_timestamp_s=now_s,
                       position_ned_m=(float(msg.x), float(msg.y), float(msg.z)),
                       velocity_ned_m_s=(float(msg.vx), float(msg.vy), float(msg.vz)))
    return None
