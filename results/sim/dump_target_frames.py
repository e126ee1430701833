"""Save the frame pairs of one sim trial in which the target is visible: python results/sim/dump_target_frames.py SCENARIO SEED OUT.npz (DIS drives the trial)"""
import sys
import numpy as np
import efn_pilot.sim.trials as trials
scen, seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
saved = {"img1": [], "img2": [], "gt": [], "mask": [], "seq": []}
orig = trials.TimedPerception.perceive
def perceive(self, prev, cur):
    r = orig(self, prev, cur)
    m = prev.meta.get("true_mask"); gt = cur.meta.get("gt_flow")
    if m is not None and gt is not None and m.sum() >= 20 and len(saved["seq"]) < 16:
        saved["img1"].append(prev.image); saved["img2"].append(cur.image); saved["gt"].append(gt); saved["mask"].append(m); saved["seq"].append(prev.seq)
    return r
trials.TimedPerception.perceive = perceive
from efn_pilot.cli import main
main(["sim", "--scenario", scen, "--trials", "1", "--seed", str(seed), "--backend", "dis", "--width", "240", "--height", "176"])
np.savez_compressed(out, **{k: np.array(v) for k, v in saved.items()})
print({k: np.array(v).shape for k, v in saved.items()})
