"""The batch-1 copy of a TFLite file for the coarse pass (export --coarse-tflite, tflite_export.rebatch_tflite).

Real LiteRT interpreters on the shipped model and on small built models: the copy must compute exactly what the
batch-4 file computes for each item, and a file the rewrite cannot handle must be refused, not written wrong."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("ai_edge_litert")
pytest.importorskip("flatbuffers")

from efn_pilot.coarse_fusion import coarse_tflite_path  # noqa: E402
from efn_pilot.model.tflite_export import rebatch_tflite, rebatched_mismatch  # noqa: E402
from efn_pilot.types import ModelError  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
SHIPPED = REPO / "models" / "edgeflownet-int8.tflite"


def _frames(n: int, h: int, w: int, seed: int = 0) -> np.ndarray:
    """n real-looking (textured, shifted) u8 pairs (n,h,w,6): smooth noise and its 3-px shift."""
    import cv2

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        big = cv2.GaussianBlur(rng.integers(0, 256, (h + 8, w + 8, 3)).astype(np.float32), (0, 0), 1.5)
        a, b = big[4 : 4 + h, 4 : 4 + w], big[4 : 4 + h, 1 : 1 + w]
        out.append(np.concatenate([a, b], 2).clip(0, 255).astype(np.uint8))
    return np.stack(out)


def test_names_of_the_batch_one_sibling() -> None:
    assert coarse_tflite_path(Path("models/edgeflownet-int8.tflite")) == Path("models/edgeflownet-int8-b1.tflite")
    assert coarse_tflite_path(Path("m/edgeflownet-int8_edgetpu.tflite")) == Path("m/edgeflownet-int8-b1_edgetpu.tflite")


@pytest.mark.skipif(not SHIPPED.is_file(), reason="shipped TFLite model not present")
def test_shipped_model_copy_has_batch_one_and_the_same_outputs(tmp_path: Path) -> None:
    from efn_pilot.backends.tflite_backend import TfliteBackend

    dst = rebatch_tflite(SHIPPED, tmp_path / "b1.tflite", 1)
    one, four = TfliteBackend(dst, 1), TfliteBackend(SHIPPED, 1)
    assert one.input_shape == (1, 176, 240, 6) and four.input_shape == (4, 176, 240, 6)
    x = _frames(4, 176, 240)
    assert rebatched_mismatch(SHIPPED, dst, x) == 0
    f1, u1 = one.infer(x[2:3])
    f4, u4 = four.infer(x)
    assert np.array_equal(f1[0], f4[2]) and np.array_equal(u1[0], u4[2])
    assert np.abs(f1).max() > 0.5  # a shifted textured pair gives flow: the comparison is not of zeros


def test_a_changed_weight_is_seen_by_the_check(tmp_path: Path) -> None:
    import flatbuffers
    from ai_edge_litert import schema_py_generated as s
    from model_fixtures import tflite_pointwise_model

    src, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", seed=1, shape=(4, 16, 24), pool_factor=4)
    dst = rebatch_tflite(src, tmp_path / "b1.tflite", 1)
    x = _frames(4, 16, 24, seed=1)
    assert rebatched_mismatch(src, dst, x) == 0
    m = s.ModelT.InitFromObj(s.Model.GetRootAsModel(dst.read_bytes(), 0))
    w = m.buffers[m.subgraphs[0].tensors[1].buffer]
    w.data = (np.asarray(w.data, np.uint8) ^ np.uint8(1)).tolist()  # every int8 filter tap off by one step
    b = flatbuffers.Builder(1024)
    b.Finish(m.Pack(b), file_identifier=b"TFL3")
    bad = tmp_path / "bad.tflite"
    bad.write_bytes(bytes(b.Output()))
    assert rebatched_mismatch(src, bad, x) > 0


def test_an_op_across_the_batch_is_refused(tmp_path: Path) -> None:
    import flatbuffers
    from ai_edge_litert import schema_py_generated as s
    from model_fixtures import tflite_pointwise_model

    src, _, _ = tflite_pointwise_model(tmp_path / "m.tflite", shape=(4, 16, 24))
    m = s.ModelT.InitFromObj(s.Model.GetRootAsModel(src.read_bytes(), 0))
    m.operatorCodes[0].builtinCode = m.operatorCodes[0].deprecatedBuiltinCode = s.BuiltinOperator.RESHAPE
    b = flatbuffers.Builder(1024)
    b.Finish(m.Pack(b), file_identifier=b"TFL3")
    odd = tmp_path / "odd.tflite"
    odd.write_bytes(bytes(b.Output()))
    with pytest.raises(ModelError, match="RESHAPE is not known to be per batch item"):
        rebatch_tflite(odd, tmp_path / "out.tflite", 1)
    assert not (tmp_path / "out.tflite").exists()
    (tmp_path / "junk.tflite").write_bytes(b"not a model at all")
    with pytest.raises(ModelError, match="junk.tflite: not a TFLite model"):
        rebatch_tflite(tmp_path / "junk.tflite", tmp_path / "out.tflite", 1)
    with pytest.raises(ModelError, match="batch 0: allowed 1-64"):
        rebatch_tflite(src, tmp_path / "out.tflite", 0)


def _export(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "efn_pilot.cli", "export", *args], capture_output=True, text=True,
                          cwd=REPO, timeout=300)


@pytest.mark.skipif(not SHIPPED.is_file(), reason="shipped TFLite model not present")
def test_export_coarse_tflite_writes_the_verified_copy_and_nothing_else(tmp_path: Path) -> None:
    pytest.importorskip("torch")
    (tmp_path / "edgeflownet-int8.tflite").write_bytes(SHIPPED.read_bytes())
    r = _export("--coarse-tflite", "--out-dir", str(tmp_path))
    assert r.returncode == 0, r.stderr[-800:]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["edgeflownet-int8-b1.tflite", "edgeflownet-int8.tflite"]
    assert "outputs identical" in r.stdout and "edgetpu_compiler -s" in r.stdout
    empty = tmp_path / "empty"
    empty.mkdir()
    r = _export("--coarse-tflite", "--out-dir", str(empty))
    assert r.returncode != 0 and "no TFLite file to copy" in r.stderr and "Traceback" not in r.stderr
    r = _export("--coarse-tflite", "--tflite-only", "--out-dir", str(tmp_path))
    assert r.returncode != 0 and "--coarse-tflite works alone" in r.stderr and "Traceback" not in r.stderr
