"""Per-pair dev EPE (fp32 full frame, the trainer's own dev measurement) of checkpoints: which Middlebury and
Yosemite pairs moved. Usage, from the repository root: python results/candidates/step-91250/scripts/perpair.py CK..."""
import sys
from pathlib import Path

import torch

from efn_pilot.model.train import dev_epe_per_pair, load_network

torch.set_num_threads(1)
for ck in sys.argv[1:]:
    net, blob = load_network(ck)
    pairs = dev_epe_per_pair(net, "../shared/data/flow-dev/pairs.csv", ["Middlebury", "Yosemite"])
    print(Path(ck).name, blob.get("step"), " | ".join(f"{pid} {epe:.3f}" for pid, _, epe in pairs), flush=True)
