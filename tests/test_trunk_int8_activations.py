"""Training with enc2's output and res2's second conv output rounded per tensor (NetworkSpec.trunk_int8_activations):
the rounding is onnxruntime's uint8 grid, the ranges follow the training batches and are saved, the flag is off by
default, and the exported graphs carry none of it."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")
pytest.importorskip("onnx", reason="export needs onnx")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import (ACT_RANGE_DECAY, TRUNK_ROUNDED_TENSORS, EdgeFlowNet, ExportWrapper,  # noqa: E402
                                     NetworkSpec, uint8_per_tensor_straight_through)
from efn_pilot.model.train import TrainConfig, load_matching, load_network, save_checkpoint  # noqa: E402


def _net(trunk: bool, seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    return EdgeFlowNet(NetworkSpec(width=8, prefilter_sigma_px=1.0, enc1_int8_weights=True,
                                   enc1_int8_activations=True, trunk_int8_activations=trunk))


def _frames(seed: int) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, (1, 6, 64, 96)).astype(np.float32))


@pytest.mark.parametrize("lo,hi", [(-2.03, 0.77), (0.3, 1.5), (-0.4, -0.1), (-5.0, 5.0)])
def test_the_rounding_is_onnxruntimes_uint8_grid(lo: float, hi: float) -> None:
    from onnxruntime.quantization.quant_utils import compute_scale_zp

    u8 = np.uint8
    zp, scale = compute_scale_zp(np.array(min(lo, 0.0), np.float32), np.array(max(hi, 0.0), np.float32),
                                 np.array(0, u8), np.array(255, u8))
    y = torch.linspace(lo - 1.0, hi + 1.0, 1001)[None, None, None, :].requires_grad_()
    q = uint8_per_tensor_straight_through(y, torch.tensor([lo, hi]))
    yd = y.detach().numpy().astype(np.float32)
    ort = (np.clip(np.round(yd / scale) + int(zp), 0, 255) - int(zp)) * scale  # QuantizeLinear + DequantizeLinear
    assert np.abs(q.detach().numpy() - ort).max() <= 1e-5
    assert float(q.detach().min()) >= min(lo, 0.0) - float(scale) and float(q.detach().max()) <= max(hi, 0.0) + float(scale)
    assert (q.detach() == 0).any()  # zero stays exact: ReLU zeros and zero padding
    q.sum().backward()
    assert torch.allclose(y.grad, torch.ones_like(y.grad))  # straight through


def test_the_ranges_follow_training_batches_and_not_evaluation() -> None:
    net = _net(True).train()
    for name in TRUNK_ROUNDED_TENSORS:
        assert torch.equal(getattr(net, f"{name}_act_range"), torch.zeros(2))
    x = _frames(1)
    net(x)
    first = {n: getattr(net, f"{n}_act_range").clone() for n in TRUNK_ROUNDED_TENSORS}
    assert float(first["enc2"][0]) == 0.0 and float(first["enc2"][1]) > 0.0  # after a ReLU: [0, max]
    assert float(first["res2_conv2"][0]) < 0.0 < float(first["res2_conv2"][1])  # signed conv output
    net(x * 0.1)  # a much quieter batch: the ranges only decay
    for n in TRUNK_ROUNDED_TENSORS:
        assert torch.allclose(getattr(net, f"{n}_act_range"), first[n] * (1 - ACT_RANGE_DECAY), rtol=1e-5, atol=1e-7)
    net(x * 3.0)  # a louder one widens them at once
    assert float(net.enc2_act_range[1]) > 1.5 * float(first["enc2"][1])
    net.eval()
    before = net.res2_conv2_act_range.clone()
    net(x * 10.0)
    assert torch.equal(net.res2_conv2_act_range, before)


def test_the_rounding_changes_the_output_only_when_on_and_trained() -> None:
    on, off = _net(True), _net(False)
    load_matching(on, off.state_dict())
    x = _frames(2)
    on.eval(), off.eval()
    with torch.no_grad():
        assert torch.equal(on(x)[-1], off(x)[-1])  # ranges never trained: nothing to round to
        on.train()
        on(x)
        on.eval()
        d = (on(x)[-1] - off(x)[-1]).abs()
    assert float(d.max()) > 0.0  # rounded now
    assert float(d.mean()) < 0.05 * float(off(x)[-1].abs().mean()) + 1e-3  # by about an int8 step, not more


def test_checkpoints_keep_the_ranges_and_exports_drop_the_rounding(tmp_path: Path) -> None:
    net = _net(True).train()
    net(_frames(3))
    net.eval()
    save_checkpoint(tmp_path / "t.pt", net, None, 1, 8, half=False)
    back, blob = load_network(tmp_path / "t.pt")
    assert blob["spec"]["trunk_int8_activations"] is True
    assert torch.equal(back.res2_conv2_act_range, net.res2_conv2_act_range)
    names = export.weights_nhwc(net)
    assert not [k for k in names if k.endswith("_act_range")]
    wrapped = ExportWrapper(net)
    assert wrapped.net.spec.trunk_int8_activations is False
    assert not [k for k, _ in wrapped.net.named_buffers() if k.endswith("_act_range")]
    plain = _net(False)
    load_matching(plain, net.state_dict())
    x = _frames(4)
    with torch.no_grad():  # the exported graph is the float net: the int8 calibration rounds those tensors
        assert torch.allclose(wrapped(x), ExportWrapper(plain)(x), atol=1e-5)


def test_a_checkpoint_without_the_ranges_resumes_with_only_them_new() -> None:
    old = _net(False)
    new = _net(True, seed=1)
    reinit = load_matching(new, old.state_dict())
    assert reinit == sorted(f"{n}_act_range" for n in TRUNK_ROUNDED_TENSORS)


def test_the_key_is_checked() -> None:
    with pytest.raises(ValueError, match="trunk_int8_activations: 'yes' is not true or false"):
        TrainConfig(trunk_int8_activations="yes")
