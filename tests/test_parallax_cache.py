"""Rendered parallax pair cache: seeded build, resume, load, flip-consistent sampling, and the training-stream mix."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model.parallax_cache import (  # noqa: E402
    ParallaxAugment,
    ParallaxCache,
    build_cache,
    cache_sizes,
    load_cache,
    sample_parallax,
)
from efn_pilot.model.stream import GeneratedBatches, Stage  # noqa: E402

H, W = 48, 64
SMALL = dict(texture_count=4, texture_size=64, progress=False)  # cheap banks: these tests are about the plumbing


@pytest.fixture(scope="module")
def small_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """6 rendered 48x64 pairs in shards of 4 (so the last shard is short), built once for the module."""
    out = tmp_path_factory.mktemp("cache")
    build_cache(out, 6, H, W, seed=3, shard_size=4, **SMALL)
    return out


def test_build_is_seeded_and_byte_identical(small_cache: Path, tmp_path: Path) -> None:
    again = build_cache(tmp_path, 6, H, W, seed=3, shard_size=4, **SMALL)
    assert [p.name for p in again] == ["parallax-48x64-s3-0000.npz", "parallax-48x64-s3-0001.npz"]
    for p in again:
        assert p.read_bytes() == (small_cache / p.name).read_bytes()
    assert not list(tmp_path.glob("*.tmp"))


def test_build_resumes_skipping_complete_shards(small_cache: Path, tmp_path: Path) -> None:
    first = build_cache(tmp_path, 6, H, W, seed=3, shard_size=4, **SMALL)
    stamp = first[0].stat().st_mtime_ns
    first[1].write_bytes(b"not a zip")  # an interrupted or damaged shard
    build_cache(tmp_path, 6, H, W, seed=3, shard_size=4, **SMALL)
    assert first[0].stat().st_mtime_ns == stamp  # complete: not rewritten
    assert first[1].read_bytes() == (small_cache / first[1].name).read_bytes()  # rebuilt, same bytes
    # asking for more pairs re-renders the short last shard and adds one; shard 0 is still kept
    more = build_cache(tmp_path, 10, H, W, seed=3, shard_size=4, **SMALL)
    assert len(more) == 3 and first[0].stat().st_mtime_ns == stamp
    assert len(load_cache(tmp_path, H, W)) == 10


def test_load_returns_stacked_arrays(small_cache: Path, capsys: pytest.CaptureFixture) -> None:
    cache = load_cache(small_cache, H, W)
    assert cache is not None and len(cache) == 6 and (cache.height, cache.width) == (H, W)
    assert cache.img1.shape == cache.img2.shape == (6, H, W, 3) and cache.img1.dtype == np.uint8
    assert cache.flow.shape == (6, H, W, 2) and cache.flow.dtype == np.float16
    assert cache.valid.shape == (6, H, W) and cache.valid.dtype == bool
    assert np.isfinite(cache.flow.astype(np.float32)).all() and 0.3 < cache.valid.mean() < 1.0
    assert cache_sizes(small_cache) == [(H, W)]
    assert load_cache(small_cache, 96, 128) is None
    assert "no 96x128 shards" in capsys.readouterr().err


def _shifted_cache(dx: int, dy: int) -> ParallaxCache:
    """One synthetic pair: img2 is img1 moved by (dx, dy) px, so the flow is that constant everywhere."""
    rng = np.random.default_rng(0)
    img1 = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    img2 = np.roll(img1, (dy, dx), axis=(0, 1))  # img2[y + dy, x + dx] = img1[y, x]
    flow = np.broadcast_to(np.array([dx, dy], np.float16), (H, W, 2)).copy()
    valid = np.ones((H, W), bool)
    valid[:, :5] = False  # a marked band on the left, to see that the mask flips with the images
    return ParallaxCache(img1[None], img2[None], flow[None], valid[None], files=[])


def test_sampler_flips_keep_flow_consistent_with_images() -> None:
    dx, dy = 3, -2
    cache = _shifted_cache(dx, dy)
    geometric_only = ParallaxAugment(max_gain=0.0, max_bias=0.0, frame_change=0.0, noise_max=0.0)
    rng = np.random.default_rng(1)
    signs = set()
    for _ in range(24):
        p = sample_parallax(rng, cache, aug=geometric_only)
        assert p.img1.dtype == np.uint8 and p.flow.dtype == np.float32 and p.valid.dtype == bool
        fx, fy = int(p.flow[0, 0, 0]), int(p.flow[0, 0, 1])
        assert (abs(fx), abs(fy)) == (abs(dx), abs(dy)) and np.all(p.flow == p.flow[0, 0])
        signs.add((fx, fy))
        # warping img2 back by the returned flow gives img1 in the interior
        m = 4
        ys, xs = np.mgrid[m:H - m, m:W - m]
        np.testing.assert_array_equal(p.img2[ys + fy, xs + fx], p.img1[ys, xs])
        band = p.valid[:, :5] if fx > 0 else p.valid[:, -5:]  # horizontal flip <=> x flow changed sign
        assert not band.any() and p.valid.sum() == H * (W - 5)
    assert len(signs) == 4  # every flip combination came up


def test_sampler_photometric_and_crop() -> None:
    cache = _shifted_cache(2, 1)
    p = sample_parallax(np.random.default_rng(2), cache, 32, 48)
    assert p.img1.shape == (32, 48, 3) and p.flow.shape == (32, 48, 2) and p.valid.shape == (32, 48)
    assert not np.array_equal(p.img1, cache.img1[0, 8:40, 8:56])  # photometric change / channel order applied
    with pytest.raises(ValueError, match="does not fit"):
        sample_parallax(np.random.default_rng(2), cache, 64, 64)


def _first_batch(ds: GeneratedBatches) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    return next(iter(ds))


def test_stream_with_parallax_yields_masks(small_cache: Path) -> None:
    stages = [Stage(10**9, H, W, 4.0, 2.0)]
    ds = GeneratedBatches(stages, 4, seed=0, texture_count=4, parallax_cache_dir=str(small_cache),
                          parallax_fraction=1.0)
    x, gt, valid = _first_batch(ds)
    assert x.shape == (4, 6, H, W) and gt.shape == (4, 2, H, W) and valid.shape == (4, 1, H, W)
    assert valid.dtype == torch.float32 and set(valid.unique().tolist()) == {0.0, 1.0}
    x2, gt2, valid2 = _first_batch(ds)  # deterministic given seed and start_samples
    assert torch.equal(x, x2) and torch.equal(gt, gt2) and torch.equal(valid, valid2)
    # a smaller stage takes centre crops of the cache
    x, gt, valid = _first_batch(GeneratedBatches([Stage(10**9, 32, 48, 4.0, 2.0)], 2, seed=0, texture_count=4,
                                                 parallax_cache_dir=str(small_cache), parallax_fraction=1.0))
    assert x.shape == (2, 6, 32, 48) and valid.shape == (2, 1, 32, 48)


def test_stream_without_parallax_is_all_valid_and_unchanged(small_cache: Path, capsys: pytest.CaptureFixture) -> None:
    stages = [Stage(10**9, H, W, 4.0, 2.0)]
    off = _first_batch(GeneratedBatches(stages, 3, seed=0, texture_count=4, parallax_cache_dir=str(small_cache)))
    assert off[2].shape == (3, 1, H, W) and bool((off[2] == 1).all())
    # a stage larger than the cache: generated pairs only, said once, same stream as with the mix off
    big = [Stage(10**9, 64, 80, 4.0, 2.0)]
    x, _, valid = _first_batch(GeneratedBatches(big, 2, seed=0, texture_count=4,
                                                parallax_cache_dir=str(small_cache), parallax_fraction=0.5))
    assert bool((valid == 1).all()) and "smaller than the 64x80 px stage" in capsys.readouterr().err
    ref, _, _ = _first_batch(GeneratedBatches(big, 2, seed=0, texture_count=4))
    assert torch.equal(x, ref)


def test_resumed_stream_takes_the_cache_size_of_the_stages_still_ahead(small_cache: Path, tmp_path: Path,
                                                                      capsys: pytest.CaptureFixture) -> None:
    """With shards of two sizes present, a run resumed after its large stage is served the small shards at their
    own size, not centre crops of the large ones; before that stage it still takes the large ones."""
    from efn_pilot.model.stream import stages_ahead

    both = tmp_path / "both"
    both.mkdir()
    for p in small_cache.glob("*.npz"):
        (both / p.name).write_bytes(p.read_bytes())
    build_cache(both, 4, 32, 48, seed=3, shard_size=4, **SMALL)
    assert cache_sizes(both) == [(32, 48), (H, W)]
    stages = [Stage(100, H, W, 4.0, 2.0), Stage(10**9, 32, 48, 4.0, 2.0)]
    assert stages_ahead(stages, 0) == stages and stages_ahead(stages, 100) == stages[1:]
    assert stages_ahead(stages, 10**10) == stages[1:]

    def served(start: int) -> str:
        capsys.readouterr()
        ds = GeneratedBatches(stages, 2, seed=0, start_samples=start, texture_count=4,
                              parallax_cache_dir=str(both), parallax_fraction=1.0)
        x, _, _ = _first_batch(ds)
        assert x.shape[-2:] == ((H, W) if start < 100 else (32, 48))
        return capsys.readouterr().err

    assert f"pairs of {H}x{W} px" in served(0)
    after = served(100)
    assert "pairs of 32x48 px" in after and f"{H}x{W} px" not in after


def test_missing_cache_warns_and_still_yields(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    ds = GeneratedBatches([Stage(10**9, H, W, 4.0, 2.0)], 2, seed=0, texture_count=4,
                          parallax_cache_dir=str(tmp_path / "absent"), parallax_fraction=0.5)
    x, gt, valid = _first_batch(ds)
    assert x.shape == (2, 6, H, W) and bool((valid == 1).all())
    err = capsys.readouterr().err
    assert err.count("warning:") == 1 and "no parallax cache" in err and "--build-parallax-cache" in err


def test_train_config_checks_fraction_and_build_flag(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture) -> None:
    from efn_pilot.model import train as tr

    with pytest.raises(ValueError, match=r"parallax_fraction.*\[0, 1\]"):
        tr.TrainConfig(parallax_fraction=1.5)
    cfg_path = tmp_path / "train.yaml"
    cfg_path.write_text(
        f"seed: 7\nparallax_cache: {tmp_path / 'pc'}\nparallax_fraction: 0.15\nstages:\n"
        "  - {until_samples: 100, height: 32, width: 48, max_fg_shift_px: 4.0, max_bg_shift_px: 2.0}\n"
        "  - {until_samples: 1000, height: 48, width: 64, max_fg_shift_px: 4.0, max_bg_shift_px: 2.0}\n")
    assert tr.main(["--config", str(cfg_path), "--set", "parallax_fraction=2"]) == 2
    assert "parallax_fraction" in capsys.readouterr().err
    calls = []
    monkeypatch.setattr(tr, "build_cache", lambda *a, **k: calls.append(a) or [])
    assert tr.main(["--config", str(cfg_path), "--build-parallax-cache", "30"]) == 0
    assert calls == [(str(tmp_path / "pc"), 30, 48, 64, 7)]  # the last stage's size, the config's seed


def test_train_step_with_parallax_mix(small_cache: Path, tmp_path: Path) -> None:
    from efn_pilot.model import train as tr

    cfg = tr.TrainConfig(batch_size=2, total_samples=2, threads=1, workers=0, bf16=False, log_every=1,
                         run_dir=str(tmp_path / "run"), shipped_checkpoint=str(tmp_path / "ship.pt"),
                         dev_pairs=str(tmp_path / "none.csv"), width=8,
                         stages=[{"until_samples": 10**9, "height": H, "width": W,
                                  "max_fg_shift_px": 4.0, "max_bg_shift_px": 2.0}],
                         parallax_cache=str(small_cache), parallax_fraction=1.0)
    metrics = tr.train(cfg, resume=False)
    assert metrics["samples"] == 2 and np.isfinite(metrics["loss"]) and np.isfinite(metrics["train_epe"])
