"""Chunker: layout parsing, chunk geometry, and exact reassembly checked with real onnxruntime sessions."""
from __future__ import annotations

import numpy as np
import onnxruntime as ort
import pytest

from efn_pilot.backends import OnnxBackend
from efn_pilot.chunker import Chunker, ChunkLayout, plan_axis
from efn_pilot.types import BackendError, ConfigError

from model_fixtures import pointwise_model, spatial_model

LAYOUTS = [(1, 1, 0), (2, 2, 0), (2, 2, 16), (2, 3, 0), (2, 3, 16), (4, 4, 0), (4, 4, 16), (4, 4, 32), (2, 2, 32)]
SPATIAL_RADIUS_PX = 2  # spatial_model: two 3x3 convs


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    d = tmp_path_factory.mktemp("models")
    pw, sp = pointwise_model(d / "pointwise.onnx", seed=1), spatial_model(d / "spatial.onnx", seed=2)
    return {"pointwise": pw, "spatial": sp}


def _full_frame(session: ort.InferenceSession, img1: np.ndarray, img2: np.ndarray) -> np.ndarray:
    """Unchunked reference: the raw session on the unpadded frame pair -> (H,W,4)."""
    x = np.concatenate([img1, img2], axis=2)[None].transpose(0, 3, 1, 2).astype(np.float32)
    return session.run(None, {"frames": x})[0][0].transpose(1, 2, 0)


def _pair(rng: np.random.Generator, h: int, w: int) -> tuple[np.ndarray, np.ndarray]:
    return (rng.integers(0, 256, (h, w, 3), dtype=np.uint8), rng.integers(0, 256, (h, w, 3), dtype=np.uint8))


def test_parse_and_reject():
    assert ChunkLayout.parse("2x3", overlap_px=16) == ChunkLayout(2, 3, 16)
    assert ChunkLayout.parse(" 1X1 ") == ChunkLayout(1, 1, 0)
    for bad in ("2", "2x", "axb", "0x2", "2x2x2", ""):
        with pytest.raises(ConfigError, match="chunk"):
            ChunkLayout.parse(bad)
    with pytest.raises(ConfigError, match="overlap"):
        ChunkLayout(2, 2, -1)


def test_paper_geometry():
    """2x2 at 480x352: 240x176 chunks; +16 overlap -> 256x192 reaching 16 px past the seam (paper table V)."""
    c = Chunker(ChunkLayout(2, 2, 0), 352, 480)
    assert c.batch_shape == (4, 176, 240, 6) and c.padded_hw == (352, 480)
    c = Chunker(ChunkLayout(2, 2, 16), 352, 480)
    assert c.batch_shape == (4, 192, 256, 6)
    assert c.rows_plan.starts == (0, 160) and c.cols_plan.starts == (0, 224)
    assert c.rows_plan.core_offsets == (0, 16) and c.cols_plan.core_offsets == (0, 16)


@pytest.mark.parametrize("size,parts,overlap", [(352, 2, 0), (352, 4, 32), (100, 3, 16), (37, 2, 8), (5, 1, 0),
                                                (480, 3, 7)])
def test_axis_plan_invariants(size, parts, overlap):
    p = plan_axis(size, parts, overlap)
    assert p.window % 16 == 0 and p.padded >= size and p.core * parts == p.padded
    for i, (s, off) in enumerate(zip(p.starts, p.core_offsets)):
        assert 0 <= s and s + p.window <= p.padded  # windows stay inside the padded frame
        assert 0 <= off and off + p.core <= p.window  # the core lies inside its window
        assert s + off == i * p.core
        if 0 < i:  # the kept core starts at least `overlap` px into the window (context past the seam)
            assert off >= overlap
        if i < parts - 1:
            assert p.window - off - p.core >= overlap


def test_split_content_matches_frame():
    rng = np.random.default_rng(3)
    a, b = _pair(rng, 96, 128)
    c = Chunker(ChunkLayout(2, 2, 16), 96, 128)
    batch = c.split(a, b)
    ch, cw = c.chunk_hw
    y0, x0 = c.rows_plan.starts[1], c.cols_plan.starts[0]
    np.testing.assert_array_equal(batch[2, ..., :3], a[y0:y0 + ch, x0:x0 + cw])
    np.testing.assert_array_equal(batch[2, ..., 3:], b[y0:y0 + ch, x0:x0 + cw])


def test_too_large_overlap_is_config_error():
    with pytest.raises(ConfigError, match="overlap 64 px is too large"):
        Chunker(ChunkLayout(4, 4, 64), 64, 64)


