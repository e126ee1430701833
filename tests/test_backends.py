"""Backends (onnxruntime, LiteRT, EdgeTPU delegate, DIS), the auto choice, and the FlowEstimator/Perception path."""
from __future__ import annotations

import logging

import numpy as np
import pytest

from efn_pilot.backends import DisBackend, OnnxBackend, TfliteBackend, litert_available, make_backend
from efn_pilot.bench import synthetic_pair
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator, NetworkPerception, PerceptionParams, make_perception
from efn_pilot.flow import FlowField, Intrinsics
from efn_pilot.types import BackendError, ConfigError, Frame, ModelError, SourceError

from model_fixtures import (corrupt_file, pointwise_model, pointwise_reference, qdq_int8_model, spatial_model,
                            tflite_pointwise_model, wrong_io_model)

needs_litert = pytest.mark.skipif(not litert_available(), reason="ai-edge-litert not installed (optional extra)")


def _softplus(x: np.ndarray) -> np.ndarray:
    return np.logaddexp(0.0, x.astype(np.float64) + 1e-3)


@pytest.fixture()
def batch():
    return np.random.default_rng(0).integers(0, 256, (3, 32, 48, 6), dtype=np.uint8)


# ------------------------------------------------------------------ onnxruntime

def test_onnx_outputs_flow_and_softplus_unc(tmp_path, batch):
    path = pointwise_model(tmp_path / "m.onnx", seed=4)
    be = OnnxBackend(path, threads=1)
    assert be.input_shape == (-1, -1, -1, 6)
    flow, unc = be.infer(batch)
    ref = pointwise_reference(path, batch)
    assert flow.shape == unc.shape == (3, 32, 48, 2) and flow.dtype == unc.dtype == np.float32
    np.testing.assert_allclose(flow, ref[..., :2], atol=1e-4)
    np.testing.assert_allclose(unc, _softplus(ref[..., 2:]), rtol=1e-5, atol=1e-5)
    assert (unc > 0).all()


def test_onnx_runs_qdq_int8_close_to_fp32(tmp_path, batch):
    """The shipped int8 format (QDQ): same I/O, output within int8 quantisation error of fp32."""
    fp32 = spatial_model(tmp_path / "fp32.onnx", seed=3)
    int8 = qdq_int8_model(fp32, tmp_path / "int8.onnx")
    f32, _ = OnnxBackend(fp32, 1).infer(batch)
    f8, u8 = OnnxBackend(int8, 1).infer(batch)
    rel_rms = np.sqrt(np.mean((f8 - f32) ** 2) / np.mean(f32 ** 2))
    assert 0 < rel_rms < 0.05 and f8.shape == u8.shape == f32.shape


def test_onnx_model_errors_name_file_and_problem(tmp_path):
    with pytest.raises(ModelError, match=r"missing\.onnx: ONNX model file not found"):
        make_backend("onnx", str(tmp_path / "missing.onnx"))
    bad = corrupt_file(tmp_path / "corrupt.onnx")
    with pytest.raises(ModelError, match=r"corrupt\.onnx: not a loadable ONNX model"):
        make_backend("onnx", str(bad))
    wrong = wrong_io_model(tmp_path / "wrong.onnx")
    with pytest.raises(ModelError, match=r"wrong\.onnx: input 'frames' has shape .*3.*expected \(B,6,H,W\)"):
        make_backend("onnx", str(wrong))


def test_onnx_bad_batch_is_backend_error(tmp_path):
    be = OnnxBackend(pointwise_model(tmp_path / "m.onnx"))
    with pytest.raises(BackendError, match=r"\(B,H,W,6\)"):
        be.infer(np.zeros((1, 16, 16, 3), np.uint8))


# ------------------------------------------------------------------ LiteRT / EdgeTPU

@needs_litert
@pytest.mark.parametrize("in_dtype", ["int8", "uint8"])
def test_tflite_quantises_and_dequantises(tmp_path, in_dtype):
    path, w, b = tflite_pointwise_model(tmp_path / "m.tflite", seed=5, shape=(4, 32, 48), in_dtype=in_dtype)
    be = TfliteBackend(path, threads=1)
    assert be.input_shape == (4, 32, 48, 6)
    rng = np.random.default_rng(1)
    for n in (4, 1, 6):  # model batch, smaller (zero-padded) and larger (run twice)
        x = rng.integers(0, 256, (n, 32, 48, 6), dtype=np.uint8)
        flow, unc = be.infer(x)
        ref = x.astype(np.float64) @ w.T + b
        assert flow.shape == unc.shape == (n, 32, 48, 2) and flow.dtype == np.float32
        np.testing.assert_allclose(flow, ref[..., :2], atol=0.5 + 1e-6)  # output scale 1.0: half a step
        np.testing.assert_allclose(unc, _softplus(np.rint(ref[..., 2:])), atol=1e-4)


