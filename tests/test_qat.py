"""Quantisation-aware fine-tune (efn_pilot/model/qat.py, `efn-pilot qat`): the simulated rounding and the command."""
from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="qat needs the [train] extra (torch)")

from efn_pilot.model import qat  # noqa: E402
from efn_pilot.model import qat_train  # noqa: E402
from efn_pilot.model import train as tr  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402


def _net(seed: int = 0) -> EdgeFlowNet:
    torch.manual_seed(seed)
    return EdgeFlowNet(NetworkSpec(width=8)).eval()


def _x(seed: int = 1, n: int = 2) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    return torch.rand(n, 6, 32, 48, generator=g) * 255


def test_weights_are_rounded_per_output_channel_to_int8_steps():
    w = torch.randn(4, 3, 3, 3) * torch.tensor([0.01, 0.1, 1.0, 10.0])[:, None, None, None]
    q = qat.WeightFakeQuant()(w)
    for c in range(4):
        step = float(w[c].abs().max()) / 127
        codes = q[c] / step
        assert torch.allclose(codes, codes.round(), atol=1e-3)  # on the channel's own int8 grid
        assert float((q[c] - w[c]).abs().max()) <= step / 2 + 1e-6
    assert not torch.equal(q, w)


def test_weight_rounding_passes_gradients_straight_through():
    w = torch.randn(2, 2, 3, 3, requires_grad=True)
    qat.WeightFakeQuant()(w).sum().backward()
    assert torch.allclose(w.grad, torch.ones_like(w))


def test_activation_quantiser_observes_then_rounds_to_256_levels_with_exact_zero():
    q = qat.ActFakeQuant()
    a = torch.linspace(0.0, 5.0, 1000)
    assert torch.equal(q(a), a)  # observing: identity
    assert float(q.lo) == 0.0 and float(q.hi) == 5.0
    q.observing = False
    y = q(torch.cat([a, torch.tensor([0.0, 9.0])]))
    assert len(torch.unique(y)) <= 256
    assert float(y[-2]) == 0.0  # ReLU zeros and zero padding stay exact
    assert float(y[-1]) == pytest.approx(5.0, abs=1e-5)  # beyond the range: clipped as the int8 graph clips
    assert float((y[:1000] - a).abs().max()) <= 5.0 / 255 / 2 + 1e-6


def test_freeze_refuses_a_conv_that_saw_no_calibration_batch():
    net = _net()
    quants = qat.prepare(net)
    with pytest.raises(RuntimeError, match="no calibration batch"):
        qat.freeze(quants)


def test_prepared_net_rounds_and_float_state_is_the_plain_checkpoint_layout():
    net = _net()
    x = _x()
    with torch.no_grad():
        ref = net(x)[-1].clone()
    quants = qat.prepare(net)
    assert len(quants) == sum(isinstance(m, torch.nn.Conv2d) for m in _net().modules())
    with torch.no_grad():
        net(x)
    qat.freeze(quants)
    with torch.no_grad():
        sim = net(x)[-1]
    assert not torch.allclose(sim, ref)  # the rounding is really in the forward pass
    assert float((sim - ref).abs().mean()) < 0.2 * float(ref.abs().mean()) + 1e-3  # but it is int8, not noise
    plain = _net(seed=3)
    plain.load_state_dict(qat.float_state(net))  # strict: exactly the EdgeFlowNet keys
    with torch.no_grad():
        assert torch.allclose(plain(x)[-1], ref, atol=1e-5)  # the float weights themselves are untouched


def _cfg(tmp_path) -> "tr.TrainConfig":
    return tr.TrainConfig(batch_size=2, threads=1, workers=0, bf16=False, log_every=1,
                          run_dir=str(tmp_path / "run"), shipped_checkpoint=str(tmp_path / "ship.pt"),
                          dev_pairs=str(tmp_path / "none.csv"), width=8, photo_dirs=[], parallax_fraction=0.0,
                          stages=[{"until_samples": 10**9, "height": 32, "width": 48,
                                   "max_fg_shift_px": 4.0, "max_bg_shift_px": 2.0}])


