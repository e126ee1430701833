"""Ray-casting renderer (numpy + OpenCV): textured primitives -> image, exact depth and exact optical flow.

Why ray casting: every pixel knows the 3D surface point it sees, so the flow to the next frame is exact for
camera motion AND object motion (the point moves with its object and is projected into the next camera
pose), and occlusions come from comparing depths. Each primitive only casts the rays inside its projected
bounding box; textures are sampled bilinearly from a padded atlas with three mip levels against aliasing.
World frame NED (m); camera optical frame x right, y down, z forward, i.e. body (y, z, x) for a forward camera.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import cv2
import numpy as np

from ..flow import Intrinsics
from .shapes import NEAR_M, Primitive

R_BODY_FROM_CAM = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])  # cam (x,y,z) -> body FRD
MIP_LEVELS = 3
LIGHT_DIR = np.array([0.3, -0.4, -0.85]) / np.linalg.norm([0.3, -0.4, -0.85])  # towards the light, NED


def rotation_ned_from_body(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """ZYX Euler angles (rad) -> (3,3) rotation body FRD -> world NED."""
    cr, sr, cp, sp, cy, sy = np.cos(roll_rad), np.sin(roll_rad), np.cos(pitch_rad), np.sin(pitch_rad), np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([
        [cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy],
        [cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy],
        [-sp, sr * cp, cr * cp],
    ])


@dataclass(frozen=True)
class CameraPose:
    """Camera centre in world NED (m) and rotation camera optical frame -> world (3,3)."""

    position_m: np.ndarray
    r_world_cam: np.ndarray

    @staticmethod
    def from_body(position_ned_m: Sequence[float], roll_rad: float, pitch_rad: float, yaw_rad: float) -> "CameraPose":
        """A forward camera at the body origin."""
        r = rotation_ned_from_body(roll_rad, pitch_rad, yaw_rad) @ R_BODY_FROM_CAM
        return CameraPose(np.asarray(position_ned_m, float), r)


@dataclass
class RenderOutput:
    """image (H,W,3) u8 BGR; depth_m (H,W) float32 z-depth (inf = nothing); prim_id (H,W) int16 (-1 = none);
    points_m (H,W,3) float32 world surface points; pose; offsets (P,3) m of every primitive at render time."""

    image: np.ndarray
    depth_m: np.ndarray
    prim_id: np.ndarray
    points_m: np.ndarray
    pose: CameraPose
    offsets: np.ndarray


def build_atlas(textures: Sequence[np.ndarray], cols: int = 8,
                sky_bgr: tuple[int, int, int] = (200, 190, 180)) -> tuple[np.ndarray, np.ndarray, int]:
    """Square u8 textures (S,S,3) -> one atlas holding MIP_LEVELS grids of 1-px wrap-padded tiles, stacked.

    Returns (atlas, level_y0 (MIP_LEVELS,) row where each level's grid starts, S); the last 4x4 texels of
    the top-right corner hold the sky colour for rays that hit nothing.
    """
    size = int(textures[0].shape[0])
    rows = (len(textures) + cols - 1) // cols
    heights = [rows * ((size >> lv) + 2) for lv in range(MIP_LEVELS)]
    y0 = np.concatenate([[0], np.cumsum(heights)[:-1]]).astype(np.float32)
    atlas = np.zeros((int(sum(heights)), cols * (size + 2), 3), np.uint8)
    if atlas.shape[0] >= 32767:
        raise ValueError(f"{len(textures)} textures of {size} px do not fit one atlas; use fewer or smaller")
    for i, tex in enumerate(textures):
        if tex.shape[:2] != (size, size):
            raise ValueError(f"texture {i} is {tex.shape[:2]}, all must be {size}x{size}")
        t = tex
        r, c = divmod(i, cols)
        for lv in range(MIP_LEVELS):
            s = size >> lv
            top = int(y0[lv]) + r * (s + 2)
            atlas[top:top + s + 2, c * (s + 2):(c + 1) * (s + 2)] = cv2.copyMakeBorder(t, 1, 1, 1, 1, cv2.BORDER_WRAP)
            t = cv2.pyrDown(t)
    atlas[:4, -4:] = sky_bgr
    return atlas, y0, size


class Renderer:
    """Pinhole ray caster at (height, width) px with HFOV (deg) over a fixed texture set."""

    def __init__(self, width: int, height: int, hfov_deg: float, textures: Sequence[np.ndarray],
                 sky_bgr: tuple[int, int, int] = (200, 190, 180)) -> None:
        self.width, self.height = int(width), int(height)
        self.intrinsics = Intrinsics.from_hfov(self.width, self.height, hfov_deg)
        k = self.intrinsics
        self._u, self._v = np.meshgrid(np.arange(self.width, dtype=np.float32), np.arange(self.height, dtype=np.float32))
        self._rays_cam = np.stack([(self._u - k.cx) / k.fx, (self._v - k.cy) / k.fy, np.ones_like(self._u)], -1)
        self._cols = 8
        self._atlas, self._level_y0, self._tex_size = build_atlas(textures, self._cols, sky_bgr)
        self._sky_xy = (float(self._atlas.shape[1] - 2), 2.0)

    # ---- geometry -------------------------------------------------------------------------------------
    def project(self, points_world: np.ndarray, pose: CameraPose) -> tuple[np.ndarray, np.ndarray]:
        """(...,3) world m -> (uv (...,2) px, z (...) m camera depth)."""
        pc = (points_world - pose.position_m.astype(np.float32)) @ pose.r_world_cam.astype(np.float32)
        k = self.intrinsics
        z = pc[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = np.stack([k.fx * pc[..., 0] / z + k.cx, k.fy * pc[..., 1] / z + k.cy], -1)
        return uv.astype(np.float32), z.astype(np.float32)

    def _screen_box(self, prim: Primitive, pose: CameraPose) -> tuple[int, int, int, int] | None:
        """Image rows/cols (r0, r1, c0, c1) the primitive can cover; full frame if unsure; None if behind."""
        full = (0, self.height, 0, self.width)
        b = prim.bounds()
        if b is None:
            return full
        lo, hi = b[0] + prim.offset_m, b[1] + prim.offset_m
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])], np.float32)
        uv, z = self.project(corners, pose)
        if (z <= NEAR_M).all():
            return None
        if (z <= 0.05).any():
            return full
        c0, r0 = np.floor(uv.min(0)).astype(int) - 1
        c1, r1 = np.ceil(uv.max(0)).astype(int) + 2
        r0, r1 = max(r0, 0), min(r1, self.height)
        c0, c1 = max(c0, 0), min(c1, self.width)
        if r0 >= r1 or c0 >= c1:
            return None
        return int(r0), int(r1), int(c0), int(c1)

    def cast(self, prims: Sequence[Primitive], pose: CameraPose) -> tuple[np.ndarray, np.ndarray, np.ndarray, list]:
        """Z-buffer pass -> (depth (H,W) float32, prim_id (H,W) int16, rays_world (H,W,3), boxes per prim)."""
        rays = self._rays_cam @ pose.r_world_cam.T.astype(np.float32)
        depth = np.full((self.height, self.width), np.inf, np.float32)
        ids = np.full((self.height, self.width), -1, np.int16)
        boxes = []
        for k, prim in enumerate(prims):
            box = self._screen_box(prim, pose)
            boxes.append(box)
            if box is None:
                continue
            r0, r1, c0, c1 = box
            t = prim.intersect(pose.position_m - prim.offset_m, rays[r0:r1, c0:c1])
            dsub, isub = depth[r0:r1, c0:c1], ids[r0:r1, c0:c1]
            closer = t < dsub
            np.copyto(dsub, t, where=closer)
            isub[closer] = k
        return depth, ids, rays, boxes

    # ---- shading --------------------------------------------------------------------------------------
    def render(self, prims: Sequence[Primitive], pose: CameraPose) -> RenderOutput:
        """Primitives at their current offsets seen from pose -> RenderOutput."""
        depth, ids, rays, boxes = self.cast(prims, pose)
        h, w = self.height, self.width
        offsets = np.array([p.offset_m for p in prims], np.float32).reshape(-1, 3)
        flat_ids = ids.reshape(-1)
        flat_depth = depth.reshape(-1)
        flat_rays = rays.reshape(-1, 3)
        finite = np.where(np.isfinite(depth), depth, 0.0).astype(np.float32)
        points = pose.position_m.astype(np.float32) + finite[..., None] * rays
        tx = np.full(h * w, self._sky_xy[0], np.float32)
        ty = np.full(h * w, self._sky_xy[1], np.float32)
        shade = np.ones(h * w, np.float32)
        inv_f = np.float32(1.0 / self.intrinsics.fx)
        s = self._tex_size
        scale_of = np.array([1.0, 0.5, 0.25], np.float32)
        size_of = s * scale_of
        light = LIGHT_DIR.astype(np.float32)
        for k, prim in enumerate(prims):
            if boxes[k] is None:
                continue
            idx = np.flatnonzero(flat_ids == k)
            if idx.size == 0:
                continue
            rd = flat_rays[idx]
            dep = flat_depth[idx]
            local = (pose.position_m - prim.offset_m).astype(np.float32) + dep[:, None] * rd
            uv, normal = prim.surface(local)
            rnorm = np.sqrt((rd * rd).sum(-1))
            dens = np.float32(prim.texel_per_m)
            if normal.ndim == 2 and normal.strides[0] == 0:  # flat surface: one normal
                n0 = normal[0]
                cos_inc = np.abs(rd @ n0) / rnorm
                shade[idx] = 0.55 + 0.45 * abs(float(n0 @ light))
            else:
                cos_inc = np.abs((normal * rd).sum(-1)) / rnorm
                shade[idx] = 0.55 + 0.45 * np.abs(normal @ light)
            footprint = dep * rnorm * (inv_f * dens) / np.maximum(cos_inc, 0.2)
            lvl = (footprint > 1.414).astype(np.int8) + (footprint > 2.828)
            row, col = divmod(prim.texture_id, self._cols)
            base_x = 1 + col * (size_of + 2)
            base_y = 1 + row * (size_of + 2) + self._level_y0
            scale = scale_of[lvl]
            size_l = size_of[lvl]
            tu = (uv[:, 0] + np.float32(prim.uv_shift_m[0])) * (dens * scale)
            tv = (uv[:, 1] + np.float32(prim.uv_shift_m[1])) * (dens * scale)
            tx[idx] = np.mod(tu, size_l) + base_x[lvl]
            ty[idx] = np.mod(tv, size_l) + base_y[lvl]
        img = cv2.remap(self._atlas, tx.reshape(h, w), ty.reshape(h, w), cv2.INTER_LINEAR)
        image = cv2.multiply(img, cv2.merge([shade.reshape(h, w)] * 3), dtype=cv2.CV_8U)
        return RenderOutput(image, depth, ids, points, pose, offsets)

    # ---- ground truth -------------------------------------------------------------------------------
    def flow(self, prev: RenderOutput, pose: CameraPose, offsets: np.ndarray,
             cur: RenderOutput | None = None, depth_tol: float = 0.02) -> tuple[np.ndarray, np.ndarray]:
        """Exact flow (H,W,2) px from prev to a camera at pose with objects at offsets (P,3) m; valid (H,W) bool.

        Each prev pixel's surface point moves with its object and is projected into the new pose; pixels that
        saw nothing move like points at infinity (rotation only). valid is False where the point leaves the
        view, goes behind the camera, or (when cur is given) is occluded in cur.
        """
        ids = prev.prim_id
        hit = ids >= 0
        moved = np.asarray(offsets, np.float32).reshape(-1, 3) - prev.offsets
        world2 = prev.points_m
        movers = np.flatnonzero(np.abs(moved).max(-1) > 0)
        if movers.size:
            world2 = world2.copy()
            for k in movers:
                sel = ids == k
                world2[sel] += moved[k]
        uv2, z2 = self.project(world2, pose)
        if not hit.all():
            dirs = self._rays_cam @ prev.pose.r_world_cam.T.astype(np.float32)
            dc = dirs @ pose.r_world_cam.astype(np.float32)
            k = self.intrinsics
            with np.errstate(divide="ignore", invalid="ignore"):
                inf_uv = np.stack([k.fx * dc[..., 0] / dc[..., 2] + k.cx, k.fy * dc[..., 1] / dc[..., 2] + k.cy], -1)
            uv2 = np.where(hit[..., None], uv2, inf_uv)
            z2 = np.where(hit, z2, dc[..., 2])
        flow = uv2 - np.stack([self._u, self._v], -1)
        valid = (z2 > NEAR_M) & np.isfinite(flow).all(-1)
        inside = (uv2[..., 0] >= 0) & (uv2[..., 0] <= self.width - 1) & (uv2[..., 1] >= 0) & (uv2[..., 1] <= self.height - 1)
        valid &= inside
        if cur is not None:
            ci = np.clip(np.rint(uv2[..., 0]), 0, self.width - 1).astype(np.int32)
            ri = np.clip(np.rint(uv2[..., 1]), 0, self.height - 1).astype(np.int32)
            seen = cur.depth_m[ri, ci]
            same = np.abs(seen - z2) <= depth_tol * np.abs(z2) + 0.01
            valid &= np.where(hit, same, ~np.isfinite(seen))
        flow = np.where(np.isfinite(flow), flow, 0.0).astype(np.float32)
        return flow, valid

    def mask_of(self, out: RenderOutput, prim_indices: Sequence[int]) -> np.ndarray:
        """(H,W) bool pixels that see any of the given primitives."""
        if len(prim_indices) == 0:
            return np.zeros(out.prim_id.shape, bool)
        return np.isin(out.prim_id, np.asarray(list(prim_indices), np.int16))