@needs_litert
def test_tflite_fixed_shape_and_model_errors(tmp_path):
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", shape=(4, 32, 48))
    be = make_backend("tflite", str(path))
    with pytest.raises(BackendError, match=r"fixed-shape model takes \(B,32,48,6\)"):
        be.infer(np.zeros((4, 64, 48, 6), np.uint8))
    with pytest.raises(ModelError, match=r"corrupt\.tflite: not a loadable TFLite model"):
        make_backend("tflite", str(corrupt_file(tmp_path / "corrupt.tflite")))
    with pytest.raises(ModelError, match=r"nope\.tflite: TFLite model file not found"):
        make_backend("tflite", str(tmp_path / "nope.tflite"))


def test_edgetpu_without_delegate_says_what_is_missing(tmp_path):
    if litert_available():
        path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", shape=(4, 32, 48))
        with pytest.raises(BackendError, match=r"EdgeTPU delegate libedgetpu\.so\.1 could not be loaded"):
            make_backend("edgetpu", str(path))
    else:
        with pytest.raises(BackendError, match=r"ai-edge-litert"):
            make_backend("edgetpu", str(tmp_path / "m.tflite"))


# ------------------------------------------------------------------ DIS

@pytest.mark.parametrize("preset", ["ultrafast", "fast", "medium"])
def test_dis_recovers_a_translation(preset):
    a, b = synthetic_pair(120, 160, shift_px=(3.0, -2.0), seed=2)
    be = make_backend(f"dis-{preset}", None)
    flow, unc = be.infer(np.concatenate([a, b], axis=2)[None])
    centre = flow[0, 30:90, 40:120].reshape(-1, 2)
    np.testing.assert_allclose(np.median(centre, axis=0), [3.0, -2.0], atol=0.35)
    assert not unc.any() and be.name == f"dis-{preset}"
    with pytest.raises(ConfigError, match="DIS preset 'slow'"):
        make_backend("dis-slow", None)


# ------------------------------------------------------------------ auto

def test_auto_prefers_tflite_then_onnx_then_dis(tmp_path, caplog):
    onnx_path = pointwise_model(tmp_path / "net.onnx")
    assert isinstance(make_backend("auto", str(onnx_path)), OnnxBackend)
    if litert_available():
        tflite_pointwise_model(tmp_path / "net.tflite", shape=(4, 32, 48))
        assert isinstance(make_backend("auto", str(onnx_path)), TfliteBackend)
        assert isinstance(make_backend("auto", str(onnx_path), chunk_hw=(32, 48)), TfliteBackend)
        assert isinstance(make_backend("auto", str(onnx_path), chunk_hw=(176, 240)), OnnxBackend)
    with pytest.raises(ModelError, match="other.onnx: model file not found"):
        make_backend("auto", str(tmp_path / "other.onnx"))
    with pytest.raises(ConfigError, match="backend 'cuda'"):
        make_backend("cuda", None)


def test_auto_falls_back_to_dis_with_warning(tmp_path, monkeypatch, caplog):
    monkeypatch.chdir(tmp_path)  # default model paths resolve nowhere from here...
    import efn_pilot.backends as backends
    monkeypatch.setattr(backends, "_PACKAGE_ROOT", tmp_path)  # ...nor beside the package
    with caplog.at_level(logging.WARNING, logger="efn_pilot.backends"):
        be = make_backend("auto", None)
    assert isinstance(be, DisBackend)
    assert "falling back to OpenCV DIS" in caplog.text


# ------------------------------------------------------------------ estimator / perception

def test_estimator_any_size_and_timings(tmp_path):
    path = pointwise_model(tmp_path / "m.onnx", seed=6)
    est = FlowEstimator(OnnxBackend(path, 1), ChunkLayout(2, 2, 16))
    rng = np.random.default_rng(3)
    a, b = (rng.integers(0, 256, (75, 131, 3), dtype=np.uint8) for _ in range(2))
    flow, unc = est.estimate(a, b)
    ref = pointwise_reference(path, np.concatenate([a, b], axis=2)[None])[0]
    assert flow.shape == unc.shape == (75, 131, 2)
    np.testing.assert_allclose(flow, ref[..., :2], atol=1e-4)
    assert set(est.last_timings_ms) == {"chunk", "infer", "stitch"}
    assert all(v >= 0 for v in est.last_timings_ms.values())
    grey_flow, _ = est.estimate(a[..., 0], b[..., 0])  # grey in -> same size out
    assert grey_flow.shape == (75, 131, 2)
    with pytest.raises(SourceError, match="frames differ in size"):
        est.estimate(a, b[:-1])


