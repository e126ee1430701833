"""Backend factory: kind string -> a Backend (onnxruntime, LiteRT CPU, LiteRT + EdgeTPU, OpenCV DIS).

Every backend maps (B,H,W,6) u8 [frame1 BGR, frame2 BGR] -> (flow (B,H,W,2) float32 px, unc (B,H,W,2) float32
px) and has `name` and `input_shape` ((B,H,W,6), -1 where any size is accepted). The chunker owns the layout,
the backend owns quantisation. `auto` picks the fastest available: LiteRT when ai-edge-litert and the .tflite
exist (and its fixed shape fits the chunks), else onnxruntime, else DIS with a logged warning.
"""
from __future__ import annotations

import logging
from pathlib import Path

from ..types import Backend, ConfigError, ModelError
from .dis_backend import DIS_PRESETS, DisBackend
from .onnx_backend import OnnxBackend
from .tflite_backend import EDGETPU_LIBRARY, TfliteBackend, litert_available

log = logging.getLogger(__name__)

BACKEND_KINDS = ("auto", "onnx", "tflite", "edgetpu", "dis")  # the CLI / config choices
DEFAULT_ONNX = "models/edgeflownet-int8.onnx"
DEFAULT_ONNX_FP32 = "models/edgeflownet-fp32.onnx"
DEFAULT_TFLITE = "models/edgeflownet-int8.tflite"
DEFAULT_EDGETPU = "models/edgeflownet-int8_edgetpu.tflite"  # edgetpu_compiler's output name for the .tflite

_PACKAGE_ROOT = Path(__file__).resolve().parents[2]  # repo / install root that holds models/

__all__ = ["BACKEND_KINDS", "DEFAULT_EDGETPU", "DEFAULT_ONNX", "DEFAULT_ONNX_FP32", "DEFAULT_TFLITE",
           "DisBackend", "OnnxBackend", "TfliteBackend", "litert_available", "make_backend", "model_path_for",
           "resolve_model_path"]


def resolve_model_path(path: str | Path) -> Path:
    """A relative model path as given if it exists from the cwd, else beside the package (repo root)."""
    p = Path(path).expanduser()
    if p.is_absolute() or p.exists():
        return p
    beside = _PACKAGE_ROOT / p
    return beside if beside.exists() else p


def model_path_for(kind: str, model_path: str | Path | None) -> Path:
    """The model file a kind uses: the given one, or its default; an .onnx given to tflite -> its .tflite twin."""
    if kind == "onnx":
        return resolve_model_path(model_path or DEFAULT_ONNX)
    if kind in ("tflite", "edgetpu"):
        if model_path is None or str(model_path) == DEFAULT_ONNX:
            return resolve_model_path(DEFAULT_EDGETPU if kind == "edgetpu" else DEFAULT_TFLITE)
        p = Path(model_path)
        if p.suffix == ".onnx":
            p = p.with_suffix(".tflite")
            if kind == "edgetpu" and resolve_model_path(p.with_name(p.stem + "_edgetpu.tflite")).exists():
                p = p.with_name(p.stem + "_edgetpu.tflite")
        return resolve_model_path(p)
    raise ConfigError(f"backend {kind!r} has no model file")


def _auto(model_path: str | Path | None, threads: int, chunk_hw: tuple[int, int] | None) -> Backend:
    tfl = model_path_for("tflite", model_path)
    if tfl.is_file() and litert_available():
        backend = TfliteBackend(tfl, threads)
        if chunk_hw is None or tuple(backend.input_shape[1:3]) == tuple(chunk_hw):
            return backend
        log.info("auto: %s takes %s chunks, not %s: using onnxruntime", tfl, backend.input_shape[1:3], chunk_hw)
    if model_path is None:
        onnx_path = resolve_model_path(DEFAULT_ONNX)
    else:
        p = Path(model_path)
        onnx_path = resolve_model_path(p.with_suffix(".onnx") if p.suffix == ".tflite" else p)
    if onnx_path.is_file():
        return OnnxBackend(onnx_path, threads)
    if model_path is not None and str(model_path) != DEFAULT_ONNX:
        raise ModelError(f"{model_path}: model file not found (auto looked for {onnx_path} and {tfl})")
    log.warning("auto: no flow model found (%s, %s): falling back to OpenCV DIS medium", tfl, onnx_path)
    return DisBackend("medium")


def make_backend(kind: str, model_path: str | None, threads: int = 2,
                 chunk_hw: tuple[int, int] | None = None) -> Backend:
    """kind in BACKEND_KINDS (or 'dis-<preset>') -> Backend; ModelError for a missing/corrupt/wrong-I/O model.

    chunk_hw (ch, cw) px: only used by 'auto' to skip a fixed-shape .tflite that cannot take those chunks.
    """
    if kind == "onnx":
        return OnnxBackend(model_path_for("onnx", model_path), threads)
    if kind == "tflite":
        return TfliteBackend(model_path_for("tflite", model_path), threads)
    if kind == "edgetpu":
        return TfliteBackend(model_path_for("edgetpu", model_path), threads, delegate=EDGETPU_LIBRARY)
    if kind == "dis" or kind.startswith("dis-"):
        return DisBackend(kind[4:] if kind.startswith("dis-") else "medium")
    if kind == "auto":
        return _auto(model_path, threads, chunk_hw)
    raise ConfigError(f"backend {kind!r}: allowed {list(BACKEND_KINDS)} or dis-{{{','.join(DIS_PRESETS)}}}")
