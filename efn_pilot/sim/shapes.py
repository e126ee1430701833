"""Textured scene primitives for the ray caster: ray intersection, surface coordinates, normals, distances.

Every primitive lives in its own local frame (world NED metres) and is placed by `offset_m`, which the world
moves for thrown objects; the renderer keeps per-pixel local points so ground-truth flow follows the object.
Rays come as (...,3) float32 direction arrays and one (3,) origin; `intersect` returns the ray parameter t
(...) float32 with +inf for a miss, so for camera rays with unit z in the optical frame t is the z-depth (m).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import cv2
import numpy as np

NEAR_M = 1e-3  # hits closer than this are ignored (self-intersection guard)


def _no_offset() -> np.ndarray:
    return np.zeros(3)


@dataclass
class Primitive:
    """Common fields: texture index, texture density (texels per metre), a uv shift, placement, tags."""

    texture_id: int = 0
    texel_per_m: float = 128.0
    uv_shift_m: tuple[float, float] = (0.0, 0.0)
    offset_m: np.ndarray = field(default_factory=_no_offset)
    obstacle: bool = False  # counted for clearance and obstacle masks
    name: str = ""

    def intersect(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        """Local ray origin (3,) m + directions (...,3) -> t (...) float32, inf on miss."""
        raise NotImplementedError

    def surface(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Local surface points (N,3) m -> (uv (N,2) m, unit normals (N,3))."""
        raise NotImplementedError

    def distance(self, p: np.ndarray) -> float:
        """Local point (3,) m -> distance to the surface (m), negative inside solids."""
        raise NotImplementedError

    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        """Local axis-aligned bounds (lo (3,), hi (3,)) m, or None when unbounded."""
        return None


