"""Export: a random small EdgeFlowNet -> fp32 ONNX (== torch), int8 QDQ (agreed I/O), TFLite, model card."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

torch = pytest.importorskip("torch", reason="export needs the [train] extra (torch)")
onnx = pytest.importorskip("onnx", reason="export needs onnx")

from efn_pilot.backends import OnnxBackend  # noqa: E402
from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.card import TRAINING_HISTORY, training_history  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402
from efn_pilot.model.quantize import quantize_best  # noqa: E402
from efn_pilot.model.train import save_checkpoint  # noqa: E402
from efn_pilot.types import ConfigError, ModelError  # noqa: E402


def small_net(seed: int = 0) -> EdgeFlowNet:
    """Random width-8 net with heads scaled up so outputs are several px (a zero output would hide bugs)."""
    torch.manual_seed(seed)
    net = EdgeFlowNet(NetworkSpec(width=8)).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
    return net


@pytest.fixture(scope="module")
def exported(tmp_path_factory) -> tuple[EdgeFlowNet, Path, Path, dict]:
    d = tmp_path_factory.mktemp("export")
    net = small_net()
    fp32 = export.export_onnx(net, d / "fp32.onnx")
    info = quantize_best(fp32, d / "int8.onnx", calib_frames=4, methods=("minmax",), eval_pairs=1)
    return net, fp32, d / "int8.onnx", info


def test_fp32_onnx_matches_torch_at_dynamic_shapes(exported) -> None:
    net, fp32, _, _ = exported
    for n, hw in ((2, (176, 240)), (1, (64, 96))):
        x = np.random.default_rng(n).uniform(0, 255, (n, 6, *hw)).astype(np.float32)
        ref = export.torch_reference(net, x)
        assert np.abs(ref[:, :2]).mean() > 0.5  # the check is not comparing zeros
        assert export.verify_fp32(net, fp32, x) < 1e-3


def test_fp32_graph_has_crd_depth_to_space_and_no_conv_transpose(exported) -> None:
    ops = export.graph_summary(exported[1])
    assert ops["DepthToSpace"] == 4 and "ConvTranspose" not in ops
    model = onnx.load(str(exported[1]))
    assert model.opset_import[0].version == export.OPSET
    dims = [d.dim_param or d.dim_value for d in model.graph.input[0].type.tensor_type.shape.dim]
    assert dims[1] == 6 and all(isinstance(v, str) for v in (dims[0], dims[2], dims[3]))


def test_int8_is_qdq_runs_with_agreed_io_and_tracks_fp32(exported) -> None:
    _, fp32, int8, info = exported
    ops = export.graph_summary(int8)
    assert ops["QuantizeLinear"] > 10 and ops["DequantizeLinear"] > 10
    assert "Relu" not in ops  # every ReLU sits right after its Conv (moved before DepthToSpace) and fuses
    model = onnx.load(str(int8))
    inits = {t.name: t for t in model.graph.initializer}
    q_in = next(n for n in model.graph.node if n.op_type == "QuantizeLinear" and n.input[0] == "frames")
    assert inits[q_in.input[2]].data_type == onnx.TensorProto.UINT8  # U8S8: the fast x86 onnxruntime path
    assert info["method"] == "minmax" and info["size_bytes"] == int8.stat().st_size
    backend = OnnxBackend(int8, threads=1)  # the runtime's own loader checks frames / flow_unc
    batch = np.random.default_rng(5).integers(0, 256, (4, 176, 240, 6), dtype=np.uint8)
    flow8, unc8 = backend.infer(batch)
    flow32, _ = OnnxBackend(fp32, threads=1).infer(batch)
    assert flow8.shape == (4, 176, 240, 2) and unc8.shape == (4, 176, 240, 2) and (unc8 > 0).all()
    rel_rms = np.sqrt(np.mean((flow8 - flow32) ** 2)) / np.sqrt(np.mean(flow32**2))
    assert rel_rms < 0.35, rel_rms


def test_graph_summary_rejects_conv_transpose(tmp_path: Path) -> None:
    from onnx import TensorProto, helper, numpy_helper

    w = numpy_helper.from_array(np.zeros((6, 4, 2, 2), np.float32), "w")
    node = helper.make_node("ConvTranspose", ["frames", "w"], ["flow_unc"], strides=[2, 2])
    g = helper.make_graph([node], "g", [helper.make_tensor_value_info("frames", TensorProto.FLOAT, [1, 6, 4, 4])],
                          [helper.make_tensor_value_info("flow_unc", TensorProto.FLOAT, [1, 4, 8, 8])], [w])
    onnx.save(helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)]), str(tmp_path / "ct.onnx"))
    with pytest.raises(ModelError, match="ConvTranspose"):
        export.graph_summary(tmp_path / "ct.onnx")


def test_tflite_full_integer_matches_the_onnx_graph(exported, tmp_path: Path) -> None:
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.tflite_export import convert_tflite, run_tflite

    net, fp32, _, _ = exported
    path = tmp_path / "m.tflite"
    rep = convert_tflite(export.weights_nhwc(net), path, calib_frames=4, fp32_onnx=fp32, eval_pairs=1)
    assert rep["keras_vs_onnx_max_abs_px"] < 1e-3  # padding, DepthToSpace order and resize ported exactly
    import tensorflow as tf

    it = tf.lite.Interpreter(model_path=str(path))
    inp = it.get_input_details()[0]
    outs = {tuple(int(d) for d in o["shape"]): o for o in it.get_output_details()}
    assert tuple(inp["shape"]) == (4, 176, 240, 6) and inp["dtype"] == np.uint8
    assert set(outs) == {(4, 176, 240, 4), (4, 44, 60, 4)}  # full output + the in-graph 4x4 pooled grid
    out, pool = outs[(4, 176, 240, 4)], outs[(4, 44, 60, 4)]
    assert inp["quantization"] == (1.0, 0) and out["dtype"] == np.int8 and pool["dtype"] == np.int8
    # the graph's pool is the k x k mean of the int8 full output, quantised like it (no narrower range to clip
    # in), so within half of its int8 step of the host's box average
    assert pool["quantization"] == out["quantization"]
    assert rep["pool_factor"] == 4 and rep["pooled_vs_host_pool_max_abs_px"] <= 0.5 * out["quantization"][0] + 1e-4
    s_out, z_out = out["quantization"]
    assert rep["flow_clip_px"] == pytest.approx(min((z_out + 128) * s_out, (127 - z_out) * s_out))
    batch = np.random.default_rng(2).integers(0, 256, (4, 176, 240, 6), dtype=np.uint8)
    y = run_tflite(path, batch)
    ref = export.run_onnx(export.ort_session(fp32), batch.transpose(0, 3, 1, 2).astype(np.float32))
    ref = ref.transpose(0, 2, 3, 1)
    assert np.sqrt(np.mean((y - ref) ** 2)) / np.sqrt(np.mean(ref**2)) < 0.35


def _tflite_ranges(path: Path) -> dict[str, tuple[float, float]]:
    """name -> (lowest, highest) real value each per-tensor quantised activation of a TFLite file can hold."""
    from efn_pilot.model.tflite_export import _interpreter

    out = {}
    for d in _interpreter(path).get_tensor_details():
        q = d["quantization_parameters"]
        if len(q["scales"]) == 1 and d["dtype"] in (np.int8, np.uint8) and len(d["shape"]) == 4:
            info = np.iinfo(d["dtype"])
            s, z = float(q["scales"][0]), int(q["zero_points"][0])
            out[d["name"]] = ((info.min - z) * s, (info.max - z) * s)
    return out


def test_tflite_percentile_calibration_narrows_features_and_keeps_flow_ranges(exported, tmp_path: Path) -> None:
    """percentile-P cuts the trunk/decoder activation ranges below min/max's, while the input (raw pixels, scale
    1) and the flow tensors (a cut would clip fast motion) keep exactly the min/max calibration."""
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.quantize import calibration_frames
    from efn_pilot.model.tflite_export import FLOW_LAYERS, build_keras, to_tflite

    net, _, _, _ = exported
    model = build_keras(export.weights_nhwc(net))
    frames = calibration_frames(8, 3, (176, 240))
    a, b = tmp_path / "minmax.tflite", tmp_path / "pct.tflite"
    to_tflite(model, frames, a, calibration="minmax")
    to_tflite(model, frames, b, calibration="percentile-99")
    ra, rb = _tflite_ranges(a), _tflite_ranges(b)
    assert set(ra) == set(rb)
    feature = [n for n in ra if "/dres3_conv2/" in n or "/res4_conv2/" in n]
    flow = [n for n in ra if any(f"/{k}/" in n for k in FLOW_LAYERS) or n.startswith("StatefulPartitionedCall")]
    assert feature and flow
    for n in feature:  # signed tensors: both ends narrower
        assert rb[n][1] - rb[n][0] < 0.9 * (ra[n][1] - ra[n][0]), n
    for n in flow:
        assert rb[n] == pytest.approx(ra[n], abs=1e-6), n
    inp = [n for n in ra if n.startswith("serving_default")]
    assert inp and all(rb[n] == ra[n] == (0.0, 255.0) for n in inp)


def test_tflite_calibration_is_chosen_by_held_out_epe_and_bad_names_are_refused(exported, tmp_path: Path) -> None:
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.tflite_export import convert_tflite, parse_calibration, run_tflite

    assert parse_calibration("minmax") == ("minmax", None)
    assert parse_calibration("percentile-99.9999") == ("percentile", 99.9999)
    for bad in ("percentile", "percentile-100", "percentile-50", "entropy", "minmax-1", ""):
        with pytest.raises(ModelError, match="allowed minmax, percentile-P"):
            parse_calibration(bad)
    net, fp32, _, _ = exported
    path = tmp_path / "m.tflite"
    with pytest.raises(ModelError, match="TFLite calibration 'kl'"):
        convert_tflite(export.weights_nhwc(net), path, calib_frames=4, fp32_onnx=fp32, calibrations=("minmax", "kl"))
    assert not path.exists()  # refused before converting
    rep = convert_tflite(export.weights_nhwc(net), path, calib_frames=4, fp32_onnx=fp32, eval_pairs=1,
                         calibrations=("percentile-99.9", "minmax"))
    scores = rep["calibration_scores"]
    assert set(scores) == {"percentile-99.9", "minmax"} and rep["calibration"] in scores
    best = min(v["worst_ratio"] for v in scores.values())
    assert scores[rep["calibration"]]["worst_ratio"] <= best + 0.01
    for v in scores.values():
        assert v["parallax_epe_int8"] > 0 and v["epe_int8"] > 0 and v["int8_vs_fp32_px"] > 0
    # the file kept is the chosen one: it computes exactly what a conversion with that calibration alone does
    # (the bytes differ: tensor names carry the Keras model's instance name)
    again = convert_tflite(export.weights_nhwc(net), tmp_path / "again.tflite", calib_frames=4,
                           calibrations=(rep["calibration"],))
    assert again["calibration"] == rep["calibration"] and "calibration_scores" not in again
    batch = np.random.default_rng(5).integers(0, 256, (4, 176, 240, 6), dtype=np.uint8)
    np.testing.assert_array_equal(run_tflite(path, batch), run_tflite(tmp_path / "again.tflite", batch))


def test_training_history_lists_only_what_the_checkpoint_saw() -> None:
    early, late = training_history(136_000), training_history(10**7)
    assert early[0].startswith("procedural") and any("parallax" in t for t in early)
    assert not any("real video" in t or "textureless" in t or "average" in t for t in early)
    assert len(late) == len(TRAINING_HISTORY) and all(t.startswith("from ") for t in late[1:])
    assert any("textureless" in t for t in late) and any("exponential average" in t for t in late)


def test_export_cli_writes_models_and_card(tmp_path: Path) -> None:
    ckpt = tmp_path / "ckpt.pt"
    save_checkpoint(ckpt, small_net(1), None, step=12, samples=96, half=True)
    out = tmp_path / "models"
    rc = export.main(["--checkpoint", str(ckpt), "--out-dir", str(out), "--calib-frames", "8",
                      "--methods", "minmax", "--no-tflite", "--report", str(tmp_path / "r.json")])
    assert rc == 0
    assert (out / export.FP32_NAME).is_file() and (out / export.INT8_NAME).is_file()
    card = yaml.safe_load((out / export.CARD_NAME).read_text())
    assert card["training"]["step"] == 12 and card["training"]["samples"] == 96
    assert card["quantisation"]["calibration"]["method"] == "minmax"
    assert "edgetpu_compiler -s" in card["edgetpu"]["command"]
    assert any("PixelShuffle" in d for d in card["network_deviations"])
    assert card["training"]["data"] == training_history(96)  # a 96-sample checkpoint saw only the first recipe
    assert card["measured"]["fp32_onnx_vs_torch_max_abs_px"] < 1e-2  # fp16 checkpoint, fp32 graph
    eq = card["quantisation"]["equalisation"]
    assert eq["layers"] == "enc1 -> enc2" and eq["scale_max"] >= eq["scale_min"] >= 1.0 and "why" in eq
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["equalisation"]["fp32_max_abs_change_px"] < 1e-2
    with pytest.raises(ModelError, match="checkpoint not found"):
        export.main(["--checkpoint", str(tmp_path / "nope.pt"), "--out-dir", str(out)])


def test_tflite_only_reconverts_and_patches_the_card(tmp_path: Path) -> None:
    """--tflite-only: the TFLite file is (re)made from the checkpoint, the ONNX files are left alone and the card's
    and report's tflite entries are replaced; a card of another step is refused."""
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    ckpt = tmp_path / "ckpt.pt"
    save_checkpoint(ckpt, small_net(2), None, step=7, samples=56, half=True)
    out, report = tmp_path / "models", tmp_path / "r.json"
    assert export.main(["--checkpoint", str(ckpt), "--out-dir", str(out), "--calib-frames", "8", "--methods",
                        "minmax", "--no-tflite", "--report", str(report)]) == 0
    onnx_bytes = (out / export.INT8_NAME).read_bytes()
    ev = tmp_path / "eval.json"
    ev.write_text(json.dumps({"command": "efn-pilot eval --data D", "datasets": {"D": {"pairs": 2, "epe": {"x": 1.5}}}}))
    assert export.main(["--checkpoint", str(ckpt), "--out-dir", str(out), "--calib-frames", "8", "--tflite-only",
                        "--report", str(report), "--eval-report", str(ev)]) == 0
    assert (out / export.TFLITE_NAME).is_file() and (out / export.INT8_NAME).read_bytes() == onnx_bytes
    card = yaml.safe_load((out / export.CARD_NAME).read_text())
    tfl = card["measured"]["tflite"]
    assert tfl["step"] == 7 and tfl["pool_factor"] == 4 and "--tflite-only" in tfl["command"]
    assert card["training"]["step"] == 7 and card["measured"]["int8"]  # the rest of the card kept
    assert card["measured"]["eval"]["datasets"]["D"]["epe"] == {"x": 1.5}
    assert json.loads(report.read_text())["tflite"]["pool_factor"] == 4
    other = tmp_path / "other.pt"
    save_checkpoint(other, small_net(2), None, step=8, samples=64, half=True)
    tfl_bytes = (out / export.TFLITE_NAME).read_bytes()
    with pytest.raises(ModelError, match="step 7, checkpoint is step 8"):
        export.main(["--checkpoint", str(other), "--out-dir", str(out), "--calib-frames", "8", "--tflite-only",
                     "--report", str(report)])
    with pytest.raises(ModelError, match="card is of step 7, checkpoint is step 8"):
        export.main(["--checkpoint", str(other), "--out-dir", str(out), "--calib-frames", "8", "--tflite-only"])
    assert (out / export.TFLITE_NAME).read_bytes() == tfl_bytes  # refused before anything was written
    (out / export.CARD_NAME).write_text("training: [step: 7\n")  # a card broken by a hand edit
    with pytest.raises(ModelError, match="cannot read the existing model card"):
        export.main(["--checkpoint", str(other), "--out-dir", str(out), "--calib-frames", "8", "--tflite-only"])
    (out / export.CARD_NAME).write_text("training:\n  step: seven\n")
    with pytest.raises(ModelError, match="has no training.step"):
        export.main(["--checkpoint", str(other), "--out-dir", str(out), "--calib-frames", "8", "--tflite-only"])
    assert (out / export.TFLITE_NAME).read_bytes() == tfl_bytes


