"""MAVLink plumbing shared by the Commander and the simulated autopilot: URL -> connection, signing keys, .tlog.

Importing this module selects MAVLink2 (MAVLINK20=1 before pymavlink's mavutil is imported; if something imported
mavutil earlier as MAVLink1, the dialect is re-selected), which signing needs.
"""
from __future__ import annotations

import os
import re
import struct
import threading
import time
from pathlib import Path
from typing import Any, BinaryIO, Callable, Optional

os.environ["MAVLINK20"] = "1"  # must precede the mavutil import: it picks the v20 dialect at import time
from pymavlink import mavutil  # noqa: E402

if getattr(mavutil.mavlink, "WIRE_PROTOCOL_VERSION", "1.0") != "2.0":
    mavutil.set_dialect(mavutil.current_dialect or "ardupilotmega")

from .types import ConfigError, LinkError  # noqa: E402

mavlink = mavutil.mavlink  # the selected (v2, ardupilotmega) dialect module
MavConnection = Any  # pymavlink's mavfile subclasses carry no type information

URL_FORMS = ("udpin:HOST:PORT", "udpout:HOST:PORT", "udp:HOST:PORT", "tcp:HOST:PORT", "tcpin:HOST:PORT",
             "/dev/DEVICE,BAUD", "COMn,BAUD")
_NET_RE = re.compile(r"^(udpin|udpout|udp|tcp|tcpin):([^:]+):(\d{1,5})$")


def open_connection(url: str, source_system: int, source_component: int) -> MavConnection:
    """URL (see URL_FORMS) -> an open pymavlink connection; LinkError naming the URL when it cannot be opened."""
    url = url.strip()
    baud = 115200
    net = _NET_RE.match(url)
    if net:
        port = int(net.group(3))
        if not 0 < port < 65536:
            raise LinkError(f"mavlink url {url!r}: port {port} outside 1..65535")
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

    def write_msg(self, msg: Any, *_args: Any) -> None:
        """Send/receive callback: one message -> one record (silently skipped once closed)."""
        buf = msg.get_msgbuf()
        if not buf:
            return
        usec = int(self._wall_clock() * 1.0e6)
        with self._lock:
            if self._fh is None:
                return
            self._fh.write(struct.pack(">Q", usec) + bytes(buf))
            self.messages += 1

    def close(self) -> None:
        with self._lock:
            if self._fh is not None:
                self._fh.close()
                self._fh = None
