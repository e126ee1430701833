"""Tiny flow models for tests, built without torch: ONNX graphs with onnx.helper, TFLite flatbuffers by hand.

All models follow the shipped model I/O (API): ONNX input "frames" (B,6,H,W) float32 0-255, output "flow_unc"
(B,4,H,W) = [flow x px, flow y px, S_x, S_y]; TFLite full-integer NHWC (B,H,W,6) int8 -> (B,H,W,4) int8.
Weights are small dyadic rationals (k / 2^n) so float sums are exact whatever the kernel's summation order:
chunked and unchunked inference can then be compared with `==`.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def dyadic_weights(rng: np.random.Generator, shape: tuple[int, ...], lo: int = -2, hi: int = 2,
                   denom: int = 64) -> np.ndarray:
    """Random small integers / denom (a power of two) as float32: exactly representable, exact sums."""
    return (rng.integers(lo, hi + 1, size=shape) / denom).astype(np.float32)


def _save(model: onnx.ModelProto, path: Path) -> Path:
    onnx.checker.check_model(model)
    path = Path(path)
    onnx.save(model, str(path))
    return path


def _io(in_ch: int = 6, out_ch: int = 4, in_name: str = "frames", out_name: str = "flow_unc"):
    x = helper.make_tensor_value_info(in_name, TensorProto.FLOAT, ["B", in_ch, "H", "W"])
    y = helper.make_tensor_value_info(out_name, TensorProto.FLOAT, ["B", out_ch, "H", "W"])
    return x, y


def conv_stack_model(path: Path, seed: int = 0, kernels: tuple[int, ...] = (1,), hidden: int = 8,
                     in_ch: int = 6, out_ch: int = 4, in_name: str = "frames",
                     out_name: str = "flow_unc") -> Path:
    """Chain of 'same'-padded convs (ReLU between) in_ch -> out_ch; receptive radius = sum(k // 2)."""
    rng = np.random.default_rng(seed)
    x, y = _io(in_ch, out_ch, in_name, out_name)
    nodes, inits = [], []
    cur, cin = in_name, in_ch
    for i, k in enumerate(kernels):
        last = i == len(kernels) - 1
        cout = out_ch if last else hidden
        w = dyadic_weights(rng, (cout, cin, k, k), denom=256 if k > 1 else 64)
        b = dyadic_weights(rng, (cout,), -8, 8, 4)
        inits += [numpy_helper.from_array(w, f"w{i}"), numpy_helper.from_array(b, f"b{i}")]
        out = out_name if last else f"c{i}"
        nodes.append(helper.make_node("Conv", [cur, f"w{i}", f"b{i}"], [out], kernel_shape=[k, k],
                                      pads=[k // 2] * 4))
        if not last:
            nodes.append(helper.make_node("Relu", [out], [f"r{i}"]))
            out = f"r{i}"
        cur, cin = out, cout
    graph = helper.make_graph(nodes, "tiny_flow", [x], [y], inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    return _save(model, path)


def pointwise_model(path: Path, seed: int = 0) -> Path:
    """1x1-conv model (no spatial support): any chunking must reproduce full-frame inference exactly."""
    return conv_stack_model(path, seed, kernels=(1,))


def spatial_model(path: Path, seed: int = 0) -> Path:
    """Two 3x3 convs (receptive radius 2 px): chunking is exact in the interior when overlap >= 2."""
    return conv_stack_model(path, seed, kernels=(3, 3))


def pointwise_reference(path: Path, batch_u8: np.ndarray) -> np.ndarray:
    """Numpy forward pass of a pointwise_model file: (B,H,W,6) u8 -> (B,H,W,4) float32."""
    model = onnx.load(str(path))
    w = numpy_helper.to_array(model.graph.initializer[0])[:, :, 0, 0]
    b = numpy_helper.to_array(model.graph.initializer[1])
    return (batch_u8.astype(np.float64) @ w.T.astype(np.float64) + b).astype(np.float32)


def wrong_io_model(path: Path) -> Path:
    """A valid ONNX model with 3 input channels instead of 6 (wrong I/O for a flow backend)."""
    return conv_stack_model(path, kernels=(1,), in_ch=3)


def corrupt_file(path: Path) -> Path:
    """Bytes that are not a model of any kind."""
    path = Path(path)
    path.write_bytes(b"not a model\x00\x01\x02" * 10)
    return path


def qdq_int8_model(src: Path, dst: Path, seed: int = 0, hw: tuple[int, int] = (32, 48)) -> Path:
    """onnxruntime static QDQ int8 (per-channel weights) of an fp32 model, calibrated on random frames."""
    import logging

    from onnxruntime.quantization import CalibrationDataReader, QuantFormat, QuantType, quantize_static

    class _Frames(CalibrationDataReader):
        def __init__(self) -> None:
            rng = np.random.default_rng(seed)
            self._it = iter([{"frames": rng.integers(0, 256, (1, 6, *hw)).astype(np.float32)} for _ in range(4)])

        def get_next(self):
            return next(self._it, None)

    root = logging.getLogger()
    level = root.level
    root.setLevel(logging.ERROR)  # quantize_static warns about pre-processing on the root logger
    try:
        quantize_static(str(src), str(dst), _Frames(), quant_format=QuantFormat.QDQ, per_channel=True,
                        activation_type=QuantType.QInt8, weight_type=QuantType.QInt8)
    finally:
        root.setLevel(level)
    return Path(dst)


# ---------------------------------------------------------------- TFLite (needs ai_edge_litert's schema)

def tflite_pointwise_model(path: Path, seed: int = 0, shape: tuple[int, int, int] = (4, 176, 240),
                           out_scale: float = 1.0, in_dtype: str = "int8",
                           pool_factor: int = 0) -> tuple[Path, np.ndarray, np.ndarray]:
    """Full-integer TFLite 1x1 conv (B,H,W,6) -> (B,H,W,4); input scale 1 so u8 frames quantise exactly.

    pool_factor k > 1 adds a second output: AVERAGE_POOL_2D k x k / stride k of the first, (B,H/k,W/k,4), the
    shipped model's in-graph pooled output (VALID padding: a k that does not divide H, W makes a malformed one).
    Returns (path, w (4,6) float, b (4,) float): the real-valued model is out = x_u8 @ w.T + b.
    """
    import flatbuffers
    from ai_edge_litert import schema_py_generated as s

    rng = np.random.default_rng(seed)
    w_scale = np.full(4, 1.0 / 64, np.float32)
    w_q = rng.integers(-4, 5, size=(4, 1, 1, 6)).astype(np.int8)
    b_q = rng.integers(-200, 201, size=4).astype(np.int32)  # bias scale = in_scale * w_scale = 1/64
    in_zp, in_t = (-128, s.TensorType.INT8) if in_dtype == "int8" else (0, s.TensorType.UINT8)

    def quant(scale: list[float], zp: list[int], dim: int = 0) -> "s.QuantizationParametersT":
        q = s.QuantizationParametersT()
        q.scale, q.zeroPoint, q.quantizedDimension = scale, zp, dim
        return q

    def buf(data: bytes | None) -> "s.BufferT":
        b = s.BufferT()
        if data is not None:
            b.data = list(data)
        return b

    def tensor(shape_: list[int], ttype: int, buffer: int, name: str, q) -> "s.TensorT":
        t = s.TensorT()
        t.shape, t.type, t.buffer, t.name, t.quantization = shape_, ttype, buffer, name, q
        return t

    bsz, h, wd = shape
    if in_dtype == "int8":  # per-channel int8 weights, int8 output (zero point 0)
        w_t, w_bytes, w_q_param = s.TensorType.INT8, w_q.tobytes(), quant(w_scale.tolist(), [0] * 4, 0)
        b_q_param, out_t, out_zp = quant(w_scale.tolist(), [0] * 4, 0), s.TensorType.INT8, 0
    else:  # legacy uint8: per-tensor weights with zero point 128, uint8 output with zero point 128
        w_t, w_bytes = s.TensorType.UINT8, (w_q.astype(np.int16) + 128).astype(np.uint8).tobytes()
        w_q_param, b_q_param = quant([float(w_scale[0])], [128]), quant([float(w_scale[0])], [0])
        out_t, out_zp = s.TensorType.UINT8, 128
    tensors = [
        tensor([bsz, h, wd, 6], in_t, 1, "frames", quant([1.0], [in_zp])),
        tensor([4, 1, 1, 6], w_t, 2, "w", w_q_param),
        tensor([4], s.TensorType.INT32, 3, "b", b_q_param),
        tensor([bsz, h, wd, 4], out_t, 4, "flow_unc", quant([out_scale], [out_zp])),
    ]
    opts = s.Conv2DOptionsT()
    opts.padding, opts.strideW, opts.strideH = s.Padding.SAME, 1, 1
    op = s.OperatorT()
    op.opcodeIndex, op.inputs, op.outputs = 0, [0, 1, 2], [3]
    op.builtinOptionsType, op.builtinOptions = s.BuiltinOptions.Conv2DOptions, opts
    code = s.OperatorCodeT()
    code.builtinCode, code.deprecatedBuiltinCode, code.version = s.BuiltinOperator.CONV_2D, s.BuiltinOperator.CONV_2D, 3
    ops, codes, outputs, buffers = [op], [code], [3], [buf(None), buf(None), buf(w_bytes), buf(b_q.tobytes()), buf(None)]
    if pool_factor > 1:
        k = pool_factor
        pshape = [bsz, h // k, wd // k, 4]
        tensors.append(tensor(pshape, out_t, 5, "flow_unc_pool", quant([out_scale], [out_zp])))
        buffers.append(buf(None))
        popts = s.Pool2DOptionsT()
        popts.padding, popts.strideW, popts.strideH, popts.filterWidth, popts.filterHeight = s.Padding.VALID, k, k, k, k
        pop = s.OperatorT()
        pop.opcodeIndex, pop.inputs, pop.outputs = 1, [3], [4]
        pop.builtinOptionsType, pop.builtinOptions = s.BuiltinOptions.Pool2DOptions, popts
        pcode = s.OperatorCodeT()
        pcode.builtinCode = pcode.deprecatedBuiltinCode = s.BuiltinOperator.AVERAGE_POOL_2D
        pcode.version = 2
        ops.append(pop)
        codes.append(pcode)
        outputs.append(4)
    sub = s.SubGraphT()
    sub.tensors, sub.inputs, sub.outputs, sub.operators, sub.name = tensors, [0], outputs, ops, "main"
    model = s.ModelT()
    model.version, model.operatorCodes, model.subgraphs = 3, codes, [sub]
    model.buffers = buffers
    model.description = "efn-pilot test model"
    builder = flatbuffers.Builder(1024)
    builder.Finish(model.Pack(builder), file_identifier=b"TFL3")
    path = Path(path)
    path.write_bytes(bytes(builder.Output()))
    w = w_q[:, 0, 0, :].astype(np.float64) * w_scale[:, None]
    b = b_q.astype(np.float64) * w_scale
    return path, w, b
