"""Latency-aware speed governor: caps forward speed online from the measured perception latency.

The cap is min(configured cap, safety_factor * V_max(tau_p)) with V_max from maxspeed.py and tau_p a
conservative running estimate (EWMA mean + k * EWMA absolute deviation, about the 90th percentile).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..params_schema import param
from .maxspeed import G_M_S2, VehicleLimits, detections_needed, max_safe_speed_m_s


@dataclass(frozen=True)
class GovernorParams:
    """Section "governor": the speed model's constants and the online latency estimate."""

    speed_cap_m_s: float = param(2.0, "configured forward speed cap, whatever the latency", "m/s", 0.0, 30.0)
    safety_factor: float = param(0.8, "fraction of the model's V_max actually allowed", "", 0.05, 1.0)
    detection_range_m: float = param(3.5, "Z: distance at which obstacles are first seen", "m", 0.1, 50.0)
    detection_rate: float = param(0.7, "per-frame detection rate DR of the perception", "", 0.01, 0.999)
    detection_rate_safe: float = param(0.99, "required cumulative detection rate DR_s", "", 0.5, 0.99999)
    a_max_m_s2: float = param(2.0 * G_M_S2, "A_max: maximum lateral acceleration", "m/s^2", 0.5, 100.0)
    inertia_kg_m2: float = param(2e-3, "I: moment of inertia about the roll/pitch axis", "kg m^2", 1e-6, 1.0)
    m_max_n_m: float = param(1.5, "M_max: maximum roll/pitch moment", "N m", 1e-3, 100.0)
    body_radius_m: float = param(0.105, "R_b: radius of the vehicle plus margin", "m", 0.01, 2.0)
    online: bool = param(True, "use the measured latency (False: latency_prior_s only)")
    latency_prior_s: float = param(0.05, "perception latency assumed before any measurement", "s", 0.0, 2.0)
    latency_alpha: float = param(0.1, "EWMA weight of each new latency sample", "", 0.001, 1.0)
    latency_dev_k: float = param(1.3, "estimate = mean + k * mean absolute deviation (1.3 ~ p90)", "", 0.0, 5.0)
    latency_max_s: float = param(2.0, "latency samples are clamped to this (never ignored)", "s", 0.01, 10.0)

    def limits(self) -> VehicleLimits:
        return VehicleLimits(self.a_max_m_s2, self.inertia_kg_m2, self.m_max_n_m, self.body_radius_m)


class LatencyGovernor:
    """Running latency estimate (s) -> forward speed cap (m/s)."""

    def __init__(self, params: GovernorParams | None = None) -> None:
        self.params = params or GovernorParams()
        self.reset()

    def reset(self) -> None:
        self._mean_s: float | None = None
        self._dev_s = 0.0
        self.samples = 0

    @property
    def detections_needed(self) -> int:
        """N frames for DR_s at the per-frame DR (the dodge confirmation window uses the same N)."""
        return detections_needed(self.params.detection_rate, self.params.detection_rate_safe)

    def observe(self, latency_s: float) -> None:
        """Feed one measured perception latency (capture -> behaviour, s); non-finite/negative samples ignored."""
        if not math.isfinite(latency_s) or latency_s < 0.0:
            return
        x = min(float(latency_s), self.params.latency_max_s)
        if self._mean_s is None:
            self._mean_s, self._dev_s = x, 0.0
        else:
            a = self.params.latency_alpha
            self._dev_s = (1 - a) * self._dev_s + a * abs(x - self._mean_s)
            self._mean_s = (1 - a) * self._mean_s + a * x
        self.samples += 1

    @property
    def latency_s(self) -> float:
        """Conservative latency estimate (s) used by the speed model."""
        if not self.params.online or self._mean_s is None:
            return self.params.latency_prior_s
        return self._mean_s + self.params.latency_dev_k * self._dev_s

    def v_max_m_s(self) -> float:
        """The model's V_max (m/s) at the current latency estimate."""
        p = self.params
        return max_safe_speed_m_s(p.detection_range_m, self.latency_s, p.detection_rate, p.detection_rate_safe,
                                  p.limits())

    def cap_m_s(self) -> float:
        """Forward speed cap (m/s): min(configured cap, safety_factor * V_max)."""
        return max(0.0, min(self.params.speed_cap_m_s, self.params.safety_factor * self.v_max_m_s()))
