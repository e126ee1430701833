"""add_global_motion: an exact affine on top of a labelled real pair, and its use for video pairs in the stream."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model.generator import FlowPair  # noqa: E402
from efn_pilot.model.parallax_cache import GlobalMotion, add_global_motion  # noqa: E402
from efn_pilot.model.stream import GeneratedBatches, Stage  # noqa: E402
from efn_pilot.model.textures import dead_leaves  # noqa: E402
from efn_pilot.model.train import TrainConfig  # noqa: E402
from efn_pilot.model.video_pairs import VideoPairParams, build_video_cache  # noqa: E402

H, W = 96, 128


def _pair(shift: tuple[int, int] = (3, -2)) -> FlowPair:
    """A smooth textured frame and the same texture moved by an integer shift: flow exactly `shift` everywhere."""
    tex = cv2.GaussianBlur(dead_leaves(np.random.default_rng(4), 256, 300), (5, 5), 0)
    dx, dy = shift
    img1 = np.ascontiguousarray(tex[60:60 + H, 60:60 + W])
    img2 = np.ascontiguousarray(tex[60 - dy:60 - dy + H, 60 - dx:60 - dx + W])  # img2(x + d) = img1(x)
    flow = np.broadcast_to(np.float32(shift), (H, W, 2)).copy()
    return FlowPair(img1, img2, flow, np.ones((H, W), bool))


def _warp_back(img2: np.ndarray, flow: np.ndarray) -> np.ndarray:
    """img2 sampled at x + flow(x): equals img1 where the flow is right."""
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    return cv2.remap(img2, xx + flow[..., 0], yy + flow[..., 1], cv2.INTER_LINEAR).astype(np.float32)


def test_the_moved_pair_is_consistent_with_its_new_label() -> None:
    pair = _pair()
    moved = add_global_motion(np.random.default_rng(1), pair, GlobalMotion(max_shift_px=12.0))
    assert np.abs(moved.flow - pair.flow).max() > 1.0  # a motion was added
    inner = moved.valid.copy()
    inner[:4], inner[-4:], inner[:, :4], inner[:, -4:] = False, False, False, False
    err_new = np.abs(_warp_back(moved.img2, moved.flow) - pair.img1.astype(np.float32))[inner].mean()
    err_old = np.abs(_warp_back(moved.img2, pair.flow) - pair.img1.astype(np.float32))[inner].mean()
    assert err_new < 3.0 and err_old > 3 * err_new, (err_new, err_old)
    assert moved.img1 is pair.img1  # the first frame is untouched


def test_pixels_whose_target_leaves_the_frame_are_masked() -> None:
    pair = _pair()
    pair.valid[:10] = False  # the teacher's own mask is kept
    moved = add_global_motion(np.random.default_rng(2), pair, GlobalMotion(max_shift_px=40.0, max_rot_deg=0.0,
                                                                           max_scale=0.0))
    yy, xx = np.mgrid[0:H, 0:W]
    tx, ty = xx + moved.flow[..., 0], yy + moved.flow[..., 1]
    inside = (tx >= 0) & (tx <= W - 1) & (ty >= 0) & (ty <= H - 1)
    assert not moved.valid[:10].any() and (moved.valid <= inside).all() and (~moved.valid).sum() > 10 * W


def test_seeded_and_off_by_default(tmp_path: Path) -> None:
    a = add_global_motion(np.random.default_rng(5), _pair())
    b = add_global_motion(np.random.default_rng(5), _pair())
    assert np.array_equal(a.img2, b.img2) and np.array_equal(a.flow, b.flow)
    assert TrainConfig().video_motion_fraction == 0.0
    with pytest.raises(ValueError, match="video_motion_fraction"):
        TrainConfig(video_motion_fraction=1.5)
    with pytest.raises(ValueError, match="video_motion_max_px"):
        TrainConfig(video_motion_max_px=-1.0)


def test_stream_moves_only_video_pairs_and_only_when_on(tmp_path: Path) -> None:
    clips = tmp_path / "clips"
    clips.mkdir()
    tex = cv2.GaussianBlur(dead_leaves(np.random.default_rng(5), 256, 400), (3, 3), 0)
    out = cv2.VideoWriter(str(clips / "pan.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (96, 72))
    for k in range(12):
        out.write(np.ascontiguousarray(tex[40 - k:40 - k + 72, 60 - 2 * k:60 - 2 * k + 96]))
    out.release()
    cache = tmp_path / "cache"
    build_video_cache(cache, [str(clips)], 4, 48, 64, seed=2, shard_size=4, progress=False,
                      pairs=VideoPairParams(gaps=(2,), min_scale=1.0))
    stages = [Stage(10**9, 48, 64, 5.0, 3.0)]
    still = next(iter(GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(cache), video_fraction=1.0)))
    moved = next(iter(GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(cache), video_fraction=1.0,
                                       video_motion_fraction=1.0, video_motion=GlobalMotion(max_shift_px=10.0))))
    assert not torch.equal(still[1], moved[1])  # labels changed
    # the first sample is drawn before any motion draw: the same cached first frame, a new second frame and label
    assert torch.equal(still[0][0, :3], moved[0][0, :3]) and not torch.equal(still[0][0, 3:], moved[0][0, 3:])
    # off: the stream is exactly the one without the option (no extra random draw)
    off = next(iter(GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(cache), video_fraction=1.0,
                                     video_motion_fraction=0.0)))
    assert all(torch.equal(p, q) for p, q in zip(still, off))
