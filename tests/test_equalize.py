"""enc1 -> enc2 activation equalisation: the same fp32 function, every enc1 channel at the tensor's range."""
from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="export needs the [train] extra (torch)")

from efn_pilot.model.equalize import enc1_channel_max, equalise_enc1  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402
from efn_pilot.model.quantize import calibration_frames  # noqa: E402


def _net(seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    net = EdgeFlowNet(NetworkSpec(width=8)).eval()
    with torch.no_grad():
        net.enc1.weight.mul_(torch.linspace(0.05, 3.0, 8)[:, None, None, None])  # very unequal channel ranges
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
    return net


def _frames(n: int = 4) -> np.ndarray:
    return np.concatenate(calibration_frames(n, seed=5, hw=(64, 96)))


def test_the_network_output_is_unchanged():
    net, x = _net(), torch.from_numpy(_frames())
    with torch.no_grad():
        before = net(x)[-1].clone()
    eq = equalise_enc1(net, x.numpy())
    with torch.no_grad():
        after = net(x)[-1]
    assert eq.scale_max > 5.0  # the test net's channels really were unequal
    assert before.abs().max() > 1.0
    assert torch.allclose(after, before, atol=1e-3 * float(before.abs().max()))


def test_alpha_one_gives_every_channel_the_tensor_range_and_zero_changes_nothing():
    frames = _frames()
    net = _net()
    r0 = enc1_channel_max(net, frames)
    assert float(r0.min() / r0.max()) < 0.2
    equalise_enc1(net, frames, alpha=1.0)
    r1 = enc1_channel_max(net, frames)
    assert torch.allclose(r1, torch.full_like(r1, float(r0.max())), rtol=1e-4)
    net0 = _net()
    w = net0.enc1.weight.clone()
    eq = equalise_enc1(net0, frames, alpha=0.0)
    assert eq.scale_min == eq.scale_max == 1.0 and torch.equal(net0.enc1.weight, w)


@pytest.mark.parametrize("alpha", [-0.1, 1.5])
def test_alpha_outside_zero_one_is_an_error(alpha):
    with pytest.raises(ValueError, match="alpha"):
        equalise_enc1(_net(), _frames(1), alpha=alpha)
