"""Warp refinement: the gate, the backward warp, and the estimator that runs the chunks again on frame 2 warped by
the first flow (real OpenCV DIS and onnxruntime backends, the shipped int8 model)."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.backends.dis_backend import DisBackend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator
from efn_pilot.types import ConfigError
from efn_pilot.warp_refine import WarpRefinedEstimator, WarpRefinement, pixel_grid, scale_xy, warp_backward

REPO = Path(__file__).resolve().parents[1]
SHIPPED_ONNX = REPO / "models" / "edgeflownet-int8.onnx"


def _textured_pair(shift_px: float, h: int = 176, w: int = 240, sigma: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """A random colour texture and its copy moved by shift_px along x (frame2(x + d) = frame1(x))."""
    rng = np.random.default_rng(0)
    pad = 64
    base = cv2.GaussianBlur(rng.uniform(0, 255, (h, w + 2 * pad, 3)).astype(np.float32), (0, 0), sigma)
    base = cv2.normalize(base, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)
    moved = cv2.warpAffine(base, np.float32([[1, 0, shift_px], [0, 1, 0]]), (w + 2 * pad, h),
                           borderMode=cv2.BORDER_REFLECT)
    return np.ascontiguousarray(base[:, pad:pad + w]), np.ascontiguousarray(moved[:, pad:pad + w])


class _Spy:
    """Wraps a backend and records the batches it is given."""

    def __init__(self, inner) -> None:
        self.inner, self.batches = inner, []
        self.name, self.input_shape = inner.name, inner.input_shape
        self.size_multiple_px = getattr(inner, "size_multiple_px", 16)

    def infer(self, batch: np.ndarray):
        self.batches.append(batch.copy())
        return self.inner.infer(batch)


def test_gate_ramps_across_the_band() -> None:
    g = WarpRefinement(4.0, 8.0).weight(np.array([[[0.0, 0.0], [4.0, 0.0], [0.0, 6.0], [6.0, 8.0], [30.0, 0.0]]],
                                                 np.float32))
    assert g.shape == (1, 5, 1) and g.dtype == np.float32
    assert np.allclose(g[0, :, 0], [0.0, 0.0, 0.5, 1.0, 1.0])


@pytest.mark.parametrize("lo,hi", [(8.0, 8.0), (9.0, 8.0), (-1.0, 4.0), (0.0, float("nan")), (1.0, 2000.0)])
def test_a_bad_gate_is_a_config_error(lo: float, hi: float) -> None:
    with pytest.raises(ConfigError, match="warp refinement gate"):
        WarpRefinement(lo, hi)


def test_backward_warp_brings_frame_two_onto_frame_one() -> None:
    a, b = _textured_pair(7.0)
    back = warp_backward(b, np.full((*a.shape[:2], 2), (7.0, 0.0), np.float32))
    inner = np.s_[:, 16:-16]
    assert np.array_equal(back[inner], a[inner])  # whole-pixel shift: exact
    half = warp_backward(b, np.full((*a.shape[:2], 2), (6.5, 0.0), np.float32))  # bilinear between two pixels
    assert np.abs(half[inner].astype(int) - (a[inner].astype(int) + np.roll(a, 1, 1)[inner]) / 2).max() <= 0.5 + 1e-9
    assert np.abs(b[inner].astype(int) - a[inner].astype(int)).mean() > 10.0  # unwarped it is far off
    with pytest.raises(ValueError, match="differ in size"):
        warp_backward(b[:10], np.zeros((*a.shape[:2], 2), np.float32))


def test_second_pass_sees_the_warped_frame_and_its_residual_is_gated() -> None:
    spy = _Spy(DisBackend("medium"))
    first = FlowEstimator(spy, ChunkLayout(2, 2))
    est = WarpRefinedEstimator(first, WarpRefinement(4.0, 8.0))
    for shift, gated_out in ((2.0, True), (12.0, False)):
        a, b = _textured_pair(shift)
        spy.batches.clear()
        flow, unc = est.estimate(a, b)
        assert [x.shape for x in spy.batches] == [(4, 88, 120, 6), (4, 88, 120, 6)]
        f0, u0 = first.estimate(a, b)
        warped = warp_backward(b, f0)
        assert np.array_equal(spy.batches[1][0, ..., 3:], warped[:88, :120])  # chunk 0's frame 2 is the warped one
        r, _ = first.estimate(a, warped)
        want = f0 + WarpRefinement(4.0, 8.0).weight(f0) * r
        assert np.allclose(flow, want, atol=1e-5) and flow.shape == unc.shape == (176, 240, 2)
        if gated_out:  # slow everywhere: the first flow as it was
            assert np.array_equal(flow, f0) and np.array_equal(unc, u0)
    small, small_unc = est.estimate(a, b, out_hw=(22, 30))  # onto a grid: both passes box-averaged, blended there
    assert small.shape == small_unc.shape == (22, 30, 2)

    def box(x: np.ndarray) -> np.ndarray:
        return x.reshape(22, 8, 30, 8, 2).mean(axis=(1, 3))

    f0g = box(f0)
    assert np.allclose(small, f0g + WarpRefinement(4.0, 8.0).weight(f0g) * box(r), atol=1e-4)
    assert not np.allclose(small, f0g, atol=0.05)  # the residual was added on the grid


def test_grid_path_decodes_the_residual_onto_the_grid() -> None:
    """On a behaviours' grid the residual pass is asked for the grid (a pooling backend decodes only that), not
    for the full frame to be averaged afterwards."""
    first = FlowEstimator(DisBackend("medium"), ChunkLayout(2, 2))
    est = WarpRefinedEstimator(first)
    asked: list = []
    inner = est.residual.estimate
    est.residual.estimate = lambda x, y, out_hw=None: (asked.append(out_hw), inner(x, y, out_hw=out_hw))[1]
    a, b = _textured_pair(12.0)
    est.estimate(a, b, out_hw=(22, 30))
    est.estimate(a, b)
    assert asked == [(22, 30), None]


def test_scale_xy_scales_each_axis_and_the_pixel_grid_is_the_identity_map() -> None:
    f = np.random.default_rng(1).normal(0, 5, (7, 9, 2)).astype(np.float32)
    out = scale_xy(f, 0.75, -2.0)
    assert out.dtype == np.float32 and out.shape == f.shape and out is not f
    assert np.array_equal(out, f * np.float32([0.75, -2.0]))
    g = pixel_grid(7, 9)
    assert g.shape == (7, 9, 2) and g[3, 5].tolist() == [5.0, 3.0]
    img = np.random.default_rng(2).integers(0, 255, (7, 9, 3), dtype=np.uint8)
    assert np.array_equal(warp_backward(img, np.zeros((7, 9, 2), np.float32), g), img)


@pytest.mark.skipif(not SHIPPED_ONNX.is_file(), reason="shipped int8 ONNX model not present")
def test_refinement_lowers_the_shipped_models_error_on_a_large_shift() -> None:
    """Why the pass exists: the network's error grows with the motion it has to find in one go; after the warp the
    residual is small, where it is precise. A 24 px translation of a sharp texture, 2x2 chunks at 480x352."""
    pytest.importorskip("onnxruntime")
    from efn_pilot.backends import make_backend

    backend = make_backend("onnx", str(SHIPPED_ONNX), 2)
    first = FlowEstimator(backend, ChunkLayout(2, 2), (352, 480))
    est = WarpRefinedEstimator(first)
    a, b = _textured_pair(24.0, 352, 480, sigma=1.5)
    inner = np.s_[24:-24, 48:-48]
    err0 = np.abs(first.estimate(a, b)[0][inner] - (24.0, 0.0)).sum(-1).mean()
    err1 = np.abs(est.estimate(a, b)[0][inner] - (24.0, 0.0)).sum(-1).mean()
    assert err1 < 0.7 * err0, (err0, err1)


def test_daemon_perception_with_refine_pass(tmp_path: Path) -> None:
    pytest.importorskip("onnxruntime")
    from efn_pilot.coarse_fusion import CoarseFusedEstimator
    from efn_pilot.estimator import PerceptionParams, make_perception
    from efn_pilot.types import Frame
    from model_fixtures import pointwise_model

    path = pointwise_model(tmp_path / "m.onnx")
    base = dict(backend="onnx", model_path=str(path), chunks="2x2", threads=1, work_width=160, work_height=96,
                flow_grid_width_px=40)
    plain = make_perception(PerceptionParams(**base))
    refined = make_perception(PerceptionParams(**base, refine_pass=True, refine_gate_lo_px=1.0, refine_gate_hi_px=3.0))
    assert isinstance(refined.estimator, WarpRefinedEstimator)
    assert refined.estimator.refinement == WarpRefinement(1.0, 3.0)
    both = make_perception(PerceptionParams(**base, refine_pass=True, coarse_pass=True))
    assert isinstance(both.estimator, WarpRefinedEstimator) and isinstance(both.estimator.first, CoarseFusedEstimator)
    rng = np.random.default_rng(4)
    a, b = (rng.integers(0, 255, (192, 320, 3), dtype=np.uint8) for _ in range(2))
    ff_plain = plain.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    ff = refined.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    assert ff.shape == ff_plain.shape and set(ff.meta["timings_ms"]) == {"chunk", "infer", "stitch"}
    assert not np.array_equal(ff.flow, ff_plain.flow)  # the residual was added where the first flow is fast
    with pytest.raises(ConfigError, match="refine_gate_lo_px 6.0 must be below perception.refine_gate_hi_px 6.0"):
        make_perception(PerceptionParams(**base, refine_pass=True, refine_gate_lo_px=6.0, refine_gate_hi_px=6.0))
    dis = make_perception(PerceptionParams(backend="dis", refine_pass=True))  # DIS refines coarse-to-fine itself
    assert not isinstance(dis.estimator, WarpRefinedEstimator)
