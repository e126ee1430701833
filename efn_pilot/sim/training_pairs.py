"""Rendered 3D training pairs with true parallax (+ independently moving objects) for the training mix.

Why: FlyingChairs-style affine layers have no depth-dependent motion; a flying camera sees parallax, rotation
and looming. These pairs come from random textured scenes (a room plus boxes, trees and balls at 0.6-8 m) and
a small random camera motion, with exact flow and an occlusion mask from the ray caster.

generate_wide_baseline_pair renders the same kind of scene from two camera centres far apart in the image plane
(a stereo-like sideways or vertical step, static scene): depth-dependent motion of 5-100 px with wide occlusion
bands, the regime where real camera pairs moved 40-60 px and the network lost to DIS medium (the held-out
Middlebury stereo pairs, efn_pilot/model/heldout_stereo.py).
"""
from __future__ import annotations

from typing import Optional

import numpy as np

from ..model.generator import FlowPair
from ..model.textures import TextureBank, make_texture
from .renderer import CameraPose, Renderer, RenderOutput, rotation_ned_from_body
from .scenes import ROOM_HEIGHT_M
from .shapes import Box, Cylinder, Plane, Primitive, Sphere


def _random_scene(rng: np.random.Generator, n_tex: int) -> tuple[list[Primitive], list[tuple[int, np.ndarray]]]:
    """Room planes + random objects in front of a camera at the origin looking +x; returns (prims, movers)."""
    ex, ey, ez = np.eye(3)
    depth_far = float(rng.uniform(3.0, 10.0))
    half_w, height = float(rng.uniform(1.5, 4.0)), float(rng.uniform(2.5, ROOM_HEIGHT_M + 1.0))
    cam_h = float(rng.uniform(0.4, height - 0.3))
    tex = lambda: int(rng.integers(n_tex))  # noqa: E731
    dens = lambda: float(rng.uniform(40, 200))  # noqa: E731
    prims: list[Primitive] = [
        Plane(origin=np.array([0, 0, cam_h]), u_axis=ex, v_axis=ey, texture_id=tex(), texel_per_m=dens()),
        Plane(origin=np.array([0, 0, cam_h - height]), u_axis=ex, v_axis=ey, texture_id=tex(), texel_per_m=dens()),
        Plane(origin=np.array([0, -half_w, 0]), u_axis=ex, v_axis=ez, texture_id=tex(), texel_per_m=dens()),
        Plane(origin=np.array([0, half_w, 0]), u_axis=ex, v_axis=ez, texture_id=tex(), texel_per_m=dens()),
        Plane(origin=np.array([depth_far, 0, 0]), u_axis=ey, v_axis=ez, texture_id=tex(), texel_per_m=dens()),
    ]
    movers: list[tuple[int, np.ndarray]] = []
    for _ in range(int(rng.integers(2, 9))):
        x = float(rng.uniform(0.6, depth_far - 0.3))
        lateral = x * 0.9  # stay roughly inside the 90 deg view
        y, z = float(rng.uniform(-lateral, lateral)), float(rng.uniform(-0.7 * lateral, 0.7 * lateral))
        size = float(rng.uniform(0.05, 0.6)) * min(x, 3.0)
        kind = rng.integers(3)
        if kind == 0:
            prim: Primitive = Sphere(radius_m=size, texture_id=tex(), texel_per_m=dens() * 2)
            prim.offset_m = np.array([x, y, z])
        elif kind == 1:
            prim = Box(lo=np.array([x, y, z]) - size, hi=np.array([x, y, z]) + size * rng.uniform(0.5, 2.0, 3),
                       texture_id=tex(), texel_per_m=dens())
        else:
            prim = Cylinder(centre_xy=(x, y), radius_m=size * 0.5, z_top_m=cam_h - height, z_bottom_m=cam_h,
                            texture_id=tex(), texel_per_m=dens() * 2)
        prims.append(prim)
        if rng.random() < 0.35:  # independently moving object
            movers.append((len(prims) - 1, rng.normal(0, 0.04 * min(x, 3.0), 3)))
    return prims, movers


