"""Score gap threshold pairs on frames collected by gap_collect.py: share of detect frames whose detection
overlaps the true gap (IoU > 0.5, "hit"), finds another region ("false") or nothing, overall and per trial.

Usage: python results/sim/gap_thresholds.py ROWS.pkl [core,extent ...]   e.g. 0.75,0.85 0.8,0.85 0.8,0.87
"""
import dataclasses
import pickle
import sys

from efn_pilot.behaviours import gap as G

rows = pickle.load(open(sys.argv[1], "rb"))
pairs = [tuple(float(v) for v in a.split(",")) for a in sys.argv[2:]] or [(0.75, 0.85), (0.8, 0.85), (0.8, 0.87)]
trial, t, last = [], -1, float("inf")
for r in rows:  # a new trial starts where the timestamps go back
    if r[0].timestamp_s < last:
        t += 1
    last = r[0].timestamp_s
    trial.append(t)
for core, ext in pairs:
    p = dataclasses.replace(G.GapParams(), gap_flow_ratio=core, gap_extent_ratio=ext)
    res: dict = {}
    for (cf, flow, ratio, wall, cover), ti in zip(rows, trial):
        d = G.detect_gap(cf, flow, p, ratio, wall)
        truth = cover > 0.5
        kind = "none" if d is None else (
            "hit" if (d.mask & truth).sum() / max((d.mask | truth).sum(), 1) > 0.5 else "false")
        res.setdefault(ti, []).append(kind)
    every = sum(res.values(), [])
    per = " ".join(f"{ti}:{v.count('hit')}/{v.count('false')}/{len(v)}" for ti, v in res.items())
    print(f"core {core} ext {ext}: hit {every.count('hit') / len(every):.2f} false {every.count('false') / len(every):.2f}"
          f" | per trial hit/false/frames {per}")
