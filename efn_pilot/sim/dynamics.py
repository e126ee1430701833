"""Point-mass quadrotor in NED that responds to GUIDED velocity/acceleration targets like a tuned ArduCopter.

Deliberately simple and pure: a control-latency delay line, a first-order velocity (or acceleration) response
with time constant tau, horizontal accel and tilt limits, a yaw-rate limit, and roll/pitch derived from the
acceleration (level when the acceleration is zero). With attitude_tau_s > 0 the horizontal acceleration a
velocity target asks for is reached through a first-order lag, like ArduCopter's attitude input shaping
(ATC_INPUT_TC): the lean angle, and so the camera, then turns at a finite rate instead of stepping.
Deterministic: the same targets and dt give the same trajectory. The ground is z = 0 (NED, down positive); the
vehicle cannot go below it.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

from ..params_schema import param

GRAVITY_M_S2 = 9.80665


@dataclass(frozen=True)
class QuadParams:
    """Response and limits of the simulated vehicle (defaults: a palm-sized quad on a stiff ArduCopter tune)."""

    tau_s: float = param(0.25, "first-order time constant of the velocity (and accel) response", "s", 0.01, 5.0)
    accel_max_m_s2: float = param(2.0 * GRAVITY_M_S2, "limit on |horizontal acceleration|", "m/s^2", 0.1, 50.0)
    accel_z_max_m_s2: float = param(8.0, "limit on |vertical acceleration|", "m/s^2", 0.1, 50.0)
    tilt_max_deg: float = param(45.0, "lean-angle limit; caps horizontal accel at g*tan(tilt)", "deg", 1.0, 80.0)
    latency_s: float = param(0.03, "control latency: a target takes effect this long after it is given", "s",
                             0.0, 1.0)
    attitude_tau_s: float = param(0.1, "time constant of the lean angle (and so the horizontal acceleration) "
                                  "following a velocity target's demand, like ArduCopter's ATC_INPUT_TC (Copter default "
                                  "0.15 s, freestyle tunes 0.04 s; 0.1 = a crisp small quad); 0 = at once, as every trial "
                                  "before session 17 flew: a braking step from 1 m/s then pitches the camera up to 20 deg "
                                  "in one 33 ms frame (image flow 30+ px at 240 px width), which no flight controller does, and "
                                  "the trials' flow error was 2-4x what it is at 0.1 on the same seeds "
                                  "(results/sim/inloop-probe-s17.json)",
                                  "s", 0.0, 1.0)
    yaw_rate_max_rad_s: float = param(3.5, "limit on |yaw rate|", "rad/s", 0.01, 20.0)
    yaw_p_per_s: float = param(4.0, "gain from yaw error to yaw rate for absolute yaw targets", "1/s", 0.1, 50.0)
    ground: bool = param(True, "clamp the vehicle at the ground plane z = 0 (NED)")


@dataclass(frozen=True)
class QuadTarget:
    """What the flight controller asks for, already in NED: velocity (m/s) and/or acceleration (m/s^2).

    velocity given -> tracked with tau, accel added as feed-forward; accel only -> accel tracked with tau;
    neither -> hover in place (zero velocity). yaw_rad (absolute) wins over yaw_rate_rad_s when given.
    """

    vel_ned_m_s: Optional[tuple[float, float, float]] = (0.0, 0.0, 0.0)
    accel_ned_m_s2: Optional[tuple[float, float, float]] = None
    yaw_rate_rad_s: float = 0.0
    yaw_rad: Optional[float] = None

    @staticmethod
    def hover() -> "QuadTarget":
        """Zero velocity, zero yaw rate: what GUIDED does after GUID_TIMEOUT and what BRAKE converges to."""
        return QuadTarget((0.0, 0.0, 0.0), None, 0.0, None)


@dataclass(frozen=True)
class QuadState:
    """Snapshot of the vehicle: (3,) float64 arrays in NED (m, m/s, m/s^2), Euler angles (rad), body rates FRD."""

    time_s: float
    pos_ned_m: np.ndarray
    vel_ned_m_s: np.ndarray
    accel_ned_m_s2: np.ndarray
    yaw_rad: float
    roll_rad: float
    pitch_rad: float
    rates_frd_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @property
    def on_ground(self) -> bool:
        """True when resting on the ground plane (z >= 0 NED)."""
        return bool(self.pos_ned_m[2] >= 0.0)


def wrap_pi(angle_rad: float) -> float:
    """Angle -> (-pi, pi]."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))


def attitude_from_accel(accel_ned_m_s2: np.ndarray, yaw_rad: float) -> tuple[float, float]:
    """(3,) NED accel + heading -> (roll, pitch) rad of a thrust vector that produces it; level when zero."""
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    a_fwd = cy * accel_ned_m_s2[0] + sy * accel_ned_m_s2[1]
    a_right = -sy * accel_ned_m_s2[0] + cy * accel_ned_m_s2[1]
    lift = max(GRAVITY_M_S2 - accel_ned_m_s2[2], 0.1)  # upward specific force needed
    pitch = math.atan2(-a_fwd, lift)  # nose down to accelerate forward
    roll = math.atan2(a_right * math.cos(pitch), lift)
    return roll, pitch


def euler_rates_to_body(roll: float, pitch: float, droll: float, dpitch: float, dyaw: float) -> np.ndarray:
    """Euler angle rates (rad/s) -> body rates p, q, r FRD (rad/s) (ZYX convention)."""
    sr, cr = math.sin(roll), math.cos(roll)
    sp, cp = math.sin(pitch), math.cos(pitch)
    return np.array([droll - dyaw * sp, dpitch * cr + dyaw * sr * cp, -dpitch * sr + dyaw * cr * cp])


