"""Teacher-labelled real video pairs: the forward-backward check, the DIS teacher on a known motion, the seeded
resumable cache build from a real video file, its use in the training stream, and the config/CLI errors."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model.parallax_cache import cache_sizes, load_cache  # noqa: E402
from efn_pilot.model.stream import GeneratedBatches, Stage  # noqa: E402
from efn_pilot.model.textures import dead_leaves  # noqa: E402
from efn_pilot.model.train import TrainConfig, main as train_main  # noqa: E402
from efn_pilot.model.video_pairs import (  # noqa: E402
    VIDEO_PREFIX,
    VideoPairParams,
    build_video_cache,
    forward_backward_valid,
    make_teacher,
    read_clips,
    teacher_flow,
)

H, W = 48, 64
SHIFT = (2, 1)  # px per frame (x, y) of the test clip


def _texture(size: int = 256) -> np.ndarray:
    """A smoothed dead-leaves image: textured everywhere, so DIS has something to match."""
    img = dead_leaves(np.random.default_rng(5), size, 400)
    return cv2.GaussianBlur(img, (3, 3), 0)


def _frames(n: int, h: int = 72, w: int = 96) -> list[np.ndarray]:
    """n frames of a texture panned by SHIFT px per frame: frame k+1 at x+dx shows what frame k had at x."""
    tex = _texture()
    dx, dy = SHIFT
    return [np.ascontiguousarray(tex[40 - k * dy:40 - k * dy + h, 60 - k * dx:60 - k * dx + w]) for k in range(n)]


@pytest.fixture(scope="module")
def clip_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real (lossless) video file written with OpenCV, plus a still image that the builder must skip."""
    d = tmp_path_factory.mktemp("videos")
    frames = _frames(12)
    out = cv2.VideoWriter(str(d / "pan.avi"), cv2.VideoWriter_fourcc(*"FFV1"), 10.0, (96, 72))
    if not out.isOpened():
        out = cv2.VideoWriter(str(d / "pan.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10.0, (96, 72))
    for f in frames:
        out.write(f)
    out.release()
    cv2.imwrite(str(d / "still.png"), frames[0])
    return d


def test_forward_backward_check_keeps_consistent_pixels_only() -> None:
    fwd = np.zeros((20, 30, 2), np.float32)
    fwd[..., 0] = 3.0
    bwd = -fwd
    valid = forward_backward_valid(fwd, bwd, 0.5, 0.05)
    assert valid[:, :26].all()  # target x + 3 <= 29 is inside
    assert not valid[:, 27:].any()  # target past the right edge: no backward flow there
    wrong = bwd.copy()
    wrong[5:10, 5:10] = 0.0  # the backward flow there does not undo the forward one
    valid2 = forward_backward_valid(fwd, wrong, 0.5, 0.05)
    assert not valid2[5:10, 2:7].any() and valid2[12:, :20].all()


def test_teacher_recovers_a_known_translation() -> None:
    a, b = _frames(2)
    flow, valid = teacher_flow(make_teacher(), a, b)
    assert valid.mean() > 0.7
    med = np.median(flow[valid], axis=0)
    assert abs(med[0] - SHIFT[0]) < 0.25 and abs(med[1] - SHIFT[1]) < 0.25


def test_read_clips_skips_images_and_missing_folders(clip_dir: Path, tmp_path: Path) -> None:
    clips = read_clips([str(clip_dir), str(tmp_path / "missing")], H, W)
    assert [name for name, _ in clips] == ["pan.avi"] and len(clips[0][1]) == 12
    assert read_clips([str(clip_dir)], 100, 200) == []  # frames smaller than the crop: unusable


def test_build_is_seeded_resumable_and_labels_match_the_frames(clip_dir: Path, tmp_path: Path) -> None:
    pairs = VideoPairParams(gaps=(1, 2), min_scale=1.0)  # no shrinking: the flow is SHIFT * gap, or its negative
    a = build_video_cache(tmp_path / "a", [str(clip_dir)], 6, H, W, seed=2, shard_size=4, progress=False,
                          pairs=pairs)
    b = build_video_cache(tmp_path / "b", [str(clip_dir)], 6, H, W, seed=2, shard_size=4, progress=False,
                          pairs=pairs)
    assert [p.name for p in a] == [f"{VIDEO_PREFIX}-{H}x{W}-s2-0000.npz", f"{VIDEO_PREFIX}-{H}x{W}-s2-0001.npz"]
    assert all(p.read_bytes() == q.read_bytes() for p, q in zip(a, b))
    stamp = a[0].stat().st_mtime_ns
    build_video_cache(tmp_path / "a", [str(clip_dir)], 6, H, W, seed=2, shard_size=4, progress=False, pairs=pairs)
    assert a[0].stat().st_mtime_ns == stamp  # complete shard kept on a rerun
    assert cache_sizes(tmp_path / "a", VIDEO_PREFIX) == [(H, W)] and cache_sizes(tmp_path / "a") == []
    cache = load_cache(tmp_path / "a", H, W, verbose=False, prefix=VIDEO_PREFIX)
    assert cache is not None and len(cache) == 6
    allowed = [np.array(SHIFT) * g * s for g in (1, 2) for s in (1, -1)]
    for k in range(len(cache)):
        v = cache.valid[k]
        assert v.mean() > 0.4
        med = np.median(cache.flow[k].astype(np.float32)[v], axis=0)
        assert min(np.abs(med - m).max() for m in allowed) < 0.3, med


def test_build_without_videos_is_a_clear_error(clip_dir: Path, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="no video of at least"):
        build_video_cache(tmp_path / "c", [str(tmp_path / "none")], 2, H, W, seed=1, progress=False)


def test_cli_build_video_cache_reports_missing_videos(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    cfg = tmp_path / "train.yaml"
    cfg.write_text(f"video_dirs: [{tmp_path / 'none'}]\nvideo_cache: {tmp_path / 'cache'}\n")
    assert train_main(["--config", str(cfg), "--build-video-cache", "3"]) == 2
    err = capsys.readouterr().err
    assert "error: video_dirs:" in err and "Traceback" not in err
    assert train_main(["--config", str(cfg), "--build-video-cache", "0"]) == 2


@pytest.mark.parametrize("key, value, message", [
    ("video_fraction", 1.5, "video_fraction"),
    ("video_fraction", "lots", "video_fraction"),
    ("video_dirs", 3, "video_dirs"),
])
def test_config_rejects_bad_video_keys(key: str, value: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        TrainConfig(**{key: value})


def test_config_rejects_parallax_plus_video_over_one() -> None:
    with pytest.raises(ValueError, match="parallax_fraction \\+ video_fraction"):
        TrainConfig(parallax_fraction=0.6, video_fraction=0.5)


def test_stream_draws_video_pairs_with_their_masks(clip_dir: Path, tmp_path: Path) -> None:
    build_video_cache(tmp_path, [str(clip_dir)], 4, H, W, seed=2, shard_size=4, progress=False,
                      pairs=VideoPairParams(gaps=(2,), min_scale=1.0))
    cache = load_cache(tmp_path, H, W, verbose=False, prefix=VIDEO_PREFIX)
    stages = [Stage(10**9, H, W, 5.0, 3.0)]
    all_video = GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(tmp_path), video_fraction=1.0)
    x, gt, valid = next(iter(all_video))
    assert x.shape == (4, 6, H, W) and valid.shape == (4, 1, H, W)
    # every sample is a cached pair: its |flow| is the clip's 2-frame motion and its mask is the teacher's
    speeds = torch.linalg.vector_norm(gt, dim=1)
    assert abs(float(speeds.median()) - 2 * float(np.hypot(*SHIFT))) < 0.5
    cached = {round(float(m), 4) for m in cache.valid.reshape(len(cache), -1).mean(1)}
    assert all(round(float(m), 4) in cached for m in valid.reshape(4, -1).mean(1))
    # fraction 0 (or no cache) leaves the stream exactly as it was without the video mix
    plain = next(iter(GeneratedBatches(stages, 4, seed=1)))
    off = next(iter(GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(tmp_path), video_fraction=0.0)))
    missing = next(iter(GeneratedBatches(stages, 4, seed=1, video_cache_dir=str(tmp_path / "x"), video_fraction=0.5)))
    for batch in (off, missing):
        assert all(torch.equal(p, q) for p, q in zip(plain, batch))
