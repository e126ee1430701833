"""Displaced copies of frame 2 (NetworkSpec.frame2_shifts_px, network.Frame2Shifts): the copies are frame 2 moved
by each offset with replicated borders, a copy lines a translated frame up with frame 1, the layer is the identity
when added to trained weights and a real path once trained, it trains at the late layers' rate, the spec survives a
checkpoint, the exporters refuse it with one line, and the config key is checked."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import (EdgeFlowNet, Frame2Shifts, NetworkSpec, count_parameters,  # noqa: E402
                                     frame2_offsets, shift_replicate)
from efn_pilot.model.train import TrainConfig, load_matching, load_network, param_groups, save_checkpoint  # noqa: E402
from efn_pilot.types import ModelError  # noqa: E402

SPEC = NetworkSpec(width=8, context_dilations=(2,), decoder_skips=True, frame2_shifts_px=16)


def _frames(seed: int, shape=(2, 6, 96, 128)) -> torch.Tensor:
    return torch.from_numpy(np.random.default_rng(seed).uniform(0, 255, shape).astype(np.float32))


def _trained_like(spec: NetworkSpec, seed: int = 0) -> EdgeFlowNet:
    """A random net with outputs of several px and, when it has the layer, non-zero shift weights."""
    torch.manual_seed(seed)
    net = EdgeFlowNet(spec).eval()
    with torch.no_grad():
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
        if spec.frame2_shifts_px:
            net.shift2.conv.weight.normal_(0.0, 0.05)
    return net


@pytest.mark.parametrize("dx,dy", [(5, 0), (-5, 0), (0, 3), (0, -3), (4, -2), (-7, 6)])
def test_shift_replicate_samples_the_image_at_the_displaced_pixel_with_clamped_borders(dx: int, dy: int) -> None:
    x = _frames(1, (1, 3, 11, 13))
    got = shift_replicate(x, dx, dy).numpy()
    h, w = x.shape[-2:]
    ys = np.clip(np.arange(h) + dy, 0, h - 1)
    xs = np.clip(np.arange(w) + dx, 0, w - 1)
    want = x.numpy()[:, :, ys][:, :, :, xs]
    assert got.shape == want.shape
    assert np.array_equal(got, want)


def test_the_copy_at_a_frames_own_motion_lines_frame_two_up_with_frame_one() -> None:
    """Frame 2 = frame 1 moved 16 px right: the (16, 0) copy equals frame 1 away from the border, the others do not."""
    f1 = _frames(2, (1, 3, 64, 96))
    f2 = torch.cat([f1[..., :1]] * 16 + [f1[..., :-16]], dim=3)  # f2(x + 16) = f1(x)
    layer = Frame2Shifts(8, 16)
    copies = layer.copies(torch.cat([f1, f2], dim=1))
    assert copies.shape == (1, 24, 64, 96)
    inner = slice(0, 96 - 16)
    for k, (dx, dy) in enumerate(frame2_offsets(16)):
        err = float((copies[:, 3 * k:3 * k + 3, :, inner] - f1[..., inner]).abs().mean())
        assert (err == 0.0) if (dx, dy) == (16, 0) else (err > 10.0)


def test_the_layer_added_to_trained_weights_leaves_the_output_unchanged() -> None:
    plain = _trained_like(replace(SPEC, frame2_shifts_px=0))
    grown = EdgeFlowNet(SPEC).eval()
    fresh = load_matching(grown, plain.state_dict())
    assert sorted(fresh) == ["shift2.conv.bias", "shift2.conv.weight"]
    x = _frames(3)
    with torch.no_grad():
        a, b = plain(x)[-1], grown(x)[-1]
    assert float(a[:, :2].abs().mean()) > 0.5
    assert torch.equal(a, b)
    assert count_parameters(grown) - count_parameters(plain) == 24 * 8 * 9 + 8


@pytest.mark.parametrize("int8_weights", [False, True])
def test_trained_shift_weights_change_the_flow_and_get_gradients(int8_weights: bool) -> None:
    net = _trained_like(replace(SPEC, enc1_int8_weights=int8_weights)).train()
    x = _frames(4)
    out = net(x)[-1]
    out[:, :2].abs().mean().backward()
    assert float(net.shift2.conv.weight.grad.abs().sum()) > 0.0
    with torch.no_grad():
        net.shift2.conv.weight.zero_()
        off = net(x)[-1]
    assert float((out.detach() - off).abs().mean()) > 1e-3


def test_shift_weights_train_in_their_own_group_at_their_own_rate() -> None:
    net = EdgeFlowNet(SPEC)
    groups = param_groups(net, 30.0, 100.0)
    assert [g["lr_scale"] for g in groups] == [1.0, 30.0, 100.0]
    assert {id(p) for p in groups[2]["params"]} == {id(net.shift2.conv.weight), id(net.shift2.conv.bias)}
    assert [g["lr_scale"] for g in param_groups(net, 30.0)] == [1.0, 30.0, 30.0]  # default: the late layers' rate
    with pytest.raises(ValueError, match=r"frame2_lr_scale"):
        TrainConfig(frame2_lr_scale=0.0)


def test_the_spec_survives_a_checkpoint_round_trip_and_the_exporters_refuse_it(tmp_path: Path) -> None:
    net = _trained_like(SPEC)
    save_checkpoint(tmp_path / "c.pt", net, None, 10, 80, half=True)
    back, _ = load_network(tmp_path / "c.pt")
    assert back.spec.frame2_shifts_px == 16 and float(back.shift2.conv.weight.abs().sum()) > 0
    with pytest.raises(ModelError, match=r"c\.pt: trained with frame2_shifts_px 16 .*exporters do not support"):
        export.load_for_export(tmp_path / "c.pt", calib_frames=2, seed=7, equalise=False)


@pytest.mark.parametrize("value", [-1, 65, 2.5, True, "16"])
def test_a_bad_frame2_shifts_value_names_the_key_and_range(value) -> None:
    with pytest.raises(ValueError, match=r"frame2_shifts_px: .*integer 0-64 px"):
        TrainConfig(frame2_shifts_px=value)


def test_a_spec_with_an_out_of_range_shift_is_refused() -> None:
    with pytest.raises(ValueError, match=r"frame2_shifts_px 65: must be 0-64 px"):
        NetworkSpec(frame2_shifts_px=65)


def test_growing_the_layer_keeps_the_optimiser_state_of_the_trained_weights() -> None:
    """A resume that adds the layer keeps Adam's moments for every old weight; only the new conv starts fresh."""
    from efn_pilot.model.train import carry_optimizer_state

    old = _trained_like(replace(SPEC, frame2_shifts_px=0)).train()
    opt = torch.optim.AdamW(param_groups(old, 30.0), lr=1e-4)
    for seed in (5, 6):
        old(_frames(seed))[-1].abs().mean().backward()
        opt.step()
        opt.zero_grad()
    saved = opt.state_dict()
    grown = EdgeFlowNet(SPEC)
    load_matching(grown, old.state_dict())
    new_opt = torch.optim.AdamW(param_groups(grown, 30.0), lr=1e-4)
    kept = carry_optimizer_state(new_opt, saved, {**vars(old.spec)}, grown)
    assert kept == len(opt.state) == sum(p.requires_grad for p in old.parameters())
    for name in ("enc1.weight", "res4.conv2.weight", "context.0.mix.weight", "skip2.bias"):
        mine = new_opt.state[dict(grown.named_parameters())[name]]
        theirs = opt.state[dict(old.named_parameters())[name]]
        assert torch.equal(mine["exp_avg_sq"], theirs["exp_avg_sq"]) and float(mine["exp_avg_sq"].abs().sum()) > 0
    assert grown.shift2.conv.weight not in new_opt.state


def test_a_checkpoint_saved_with_the_layer_among_the_late_layers_keeps_every_moment() -> None:
    """Checkpoints of session 44's first branch run grouped the layer with the late layers (two groups): a resume into
    its own group maps every tensor by name, the layer's moments included."""
    from efn_pilot.model.train import carry_optimizer_state

    net = _trained_like(SPEC).train()
    named = list(net.named_parameters())
    late = [p for n, p in named if n.startswith(("context.", "skip3.", "skip2.", "shift2."))]
    rest = [p for n, p in named if not n.startswith(("context.", "skip3.", "skip2.", "shift2."))]
    opt = torch.optim.AdamW([{"params": rest}, {"params": late}], lr=1e-4)
    net(_frames(7))[-1].abs().mean().backward()
    opt.step()
    new_opt = torch.optim.AdamW(param_groups(net, 30.0, 100.0), lr=1e-4)
    kept = carry_optimizer_state(new_opt, opt.state_dict(), {**vars(net.spec)}, net)
    assert kept == len(opt.state)
    for p in (net.shift2.conv.weight, net.enc1.weight, net.skip3.weight):
        assert torch.equal(new_opt.state[p]["exp_avg"], opt.state[p]["exp_avg"])