def test_estimator_work_size_rescales_flow():
    """Frames 2x the work size: flow comes back at input resolution with x/y scaled back up."""
    a, b = synthetic_pair(240, 320, shift_px=(6.0, 4.0), seed=4)
    est = FlowEstimator(DisBackend("medium"), ChunkLayout(1, 1, 0), work_hw=(120, 160))
    flow, unc = est.estimate(a, b)
    assert flow.shape == (240, 320, 2) and unc.shape == (240, 320, 2)
    np.testing.assert_allclose(np.median(flow[60:180, 80:240].reshape(-1, 2), axis=0), [6.0, 4.0], atol=0.5)


@needs_litert
def test_estimator_rejects_chunks_a_fixed_model_cannot_take(tmp_path):
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", shape=(4, 176, 240))
    with pytest.raises(ModelError, match=r"takes fixed 176x240 .* layout 1x1 at 352x480 makes 352x480"):
        FlowEstimator(TfliteBackend(path, 1), ChunkLayout(1, 1, 0), work_hw=(352, 480))
    est = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(352, 480))
    a, b = synthetic_pair(480, 640, shift_px=(1.0, 1.0), seed=1)
    assert est.estimate(a, b)[0].shape == (480, 640, 2)


def test_make_perception_and_perceive(tmp_path):
    path = pointwise_model(tmp_path / "m.onnx")
    params = PerceptionParams(backend="onnx", model_path=str(path), chunks="2x2", overlap_px=16,
                              threads=1, work_width=160, work_height=96)
    intr = Intrinsics(100.0, 100.0, 79.5, 47.5)
    perc = make_perception(params, intr)
    assert isinstance(perc, NetworkPerception) and "2x2+16" in perc.name
    a, b = synthetic_pair(96, 160, shift_px=(1.0, 0.0), seed=5)
    ff = perc.perceive(Frame(a, 10.0, 1), Frame(b, 10.05, 2))
    assert isinstance(ff, FlowField) and ff.shape == (96, 160)
    assert ff.dt_s == pytest.approx(0.05) and ff.timestamp_s == 10.05 and ff.intrinsics == intr
    assert set(ff.meta["timings_ms"]) == {"chunk", "infer", "stitch"}
    dis = make_perception(PerceptionParams(backend="dis", dis_preset="fast", chunks="2x2"))
    assert dis.estimator.backend.name == "dis-fast" and str(dis.estimator.layout) == "1x1"
    ff = dis.perceive(Frame(a, 0.0, 1), Frame(b, 0.1, 2))
    assert ff.intrinsics.fx == pytest.approx(80.0)  # 90 deg default FOV at 160 px: f = 80
    with pytest.raises(ConfigError, match="work_width 160 / work_height 0"):
        make_perception(PerceptionParams(backend="dis", work_width=160, work_height=0))
    with pytest.raises(ConfigError, match="chunks '2by2'"):
        make_perception(PerceptionParams(backend="dis", chunks="2by2"))


def _slow_twin(est: FlowEstimator) -> FlowEstimator:
    """The same backend without the in-place path (generic infer + stitch), as the reference."""
    twin = FlowEstimator(est.backend, est.layout, est.work_hw)
    twin._fast_path = lambda chunker: False  # type: ignore[method-assign]
    return twin


def test_estimator_in_place_path_matches_generic_onnx(tmp_path):
    """onnx infer_stitched (planar stitch, in-place softplus, folded rescale) == infer + stitch + resize."""
    path = pointwise_model(tmp_path / "m.onnx", seed=9)
    rng = np.random.default_rng(12)
    frames = [rng.integers(0, 256, (90, 150, 3), dtype=np.uint8) for _ in range(3)]
    for layout, work in ((ChunkLayout(2, 2, 0), (64, 96)), (ChunkLayout(2, 3, 16), None)):
        est = FlowEstimator(OnnxBackend(path, 1), layout, work)
        ref = _slow_twin(est)
        assert est._fast_path(est.chunker_for(*(work or (90, 150))))
        for f1, f2 in zip(frames, frames[1:]):  # the second pair reuses the first pair's work-size frame
            (flow, unc), (rflow, runc) = est.estimate(f1, f2), ref.estimate(f1, f2)
            assert flow.shape == (90, 150, 2) and flow.flags.c_contiguous and unc.flags.c_contiguous
            np.testing.assert_allclose(flow, rflow, rtol=1e-5, atol=1e-4)
            np.testing.assert_allclose(unc, runc, rtol=1e-5, atol=1e-5)
        assert est.last_timings_ms["infer"] > 0 and set(est.last_timings_ms) == {"chunk", "infer", "stitch"}


