"""LiteRT (TFLite) backend, CPU/XNNPACK or the Coral EdgeTPU delegate: fixed-shape full-integer NHWC model.

Model I/O (API): input (B,H,W,6) int8/uint8 (fixed, e.g. (4,176,240,6)), output (B,H,W,4) int8/uint8
[flow x px, flow y px, S_x, S_y]; optionally a second output, the same tensor box-averaged over k x k cells
inside the graph ((B,H/k,W/k,4), the shipped model's k = 4: the behaviours' grid at 480x352), which the hot
path decodes instead of reading and pooling the full output on the host; (scale, zero_point) of each are read
from the tensor details. The backend owns quantisation: u8 frames -> input integers, output integers -> px.
`ai-edge-litert` is an optional extra (pip install 'efn-pilot[tflite]') and is imported only when this backend
is built.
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
_FLOW_UNC_FROM_TO = [0, 0, 1, 1, 2, 2, 3, 3]  # cv2.mixChannels: [flow x, flow y, unc x, unc y] -> flow, unc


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
                 name: str | None = None, xnnpack: bool = True, batch: int | None = None) -> None:
        """xnnpack=False runs LiteRT's reference builtin kernels (no default delegate): a baseline only.

        batch: resize the model's input batch (LiteRT on the CPU only: an EdgeTPU-compiled file is fixed), e.g. 1
        for the coarse pass of coarse_fusion.py, so one frame does not pay for a zero-padded batch of four."""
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
        if batch is not None:
            self._resize_batch(path, int(batch), delegate)
        ins, outs = self._interp.get_input_details(), self._interp.get_output_details()
        if len(ins) != 1:
            raise ModelError(f"{path}: expected 1 input (B,H,W,6), model has {len(ins)}")
        self._in = ins[0]
        ishape = tuple(int(d) for d in self._in["shape"])
        if len(ishape) != 4 or ishape[3] != 6:
            raise ModelError(f"{path}: input shape {ishape}, expected NHWC (B,H,W,6) [frame1 BGR, frame2 BGR]")
        self._out, self._pool_out, self._pool_factor = _outputs(outs, ishape, path)
        self._in_scale, self._in_zp, _ = _quant(self._in, path, "input")
        self._out_scale, self._out_zp, axis = _quant(self._out, path, "output")
        if self._pool_out is not None:  # decoded with the full output's table, so it must be quantised like it
            pscale, pzp, _ = _quant(self._pool_out, path, "pooled output")
            if (np.dtype(self._pool_out["dtype"]) != np.dtype(self._out["dtype"])
                    or not np.array_equal(pscale, self._out_scale) or not np.array_equal(pzp, self._out_zp)):
                self._pool_out, self._pool_factor = None, 0  # a narrower range would clip first: pool on the host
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
        self.pools_tiles = True  # infer_stitched(tiles=...) pools each chunk itself (no stitched frame)
        self.graph_pool_factor = self._pool_factor  # k of the model's in-graph pooled output; 0 = none
        self._luts: dict[tuple[float, float], tuple[np.ndarray, np.ndarray]] = {}
        self._lut4s: dict[tuple[float, float], np.ndarray] = {}
        self._raw_bufs: dict[tuple[int, int], tuple[np.ndarray, np.ndarray]] = {}
        self._stage: np.ndarray | None = None
        self._pool_buf: np.ndarray | None = None  # stitched (H,W,4) output bytes of the pooled decode
        # pooled-decode buffers (internal, never handed out): per (tiles, factor) the grid bytes, cell slices and
        # cell size; the table-decoded grid
        self._tile_plans: dict[tuple[tuple[int, int], int], tuple[np.ndarray, tuple, tuple[int, int]]] = {}
        self._grid_vals: np.ndarray | None = None
        out_dtype = np.dtype(self._out["dtype"])
        self._lut_decode = (out_dtype.itemsize == 1 and np.issubdtype(out_dtype, np.integer)
                            and (self._out_scale.size == 1 or axis == 3))
        self._out_signed = out_dtype == np.int8  # the pooled decode averages int8 bytes as offset binary
        in_dtype = np.dtype(self._in["dtype"])
        in_scale, in_zp = float(self._in_scale[0]), float(self._in_zp[0])
        # how the u8 batch reaches the input tensor: written straight into it (u8 as is, int8 = u8 ^ 0x80, i.e.
        # x - 128 exactly), or via a staging buffer and _quantise for any other quantisation
        self._fill_direct = in_scale == 1.0 and ((in_dtype == np.uint8 and in_zp == 0.0)
                                                 or (in_dtype == np.int8 and in_zp == -128.0))
        self._fill_xor = self._fill_direct and in_dtype == np.int8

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

    def _resize_batch(self, path: Path, batch: int, delegate: str | None) -> None:
        """The input batch resized to `batch` before anything reads the tensor details; ModelError if impossible."""
        shape = [int(d) for d in self._interp.get_input_details()[0]["shape"]]
        if batch == shape[0]:
            return
        if not 1 <= batch <= 64:
            raise ModelError(f"{path}: batch {batch} is not in [1, 64]")
        if delegate:
            raise ModelError(f"{path}: an EdgeTPU model's batch is fixed at compile time ({shape[0]}); compile a "
                             f"batch-{batch} file for the coarse pass, or run it on the CPU backend (tflite)")
        try:
            self._interp.resize_tensor_input(self._interp.get_input_details()[0]["index"], [batch, *shape[1:]])
            self._interp.allocate_tensors()
        except Exception as exc:
            msg = str(exc).strip().splitlines()[0][:200] if str(exc).strip() else type(exc).__name__
            raise ModelError(f"{path}: cannot run at batch {batch} ({msg})") from None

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

    def _decode_lut4(self, scale_xy: tuple[float, float]) -> np.ndarray:
        """(1,256,4) float32 table [flow x, flow y, unc x, unc y] (_decode_luts' values) indexed by the pooled
        byte as the pooled decode holds it: offset binary (byte ^ 0x80) for an int8 output, so the byte needs no
        converting back before the lookup. One 4-channel cv2.LUT is several times faster than two 2-channel ones
        on contiguous copies of the channel halves."""
        lut4 = self._lut4s.get(scale_xy)
        if lut4 is None:
            lut_flow, lut_unc = self._decode_luts(scale_xy)
            lut4 = np.concatenate([lut_flow, lut_unc], axis=2)
            if self._out_signed:
                lut4 = np.ascontiguousarray(lut4[:, np.arange(256) ^ 0x80])
            if len(self._lut4s) >= 8:
                self._lut4s.clear()
            self._lut4s[scale_xy] = lut4
        return lut4

    def _fill_input(self, fill: Fill) -> None:
        """fill writes the u8 batch straight into the interpreter's input tensor (no view may outlive this)."""
        if self._fill_direct:
            view = self._interp.tensor(self._in["index"])()
            u8 = view.view(np.uint8)
            fill(u8)
            if self._fill_xor:
                np.bitwise_xor(u8, np.uint8(0x80), out=u8)  # x - 128 exactly (one pass, the tensor is warm)
            del view, u8
            return
        if self._stage is None:
            self._stage = np.empty(self.input_shape, np.uint8)
        fill(self._stage)
        self._interp.set_tensor(self._in["index"], self._quantise(self._stage))

    def infer_stitched(self, batch_shape: tuple[int, int, int, int], fill: Fill, stitch: Stitch,
                       out_hw: tuple[int, int], scale_xy: tuple[float, float] = (1.0, 1.0),
                       pool_hw: tuple[int, int] | None = None,
                       tiles: tuple[int, int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Hot path: fill writes the (B,h,w,6) u8 batch into the input tensor, the raw int8 output is stitched
        as bytes and decoded by table lookup -> (flow (H,W,2) px, unc (H,W,2) px) float32 times scale_xy (x, y).
        pool_hw (gh, gw): box-average the stitched raw bytes onto that grid first and decode only the grid
        (dequantisation is affine, so pooling the flow bytes is exact up to rounding to the int8 step; the
        uncertainty's softplus is applied after pooling, a smooth approximation of pooling after it).
        tiles (rows, cols): the chunks tile out_hw exactly (Chunker.tiles); with pool_hw an integer reduction
        whose cells do not straddle chunks, the chunks are pooled in place without stitching (same bytes).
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
            factor = _tile_pool_factor(self.input_shape, tiles, out_hw, pool_hw)  # a few integer ops
            if factor:
                return self._decode_pooled_tiles(tiles, factor, (sx, sy))  # type: ignore[arg-type]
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
        return self._decode_grid(pooled, scale_xy)

    def _decode_pooled_tiles(self, tiles: tuple[int, int], factor: int,
                             scale_xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """_decode_pooled without the stitch: each (h,w,4) chunk of the output tensor is box-averaged by `factor`
        straight into its (h/f, w/f) cell block of the grid -> the same bytes as pooling the stitched frame,
        because h and w are multiples of the factor (no grid cell straddles two chunks).

        When the model has an in-graph pooled output of this factor, its (B,h/k,w/k,4) cells are placed instead
        (42 KB for the shipped model instead of a 676 KB pass right after the invoke). The graph computes the
        same k x k mean (a depthwise conv of weights 1/k^2, exact int32 sums) and rounds it to the full output's
        int8 step: it is used only when quantised exactly like the full output (the export pins that), so the
        same table decodes it (a tie may round the other way than the host pool's).

        Why: the stitch was a 0.7 MB copy right after the invoke, when every pass over fresh memory is slow; now
        the output bytes are converted in place and read once by the pool. The int8 -> offset-binary xor is done
        in the output tensor itself: it holds nothing of value after this decode and the next invoke rewrites
        all of it."""
        plan = self._tile_plans.get((tiles, factor))
        if plan is None:
            _, h, w, _ = self.input_shape
            gh, gw = h // factor, w // factor
            cells = tuple((slice(r * gh, (r + 1) * gh), slice(c * gw, (c + 1) * gw))
                          for r in range(tiles[0]) for c in range(tiles[1]))
            plan = (np.empty((tiles[0] * gh, tiles[1] * gw, 4), np.uint8), cells, (gw, gh))
            self._tile_plans = {(tiles, factor): plan}
        grid, cells, cell_wh = plan
        if factor == self._pool_factor:  # the graph pooled already: place its cells, no pass over the full output
            view = self._interp.tensor(self._pool_out["index"])()  # type: ignore[index]
            pooled = view.view(np.uint8)
            for i, (ys, xs) in enumerate(cells):
                grid[ys, xs] = pooled[i]
            del view, pooled
            if self._out_signed:  # int8 -> the offset binary the decode table is indexed by
                np.bitwise_xor(grid, np.uint8(0x80), out=grid)
            return self._decode_grid(grid, scale_xy)
        view = self._interp.tensor(self._out["index"])()  # no copy; the view is gone before the next invoke
        raw = view.view(np.uint8)
        if self._out_signed:  # int8 -> offset binary, so that averaging the bytes averages the values
            np.bitwise_xor(raw, np.uint8(0x80), out=raw)
        for i, (ys, xs) in enumerate(cells):
            cv2.resize(raw[i], cell_wh, dst=grid[ys, xs], interpolation=cv2.INTER_AREA)  # in place: ROI of grid
        del view, raw
        return self._decode_grid(grid, scale_xy)

    def _decode_grid(self, pooled: np.ndarray, scale_xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """(gh,gw,4) pooled bytes (offset binary for an int8 output) -> (flow, unc) (gh,gw,2) float32 px, new
        arrays: one 4-channel table lookup into a reused buffer, then one cv2.mixChannels that de-interleaves
        it into the two returned arrays (cheaper than contiguous copies of the halves and two 2-channel LUTs)."""
        vals = self._grid_vals
        if vals is None or vals.shape[:2] != pooled.shape[:2]:
            vals = self._grid_vals = np.empty((*pooled.shape[:2], 4), np.float32)
        cv2.LUT(pooled, self._decode_lut4(scale_xy), dst=vals)
        flow = np.empty((*pooled.shape[:2], 2), np.float32)
        unc = np.empty((*pooled.shape[:2], 2), np.float32)
        cv2.mixChannels([vals], [flow, unc], _FLOW_UNC_FROM_TO)
        return flow, unc


def _outputs(outs: list[dict], ishape: tuple[int, ...], path: Path) -> tuple[dict, dict | None, int]:
    """Output details -> (the (B,H,W,4) output matching the input, the in-graph pooled (B,H/k,W/k,4) output or
    None, its k; 0 without one). ModelError for anything else."""
    shapes = [tuple(int(d) for d in t["shape"]) for t in outs]
    full = [t for t, sh in zip(outs, shapes) if sh == (*ishape[:3], 4)]
    if len(outs) not in (1, 2) or len(full) != 1:
        raise ModelError(f"{path}: expected an output (B,H,W,4) matching input {ishape} (and at most one pooled "
                         f"output), model has {shapes}")
    rest = [t for t in outs if t is not full[0]]
    if not rest:
        return full[0], None, 0
    b, h, w = ishape[:3]
    psh = tuple(int(d) for d in rest[0]["shape"])
    k = h // psh[1] if len(psh) == 4 and psh[1] > 0 else 0
    if len(psh) != 4 or psh[0] != b or psh[3] != 4 or k < 2 or psh[1] * k != h or psh[2] * k != w:
        raise ModelError(f"{path}: second output {psh} is not the (B,H,W,4) output pooled by an integer factor "
                         f"(input {ishape})")
    return full[0], rest[0], k


def _tile_pool_factor(input_shape: tuple[int, ...], tiles: tuple[int, int] | None, out_hw: tuple[int, int],
                      pool_hw: tuple[int, int]) -> int:
    """The integer box factor k when the (B,h,w) chunks tile out_hw as tiles (rows, cols) and pool_hw is out_hw / k
    with k dividing h and w (so every grid cell lies inside one chunk); 0 when chunk-wise pooling does not apply."""
    if tiles is None:
        return 0
    b, h, w = (int(d) for d in input_shape[:3])
    rows, cols = int(tiles[0]), int(tiles[1])
    if rows * cols != b or tuple(out_hw) != (rows * h, cols * w):
        return 0
    gh, gw = int(pool_hw[0]), int(pool_hw[1])
    if gh <= 0 or gw <= 0 or out_hw[0] % gh or out_hw[1] % gw:
        return 0
    k = out_hw[0] // gh
    if out_hw[1] // gw != k or h % k or w % k:
        return 0
    return k
