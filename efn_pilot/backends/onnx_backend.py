"""onnxruntime backend: (B,H,W,6) u8 -> (flow (B,H,W,2) px, unc (B,H,W,2) px) with the shipped ONNX model I/O.

Model I/O (API): one input (B,6,H,W) float32 raw 0-255 BGR [frame1, frame2], one output (B,4,H,W)
[flow x px, flow y px, S_x, S_y]; unc = softplus(S + 1e-3). Dims may be dynamic (H, W multiples of 16).
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Any, Callable

import cv2
import numpy as np

from ..types import BackendError, ConfigError, ModelError

OPT_LEVELS = {"basic": "ORT_ENABLE_BASIC", "extended": "ORT_ENABLE_EXTENDED", "all": "ORT_ENABLE_ALL"}
UNC_EPS = 1e-3  # softplus(S + 1e-3): the loss's uncertainty parameterisation (reference.md sec. 2)
# onnxruntime's u8 x s8 int8 kernels for x86 CPUs without VNNI (AVX2, AVX-512 before VNNI) add pairs of 8-bit
# products in 16 bits, which saturate: on a 2-core AVX2 EPYC the shipped model's int8 2x2 FlyingChairs EPE was 4.78
# px instead of 3.91 (one pair 10.8 against 3.3 in LiteRT). This entry makes them compute the products exactly
# (u8 x u8 lowering); CPUs with VNNI are exact already and unaffected. Measured: with it, 3.91 on that CPU too.
EXACT_INT8_ENTRY = ("session.x64quantprecision", "1")


def exact_int8_options(threads: int, opt_level: str = "all") -> Any:
    """onnxruntime SessionOptions for every session of this project: sequential, `threads` intra-op, int8
    products exact on every x86 CPU (EXACT_INT8_ENTRY)."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.graph_optimization_level = getattr(ort.GraphOptimizationLevel, OPT_LEVELS[opt_level])
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    opts.intra_op_num_threads = max(1, int(threads))
    opts.inter_op_num_threads = 1
    opts.log_severity_level = 3
    opts.add_session_config_entry(*EXACT_INT8_ENTRY)
    return opts



def softplus(x: np.ndarray) -> np.ndarray:
    """Numerically stable log(1 + exp(x)), float32."""
    return np.logaddexp(np.float32(0.0), x).astype(np.float32, copy=False)


def softplus_fast(x: np.ndarray, eps: float = 0.0) -> np.ndarray:
    """softplus(x + eps) in place on a C-contiguous float32 array (max(x,0) + log(1 + exp(-|x|)), SIMD cv2
    exp/log: ~10x faster than np.logaddexp, within 1e-6 of it); returns x."""
    x2 = x.reshape(-1, x.shape[-1])
    if eps:
        x2 += np.float32(eps)
    t = np.abs(x2)
    np.negative(t, out=t)
    cv2.exp(t, dst=t)
    t += np.float32(1.0)
    cv2.log(t, dst=t)
    np.maximum(x2, np.float32(0.0), out=x2)
    x2 += t
    return x


Fill = Callable[[np.ndarray], None]  # writes the model's input batch into the given buffer
Stitch = Callable[..., np.ndarray]  # Chunker.stitch_into(chunks, out, channels_first=...)