def _first_view(rng: np.random.Generator, height: int, width: int, bank: Optional[TextureBank],
                texture_size: int) -> tuple[list[Primitive], list[tuple[int, np.ndarray]], Renderer,
                                           tuple[float, float, float], RenderOutput]:
    """Textures, a random scene, a renderer of random FOV and the first view from a slightly tilted camera.

    Shared by both pair kinds (and drawn from rng in this order), so a seed gives them the same first frame.
    Returns (prims, movers, renderer, (roll, pitch, yaw) rad of the first camera, first render)."""
    if bank is not None:
        textures = [bank.draw() for _ in range(8)]
        size = min(t.shape[0] for t in textures)
        textures = [t[:size, :size] for t in textures]
    else:
        textures = [make_texture(rng, texture_size) for _ in range(6)]
    prims, movers = _random_scene(rng, len(textures))
    r = Renderer(width, height, float(rng.uniform(60, 110)), textures)
    roll, pitch, yaw = rng.normal(0, [0.05, 0.05, 0.1])
    first = r.render(prims, CameraPose.from_body((0.0, 0.0, 0.0), roll, pitch, yaw))
    return prims, movers, r, (roll, pitch, yaw), first


def generate_parallax_pair(rng: np.random.Generator, height: int, width: int,
                           bank: Optional[TextureBank] = None, texture_size: int = 128) -> FlowPair:
    """One rendered pair (H,W) u8 BGR x2 with exact flow (H,W,2) px and valid (H,W) bool (not occluded, in view)."""
    prims, movers, r, (roll, pitch, yaw), first = _first_view(rng, height, width, bank, texture_size)
    step_m = rng.normal(0, 0.06, 3) * np.array([2.0, 1.0, 0.7])  # forward motion dominates a flying camera
    d_rot = rng.normal(0, 0.012, 3)
    p2 = CameraPose.from_body(step_m, roll + d_rot[0], pitch + d_rot[1], yaw + d_rot[2])
    for k, vel in movers:
        prims[k].offset_m = prims[k].offset_m + vel
    second = r.render(prims, p2)
    flow, valid = r.flow(first, p2, second.offsets, second)
    return FlowPair(first.image, second.image, flow, valid)


WIDE_MAX_DISPARITY_PX = (5.0, 100.0)  # range of the nearest surface's image motion in a wide-baseline pair, px
WIDE_NEAR_PERCENTILE = 2.0  # the "nearest surface": this percentile of the first frame's depth, %


def generate_wide_baseline_pair(rng: np.random.Generator, height: int, width: int,
                                bank: Optional[TextureBank] = None, texture_size: int = 128) -> FlowPair:
    """One rendered pair whose camera steps 0.02-3 m sideways/vertically between frames; exact flow and valid.

    The step is sized from the first frame's depth so that the nearest surfaces (WIDE_NEAR_PERCENTILE of the depth
    map) move a uniform WIDE_MAX_DISPARITY_PX px: a fixed baseline would give a few px in a deep room and hundreds
    next to a close box. Its direction is uniform in the image plane (flips of the sampler do the rest), with a
    small forward component and a rotation of about 0.2 deg, as for a rectified stereo rig that is not perfect.
    Nothing moves on its own: only the camera does, so all motion is parallax.
    """
    prims, _, r, (roll, pitch, yaw), first = _first_view(rng, height, width, bank, texture_size)
    depth = first.depth_m[np.isfinite(first.depth_m)]
    near_m = float(np.percentile(depth, WIDE_NEAR_PERCENTILE)) if depth.size else 1.0
    disparity_px = float(rng.uniform(*WIDE_MAX_DISPARITY_PX))
    baseline_m = disparity_px * near_m / r.intrinsics.fx
    ang = float(rng.uniform(0.0, 2.0 * np.pi))
    # body FRD: y right, z down span the image plane of the forward camera
    step_body = np.array([rng.normal(0, 0.05), np.cos(ang), np.sin(ang)]) * baseline_m
    step_m = rotation_ned_from_body(roll, pitch, yaw) @ step_body  # in the camera's own axes: stays in its image plane
    d_rot = rng.normal(0, 0.003, 3)
    p2 = CameraPose.from_body(step_m, roll + d_rot[0], pitch + d_rot[1], yaw + d_rot[2])
    second = r.render(prims, p2)
    flow, valid = r.flow(first, p2, second.offsets, second)
    return FlowPair(first.image, second.image, flow, valid)