@pytest.mark.parametrize("layout", LAYOUTS, ids=lambda t: f"{t[0]}x{t[1]}+{t[2]}")
def test_pointwise_chunked_equals_full_frame(models, layout):
    """1x1-conv model: chunked + stitched == unchunked onnxruntime inference, exactly, at random sizes."""
    session = ort.InferenceSession(str(models["pointwise"]), providers=["CPUExecutionProvider"])
    backend = OnnxBackend(models["pointwise"], threads=1)
    rng = np.random.default_rng(sum(layout))
    for h, w in [(352, 480), tuple(rng.integers(40, 300, 2)), tuple(rng.integers(40, 300, 2))]:
        h, w = int(h), int(w)
        a, b = _pair(rng, h, w)
        try:
            chunker = Chunker(ChunkLayout(*layout), h, w)
        except ConfigError:
            continue  # overlap larger than a chunk at this size: rejected, tested elsewhere
        flow, unc = chunker.stitch(*backend.infer(chunker.split(a, b)))
        ref = _full_frame(session, a, b)
        assert flow.shape == (h, w, 2) and unc.shape == (h, w, 2)
        np.testing.assert_array_equal(flow, ref[..., :2])
        np.testing.assert_array_equal(unc, np.logaddexp(0, ref[..., 2:] + np.float32(1e-3)).astype(np.float32))


@pytest.mark.parametrize("layout", [(2, 2, 16), (2, 3, 16), (4, 4, 32), (2, 2, 2), (3, 2, 4)],
                         ids=lambda t: f"{t[0]}x{t[1]}+{t[2]}")
def test_spatial_overlap_covers_receptive_field(models, layout):
    """3x3x2 model: overlap >= receptive radius -> exact equality away from the frame border."""
    session = ort.InferenceSession(str(models["spatial"]), providers=["CPUExecutionProvider"])
    backend = OnnxBackend(models["spatial"], threads=1)
    rng = np.random.default_rng(7)
    for h, w in [(352, 480), (150, 221)]:
        a, b = _pair(rng, h, w)
        chunker = Chunker(ChunkLayout(*layout), h, w)
        flow, _ = chunker.stitch(*backend.infer(chunker.split(a, b)))
        ref = _full_frame(session, a, b)[..., :2]
        r = SPATIAL_RADIUS_PX  # the frame border sees edge padding where the full frame sees zeros
        np.testing.assert_array_equal(flow[r:-r, r:-r], ref[r:-r, r:-r])


def test_spatial_without_overlap_breaks_at_seams(models):
    """The same model with overlap 0 differs exactly along the seams: the test above can fail."""
    session = ort.InferenceSession(str(models["spatial"]), providers=["CPUExecutionProvider"])
    backend = OnnxBackend(models["spatial"], threads=1)
    a, b = _pair(np.random.default_rng(8), 352, 480)
    chunker = Chunker(ChunkLayout(2, 2, 0), 352, 480)
    flow, _ = chunker.stitch(*backend.infer(chunker.split(a, b)))
    diff = np.abs(flow - _full_frame(session, a, b)[..., :2]).max(axis=-1) > 0
    seam = np.zeros_like(diff)
    seam[176 - 2:176 + 2, :] = True
    seam[:, 240 - 2:240 + 2] = True
    assert diff[seam].any() and not diff[~seam].any()


@pytest.mark.parametrize("layout", [(2, 2, 0), (2, 2, 16), (2, 3, 16), (1, 1, 0)], ids=lambda t: f"{t[0]}x{t[1]}+{t[2]}")
def test_split_into_and_stitch_into_match_split_and_stitch(layout):
    """The in-place hot path: channels-first float batch == split() transposed; raw stitch == stitch()."""
    rng = np.random.default_rng(11)
    for h, w in [(352, 480), (75, 131)]:  # exact grid and edge-padded
        a, b = _pair(rng, h, w)
        c = Chunker(ChunkLayout(*layout), h, w)
        ref = c.split(a, b)
        nchw = np.full((c.layout.n_chunks, 6, *c.chunk_hw), -1.0, np.float32)
        c.split_into(a, b, nchw, channels_first=True)
        np.testing.assert_array_equal(nchw, ref.transpose(0, 3, 1, 2).astype(np.float32))
        ph, pw = c.padded_hw  # edge padding repeats the last row / column
        np.testing.assert_array_equal(c.pair(a, b)[h:, :w, :3], np.broadcast_to(a[-1:], (ph - h, w, 3)))
        chunks = rng.integers(0, 2**16, (c.layout.n_chunks, *c.chunk_hw, 2), dtype=np.uint16)
        flow, _ = c.stitch(chunks, None)
        np.testing.assert_array_equal(c.stitch_into(chunks[..., 1], np.empty((h, w), np.uint16)), flow[..., 1])
        planar = np.empty((2, h, w), np.uint16)
        c.stitch_into(np.ascontiguousarray(chunks.transpose(0, 3, 1, 2)), planar, channels_first=True)
        np.testing.assert_array_equal(planar, flow.transpose(2, 0, 1))


def test_split_into_rejects_wrong_buffer():
    c = Chunker(ChunkLayout(2, 2, 0), 64, 64)
    a = np.zeros((64, 64, 3), np.uint8)
    with pytest.raises(BackendError, match="output buffer"):
        c.split_into(a, a, np.empty((4, 32, 32, 3), np.uint8))
    with pytest.raises(BackendError, match="stitch expected 4 chunks"):
        c.stitch_into(np.zeros((3, 32, 32, 2), np.float32), np.empty((64, 64, 2), np.float32))
