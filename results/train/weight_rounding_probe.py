"""fp32 dev EPE of checkpoints with their conv weights rounded to int8 (symmetric, per output channel), all at once
and one layer at a time.

Why: the step-130000 export lost 12-16% to int8 on Middlebury and Yosemite while the activation ranges matched
the shipped file's within 5%; this separates weight rounding from activation rounding and names the layer.
Weights only, no activation quantisation, full frame, 1 thread (~1 min per checkpoint, ~20 s per layer).

Usage, from the repository root:
    python results/train/weight_rounding_probe.py --report OUT.json CHECKPOINT [CHECKPOINT ...] [--per-layer]
"""
from __future__ import annotations

import argparse
import copy
import json
from pathlib import Path

import torch

from efn_pilot.model.network import round_to_int8_grid
from efn_pilot.model.train import dev_epe, load_network

DEV = "../shared/data/flow-dev/pairs.csv"


def round_weights_int8(conv: torch.nn.Conv2d) -> None:
    """conv.weight -> the int8 exports' symmetric per-channel grid (network.round_to_int8_grid)."""
    conv.weight.data = round_to_int8_grid(conv.weight.data)


def convs(net: torch.nn.Module) -> list[str]:
    return [n for n, m in net.named_modules() if isinstance(m, torch.nn.Conv2d) and m.weight.requires_grad]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+", type=Path)
    ap.add_argument("--datasets", default="Middlebury,Yosemite")
    ap.add_argument("--per-layer", action="store_true", help="also one layer at a time (Yosemite only)")
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args()
    torch.set_num_threads(1)
    sets = a.datasets.split(",")
    report: dict = {"rounding": "symmetric int8 per output channel, weights only", "checkpoints": {}}
    for ck in a.checkpoints:
        net, blob = load_network(ck)
        net.eval()
        r = {"step": blob.get("step"), "fp32": dev_epe(net, DEV, sets, "cpu")}
        q = copy.deepcopy(net)
        for name in convs(q):
            round_weights_int8(dict(q.named_modules())[name])
        r["all_weights_int8"] = dev_epe(q, DEV, sets, "cpu")
        if a.per_layer:
            r["one_layer_int8_yosemite"] = {}
            for name in convs(net):
                t = copy.deepcopy(net)
                round_weights_int8(dict(t.named_modules())[name])
                r["one_layer_int8_yosemite"][name] = dev_epe(t, DEV, ["Yosemite"], "cpu")["Yosemite"]
        report["checkpoints"][f"step-{r['step']}"] = r
        print(ck.name, json.dumps({k: v for k, v in r.items() if k != "one_layer_int8_yosemite"}), flush=True)
    a.report.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