@needs_litert
@pytest.mark.parametrize("in_dtype", ["int8", "uint8"])
def test_estimator_in_place_path_matches_generic_tflite(tmp_path, in_dtype):
    """tflite infer_stitched (input written into the tensor, byte stitch + lookup-table decode) == generic."""
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=6, shape=(4, 32, 48), out_scale=0.25,
                                        in_dtype=in_dtype)
    est = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    ref = _slow_twin(est)
    rng = np.random.default_rng(13)
    frames = [rng.integers(0, 256, (100, 120, 3), dtype=np.uint8) for _ in range(3)]
    for f1, f2 in zip(frames, frames[1:]):
        (flow, unc), (rflow, runc) = est.estimate(f1, f2), ref.estimate(f1, f2)
        np.testing.assert_allclose(flow, rflow, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(unc, runc, rtol=1e-5, atol=1e-5)
    assert np.ptp(flow) > 0  # not a constant output that would match anything


# ------------------------------------------------------------------ pooled output (the behaviours' grid)

def _area_of(flow: np.ndarray, hw: tuple[int, int]) -> np.ndarray:
    import cv2
    return cv2.resize(flow, (hw[1], hw[0]), interpolation=cv2.INTER_AREA)


def test_pooled_estimate_is_the_box_average_onnx(tmp_path):
    """estimate(out_hw) == box average of the full work-size flow, for the fast and the generic path."""
    path = pointwise_model(tmp_path / "m.onnx", seed=9)
    rng = np.random.default_rng(3)
    a, b = (rng.integers(0, 256, (64, 96, 3), dtype=np.uint8) for _ in range(2))
    est = FlowEstimator(OnnxBackend(path, 1), ChunkLayout(2, 2, 0))
    full_flow, full_unc = est.estimate(a, b)
    for e in (est, _slow_twin(est)):
        flow, unc = e.estimate(a, b, out_hw=(16, 24))
        assert flow.shape == unc.shape == (16, 24, 2)
        np.testing.assert_allclose(flow, _area_of(full_flow, (16, 24)), rtol=1e-5, atol=1e-4)
        np.testing.assert_allclose(unc, _area_of(full_unc, (16, 24)), rtol=1e-5, atol=1e-4)


@needs_litert
def test_pooled_estimate_tflite_pools_the_int8_bytes(tmp_path):
    """LiteRT pooled decode: the output bytes are box-averaged, then decoded. Flow == box average of the full
    decode within half an int8 step; uncertainty == softplus of the box-averaged S, within a step."""
    step = 0.25
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=6, shape=(4, 32, 48), out_scale=step)
    est = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    rng = np.random.default_rng(14)
    a, b = (rng.integers(0, 256, (64, 96, 3), dtype=np.uint8) for _ in range(2))
    full_flow, full_unc = est.estimate(a, b)
    flow, unc = est.estimate(a, b, out_hw=(16, 24))
    ref = _area_of(full_flow, (16, 24))
    assert flow.shape == unc.shape == (16, 24, 2) and np.ptp(ref) > 4 * step  # a field that can tell them apart
    assert np.abs(flow - ref).max() <= 0.5 * step + 1e-5
    s_full = np.log(np.expm1(full_unc.astype(np.float64))) - 1e-3  # invert softplus(S + 1e-3)
    unc_ref = np.logaddexp(0.0, _area_of(s_full.astype(np.float32), (16, 24)) + 1e-3)
    assert (unc > 0).all() and np.abs(unc - unc_ref).max() <= 0.5 * step + 1e-4  # softplus is 1-Lipschitz
    work_scaled = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    big = [np.ascontiguousarray(np.repeat(np.repeat(x, 2, 0), 3, 1)) for x in (a, b)]  # 128x288 -> work 64x96
    flow_s, _ = work_scaled.estimate(*big, out_hw=(16, 24))
    np.testing.assert_allclose(flow_s, flow * np.float32([3.0, 2.0]), rtol=1e-5, atol=1e-5)  # image px


