"""The loss option that keeps the uncertainty term from re-weighting the flow (uncertainty_stop_grad)."""
from __future__ import annotations

import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model.loss import multiscale_loss  # noqa: E402
from efn_pilot.model.train import TrainConfig  # noqa: E402


def _outputs(sigma_logit: torch.Tensor) -> list[torch.Tensor]:
    """Three scales of flow 0 with the given uncertainty logits (per pixel) at full scale, 0 elsewhere."""
    outs = []
    for s in (4, 8, 16):
        flow = torch.zeros(1, 2, s, s, requires_grad=True)
        unc = sigma_logit if s == 16 else torch.zeros(1, 2, s, s)
        outs.append(torch.cat([flow, unc], 1))
        outs[-1].retain_grad()
    return outs


def _flow_grad(stop: bool) -> tuple[torch.Tensor, torch.Tensor, dict]:
    gt = torch.full((1, 2, 16, 16), 3.0)
    logit = torch.zeros(1, 2, 16, 16)
    logit[..., :8] = -4.0  # left half: small sigma (confident), right half: sigma about 0.7
    logit = logit.requires_grad_(True)
    outs = _outputs(logit)
    loss, parts = multiscale_loss(outs, gt, uncertainty_stop_grad=stop)
    loss.backward()
    return outs[-1].grad[:, :2], logit.grad, parts


def test_paper_loss_weights_confident_pixels_harder():
    g, _, _ = _flow_grad(stop=False)
    left, right = g[..., :8].abs().mean(), g[..., 8:].abs().mean()
    assert left > 5 * right  # 1 + 1/softplus(-4) vs 1 + 1/softplus(0): the confident pixels dominate


def test_stop_grad_gives_every_pixel_the_plain_l1_weight_and_the_same_loss_value():
    g, logit_grad, parts = _flow_grad(stop=True)
    assert torch.allclose(g[..., :8], g[..., 8:])  # same error, same weight, whatever sigma says
    assert float(g.abs().mean()) == pytest.approx(0.5 / (16 * 16 * 2), rel=1e-5)  # w=0.5 scale, mean over pixels
    assert float(logit_grad.abs().sum()) > 0  # sigma still learns from the error
    _, _, paper = _flow_grad(stop=False)
    assert parts["loss"] == pytest.approx(paper["loss"], rel=1e-6)  # only the gradient differs


def test_config_rejects_a_non_boolean():
    assert TrainConfig(uncertainty_stop_grad=True).uncertainty_stop_grad is True
    with pytest.raises(ValueError, match="uncertainty_stop_grad"):
        TrainConfig(uncertainty_stop_grad="yes")
