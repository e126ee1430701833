"""Small foreground objects (small_object_fraction): the share of objects drawn at thrown-object sizes."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from efn_pilot.model import generator
from efn_pilot.model.generator import SMALL_OBJECT_SIZE, GeneratorParams, generate_pair
from efn_pilot.model.textures import TextureBank
from efn_pilot.model.train import TrainConfig

H, W = 96, 128


def _pairs(params: GeneratorParams, n: int = 6) -> list:
    bank = TextureBank(np.random.default_rng(12), count=3, size=128)
    return [generate_pair(np.random.default_rng([31, i]), bank, H, W, params) for i in range(n)]


def _patch_sizes(params: GeneratorParams, monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Side px of every object patch the generator drew (the silhouette is drawn on it)."""
    sizes: list[int] = []
    real = generator._random_mask

    def spy(rng: np.random.Generator, size: int) -> np.ndarray:
        sizes.append(size)
        return real(rng, size)

    monkeypatch.setattr(generator, "_random_mask", spy)
    _pairs(params)
    monkeypatch.undo()
    return sizes


def test_small_objects_are_drawn_at_the_small_sizes(monkeypatch: pytest.MonkeyPatch) -> None:
    scale = min(H, W) * 1.5
    small = _patch_sizes(replace(GeneratorParams(), small_object_fraction=1.0), monkeypatch)
    regular = _patch_sizes(GeneratorParams(), monkeypatch)
    assert len(small) >= 12 and len(regular) >= 12
    lo, hi = SMALL_OBJECT_SIZE
    assert all(max(16, int(lo * scale)) <= s <= int(hi * scale) for s in small)  # 16 px is the generator's floor
    assert all(int(0.15 * scale) <= s <= int(0.7 * scale) for s in regular)
    assert np.median(small) < 0.5 * np.median(regular)
    half = _patch_sizes(replace(GeneratorParams(), small_object_fraction=0.5), monkeypatch)
    share = np.mean([s <= int(hi * scale) for s in half])
    assert 0.2 < share < 0.8  # about half of them (the regular range reaches down to 21 px here)


def test_small_object_fraction_zero_leaves_the_stream_unchanged() -> None:
    for a, b in zip(_pairs(GeneratorParams()), _pairs(replace(GeneratorParams(), small_object_fraction=0.0))):
        assert np.array_equal(a.img1, b.img1) and np.array_equal(a.flow, b.flow)
    for a, b in zip(_pairs(GeneratorParams()), _pairs(replace(GeneratorParams(), small_object_fraction=0.5))):
        if not np.array_equal(a.flow, b.flow):
            break
    else:
        pytest.fail("small_object_fraction 0.5 changed none of the pairs")


def test_small_object_fraction_is_a_checked_training_key() -> None:
    assert TrainConfig(small_object_fraction=0.2).small_object_fraction == 0.2
    with pytest.raises(ValueError, match=r"small_object_fraction: 1\.5 is not a share in \[0, 1\]"):
        TrainConfig(small_object_fraction=1.5)