@dataclass
class Plane(Primitive):
    """A plane through origin spanned by unit axes u, v; optional extent and a solid-mask with holes.

    extent_m = (u0, u1, v0, v1); mask (Hm,Wm) bool True = solid, row i covers v0 + (i+0.5)*(v1-v0)/Hm.
    """

    origin: np.ndarray = field(default_factory=_no_offset)
    u_axis: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    v_axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    extent_m: Optional[tuple[float, float, float, float]] = None
    mask: Optional[np.ndarray] = None
    _hole_dist_m: Optional[np.ndarray] = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.origin = np.asarray(self.origin, float)
        self.u_axis = np.asarray(self.u_axis, float) / np.linalg.norm(self.u_axis)
        self.v_axis = np.asarray(self.v_axis, float) / np.linalg.norm(self.v_axis)
        self.normal = np.cross(self.u_axis, self.v_axis)
        if self.mask is not None:
            if self.extent_m is None:
                raise ValueError("a plane mask needs extent_m")
            solid = self.mask.astype(bool)
            self.mask = solid
            u0, u1, v0, v1 = self.extent_m
            cell_m = (u1 - u0) / solid.shape[1]
            # distance (m) from each hole cell to the nearest solid cell, for clearance through gaps
            dist = cv2.distanceTransform((~solid).astype(np.uint8), cv2.DIST_L2, 5)
            self._hole_dist_m = dist.astype(np.float32) * cell_m

    def _uv_of_ray(self, o: np.ndarray, d: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rel = o - self.origin
        u = np.float32(rel @ self.u_axis) + t * (d @ self.u_axis.astype(np.float32))
        v = np.float32(rel @ self.v_axis) + t * (d @ self.v_axis.astype(np.float32))
        return u, v

    def _solid(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(...) m plane coordinates -> (...) bool inside the extent and solid."""
        if self.extent_m is None:
            return np.ones(u.shape, bool)
        u0, u1, v0, v1 = self.extent_m
        ok = (u >= u0) & (u <= u1) & (v >= v0) & (v <= v1)
        if self.mask is not None:
            hm, wm = self.mask.shape
            ci = np.clip(((u - u0) / (u1 - u0) * wm).astype(np.int32), 0, wm - 1)
            ri = np.clip(((v - v0) / (v1 - v0) * hm).astype(np.int32), 0, hm - 1)
            ok &= self.mask[ri, ci]
        return ok

    def _t_plane(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        """(...) float32 ray parameter to the infinite plane, inf when parallel or behind."""
        denom = d @ self.normal.astype(np.float32)
        num = np.float32((self.origin - o) @ self.normal)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = num / denom
        return np.where(t > NEAR_M, t, np.inf).astype(np.float32)

    def hits_unmasked(self, o: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Local ray -> (t (...) to the infinite plane, inf behind; inside-extent-but-hole (...) bool)."""
        t = self._t_plane(o, d)
        hole = np.zeros(t.shape, bool)
        if self.extent_m is not None and self.mask is not None:
            u, v = self._uv_of_ray(o, d, np.where(np.isfinite(t), t, 0).astype(np.float32))
            u0, u1, v0, v1 = self.extent_m
            inside = (u >= u0) & (u <= u1) & (v >= v0) & (v <= v1)
            hole = inside & ~self._solid(u, v) & np.isfinite(t)
        return t, hole

    def intersect(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        t = self._t_plane(o, d)
        if self.extent_m is not None:
            u, v = self._uv_of_ray(o, d, np.where(np.isfinite(t), t, 0).astype(np.float32))
            t = np.where(self._solid(u, v), t, np.inf).astype(np.float32)
        return t

    def surface(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rel = p - self.origin.astype(p.dtype)
        uv = np.stack([rel @ self.u_axis.astype(p.dtype), rel @ self.v_axis.astype(p.dtype)], -1)
        return uv, np.broadcast_to(self.normal.astype(p.dtype), p.shape)

    def distance(self, p: np.ndarray) -> float:
        rel = np.asarray(p, float) - self.origin
        perp = abs(float(rel @ self.normal))
        if self.extent_m is None:
            return perp
        u, v = float(rel @ self.u_axis), float(rel @ self.v_axis)
        u0, u1, v0, v1 = self.extent_m
        du = max(u0 - u, 0.0, u - u1)
        dv = max(v0 - v, 0.0, v - v1)
        inplane = float(np.hypot(du, dv))
        if inplane == 0.0 and self.mask is not None and self._hole_dist_m is not None:
            hm, wm = self.mask.shape
            ci = min(max(int((u - u0) / (u1 - u0) * wm), 0), wm - 1)
            ri = min(max(int((v - v0) / (v1 - v0) * hm), 0), hm - 1)
            inplane = float(self._hole_dist_m[ri, ci])
        return float(np.hypot(perp, inplane))

    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        if self.extent_m is None:
            return None
        u0, u1, v0, v1 = self.extent_m
        corners = np.array([self.origin + a * self.u_axis + b * self.v_axis for a in (u0, u1) for b in (v0, v1)])
        return corners.min(0), corners.max(0)


@dataclass
class Box(Primitive):
    """Axis-aligned box [lo, hi] (local m); uv on each face from the two in-face axes."""

    lo: np.ndarray = field(default_factory=_no_offset)
    hi: np.ndarray = field(default_factory=lambda: np.ones(3))

    def __post_init__(self) -> None:
        self.lo, self.hi = np.asarray(self.lo, float), np.asarray(self.hi, float)

    def intersect(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.float32(1.0) / d
            t1 = (self.lo.astype(np.float32) - o.astype(np.float32)) * inv
            t2 = (self.hi.astype(np.float32) - o.astype(np.float32)) * inv
        tmin = np.nan_to_num(np.minimum(t1, t2), nan=-np.inf).max(-1)
        tmax = np.nan_to_num(np.maximum(t1, t2), nan=np.inf).min(-1)
        t = np.where(tmin > NEAR_M, tmin, tmax)
        return np.where((tmax >= tmin) & (t > NEAR_M), t, np.inf).astype(np.float32)

    def surface(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        size = self.hi - self.lo
        rel = (p - (self.lo + self.hi) / 2) / (size / 2)  # -1..1 on each axis
        axis = np.abs(rel).argmax(-1)
        normal = np.zeros_like(p)
        normal[np.arange(len(p)), axis] = np.sign(rel[np.arange(len(p)), axis])
        q = p - self.lo
        uv = np.where((axis == 0)[:, None], q[:, [1, 2]], np.where((axis == 1)[:, None], q[:, [0, 2]], q[:, [0, 1]]))
        uv = uv + axis[:, None] * 7.0  # different faces read different texture areas
        return uv, normal

    def distance(self, p: np.ndarray) -> float:
        c, h = (self.lo + self.hi) / 2, (self.hi - self.lo) / 2
        q = np.abs(np.asarray(p, float) - c) - h
        return float(np.linalg.norm(np.maximum(q, 0)) + min(q.max(), 0.0))

    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        return self.lo.copy(), self.hi.copy()


@dataclass
class Cylinder(Primitive):
    """Vertical cylinder (tree trunk): axis through local (x, y) = centre, z in [z_top, z_bottom] (NED)."""

    centre_xy: tuple[float, float] = (0.0, 0.0)
    radius_m: float = 0.2
    z_top_m: float = -3.0
    z_bottom_m: float = 0.0

    def intersect(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        ex, ey = np.float32(o[0] - self.centre_xy[0]), np.float32(o[1] - self.centre_xy[1])
        dx, dy = d[..., 0], d[..., 1]
        a = dx * dx + dy * dy
        b = 2 * (dx * ex + dy * ey)
        c = np.float32(ex * ex + ey * ey - self.radius_m ** 2)
        disc = b * b - 4 * a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a)
        z = np.float32(o[2]) + t * d[..., 2]
        ok = (disc >= 0) & (a > 0) & (t > NEAR_M) & (z >= self.z_top_m) & (z <= self.z_bottom_m)
        return np.where(ok, t, np.inf).astype(np.float32)

    def surface(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rx, ry = p[:, 0] - self.centre_xy[0], p[:, 1] - self.centre_xy[1]
        ang = np.arctan2(ry, rx)
        uv = np.stack([ang * self.radius_m, p[:, 2]], -1)
        normal = np.stack([rx, ry, np.zeros_like(rx)], -1) / self.radius_m
        return uv, normal

    def distance(self, p: np.ndarray) -> float:
        radial = float(np.hypot(p[0] - self.centre_xy[0], p[1] - self.centre_xy[1])) - self.radius_m
        dz = max(self.z_top_m - p[2], 0.0, p[2] - self.z_bottom_m)
        return float(np.hypot(max(radial, 0.0), dz)) if (radial > 0 or dz > 0) else radial

    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        cx, cy, r = self.centre_xy[0], self.centre_xy[1], self.radius_m
        return np.array([cx - r, cy - r, self.z_top_m]), np.array([cx + r, cy + r, self.z_bottom_m])


@dataclass
class Sphere(Primitive):
    """Sphere of radius_m centred at the local origin (a thrown ball: the world moves offset_m)."""

    radius_m: float = 0.1

    def intersect(self, o: np.ndarray, d: np.ndarray) -> np.ndarray:
        oc = o.astype(np.float32)
        a = (d * d).sum(-1)
        b = 2 * (d @ oc)
        c = np.float32(oc @ oc - self.radius_m ** 2)
        disc = b * b - 4 * a * c
        t = (-b - np.sqrt(np.maximum(disc, 0))) / (2 * a)
        return np.where((disc >= 0) & (t > NEAR_M), t, np.inf).astype(np.float32)

    def surface(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = p / self.radius_m
        lon = np.arctan2(n[:, 1], n[:, 0])
        lat = np.arcsin(np.clip(n[:, 2], -1, 1))
        return np.stack([lon * self.radius_m, lat * self.radius_m], -1), n

    def distance(self, p: np.ndarray) -> float:
        return float(np.linalg.norm(p)) - self.radius_m

    def bounds(self) -> Optional[tuple[np.ndarray, np.ndarray]]:
        r = np.full(3, self.radius_m)
        return -r, r
