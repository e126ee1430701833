"""LiteRT (TFLite) backend, CPU/XNNPACK or the Coral EdgeTPU delegate: fixed-shape full-integer NHWC model.

Model I/O (API): input (B,H,W,6) int8/uint8 (fixed, e.g. (4,176,240,6)), output (B,H,W,4) int8/uint8
[flow x px, flow y px, S_x, S_y]; (scale, zero_point) of each are read from the tensor details. The backend
owns quantisation: u8 frames -> input integers, output integers -> px. `ai-edge-litert` is an optional extra
(pip install 'efn-pilot[tflite]') and is imported only when this backend is built.
"""
from __future__ import annotations

import ctypes
import time
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from ..types import BackendError, ModelError
from .onnx_backend import UNC_EPS, Fill, Stitch, softplus

EDGETPU_LIBRARY = "libedgetpu.so.1"


def import_litert() -> Any:
    """The ai_edge_litert.interpreter module, or BackendError saying how to install it."""
    try:
        from ai_edge_litert import interpreter
    except ImportError as exc:
        raise BackendError(f"the tflite backend needs LiteRT ({exc.name or 'ai_edge_litert'} not importable): "
                           "pip install 'efn-pilot[tflite]' (ai-edge-litert), or use --backend onnx") from None
    return interpreter


def litert_available() -> bool:
    """True when ai_edge_litert can be imported (without raising)."""
    try:
        import_litert()
    except BackendError:
        return False
    return True


def _quant(detail: dict, path: Path, what: str) -> tuple[np.ndarray, np.ndarray, int]:
    """Tensor detail -> (scale, zero_point, axis) arrays; scale 0 means 'not quantised' (float tensor)."""
    qp = detail.get("quantization_parameters") or {}
    scales = np.asarray(qp.get("scales", []), np.float32)
    zps = np.asarray(qp.get("zero_points", []), np.float32)
    if scales.size == 0:
        scale, zp = detail.get("quantization", (0.0, 0))
        scales, zps = np.asarray([scale], np.float32), np.asarray([zp], np.float32)
    if np.issubdtype(detail["dtype"], np.integer) and not np.all(scales > 0):
        raise ModelError(f"{path}: {what} tensor {detail.get('name')!r} is {np.dtype(detail['dtype']).name} "
                         "without quantisation parameters")
    return scales, zps, int(qp.get("quantized_dimension", 0))


