"""The behaviours' working grid when frames are resized to a work size, and how frames reach that size.

- is_working_grid: which pooled grids the behaviours take as they are (instead of resampling to grid_shape);
- FlowEstimator.working_grid: a model that pools in its graph gets the work size / k grid (640x480 camera at
  480x352 -> 120x88 from the graph) only when that output applies (exact tiling); else the camera's grid_shape;
- clean_flow keeps such a grid and scales it per axis;
- work_interpolation: auto box-averages only from a 2x shrink on; linear / area force one; bad names refused.
"""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from efn_pilot.backends import TfliteBackend, litert_available
from efn_pilot.behaviours.common import clean_flow
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator, NetworkPerception
from efn_pilot.flow import FlowField, Intrinsics, grid_shape, is_working_grid
from efn_pilot.types import ConfigError, Frame

from model_fixtures import tflite_pointwise_model

needs_litert = pytest.mark.skipif(not litert_available(), reason="ai-edge-litert not installed (optional extra)")


@pytest.mark.parametrize("grid,image,ok", [
    ((88, 120), (480, 640), True),    # the work grid of a 640x480 camera (x 5.33, y 5.45)
    ((96, 128), (480, 640), True),    # grid_shape's own grid
    ((44, 60), (480, 640), False),    # too coarse for a 120 px grid
    ((240, 320), (480, 640), False),  # too fine
    ((60, 120), (480, 640), False),   # x 5.3 vs y 8: not one reduction
    ((88, 120), (80, 640), False),    # taller than the image
])
def test_is_working_grid(grid, image, ok):
    assert is_working_grid(grid, image, 120) is ok
    assert not is_working_grid(grid, image, 0)  # 0 = full resolution wanted


def test_clean_flow_keeps_a_working_grid_and_scales_it_per_axis():
    rng = np.random.default_rng(1)
    flow = rng.normal(0, 3, (88, 120, 2)).astype(np.float32)
    intr = Intrinsics(320.0, 320.0, 319.5, 239.5)
    cf = clean_flow(FlowField(flow, None, 0.0, 0.04, intr, image_hw=(480, 640)), 500.0, 0.3, 120)
    assert cf.shape == (88, 120) and cf.scale_xy == pytest.approx((640 / 120, 480 / 88))
    np.testing.assert_allclose(cf.flow_px[..., 0], flow[..., 0] * (120 / 640), rtol=1e-6)
    np.testing.assert_allclose(cf.flow_px[..., 1], flow[..., 1] * (88 / 480), rtol=1e-6)
    assert cf.intrinsics.fx == pytest.approx(320.0 * 120 / 640) and cf.intrinsics.fy == pytest.approx(320.0 * 88 / 480)
    coarse = clean_flow(FlowField(flow[::2, ::2].copy(), None, 0.0, 0.04, intr, image_hw=(480, 640)), 500.0, 0.3, 120)
    assert coarse.shape == grid_shape(480, 640, 120)  # not a working grid: resampled to the camera's


def _model(tmp_path, pool: bool):
    path, _, _ = tflite_pointwise_model(tmp_path / ("pool.tflite" if pool else "plain.tflite"), seed=3,
                                        shape=(4, 32, 48), out_scale=0.25, pool_factor=4 if pool else 0)
    return TfliteBackend(path, 1)


@needs_litert
def test_working_grid_is_the_work_grid_only_where_the_graph_pool_applies(tmp_path):
    pooled, plain = _model(tmp_path, True), _model(tmp_path, False)
    work = (64, 96)  # 2x2 chunks of 32x48 -> the graph's 4x4 pool gives 16x24
    assert FlowEstimator(pooled, ChunkLayout(2, 2, 0), work).working_grid(90, 128, 24) == (16, 24)
    assert FlowEstimator(plain, ChunkLayout(2, 2, 0), work).working_grid(90, 128, 24) == grid_shape(90, 128, 24)
    assert grid_shape(90, 128, 24) == (18, 25)
    assert FlowEstimator(pooled, ChunkLayout(2, 2, 0), work).working_grid(64, 96, 24) == grid_shape(64, 96, 24)
    assert FlowEstimator(pooled, ChunkLayout(2, 2, 0), None).working_grid(90, 128, 24) == grid_shape(90, 128, 24)


@needs_litert
def test_perception_on_a_bigger_camera_hands_the_graph_pooled_grid(tmp_path):
    """A 128x90 camera at work size 96x64: the FlowField is the graph's 16x24 grid in camera px, equal to the
    4x4 box average of the work-size flow (times the resize factors) within one int8 step (0.25 work px)."""
    backend = _model(tmp_path, True)
    intr = Intrinsics(60.0, 60.0, 63.5, 44.5)
    per = NetworkPerception(FlowEstimator(backend, ChunkLayout(2, 2, 0), (64, 96)), intr, grid_width_px=24)
    rng = np.random.default_rng(4)
    a, b = (rng.integers(0, 256, (90, 128, 3), dtype=np.uint8) for _ in range(2))
    ff = per.perceive(Frame(a, 0.0, 1), Frame(b, 0.04, 2))
    assert ff.shape == (16, 24) and ff.image_hw == (90, 128)
    aw, bw = (cv2.resize(x, (96, 64), interpolation=cv2.INTER_LINEAR) for x in (a, b))  # auto at 1.33x
    work_flow, _ = FlowEstimator(backend, ChunkLayout(2, 2, 0)).estimate(aw, bw)  # (64,96,2) work px
    factors = np.float32([128 / 96, 90 / 64])
    box = cv2.resize(work_flow, (24, 16), interpolation=cv2.INTER_AREA) * factors
    assert np.ptp(box) > 1.0 and (np.abs(ff.flow - box) <= 0.25 * factors + 1e-4).all()
    cf = clean_flow(ff, 500.0, 0.3, 24)
    assert cf.shape == (16, 24) and cf.scale_xy == pytest.approx((128 / 24, 90 / 16))


class _Identity:
    """A backend stand-in that is never run: the estimator only needs its name and input shape here."""

    name = "identity"
    input_shape = (-1, -1, -1, 6)


@pytest.mark.parametrize("mode,src_hw,area", [("auto", (480, 640), False), ("auto", (704, 960), True),
                                              ("area", (480, 640), True), ("linear", (704, 960), False),
                                              ("auto", (176, 240), False)])
def test_work_interpolation(mode, src_hw, area):
    est = FlowEstimator(_Identity(), ChunkLayout(1, 1, 0), (352, 480), interpolation=mode)
    img = np.random.default_rng(5).integers(0, 256, (*src_hw, 3), dtype=np.uint8)
    got = est._to_work(img, np.empty((352, 480, 3), np.uint8))
    want = cv2.resize(img, (480, 352), interpolation=cv2.INTER_AREA if area else cv2.INTER_LINEAR)
    np.testing.assert_array_equal(got, want)


def test_bad_work_interpolation_is_a_config_error():
    with pytest.raises(ConfigError, match="perception.work_interpolation 'cubic'"):
        FlowEstimator(_Identity(), ChunkLayout(1, 1, 0), (352, 480), interpolation="cubic")