def test_finetune_writes_a_checkpoint_the_exporter_reads_with_its_record(tmp_path, capsys):
    src = tmp_path / "src.pt"
    net = _net()
    tr.save_checkpoint(src, net, None, step=7, samples=56, half=True)
    out = tmp_path / "qat.pt"
    report = qat_train.finetune(_cfg(tmp_path), src, out, steps=2, lr=1e-4, calib_frames=8, evaluate=False,
                                calib_hw=(32, 48))
    loaded, blob = tr.load_network(out)  # the plain checkpoint format
    assert blob["qat"]["run"]["steps"] == 2 and blob["samples"] == 56 + 2 * 2
    assert report["equalisation"]["layers"] == "enc1 -> enc2"
    start, _ = tr.load_network(src)
    moved = [k for k, v in loaded.state_dict().items() if not torch.equal(v, start.state_dict()[k])]
    assert "enc2.weight" in moved and "head1.weight" in moved  # equalised and trained
    assert "head3_up.weight" not in moved  # the fixed bilinear upsampling stays fixed
    assert "qat step 2/2" in capsys.readouterr().out  # progress line


def test_cli_rejects_bad_arguments_and_a_missing_checkpoint(tmp_path, capsys):
    assert qat_train.main(["--out", str(tmp_path / "o.pt"), "--steps", "0"]) == 2
    assert "--steps 0: allowed 1-100000" in capsys.readouterr().err
    assert qat_train.main(["--out", str(tmp_path / "o.pt"), "--lr", "0.5"]) == 2
    assert "--lr 0.5" in capsys.readouterr().err
    from efn_pilot.cli import main
    assert main(["qat", "--checkpoint", str(tmp_path / "missing.pt"), "--out", str(tmp_path / "o.pt")]) != 0
    assert "missing.pt: checkpoint not found" in capsys.readouterr().err


def test_export_of_a_fine_tuned_checkpoint_puts_the_fine_tune_in_the_card(tmp_path):
    import yaml

    from efn_pilot.model import export

    src, out = tmp_path / "src.pt", tmp_path / "qat.pt"
    tr.save_checkpoint(src, _net(), None, step=7, samples=56, half=True)
    qat_train.finetune(_cfg(tmp_path), src, out, steps=1, lr=1e-5, calib_frames=8, evaluate=False, calib_hw=(32, 48))
    models = tmp_path / "models"
    assert export.main(["--checkpoint", str(out), "--out-dir", str(models), "--calib-frames", "8",
                        "--methods", "minmax", "--no-tflite"]) == 0
    card = yaml.safe_load((models / export.CARD_NAME).read_text())
    assert card["training"]["qat"]["run"]["steps"] == 1 and card["training"]["qat"]["run"]["lr"] == 1e-5
    assert card["training"]["samples"] == 56 + 2


def test_an_unwritable_out_is_refused_before_the_fine_tune(tmp_path, capsys, monkeypatch):
    from pathlib import Path

    from efn_pilot import cli

    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setattr(qat_train, "finetune", lambda *a, **k: pytest.fail("fine-tuned before the --out check"))
    config = Path(__file__).resolve().parents[1] / "params" / "train.yaml"
    assert cli.main(["qat", "--out", str(blocker / "o.pt"), "--config", str(config)]) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: --out {blocker / 'o.pt'}: cannot create its folder") and "\n" not in err


def test_a_checkpoint_that_cannot_be_written_is_one_line_and_keeps_the_old_file(tmp_path, monkeypatch):
    from efn_pilot.types import ModelError

    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    with pytest.raises(ModelError, match=r"a-file/o.pt: cannot write the checkpoint \("):
        tr.save_checkpoint(blocker / "o.pt", _net(), None, step=1, samples=8)
    out = tmp_path / "o.pt"
    out.write_bytes(b"the previous checkpoint")

    def full_disk(obj, path, *args, **kwargs):
        open(path, "wb").write(b"PK half")
        raise RuntimeError("PytorchStreamWriter failed writing file data/0: file write failed\nmore")

    monkeypatch.setattr(tr.torch, "save", full_disk)
    with pytest.raises(ModelError, match=r"o.pt: cannot write the checkpoint \(PytorchStreamWriter failed"):
        tr.save_checkpoint(out, _net(), None, step=1, samples=8)
    assert out.read_bytes() == b"the previous checkpoint" and sorted(p.name for p in tmp_path.iterdir()) == [
        "a-file", "o.pt"]