class TfliteBackend:
    """Full-integer TFLite flow model on LiteRT; `delegate` = shared library of a delegate (EdgeTPU)."""

    def __init__(self, model_path: str | Path, threads: int = 2, delegate: str | None = None,
                 name: str | None = None, xnnpack: bool = True) -> None:
        """xnnpack=False runs LiteRT's reference builtin kernels (no default delegate): a baseline only."""
        litert = import_litert()
        delegates = []
        if delegate:
            try:
                ctypes.CDLL(delegate)  # dlopen first: LiteRT's Delegate leaves a broken object behind on failure
                delegates.append(litert.load_delegate(delegate))
            except (ValueError, OSError, RuntimeError) as exc:
                msg = str(exc).strip().splitlines()[0][:160] if str(exc).strip() else type(exc).__name__
                raise BackendError(f"EdgeTPU delegate {delegate} could not be loaded ({msg}): install the Coral "
                                   "runtime (libedgetpu1-std) and plug in the device, or use --backend tflite") from None
        path = Path(model_path)
        if not path.is_file():
            raise ModelError(f"{path}: TFLite model file not found")
        try:
            resolver = (litert.OpResolverType.AUTO if xnnpack
                        else litert.OpResolverType.BUILTIN_WITHOUT_DEFAULT_DELEGATES)
            self._interp = litert.Interpreter(model_path=str(path), num_threads=max(1, int(threads)),
                                              experimental_delegates=delegates or None,
                                              experimental_op_resolver_type=resolver)
            self._interp.allocate_tensors()
        except Exception as exc:  # LiteRT raises ValueError/RuntimeError with the flatbuffer verifier's text
            msg = str(exc).strip().splitlines()[0][:200] if str(exc).strip() else type(exc).__name__
            raise ModelError(f"{path}: not a loadable TFLite model ({msg})") from None
        ins, outs = self._interp.get_input_details(), self._interp.get_output_details()
        if len(ins) != 1 or len(outs) != 1:
            raise ModelError(f"{path}: expected 1 input and 1 output, model has {len(ins)} and {len(outs)}")
        self._in, self._out = ins[0], outs[0]
        ishape, oshape = tuple(int(d) for d in self._in["shape"]), tuple(int(d) for d in self._out["shape"])
        if len(ishape) != 4 or ishape[3] != 6:
            raise ModelError(f"{path}: input shape {ishape}, expected NHWC (B,H,W,6) [frame1 BGR, frame2 BGR]")
        if len(oshape) != 4 or oshape[3] != 4 or oshape[:3] != ishape[:3]:
            raise ModelError(f"{path}: output shape {oshape}, expected (B,H,W,4) matching input {ishape}")
        self._in_scale, self._in_zp, _ = _quant(self._in, path, "input")
        self._out_scale, self._out_zp, axis = _quant(self._out, path, "output")
        if self._out_scale.size > 1:  # per-channel output: broadcast along its axis
            shape = [1, 1, 1, 1]
            shape[axis] = self._out_scale.size
            self._out_scale, self._out_zp = self._out_scale.reshape(shape), self._out_zp.reshape(shape)
        self.path = path
        self.delegate = delegate
        self.threads = max(1, int(threads))
        self.xnnpack = bool(xnnpack) and not delegate  # AUTO applies LiteRT's default XNNPACK delegate
        self.name = name or (f"edgetpu:{path.stem}" if delegate else f"tflite:{path.stem}")
        self.input_shape = ishape
        self.input_channels_first = False  # infer_stitched hands fill the (B,H,W,6) u8 input tensor itself
        self.last_invoke_ms = 0.0
        self.can_pool = True  # infer_stitched(pool_hw=...) decodes only the behaviours' grid
        self._luts: dict[tuple[float, float], tuple[np.ndarray, np.ndarray]] = {}
        self._raw_bufs: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
        self._stage: np.ndarray | None = None
        self._pool_buf: np.ndarray | None = None  # stitched (H,W,4) output bytes of the pooled decode
        out_dtype = np.dtype(self._out["dtype"])
        self._lut_decode = (out_dtype.itemsize == 1 and np.issubdtype(out_dtype, np.integer)
                            and (self._out_scale.size == 1 or axis == 3))
        self._out_signed = out_dtype == np.int8  # the pooled decode averages int8 bytes as offset binary

    def _quantise(self, batch_u8: np.ndarray) -> np.ndarray:
        """(B,H,W,6) u8 -> input tensor dtype with the input's (scale, zero_point)."""
        dtype = np.dtype(self._in["dtype"])
        if not np.issubdtype(dtype, np.integer):
            return batch_u8.astype(dtype)
        scale, zp = float(self._in_scale[0]), float(self._in_zp[0])
        if scale == 1.0 and dtype == np.int8 and zp == -128.0:
            return (batch_u8 ^ np.uint8(0x80)).view(np.int8)  # x - 128 exactly
        if scale == 1.0 and dtype == np.uint8 and zp == 0.0:
            return batch_u8
        info = np.iinfo(dtype)
        q = np.rint(batch_u8.astype(np.float32) / scale) + zp
        return np.clip(q, info.min, info.max).astype(dtype)

    def _dequantise(self, out: np.ndarray) -> np.ndarray:
        """Output tensor -> (B,H,W,4) float32 real values."""
        if not np.issubdtype(out.dtype, np.integer):
            return out.astype(np.float32, copy=False)
        return (out.astype(np.float32) - self._out_zp) * self._out_scale

    def _run(self, batch_u8: np.ndarray) -> np.ndarray:
        self._interp.set_tensor(self._in["index"], self._quantise(batch_u8))
        try:
            self._interp.invoke()
        except Exception as exc:
            raise BackendError(f"{self.name}: invoke failed: {str(exc).splitlines()[0][:200]}") from None
        return self._dequantise(self._interp.get_tensor(self._out["index"]))

    def infer(self, batch_u8: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B,H,W,6) u8 -> (flow (B,H,W,2) float32 px, unc (B,H,W,2) float32 px); any B, fixed H,W."""
        fb, fh, fw, _ = self.input_shape
        if batch_u8.ndim != 4 or batch_u8.shape[1:] != (fh, fw, 6):
            raise BackendError(f"{self.name}: fixed-shape model takes (B,{fh},{fw},6) chunks, got {batch_u8.shape}")
        batch_u8 = np.ascontiguousarray(batch_u8, np.uint8)
        n = batch_u8.shape[0]
        parts = []
        for i in range(0, n, fb):  # run in model-sized batches, zero-padding the last
            part = batch_u8[i:i + fb]
            if part.shape[0] < fb:
                part = np.concatenate([part, np.zeros((fb - part.shape[0], fh, fw, 6), np.uint8)])
            parts.append(self._run(part)[: min(fb, n - i)])
        out = parts[0] if len(parts) == 1 else np.concatenate(parts)
        flow = np.ascontiguousarray(out[..., :2], np.float32)
        return flow, softplus(out[..., 2:4] + np.float32(UNC_EPS))

    # -- hot path --------------------------------------------------------------------------------------------
    def _decode_luts(self, scale_xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """(1,256,2) float32 tables: output byte -> flow x, y px and unc x, y px (softplus), times scale_xy."""
        luts = self._luts.get(scale_xy)
        if luts is None:
            q = np.arange(256, dtype=np.uint8).view(np.dtype(self._out["dtype"])).astype(np.float64)
            scale = np.broadcast_to(self._out_scale.reshape(-1).astype(np.float64), (4,))
            zp = np.broadcast_to(self._out_zp.reshape(-1).astype(np.float64), (4,))
            real = (q[:, None] - zp[None, :]) * scale[None, :]  # (256, 4)
            s = np.asarray(scale_xy, np.float64)
            flow = real[:, :2] * s
            unc = np.logaddexp(0.0, real[:, 2:4] + UNC_EPS) * s
            luts = (flow.astype(np.float32)[None], unc.astype(np.float32)[None])
            if len(self._luts) >= 8:
                self._luts.clear()
            self._luts[scale_xy] = luts
        return luts

    def _fill_input(self, fill: Fill) -> None:
        """fill writes the u8 batch straight into the interpreter's input tensor (no view may outlive this)."""
        dtype = np.dtype(self._in["dtype"])
        scale, zp = float(self._in_scale[0]), float(self._in_zp[0])
        direct_u8 = dtype == np.uint8 and scale == 1.0 and zp == 0.0
        shifted_i8 = dtype == np.int8 and scale == 1.0 and zp == -128.0
        if direct_u8 or shifted_i8:
            view = self._interp.tensor(self._in["index"])()
            u8 = view.view(np.uint8)
            fill(u8)
            if shifted_i8:
                np.bitwise_xor(u8, np.uint8(0x80), out=u8)  # x - 128 exactly
            del view, u8
            return
        if self._stage is None:
            self._stage = np.empty(self.input_shape, np.uint8)
        fill(self._stage)
        self._interp.set_tensor(self._in["index"], self._quantise(self._stage))

    def infer_stitched(self, batch_shape: tuple[int, int, int, int], fill: Fill, stitch: Stitch,
                       out_hw: tuple[int, int], scale_xy: tuple[float, float] = (1.0, 1.0),
                       pool_hw: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Hot path: fill writes the (B,h,w,6) u8 batch into the input tensor, the raw int8 output is stitched
        as bytes and decoded by table lookup -> (flow (H,W,2) px, unc (H,W,2) px) float32 times scale_xy (x, y).
        pool_hw (gh, gw): box-average the stitched raw bytes onto that grid first and decode only the grid
        (dequantisation is affine, so pooling the flow bytes is exact up to rounding to the int8 step; the
        uncertainty's softplus is applied after pooling, a smooth approximation of pooling after it).
        The batch must be the model's. last_invoke_ms = invoke alone; the returned arrays are new."""
        if tuple(batch_shape) != self.input_shape:
            raise BackendError(f"{self.name}: fixed-shape model takes {self.input_shape} batches, got {batch_shape}")
        self._fill_input(fill)
        t0 = time.perf_counter()
        try:
            self._interp.invoke()
        except Exception as exc:
            raise BackendError(f"{self.name}: invoke failed: {str(exc).splitlines()[0][:200]}") from None
        self.last_invoke_ms = (time.perf_counter() - t0) * 1e3
        sx, sy = float(scale_xy[0]), float(scale_xy[1])
        if pool_hw is not None and self._lut_decode:
            return self._decode_pooled(stitch, out_hw, pool_hw, (sx, sy))
        raw = self._interp.get_tensor(self._out["index"])  # a copy: (B,h,w,4) 1-byte integers
        if not self._lut_decode:
            real = self._dequantise(raw)
            flow = stitch(np.ascontiguousarray(real[..., :2]), np.empty((*out_hw, 2), np.float32))
            unc = stitch(softplus(real[..., 2:4] + np.float32(UNC_EPS)), np.empty((*out_hw, 2), np.float32))
            if pool_hw is not None:
                size = (int(pool_hw[1]), int(pool_hw[0]))
                flow = cv2.resize(flow, size, interpolation=cv2.INTER_AREA)
                unc = cv2.resize(unc, size, interpolation=cv2.INTER_AREA)
            return flow * np.float32([sx, sy]), unc * np.float32([sx, sy])
        bufs = self._raw_bufs.get(out_hw)
        if bufs is None:
            bufs = (np.empty(out_hw, np.uint16), np.empty(out_hw, np.uint16))
            self._raw_bufs = {out_hw: bufs}
        pairs = np.ascontiguousarray(raw).view(np.uint16)  # (B,h,w,2): byte pairs [flow x|y], [S_x|S_y]
        flow_q, unc_q = stitch(pairs[..., 0], bufs[0]), stitch(pairs[..., 1], bufs[1])
        lut_flow, lut_unc = self._decode_luts((sx, sy))
        as_hw2 = (*out_hw, 2)
        return (cv2.LUT(flow_q.view(np.uint8).reshape(as_hw2), lut_flow),
                cv2.LUT(unc_q.view(np.uint8).reshape(as_hw2), lut_unc))

    def _decode_pooled(self, stitch: Stitch, out_hw: tuple[int, int], pool_hw: tuple[int, int],
                       scale_xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """Output tensor (B,h,w,4) 1-byte -> stitched (H,W,4) bytes -> box average of the bytes onto pool_hw ->
        table decode of the grid only.

        Why bytes: after an invoke every full-resolution pass is slow (cold caches; a table decode measured 0.2 ms
        there vs 0.06 ms alone), and decoding 480x352 floats only for them to be averaged cost over 1 ms.
        Dequantisation is affine, so the averaged flow bytes decode to the averaged flow, up to rounding the
        average to a whole int8 step (<= half a step, the output scale's; 0.15 px for the shipped model). The
        uncertainty is softplus(mean S) instead of mean softplus(S): on the shipped model over bikes.mp4 the two
        differ by 0.2% at p99 (0.7% max), because S stays where softplus is nearly linear (S -0.6..3.7 px)."""
        buf = self._pool_buf
        if buf is None or buf.shape[:2] != tuple(out_hw):
            buf = self._pool_buf = np.empty((*out_hw, 4), np.uint8)
        view = self._interp.tensor(self._out["index"])()  # the output tensor itself: no copy (gone before the next invoke)
        stitch(view.view(np.uint8), buf)
        del view
        if self._out_signed:  # int8 -> offset binary, so that averaging the bytes averages the values
            np.bitwise_xor(buf, np.uint8(0x80), out=buf)
        pooled = cv2.resize(buf, (int(pool_hw[1]), int(pool_hw[0])), interpolation=cv2.INTER_AREA)
        if self._out_signed:
            np.bitwise_xor(pooled, np.uint8(0x80), out=pooled)
        lut_flow, lut_unc = self._decode_luts(scale_xy)
        return (cv2.LUT(np.ascontiguousarray(pooled[..., :2]), lut_flow),
                cv2.LUT(np.ascontiguousarray(pooled[..., 2:4]), lut_unc))
