"""Random unsharp masking of training pairs (sharpen_fraction): crisper frames, the same motion, off = unchanged."""
from __future__ import annotations

import cv2
import numpy as np
import pytest
import torch

from efn_pilot.model.sharpen import SharpenParams, sharpen_pair, sharpness, unsharp
from efn_pilot.model.stream import GeneratedBatches, Stage
from efn_pilot.model.train import TrainConfig


def _smooth_texture(seed: int, h: int = 96, w: int = 128) -> np.ndarray:
    noise = np.random.default_rng(seed).integers(0, 256, (h, w, 3)).astype(np.uint8)
    blur = cv2.GaussianBlur(noise, (0, 0), 1.2).astype(np.float32)
    return np.clip((blur - blur.mean()) * 4 + 128, 0, 255).astype(np.uint8)  # smooth but full contrast


def test_unsharp_raises_sharpness_and_keeps_dtype_and_range() -> None:
    img = _smooth_texture(1)
    out = unsharp(img, 1.0, 1.0)
    assert out.dtype == np.uint8 and out.shape == img.shape
    assert sharpness(out) > 1.2 * sharpness(img)
    np.testing.assert_array_equal(unsharp(img, 1.0, 0.0), img)  # amount 0 is the identity


def test_both_frames_get_the_same_filter_so_a_translation_stays_exact() -> None:
    tex = _smooth_texture(2, 120, 160)
    a, b = tex[10:90, 10:130], tex[10:90, 13:133]  # b is a shifted 3 px left: flow (-3, 0) everywhere
    sa, sb = sharpen_pair(np.random.default_rng(4), a, b)
    assert not np.array_equal(sa, a)
    # away from the borders the sharpened second frame is the sharpened first one moved by the same 3 px
    inner = (slice(8, -8), slice(8, -8))
    np.testing.assert_array_equal(sa[inner][:, 3:], sb[inner][:, :-3])


def test_draws_stay_in_the_configured_ranges() -> None:
    rng = np.random.default_rng(0)
    img = _smooth_texture(3)
    fixed = SharpenParams(sigma_px=(1.0, 1.0), amount=(0.8, 0.8))
    np.testing.assert_array_equal(sharpen_pair(rng, img, img, fixed)[0], unsharp(img, 1.0, 0.8))
    base, cap = sharpness(img), max(sharpness(unsharp(img, s, 2.5)) for s in (0.7, 1.0, 1.5))
    for _ in range(5):  # the defaults: every draw crisper than the source, none past the strongest corner
        s = sharpness(sharpen_pair(rng, img, img)[0])
        assert base < s <= cap + 0.02
    with pytest.raises(ValueError, match="sigma_px"):
        SharpenParams(sigma_px=(0.0, 1.0))
    with pytest.raises(ValueError, match="amount"):
        SharpenParams(amount=(1.0, 0.5))


def test_stream_sharpens_only_when_on_and_off_leaves_it_unchanged() -> None:
    stages = [Stage(10**9, 48, 64, 5.0, 3.0)]
    plain = next(iter(GeneratedBatches(stages, 4, seed=1, texture_count=4)))
    off = next(iter(GeneratedBatches(stages, 4, seed=1, texture_count=4, sharpen_fraction=0.0)))
    assert all(torch.equal(p, q) for p, q in zip(plain, off))
    on = next(iter(GeneratedBatches(stages, 4, seed=1, texture_count=4, sharpen_fraction=1.0)))
    # the first pair is generated before any sharpen draw: the same label, crisper frames
    assert torch.equal(plain[1][0], on[1][0])
    first = [x[0, :3].permute(1, 2, 0).numpy().astype(np.uint8) for x in (plain[0], on[0])]
    assert sharpness(first[1]) > sharpness(first[0])
    with pytest.raises(ValueError, match="sharpen_fraction"):
        GeneratedBatches(stages, 4, seed=1, sharpen_fraction=1.5)


def test_sharpen_fraction_is_a_checked_training_key() -> None:
    assert TrainConfig().sharpen_fraction == 0.0
    assert TrainConfig(sharpen_fraction=0.5).sharpen_fraction == 0.5
    with pytest.raises(ValueError, match=r"sharpen_fraction: 2\.0 is not a share in \[0, 1\]"):
        TrainConfig(sharpen_fraction=2.0)


def test_calibration_sharpens_every_other_pair_reproducibly() -> None:
    from efn_pilot.model.quantize import calibration_frames

    plain = calibration_frames(4, seed=3, hw=(64, 96), sharpen_every=0)
    mixed = calibration_frames(4, seed=3, hw=(64, 96))
    again = calibration_frames(4, seed=3, hw=(64, 96))
    assert all(np.array_equal(a, b) for a, b in zip(mixed, again))  # seeded
    as_img = lambda x, i: x[0, 3 * i:3 * i + 3].transpose(1, 2, 0).astype(np.uint8)  # noqa: E731
    for k, (p, m) in enumerate(zip(plain, mixed)):
        if k % 2 == 0:  # sharpened, both frames alike
            assert sharpness(as_img(m, 0)) > sharpness(as_img(p, 0))
            assert sharpness(as_img(m, 1)) > sharpness(as_img(p, 1))
        else:
            np.testing.assert_array_equal(m, p)
