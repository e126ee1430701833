"""The network's fixed input low-pass (network.Prefilter): what it computes, that it is never trained, that old
checkpoints load into a net with it, and that the ONNX and TFLite graphs carry it."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")
pytest.importorskip("onnx", reason="export needs onnx")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.quantize import PREFILTER_PREFIX, calibration_frames, quantize_int8  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec, Prefilter, count_parameters, gaussian_taps  # noqa: E402
from efn_pilot.model.train import TrainConfig, load_network, save_checkpoint  # noqa: E402


def _net(sigma: float, seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    net = EdgeFlowNet(NetworkSpec(width=8, prefilter_sigma_px=sigma)).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
    return net


def test_prefilter_is_opencvs_gaussian_with_replicated_borders() -> None:
    img = np.random.default_rng(0).integers(0, 256, (37, 53, 6)).astype(np.float32)
    x = torch.from_numpy(img.transpose(2, 0, 1)[None].copy())
    got = Prefilter(1.0)(x)[0].numpy().transpose(1, 2, 0)
    ref = np.stack([cv2.GaussianBlur(img[..., c], (5, 5), 1.0, borderType=cv2.BORDER_REPLICATE) for c in range(6)], -1)
    assert got.shape == img.shape
    assert np.abs(got - ref).max() < 1e-3  # borders included: no dark frame edge
    assert len(gaussian_taps(1.0)) == 5 and gaussian_taps(1.0).sum() == pytest.approx(1.0)
    flat = torch.full((1, 6, 20, 24), 117.0)
    assert torch.allclose(Prefilter(1.5)(flat), flat)  # a flat image passes unchanged, edges too


def test_prefilter_has_no_trainable_weights_and_old_checkpoints_load(tmp_path: Path) -> None:
    plain, filtered = _net(0.0), _net(1.0)
    assert count_parameters(plain) == count_parameters(filtered)
    assert not any("prefilter" in k for k in filtered.state_dict())  # rebuilt from the spec, never stored
    filtered.load_state_dict(plain.state_dict())  # strict: a checkpoint from before the prefilter loads
    x = torch.from_numpy(np.random.default_rng(1).uniform(0, 255, (1, 6, 64, 96)).astype(np.float32))
    blurred = Prefilter(1.0)(x)
    with torch.no_grad():
        assert torch.allclose(filtered(x)[-1], plain(blurred)[-1], atol=1e-4)
        assert not torch.allclose(filtered(x)[-1], plain(x)[-1], atol=1e-2)  # it does change the output
    save_checkpoint(tmp_path / "ck.pt", filtered, None, 10, 80, half=True)
    back, blob = load_network(tmp_path / "ck.pt")
    assert back.spec.prefilter_sigma_px == 1.0 and blob["spec"]["prefilter_sigma_px"] == 1.0
    back.eval()
    with torch.no_grad():
        assert torch.allclose(back(x)[-1], filtered(x)[-1], atol=0.05)  # fp16 weights


def test_prefilter_sigma_is_a_checked_training_key() -> None:
    assert TrainConfig(prefilter_sigma_px=1.0).prefilter_sigma_px == 1.0
    with pytest.raises(ValueError, match=r"prefilter_sigma_px: 4 is not in \[0, 3\] px"):
        TrainConfig(prefilter_sigma_px=4)


def test_onnx_and_tflite_graphs_carry_the_prefilter(tmp_path: Path) -> None:
    net = _net(1.0)
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    x = np.random.default_rng(3).uniform(0, 255, (2, 6, 64, 96)).astype(np.float32)
    assert export.verify_fp32(net, fp32, x) < 1e-3
    assert export.verify_fp32(_net(0.0), fp32, x) > 1e-2  # the graph is not the unfiltered net
    w = export.weights_nhwc(net)
    assert w["prefilter.taps"].shape == (5,)
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.tflite_export import build_keras

    keras_model = build_keras(w, shape_nhwc=(1, 64, 96, 6), pool_factor=0)
    got = np.asarray(keras_model(x[:1].transpose(0, 2, 3, 1)))
    ref = export.run_onnx(export.ort_session(fp32), x[:1]).transpose(0, 2, 3, 1)
    assert np.abs(got - ref).max() < 1e-3


def test_the_card_states_the_prefilter_of_the_exported_model() -> None:
    from efn_pilot.model.card import card_dict

    assert "sigma 1 px" in card_dict({"prefilter_sigma_px": 1.0}, {})["input"]["prefilter"]
    assert card_dict({}, {})["input"]["prefilter"].startswith("none")


def test_the_int8_onnx_keeps_the_prefilter_in_fp32_and_tracks_the_fp32_graph(tmp_path: Path) -> None:
    """Quantised, onnxruntime's 6-channel int8 depthwise kernels made the prefilter ~3x slower than in fp32."""
    import onnx

    net = _net(1.0)
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    int8 = quantize_int8(fp32, tmp_path / "int8.onnx", calibration_frames(2, 7, (64, 96)), flow_tail="float")
    graph = onnx.load(str(int8)).graph
    pre = [n for n in graph.node if n.name.startswith(PREFILTER_PREFIX)
           and n.op_type not in ("QuantizeLinear", "DequantizeLinear")]
    assert sorted({n.op_type for n in pre}) == ["Concat", "Conv", "Slice"]
    assert [n.op_type for n in pre].count("Conv") == 2
    fed_by_dq = {o for n in graph.node if n.op_type == "DequantizeLinear" for o in n.output}
    assert not any(i in fed_by_dq for n in pre for i in n.input)  # float input, float weights
    enc1 = next(n for n in graph.node if n.name == "/net/enc1/Conv")
    assert all(i in fed_by_dq for i in enc1.input[:2])  # quantised from the first conv on
    x = np.random.default_rng(4).uniform(0, 255, (1, 6, 64, 96)).astype(np.float32)
    ref = export.run_onnx(export.ort_session(fp32), x)
    got = export.run_onnx(export.ort_session(int8), x)
    assert np.abs(got - ref)[:, :2].mean() < 0.2 * np.abs(ref[:, :2]).mean()