def split_outputs_nchw(out: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(B,4,H,W) [u, v, S_x, S_y] -> (flow (B,H,W,2) px, unc (B,H,W,2) px) float32, contiguous."""
    nhwc = np.ascontiguousarray(np.asarray(out, np.float32).transpose(0, 2, 3, 1))
    return np.ascontiguousarray(nhwc[..., :2]), softplus(nhwc[..., 2:4] + np.float32(UNC_EPS))


def _dim(d: Any) -> int:
    """ONNX dim (int, symbolic name or None) -> int, -1 when dynamic."""
    return int(d) if isinstance(d, int) and d > 0 else -1


class OnnxBackend:
    """Flow network on onnxruntime's CPU provider: graph optimisation on, sequential, `threads` intra-op, int8
    products exact on CPUs without VNNI too (exact_int8_options)."""

    def __init__(self, model_path: str | Path, threads: int = 2, name: str | None = None,
                 opt_level: str = "all", allow_spinning: bool | None = None) -> None:
        """opt_level in OPT_LEVELS (graph optimisation); allow_spinning: intra-op threads busy-wait between
        runs (None = onnxruntime's default, which spins)."""
        import onnxruntime as ort

        path = Path(model_path)
        if not path.is_file():
            raise ModelError(f"{path}: ONNX model file not found")
        if opt_level not in OPT_LEVELS:
            raise ConfigError(f"onnx opt_level {opt_level!r}: allowed {list(OPT_LEVELS)}")
        opts = exact_int8_options(threads, opt_level)
        if allow_spinning is not None:
            opts.add_session_config_entry("session.intra_op.allow_spinning", "1" if allow_spinning else "0")
        try:
            self._session = ort.InferenceSession(str(path), sess_options=opts, providers=["CPUExecutionProvider"])
        except Exception as exc:  # onnxruntime raises its own Fail/InvalidGraph/... types
            first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ModelError(f"{path}: not a loadable ONNX model ({first[:200]})") from None
        inputs, outputs = self._session.get_inputs(), self._session.get_outputs()
        if len(inputs) != 1 or len(outputs) < 1:
            raise ModelError(f"{path}: expected 1 input and 1 output, model has {len(inputs)} inputs "
                             f"{[i.name for i in inputs]} and {len(outputs)} outputs")
        ishape, oshape = list(inputs[0].shape), list(outputs[0].shape)
        if len(ishape) != 4 or _dim(ishape[1]) not in (6, -1):
            raise ModelError(f"{path}: input {inputs[0].name!r} has shape {ishape}, expected (B,6,H,W) "
                             "[frame1 BGR, frame2 BGR]")
        if len(oshape) != 4 or _dim(oshape[1]) not in (4, -1):
            raise ModelError(f"{path}: output {outputs[0].name!r} has shape {oshape}, expected (B,4,H,W) "
                             "[flow x, flow y, S_x, S_y]")
        if inputs[0].type != "tensor(float)":
            raise ModelError(f"{path}: input {inputs[0].name!r} is {inputs[0].type}, expected tensor(float) 0-255")
        self.path = path
        self.name = name or f"onnx:{path.stem}"
        self.input_shape = (_dim(ishape[0]), _dim(ishape[2]), _dim(ishape[3]), 6)
        self._in_name, self._out_name = inputs[0].name, outputs[0].name
        self.input_channels_first = True  # infer_stitched hands fill a (B,6,H,W) float32 buffer
        self.last_invoke_ms = 0.0
        self.can_pool = True  # infer_stitched(pool_hw=...) returns the behaviours' grid
        self._x: np.ndarray | None = None  # reused input batch of infer_stitched
        self._planes: np.ndarray | None = None  # reused (4,H,W) stitched output planes

    def infer(self, batch_u8: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B,H,W,6) u8 -> (flow (B,H,W,2) float32 px, unc (B,H,W,2) float32 px)."""
        if batch_u8.ndim != 4 or batch_u8.shape[3] != 6:
            raise BackendError(f"{self.name}: expected a (B,H,W,6) batch, got {batch_u8.shape}")
        for want, got, what in zip(self.input_shape[:3], batch_u8.shape[:3], ("batch", "height", "width")):
            if want != -1 and want != got:
                raise BackendError(f"{self.name}: model has fixed {what} {want}, got {got}")
        x = np.ascontiguousarray(batch_u8.transpose(0, 3, 1, 2), dtype=np.float32)
        try:
            (out,) = self._session.run([self._out_name], {self._in_name: x})
        except Exception as exc:
            raise BackendError(f"{self.name}: inference on {x.shape} failed: {str(exc).splitlines()[0][:200]}") from None
        if out.ndim != 4 or out.shape[1] < 4 or out.shape[2:] != x.shape[2:]:
            raise BackendError(f"{self.name}: output shape {out.shape} does not match input {x.shape} "
                               "(expected (B,4,H,W))")
        return split_outputs_nchw(out)

    def infer_stitched(self, batch_shape: tuple[int, int, int, int], fill: Fill, stitch: Stitch,
                       out_hw: tuple[int, int], scale_xy: tuple[float, float] = (1.0, 1.0),
                       pool_hw: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Hot path: fill writes the (B,6,h,w) float32 input in place, stitch cuts the (B,4,h,w) output into
        (4,H,W) planes -> (flow (H,W,2) px, unc (H,W,2) px) float32, both multiplied by scale_xy (x, y);
        with pool_hw (gh, gw) both are box-averaged onto that grid (the scale is applied on the grid).
        Buffers are reused across frames; the returned arrays are new. last_invoke_ms = session.run alone."""
        b, h, w, _ = batch_shape
        if self._x is None or self._x.shape != (b, 6, h, w):
            self._x = np.empty((b, 6, h, w), np.float32)
        if self._planes is None or self._planes.shape != (4, *out_hw):
            self._planes = np.empty((4, *out_hw), np.float32)
        x, planes = self._x, self._planes
        fill(x)
        t0 = time.perf_counter()
        try:
            (out,) = self._session.run([self._out_name], {self._in_name: x})
        except Exception as exc:
            raise BackendError(f"{self.name}: inference on {x.shape} failed: {str(exc).splitlines()[0][:200]}") from None
        self.last_invoke_ms = (time.perf_counter() - t0) * 1e3
        if out.ndim != 4 or out.shape[1] < 4 or out.shape[2:] != x.shape[2:]:
            raise BackendError(f"{self.name}: output shape {out.shape} does not match input {x.shape} "
                               "(expected (B,4,H,W))")
        stitch(out[:, :4], planes, channels_first=True)
        softplus_fast(planes[2:4], UNC_EPS)
        sx, sy = np.float32(scale_xy[0]), np.float32(scale_xy[1])
        if pool_hw is not None:
            size = (int(pool_hw[1]), int(pool_hw[0]))
            flow = cv2.resize(cv2.merge([planes[0], planes[1]]), size, interpolation=cv2.INTER_AREA)
            unc = cv2.resize(cv2.merge([planes[2], planes[3]]), size, interpolation=cv2.INTER_AREA)
            scale = np.array([sx, sy], np.float32)
            return flow * scale, unc * scale
        if sx != 1.0 or sy != 1.0:
            planes[0::2] *= sx
            planes[1::2] *= sy
        return cv2.merge([planes[0], planes[1]]), cv2.merge([planes[2], planes[3]])
