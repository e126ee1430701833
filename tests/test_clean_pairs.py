"""Clean generated pairs (clean_fraction): no blur, noise or photometric change, the same geometry and flow."""
from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np
import pytest

from efn_pilot.model.generator import GeneratorParams, generate_pair
from efn_pilot.model.textures import TextureBank

H, W = 64, 96


def _pairs(params: GeneratorParams, n: int = 6) -> list:
    """n pairs, each from its own seeded generator: a clean pair draws fewer numbers than a degraded one."""
    bank = TextureBank(np.random.default_rng(12), count=3, size=128)
    return [generate_pair(np.random.default_rng([11, i]), bank, H, W, params) for i in range(n)]


def _constancy_error(pair) -> float:
    """Median |img1(p) - img2(p + flow(p))| over pixels whose target stays in the frame (0-255 units)."""
    yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
    mx, my = xx + pair.flow[..., 0], yy + pair.flow[..., 1]
    back = cv2.remap(pair.img2.astype(np.float32), mx, my, cv2.INTER_LINEAR)
    inside = (mx >= 0) & (mx <= W - 1) & (my >= 0) & (my <= H - 1)
    return float(np.median(np.abs(back - pair.img1.astype(np.float32)).mean(-1)[inside]))


def test_clean_pairs_keep_the_flow_and_drop_the_degradations() -> None:
    small = replace(GeneratorParams(), max_fg_shift_px=6.0, max_bg_shift_px=4.0, min_objects=0, max_objects=0,
                    noise_max=8.0, photometric=0.2)
    degraded, clean = _pairs(small), _pairs(replace(small, clean_fraction=1.0))
    for d, c in zip(degraded, clean):
        assert np.array_equal(d.flow, c.flow)  # the clean draw comes after every geometric draw
        assert c.img1.dtype == np.uint8 and c.img1.shape == (H, W, 3)
    # brightness constancy holds on clean pairs (interpolation error only), not under noise and gain/bias changes
    assert np.median([_constancy_error(c) for c in clean]) < 0.5 * np.median([_constancy_error(d) for d in degraded])


def test_clean_fraction_zero_leaves_the_stream_unchanged() -> None:
    a, b = _pairs(GeneratorParams()), _pairs(replace(GeneratorParams(), clean_fraction=0.0))
    for x, y in zip(a, b):
        assert np.array_equal(x.img1, y.img1) and np.array_equal(x.img2, y.img2) and np.array_equal(x.flow, y.flow)


def test_clean_fraction_is_a_checked_training_key() -> None:
    pytest.importorskip("torch")
    from efn_pilot.model.train import TrainConfig

    assert TrainConfig(clean_fraction=0.5).clean_fraction == 0.5
    with pytest.raises(ValueError, match=r"clean_fraction: 1\.5 is not a share in \[0, 1\]"):
        TrainConfig(clean_fraction=1.5)