@needs_litert
def test_in_graph_pooled_output_is_decoded_for_an_exact_tiling(tmp_path):
    """A model with a second, in-graph k x k pooled output: the tiled hot path decodes that tensor (checked
    against the interpreter's own pooled tensor, dequantised by hand), which is the box average of the full
    decode within one int8 step; the full-resolution output and any other grid are unchanged."""
    step = 0.25
    plain, _, _ = tflite_pointwise_model(tmp_path / "plain.tflite", seed=6, shape=(4, 32, 48), out_scale=step)
    pooled_path, _, _ = tflite_pointwise_model(tmp_path / "pool.tflite", seed=6, shape=(4, 32, 48),
                                               out_scale=step, pool_factor=4)
    backend = TfliteBackend(pooled_path, 1)
    assert backend.graph_pool_factor == 4 and TfliteBackend(plain, 1).graph_pool_factor == 0
    est = FlowEstimator(backend, ChunkLayout(2, 2, 0), work_hw=(64, 96))
    ref = FlowEstimator(TfliteBackend(plain, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    rng = np.random.default_rng(15)
    a, b = (rng.integers(0, 256, (64, 96, 3), dtype=np.uint8) for _ in range(2))
    flow, unc = est.estimate(a, b, out_hw=(16, 24))
    # the graph's own pooled tensor, decoded independently: chunk i -> its 8x12 block of the 16x24 grid
    it = backend._interp
    detail = next(d for d in it.get_output_details() if tuple(d["shape"]) == (4, 8, 12, 4))
    q = it.get_tensor(detail["index"]).astype(np.float64)
    scale, zp = detail["quantization"]
    real = (q - zp) * scale
    grid = np.concatenate([np.concatenate([real[0], real[1]], 1), np.concatenate([real[2], real[3]], 1)], 0)
    np.testing.assert_allclose(flow, grid[..., :2], atol=1e-5)
    np.testing.assert_allclose(unc, np.logaddexp(0.0, grid[..., 2:] + 1e-3), rtol=1e-5, atol=1e-5)
    full_flow, full_unc = est.estimate(a, b)
    rfull, runc = ref.estimate(a, b)
    np.testing.assert_array_equal(full_flow, rfull)  # the extra output leaves the full one alone
    np.testing.assert_array_equal(full_unc, runc)
    box = _area_of(full_flow, (16, 24))
    assert np.ptp(box) > 4 * step and np.abs(flow - box).max() <= step + 1e-5
    other, _ = est.estimate(a, b, out_hw=(32, 48))  # k = 2: not the graph's factor, pooled on the host
    np.testing.assert_array_equal(other, ref.estimate(a, b, out_hw=(32, 48))[0])


@needs_litert
def test_malformed_pooled_output_is_a_model_error(tmp_path):
    """A second output that is not an integer reduction of the first (5x5 VALID pool of 32x48 -> 6x9)."""
    path, _, _ = tflite_pointwise_model(tmp_path / "bad.tflite", shape=(4, 32, 48), pool_factor=5)
    with pytest.raises(ModelError, match=r"bad\.tflite: second output \(4, 6, 9, 4\) is not the \(B,H,W,4\) output"):
        TfliteBackend(path, 1)


def test_perception_pools_to_the_behaviour_grid(tmp_path):
    """grid_width_px: the FlowField samples the image on grid_shape, values stay image px (image_hw set)."""
    from efn_pilot.behaviours.common import clean_flow
    path = pointwise_model(tmp_path / "m.onnx", seed=2)
    intr = Intrinsics(200.0, 200.0, 159.5, 119.5)
    a, b = synthetic_pair(240, 320, shift_px=(2.0, 1.0), seed=3)
    full = NetworkPerception(FlowEstimator(OnnxBackend(path, 1), ChunkLayout(1, 1, 0)), intr)
    pooled = NetworkPerception(FlowEstimator(OnnxBackend(path, 1), ChunkLayout(1, 1, 0)), intr, grid_width_px=80)
    f_full = full.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    f_pool = pooled.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    assert f_full.image_hw is None and f_full.shape == (240, 320)
    assert f_pool.image_hw == (240, 320) and f_pool.shape == (60, 80) and f_pool.pixel_hw == (240, 320)
    c_full, c_pool = clean_flow(f_full, 100.0, 0.5, 80), clean_flow(f_pool, 100.0, 0.5, 80)
    assert c_full.shape == c_pool.shape == (60, 80) and c_pool.scale_xy == c_full.scale_xy == (4.0, 4.0)
    np.testing.assert_allclose(c_pool.flow_px, c_full.flow_px, atol=1e-4)
    np.testing.assert_allclose(c_pool.unc_px, c_full.unc_px, rtol=1e-4, atol=1e-4)
    assert c_pool.intrinsics == c_full.intrinsics
