"""Maximum safe speed vs perception latency and detection rate (paper sec. IV-E, after Falanga et al. 2019).

V_max = Z / (N*tau_p + tau_A + sqrt(2*R_b/A_max)), N = ceil(log(1-DR_s)/log(1-DR)),
tau_A = 2*sqrt(I*atan(A_max/g)/M_max) (bang-bang attitude change to the tilt that gives A_max).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G_M_S2 = 9.81


@dataclass(frozen=True)
class VehicleLimits:
    """Airframe constants of the speed model (reference sec. 7 defaults reproduce the paper's 9 vs 16 m/s)."""

    a_max_m_s2: float = 2.0 * G_M_S2
    inertia_kg_m2: float = 2e-3
    m_max_n_m: float = 1.5
    body_radius_m: float = 0.105


def detections_needed(dr: float, dr_safe: float) -> int:
    """Frames N so that 1-(1-DR)^N >= DR_s: N = ceil(log(1-DR_s)/log(1-DR)), at least 1."""
    dr = min(max(float(dr), 1e-6), 1.0 - 1e-9)
    dr_safe = min(max(float(dr_safe), 0.0), 1.0 - 1e-12)
    if dr_safe <= dr:
        return 1
    n = math.log(1.0 - dr_safe) / math.log(1.0 - dr)
    return max(1, math.ceil(n - 1e-9))


def actuation_time_s(limits: VehicleLimits) -> float:
    """tau_A = 2*sqrt(I*atan(A_max/g)/M_max) s: time to rotate to the tilt giving A_max laterally."""
    return 2.0 * math.sqrt(limits.inertia_kg_m2 * math.atan(limits.a_max_m_s2 / G_M_S2) / limits.m_max_n_m)


def max_safe_speed_m_s(z_m: float, tau_p_s: float, dr: float, dr_safe: float = 0.99,
                       limits: VehicleLimits = VehicleLimits()) -> float:
    """Z m, perception latency tau_p s, per-frame DR -> the highest speed (m/s) that still allows a dodge."""
    n = detections_needed(dr, dr_safe)
    escape_s = math.sqrt(2.0 * limits.body_radius_m / limits.a_max_m_s2)
    total_s = n * max(float(tau_p_s), 0.0) + actuation_time_s(limits) + escape_s
    return float(z_m) / total_s


def speed_curve(z_m: float, dr: float, dr_safe: float, latencies_s: np.ndarray,
                limits: VehicleLimits = VehicleLimits()) -> np.ndarray:
    """(K,) latencies s -> (K,) V_max m/s."""
    return np.array([max_safe_speed_m_s(z_m, t, dr, dr_safe, limits) for t in np.asarray(latencies_s, float)])
