"""Coarse fusion: the speed-band weight, the blend, and the estimator that runs the whole frame at a chunk's size
on the same backend (real OpenCV DIS and onnxruntime backends)."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.backends.dis_backend import DisBackend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.coarse_fusion import CoarseFusedEstimator, CoarseFusion
from efn_pilot.estimator import FlowEstimator
from efn_pilot.types import ConfigError


def _speeds(*v: float) -> np.ndarray:
    return np.array([[[s, 0.0] for s in v]], np.float32)  # (1, n, 2) flows along x


def test_weight_ramps_across_the_band_in_work_px() -> None:
    fusion = CoarseFusion(12.0, 24.0)
    w = fusion.weight(_speeds(0, 12, 18, 24, 40))[0, :, 0]
    assert w.tolist() == [0.0, 0.0, 0.5, 1.0, 1.0]
    # a frame twice the work size: its px are half a work px each, so 36 output px = 18 work px
    assert fusion.weight(_speeds(36), px_scale=0.5)[0, 0, 0] == pytest.approx(0.5)
    # direction does not matter, only the speed
    assert fusion.weight(np.array([[[0.0, -18.0], [-12.7279, 12.7279]]], np.float32))[0, :, 0] == pytest.approx(
        [0.5, 0.5], abs=1e-4)


def test_fuse_keeps_each_pass_outside_the_band() -> None:
    fusion = CoarseFusion()
    fine, fine_unc = _speeds(5, 10, 20), np.full((1, 3, 2), 0.5, np.float32)
    coarse, coarse_unc = _speeds(6, 30, 18), np.full((1, 3, 2), 2.0, np.float32)
    flow, unc = fusion.fuse(fine, fine_unc, coarse, coarse_unc)
    assert flow[0, 0].tolist() == [5.0, 0.0]  # coarse slow: chunks alone
    assert flow[0, 1].tolist() == [30.0, 0.0] and unc[0, 1].tolist() == [2.0, 2.0]  # coarse fast: coarse alone
    assert flow[0, 2, 0] == pytest.approx(20 + 0.5 * (18 - 20)) and unc[0, 2, 0] == pytest.approx(1.25)
    assert flow.dtype == unc.dtype == np.float32
    with pytest.raises(ValueError, match="shapes differ"):
        fusion.fuse(fine, fine_unc, coarse[:, :2], coarse_unc[:, :2])


@pytest.mark.parametrize("lo, hi", [(24.0, 12.0), (-1.0, 5.0), (3.0, float("inf")), (5.0, 5.0)])
def test_a_bad_band_is_a_config_error(lo: float, hi: float) -> None:
    with pytest.raises(ConfigError, match="blend_lo_px < blend_hi_px"):
        CoarseFusion(lo, hi)


def _textured_pair(shift_px: float, h: int = 192, w: int = 256) -> tuple[np.ndarray, np.ndarray]:
    """A smooth random texture and its copy shifted by shift_px along x (frame2(x + d) = frame1(x))."""
    rng = np.random.default_rng(0)
    noise = cv2.GaussianBlur(rng.uniform(0, 255, (h, w + 64)).astype(np.float32), (0, 0), 8.0)
    noise = cv2.normalize(noise, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    img = cv2.merge([noise, noise[:, ::-1], noise[::-1]])
    moved = cv2.warpAffine(img, np.float32([[1, 0, shift_px], [0, 1, 0]]), (w + 64, h), borderMode=cv2.BORDER_REFLECT)
    return np.ascontiguousarray(img[:, 32:32 + w]), np.ascontiguousarray(moved[:, 32:32 + w])


class _Spy:
    """Wraps a backend and records the batch shapes it is given."""

    def __init__(self, inner) -> None:
        self.inner, self.shapes = inner, []
        self.name, self.input_shape = inner.name, inner.input_shape
        self.size_multiple_px = getattr(inner, "size_multiple_px", 16)

    def infer(self, batch: np.ndarray):
        self.shapes.append(batch.shape)
        return self.inner.infer(batch)


def test_estimator_runs_the_whole_frame_at_the_chunk_size_and_blends_by_its_speed() -> None:
    spy = _Spy(DisBackend("medium"))
    fine = FlowEstimator(spy, ChunkLayout(2, 2))
    est = CoarseFusedEstimator(fine)
    for shift, coarse_share in ((3.0, 0.0), (40.0, 1.0)):
        a, b = _textured_pair(shift)
        spy.shapes.clear()
        flow, unc = est.estimate(a, b)
        assert spy.shapes == [(4, 96, 128, 6), (1, 96, 128, 6)]  # four chunks, then the frame at a chunk's size
        chunks, _ = fine.estimate(a, b)
        coarse, _ = est._coarse[(96, 128)].estimate(a, b)
        want = chunks + CoarseFusion().weight(coarse) * (coarse - chunks)
        assert np.array_equal(flow, want.astype(np.float32)) and flow.shape == (192, 256, 2)
        w = CoarseFusion().weight(coarse)
        assert np.median(w) == coarse_share  # the frame border, where content enters, aside
    # a 40 px shift: the coarse pass sees 20 px and finds it; the fused flow is about the true motion
    inner = np.s_[16:-16, 48:-48]
    assert np.median(np.abs(flow[inner][..., 0] - 40.0)) < 2.0
    # onto a grid: both passes box-averaged there, then fused (the behaviours see only the grid)
    small, small_unc = est.estimate(a, b, out_hw=(24, 32))
    cf, cu = est._coarse[(96, 128)].estimate(a, b, out_hw=(24, 32))
    ff, fu = fine.estimate(a, b, out_hw=(24, 32))
    assert small.shape == (24, 32, 2) and np.array_equal(small, CoarseFusion().fuse(ff, fu, cf, cu)[0])
    assert np.median(np.abs(small[4:-4, 12:-12, 0] - 40.0)) < 2.0


def test_estimator_with_a_work_size_measures_the_band_in_work_px(tmp_path: Path) -> None:
    """A 960x704 input at work size 480x352: chunks of 176x240, the coarse pass at 176x240, px_scale 0.5."""
    pytest.importorskip("onnxruntime")
    from efn_pilot.backends import make_backend
    from model_fixtures import conv_stack_model

    backend = _Spy(make_backend("onnx", str(conv_stack_model(tmp_path / "m.onnx", kernels=(3,))), 1))
    est = CoarseFusedEstimator(FlowEstimator(backend, ChunkLayout(2, 2), (352, 480)))
    rng = np.random.default_rng(1)
    a, b = (rng.integers(0, 255, (704, 960, 3), dtype=np.uint8) for _ in range(2))
    flow, unc = est.estimate(a, b)
    assert flow.shape == unc.shape == (704, 960, 2)
    assert backend.shapes == [(4, 176, 240, 6), (1, 176, 240, 6)]
    assert list(est._coarse) == [(176, 240)]
    fine, fine_unc = est.fine.estimate(a, b)
    coarse, coarse_unc = est._coarse[(176, 240)].estimate(a, b)
    want, _ = CoarseFusion().fuse(fine, fine_unc, coarse, coarse_unc, px_scale=0.5)
    assert np.array_equal(flow, want)


def test_tflite_batch_one_sibling_gives_the_same_flow(tmp_path: Path) -> None:
    pytest.importorskip("ai_edge_litert")
    from efn_pilot.backends.tflite_backend import TfliteBackend
    from efn_pilot.coarse_fusion import coarse_backend_for
    from efn_pilot.types import ModelError
    from model_fixtures import tflite_pointwise_model

    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=2, shape=(4, 32, 48))
    four = TfliteBackend(path, 1)
    one = coarse_backend_for(four)
    assert isinstance(one, TfliteBackend) and one.input_shape == (1, 32, 48, 6) and one.name.endswith("-b1")
    x = np.random.default_rng(3).integers(0, 256, (1, 32, 48, 6), dtype=np.uint8)
    f1, u1 = one.infer(x)
    f4, u4 = four.infer(x)  # zero-padded to a batch of four
    assert np.array_equal(f1, f4) and np.array_equal(u1, u4)
    assert coarse_backend_for(one) is None and coarse_backend_for(DisBackend("fast")) is None
    with pytest.raises(ModelError, match="batch 0 is not in"):
        TfliteBackend(path, 1, batch=0)


def test_daemon_perception_with_coarse_pass(tmp_path: Path) -> None:
    pytest.importorskip("onnxruntime")
    from efn_pilot.estimator import PerceptionParams, make_perception
    from efn_pilot.types import Frame
    from model_fixtures import pointwise_model

    path = pointwise_model(tmp_path / "m.onnx")
    base = dict(backend="onnx", model_path=str(path), chunks="2x2", threads=1, work_width=160, work_height=96,
                flow_grid_width_px=40)
    plain = make_perception(PerceptionParams(**base))
    fused = make_perception(PerceptionParams(**base, coarse_pass=True, coarse_blend_lo_px=2.0,
                                             coarse_blend_hi_px=6.0))
    assert isinstance(fused.estimator, CoarseFusedEstimator) and fused.estimator.fusion == CoarseFusion(2.0, 6.0)
    rng = np.random.default_rng(4)
    a, b = (rng.integers(0, 255, (192, 320, 3), dtype=np.uint8) for _ in range(2))
    ff_plain = plain.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    ff = fused.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    assert ff.shape == ff_plain.shape and set(ff.meta["timings_ms"]) == {"chunk", "infer", "stitch"}
    assert not np.array_equal(ff.flow, ff_plain.flow)  # the coarse pass took over where it moves fast
    with pytest.raises(ConfigError, match="coarse_blend_lo_px 6.0 must be below perception.coarse_blend_hi_px 6.0"):
        make_perception(PerceptionParams(**base, coarse_pass=True, coarse_blend_lo_px=6.0, coarse_blend_hi_px=6.0))
    dis = make_perception(PerceptionParams(backend="dis", coarse_pass=True))  # DIS runs whole frames already
    assert not isinstance(dis.estimator, CoarseFusedEstimator)
