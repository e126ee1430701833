"""SimWorld: moves thrown objects, checks the vehicle sphere against every primitive, keeps trial metrics.

The vehicle itself is stepped by the simulated autopilot (GUIDED semantics + QuadDynamics); the world reads
its position after each step. Collision = the vehicle sphere (radius, m) touches any primitive; clearance is
measured to obstacles only (not floor, walls or ceiling). Times are scene seconds since the world began.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from ..types import Clock
from .scenes import GRAVITY_M_S2, Scene


@dataclass(frozen=True)
class WorldMetrics:
    """Per-trial outcome: success, collision (and with what), path length (m), PLI, min clearance (m), time (s)."""

    success: bool
    collided: bool
    collided_with: str
    path_length_m: float
    path_length_increase: Optional[float]
    min_clearance_m: float
    elapsed_s: float
    timed_out: bool

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


class SimWorld:
    """scene + dynamics (anything with .state.pos_ned_m) + clock (scene time) -> done/success/metrics."""

    def __init__(self, scene: Scene, dynamics: Any, clock: Clock, vehicle_radius_m: float = 0.1) -> None:
        self.scene = scene
        self.dynamics = dynamics
        self.clock = clock
        self.vehicle_radius_m = float(vehicle_radius_m)
        self._t0 = clock()
        self._last_pos = self._vehicle_pos()
        self.path_length_m = 0.0
        self.min_clearance_m = float("inf")
        self.collided = False
        self.collided_with = ""
        self.success = False
        self.timed_out = False
        self._check()

    @property
    def elapsed_s(self) -> float:
        return self.clock() - self._t0

    @property
    def done(self) -> bool:
        return self.collided or self.success or self.timed_out

    def _vehicle_pos(self) -> np.ndarray:
        return np.asarray(self.dynamics.state.pos_ned_m, float)

    def step(self, dt_s: float) -> None:
        """Advance thrown objects by dt_s (s) and evaluate the vehicle at its current position."""
        t = self.elapsed_s
        for proj in self.scene.projectiles:
            if t <= proj.launch_s:
                continue
            flight = min(dt_s, t - proj.launch_s)
            g = np.array([0.0, 0.0, GRAVITY_M_S2]) if proj.gravity else np.zeros(3)
            proj.position_m = proj.position_m + proj.velocity_m_s * flight + 0.5 * g * flight ** 2
            proj.velocity_m_s = proj.velocity_m_s + g * flight
            prim = self.scene.primitives[proj.prim_index]
            floor_z = -float(getattr(prim, "radius_m", 0.1))
            if proj.position_m[2] > floor_z:  # landed: rests on the floor
                proj.position_m[2] = floor_z
                proj.velocity_m_s = np.zeros(3)
            prim.offset_m = proj.position_m.copy()
        pos = self._vehicle_pos()
        self.path_length_m += float(np.linalg.norm(pos - self._last_pos))
        self._last_pos = pos
        self._check()

    def _check(self) -> None:
        if self.done:
            return
        pos = self._vehicle_pos()
        for prim in self.scene.primitives:
            d = prim.distance(pos - prim.offset_m) - self.vehicle_radius_m
            if prim.obstacle:
                self.min_clearance_m = min(self.min_clearance_m, d)
            if d < 0.0:
                self.collided, self.collided_with = True, prim.name
                return
        sc = self.scene
        if sc.success == "reach_goal":
            self.success = bool(pos[0] >= sc.goal_ned_m[0])
        elif sc.success == "pass_plane":
            self.success = bool(sc.pass_x_m is not None and pos[0] >= sc.pass_x_m)
        if not self.success and self.elapsed_s >= sc.time_limit_s:
            if sc.success == "survive":
                self.success = True
            else:
                self.timed_out = True

    def obstacle_prims(self) -> list[int]:
        """Indices of the primitives whose pixels form the true detection mask for this scenario."""
        sc = self.scene
        if sc.name == "dodge":
            return [p.prim_index for p in sc.projectiles if self.elapsed_s > p.launch_s]
        return sc.obstacle_ids

    def metrics(self) -> WorldMetrics:
        sc = self.scene
        pli = None
        if sc.straight_path_m and self.success:
            pli = self.path_length_m / sc.straight_path_m - 1.0
        return WorldMetrics(self.success, self.collided, self.collided_with, self.path_length_m, pli,
                            self.min_clearance_m, self.elapsed_s, self.timed_out)
