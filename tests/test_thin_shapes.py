"""Thin foreground silhouettes (thin_fraction): chair-like frames and bars, with exact flow like every layer."""
from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from efn_pilot.model.generator import GeneratorParams, _random_mask, _thin_mask, generate_pair
from efn_pilot.model.textures import TextureBank
from efn_pilot.model.train import TrainConfig

H, W = 96, 128


def _pairs(params: GeneratorParams, n: int = 5) -> list:
    bank = TextureBank(np.random.default_rng(12), count=3, size=128)
    return [generate_pair(np.random.default_rng([21, i]), bank, H, W, params) for i in range(n)]


def _surviving_erosion(mask: np.ndarray, radius_px: int) -> float:
    """Share of the silhouette left after eroding it by radius_px: near 0 for bars thinner than 2*radius."""
    k = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius_px + 1, 2 * radius_px + 1))
    on = mask > 0.5
    return float((cv2.erode(on.astype(np.uint8), k) > 0).sum() / max(on.sum(), 1))


def test_thin_masks_are_thin_and_touch_the_centre() -> None:
    size = 160
    thin = [_thin_mask(np.random.default_rng(s), size) for s in range(40)]
    compact = [_random_mask(np.random.default_rng(s), size) for s in range(40)]
    for m in thin:
        assert m.shape == (size, size) and m.dtype == np.float32
        assert m[size // 2 - 3:size // 2 + 4, size // 2 - 3:size // 2 + 4].max() > 0.5  # placed where aimed
    # eroding by 8 px (bars are at most 8% of 160 = 12.8 px wide) leaves little of the thin shapes
    thin_left = np.median([_surviving_erosion(m, 8) for m in thin])
    compact_left = np.median([_surviving_erosion(m, 8) for m in compact])
    assert thin_left < 0.05 and compact_left > 0.15  # measured: 0.003 and 0.23
    assert np.median([(m > 0.5).mean() for m in thin]) < 0.5 * np.median([(m > 0.5).mean() for m in compact])


def test_thin_fraction_zero_leaves_the_stream_unchanged() -> None:
    for a, b in zip(_pairs(GeneratorParams()), _pairs(replace(GeneratorParams(), thin_fraction=0.0))):
        assert np.array_equal(a.img1, b.img1) and np.array_equal(a.flow, b.flow)


def test_thin_objects_move_with_exact_flow() -> None:
    """Clean pairs made only of thin objects: img2 sampled at p + flow(p) matches img1 wherever the target is
    inside the frame and no object edge is near (interpolation error only)."""
    p = replace(GeneratorParams(), thin_fraction=1.0, clean_fraction=1.0, min_objects=4, max_objects=6,
                max_fg_shift_px=10.0, max_bg_shift_px=4.0)
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    plain = _pairs(replace(p, thin_fraction=0.0))
    for pair, base in zip(_pairs(p), plain):
        assert not np.array_equal(pair.img1, base.img1)  # the silhouettes did change
        mx, my = xx + pair.flow[..., 0], yy + pair.flow[..., 1]
        back = cv2.remap(pair.img2.astype(np.float32), mx, my, cv2.INTER_LINEAR)
        inside = (mx >= 0) & (mx <= W - 1) & (my >= 0) & (my <= H - 1)
        err = np.abs(back - pair.img1.astype(np.float32)).mean(-1)
        assert np.median(err[inside]) < 3.0


def test_thin_fraction_is_a_checked_training_key() -> None:
    assert TrainConfig(thin_fraction=0.25).thin_fraction == 0.25
    with pytest.raises(ValueError, match=r"thin_fraction: -0\.1 is not a share in \[0, 1\]"):
        TrainConfig(thin_fraction=-0.1)
