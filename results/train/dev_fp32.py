"""fp32 full-frame dev EPE per dataset of checkpoints, as the trainer evaluates (rounded trunk): python results/train/dev_fp32.py CKPT..."""
import sys
import torch
from efn_pilot.model.train import dev_epe, load_network
torch.set_num_threads(2)
if len(sys.argv) < 2 or sys.argv[1] in ("-h", "--help"):
    sys.exit(__doc__)
for p in sys.argv[1:]:
    net, blob = load_network(p)
    d = dev_epe(net, "../shared/data/flow-dev/pairs.csv", ["FlyingChairs", "Middlebury", "Yosemite"])
    print(p, blob.get("step"), " ".join(f"{k} {v:.3f}" for k, v in d.items()), f"sum {sum(d.values()):.3f}", flush=True)
