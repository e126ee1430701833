"""Context blocks at 1/16 (NetworkSpec.context_dilations): identity when added to trained weights, exported
exactly (ONNX and the Keras rebuild for TFLite), trained at their own learning rate, and checked config keys."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the network needs the [train] extra (torch)")

from efn_pilot.model import export  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec, count_parameters  # noqa: E402
from efn_pilot.model.train import TrainConfig, load_matching, load_network, param_groups, save_checkpoint  # noqa: E402


def _trained_like(spec: NetworkSpec, seed: int = 0) -> EdgeFlowNet:
    """A random net with every weight perturbed (so the context blocks' 1x1 convs are not zero) and outputs of
    several px (a zero output would hide a broken port)."""
    torch.manual_seed(seed)
    net = EdgeFlowNet(spec).eval()
    with torch.no_grad():
        for block in net.context:
            block.mix.weight.normal_(0.0, 0.05)
            block.mix.bias.uniform_(-0.1, 0.1)
        for head in (net.head1, net.head2, net.head3):
            head.weight.mul_(30.0)
            head.bias.uniform_(-1.0, 1.0)
    return net


def test_blocks_added_to_trained_weights_leave_the_output_unchanged() -> None:
    plain = _trained_like(NetworkSpec(width=8))
    grown = EdgeFlowNet(replace(plain.spec, context_dilations=(2, 4))).eval()
    fresh = load_matching(grown, plain.state_dict())
    assert fresh and all(k.startswith("context.") for k in fresh)  # only the new blocks start fresh
    x = torch.from_numpy(np.random.default_rng(0).uniform(0, 255, (2, 6, 96, 128)).astype(np.float32))
    with torch.no_grad():
        a, b = plain(x)[-1], grown(x)[-1]
    assert float(a[:, :2].abs().mean()) > 0.5
    assert torch.equal(a, b)
    assert count_parameters(grown) - count_parameters(plain) == 2 * (64 * 64 * 9 + 64 + 64 * 64 + 64)


def test_a_dilation_4_block_reaches_four_cells_away() -> None:
    """At 1/16 a dilation-4 block's taps are 4 cells (64 px of input) away and nothing in between."""
    net = _trained_like(NetworkSpec(width=8, context_dilations=(4,)))
    x = torch.rand(1, 64, 12, 16, requires_grad=True)  # width 8: 64 channels at 1/16 of a 192x256 input
    net.context[0](x)[0, :, 6, 8].sum().backward()
    g = x.grad[0].abs().sum(0)
    assert g[6, 12] > 0 and g[10, 8] > 0 and g[2, 4] > 0  # taps 4 cells away
    assert g[6, 10] == 0 and g[6, 9] == 0  # a dilated 3x3 has no tap in between


def test_fp32_onnx_of_a_context_net_matches_torch(tmp_path: Path) -> None:
    pytest.importorskip("onnx", reason="export needs onnx")
    net = _trained_like(NetworkSpec(width=8, context_dilations=(2, 4)))
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    x = np.random.default_rng(1).uniform(0, 255, (2, 6, 176, 240)).astype(np.float32)
    assert np.abs(export.torch_reference(net, x)[:, :2]).mean() > 0.5
    assert export.verify_fp32(net, fp32, x) < 1e-3


def test_keras_rebuild_of_a_context_net_matches_the_onnx_graph(tmp_path: Path) -> None:
    pytest.importorskip("onnx", reason="export needs onnx")
    pytest.importorskip("tensorflow", reason="TFLite export needs tensorflow-cpu (export-time tool only)")
    from efn_pilot.model.tflite_export import build_keras, context_dilations

    net = _trained_like(NetworkSpec(width=8, context_dilations=(2, 4)))
    w = export.weights_nhwc(net)
    assert context_dilations(w) == [2, 4]
    fp32 = export.export_onnx(net, tmp_path / "fp32.onnx")
    batch = np.random.default_rng(2).uniform(0, 255, (4, 176, 240, 6)).astype(np.float32)
    y = build_keras(w, pool_factor=0)(batch).numpy()
    ref = export.run_onnx(export.ort_session(fp32), batch.transpose(0, 3, 1, 2)).transpose(0, 2, 3, 1)
    assert np.abs(ref[..., :2]).mean() > 0.5
    assert np.abs(y - ref).max() < 1e-3  # dilated "same" padding ported exactly


def test_the_spec_survives_a_checkpoint_round_trip(tmp_path: Path) -> None:
    net = _trained_like(NetworkSpec(width=8, context_dilations=(2, 4)))
    save_checkpoint(tmp_path / "c.pt", net, None, 10, 80, half=True)
    back, _ = load_network(tmp_path / "c.pt")
    assert back.spec.context_dilations == (2, 4) and len(back.context) == 2


def test_context_weights_train_at_their_own_rate() -> None:
    net = EdgeFlowNet(NetworkSpec(width=8, context_dilations=(3,)))
    groups = param_groups(net, 10.0)
    ctx = {id(p) for n, p in net.named_parameters() if n.startswith("context.")}
    assert [g["lr_scale"] for g in groups] == [1.0, 10.0]
    assert {id(p) for p in groups[1]["params"]} == ctx and not ctx & {id(p) for p in groups[0]["params"]}
    assert len(param_groups(EdgeFlowNet(NetworkSpec(width=8)), 10.0)) == 1  # the paper's layout: one group


@pytest.mark.parametrize("value", [[0], [9], [2, 2, 2, 2, 2], "2", [2.5], [True]])
def test_bad_dilations_name_the_key_and_range(value) -> None:
    with pytest.raises(ValueError, match=r"context_dilations: .*integer 1-8"):
        TrainConfig(context_dilations=value)


def test_bad_context_lr_scale_names_the_key() -> None:
    with pytest.raises(ValueError, match=r"context_lr_scale: .*\[0.1, 100\]"):
        TrainConfig(context_lr_scale=0.0)
    with pytest.raises(ValueError, match=r"context_dilations .*1-8"):
        NetworkSpec(context_dilations=(0,))


def test_training_applies_the_scale_and_a_resume_takes_the_configs_scale(tmp_path: Path) -> None:
    """The context group trains at lr x context_lr_scale; a resumed run uses the config's scale, not the one saved
    in the optimiser state (torch's load_state_dict would bring the old one back)."""
    from efn_pilot.model import train as tr

    def run(scale: float, samples: int) -> list[float]:
        cfg = tr.TrainConfig(batch_size=1, total_samples=samples, threads=1, workers=0, bf16=False, log_every=1,
                             lr=1e-4, lr_warmup_steps=0, run_dir=str(tmp_path / "run"),
                             shipped_checkpoint=str(tmp_path / "ship.pt"), dev_pairs=str(tmp_path / "none.csv"),
                             width=8, context_dilations=[2], context_lr_scale=scale, eval_every=10**6,
                             stages=[{"until_samples": 10**9, "height": 64, "width": 96,
                                      "max_fg_shift_px": 4.0, "max_bg_shift_px": 2.0}])
        tr.train(cfg, resume=True)
        blob = torch.load(tmp_path / "run" / "ckpt.pt", map_location="cpu", weights_only=False)
        return [g["lr"] for g in blob["optimizer"]["param_groups"]]

    assert run(10.0, 1) == pytest.approx([1e-4, 1e-3])
    assert run(30.0, 2) == pytest.approx([1e-4, 3e-3])
