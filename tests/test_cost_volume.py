"""The 1/8 cost volume (NetworkSpec.cost_radius, network.CostVolume): the correlation is the channel sum of frame 1's
features against frame 2's at each displacement, its soft-argmax reads the displacement of a sharp peak, the volume
is the identity when added to trained weights, the auxiliary loss trains the feature stack alone and is small where
the features match, the parameter groups and config keys are checked, and the exporters refuse the layer."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import (EdgeFlowNet, NetworkSpec, correlate, cost_displacements_px,  # noqa: E402
                                     count_parameters)
from efn_pilot.model.train import (TrainConfig, cost_aux_loss, load_matching, load_network,  # noqa: E402
                                   param_groups, save_checkpoint)
from efn_pilot.types import ModelError  # noqa: E402

SPEC = NetworkSpec(width=8, context_dilations=(2,), decoder_skips=True, cost_radius=3)


def _frames(seed: int, shape=(2, 6, 64, 96)) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, shape).astype(np.float32))


def _trained_like(spec: NetworkSpec, seed: int = 0) -> EdgeFlowNet:
    """A random net with outputs of several px and, when it has the volume, non-zero injections."""
    torch.manual_seed(seed)
    net = EdgeFlowNet(spec).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
        if spec.cost_radius:
            net.cost.inject_enc.weight.normal_(0.0, 0.5)
            net.cost.inject_dec.weight.normal_(0.0, 0.5)
    return net


def test_correlate_is_the_channel_sum_at_each_displacement_with_zero_outside() -> None:
    rng = np.random.default_rng(1)
    f1 = torch.from_numpy(rng.normal(size=(1, 5, 6, 7)).astype(np.float32))
    f2 = torch.from_numpy(rng.normal(size=(1, 5, 6, 7)).astype(np.float32))
    got = correlate(f1, f2, 2).numpy()
    assert got.shape == (1, 25, 6, 7)
    d = cost_displacements_px(2).numpy() / 8
    a, b = f1.numpy()[0], f2.numpy()[0]
    for k, (dx, dy) in enumerate(d.astype(int)):
        for y in range(6):
            for x in range(7):
                yy, xx = y + dy, x + dx
                want = float((a[:, y, x] * b[:, yy, xx]).sum()) if 0 <= yy < 6 and 0 <= xx < 7 else 0.0
                assert got[0, k, y, x] == pytest.approx(want, abs=1e-5)


def test_the_displacement_table_is_in_correlates_channel_order_in_px() -> None:
    d = cost_displacements_px(1).numpy()
    assert d.tolist() == [[-8, -8], [0, -8], [8, -8], [-8, 0], [0, 0], [8, 0], [-8, 8], [0, 8], [8, 8]]


def test_soft_argmax_reads_the_displacement_of_a_sharp_peak() -> None:
    net = EdgeFlowNet(SPEC)
    cost = torch.full((1, 49, 2, 2), -1.0)
    d = cost_displacements_px(3)
    k = int(((d[:, 0] == 16) & (d[:, 1] == -8)).nonzero()[0])
    cost[:, k] = 1.0
    flow = net.cost.soft_argmax(cost).detach()
    assert flow.shape == (1, 2, 2, 2)
    assert torch.allclose(flow[0, 0], torch.full((2, 2), 16.0), atol=0.1)
    assert torch.allclose(flow[0, 1], torch.full((2, 2), -8.0), atol=0.1)


def test_the_volume_added_to_trained_weights_leaves_the_output_unchanged() -> None:
    plain = _trained_like(replace(SPEC, cost_radius=0))
    grown = EdgeFlowNet(SPEC).eval()
    fresh = load_matching(grown, plain.state_dict())
    assert all(k.startswith("cost.") for k in fresh) and "cost.inject_enc.weight" in fresh
    x = _frames(3)
    with torch.no_grad():
        a, b = plain(x)[-1], grown(x)[-1]
    assert float(a[:, :2].abs().mean()) > 0.5
    assert torch.allclose(a, b, atol=1e-5)
    extra = count_parameters(grown) - count_parameters(plain)
    feat = (3 * 32 * 9 + 32) + (32 * 48 * 9 + 48) + (48 * 64 * 9 + 64) + (64 * 64 * 9 + 64)
    assert extra == feat + 2 * (49 * 32 + 32) + 1


def test_trained_injections_change_the_flow() -> None:
    net = _trained_like(SPEC)
    x = _frames(4)
    with torch.no_grad():
        on = net(x)[-1]
        net.cost.inject_enc.weight.zero_()
        net.cost.inject_dec.weight.zero_()
        off = net(x)[-1]
    assert float((on - off).abs().mean()) > 1e-3


def test_the_aux_loss_trains_only_the_feature_stack() -> None:
    net = _trained_like(SPEC).train()
    x = _frames(5)
    gt = torch.zeros(2, 2, 64, 96)
    _, cost = net.forward_with_cost(x)
    cost_aux_loss(net, cost, gt, None).backward()
    grads = {n: p.grad for n, p in net.named_parameters() if p.grad is not None and float(p.grad.abs().sum()) > 0}
    assert grads and all(n.startswith(("cost.feat.", "cost.log_temperature")) for n in grads)
    assert "cost.feat.0.weight" in grads


def test_the_aux_loss_is_small_where_the_features_match_a_whole_frame_shift() -> None:
    """Frame 2 = frame 1 moved 16 px right: the correlation of any features peaks at (+16, 0) where both frames
    have texture, so the soft-argmax of a sharp volume reads 16 px; a wrong label costs far more."""
    net = EdgeFlowNet(SPEC).eval()
    with torch.no_grad():
        net.cost.log_temperature.fill_(float(np.log(200.0)))
    rng = np.random.default_rng(6)
    big = rng.uniform(0, 255, (3, 96, 160)).astype(np.float32)
    f1 = torch.from_numpy(big[:, :, 16:144])[None]
    f2 = torch.from_numpy(big[:, :, :128])[None]  # f2(x + 16) = f1(x)
    x = torch.cat([f1, f2], dim=1)
    with torch.no_grad():
        _, cost = net.forward_with_cost(x)
        right = torch.zeros(1, 2, 96, 128)
        right[:, 0] = 16.0
        inner = slice(1, -3)  # cells whose match lies inside frame 2, away from the zero padding
        flow = net.cost.soft_argmax(cost)[..., inner, inner]
        assert float((flow[:, 0] - 16.0).abs().median()) < 1.0
        assert float(flow[:, 1].abs().median()) < 1.0
        assert float(cost_aux_loss(net, cost, right, None)) < float(cost_aux_loss(net, cost, -right, None))


def test_the_whole_volume_trains_in_its_own_group_at_its_own_rate() -> None:
    net = EdgeFlowNet(SPEC)
    groups = param_groups(net, 30.0, 100.0, 50.0)
    assert [g["lr_scale"] for g in groups] == [1.0, 30.0, 50.0]
    names = {id(p): n for n, p in net.named_parameters()}
    mine = {names[id(p)] for p in groups[2]["params"]}
    assert mine == {n for n in names.values() if n.startswith("cost.")}
    assert {"cost.feat.0.weight", "cost.inject_enc.weight", "cost.inject_dec.bias", "cost.log_temperature"} <= mine
    assert not any(names[id(p)].startswith("cost.") for g in groups[:2] for p in g["params"])
    assert sum(len(g["params"]) for g in groups) == len(names)
    assert [g["lr_scale"] for g in param_groups(net, 30.0)] == [1.0, 30.0, 30.0]  # default: the late layers' rate


def test_the_spec_survives_a_checkpoint_round_trip_and_the_exporters_refuse_it(tmp_path: Path) -> None:
    net = _trained_like(SPEC)
    save_checkpoint(tmp_path / "c.pt", net, None, 10, 80, half=True)
    back, _ = load_network(tmp_path / "c.pt")
    assert back.spec.cost_radius == 3 and float(back.cost.inject_enc.weight.detach().abs().sum()) > 0
    with pytest.raises(ModelError, match=r"c\.pt: trained with cost_radius 3 .*exporters do not support"):
        export.load_for_export(tmp_path / "c.pt", calib_frames=2, seed=7, equalise=False)


@pytest.mark.parametrize("value", [-1, 7, 2.5, True, "4"])
def test_a_bad_cost_radius_names_the_key_and_range(value) -> None:
    with pytest.raises(ValueError, match=r"cost_radius: .*integer 0-6 cells"):
        TrainConfig(cost_radius=value)


@pytest.mark.parametrize("key,value", [("cost_lr_scale", 0.0), ("cost_aux_weight", -0.1), ("cost_aux_weight", 11)])
def test_bad_cost_rates_and_weights_name_the_key(key: str, value: float) -> None:
    with pytest.raises(ValueError, match=key):
        TrainConfig(**{key: value})


def test_a_spec_with_an_out_of_range_radius_is_refused() -> None:
    with pytest.raises(ValueError, match=r"cost_radius 7: must be 0-6 cells"):
        NetworkSpec(cost_radius=7)


def test_a_resume_across_a_regrouping_carries_each_state_to_its_own_parameter(tmp_path: Path) -> None:
    """A checkpoint records its optimiser's parameter names; a resume under another grouping rule (here the
    injections moved from the late layers' group to the volume's) gives every tensor its own moments back."""
    from efn_pilot.model import train as train_mod

    net = _trained_like(SPEC).train()
    old_rule = (("context.", "skip3.", "skip2.", "cost.inject_"), ("cost.feat.", "cost.log_temperature"))
    named = list(net.named_parameters())
    rest = [p for n, p in named if not n.startswith(old_rule[0] + old_rule[1])]
    groups = [{"params": rest}, {"params": [p for n, p in named if n.startswith(old_rule[0])]},
              {"params": [p for n, p in named if n.startswith(old_rule[1])]}]
    opt = torch.optim.AdamW(groups, lr=1e-4)
    for seed in (7, 8):
        outs, cost = net.forward_with_cost(_frames(seed))
        (outs[-1].abs().mean() + cost_aux_loss(net, cost, torch.zeros(2, 2, 64, 96), None)).backward()
        opt.step()
        opt.zero_grad()
    save_checkpoint(tmp_path / "ckpt.pt", net, opt, 2, 4)
    blob = torch.load(tmp_path / "ckpt.pt", weights_only=False)
    rest_names = [n for n, _ in named if not n.startswith(old_rule[0] + old_rule[1])]
    assert blob["optimizer_names"][:len(rest)] == rest_names

    fresh = EdgeFlowNet(SPEC)
    fresh.load_state_dict(net.state_dict())
    new_opt = torch.optim.AdamW(param_groups(fresh, 30.0, 100.0, 100.0), lr=1e-4)
    kept = train_mod.carry_optimizer_state(new_opt, blob["optimizer"], blob["spec"], fresh, blob["optimizer_names"])
    assert kept == len(opt.state)
    mine = dict(fresh.named_parameters())
    theirs = dict(net.named_parameters())
    for name in ("cost.feat.0.weight", "cost.inject_enc.weight", "cost.log_temperature", "enc1.weight"):
        assert torch.equal(new_opt.state[mine[name]]["exp_avg"], opt.state[theirs[name]]["exp_avg"])
    new_opt.step()  # the moments fit their tensors: Adam runs


def test_without_recorded_names_a_state_of_another_shape_is_left_out() -> None:
    """An old checkpoint (no names) saved under another grouping: the numbering rebuilt with today's rule points
    some states at tensors of other shapes; those start fresh instead of crashing Adam."""
    from efn_pilot.model import train as train_mod

    net = _trained_like(SPEC).train()
    named = list(net.named_parameters())
    reordered = [p for n, p in named if not n.startswith("cost.")] + [p for n, p in reversed(named)
                                                                      if n.startswith("cost.")]
    opt = torch.optim.AdamW([{"params": reordered}], lr=1e-4)
    outs, cost = net.forward_with_cost(_frames(9))
    (outs[-1].abs().mean() + cost_aux_loss(net, cost, torch.zeros(2, 2, 64, 96), None)).backward()
    opt.step()
    new_opt = torch.optim.AdamW(param_groups(net, 30.0, 100.0, 100.0), lr=1e-4)
    kept = train_mod.carry_optimizer_state(new_opt, opt.state_dict(), {**vars(net.spec)}, net)
    assert 0 < kept < len(opt.state)
    for p in net.parameters():
        st = new_opt.state.get(p)
        assert st is None or st["exp_avg"].shape == p.shape
    new_opt.step()
