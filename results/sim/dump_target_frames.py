"""Save the frame pairs of sim trials in which the target is visible (DIS drives the trials; the thrown object's path
does not depend on the vehicle until it dodges), at most 16 pairs per trial:
python results/sim/dump_target_frames.py SCENARIO SEED[,SEED...] OUT.npz"""
import sys

import numpy as np

import efn_pilot.sim.trials as trials

scen, seeds, out = sys.argv[1], [int(s) for s in sys.argv[2].split(",")], sys.argv[3]
saved = {"img1": [], "img2": [], "gt": [], "mask": [], "seq": [], "seed": []}
per_trial = {"n": 0, "seed": None}
orig = trials.TimedPerception.perceive


def perceive(self, prev, cur):
    r = orig(self, prev, cur)
    m, gt = prev.meta.get("true_mask"), cur.meta.get("gt_flow")
    if m is not None and gt is not None and m.sum() >= 20 and per_trial["n"] < 16:
        for k, v in (("img1", prev.image), ("img2", cur.image), ("gt", gt), ("mask", m), ("seq", prev.seq),
                     ("seed", per_trial["seed"])):
            saved[k].append(v)
        per_trial["n"] += 1
    return r


trials.TimedPerception.perceive = perceive
from efn_pilot.cli import main  # noqa: E402

for s in seeds:
    per_trial.update(n=0, seed=s)
    main(["sim", "--scenario", scen, "--trials", "1", "--seed", str(s), "--backend", "dis", "--width", "240",
          "--height", "176"])
np.savez_compressed(out, **{k: np.array(v) for k, v in saved.items()})
print({k: np.array(v).shape for k, v in saved.items()})
