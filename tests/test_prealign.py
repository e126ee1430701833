"""Per-chunk pre-alignment (prealign.py): the shift estimate, its gates, the shifted chunks, and the flow it gives."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.chunker import Chunker, ChunkLayout
from efn_pilot.estimator import FlowEstimator, PerceptionParams, make_perception
from efn_pilot.prealign import PreAlignment, ShiftEstimator
from efn_pilot.types import BackendError, ConfigError, Frame

REPO = Path(__file__).resolve().parents[1]
SHIPPED_ONNX = REPO / "models" / "edgeflownet-int8.onnx"


def _texture(h: int, w: int, seed: int = 0, sigma: float = 1.5) -> np.ndarray:
    rng = np.random.default_rng(seed)
    base = cv2.GaussianBlur(rng.uniform(0, 255, (h, w, 3)).astype(np.float32), (0, 0), sigma)
    return cv2.normalize(base, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def _moved_pair(dx: int, dy: int, h: int = 352, w: int = 480, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """frame1 and frame2 with frame2(x + (dx, dy)) = frame1(x): the content moves by (dx, dy) px, integers."""
    pad = 64
    big = _texture(h + 2 * pad, w + 2 * pad, seed)
    a = big[pad:pad + h, pad:pad + w]
    b = big[pad - dy:pad - dy + h, pad - dx:pad - dx + w]
    return np.ascontiguousarray(a), np.ascontiguousarray(b)


class _Spy:
    """A backend stand-in that records its batches and returns zero flow (so the output is the shift alone)."""

    def __init__(self) -> None:
        self.name, self.input_shape, self.size_multiple_px = "spy", (-1, -1, -1, 6), 16
        self.batches: list[np.ndarray] = []

    def infer(self, batch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.batches.append(batch.copy())
        z = np.zeros((*batch.shape[:3], 2), np.float32)
        return z, z + 1.0


def test_phase_correlation_finds_each_chunks_translation() -> None:
    a, b = _moved_pair(13, -9)
    chunker = Chunker(ChunkLayout(2, 2), 352, 480)
    est = ShiftEstimator(PreAlignment(downsample=1))
    shifts = est.shifts(a, b, chunker.windows, chunker.max_shift_px)
    assert shifts.tolist() == [[13, -9]] * 4
    assert all(m.applied and m.response > 0.3 and m.sad_shift < 0.2 * m.sad_zero for m in est.last)
    # at half resolution the estimate is still within a px, as the network takes the rest
    half = ShiftEstimator(PreAlignment(downsample=2)).shifts(a, b, chunker.windows, chunker.max_shift_px)
    assert np.abs(half - (13, -9)).max() <= 1


def test_gates_leave_small_and_unclear_shifts_unapplied() -> None:
    chunker = Chunker(ChunkLayout(2, 2), 352, 480)
    a, b = _moved_pair(2, 1)
    est = ShiftEstimator(PreAlignment(min_shift_px=4.0))
    assert not est.shifts(a, b, chunker.windows, chunker.max_shift_px).any()
    assert [round(m.dx_px) for m in est.last] == [2] * 4 and not any(m.applied for m in est.last)
    # two unrelated textures: the phase correlation still finds peaks (responses of 0.1-0.3 are common), but no
    # shift makes the chunks match, so the difference check rejects every one of them
    est = ShiftEstimator(PreAlignment(min_response=0.0))
    for seed in range(1, 6):
        a, b = _texture(352, 480, seed), _texture(352, 480, seed + 10)
        assert not est.shifts(a, b, chunker.windows, chunker.max_shift_px).any()
        assert all(m.sad_shift >= 0.9 * m.sad_zero for m in est.last)  # (both 0 where the peak was under 4 px)
    assert ShiftEstimator(PreAlignment(min_response=0.0, max_sad_ratio=10.0)).shifts(
        a, b, chunker.windows, chunker.max_shift_px).any()  # without the check some would have been applied
    # a flat grey frame pair: nothing to correlate, nothing applied
    flat = np.full((352, 480, 3), 128, np.uint8)
    assert not est.shifts(flat, flat, chunker.windows, chunker.max_shift_px).any()


def test_a_fast_object_over_a_still_background_is_not_aligned_to() -> None:
    """The phase-correlation peak can be a strongly textured object's: aligning the chunk to it would leave the
    background, most of the chunk, a large residual; the difference check keeps the chunk as it is."""
    bg = cv2.GaussianBlur(_texture(176, 240, 7), (0, 0), 3.0)  # a soft background that stays put
    obj = _texture(100, 140, 8, sigma=0.8)  # a sharp object that moves 30 px
    a, b = bg.copy(), bg.copy()
    a[30:130, 20:160] = obj
    b[30:130, 50:190] = obj
    est = ShiftEstimator(PreAlignment(min_response=0.0))
    shifts = est.shifts(a, b, ((slice(0, 176), slice(0, 240)),), 120)
    assert not shifts.any() and round(est.last[0].dx_px) == 30 and est.last[0].sad_shift > 0.85 * est.last[0].sad_zero


def test_shifted_chunks_read_frame_two_from_the_whole_frame_with_replicated_edges() -> None:
    a, b = _texture(96, 128, 3), _texture(96, 128, 4)
    chunker = Chunker(ChunkLayout(2, 2), 96, 128)
    shifts = np.array([[5, 3], [0, 0], [-7, 0], [10, -20]], np.int32)
    out = np.empty(chunker.batch_shape, np.uint8)
    chunker.split_shifted_into(a, b, shifts, out)
    padded = cv2.copyMakeBorder(b, 64, 64, 64, 64, cv2.BORDER_REPLICATE)
    for i, (ys, xs) in enumerate(chunker.windows):
        dx, dy = shifts[i]
        assert np.array_equal(out[i, ..., :3], a[ys, xs])  # frame 1 is never moved
        want = padded[ys.start + 64 + dy:ys.stop + 64 + dy, xs.start + 64 + dx:xs.stop + 64 + dx]
        assert np.array_equal(out[i, ..., 3:], want)
    # chunk 0 (top left) moved right/down reads real frame-2 content from the chunk beside it
    assert np.array_equal(out[0, 0, -5:, 3:], b[3, 64:69])
    cf = np.empty((4, 6, 48, 64), np.float32)
    chunker.split_shifted_into(a, b, shifts, cf, channels_first=True)
    assert np.array_equal(cf, out.transpose(0, 3, 1, 2).astype(np.float32))
    with pytest.raises(BackendError, match=r"\|shift\| <= 32 px"):
        chunker.split_shifted_into(a, b, np.array([[33, 0]] * 4), out)
    with pytest.raises(BackendError, match=r"expected \(4, 2\)"):
        chunker.split_shifted_into(a, b, np.zeros((3, 2), np.int32), out)


def test_the_shift_goes_back_into_each_chunks_flow_on_full_and_pooled_grids() -> None:
    a, b = _moved_pair(20, 6, 192, 256)
    spy = _Spy()
    est = FlowEstimator(spy, ChunkLayout(2, 2), None, prealign=PreAlignment(downsample=1))  # type: ignore[arg-type]
    flow, unc = est.estimate(a, b)
    assert est.last_shifts.tolist() == [[20, 6]] * 4
    assert np.allclose(flow, (20.0, 6.0)) and np.allclose(unc, 1.0)  # zero residual: the flow is the shift
    assert np.array_equal(spy.batches[-1][0, ..., 3:], b[6:102, 20:148])  # chunk 0's frame 2, moved
    # at a work size the shift (work px) comes back in px of the input frame
    est = FlowEstimator(spy, ChunkLayout(2, 2), (96, 128), prealign=PreAlignment(downsample=1))  # type: ignore[arg-type]
    flow, _ = est.estimate(a, b)
    assert est.last_shifts.tolist() == [[10, 3]] * 4 and np.allclose(flow, (20.0, 6.0))
    # off: the same backend sees the unmoved frames and the flow is its own
    plain = FlowEstimator(spy, ChunkLayout(2, 2), None)  # type: ignore[arg-type]
    assert np.allclose(plain.estimate(a, b)[0], 0.0) and plain.last_shifts is None


@pytest.mark.skipif(not SHIPPED_ONNX.is_file(), reason="shipped int8 ONNX model not present")
def test_prealignment_lowers_the_shipped_models_error_on_a_large_translation() -> None:
    """Why it exists: one network pass is imprecise on a 30 px translation and precise on what is left after the
    phase correlation took it out. Real onnxruntime session, 2x2 chunks at 480x352, the fast (in-place) path, and
    the pooled-grid path the daemon uses."""
    pytest.importorskip("onnxruntime")
    from efn_pilot.backends import make_backend

    backend = make_backend("onnx", str(SHIPPED_ONNX), 2)
    a, b = _moved_pair(30, -8)
    inner = np.s_[40:-40, 40:-40]
    plain = FlowEstimator(backend, ChunkLayout(2, 2), (352, 480))
    aligned = FlowEstimator(backend, ChunkLayout(2, 2), (352, 480), prealign=PreAlignment())
    e0 = np.linalg.norm(plain.estimate(a, b)[0][inner] - (30.0, -8.0), axis=-1).mean()
    flow, _ = aligned.estimate(a, b)
    e1 = np.linalg.norm(flow[inner] - (30.0, -8.0), axis=-1).mean()
    assert aligned.last_shifts is not None and e1 < 1.0 and e1 < 0.5 * e0, (e0, e1)
    pooled, _ = aligned.estimate(a, b, out_hw=(88, 120))
    assert pooled.shape == (88, 120, 2)
    assert np.abs(pooled - cv2.resize(flow, (120, 88), interpolation=cv2.INTER_AREA)).max() < 0.05


def test_perception_config_turns_it_on_and_rejects_bad_values(tmp_path: Path) -> None:
    pytest.importorskip("onnxruntime")
    from model_fixtures import pointwise_model

    path = pointwise_model(tmp_path / "m.onnx")
    base = dict(backend="onnx", model_path=str(path), chunks="2x2", threads=1, work_width=160, work_height=96)
    p = make_perception(PerceptionParams(**base, prealign=True, prealign_min_shift_px=3.0, prealign_min_response=0.1,
                                         prealign_downsample=1, prealign_max_sad_ratio=0.7))
    assert p.estimator.prealign == PreAlignment(3.0, 0.1, 1, 0.7)
    assert make_perception(PerceptionParams(**base)).estimator.prealign == PreAlignment()  # on by default
    assert make_perception(PerceptionParams(**base, prealign=False)).estimator.prealign is None
    a, b = _moved_pair(24, 0, 192, 320)
    ff = p.perceive(Frame(a, 0.0, 1), Frame(b, 0.05, 2))
    assert p.estimator.last_shifts is not None and np.abs(p.estimator.last_shifts - (12, 0)).max() <= 1
    assert np.isfinite(ff.flow).all()
    for kw, msg in ((dict(prealign_downsample=3), "downsample 3: must be 1, 2 or 4"),
                    (dict(prealign_min_response=1.5), r"min_response 1.5: must be in \[0, 1\]"),
                    (dict(prealign_min_shift_px=-1.0), r"min_shift_px -1.0: must be in \[0, 1000\]"),
                    (dict(prealign_max_sad_ratio=11.0), r"max_sad_ratio 11.0: must be in \[0, 10\]")):
        with pytest.raises(ConfigError, match=msg):
            make_perception(PerceptionParams(**base, prealign=True, **kw))
    dis = make_perception(PerceptionParams(backend="dis", prealign=True))  # DIS is coarse-to-fine already
    assert dis.estimator.prealign is None


def test_a_training_pair_is_prealigned_like_a_chunk() -> None:
    """prealign_pair (the training stream's prealign_fraction): frame 1 as is, frame 2 moved by the measured shift,
    the label minus that shift; a pair under the gates unchanged."""
    from efn_pilot.model.stream import prealign_pair

    a, b = _moved_pair(30, -5, 192, 256)
    flow = np.broadcast_to(np.float32([30.0, -5.0]), (192, 256, 2)).copy()
    a2, b2, f2 = prealign_pair(ShiftEstimator(PreAlignment()), a, b, flow)
    s = np.round(flow[0, 0] - f2[0, 0]).astype(int)
    assert np.abs(s - (30, -5)).max() <= 1 and np.allclose(f2, flow - s)
    assert a2 is a and np.array_equal(b2[10:-10, 10:-40], b[10 + s[1]:-10 + s[1], 10 + s[0]:-40 + s[0]])
    small_a, small_b = _moved_pair(2, 1, 192, 256)
    small = np.broadcast_to(np.float32([2.0, 1.0]), (192, 256, 2))
    out = prealign_pair(ShiftEstimator(PreAlignment()), small_a, small_b, small)
    assert out[1] is small_b and out[2] is small


def test_stream_and_config_take_prealign_fraction() -> None:
    torch = pytest.importorskip("torch")
    from efn_pilot.model.stream import GeneratedBatches, Stage
    from efn_pilot.model.train import TrainConfig

    from efn_pilot.model.generator import GeneratorParams

    stages = [Stage(10**9, 128, 160, 4.0, 24.0)]  # backgrounds moving up to 24 px, slow objects, no photometric change
    base = GeneratorParams(clean_fraction=1.0)
    plain = next(iter(GeneratedBatches(stages, 8, seed=3, texture_count=4, base=base)))
    aligned = next(iter(GeneratedBatches(stages, 8, seed=3, texture_count=4, base=base, prealign_fraction=1.0)))
    assert torch.equal(plain[0][:, :3], aligned[0][:, :3])  # the same samples (no extra random draw at 1.0)
    moved = 0
    for i in range(8):
        d = plain[1][i] - aligned[1][i]  # per pair the label moved by one whole-px vector, or not at all
        assert torch.allclose(d, d[:, :1, :1].expand_as(d), atol=1e-3) and torch.allclose(d, d.round(), atol=1e-3)
        moved += int(d.abs().max() > 0)
    assert moved >= 1  # (seed 3: one of the eight; the gates leave the others, whose backgrounds barely move)
    assert TrainConfig(prealign_fraction=0.5).prealign_fraction == 0.5
    with pytest.raises(ValueError, match=r"prealign_fraction.*\[0, 1\]"):
        TrainConfig(prealign_fraction=1.5)
    with pytest.raises(ValueError, match="prealign_fraction"):
        GeneratedBatches(stages, 2, seed=0, prealign_fraction=-0.1)


def test_the_shift_field_on_a_grid_is_the_box_average_of_the_full_one() -> None:
    chunker = Chunker(ChunkLayout(2, 2), 352, 480)
    shifts = np.array([[12, 3], [-5, 0], [0, 7], [30, -9]], np.int32)
    full = chunker.shift_field(shifts)
    assert full.shape == (352, 480, 2) and full[0, 0].tolist() == [12, 3] and full[-1, -1].tolist() == [30, -9]
    for grid in ((88, 120), (96, 128), (44, 60), (37, 53)):  # tiles that align with the cores, and ones that do not
        want = cv2.resize(full, grid[::-1], interpolation=cv2.INTER_AREA)
        assert np.allclose(chunker.shift_field(shifts, grid), want, atol=1e-4), grid


def test_tflite_in_place_path_with_pooling_takes_the_shifted_chunks(tmp_path: Path) -> None:
    """The daemon's path: LiteRT fills its input tensor in place and pools in the graph onto the behaviours' grid.
    With a pointwise model the pooled flow must equal the model on the shifted chunks, pooled, plus the shift."""
    from efn_pilot.backends import litert_available

    if not litert_available():
        pytest.skip("ai-edge-litert not installed")
    from efn_pilot.backends import make_backend
    from model_fixtures import tflite_pointwise_model

    path, w, b = tflite_pointwise_model(tmp_path / "m.tflite", shape=(4, 176, 240), pool_factor=4)
    backend = make_backend("tflite", str(path), 1)
    est = FlowEstimator(backend, ChunkLayout(2, 2), (352, 480), prealign=PreAlignment())
    a, b2 = _moved_pair(16, 9)
    flow, _ = est.estimate(a, b2, out_hw=(88, 120))
    shifts = est.last_shifts
    assert shifts is not None and np.abs(shifts - (16, 9)).max() <= 1
    chunker = est.chunker_for(352, 480)
    batch = np.empty(chunker.batch_shape, np.uint8)
    chunker.split_shifted_into(a, b2, shifts, batch)
    ref = (batch.reshape(-1, 6).astype(np.float32) @ w.T + b)[:, :2].reshape(*batch.shape[:3], 2)
    full, _ = chunker.stitch(ref.astype(np.float32), None)
    want = cv2.resize(full + chunker.shift_field(shifts), (120, 88), interpolation=cv2.INTER_AREA)
    err = np.abs(flow - want)
    assert err.max() < 1.0 and err.mean() < 0.4, (err.max(), err.mean())  # the tiny model's output step is 1 px
    plain = FlowEstimator(backend, ChunkLayout(2, 2), (352, 480)).estimate(a, b2, out_hw=(88, 120))[0]
    assert np.abs(flow - plain).mean() > 5  # the chunks really were moved


def test_startup_log_line_says_what_perception_runs(tmp_path: Path) -> None:
    """The daemon logs the perception it built: the resolved backend, the chunks and work size, and whether
    pre-alignment is really on (read from the chunked estimator, also inside the coarse/refine wrappers)."""
    pytest.importorskip("onnxruntime")
    from model_fixtures import pointwise_model

    from efn_pilot.pilot import describe_perception

    path = pointwise_model(tmp_path / "m.onnx")
    base = dict(backend="onnx", model_path=str(path), chunks="2x2", threads=1, work_width=160, work_height=96)
    for kw, want in ((dict(), "prealign on, coarse pass off, refine pass off"),
                     (dict(prealign=False), "prealign off, coarse pass off, refine pass off"),
                     (dict(coarse_pass=True, refine_pass=True), "prealign on, coarse pass on, refine pass on")):
        params = PerceptionParams(**base, **kw)
        line = describe_perception(params, make_perception(params))
        assert line.startswith("onnx:") and "2x2 chunks, overlap 0 px at 160x96 px" in line, line
        assert line.endswith(want), line
    dis = PerceptionParams(backend="dis", chunks="2x2")
    assert "OpenCV DIS medium" in describe_perception(dis, make_perception(dis))


def test_prealign_is_on_by_default_and_off_in_gap_mode() -> None:
    """The shipped params: pre-alignment on for free_space and dodge, off for gap (params/gap.yaml: behind the
    wall's shift the gap's small flow becomes a residual the network under-estimates, and the gap disappears)."""
    from efn_pilot.config import load_config, standard_param_files

    on = {m: load_config(standard_param_files(m)).perception.prealign for m in ("free_space", "gap", "dodge")}
    assert on == {"free_space": True, "gap": False, "dodge": True}