def test_calibration_method_names_parse_and_bad_ones_name_the_choices() -> None:
    from efn_pilot.model.quantize import METHODS, parse_method

    assert parse_method("minmax") == ("minmax", None)
    assert parse_method("percentile") == ("percentile", 99.999)
    assert parse_method("percentile-99.99") == ("percentile", 99.99)
    assert all(parse_method(m) for m in METHODS)
    for bad in ("percentile-100", "percentile-80", "percentile-x", "minmax-3", "kl", ""):
        with pytest.raises(ModelError, match="allowed minmax, entropy, percentile"):
            parse_method(bad)


def test_a_lower_percentile_narrows_activation_ranges(exported, tmp_path: Path) -> None:
    """percentile-P clips the calibrated activation ranges; minmax keeps the full ones."""
    from onnx import numpy_helper

    from efn_pilot.model.quantize import calibration_frames, quantize_int8

    _, fp32, _, _ = exported
    frames = calibration_frames(4, seed=3)

    def ranges(path: Path) -> dict[str, float]:
        m = onnx.load(str(path))
        init = {i.name: numpy_helper.to_array(i) for i in m.graph.initializer}
        return {n.input[0]: float(init[n.input[1]]) for n in m.graph.node
                if n.op_type == "QuantizeLinear" and n.input[0] not in init and init[n.input[1]].size == 1}

    full = ranges(quantize_int8(fp32, tmp_path / "mm.onnx", frames, "minmax"))
    clipped = ranges(quantize_int8(fp32, tmp_path / "p90.onnx", frames, "percentile-90"))
    assert full.keys() == clipped.keys()
    assert all(clipped[k] <= full[k] * 1.0001 for k in full)
    assert sum(clipped[k] < 0.9 * full[k] for k in full) >= len(full) // 2


