"""The per-frame perception hot path gives exactly the straightforward computation's numbers.

Checked against independent reference implementations (numpy / a plain cv2 pipeline), not against timing:
- Chunker.split_into merging chunks straight from the frames == concatenate + edge-pad + cut windows;
- LiteRT pooled decode chunk by chunk (no stitch) == stitch the raw output bytes, box-average them, dequantise;
- handed-out flow/unc arrays are never written again by later frames (internal buffers are reused);
- the estimator's previous-frame work-copy cache is only used for the very object last passed as img2, and a
  reused buffer (same object, new content) passed as img2 is always processed afresh.
"""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from efn_pilot.backends import OnnxBackend, TfliteBackend, litert_available
from efn_pilot.backends.onnx_backend import UNC_EPS
from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.estimator import FlowEstimator

from model_fixtures import pointwise_model, tflite_pointwise_model

needs_litert = pytest.mark.skipif(not litert_available(), reason="ai-edge-litert not installed (optional extra)")


def _frames(seed: int, n: int, h: int, w: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.integers(0, 256, (h, w, 3), dtype=np.uint8) for _ in range(n)]


def _reference_batch(chunker: Chunker, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The chunk batch by definition: [frame1, frame2] along channels, edge-padded bottom/right, windows cut."""
    pair = np.concatenate([a, b], axis=2)
    ph, pw = chunker.padded_hw
    pair = np.pad(pair, ((0, ph - a.shape[0]), (0, pw - a.shape[1]), (0, 0)), mode="edge")
    return np.stack([pair[ys, xs] for ys, xs in chunker.windows])


@pytest.mark.parametrize("layout,hw", [((1, 1, 0), (64, 96)), ((2, 2, 0), (64, 96)), ((2, 2, 0), (352, 480)),
                                       ((2, 3, 16), (96, 160)), ((2, 2, 16), (64, 96)), ((2, 2, 0), (50, 70)),
                                       ((3, 2, 8), (90, 61))])
def test_split_into_equals_the_reference_batch(layout, hw):
    """Direct per-chunk merges (frames already a multiple of the grid) and the padded-pair fallback both give the
    reference batch, written into the caller's buffer itself."""
    chunker = Chunker(ChunkLayout(*layout), *hw)
    a, b = _frames(1, 2, *hw)
    out = np.full(chunker.batch_shape, 7, np.uint8)
    chunker.split_into(a, b, out)
    np.testing.assert_array_equal(out, _reference_batch(chunker, a, b))
    assert chunker.windows_inside == (chunker.padded_hw == hw)
    strided = np.zeros((*chunker.batch_shape[:3], 12), np.uint8)[..., ::2]  # not contiguous: the pair path
    chunker.split_into(a, b, strided)
    np.testing.assert_array_equal(strided, out)


def test_tiles_only_for_an_exact_tiling():
    assert Chunker(ChunkLayout(2, 2, 0), 352, 480).tiles == (2, 2)
    assert Chunker(ChunkLayout(1, 1, 0), 64, 96).tiles == (1, 1)
    assert Chunker(ChunkLayout(2, 2, 16), 352, 480).tiles is None  # overlap: chunks are not the cores
    assert Chunker(ChunkLayout(2, 2, 0), 50, 70).tiles is None  # padded: chunks reach past the frame


def _tflite_reference(path, chunker: Chunker, a: np.ndarray, b: np.ndarray, pool_hw: tuple[int, int] | None,
                      scale_xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """The decode by definition, on a separate interpreter: raw output bytes -> stitched frame of bytes ->
    INTER_AREA box average of them as offset binary (int8) -> dequantise in float64 -> float32 px."""
    ref = TfliteBackend(path, 1)
    ref.infer(_reference_batch(chunker, a, b))
    out = ref._interp.get_output_details()[0]
    raw = ref._interp.get_tensor(out["index"])
    signed = raw.dtype == np.int8
    stitched = chunker.stitch_into(raw.view(np.uint8) ^ np.uint8(0x80 if signed else 0),
                                   np.empty((chunker.height, chunker.width, 4), np.uint8))
    if pool_hw is not None:
        stitched = cv2.resize(stitched, (pool_hw[1], pool_hw[0]), interpolation=cv2.INTER_AREA)
    q = (stitched ^ np.uint8(0x80)).view(np.int8) if signed else stitched
    qp = out["quantization_parameters"]
    real = (q.astype(np.float64) - np.asarray(qp["zero_points"], np.float64)) * np.asarray(qp["scales"], np.float64)
    s = np.asarray(scale_xy, np.float64)
    flow = (real[..., :2] * s).astype(np.float32)
    unc = (np.logaddexp(0.0, real[..., 2:4] + UNC_EPS) * s).astype(np.float32)
    return flow, unc


@needs_litert
@pytest.mark.parametrize("in_dtype", ["int8", "uint8"])
def test_tflite_pooled_decode_is_bit_exact(tmp_path, in_dtype):
    """Chunk-wise pooling (exact tiling, integer factor), the stitched fallback (factor not integer or tiling
    refused) and the full-resolution decode all equal the reference decode exactly."""
    step = 0.25
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=6, shape=(4, 32, 48), out_scale=step,
                                        in_dtype=in_dtype)
    chunker = Chunker(ChunkLayout(2, 2, 0), 64, 96)
    tiled = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    stitched = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    stitched.backend.pools_tiles = False  # type: ignore[attr-defined]  # the stitched pooled decode
    frames = _frames(14, 3, 64, 96)
    for a, b in zip(frames, frames[1:]):
        for pool_hw in ((16, 24), (8, 12), (32, 48), (20, 30), None):
            want = _tflite_reference(path, chunker, a, b, pool_hw, (1.0, 1.0))
            assert np.ptp(want[0]) > 4 * step  # a field that tells pooling orders apart
            for est in (tiled, stitched):
                flow, unc = est.estimate(a, b, out_hw=pool_hw)
                assert flow.flags.c_contiguous and unc.flags.c_contiguous and flow.dtype == unc.dtype == np.float32
                np.testing.assert_array_equal(flow, want[0])
                np.testing.assert_array_equal(unc, want[1])
    assert tiled.backend._tile_plans and not stitched.backend._tile_plans  # type: ignore[attr-defined]
    # frames resized to the work size: flow scaled to image px by (3, 2) in the decode tables, same bytes
    big = [cv2.resize(f, (288, 128), interpolation=cv2.INTER_NEAREST) for f in frames[:2]]
    work = [cv2.resize(f, (96, 64), interpolation=cv2.INTER_AREA) for f in big]
    want = _tflite_reference(path, chunker, *work, (16, 24), (3.0, 2.0))
    flow, unc = tiled.estimate(*big, out_hw=(16, 24))
    np.testing.assert_array_equal(flow, want[0])
    np.testing.assert_array_equal(unc, want[1])


@needs_litert
def test_tflite_outputs_are_not_touched_by_later_frames(tmp_path):
    path, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=3, shape=(4, 32, 48), out_scale=0.25)
    est = FlowEstimator(TfliteBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    frames = _frames(5, 5, 64, 96)
    kept = []
    for i, (a, b) in enumerate(zip(frames, frames[1:])):
        flow, unc = est.estimate(a, b, out_hw=(16, 24) if i % 2 == 0 else None)
        kept.append((flow, unc, flow.copy(), unc.copy()))
    for flow, unc, flow0, unc0 in kept:
        np.testing.assert_array_equal(flow, flow0)
        np.testing.assert_array_equal(unc, unc0)
    assert not any(np.shares_memory(x[0], y[0]) or np.shares_memory(x[1], y[1]) or np.shares_memory(x[0], x[1])
                   for i, x in enumerate(kept) for y in kept[i + 1:])


def test_onnx_outputs_are_not_touched_by_later_frames(tmp_path):
    est = FlowEstimator(OnnxBackend(pointwise_model(tmp_path / "m.onnx", seed=4), 1), ChunkLayout(2, 2, 0))
    frames = _frames(6, 4, 64, 96)
    kept = [(f, u, f.copy(), u.copy()) for f, u in (est.estimate(a, b, out_hw=(16, 24))
                                                   for a, b in zip(frames, frames[1:]))]
    for flow, unc, flow0, unc0 in kept:
        np.testing.assert_array_equal(flow, flow0)
        np.testing.assert_array_equal(unc, unc0)


def test_work_copy_cache_keys_on_the_last_img2_object_only(tmp_path):
    """Resized path: estimate(f2, f3) after estimate(f1, f2) reuses f2's work copy and equals a fresh estimator;
    a different object as img1 is resized afresh; img2 is always resized afresh, so an img2 buffer refilled in
    place between calls (same object, new content) gives the new content's flow."""
    path = pointwise_model(tmp_path / "m.onnx", seed=8)

    def fresh(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return FlowEstimator(OnnxBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96)).estimate(a, b)

    est = FlowEstimator(OnnxBackend(path, 1), ChunkLayout(2, 2, 0), work_hw=(64, 96))
    f1, f2, f3, g = _frames(9, 4, 100, 150)
    est.estimate(f1, f2)
    for got, want in zip(est.estimate(f2, f3), fresh(f2, f3)):  # cache hit: f2 was the last img2
        np.testing.assert_array_equal(got, want)
    for got, want in zip(est.estimate(g, f1), fresh(g, f1)):  # g never seen: no hit
        np.testing.assert_array_equal(got, want)
    buf = f2.copy()
    est.estimate(f3, buf)
    buf[:] = g  # the same array object refilled with a new frame
    for got, want in zip(est.estimate(f3, buf), fresh(f3, g)):
        np.testing.assert_array_equal(got, want)
    for got, want in zip(est.estimate(buf, f1), fresh(g, f1)):  # buf's work copy is of its content as img2: g
        np.testing.assert_array_equal(got, want)


def test_work_copy_cache_spans_the_pair_stride(tmp_path):
    """history_frames=3 (pair_stride 3): img1 is the img2 of three calls back; each frame is resized once and the
    flow equals an uncached estimator's. One buffer reused for every frame (ambiguous identity) is not trusted."""
    path = pointwise_model(tmp_path / "m.onnx", seed=8)
    backend = OnnxBackend(path, 1)
    est = FlowEstimator(backend, ChunkLayout(2, 2, 0), work_hw=(64, 96), history_frames=3)
    resized: list[int] = []
    real_to_work = est._to_work

    def counting(img: np.ndarray, dst: np.ndarray) -> np.ndarray:
        resized.append(id(img))
        return real_to_work(img, dst)

    est._to_work = counting  # type: ignore[method-assign]
    frames = _frames(10, 8, 100, 150)
    history: list[np.ndarray] = []
    for t, frame in enumerate(frames):  # as the Pilot pairs them: the oldest of the last 3 frames with the newest
        if history:
            resized.clear()
            got = est.estimate(history[0], frame)
            want = FlowEstimator(backend, ChunkLayout(2, 2, 0), work_hw=(64, 96)).estimate(history[0], frame)
            for g, w in zip(got, want):
                np.testing.assert_array_equal(g, w)
            assert len(resized) == (2 if t <= 3 else 1)  # frame 0 (img1 until t = 3) never was an img2
        history = (history + [frame])[-3:]
    def fresh(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return FlowEstimator(backend, ChunkLayout(2, 2, 0), work_hw=(64, 96)).estimate(a, b)

    buf = frames[0].copy()
    est.estimate(frames[1], buf)
    buf[:] = frames[2]  # refilled in place: img1 is buf as it was when given as img2 (frames[0]), img2 is new
    resized.clear()
    for g, w in zip(est.estimate(buf, buf), fresh(frames[0], frames[2])):
        np.testing.assert_array_equal(g, w)
    assert len(resized) == 1
    for f in frames[3:6]:
        buf[:] = f
        resized.clear()
        got = est.estimate(buf, buf)  # buf was img2 of several of the last calls: its identity says nothing
        assert len(resized) == 2
        for g, w in zip(got, fresh(f, f)):
            np.testing.assert_array_equal(g, w)
