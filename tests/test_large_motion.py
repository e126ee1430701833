"""The generator's large-motion tail, the loss's label clamp and the curriculum stage checks that carry them."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from efn_pilot.model.generator import GeneratorParams, generate_pair
from efn_pilot.model.textures import TextureBank

H, W = 64, 80


def _background_shifts(params: GeneratorParams, n: int = 120) -> np.ndarray:
    """Translation magnitudes (px) of the background alone: without rotation, zoom or foreground objects its flow
    is the drawn translation at every pixel."""
    p = replace(params, min_objects=0, max_objects=0, max_bg_rot_deg=0.0, max_bg_scale=0.0)
    rng = np.random.default_rng(3)
    bank = TextureBank(np.random.default_rng(4), count=2, size=64)
    out = []
    for _ in range(n):
        f = generate_pair(rng, bank, H, W, p).flow
        out.append(np.linalg.norm(f[H // 2, W // 2]))
    return np.array(out)


def test_tail_moves_layers_between_the_cap_and_its_maximum():
    base = replace(GeneratorParams(), max_bg_shift_px=10.0)
    capped = _background_shifts(base)
    assert capped.max() <= 10.0 + 1e-3  # the heavy tail is capped
    tail = _background_shifts(replace(base, large_shift_fraction=1.0, max_large_shift_px=60.0))
    assert tail.min() >= 10.0 - 1e-3 and tail.max() <= 60.0 + 1e-3
    assert np.percentile(tail, 90) > 45.0  # uniform in [10, 60]: the top of the range does occur
    some = _background_shifts(replace(base, large_shift_fraction=0.3, max_large_shift_px=60.0), n=300)
    assert 0.15 < np.mean(some > 10.0 + 1e-3) < 0.33  # about that share of draws come from the tail


def test_tail_off_leaves_the_stream_unchanged():
    bank_a = TextureBank(np.random.default_rng(5), count=3, size=64)
    bank_b = TextureBank(np.random.default_rng(5), count=3, size=64)
    ra, rb = np.random.default_rng(6), np.random.default_rng(6)
    off = replace(GeneratorParams(), large_shift_fraction=0.0, max_large_shift_px=90.0)
    for _ in range(5):
        a, b = generate_pair(ra, bank_a, H, W), generate_pair(rb, bank_b, H, W, off)
        assert np.array_equal(a.flow, b.flow) and np.array_equal(a.img2, b.img2)


def test_label_clamp_is_a_loss_parameter():
    torch = pytest.importorskip("torch")
    from efn_pilot.model.loss import multiscale_loss

    gt = torch.full((1, 2, 16, 16), 100.0)
    outs = [torch.cat([torch.full((1, 2, s, s), 100.0), torch.zeros(1, 2, s, s)], 1) for s in (4, 8, 16)]
    _, clamped = multiscale_loss(outs, gt)  # default clamp 50 px: a correct 100 px prediction is penalised
    _, wide = multiscale_loss(outs, gt, label_clip_px=120.0)
    assert clamped["l1"] == pytest.approx(50.0 * (0.125 + 0.25 + 0.5), rel=1e-5)
    assert wide["l1"] == pytest.approx(0.0, abs=1e-6)


def test_config_checks_the_clamp_and_the_stage_keys():
    pytest.importorskip("torch")
    from efn_pilot.model.train import TrainConfig

    ok = {"until_samples": 10, "height": 64, "width": 80, "max_fg_shift_px": 5.0, "max_bg_shift_px": 2.0}
    st = TrainConfig(stages=[{**ok, "large_shift_fraction": 0.2, "max_large_shift_px": 70.0}]).stage_list()[0]
    assert (st.large_shift_fraction, st.max_large_shift_px) == (0.2, 70.0)
    with pytest.raises(ValueError, match="label_clip_px"):
        TrainConfig(label_clip_px=0.0)
    with pytest.raises(ValueError, match=r"stages\[0\].*allowed keys"):
        TrainConfig(stages=[{**ok, "max_shift": 3.0}]).stage_list()
    with pytest.raises(ValueError, match=r"stages\[0\].large_shift_fraction"):
        TrainConfig(stages=[{**ok, "large_shift_fraction": 1.5}]).stage_list()
    with pytest.raises(ValueError, match=r"stages\[0\]: height/width"):
        TrainConfig(stages=[{**ok, "height": 60}]).stage_list()


def test_stream_passes_the_tail_to_the_generator():
    pytest.importorskip("torch")
    from efn_pilot.model.stream import GeneratedBatches, Stage

    def max_flow(stage: Stage) -> float:
        batches = iter(GeneratedBatches([stage], 4, seed=0, texture_count=3))
        return float(max(next(batches)[1].abs().max() for _ in range(3)))

    assert max_flow(Stage(10**9, H, W, 3.0, 2.0)) < 12.0  # caps 3/2 px (+ rotation/zoom of small layers)
    assert max_flow(Stage(10**9, H, W, 3.0, 2.0, large_shift_fraction=1.0, max_large_shift_px=60.0)) > 25.0


def test_layers_are_warped_only_inside_their_footprint_with_the_same_result():
    """The generator warps each layer inside the box its patch can touch; the full-frame warp has nothing outside
    that box and the same pixels inside it (OpenCV's fixed-point taps may differ by a grey level)."""
    import cv2

    from efn_pilot.model.generator import _affine_about, _footprint, _random_mask, _warp, _warp_box

    rng = np.random.default_rng(8)
    h, w = 96, 128
    for _ in range(40):
        size = int(rng.integers(16, 90))
        mask = _random_mask(rng, size)
        patch = rng.integers(0, 256, (size, size, 3), dtype=np.uint8)
        cx, cy = rng.uniform(-0.2, 1.2) * w, rng.uniform(-0.2, 1.2) * h
        m = _affine_about(size / 2, size / 2, rng.uniform(0, 360), rng.uniform(0.6, 1.3), cx - size / 2, cy - size / 2)
        full_a = _warp(mask, m, w, h, cv2.BORDER_CONSTANT)
        box = _footprint(m, size, w, h)
        if box is None:
            assert full_a.max() == 0.0
            continue
        x0, y0, x1, y1 = box
        outside = full_a.copy()
        outside[y0:y1, x0:x1] = 0.0
        assert outside.max() == 0.0  # the box holds the whole silhouette
        a = _warp_box(mask, m, box, cv2.BORDER_CONSTANT)
        c = _warp_box(patch, m, box, cv2.BORDER_REFLECT).astype(np.float32)
        full_c = _warp(patch, m, w, h, cv2.BORDER_REFLECT).astype(np.float32)
        assert np.abs(a - full_a[y0:y1, x0:x1]).max() < 2e-2
        inside = a > 0.01
        if inside.any():
            assert np.abs(c - full_c[y0:y1, x0:x1])[inside].max() <= 1.0
