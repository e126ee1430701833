"""int8 products are exact on every x86 CPU: onnxruntime's kernels for CPUs without VNNI add pairs of u8 x s8
products in 16 bits unless told otherwise (session.x64quantprecision). On such a CPU (AVX2 only) the fused
QLinearConv of the model below returns about half the true value; on a VNNI CPU both settings are exact, so
this test then checks only that the setting is in place."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort
from onnx import TensorProto, helper, numpy_helper

from efn_pilot.backends.onnx_backend import EXACT_INT8_ENTRY, OnnxBackend, exact_int8_options
from efn_pilot.model.export import ort_session

CIN = 64  # input channels of the 1x1 conv: 32 pairs of 255 * 127 = 32385, each pair 64770 > 32767


def saturating_qdq_conv(path: Path) -> Path:
    """frames (1,6,H,W) -> pad to CIN channels of 255 -> QDQ 1x1 conv, all weights +127 -> (1,4,H,W) float.

    Exact conv output: 255 * 127 * CIN = 2,072,640 on every pixel; the output scale keeps it representable.
    """
    x = helper.make_tensor_value_info("frames", TensorProto.FLOAT, ["B", 6, "H", "W"])
    y = helper.make_tensor_value_info("flow_unc", TensorProto.FLOAT, ["B", 4, "H", "W"])
    out_scale = 255.0 * 127.0 * CIN / 250.0
    inits = [
        numpy_helper.from_array(np.array([0, CIN - 6, 0, 0, 0, 0, 0, 0], np.int64), "pads_c"),
        numpy_helper.from_array(np.array(255.0, np.float32), "fill"),
        numpy_helper.from_array(np.array(1.0, np.float32), "x_scale"),
        numpy_helper.from_array(np.array(0, np.uint8), "x_zp"),
        numpy_helper.from_array(np.full((4, CIN, 1, 1), 127, np.int8), "w_q"),
        numpy_helper.from_array(np.ones(4, np.float32), "w_scale"),
        numpy_helper.from_array(np.zeros(4, np.int8), "w_zp"),
        numpy_helper.from_array(np.array(out_scale, np.float32), "y_scale"),
        numpy_helper.from_array(np.array(0, np.uint8), "y_zp"),
    ]
    nodes = [
        helper.make_node("Pad", ["frames", "pads_c", "fill"], ["padded"], mode="constant"),
        helper.make_node("Mul", ["padded", "zero"], ["zeros"]),  # frames only set the shape: all inputs 255
        helper.make_node("Add", ["zeros", "fill"], ["x"]),
        helper.make_node("QuantizeLinear", ["x", "x_scale", "x_zp"], ["x_q"]),
        helper.make_node("DequantizeLinear", ["x_q", "x_scale", "x_zp"], ["x_dq"]),
        helper.make_node("DequantizeLinear", ["w_q", "w_scale", "w_zp"], ["w_dq"], axis=0),
        helper.make_node("Conv", ["x_dq", "w_dq"], ["y_f"], kernel_shape=[1, 1]),
        helper.make_node("QuantizeLinear", ["y_f", "y_scale", "y_zp"], ["y_q"]),
        helper.make_node("DequantizeLinear", ["y_q", "y_scale", "y_zp"], ["flow_unc"]),
    ]
    inits.append(numpy_helper.from_array(np.array(0.0, np.float32), "zero"))
    model = helper.make_model(helper.make_graph(nodes, "saturating_conv", [x], [y], inits),
                              opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, str(path))
    return path


EXACT = 255.0 * 127.0 * CIN


def test_the_project_sessions_compute_int8_products_exactly(tmp_path):
    path = saturating_qdq_conv(tmp_path / "sat.onnx")
    frames = np.zeros((1, 6, 16, 16), np.float32)
    (out,) = ort_session(path).run(None, {"frames": frames})
    step = EXACT / 250.0
    assert np.all(np.abs(out - EXACT) <= step), f"export session: {out.min()}..{out.max()}, exact {EXACT}"
    flow, _ = OnnxBackend(path, threads=1).infer(np.zeros((1, 16, 16, 6), np.uint8))
    assert np.all(np.abs(flow - EXACT) <= step), f"daemon backend: {flow.min()}..{flow.max()}, exact {EXACT}"


def test_the_exact_products_entry_is_set_on_every_session(tmp_path):
    path = saturating_qdq_conv(tmp_path / "sat.onnx")
    key, value = EXACT_INT8_ENTRY
    assert exact_int8_options(1).get_session_config_entry(key) == value
    assert ort_session(path).get_session_options().get_session_config_entry(key) == value
    backend = OnnxBackend(path, threads=1)
    assert backend._session.get_session_options().get_session_config_entry(key) == value


def test_plain_onnxruntime_is_exact_here_or_saturates_as_documented(tmp_path):
    """Documents the failure this guards against: without the entry the result is exact (VNNI) or about half."""
    path = saturating_qdq_conv(tmp_path / "sat.onnx")
    (out,) = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(
        None, {"frames": np.zeros((1, 6, 8, 8), np.float32)})
    ratio = float(out.mean() / EXACT)
    assert abs(ratio - 1.0) < 0.01 or 0.45 < ratio < 0.55, ratio
