"""Textureless surfaces in the pair generator's texture bank: what they look like, their share, the config key."""
from __future__ import annotations

import numpy as np
import pytest

from efn_pilot.model.textures import TextureBank, flat_texture, make_texture


def _is_flat(tex: np.ndarray) -> bool:
    """No texture: neighbouring pixels differ by at most 1 grey level (a faint shading may remain)."""
    t = tex.astype(np.int16)
    return int(np.abs(np.diff(t, axis=0)).max()) <= 1 and int(np.abs(np.diff(t, axis=1)).max()) <= 1


def test_flat_texture_has_no_texture_and_covers_dark_bright_and_shaded():
    rng = np.random.default_rng(0)
    texs = [flat_texture(rng, 64) for _ in range(200)]
    assert all(t.shape == (64, 64, 3) and t.dtype == np.uint8 and _is_flat(t) for t in texs)
    means = np.array([t.mean() for t in texs])
    assert (means < 13).any() and (means > 242).any()  # near-black and near-white surfaces both occur
    spans = np.array([int(t.max()) - int(t.min()) for t in texs])
    assert (spans == 0).any() and (spans >= 5).any()  # plain and shaded
    assert not _is_flat(make_texture(np.random.default_rng(1), 64))  # procedural textures are not flat


def test_bank_draws_flat_surfaces_at_the_fraction_and_none_at_zero():
    bank = TextureBank(np.random.default_rng(2), count=3, size=32, flat_fraction=0.3)
    share = np.mean([_is_flat(bank.draw()) for _ in range(500)])
    assert 0.24 < share < 0.36
    plain = TextureBank(np.random.default_rng(2), count=3, size=32)
    same = TextureBank(np.random.default_rng(2), count=3, size=32, flat_fraction=0.0)
    assert all(np.array_equal(plain.draw(), same.draw()) for _ in range(20))  # 0 leaves the stream as it was
    with pytest.raises(ValueError, match="flat_fraction"):
        TextureBank(np.random.default_rng(2), count=1, size=32, flat_fraction=-0.1)


def test_stream_and_config_take_flat_fraction():
    torch = pytest.importorskip("torch")
    from efn_pilot.model.stream import GeneratedBatches, Stage
    from efn_pilot.model.train import TrainConfig

    stages = [Stage(10**9, 48, 64, 4.0, 2.0)]
    flat = GeneratedBatches(stages, 2, seed=0, texture_count=2, flat_fraction=1.0)
    plain = GeneratedBatches(stages, 2, seed=0, texture_count=2)
    x1, gt, _ = next(iter(flat))
    assert torch.equal(x1, next(iter(flat))[0]) and not torch.equal(x1, next(iter(plain))[0])
    assert torch.isfinite(gt).all()
    assert TrainConfig(flat_fraction=0.08).flat_fraction == 0.08
    with pytest.raises(ValueError, match=r"flat_fraction.*\[0, 1\]"):
        TrainConfig(flat_fraction=1.5)
    with pytest.raises(ValueError, match="flat_fraction"):
        GeneratedBatches(stages, 2, seed=0, flat_fraction=2.0)


def _object_pairs(object_flat_fraction: float, n: int = 6) -> list:
    from dataclasses import replace

    from efn_pilot.model.generator import GeneratorParams, generate_pair

    p = replace(GeneratorParams(), clean_fraction=1.0, min_objects=3, max_objects=4,
                object_flat_fraction=object_flat_fraction)
    bank = TextureBank(np.random.default_rng(5), count=3, size=128)
    return [generate_pair(np.random.default_rng([31, i]), bank, 96, 128, p) for i in range(n)]


def _flat_pixel_share(pairs: list) -> float:
    """Share of first-frame pixels whose 5x5 neighbourhood spans at most 3 grey levels (no texture)."""
    import cv2

    shares = []
    for pr in pairs:
        g = cv2.cvtColor(pr.img1, cv2.COLOR_BGR2GRAY).astype(np.float32)
        shares.append(float((cv2.dilate(g, np.ones((5, 5))) - cv2.erode(g, np.ones((5, 5))) <= 3).mean()))
    return float(np.mean(shares))


def test_object_flat_fraction_gives_textureless_objects_and_zero_changes_nothing():
    from dataclasses import replace

    from efn_pilot.model.generator import GeneratorParams, generate_pair
    from efn_pilot.model.train import TrainConfig

    bank = lambda: TextureBank(np.random.default_rng(5), count=3, size=128)  # noqa: E731
    a = generate_pair(np.random.default_rng(3), bank(), 96, 128, GeneratorParams())
    b = generate_pair(np.random.default_rng(3), bank(), 96, 128, replace(GeneratorParams(), object_flat_fraction=0.0))
    assert np.array_equal(a.img1, b.img1) and np.array_equal(a.flow, b.flow)
    every, none = _flat_pixel_share(_object_pairs(1.0)), _flat_pixel_share(_object_pairs(0.0))
    assert every > 0.05 and every > 3 * none  # measured 0.086 vs 0.013: the objects' insides lost their texture
    assert TrainConfig(object_flat_fraction=0.3).object_flat_fraction == 0.3
    with pytest.raises(ValueError, match=r"object_flat_fraction: 1\.5 is not a share in \[0, 1\]"):
        TrainConfig(object_flat_fraction=1.5)
