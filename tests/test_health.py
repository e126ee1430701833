"""Health state: a pure function of elapsed times; an injected clock is stepped past every threshold."""
from __future__ import annotations

import math

import pytest

from efn_pilot.health import (MAV_STATE, FailsafeParams, Health, HealthInputs, HealthMonitor, Thresholds,
                              assess)
from efn_pilot.mavlink import MavlinkParams

FS = FailsafeParams(max_age_ms=200, startup_grace_s=2.0, fault_clear_frames=2)
TH = Thresholds.of(FS, MavlinkParams(vehicle_timeout_s=3.0, brake_after_s=1.0))


class ManualClock:
    def __init__(self, t: float = 50.0) -> None:
        self.t = t

    def __call__(self) -> float:
        return self.t


def fresh(**kw) -> HealthInputs:
    base = dict(uptime_s=10.0, frame_age_s=0.05, perception_age_s=0.08, link_age_s=0.5, since_healthy_s=0.0)
    base.update(kw)
    return HealthInputs(**base)


def test_mav_state_mapping() -> None:
    assert {h: h.mav_state for h in Health} == {Health.BOOT: 1, Health.ACTIVE: 4, Health.DEGRADED: 5,
                                                Health.CRITICAL: 6, Health.TERMINATION: 7}
    assert set(MAV_STATE) == set(Health)


def test_thresholds_come_from_one_place_each() -> None:
    assert TH == Thresholds(0.2, 2.0, 1.0, 3.0)


@pytest.mark.parametrize("kw, state, reason", [
    ({}, Health.ACTIVE, "ok"),
    ({"frame_age_s": 0.21, "perception_age_s": 0.21, "since_healthy_s": 0.1}, Health.DEGRADED, "frame age 210 ms"),
    ({"perception_age_s": 0.25, "since_healthy_s": 0.5}, Health.DEGRADED, "perception age 250 ms"),
    ({"perception_age_s": 0.25, "since_healthy_s": 1.01}, Health.CRITICAL, "perception age 250 ms"),
    ({"link_age_s": 3.1, "since_healthy_s": 0.2}, Health.DEGRADED, "link silent 3.1 s"),
    ({"link_age_s": math.inf, "since_healthy_s": 2.0}, Health.CRITICAL, "no vehicle link"),
    ({"fault": True, "since_healthy_s": 0.0}, Health.DEGRADED, "perception fault"),
    ({"shutting_down": True}, Health.TERMINATION, "shutting down"),
    ({"uptime_s": 1.9, "frame_age_s": math.inf, "perception_age_s": math.inf, "since_healthy_s": math.inf},
     Health.BOOT, "no camera frame"),
    ({"uptime_s": 2.9, "frame_age_s": math.inf, "perception_age_s": math.inf, "since_healthy_s": math.inf},
     Health.DEGRADED, "no perception"),
    ({"uptime_s": 3.1, "frame_age_s": math.inf, "perception_age_s": math.inf, "since_healthy_s": math.inf},
     Health.CRITICAL, "no camera frame"),
])
def test_assess_table(kw: dict, state: Health, reason: str) -> None:
    rep = assess(fresh(**kw), TH)
    assert rep.state is state
    assert reason in rep.reason_text


def test_brake_after_zero_never_brakes() -> None:
    th = Thresholds(0.2, 2.0, 0.0, 3.0)
    assert assess(fresh(perception_age_s=9.0, since_healthy_s=100.0), th).state is Health.DEGRADED


def test_monitor_steps_past_every_threshold() -> None:
    clock = ManualClock()
    mon = HealthMonitor(TH, clock, fault_clear_frames=2)
    states = []

    def at(dt: float, link_age_s: float = 0.1) -> Health:
        clock.t += dt
        s = mon.update(link_age_s).state
        states.append(s)
        return s

    assert at(0.0) is Health.BOOT  # nothing yet, inside the startup grace
    assert at(1.99) is Health.BOOT
    mon.frame(clock.t)
    mon.perception_ok(clock.t)
    assert at(0.05) is Health.ACTIVE
    assert at(0.14) is Health.ACTIVE  # perception 190 ms old: still fresh
    assert at(0.03) is Health.DEGRADED  # 220 ms: stale -> hold
    assert at(0.9) is Health.DEGRADED  # unhealthy 0.92 s since the last healthy instant
    assert at(0.1) is Health.CRITICAL  # past brake_after_s 1.0 -> BRAKE
    mon.frame(clock.t)
    mon.perception_ok(clock.t)
    assert at(0.01) is Health.ACTIVE  # recovers as soon as everything is fresh again
    mon.fault()  # NaN in the flow: faulted until fault_clear_frames good frames
    assert at(0.0) is Health.DEGRADED
    mon.frame(clock.t)
    mon.perception_ok(clock.t)
    assert at(0.0) is Health.DEGRADED  # one good frame is not enough
    mon.perception_ok(clock.t)
    assert at(0.0) is Health.ACTIVE
    assert at(0.0, link_age_s=3.01) is Health.DEGRADED  # vehicle silent past vehicle_timeout_s
    assert at(0.0, link_age_s=0.0) is Health.ACTIVE
    mon.shutting_down = True
    assert at(0.0) is Health.TERMINATION
