"""Training enc1 on its int8-rounded weights (NetworkSpec.enc1_int8_weights): the forward pass uses the exporters'
rounding, gradients reach the float weights, checkpoints carry the flag, and the exported graphs compute what the
trained net computed."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")
pytest.importorskip("onnx", reason="export needs onnx")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import ACT_RANGE_DECAY, EdgeFlowNet, NetworkSpec, round_to_int8_grid  # noqa: E402
from efn_pilot.model.train import TrainConfig, load_network, save_checkpoint  # noqa: E402


def _net(int8_enc1: bool, seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    net = EdgeFlowNet(NetworkSpec(width=8, prefilter_sigma_px=1.0, enc1_int8_weights=int8_enc1)).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
    return net


def _frames(seed: int) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, (1, 6, 64, 96)).astype(np.float32))


def test_the_grid_has_255_levels_per_output_channel_and_keeps_each_channels_largest_weight() -> None:
    w = torch.randn(8, 6, 7, 7) * torch.linspace(0.01, 3.0, 8)[:, None, None, None]
    q = round_to_int8_grid(w)
    for c in range(8):
        step = w[c].abs().max() / 127
        levels = q[c] / step
        assert torch.allclose(levels, levels.round(), atol=1e-3) and levels.abs().max() <= 127 + 1e-3
        assert q[c].abs().max() == pytest.approx(float(w[c].abs().max()), rel=1e-6)
        assert (q[c] - w[c]).abs().max() <= step / 2 + 1e-6  # nearest level
    assert torch.allclose(round_to_int8_grid(q), q, atol=1e-6)  # rounding twice changes nothing


def test_the_forward_pass_uses_rounded_weights_and_the_gradient_goes_straight_through() -> None:
    fq, plain = _net(True), _net(False)
    x = _frames(1)
    with torch.no_grad():
        assert not torch.allclose(fq(x)[-1], plain(x)[-1], atol=1e-4)  # rounding does change the output
        plain.enc1.weight.copy_(round_to_int8_grid(plain.enc1.weight))
        assert torch.allclose(fq(x)[-1], plain(x)[-1], atol=1e-4)  # and is exactly the rounded net
    fq.train()
    fq(x)[-1].abs().mean().backward()
    g = fq.enc1.weight.grad
    assert g is not None and torch.isfinite(g).all() and g.abs().sum() > 0


def test_checkpoints_carry_the_flag_and_old_ones_load_without_it(tmp_path: Path) -> None:
    save_checkpoint(tmp_path / "fq.pt", _net(True), None, 3, 24)
    back, blob = load_network(tmp_path / "fq.pt")
    assert back.spec.enc1_int8_weights and blob["spec"]["enc1_int8_weights"] is True
    blob["spec"].pop("enc1_int8_weights")  # a checkpoint from before the key
    torch.save(blob, tmp_path / "old.pt")
    assert load_network(tmp_path / "old.pt")[0].spec.enc1_int8_weights is False


def test_the_exported_graphs_compute_the_trained_net(tmp_path: Path) -> None:
    net = _net(True)
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    x = _frames(2).numpy()
    assert export.verify_fp32(net, fp32, x) < 1e-3
    w = export.weights_nhwc(net)["enc1.weight"]
    step = np.abs(w).max(axis=(1, 2, 3), keepdims=True) / 127
    assert np.abs(w / step - np.round(w / step)).max() < 1e-3  # enc1 already on the int8 grid: int8 rounds it to itself


def test_the_training_key_is_checked() -> None:
    assert TrainConfig(enc1_int8_weights=True).enc1_int8_weights is True
    with pytest.raises(ValueError, match="enc1_int8_weights: 'yes' is not true or false"):
        TrainConfig(enc1_int8_weights="yes")


def test_the_card_says_how_enc1_met_int8_rounding() -> None:
    from efn_pilot.model.card import card_dict

    assert card_dict({"enc1_int8_weights": True}, {})["quantisation"]["enc1_weights"].startswith("trained on its int8")
    assert card_dict({}, {})["quantisation"]["enc1_weights"].startswith("rounded at export only")


def _act_net(seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    return EdgeFlowNet(NetworkSpec(width=8, prefilter_sigma_px=1.0, enc1_int8_weights=True,
                                   enc1_int8_activations=True))


def test_enc1_activations_round_to_256_levels_per_channel_with_straight_through_gradients() -> None:
    from efn_pilot.model.network import uint8_activations_straight_through

    y = (torch.rand(2, 3, 5, 7) * torch.tensor([1.0, 10.0, 100.0])[None, :, None, None]).requires_grad_()
    r = torch.tensor([0.5, 10.0, 100.0])
    q = uint8_activations_straight_through(y, r)
    levels = q.detach() / (r / 255)[None, :, None, None]
    assert torch.allclose(levels, levels.round(), atol=1e-3)
    assert float(q[:, 0].max()) == pytest.approx(0.5)  # over the range: clipped to it
    assert (q[:, 2] - y[:, 2]).abs().max() <= 100 / 255 / 2 + 1e-4  # nearest level
    q.sum().backward()
    assert y.grad is not None and torch.allclose(y.grad, torch.ones_like(y.grad))


def test_the_running_range_learns_in_training_is_saved_and_is_not_exported(tmp_path: Path) -> None:
    net = _act_net().train()
    assert float(net.enc1_act_range.abs().sum()) == 0.0
    x = _frames(5)
    net(x)
    first = net.enc1_act_range.clone()
    assert (first > 0).any()  # the first batch sets it
    with torch.no_grad():
        m = torch.relu(net._enc1(net.enc1_input(x * 0.5))).amax(dim=(0, 2, 3))
    net(x * 0.5)  # a quieter batch: each channel's range decays a little or takes the new maximum, never less
    want = torch.maximum(m, first * (1 - ACT_RANGE_DECAY))
    assert torch.allclose(net.enc1_act_range, want, rtol=1e-5) and bool((m < first * 0.9).any())
    net(x * 2.0)  # a louder one raises it at once
    live = first > 0
    assert bool(live.sum() >= 4) and torch.all(net.enc1_act_range[live] > first[live] * 1.5)
    net.eval()
    before = net.enc1_act_range.clone()
    net(x)
    assert torch.equal(net.enc1_act_range, before)  # evaluation does not move it
    save_checkpoint(tmp_path / "a.pt", net, None, 1, 8, half=True)
    back, blob = load_network(tmp_path / "a.pt")
    assert blob["spec"]["enc1_int8_activations"] is True
    assert torch.allclose(back.enc1_act_range, before, rtol=1e-3)
    assert "enc1_act_range" not in export.weights_nhwc(net)


def test_the_weight_average_follows_the_running_range() -> None:
    from efn_pilot.model.train import WeightAverage

    net = _act_net().train()
    avg = WeightAverage(net, 0.999)
    net(_frames(6))
    avg.update()
    assert torch.equal(avg.net.enc1_act_range, net.enc1_act_range)


def test_the_activation_key_is_checked() -> None:
    with pytest.raises(ValueError, match="enc1_int8_activations: 1 is not true or false"):
        TrainConfig(enc1_int8_activations=1)
