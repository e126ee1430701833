"""Value types shared by every stage: frames, vehicle state, commands, and the stage protocols.

Frames: body frame is FRD (x forward, y right, z down); MAVLink local frame is NED. Camera frame is the
usual optical frame (x right, y down, z forward), so camera (x,y,z) = body (y,z,x) for a forward camera.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Callable, Optional, Protocol

if TYPE_CHECKING:
    from .flow import FlowField

import numpy as np

Clock = Callable[[], float]  # monotonic seconds; injected everywhere so tests and the simulator step time


class Mode(str, Enum):
    """Navigation mode, used directly as the CLI choice."""

    FREE_SPACE = "free_space"
    GAP = "gap"
    DODGE = "dodge"


@dataclass(frozen=True)
class Frame:
    """One camera frame: (H,W,3) u8 BGR image, monotonic capture time (s), sequence number."""

    image: np.ndarray
    timestamp_s: float
    seq: int
    meta: dict = field(default_factory=dict)


@dataclass(frozen=True)
class VehicleState:
    """Latest telemetry: attitude (rad), body rates FRD (rad/s), velocity NED (m/s), position NED (m).

    timestamp_s is the local monotonic time the newest message arrived; armed and mode from HEARTBEAT.
    attitude_timestamp_s / position_timestamp_s: when the newest ATTITUDE / LOCAL_POSITION_NED arrived (s, same
    clock), so a stream that stopped while heartbeats go on is seen as stale, not as the last rates forever.
    """

    timestamp_s: float = 0.0
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    yaw_rad: float = 0.0
    rates_frd_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    velocity_ned_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    position_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    armed: bool = False
    guided: bool = False
    custom_mode: int = -1
    has_attitude: bool = False
    has_position: bool = False
    attitude_timestamp_s: float = 0.0
    position_timestamp_s: float = 0.0


@dataclass(frozen=True)
class Command:
    """A setpoint in the body frame (FRD, heading-rotated like MAVLink BODY_NED).

    velocity_frd_m_s and/or accel_frd_m_s2 (None = not commanded), yaw_rate_rad_s optional.
    valid_until_s: monotonic deadline after which the Commander must not send it again.
    reason: short text for logs and STATUSTEXT (e.g. "dodge left", "hold: stale perception").
    """

    velocity_frd_m_s: Optional[tuple[float, float, float]]
    accel_frd_m_s2: Optional[tuple[float, float, float]]
    yaw_rate_rad_s: Optional[float]
    valid_until_s: float
    reason: str = ""
    is_hold: bool = False

    @staticmethod
    def hold(now_s: float, validity_s: float, reason: str) -> "Command":
        """Zero-velocity hold: the safe command whenever perception or the hot path fails."""
        return Command((0.0, 0.0, 0.0), None, 0.0, now_s + validity_s, reason, is_hold=True)

    def is_finite(self) -> bool:
        """Every commanded value and the deadline are finite (a NaN deadline would never expire)."""
        if not np.isfinite(self.valid_until_s):
            return False
        vals = list(self.velocity_frd_m_s or ()) + list(self.accel_frd_m_s2 or ())
        if self.yaw_rate_rad_s is not None:
            vals.append(self.yaw_rate_rad_s)
        return all(np.isfinite(v) for v in vals)


class Backend(Protocol):
    """Flow inference: (B,H,W,6) u8 [frame1 BGR, frame2 BGR] -> (flow (B,H,W,2) px, unc (B,H,W,2))."""

    name: str
    input_shape: tuple[int, int, int, int]  # (B,H,W,6); -1 where the backend accepts any size

    def infer(self, batch_u8: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...


class FrameSource(Protocol):
    """Camera-like source. read() returns the newest frame, or None when no new frame arrived yet.

    Raises SourceEnded at the end of a file, SourceError when the device failed for good.
    """

    def start(self) -> None: ...

    def read(self, timeout_s: float) -> Optional[Frame]: ...

    def stop(self) -> None: ...

    @property
    def dropped(self) -> int: ...


class EfnError(Exception):
    """Base of the typed errors the CLI turns into one-line messages and exit codes."""


class ConfigError(EfnError):
    """Invalid configuration: the message names the file, the key and the allowed range."""


class SourceEnded(EfnError):
    """A finite source (video file, image folder) reached its end."""


class SourceError(EfnError):
    """A frame source cannot be opened or failed for good."""


class ModelError(EfnError):
    """Model file missing, corrupt, or of the wrong shape."""


class BackendError(EfnError):
    """Inference failed at run time."""


class LinkError(EfnError):
    """The MAVLink connection could not be opened."""


class Perception(Protocol):
    """Two consecutive frames -> FlowField (flow px from prev to cur, uncertainty px, intrinsics).

    Implemented by the network path (chunker + backend), OpenCV DIS, and the simulator's ground truth.
    """

    name: str

    def perceive(self, prev: Frame, cur: Frame) -> "FlowField": ...


class Behaviour(Protocol):
    """FlowField + VehicleState + now -> Command. Pure apart from its own state machine; seeded."""

    def update(self, flow: "FlowField", state: VehicleState, now_s: float) -> Command: ...

    def reset(self) -> None: ...
