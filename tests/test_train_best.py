"""keep_best: the best-by-dev-EPE weights survive later, worse evaluations."""
from __future__ import annotations

import json

import torch

from efn_pilot.model.network import EdgeFlowNet, NetworkSpec
from efn_pilot.model.train import BEST_NAME, keep_best, load_network


def test_keep_best_saves_only_improvements(tmp_path) -> None:
    torch.manual_seed(0)
    net = EdgeFlowNet(NetworkSpec(width=8))
    assert keep_best(tmp_path, net, 100, 800, {"FlyingChairs": 5.0, "Middlebury": 3.0})
    first = {k: v.clone() for k, v in net.state_dict().items()}
    with torch.no_grad():
        next(net.parameters()).add_(1.0)
    assert not keep_best(tmp_path, net, 200, 1600, {"FlyingChairs": 5.5, "Middlebury": 3.0})  # worse: kept old
    best, blob = load_network(tmp_path / BEST_NAME)
    assert blob["step"] == 100 and json.loads((tmp_path / "best.json").read_text())["score"] == 8.0
    for k, v in best.state_dict().items():
        assert torch.allclose(v, first[k].half().float())
    assert keep_best(tmp_path, net, 300, 2400, {"FlyingChairs": 4.0, "Middlebury": 3.0})  # better: replaced
    assert load_network(tmp_path / BEST_NAME)[1]["step"] == 300
    assert not keep_best(tmp_path, net, 400, 3200, {})  # no dev set: nothing to compare


def test_a_new_dev_dataset_set_starts_a_new_best(tmp_path) -> None:
    """Sums over different datasets are not comparable: adding Yosemite must not freeze the old best forever."""
    torch.manual_seed(0)
    net = EdgeFlowNet(NetworkSpec(width=8))
    assert keep_best(tmp_path, net, 100, 800, {"FlyingChairs": 3.4, "Middlebury": 2.4})
    assert keep_best(tmp_path, net, 200, 1600, {"FlyingChairs": 3.5, "Middlebury": 2.4, "Yosemite": 1.1})
    assert json.loads((tmp_path / "best.json").read_text())["step"] == 200
    assert not keep_best(tmp_path, net, 300, 2400, {"FlyingChairs": 3.5, "Middlebury": 2.4, "Yosemite": 1.2})
    assert keep_best(tmp_path, net, 400, 3200, {"FlyingChairs": 3.4, "Middlebury": 2.4, "Yosemite": 1.0})
