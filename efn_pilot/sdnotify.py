"""systemd sd_notify over NOTIFY_SOCKET with a plain datagram socket (no dependency): READY, WATCHDOG, STOPPING.

A no-op when NOTIFY_SOCKET is unset (not started by systemd). '@' names are abstract-namespace sockets.
WATCHDOG=1 is sent at most every half WATCHDOG_USEC (when systemd set it, and only to our own pid).
"""
from __future__ import annotations

import logging
import os
import socket
import time
from collections import deque
from typing import Callable, Mapping, Optional

log = logging.getLogger("efn_pilot.sdnotify")


def _socket_address(name: str) -> str | bytes:
    return "\0" + name[1:] if name.startswith("@") else name


class Notifier:
    """sd_notify client; every method is cheap and never raises (a broken notify socket must not stop flying)."""

    def __init__(self, env: Mapping[str, str] | None = None, clock: Callable[[], float] = time.monotonic) -> None:
        env = os.environ if env is None else env
        self.address: Optional[str | bytes] = None
        name = env.get("NOTIFY_SOCKET", "")
        if name:
            self.address = _socket_address(name)
        self.watchdog_period_s: Optional[float] = None
        usec, pid = env.get("WATCHDOG_USEC", ""), env.get("WATCHDOG_PID", "")
        if usec.isdigit() and int(usec) > 0 and (not pid or pid == str(os.getpid())):
            self.watchdog_period_s = int(usec) / 2e6
        self._clock = clock
        self._sock: Optional[socket.socket] = None
        self._ready_sent = False
        self._next_watchdog_s = -1.0
        self.sent: deque[str] = deque(maxlen=64)  # the last messages sent (bounded: soak runs)

    @property
    def enabled(self) -> bool:
        return self.address is not None

    def notify(self, text: str) -> bool:
        """Send one state string, e.g. 'READY=1'; False when disabled or the send failed."""
        if self.address is None:
            return False
        try:
            if self._sock is None:
                self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM | socket.SOCK_CLOEXEC)
            self._sock.sendto(text.encode(), self.address)
            self.sent.append(text)
            return True
        except OSError as exc:
            log.warning("sd_notify %r failed: %s", text, exc)
            return False

    def ready(self) -> None:
        """READY=1 once, after startup finished (first loop iteration)."""
        if not self._ready_sent:
            self._ready_sent = True
            self.notify("READY=1\nSTATUS=running")

    def watchdog(self) -> None:
        """WATCHDOG=1 when half the watchdog period has passed since the last one."""
        if self.watchdog_period_s is None:
            return
        now = self._clock()
        if now >= self._next_watchdog_s:
            self._next_watchdog_s = now + self.watchdog_period_s
            self.notify("WATCHDOG=1")

    def stopping(self) -> None:
        self.notify("STOPPING=1")

    def close(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None