def test_held_out_video_pairs_never_repeat_calibration_pairs(tmp_path: Path) -> None:
    import cv2

    from efn_pilot.model.quantize import video_pairs

    out = cv2.VideoWriter(str(tmp_path / "v.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10, (64, 48))
    for i in range(30):
        out.write(np.full((48, 64, 3), 8 * i, np.uint8))
    out.release()
    calib = video_pairs(10, (48, 64), video_dir=tmp_path)
    held = video_pairs(10, (48, 64), video_dir=tmp_path, offset=3)
    assert calib and held
    levels = lambda pairs: {int(round(p[..., 3:].mean() / 8)) for p in pairs}  # second frame's index
    assert levels(calib) == {7, 14, 21, 28} and levels(held) == {3, 10, 17, 24}


def test_quantize_best_breaks_ties_on_the_video_deviation_when_videos_exist(exported) -> None:
    info = exported[3]
    key = "video_int8_vs_fp32_px" if info["video_pairs"] else "int8_vs_fp32_px"
    assert info["tie_break"] == key
    assert all(key in s for s in info["scores"].values())


def test_a_fixed_flow_range_replaces_the_calibrated_one_on_every_flow_tensor(exported, tmp_path: Path) -> None:
    from efn_pilot.model.quantize import FLOW_TENSORS, calibration_frames, flow_clip_px, quantize_int8

    _, fp32, calibrated, info = exported
    wide = quantize_int8(fp32, tmp_path / "wide.onnx", calibration_frames(4, 7), "minmax", "uint8", 64.0)
    assert flow_clip_px(wide) == pytest.approx(64.0, abs=0.6)  # uint8: the zero point rounds the bound
    assert info["flow_clip_px"] == pytest.approx(flow_clip_px(calibrated)) and info["flow_range_px"] == "calibrated"
    assert flow_clip_px(calibrated) < 40.0  # the small test net's flow stays well inside +-64 px
    model = onnx.load(str(wide))
    quantised = {n.input[0] for n in model.graph.node if n.op_type == "QuantizeLinear"}
    assert set(FLOW_TENSORS) <= quantised


def test_flow_range_errors_name_the_problem(exported, tmp_path: Path) -> None:
    from onnx import TensorProto, helper

    from efn_pilot.model.quantize import flow_range_overrides

    _, fp32, _, _ = exported
    with pytest.raises(ModelError, match="allowed 1-1000"):
        flow_range_overrides(fp32, 0.5)
    node = helper.make_node("Relu", ["frames"], ["flow_unc"])
    g = helper.make_graph([node], "g", [helper.make_tensor_value_info("frames", TensorProto.FLOAT, [1, 6, 4, 4])],
                          [helper.make_tensor_value_info("flow_unc", TensorProto.FLOAT, [1, 6, 4, 4])])
    onnx.save(helper.make_model(g, opset_imports=[helper.make_opsetid("", 17)]), str(tmp_path / "other.onnx"))
    with pytest.raises(ModelError, match="flow tensors .* not in the graph"):
        flow_range_overrides(tmp_path / "other.onnx", 64.0)
    assert export.main(["--flow-range-px", "5000", "--out-dir", str(tmp_path)]) == 2


def test_a_float_flow_tail_leaves_the_flow_unquantised_and_tracks_fp32_closer(exported, tmp_path: Path) -> None:
    """The float tail quantises the trunk and the head increments but no flow tensor, and its flow is nearer the
    fp32 flow than the all-int8 file's (the point of it: 0.27 px int8 steps rounded five times)."""
    from efn_pilot.model.quantize import (FLOW_TAIL_PRODUCERS, FLOW_TENSORS, calibration_frames, flow_clip_px,
                                          quantize_int8)

    _, fp32, _, _ = exported
    frames = calibration_frames(4, 7)
    all_int8 = quantize_int8(fp32, tmp_path / "int8-tail.onnx", frames, "minmax", flow_tail="int8")
    float_tail = quantize_int8(fp32, tmp_path / "float-tail.onnx", frames, "minmax", flow_tail="float")
    model = onnx.load(str(float_tail))
    quantised = {n.input[0] for n in model.graph.node if n.op_type == "QuantizeLinear"}
    assert not quantised & set(FLOW_TENSORS)
    assert {"/net/head2/Conv_output_0", "/net/head3/Conv_output_0"} <= quantised  # increments stay int8
    assert {n.name for n in model.graph.node if n.op_type in ("Conv", "Add", "Resize")} >= set(FLOW_TAIL_PRODUCERS)
    assert flow_clip_px(float_tail) is None and flow_clip_px(all_int8) > 0
    batch = np.random.default_rng(9).integers(0, 256, (4, 176, 240, 6), dtype=np.uint8)
    ref, _ = OnnxBackend(fp32, threads=1).infer(batch)
    dev = {name: float(np.linalg.norm(OnnxBackend(p, threads=1).infer(batch)[0] - ref, axis=-1).mean())
           for name, p in (("int8", all_int8), ("float", float_tail))}
    assert dev["float"] < dev["int8"], dev


def test_flow_tail_errors_name_the_problem(exported, tmp_path: Path) -> None:
    from efn_pilot.model.quantize import calibration_frames, quantize_int8

    _, fp32, _, _ = exported
    with pytest.raises(ModelError, match="flow tail 'half': allowed float, int8"):
        quantize_int8(fp32, tmp_path / "x.onnx", calibration_frames(4, 7), "minmax", flow_tail="half")
    with pytest.raises(ModelError, match="fixed flow range applies to an int8 flow tail only"):
        quantize_int8(fp32, tmp_path / "x.onnx", calibration_frames(4, 7), "minmax", flow_range_px=64.0,
                      flow_tail="float")
    assert export.main(["--flow-range-px", "64", "--out-dir", str(tmp_path)]) == 2  # default tail is float


def test_calibration_is_chosen_by_the_worst_held_out_domain(exported) -> None:
    """Each method is scored on generator and rendered parallax pairs; the kept one has the smallest worst
    int8/fp32 ratio (within the 0.01 tie band), so a method that only suits one domain loses."""
    from efn_pilot.model.quantize import worst_ratio

    info = exported[3]
    assert info["parallax_pairs"] == 6
    for s in info["scores"].values():
        assert s["parallax_epe_fp32"] > 0 and s["parallax_epe_int8"] > 0
        assert s["worst_ratio"] == pytest.approx(max(s["epe_int8"] / s["epe_fp32"],
                                                     s["parallax_epe_int8"] / s["parallax_epe_fp32"]))
    assert info["scores"][info["method"]]["worst_ratio"] <= min(s["worst_ratio"] for s in info["scores"].values()) + 0.01
    assert worst_ratio({"epe_fp32": 2.0, "epe_int8": 2.02, "parallax_epe_fp32": 1.0, "parallax_epe_int8": 1.18}) \
        == pytest.approx(1.18)
    assert worst_ratio({"epe_fp32": 2.0, "epe_int8": 2.2}) == pytest.approx(1.1)  # no parallax scored


@pytest.mark.parametrize("frames", ["0", "-3", "7", "5000"])
def test_calib_frames_out_of_range_is_a_usage_error_before_anything_runs(tmp_path: Path, capsys, frames) -> None:
    from efn_pilot import cli

    out = tmp_path / "models"
    assert cli.main(["export", "--checkpoint", str(tmp_path / "nope.pt"), "--out-dir", str(out),
                     "--calib-frames", frames]) == cli.EXIT_USAGE
    assert capsys.readouterr().err.strip() == f"error: --calib-frames {frames}: allowed 8-4096"
    assert not out.exists()


def _bad_export(tmp_path: Path, capsys, *extra: str) -> str:
    """Run a real export that must be refused up front: exit 2, one line, and no model file written."""
    from efn_pilot import cli

    ckpt = tmp_path / "ckpt.pt"
    save_checkpoint(ckpt, small_net(1), None, step=12, samples=96, half=True)
    out = tmp_path / "models"
    rc = cli.main(["export", "--checkpoint", str(ckpt), "--out-dir", str(out), "--calib-frames", "8",
                   "--methods", "minmax", "--no-tflite", *extra])
    err = capsys.readouterr().err.strip()
    assert rc == cli.EXIT_USAGE and "\n" not in err, err
    assert not any(out.glob("*")) if out.is_dir() else True
    return err


@pytest.mark.parametrize("content, match", [
    (None, "cannot read"),
    ('{"datasets": {"D": ', "not JSON"),
    ("[1, 2]", "not an `efn-pilot eval --report` file"),
    ('{"datasets": {"D": 3}}', "not an `efn-pilot eval --report` file"),
])
def test_a_bad_eval_report_is_refused_before_the_export(tmp_path: Path, capsys, content, match) -> None:
    ev = tmp_path / "eval.json"
    if content is not None:
        ev.write_text(content)
    err = _bad_export(tmp_path, capsys, "--eval-report", str(ev))
    assert err.startswith(f"error: --eval-report {ev}: ") and match in err


def test_an_unwritable_report_or_out_dir_is_refused_before_the_export(tmp_path: Path, capsys) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    err = _bad_export(tmp_path, capsys, "--report", str(blocker / "r.json"))
    assert err.startswith("error: --report ") and "cannot create its folder" in err
    from efn_pilot import cli

    assert cli.main(["export", "--checkpoint", str(tmp_path / "ckpt.pt"), "--out-dir", str(blocker / "models"),
                     "--calib-frames", "8", "--no-tflite"]) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --out-dir ") and "cannot create the folder" in err and "\n" not in err


def test_several_eval_reports_merge_into_the_card_and_a_repeated_dataset_is_refused(tmp_path: Path) -> None:
    """--eval-report twice (flow-dev and the held-out stereo pairs): both datasets and both commands in the card's
    eval section; the same dataset in two reports would hide one of them, so it is an error naming both files."""
    a, b, c = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    a.write_text(json.dumps({"command": "efn-pilot eval --data A", "datasets": {"A": {"pairs": 2, "epe": {"x": 1.0}}}}))
    b.write_text(json.dumps({"command": "efn-pilot eval --data B", "datasets": {"B": {"pairs": 3, "epe": {"x": 2.0}}}}))
    c.write_text(json.dumps({"command": "efn-pilot eval --data C", "datasets": {"A": {"pairs": 1, "epe": {"x": 9.0}}}}))
    merged = export.read_eval_reports([a, b])
    assert merged["command"] == ["efn-pilot eval --data A", "efn-pilot eval --data B"]
    assert merged["datasets"]["A"]["epe"] == {"x": 1.0} and merged["datasets"]["B"]["pairs"] == 3
    assert export.read_eval_reports([a]) == export.read_eval_report(a)
    with pytest.raises(ConfigError, match=r"dataset 'A' is also in .*a\.json"):
        export.read_eval_reports([a, c])
