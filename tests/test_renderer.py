"""Renderer: exact depth, analytic flow of a fronto-parallel plane, flow that warps frame 2 onto frame 1."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from efn_pilot.model.textures import make_texture
from efn_pilot.sim.renderer import CameraPose, Renderer
from efn_pilot.sim.scenes import make_scene
from efn_pilot.sim.shapes import Box, Cylinder, Plane, Sphere

W, H = 160, 128


@pytest.fixture(scope="module")
def textures() -> list[np.ndarray]:
    rng = np.random.default_rng(0)
    return [make_texture(rng, 128) for _ in range(4)]


def wall_at(x_m: float, tex: int = 0) -> Plane:
    return Plane(origin=np.array([x_m, 0.0, 0.0]), u_axis=np.array([0.0, 1, 0]), v_axis=np.array([0.0, 0, 1]),
                 texture_id=tex, texel_per_m=60.0, name="wall")


def test_depth_of_fronto_parallel_plane_is_exact(textures: list[np.ndarray]) -> None:
    r = Renderer(W, H, 90.0, textures)
    out = r.render([wall_at(3.0)], CameraPose.from_body((0, 0, -1), 0, 0, 0))
    np.testing.assert_allclose(out.depth_m, 3.0, rtol=1e-5)
    assert (out.prim_id == 0).all()
    assert out.image.std() > 5  # textured, not a flat colour


def test_plane_flow_matches_analytic_translation(textures: list[np.ndarray]) -> None:
    r = Renderer(W, H, 90.0, textures)
    z = 4.0
    p1 = CameraPose.from_body((0.0, 0.0, -1.0), 0, 0, 0)
    t_right, t_down, t_fwd = 0.05, -0.03, 0.2  # camera translation in its own frame (m)
    p2 = CameraPose.from_body((t_fwd, t_right, -1.0 + t_down), 0, 0, 0)
    prev = r.render([wall_at(z)], p1)
    cur = r.render([wall_at(z)], p2)
    flow, valid = r.flow(prev, p2, cur.offsets, cur)
    k = r.intrinsics
    u, v = np.meshgrid(np.arange(W, dtype=np.float64), np.arange(H, dtype=np.float64))
    x, y = (u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy
    u2 = k.fx * (x - t_right) / (z - t_fwd) + k.cx
    v2 = k.fy * (y - t_down) / (z - t_fwd) + k.cy
    expected = np.stack([u2 - u, v2 - v], -1)
    np.testing.assert_allclose(flow, expected, atol=2e-3)
    # pixels whose point leaves the image are flagged; everything else is visible in frame 2
    inside = (u2 >= 0) & (u2 <= W - 1) & (v2 >= 0) & (v2 <= H - 1)
    assert (valid == inside).mean() > 0.99


def warp_back(img2: np.ndarray, flow: np.ndarray) -> np.ndarray:
    """frame 2 sampled at x + flow(x): frame 1 wherever the flow is right."""
    h, w = flow.shape[:2]
    xx, yy = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    return cv2.remap(img2, xx + flow[..., 0], yy + flow[..., 1], cv2.INTER_LINEAR)


def test_flow_warps_frame2_onto_frame1_with_camera_and_object_motion(textures: list[np.ndarray]) -> None:
    r = Renderer(W, H, 90.0, textures)
    ball = Sphere(radius_m=0.3, texture_id=2, texel_per_m=40.0, name="ball")
    ball.offset_m = np.array([2.5, 0.2, -1.0])
    prims = [wall_at(6.0, 0),
             Plane(origin=np.zeros(3), u_axis=np.array([1.0, 0, 0]), v_axis=np.array([0.0, 1, 0]), texture_id=1,
                   texel_per_m=40.0),
             Cylinder(centre_xy=(4.0, -0.8), radius_m=0.25, z_top_m=-3.0, z_bottom_m=0.0, texture_id=3, texel_per_m=60.0),
             Box(lo=np.array([3.5, 0.6, -1.5]), hi=np.array([4.0, 1.1, 0.0]), texture_id=1, texel_per_m=50.0),
             ball]
    p1 = CameraPose.from_body((0.0, 0.0, -1.0), 0.0, 0.0, 0.0)
    prev = r.render(prims, p1)
    p2 = CameraPose.from_body((0.08, 0.03, -1.01), 0.01, -0.01, 0.02)
    ball.offset_m = ball.offset_m + np.array([-0.05, -0.06, 0.01])  # the ball moves between the frames
    cur = r.render(prims, p2)
    flow, valid = r.flow(prev, p2, cur.offsets, cur)
    assert valid.mean() > 0.8
    f1 = prev.image.astype(np.float32)
    warped = warp_back(cur.image, flow).astype(np.float32)
    err = np.abs(warped - f1).mean(-1)
    still = np.abs(cur.image.astype(np.float32) - f1).mean(-1)
    # interior pixels only: bilinear warping blurs across depth edges
    ok = valid & (cv2.erode(valid.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0)
    assert err[ok].mean() < 0.35 * still[ok].mean()
    assert np.median(err[ok]) < 6.0
    on_ball = (prev.prim_id == 4) & ok
    assert on_ball.sum() > 50 and err[on_ball].mean() < 0.5 * still[on_ball].mean()


def test_object_motion_alone_moves_only_the_object(textures: list[np.ndarray]) -> None:
    r = Renderer(W, H, 90.0, textures)
    ball = Sphere(radius_m=0.25, texture_id=2, texel_per_m=40.0)
    ball.offset_m = np.array([2.0, 0.0, -1.0])
    prims = [wall_at(5.0), ball]
    pose = CameraPose.from_body((0.0, 0.0, -1.0), 0, 0, 0)
    prev = r.render(prims, pose)
    ball.offset_m = ball.offset_m + np.array([0.0, 0.1, 0.0])  # 0.1 m to the right at 2 m
    cur = r.render(prims, pose)
    flow, valid = r.flow(prev, pose, cur.offsets, cur)
    on_ball = prev.prim_id == 1
    np.testing.assert_allclose(flow[~on_ball], 0.0, atol=1e-4)
    centre = on_ball & (np.abs(flow[..., 0]) > 0)
    # the ball's front surface is at about 1.75-2 m: 0.1 m sideways is f*0.1/z px to the right
    f = r.intrinsics.fx
    assert f * 0.1 / 2.0 * 0.95 < np.median(flow[centre, 0]) < f * 0.1 / 1.75 * 1.05
    np.testing.assert_allclose(flow[centre, 1], 0.0, atol=0.5)
    # wall pixels newly covered by the moved ball are occluded in frame 2
    assert (~valid[~on_ball]).sum() > 0


def test_gap_wall_hole_is_transparent_and_culling_keeps_pixels_identical() -> None:
    sc = make_scene("gap", 3, texture_size=64)
    r = Renderer(W, H, 90.0, sc.textures)
    pose = CameraPose.from_body(sc.start_ned_m, 0, 0, 0)
    out = r.render(sc.primitives, pose)
    wall = sc.gap_plane
    centre = np.array(sc.info["gap_centre_ned_m"])
    uv, z = r.project(centre[None].astype(np.float32), pose)
    c, row = int(round(uv[0, 0])), int(round(uv[0, 1]))
    assert out.prim_id[row, c] != wall  # the ray through the gap centre passes the wall
    assert out.depth_m[row, c] > sc.info["wall_x_m"]
    assert (out.prim_id == wall).mean() > 0.3
    # an object outside the view is culled by its screen box and changes nothing
    behind = Box(lo=np.array([-1.4, -0.2, -1.6]), hi=np.array([-1.0, 0.2, -1.4]))
    out2 = r.render(list(sc.primitives) + [behind], pose)
    np.testing.assert_array_equal(out.image, out2.image)


def test_parallax_training_pair_flow_is_consistent_and_seeded() -> None:
    from efn_pilot.sim.training_pairs import generate_parallax_pair

    a = generate_parallax_pair(np.random.default_rng(5), 96, 128)
    b = generate_parallax_pair(np.random.default_rng(5), 96, 128)
    np.testing.assert_array_equal(a.img1, b.img1)
    np.testing.assert_array_equal(a.flow, b.flow)
    assert a.img1.shape == (96, 128, 3) and a.flow.shape == (96, 128, 2) and a.valid.dtype == bool
    assert a.valid.mean() > 0.5 and np.abs(a.flow).max() > 0.5
    err = np.abs(warp_back(a.img2, a.flow).astype(np.float32) - a.img1).mean(-1)
    still = np.abs(a.img2.astype(np.float32) - a.img1).mean(-1)
    assert err[a.valid].mean() < 0.5 * still[a.valid].mean()