class QuadDynamics:
    """Steps the point-mass model: `.step(dt_s, target)` advances time by dt_s; `.state` is a copy."""

    def __init__(self, params: QuadParams | None = None, pos_ned_m: Sequence[float] = (0.0, 0.0, 0.0),
                 yaw_rad: float = 0.0) -> None:
        self.params = params or QuadParams()
        self.reset(pos_ned_m, yaw_rad=yaw_rad)

    def reset(self, pos_ned_m: Sequence[float] = (0.0, 0.0, 0.0), vel_ned_m_s: Sequence[float] = (0.0, 0.0, 0.0),
              yaw_rad: float = 0.0) -> None:
        """Place the vehicle at rest (or at the given velocity), level, with an empty latency line."""
        self._t = 0.0
        self._pos = np.asarray(pos_ned_m, dtype=np.float64).copy()
        self._vel = np.asarray(vel_ned_m_s, dtype=np.float64).copy()
        self._acc = np.zeros(3)
        self._acc_state = np.zeros(3)  # lagged accel for accel-only targets
        self._yaw = float(yaw_rad)
        self._roll = 0.0
        self._pitch = 0.0
        self._rates = np.zeros(3)
        self._pending: deque[tuple[float, QuadTarget]] = deque()
        self._active = QuadTarget.hover()

    @property
    def state(self) -> QuadState:
        return QuadState(self._t, self._pos.copy(), self._vel.copy(), self._acc.copy(), self._yaw, self._roll,
                         self._pitch, self._rates.copy())

    @property
    def time_s(self) -> float:
        return self._t

    def _delayed_target(self, target: QuadTarget) -> QuadTarget:
        """Delay line: the target given now takes effect latency_s later."""
        self._pending.append((self._t + self.params.latency_s, target))
        while self._pending and self._pending[0][0] <= self._t + 1e-12:
            self._active = self._pending.popleft()[1]
        return self._active

    def _limit_accel(self, acc: np.ndarray) -> np.ndarray:
        """Clip horizontal |accel| to min(accel_max, g tan(tilt_max)) and vertical to accel_z_max."""
        p = self.params
        h_max = min(p.accel_max_m_s2, GRAVITY_M_S2 * math.tan(math.radians(p.tilt_max_deg)))
        h = float(np.hypot(acc[0], acc[1]))
        out = acc.copy()
        if h > h_max:
            out[:2] *= h_max / h
        out[2] = float(np.clip(out[2], -p.accel_z_max_m_s2, p.accel_z_max_m_s2))
        return out

    def step(self, dt_s: float, target: QuadTarget) -> QuadState:
        """Advance by dt_s (s) toward target (after the latency); returns the new state."""
        if dt_s <= 0.0:
            return self.state
        p = self.params
        tgt = self._delayed_target(target)
        decay = math.exp(-dt_s / p.tau_s)
        if tgt.vel_ned_m_s is not None or tgt.accel_ned_m_s2 is None:
            v_t = np.asarray(tgt.vel_ned_m_s if tgt.vel_ned_m_s is not None else (0.0, 0.0, 0.0), dtype=np.float64)
            ff = np.asarray(tgt.accel_ned_m_s2, dtype=np.float64) if tgt.accel_ned_m_s2 is not None else 0.0
            v_next = v_t + (self._vel - v_t) * decay  # exact first-order step, stable for any dt
            acc = (v_next - self._vel) / dt_s + ff
            if p.attitude_tau_s > 0.0:  # the lean angle lags: horizontal accel follows the (limited) demand
                acc = self._limit_accel(acc)  # a blend of two accels within the limits stays within them
                lag = math.exp(-dt_s / p.attitude_tau_s)
                acc[:2] = acc[:2] + (self._acc_state[:2] - acc[:2]) * lag
            self._acc_state = acc.copy()
        else:
            a_t = np.asarray(tgt.accel_ned_m_s2 if tgt.accel_ned_m_s2 is not None else (0.0, 0.0, 0.0),
                             dtype=np.float64)
            self._acc_state = a_t + (self._acc_state - a_t) * decay
            acc = self._acc_state.copy()
        acc = self._limit_accel(acc)
        self._vel = self._vel + acc * dt_s
        self._pos = self._pos + self._vel * dt_s
        if p.ground and self._pos[2] >= 0.0:
            self._pos[2] = 0.0
            if self._vel[2] > 0.0:
                self._vel[2] = 0.0
            if acc[2] > 0.0:
                acc[2] = 0.0
        self._acc = acc
        # yaw
        if tgt.yaw_rad is not None:
            yaw_rate = p.yaw_p_per_s * wrap_pi(tgt.yaw_rad - self._yaw)
        else:
            yaw_rate = tgt.yaw_rate_rad_s
        yaw_rate = float(np.clip(yaw_rate, -p.yaw_rate_max_rad_s, p.yaw_rate_max_rad_s))
        # attitude from accel; rates from attitude differences
        roll, pitch = attitude_from_accel(acc, self._yaw + yaw_rate * dt_s)
        self._rates = euler_rates_to_body(roll, pitch, (roll - self._roll) / dt_s, (pitch - self._pitch) / dt_s,
                                          yaw_rate)
        self._roll, self._pitch = roll, pitch
        self._yaw = wrap_pi(self._yaw + yaw_rate * dt_s)
        self._t += dt_s
        return self.state
