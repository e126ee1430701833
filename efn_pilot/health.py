"""Daemon health as a pure function of elapsed times, mapped to the MAV_STATE our heartbeat reports.

BOOT (startup grace) -> ACTIVE (setpoints from the behaviour) -> DEGRADED (hold: zero velocity) -> CRITICAL
(still not healthy brake_after_s after the last healthy moment: BRAKE) ; TERMINATION while shutting down.
Every failsafe timeout is defined once: frame/perception age and startup grace in FailsafeParams, the link timeout
(mavlink.vehicle_timeout_s) and the brake delay (mavlink.brake_after_s) in MavlinkParams, gathered in Thresholds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any
from enum import Enum

from .params_schema import param
from .types import Clock


@dataclass(frozen=True)
class FailsafeParams:
    """Failsafe thresholds: each timeout lives here and nowhere else."""

    max_age_ms: float = param(200.0, "oldest perception (capture -> setpoint) the behaviour may act on; older "
                              "or no new frame for this long -> hold", "ms", 20, 2000)
    startup_grace_s: float = param(5.0, "BOOT state after start: hold without alarm while camera, model and link "
                                   "come up", "s", 0, 120)
    hold_validity_s: float = param(0.3, "validity of each hold setpoint (re-issued every loop while unhealthy)",
                                   "s", 0.05, 3)
    fault_clear_frames: int = param(3, "consecutive good frames that clear a perception/NaN fault", "frames",
                                    1, 100)


@dataclass(frozen=True)
class Thresholds:
    """The elapsed-time limits assess() compares against, in s (brake_after_s 0 = never brake)."""

    max_age_s: float
    startup_grace_s: float
    brake_after_s: float
    link_timeout_s: float

    @staticmethod
    def of(failsafe: FailsafeParams, mavlink: Any) -> "Thresholds":
        """From the failsafe section and the mavlink section (vehicle_timeout_s, brake_after_s)."""
        return Thresholds(failsafe.max_age_ms / 1000.0, failsafe.startup_grace_s, float(mavlink.brake_after_s),
                          float(mavlink.vehicle_timeout_s))


class Health(str, Enum):
    """Daemon health; the value is the name logged and sent in STATUSTEXT."""

    BOOT = "BOOT"
    ACTIVE = "ACTIVE"
    DEGRADED = "DEGRADED"
    CRITICAL = "CRITICAL"
    TERMINATION = "TERMINATION"

    @property
    def mav_state(self) -> int:
        """MAV_STATE for our companion heartbeat."""
        return MAV_STATE[self]


MAV_STATE: dict[Health, int] = {
    Health.BOOT: 1,  # MAV_STATE_BOOT
    Health.ACTIVE: 4,  # MAV_STATE_ACTIVE
    Health.DEGRADED: 5,  # MAV_STATE_CRITICAL: holding, recoverable
    Health.CRITICAL: 6,  # MAV_STATE_EMERGENCY: braked
    Health.TERMINATION: 7,  # MAV_STATE_POWEROFF: shutting down
}


@dataclass(frozen=True)
class HealthInputs:
    """Elapsed times (s) at one instant; math.inf where the event never happened."""

    uptime_s: float
    frame_age_s: float  # since the newest frame was captured
    perception_age_s: float  # capture time of the frame behind the newest flow -> now
    link_age_s: float  # since the last message from the vehicle
    since_healthy_s: float  # since the last instant all of the above were fresh (inf: never)
    fault: bool = False  # perception raised, or NaN in flow/command, and not yet cleared
    shutting_down: bool = False


@dataclass(frozen=True)
class HealthReport:
    """A health state with the reasons that made it (empty when ACTIVE)."""

    state: Health
    reasons: tuple[str, ...] = ()

    @property
    def reason_text(self) -> str:
        return ", ".join(self.reasons) if self.reasons else "ok"


def problems(inp: HealthInputs, th: Thresholds) -> tuple[str, ...]:
    """Which freshness conditions fail right now (empty tuple = healthy)."""
    max_age_s, link_timeout_s = th.max_age_s, th.link_timeout_s
    out = []
    if inp.frame_age_s > max_age_s:
        out.append("no camera frame" if math.isinf(inp.frame_age_s) else f"frame age {inp.frame_age_s * 1e3:.0f} ms")
    if inp.perception_age_s > max_age_s:
        out.append("no perception" if math.isinf(inp.perception_age_s)
                   else f"perception age {inp.perception_age_s * 1e3:.0f} ms")
    if inp.link_age_s > link_timeout_s:
        out.append("no vehicle link" if math.isinf(inp.link_age_s) else f"link silent {inp.link_age_s:.1f} s")
    if inp.fault:
        out.append("perception fault")
    return tuple(out)


def assess(inp: HealthInputs, th: Thresholds) -> HealthReport:
    """Pure rule: elapsed times -> health state (see module docstring)."""
    if inp.shutting_down:
        return HealthReport(Health.TERMINATION, ("shutting down",))
    bad = problems(inp, th)
    if not bad:
        return HealthReport(Health.ACTIVE)
    never_healthy = math.isinf(inp.since_healthy_s)
    if never_healthy and inp.uptime_s <= th.startup_grace_s:
        return HealthReport(Health.BOOT, bad)
    unhealthy_for_s = inp.uptime_s - th.startup_grace_s if never_healthy else inp.since_healthy_s
    if th.brake_after_s > 0 and unhealthy_for_s > th.brake_after_s:
        return HealthReport(Health.CRITICAL, bad)
    return HealthReport(Health.DEGRADED, bad)


class HealthMonitor:
    """Tracks the event times behind HealthInputs and evaluates assess() on the injected clock."""

    def __init__(self, thresholds: Thresholds, clock: Clock, fault_clear_frames: int = 3) -> None:
        self.th, self.clock, self.fault_clear_frames = thresholds, clock, fault_clear_frames
        self.start_s = clock()
        self.last_frame_s = -math.inf  # capture time of the newest frame
        self.last_perception_frame_s = -math.inf  # capture time of the frame behind the newest good flow
        self.last_healthy_s = -math.inf
        self.fault_streak = 0  # > 0: faulted; counts down on good frames
        self.shutting_down = False
        self.report = HealthReport(Health.BOOT, ("starting",))

    def frame(self, capture_s: float) -> None:
        """A camera frame captured at capture_s (s, injected clock) arrived: the frame-age clock restarts."""
        self.last_frame_s = max(self.last_frame_s, capture_s)

    def perception_ok(self, capture_s: float) -> None:
        """Good flow and a finite command came from the frame captured at capture_s (s); a fault counts down."""
        self.last_perception_frame_s = max(self.last_perception_frame_s, capture_s)
        self.fault_streak = max(self.fault_streak - 1, 0)

    def fault(self) -> None:
        """Perception or behaviour failed: unhealthy until fault_clear_frames good frames in a row."""
        self.fault_streak = self.fault_clear_frames

    def inputs(self, link_age_s: float, now_s: float | None = None) -> HealthInputs:
        """The elapsed times (s) assess() judges at now_s (default: the clock), with the link's age given."""
        now = self.clock() if now_s is None else now_s
        return HealthInputs(uptime_s=now - self.start_s, frame_age_s=now - self.last_frame_s,
                            perception_age_s=now - self.last_perception_frame_s, link_age_s=link_age_s,
                            since_healthy_s=now - self.last_healthy_s, fault=self.fault_streak > 0,
                            shutting_down=self.shutting_down)

    def update(self, link_age_s: float, now_s: float | None = None) -> HealthReport:
        """Evaluate now; remembers the last healthy instant. Returns the current report."""
        now = self.clock() if now_s is None else now_s
        inp = self.inputs(link_age_s, now)
        if not problems(inp, self.th) and not inp.shutting_down:
            self.last_healthy_s = now
            inp = self.inputs(link_age_s, now)
        self.report = assess(inp, self.th)
        return self.report
