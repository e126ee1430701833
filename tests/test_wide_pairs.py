"""Wide-baseline rendered pairs: exact flow that warps frame 2 onto frame 1, the motion range they are sized to,
their own cache shards, the training-stream share and the config key / build flag."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model.parallax_cache import WIDE_PREFIX, build_cache, cache_sizes, load_cache  # noqa: E402
from efn_pilot.model.stream import GeneratedBatches, Stage  # noqa: E402
from efn_pilot.model.textures import TextureBank  # noqa: E402
from efn_pilot.sim.training_pairs import (  # noqa: E402
    WIDE_MAX_DISPARITY_PX,
    generate_parallax_pair,
    generate_wide_baseline_pair,
)

H, W = 48, 64
SMALL = dict(texture_count=4, texture_size=64, progress=False)


def _warp_residual(img1: np.ndarray, img2: np.ndarray, flow: np.ndarray, valid: np.ndarray) -> float:
    """Median grey-level difference between frame 1 and frame 2 sampled where the flow points, valid pixels."""
    yy, xx = np.mgrid[0:flow.shape[0], 0:flow.shape[1]].astype(np.float32)
    back = cv2.remap(img2, xx + flow[..., 0].astype(np.float32), yy + flow[..., 1].astype(np.float32),
                     cv2.INTER_LINEAR)
    return float(np.median(np.abs(back.astype(np.float32) - img1.astype(np.float32)).mean(-1)[valid]))


@pytest.fixture(scope="module")
def pairs() -> list:
    rng = np.random.default_rng(11)
    bank = TextureBank(rng, count=8, size=256)
    return [generate_wide_baseline_pair(rng, 96, 128, bank) for _ in range(8)]


def test_flow_is_exact_where_valid(pairs: list) -> None:
    for p in pairs:
        assert p.valid.mean() > 0.4
        warped = _warp_residual(p.img1, p.img2, p.flow, p.valid)
        short = _warp_residual(p.img1, p.img2, 0.8 * p.flow, p.valid)  # a flow 20% short already misaligns
        assert warped < 6.0 and warped < 0.3 * short, (warped, short)


def test_motion_is_sized_to_the_nearest_surfaces(pairs: list) -> None:
    """The nearest 2% of surfaces move a uniform 5-100 px at the rendered size (the step is sized with this
    renderer's focal length); far surfaces move less, so the flow is not one translation."""
    lo, hi = WIDE_MAX_DISPARITY_PX
    near, spread = [], []
    for p in pairs:
        speed = np.linalg.norm(p.flow, axis=-1)[p.valid]
        near.append(np.percentile(speed, 98))
        spread.append(np.percentile(speed, 5) < 0.8 * np.percentile(speed, 95))
    assert sum(spread) >= len(pairs) // 2  # depth-dependent (a view filled by one wall or box is near uniform)
    assert min(near) > 0.3 * lo and max(near) < 1.3 * hi
    assert max(near) - min(near) > 10.0  # a spread of baselines, not one


def test_camera_step_is_mostly_in_the_image_plane(pairs: list) -> None:
    """Sideways/vertical steps: the flow is near uniform in direction, unlike a flying camera's looming pairs."""
    for p in pairs:
        f = p.flow[p.valid]
        mean_dir = f.mean(0) / (np.linalg.norm(f.mean(0)) + 1e-9)
        along = (f @ mean_dir) / (np.linalg.norm(f, axis=1) + 1e-9)
        assert np.median(along) > 0.9


def test_same_seed_same_pair_and_distinct_from_parallax() -> None:
    a = generate_wide_baseline_pair(np.random.default_rng(4), H, W)
    b = generate_wide_baseline_pair(np.random.default_rng(4), H, W)
    c = generate_parallax_pair(np.random.default_rng(4), H, W)
    assert np.array_equal(a.img2, b.img2) and np.array_equal(a.flow, b.flow, equal_nan=True)
    assert np.array_equal(a.img1, c.img1)  # the same scene and first view from the same seed
    assert np.nanmedian(np.linalg.norm(a.flow, axis=-1)) > np.nanmedian(np.linalg.norm(c.flow, axis=-1))


def test_build_writes_its_own_shards(tmp_path: Path) -> None:
    paths = build_cache(tmp_path, 3, H, W, seed=5, shard_size=2, prefix=WIDE_PREFIX, **SMALL)
    assert [p.name for p in paths] == ["wide-48x64-s5-0000.npz", "wide-48x64-s5-0001.npz"]
    again = build_cache(tmp_path / "again", 3, H, W, seed=5, shard_size=2, prefix=WIDE_PREFIX, **SMALL)
    assert all(p.read_bytes() == q.read_bytes() for p, q in zip(paths, again))
    assert cache_sizes(tmp_path) == [] and cache_sizes(tmp_path, WIDE_PREFIX) == [(H, W)]
    assert load_cache(tmp_path, H, W, verbose=False) is None  # a parallax load never takes wide shards
    cache = load_cache(tmp_path, H, W, prefix=WIDE_PREFIX)
    assert cache is not None and len(cache) == 3
    with pytest.raises(ValueError, match="prefix 'video' is not one of parallax, wide"):
        build_cache(tmp_path, 1, H, W, seed=5, prefix="video", **SMALL)


@pytest.fixture(scope="module")
def wide_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wide")
    build_cache(out, 4, H, W, seed=2, shard_size=4, prefix=WIDE_PREFIX, **SMALL)
    return out


def test_stream_draws_wide_pairs_at_their_share(wide_cache: Path) -> None:
    stages = [Stage(10**9, H, W, 4.0, 2.0)]
    only = GeneratedBatches(stages, 4, seed=0, texture_count=4, wide_cache_dir=str(wide_cache), wide_fraction=1.0)
    x, gt, valid = next(iter(only))
    assert x.shape == (4, 6, H, W) and set(valid.unique().tolist()) == {0.0, 1.0}  # occlusion masks: cached pairs
    cache = load_cache(wide_cache, H, W, verbose=False, prefix=WIDE_PREFIX)
    speeds = np.sort([float(np.abs(cache.flow[k].astype(np.float32)).mean()) for k in range(len(cache))])
    drawn = np.sort(gt.abs().mean(dim=(1, 2, 3)).numpy())
    assert all(np.isclose(speeds, s, rtol=1e-3).any() for s in drawn)  # flips keep |flow|: each is a cached pair
    # off: the same stream as without the cache (the random number is not drawn)
    off = next(iter(GeneratedBatches(stages, 3, seed=0, texture_count=4, wide_cache_dir=str(wide_cache))))
    ref = next(iter(GeneratedBatches(stages, 3, seed=0, texture_count=4)))
    assert all(torch.equal(a, b) for a, b in zip(off, ref))
    # a share beside parallax and video: some of each over a few batches
    mixed = iter(GeneratedBatches(stages, 8, seed=1, texture_count=4, wide_cache_dir=str(wide_cache),
                                  wide_fraction=0.5))
    masked = [bool((v < 1).any()) for _ in range(4) for v in next(mixed)[2]]
    assert 0 < sum(masked) < len(masked)


def test_stream_and_config_check_the_shares(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture) -> None:
    from efn_pilot.model import train as tr

    stages = [Stage(10**9, H, W, 4.0, 2.0)]
    with pytest.raises(ValueError, match=r"wide_fraction must be in \[0, 1\]"):
        GeneratedBatches(stages, 2, seed=0, wide_fraction=1.5)
    with pytest.raises(ValueError, match=r"parallax_fraction \+ video_fraction \+ wide_fraction"):
        GeneratedBatches(stages, 2, seed=0, parallax_fraction=0.5, video_fraction=0.3, wide_fraction=0.3)
    with pytest.raises(ValueError, match=r"^wide_fraction: .*\[0, 1\]"):
        tr.TrainConfig(wide_fraction=-0.1)
    with pytest.raises(ValueError, match=r"^parallax_fraction \+ video_fraction \+ wide_fraction: .* over 1"):
        tr.TrainConfig(parallax_fraction=0.6, wide_fraction=0.6)
    with pytest.raises(ValueError, match=r"^wide_cache: .* folder path"):
        tr.TrainConfig(wide_cache=3)
    cfg_path = tmp_path / "train.yaml"
    cfg_path.write_text(
        f"seed: 9\nwide_cache: {tmp_path / 'wc'}\nwide_fraction: 0.1\nstages:\n"
        "  - {until_samples: 1000, height: 48, width: 64, max_fg_shift_px: 4.0, max_bg_shift_px: 2.0}\n")
    assert tr.main(["--config", str(cfg_path), "--build-wide-cache", "0"]) == 2
    assert "--build-wide-cache 0: need at least 1 pair" in capsys.readouterr().err
    calls = []
    monkeypatch.setattr(tr, "build_cache", lambda *a, **k: calls.append((a, k)) or [])
    assert tr.main(["--config", str(cfg_path), "--build-wide-cache", "12"]) == 0
    assert calls == [((str(tmp_path / "wc"), 12, 48, 64, 9), {"prefix": WIDE_PREFIX})]


def test_missing_wide_cache_warns_with_the_build_command(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    ds = GeneratedBatches([Stage(10**9, H, W, 4.0, 2.0)], 2, seed=0, texture_count=4,
                          wide_cache_dir=str(tmp_path / "absent"), wide_fraction=0.2)
    x, _, valid = next(iter(ds))
    assert x.shape == (2, 6, H, W) and bool((valid == 1).all())
    err = capsys.readouterr().err
    assert "no wide cache" in err and "--build-wide-cache" in err
