"""The 1/4 cost volume (NetworkSpec.cost_fine_radius, CostVolume's fine part): it needs the 1/8 volume, starts as
the identity on trained weights, its soft-argmax reads a whole-frame shift on its 4 px grid, its auxiliary loss
trains the feature stack and the fine temperature only, config keys name their range, and the exporters refuse it.
The batched-matrix correlation equals the per-displacement definition at the fine volume's radius."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")
import torch.nn.functional as F  # noqa: E402

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import (EdgeFlowNet, NetworkSpec, correlate, cost_displacements_px,  # noqa: E402
                                     count_parameters)
from efn_pilot.model.train import (TrainConfig, cost_fine_aux_loss, load_matching, load_network,  # noqa: E402
                                   param_groups, save_checkpoint)
from efn_pilot.types import ModelError  # noqa: E402

COARSE = NetworkSpec(width=8, context_dilations=(2,), decoder_skips=True, cost_radius=2)
SPEC = replace(COARSE, cost_fine_radius=3)


def _frames(seed: int, shape=(2, 6, 64, 96)) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, shape).astype(np.float32))


def _trained_coarse(seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    net = EdgeFlowNet(COARSE).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
        net.cost.inject_enc.weight.normal_(0.0, 0.5)
        net.cost.inject_dec.weight.normal_(0.0, 0.5)
    return net


def test_correlate_at_radius_8_equals_one_product_per_displacement() -> None:
    rng = np.random.default_rng(2)
    f1 = torch.from_numpy(rng.normal(size=(2, 4, 9, 11)).astype(np.float32))
    f2 = torch.from_numpy(rng.normal(size=(2, 4, 9, 11)).astype(np.float32))
    r, (h, w) = 8, (9, 11)
    f2p = F.pad(f2, (r, r, r, r))
    want = torch.stack([(f1 * f2p[:, :, dy:dy + h, dx:dx + w]).sum(dim=1)
                        for dy in range(2 * r + 1) for dx in range(2 * r + 1)], dim=1)
    got = correlate(f1, f2, r)
    assert got.shape == (2, 289, 9, 11)
    assert torch.allclose(got, want, atol=1e-5)


def test_the_fine_volume_needs_the_coarse_one_and_names_its_range() -> None:
    with pytest.raises(ValueError, match=r"cost_fine_radius 3: needs cost_radius > 0"):
        NetworkSpec(cost_fine_radius=3)
    with pytest.raises(ValueError, match=r"cost_fine_radius 9: must be 0-8 cells at 1/4"):
        NetworkSpec(cost_radius=2, cost_fine_radius=9)
    with pytest.raises(ValueError, match=r"cost_fine_radius: 4 needs cost_radius > 0"):
        TrainConfig(cost_fine_radius=4)


@pytest.mark.parametrize("value", [-1, 9, 2.5, True])
def test_a_bad_cost_fine_radius_in_the_config_names_the_key_and_range(value) -> None:
    with pytest.raises(ValueError, match=r"cost_fine_radius: .*integer 0-8 cells at 1/4"):
        TrainConfig(cost_radius=4, cost_fine_radius=value)


def test_the_fine_volume_added_to_trained_weights_leaves_the_output_unchanged() -> None:
    coarse = _trained_coarse()
    grown = EdgeFlowNet(SPEC).eval()
    fresh = load_matching(grown, coarse.state_dict())
    assert sorted(fresh) == ["cost.fine_feat.bias", "cost.fine_feat.weight", "cost.inject_fine.bias",
                             "cost.inject_fine.weight", "cost.log_temperature_fine"]
    x = _frames(3)
    with torch.no_grad():
        a, b = coarse(x)[-1], grown(x)[-1]
        outs, cost, cost_fine = grown.forward_with_costs(x)
    assert float(a[:, :2].abs().mean()) > 0.5
    assert torch.allclose(a, b, atol=1e-5)
    assert cost.shape == (2, 25, 8, 12) and cost_fine.shape == (2, 49, 16, 24)
    extra = count_parameters(grown) - count_parameters(coarse)
    assert extra == (48 * 32 * 9 + 32) + ((49 + 2) * 16 + 16) + 1  # fine_feat, inject_fine (into T4, 2*width), temp


def test_a_trained_fine_injection_changes_the_flow() -> None:
    net = EdgeFlowNet(SPEC).eval()
    net.load_state_dict(_trained_coarse().state_dict(), strict=False)
    x = _frames(4)
    with torch.no_grad():
        off = net(x)[-1]
        net.cost.inject_fine.weight.normal_(0.0, 0.5)
        on = net(x)[-1]
    assert float((on - off).abs().mean()) > 1e-3


def test_the_fine_soft_argmax_reads_a_whole_frame_shift_on_its_4px_grid() -> None:
    """Frame 2 = frame 1 moved 12 px right (3 fine cells; not a whole 8 px cell of the coarse volume): a sharp
    fine volume reads 12 px where the match lies inside frame 2, and the right label costs less than a wrong one."""
    net = EdgeFlowNet(SPEC).eval()
    with torch.no_grad():
        net.cost.log_temperature_fine.fill_(float(np.log(200.0)))
    rng = np.random.default_rng(6)
    big = rng.uniform(0, 255, (3, 96, 160)).astype(np.float32)
    f1 = torch.from_numpy(big[:, :, 12:140])[None]
    f2 = torch.from_numpy(big[:, :, :128])[None]  # f2(x + 12) = f1(x)
    with torch.no_grad():
        _, _, cost_fine = net.forward_with_costs(torch.cat([f1, f2], dim=1))
        flow = net.cost.soft_argmax_fine(cost_fine)[..., 1:-4, 1:-4]
        assert float((flow[:, 0] - 12.0).abs().median()) < 1.0
        assert float(flow[:, 1].abs().median()) < 1.0
        right = torch.zeros(1, 2, 96, 128)
        right[:, 0] = 12.0
        assert float(cost_fine_aux_loss(net, cost_fine, right, None)) < float(
            cost_fine_aux_loss(net, cost_fine, -right, None))
    d = cost_displacements_px(1, 4).numpy()
    assert d.tolist() == [[-4, -4], [0, -4], [4, -4], [-4, 0], [0, 0], [4, 0], [-4, 4], [0, 4], [4, 4]]


def test_the_fine_aux_loss_trains_only_the_stack_and_its_temperature_and_skips_invalid_cells() -> None:
    net = EdgeFlowNet(SPEC).train()
    _, _, cost_fine = net.forward_with_costs(_frames(5))
    valid = torch.ones(2, 1, 64, 96)
    valid[..., :, :48] = 0.0
    cost_fine_aux_loss(net, cost_fine, torch.zeros(2, 2, 64, 96), valid).backward()
    grads = {n for n, p in net.named_parameters() if p.grad is not None and float(p.grad.abs().sum()) > 0}
    assert grads and all(n.startswith(("cost.feat.0", "cost.feat.1", "cost.fine_feat.",
                                       "cost.log_temperature_fine")) for n in grads)
    assert "cost.fine_feat.weight" in grads and "cost.feat.0.weight" in grads


def test_the_fine_parts_train_in_the_cost_group() -> None:
    net = EdgeFlowNet(SPEC)
    groups = param_groups(net, 30.0, 100.0, 50.0)
    names = {id(p): n for n, p in net.named_parameters()}
    mine = {names[id(p)] for p in groups[-1]["params"]}
    assert groups[-1]["lr_scale"] == 50.0
    assert {"cost.fine_feat.weight", "cost.inject_fine.weight", "cost.log_temperature_fine"} <= mine


def test_the_spec_survives_a_checkpoint_and_the_exporters_refuse_it(tmp_path: Path) -> None:
    net = EdgeFlowNet(SPEC)
    save_checkpoint(tmp_path / "c.pt", net, None, 10, 80, half=True)
    back, _ = load_network(tmp_path / "c.pt")
    assert back.spec.cost_fine_radius == 3 and back.spec.cost_radius == 2
    with pytest.raises(ModelError, match=r"c\.pt: trained with cost_radius 2 and cost_fine_radius 3 .*do not support"):
        export.load_for_export(tmp_path / "c.pt", calib_frames=2, seed=7, equalise=False)
