"""Collect the gap detector's inputs on every detect frame of some trials, for offline threshold tuning.

Usage: python results/sim/gap_collect.py OUT.pkl --scenario gap --trials 8 --seed 1 --backend tflite \
           --width 240 --height 176 [--set ...]      (the arguments after OUT.pkl are `efn-pilot sim`'s)
Wraps efn_pilot.behaviours.gap.detect_gap and the trial's perception, and pickles one row per detect frame:
(CleanFlow, derotated flow px, averaged ratio map, wall flow, true-gap coverage on the grid in [0, 1]).
Session 3 chose gap.gap_flow_ratio / gap_extent_ratio this way on seeds 1-8 (then evaluated on 101-150).
"""
import pickle
import sys

import cv2
import numpy as np

from efn_pilot.behaviours import gap as G
from efn_pilot.sim import trials

stash: dict = {}
rows: list = []
_perceive = trials.TimedPerception.perceive
_detect = G.detect_gap


def perceive(self, prev, cur):
    out = _perceive(self, prev, cur)
    stash["mask"] = self.last_true_mask
    return out


def detect(cf, flow_px, params, ratio=None, wall=None):
    out = _detect(cf, flow_px, params, ratio, wall)
    mask = stash.get("mask")
    if ratio is not None and mask is not None:
        cover = cv2.resize(mask.astype(np.float32), (ratio.shape[1], ratio.shape[0]), interpolation=cv2.INTER_AREA)
        rows.append((cf, flow_px.copy(), ratio.copy(), wall, cover))
    return out


trials.TimedPerception.perceive = perceive
G.detect_gap = detect
trials.main(sys.argv[2:])
pickle.dump(rows, open(sys.argv[1], "wb"))
print("rows", len(rows))
