"""The trainer's weight average (ema_decay): what it computes, what the checkpoints hold, resuming it."""
from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.model import train as tr  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402


def test_weight_average_is_the_exponential_average_of_the_weights():
    torch.manual_seed(0)
    net = EdgeFlowNet(NetworkSpec(width=8))
    p = next(net.parameters())
    start = p.detach().clone()
    avg = tr.WeightAverage(net, 0.9)
    with torch.no_grad():
        p.add_(1.0)
    avg.update()
    q = next(avg.net.parameters())
    assert torch.allclose(q, start + 0.1)  # 0.9 * old + 0.1 * new
    with torch.no_grad():
        p.add_(1.0)
    avg.update()
    assert torch.allclose(q, 0.9 * (start + 0.1) + 0.1 * (start + 2.0))
    assert not q.requires_grad and torch.allclose(p, start + 2.0)  # the raw weights are untouched


def _cfg(tmp_path, **kw) -> "tr.TrainConfig":
    return tr.TrainConfig(batch_size=2, total_samples=kw.pop("total", 4), threads=1, workers=0, bf16=False,
                          log_every=1, checkpoint_every=1, eval_every=10**6, run_dir=str(tmp_path / "run"),
                          shipped_checkpoint=str(tmp_path / "ship.pt"), dev_pairs=str(tmp_path / "none.csv"),
                          width=8, stages=[{"until_samples": 10**9, "height": 32, "width": 48,
                                            "max_fg_shift_px": 4.0, "max_bg_shift_px": 2.0}], **kw)


def test_training_keeps_the_average_apart_and_ships_it(tmp_path):
    tr.train(_cfg(tmp_path, ema_decay=0.5), resume=False)
    local = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)
    ship = torch.load(tmp_path / "ship.pt", weights_only=False)
    assert "ema" in local and local["step"] == 2
    name = next(k for k, v in local["model"].items() if v.is_floating_point() and v.ndim == 4)
    raw, avg = local["model"][name], local["ema"][name]
    assert not torch.equal(raw, avg)  # two steps at decay 0.5: the average lags the raw weights
    assert torch.allclose(ship["model"][name].float(), avg, atol=1e-2)  # committed file holds the average (fp16)
    # resuming keeps averaging from the stored average, not from the raw weights
    tr.train(_cfg(tmp_path, ema_decay=0.5, total=6), resume=True)
    again = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)
    assert again["step"] == 3 and not torch.equal(again["ema"][name], again["model"][name])


def test_without_average_nothing_changes(tmp_path):
    tr.train(_cfg(tmp_path), resume=False)
    local = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)
    ship = torch.load(tmp_path / "ship.pt", weights_only=False)
    assert "ema" not in local
    for k, v in local["model"].items():
        if v.is_floating_point():
            assert np.allclose(ship["model"][k].float().numpy(), v.numpy(), atol=1e-2)


def test_ema_decay_range_is_checked():
    assert tr.TrainConfig(ema_decay=0.999).ema_decay == 0.999
    for bad in (1.0, -0.1, True, "x"):
        with pytest.raises(ValueError, match=r"ema_decay"):
            tr.TrainConfig(ema_decay=bad)
