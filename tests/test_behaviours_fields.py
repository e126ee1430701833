"""Analytic flow fields for the behaviour tests (exact projections, no first-order shortcuts), and their checks.

Camera optical frame (x right, y down, z forward) = body FRD (y, z, x) for the forward camera.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from efn_pilot.flow import FlowField, Intrinsics

H, W = 176, 240
INTR = Intrinsics.from_hfov(W, H, 90.0)
DT = 1.0 / 30.0


def body_to_cam(v_frd: tuple[float, float, float]) -> np.ndarray:
    """Body FRD vector -> camera optical-frame vector."""
    return np.array([v_frd[1], v_frd[2], v_frd[0]], float)


def _rays(intr: Intrinsics, h: int, w: int) -> tuple[np.ndarray, np.ndarray]:
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    return (u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy


def motion_flow(depth_m: np.ndarray, vel_frd_m_s=(0.0, 0.0, 0.0), rates_frd_rad_s=(0.0, 0.0, 0.0),
                dt_s: float = DT, intr: Intrinsics = INTR) -> np.ndarray:
    """(H,W) depth m of static points seen at the first frame + camera motion -> exact (H,W,2) px flow."""
    h, w = depth_m.shape
    x, y = _rays(intr, h, w)
    pts = np.stack([x * depth_m, y * depth_m, depth_m], -1)  # camera frame at t
    rot = Rotation.from_rotvec(body_to_cam(rates_frd_rad_s) * dt_s).as_matrix()  # camera attitude change
    t = body_to_cam(vel_frd_m_s) * dt_s
    new = (pts - t) @ rot  # = R^T (P - T): the points in the camera frame at t+dt
    u2 = intr.fx * new[..., 0] / new[..., 2] + intr.cx
    v2 = intr.fy * new[..., 1] / new[..., 2] + intr.cy
    u1, v1 = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    return np.stack([u2 - u1, v2 - v1], -1).astype(np.float32)


def field(flow: np.ndarray, unc: np.ndarray | None = None, t_s: float = 0.0, dt_s: float = DT,
          intr: Intrinsics = INTR) -> FlowField:
    return FlowField(flow.astype(np.float32), unc, t_s, dt_s, intr)


def wall_with_hole(centre_px: tuple[float, float], radius_px: float, wall_m: float = 2.0, back_m: float = 8.0,
                   h: int = H, w: int = W) -> tuple[np.ndarray, np.ndarray]:
    """Depth map of a frontal wall with a round hole onto a farther background -> (depth (H,W) m, hole mask)."""
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    hole = (u - centre_px[0]) ** 2 + (v - centre_px[1]) ** 2 <= radius_px ** 2
    return np.where(hole, back_m, wall_m), hole


def looming_disc(centre_px: tuple[float, float], radius_px: float, motion_px: tuple[float, float],
                 expansion: float, background_px: tuple[float, float] = (0.0, 0.0),
                 h: int = H, w: int = W) -> tuple[np.ndarray, np.ndarray]:
    """A disc translating by motion_px per frame and growing by `expansion` (fraction/frame) over a background."""
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    disc = (u - centre_px[0]) ** 2 + (v - centre_px[1]) ** 2 <= radius_px ** 2
    flow = np.empty((h, w, 2), np.float32)
    flow[..., 0], flow[..., 1] = background_px
    flow[disc, 0] = motion_px[0] + expansion * (u[disc] - centre_px[0])
    flow[disc, 1] = motion_px[1] + expansion * (v[disc] - centre_px[1])
    return flow, disc


def test_frontal_plane_forward_flow_is_radial_with_known_rate():
    """Forward flight at V toward a plane at Z: flow = (p - c) * V dt / (Z - V dt), radial from the centre."""
    z, v = 4.0, 2.0
    flow = motion_flow(np.full((H, W), z), (v, 0.0, 0.0))
    u1, v1 = np.meshgrid(np.arange(W, dtype=float), np.arange(H, dtype=float))
    k = v * DT / (z - v * DT)
    np.testing.assert_allclose(flow[..., 0], (u1 - INTR.cx) * k, atol=1e-3)
    np.testing.assert_allclose(flow[..., 1], (v1 - INTR.cy) * k, atol=1e-3)


def test_yaw_right_moves_the_scene_left_and_pitch_up_moves_it_down():
    yaw = motion_flow(np.full((H, W), 5.0), rates_frd_rad_s=(0.0, 0.0, 0.5))
    assert yaw[H // 2, W // 2, 0] < -1.0 and abs(yaw[H // 2, W // 2, 1]) < 1e-3
    pitch = motion_flow(np.full((H, W), 5.0), rates_frd_rad_s=(0.0, 0.5, 0.0))
    assert pitch[H // 2, W // 2, 1] > 1.0 and abs(pitch[H // 2, W // 2, 0]) < 1e-3
