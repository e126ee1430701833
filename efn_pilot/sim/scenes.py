"""Seeded scenarios for the closed-loop trials: static obstacles, an unknown gap, and a thrown object to dodge.

Each scene is a list of textured primitives in world NED (m, origin on the floor below the start, x along
the room), a start pose, a goal, a success criterion and a time limit. Dimensions follow the paper's flying
space (11 x 4.5 x 3.65 m), its gap (antipodal width 0.5-0.85 m) and its throws (2.3-3.5 m/s from 2-3.5 m).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import cv2
import numpy as np

from ..model.textures import make_texture
from ..types import ConfigError
from .shapes import Box, Cylinder, Plane, Primitive, Sphere

GRAVITY_M_S2 = 9.81
SCENARIOS = ("static", "gap", "dodge")
ROOM_WIDTH_M = 4.5
ROOM_HEIGHT_M = 3.65


@dataclass
class Projectile:
    """A thrown object: its primitive, state in world NED (m, m/s), held still until launch_s (scene time)."""

    prim_index: int
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    launch_s: float
    gravity: bool = True


@dataclass
class Scene:
    """A scenario instance. success is one of "reach_goal", "pass_plane", "survive"."""

    name: str
    seed: int
    primitives: list[Primitive]
    textures: list[np.ndarray]
    start_ned_m: np.ndarray
    start_yaw_rad: float
    goal_ned_m: np.ndarray
    time_limit_s: float
    success: str
    projectiles: list[Projectile] = field(default_factory=list)
    gap_plane: Optional[int] = None
    pass_x_m: Optional[float] = None  # "pass_plane": success once the vehicle is this far along x
    straight_path_m: Optional[float] = None  # collision-free straight reference path length for PLI
    info: dict = field(default_factory=dict)

    @property
    def obstacle_ids(self) -> list[int]:
        return [i for i, p in enumerate(self.primitives) if p.obstacle]


def _room(rng: np.random.Generator, tex: Callable[[], int], x0: float, x1: float) -> list[Primitive]:
    """Floor, ceiling, two side walls and two end walls of a room spanning x in [x0, x1]."""
    w2, h = ROOM_WIDTH_M / 2, ROOM_HEIGHT_M
    ex, ey, ez = np.eye(3)

    def shift() -> tuple[float, float]:
        return float(rng.uniform(0, 50)), float(rng.uniform(0, 50))

    dens = lambda: float(rng.uniform(60, 140))  # noqa: E731  texels per metre
    return [
        Plane(origin=np.zeros(3), u_axis=ex, v_axis=ey, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="floor"),
        Plane(origin=np.array([0, 0, -h]), u_axis=ex, v_axis=ey, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="ceiling"),
        Plane(origin=np.array([0, -w2, 0]), u_axis=ex, v_axis=ez, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="wall_left"),
        Plane(origin=np.array([0, w2, 0]), u_axis=ex, v_axis=ez, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="wall_right"),
        Plane(origin=np.array([x1, 0, 0]), u_axis=ey, v_axis=ez, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="wall_far"),
        Plane(origin=np.array([x0, 0, 0]), u_axis=ey, v_axis=ez, texture_id=tex(), texel_per_m=dens(), uv_shift_m=shift(), name="wall_back"),
    ]


class _Textures:
    """Seeded texture list built on demand; returns indices for primitives."""

    def __init__(self, rng: np.random.Generator, size: int) -> None:
        self.rng, self.size, self.items = rng, size, []

    def __call__(self) -> int:
        self.items.append(make_texture(self.rng, self.size))
        return len(self.items) - 1


def _static(rng: np.random.Generator, tex: _Textures, seed: int) -> Scene:
    """A long room with trees (cylinders) and boxes scattered between start and goal."""
    goal_x = 9.0
    prims = _room(rng, tex, -1.5, 11.0)
    placed: list[tuple[float, float, float]] = []  # (x, y, half-size)
    n = int(rng.integers(4, 8))
    tries = 0
    while len(placed) < n and tries < 500:
        tries += 1
        x = float(rng.uniform(2.5, 7.5))
        y = float(rng.uniform(-0.3, 0.3)) if not placed else float(rng.uniform(-1.7, 1.7))
        half = float(rng.uniform(0.08, 0.22)) if rng.random() < 0.5 else float(rng.uniform(0.2, 0.45))
        if any(np.hypot(x - px, y - py) < half + ph + 0.9 for px, py, ph in placed):
            continue  # keep at least 0.9 m between obstacles: a path for a 0.2 m vehicle always exists
        placed.append((x, y, half))
    for i, (x, y, half) in enumerate(placed):
        t = tex()
        if half < 0.22:
            prims.append(Cylinder(centre_xy=(x, y), radius_m=half, z_top_m=-ROOM_HEIGHT_M, z_bottom_m=0.0, texture_id=t,
                                  texel_per_m=float(rng.uniform(150, 300)), obstacle=True, name=f"tree{i}"))
        else:
            top = -float(rng.uniform(2.0, ROOM_HEIGHT_M))
            prims.append(Box(lo=np.array([x - half, y - half, top]), hi=np.array([x + half, y + half, 0.0]), texture_id=t,
                             texel_per_m=float(rng.uniform(80, 160)), obstacle=True, name=f"box{i}"))
    start = np.array([0.0, 0.0, -1.2])
    goal = np.array([goal_x, 0.0, -1.2])
    return Scene("static", seed, prims, tex.items, start, 0.0, goal, 40.0, "reach_goal",
                 straight_path_m=float(np.linalg.norm(goal - start)), info={"n_obstacles": len(placed)})


def gap_mask(rng: np.random.Generator, cell_m: float, shape: tuple[int, int], centre_uv_m: tuple[float, float],
             min_width_m: float = 0.5, max_width_m: float = 0.85) -> np.ndarray:
    """(Hm,Wm) bool wall mask (True = solid) with one random star-shaped hole of antipodal width in range."""
    n = 64
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    a, b, rot = max_width_m / 2, min_width_m / 2, rng.uniform(0, np.pi)
    base = 1.0 / np.sqrt((np.cos(ang - rot) / a) ** 2 + (np.sin(ang - rot) / b) ** 2)
    wobble = sum(rng.uniform(-0.08, 0.08) * np.cos(k * ang + rng.uniform(0, 2 * np.pi)) for k in (2, 3, 5))
    r = np.clip(base * (1 + wobble), b, a)
    cu, cv = centre_uv_m
    pts = np.stack([(cu + r * np.cos(ang)) / cell_m, (cv + r * np.sin(ang)) / cell_m], -1)
    hole = np.zeros(shape, np.uint8)
    cv2.fillPoly(hole, [np.round(pts).astype(np.int32)], 1)
    return hole == 0


def _gap(rng: np.random.Generator, tex: _Textures, seed: int) -> Scene:
    """A textured wall across the room with one unknown gap; a similar-texture wall farther behind."""
    wall_x = float(rng.uniform(2.2, 3.0))
    back_x = wall_x + float(rng.uniform(2.5, 3.5))
    prims = _room(rng, tex, -1.5, back_x)
    wall_tex = tex()
    prims[4].texture_id = wall_tex  # the far wall is the similar-textured background seen through the gap
    dens = float(rng.uniform(80, 140))
    prims[4].texel_per_m = dens * float(rng.uniform(0.9, 1.1))
    cell = 0.01
    u0, u1, v0, v1 = -ROOM_WIDTH_M / 2, ROOM_WIDTH_M / 2, -ROOM_HEIGHT_M, 0.0
    shape = (int(round((v1 - v0) / cell)), int(round((u1 - u0) / cell)))
    cy, cz = float(rng.uniform(-0.8, 0.8)), float(rng.uniform(-1.8, -1.2))
    mask = gap_mask(rng, cell, shape, (cy - u0, cz - v0))
    wall = Plane(origin=np.array([wall_x, 0.0, 0.0]), u_axis=np.array([0.0, 1, 0]), v_axis=np.array([0.0, 0, 1]),
                 extent_m=(u0, u1, v0, v1), mask=mask, texture_id=wall_tex, texel_per_m=dens,
                 uv_shift_m=(float(rng.uniform(0, 50)), float(rng.uniform(0, 50))), obstacle=True, name="gap_wall")
    prims.append(wall)
    start = np.array([0.0, 0.0, -1.5])
    centre = np.array([wall_x, cy, cz])
    goal = np.array([wall_x + 1.0, cy, cz])
    pass_x = wall_x + 0.3
    straight = float(np.linalg.norm(centre - start) + (pass_x - wall_x))  # the trial ends at the pass plane
    return Scene("gap", seed, prims, tex.items, start, 0.0, goal, 30.0, "pass_plane", gap_plane=len(prims) - 1,
                 pass_x_m=pass_x, straight_path_m=straight, info={"gap_centre_ned_m": centre.tolist(), "wall_x_m": wall_x})


def _dodge(rng: np.random.Generator, tex: _Textures, seed: int) -> Scene:
    """The vehicle hovers; a ball (or a small box) is thrown at it from 2-3.5 m at 2.3-3.5 m/s, ballistic."""
    prims = _room(rng, tex, -3.0, 6.0)
    start = np.array([0.0, 0.0, -1.5])
    dist = float(rng.uniform(2.0, 3.5))
    speed = float(rng.uniform(2.3, 3.5))
    az = float(rng.uniform(-0.35, 0.35))
    launch = start + np.array([dist * np.cos(az), dist * np.sin(az), float(rng.uniform(-0.3, 0.2))])
    flight_s = float(np.linalg.norm(start - launch)) / speed
    vel = (start - launch) / flight_s - 0.5 * np.array([0, 0, GRAVITY_M_S2]) * flight_s
    launch_s = 1.5
    t = tex()
    if rng.random() < 0.7:
        obj: Primitive = Sphere(radius_m=float(rng.uniform(0.1, 0.15)), texture_id=t, texel_per_m=float(rng.uniform(200, 400)),
                                obstacle=True, name="ball")
    else:
        s = float(rng.uniform(0.08, 0.12))
        obj = Box(lo=np.full(3, -s), hi=np.full(3, s), texture_id=t, texel_per_m=float(rng.uniform(200, 400)), obstacle=True, name="object")
    obj.offset_m = launch.copy()
    prims.append(obj)
    proj = Projectile(len(prims) - 1, launch.copy(), vel, launch_s)
    limit = launch_s + flight_s + 1.0
    return Scene("dodge", seed, prims, tex.items, start, 0.0, start.copy(), limit, "survive", projectiles=[proj],
                 info={"throw_speed_m_s": speed, "throw_distance_m": dist, "impact_s": launch_s + flight_s,
                       "launch_ned_m": launch.tolist(), "object": obj.name})


_BUILDERS = {"static": _static, "gap": _gap, "dodge": _dodge}


def make_scene(name: str, seed: int, texture_size: int = 256) -> Scene:
    """Scenario name in SCENARIOS + seed -> Scene (same seed, same scene)."""
    if name not in _BUILDERS:
        raise ConfigError(f"sim scenario {name!r}: allowed {', '.join(SCENARIOS)}")
    rng = np.random.default_rng([int(seed), SCENARIOS.index(name)])
    return _BUILDERS[name](rng, _Textures(rng, texture_size), int(seed))
