"""Decoder skips (NetworkSpec.decoder_skips): identity when added to trained weights, a real path from the encoder's
1/8 and 1/4 features to the flow once trained, exported exactly (ONNX and the Keras rebuild for TFLite), trained at
the late layers' rate, and a checked config key."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec, count_parameters  # noqa: E402
from efn_pilot.model.train import TrainConfig, load_matching, load_network, param_groups, save_checkpoint  # noqa: E402

SPEC = NetworkSpec(width=8, context_dilations=(2,), decoder_skips=True)


def _trained_like(spec: NetworkSpec, seed: int = 0) -> EdgeFlowNet:
    """A random net whose skip and context 1x1 convs are not zero and whose outputs are several px."""
    torch.manual_seed(seed)
    net = EdgeFlowNet(spec).eval()
    with torch.no_grad():
        for block in net.context:
            block.mix.weight.normal_(0.0, 0.05)
        if spec.decoder_skips:
            for skip in (net.skip3, net.skip2):
                skip.weight.normal_(0.0, 0.2)
                skip.bias.uniform_(-0.1, 0.1)
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
    return net


def _frames(seed: int, shape=(2, 6, 96, 128)) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, shape).astype(np.float32))


def test_skips_added_to_trained_weights_leave_the_output_unchanged() -> None:
    plain = _trained_like(replace(SPEC, decoder_skips=False))
    grown = EdgeFlowNet(SPEC).eval()
    fresh = load_matching(grown, plain.state_dict())
    assert sorted(fresh) == ["skip2.bias", "skip2.weight", "skip3.bias", "skip3.weight"]
    x = _frames(0)
    with torch.no_grad():
        a, b = plain(x)[-1], grown(x)[-1]
    assert float(a[:, :2].abs().mean()) > 0.5
    assert torch.equal(a, b)
    assert count_parameters(grown) - count_parameters(plain) == (32 * 32 + 32) + (16 * 16 + 16)


def test_trained_skips_carry_encoder_features_to_the_flow() -> None:
    """With the skips non-zero, each one changes the flow: switching either 1x1 conv off moves the output."""
    net = _trained_like(SPEC)
    x = _frames(1)
    with torch.no_grad():
        base = net(x)[-1]
        for skip in (net.skip3, net.skip2):
            saved = skip.weight.clone()
            skip.weight.zero_()
            off = net(x)[-1]
            skip.weight.copy_(saved)
            assert float((base - off).abs().mean()) > 1e-3


def test_fp32_onnx_of_a_skip_net_matches_torch(tmp_path: Path) -> None:
    pytest.importorskip("onnx", reason="export needs onnx")
    net = _trained_like(SPEC)
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    x = np.random.default_rng(1).uniform(0, 255, (2, 6, 176, 240)).astype(np.float32)
    assert np.abs(export.torch_reference(net, x)[:, :2]).mean() > 0.5
    assert export.verify_fp32(net, fp32, x) < 1e-3


def test_the_quantisers_flow_tail_names_still_find_the_flow_ops(tmp_path: Path) -> None:
    """quantize.FLOW_TAIL_PRODUCERS names net-level ONNX nodes (/net/Add is scale 2's flow sum): the skips' adds must
    not take those names, or the int8 export would keep the wrong ops in float."""
    onnx = pytest.importorskip("onnx", reason="export needs onnx")
    from efn_pilot.model.quantize import flow_tail_nodes

    fp32 = export.export_onnx(_trained_like(SPEC), tmp_path / "fp32.onnx")
    nodes = {n.name: n for n in onnx.load(str(fp32)).graph.node}
    producer = {o: n.name for n in nodes.values() for o in n.output}
    assert set(flow_tail_nodes(fp32)) <= set(nodes)
    assert {producer[i] for i in nodes["/net/Add"].input} == {"/net/Resize", "/net/head2/Conv"}
    assert {producer[i] for i in nodes["/net/Add_1"].input} == {"/net/head3_up/Conv", "/net/head3/Conv"}
    assert any(n.startswith("/net/skip3/") for n in nodes) and any(n.startswith("/net/skip2/") for n in nodes)


def test_keras_rebuild_of_a_skip_net_matches_the_onnx_graph(tmp_path: Path) -> None:
    pytest.importorskip("onnx", reason="export needs onnx")
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.tflite_export import build_keras

    net = _trained_like(SPEC)
    w = export.weights_nhwc(net)
    assert "skip3.weight" in w and "skip2.weight" in w
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    batch = np.random.default_rng(2).uniform(0, 255, (4, 176, 240, 6)).astype(np.float32)
    y = build_keras(w, pool_factor=0)(batch).numpy()
    ref = export.run_onnx(export.ort_session(fp32), batch.transpose(0, 3, 1, 2)).transpose(0, 2, 3, 1)
    assert np.abs(ref[..., :2]).mean() > 0.5
    assert np.abs(y - ref).max() < 1e-3


def test_the_spec_survives_a_checkpoint_round_trip(tmp_path: Path) -> None:
    net = _trained_like(SPEC)
    save_checkpoint(tmp_path / "c.pt", net, None, 10, 80, half=True)
    back, _ = load_network(tmp_path / "c.pt")
    assert back.spec.decoder_skips and back.skip2.weight.abs().sum() > 0


def test_skip_weights_train_at_the_late_layers_rate() -> None:
    net = EdgeFlowNet(SPEC)
    groups = param_groups(net, 10.0)
    late = {id(p) for n, p in net.named_parameters() if n.startswith(("context.", "skip"))}
    assert [g["lr_scale"] for g in groups] == [1.0, 10.0]
    assert {id(p) for p in groups[1]["params"]} == late
    assert {id(net.skip3.weight), id(net.skip2.bias)} <= late


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_a_bad_decoder_skips_value_names_the_key(value) -> None:
    with pytest.raises(ValueError, match=r"decoder_skips: .*true or false"):
        TrainConfig(decoder_skips=value)
