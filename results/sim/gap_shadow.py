"""Open-loop A/B of two models' flow for the gap detector, on the very same frames.

Closed-loop trials fly different paths with different networks, so their detect frames differ (a network that
aligns early sees slow, low-parallax frames) and per-frame detection rates are not comparable between them.
Here model A flies `efn-pilot sim --scenario gap` as usual; on every frame the same camera frames also go
through a second perception with model B. Two shadow gap behaviours, one fed A's flow and one fed B's, get
the flying vehicle's state and clock, are held in DETECT (their commands are dropped), and their detections
are scored against the simulator's true gap mask: IoU > 0.5 hit, else false; the safe point's offset from
the centre of the true gap's deepest plateau (input px).

Usage: python results/sim/gap_shadow.py MODEL_B.onnx OUT.json --scenario gap --trials 8 --seed 1 \
           --backend tflite --width 240 --height 176 [--set ...]    (after OUT.json: `efn-pilot sim`'s arguments;
           model A is perception.model_path, default the shipped one)
Env SHADOW_B_SET="key=value;key=value" changes B's perception params only (e.g. "backend=onnx;chunks=1x1": B runs
full frame, to separate the network from the chunk seams); B's backend must accept the work size then.
"""
import dataclasses
import json
import os
import sys

import yaml

import cv2
import numpy as np

from efn_pilot.behaviours import gap as G
from efn_pilot.sim import trials

MODEL_B, OUT = sys.argv[1], sys.argv[2]
SIM_ARGS = sys.argv[3:]
shared: dict = {}
score: dict = {"A": [], "B": []}


def _truth_centre(mask: np.ndarray) -> tuple[float, float]:
    dist = cv2.distanceTransform(np.pad(mask, 1).astype(np.uint8), cv2.DIST_L2, 5)[1:-1, 1:-1]
    ys, xs = np.nonzero(dist >= dist.max() - 0.5)
    return float(xs.mean()), float(ys.mean())


_make = trials.make_trial_perception
_perceive = trials.TimedPerception.perceive
_update = G.GapBehaviour.update


def make_perception(backend, cfg):
    a = _make(backend, cfg)
    extra = dict(kv.split("=", 1) for kv in os.environ.get("SHADOW_B_SET", "").split(";") if kv.strip())
    b_params = dataclasses.replace(cfg.perception, model_path=MODEL_B,
                                   **{k.strip(): yaml.safe_load(v) for k, v in extra.items()})
    shared["B"] = _make(backend, cfg.replace(perception=b_params))
    return a


def perceive(self, prev, cur):
    out = _perceive(self, prev, cur)
    shared["flow_A"], shared["flow_B"] = out, shared["B"].perceive(prev, cur)
    shared["truth"] = prev.meta.get("true_mask")
    return out


def update(self, flow, state, now_s):
    cmd = _update(self, flow, state, now_s)
    if getattr(self, "is_shadow", False):
        return cmd
    if shared.get("shadow_owner") is not self:  # a new trial: fresh shadows
        shared["shadow_owner"] = self
        shared["shadows"] = {k: G.GapBehaviour(self.params) for k in ("A", "B")}
        for sh in shared["shadows"].values():
            sh.is_shadow = True
        shared["trial"] = shared.get("trial", -1) + 1
    truth = shared.get("truth")
    for k, sh in shared["shadows"].items():
        if sh.state != G.GapState.DETECT:
            sh._enter(G.GapState.DETECT, now_s)
        sh._start_s = now_s  # never time out
        sh.update(shared[f"flow_{k}"], state, now_s)
        if truth is None or truth.sum() < trials.MIN_MASK_PX or not sh.debug.get("usable"):
            continue
        pred = trials.predicted_mask(sh.debug, truth.shape)
        row = {"trial": shared["trial"], "t": now_s, "kind": "none"}
        if pred is not None and pred.any():
            iou = trials.iou(pred, truth)
            row["kind"] = "hit" if iou > trials.IOU_HIT else "false"
            row["iou"] = iou
            raw = sh.debug.get("raw_safe_point_px")
            if raw is not None:
                tx, ty = _truth_centre(truth)
                row["safe_err_px"] = (raw[0] - tx, raw[1] - ty)
        score[k].append(row)
    return cmd


# the shadow's detection in first-frame px (the tracked safe point is blended and moved to the newest frame)
_detect = G.detect_gap


def detect(cf, flow_px, params, ratio=None, wall=None):
    d = _detect(cf, flow_px, params, ratio, wall)
    shared["last_det"] = d
    return d


_shadow_update = G.GapBehaviour._update


def shadow_update(self, flow, state, now_s):
    shared["last_det"] = None
    cmd = _shadow_update(self, flow, state, now_s)
    d = shared["last_det"]
    self.debug["raw_safe_point_px"] = d.safe_point_px if d is not None else None
    return cmd


trials.make_trial_perception = make_perception
trials.TimedPerception.perceive = perceive
G.GapBehaviour.update = update
G.GapBehaviour._update = shadow_update
G.detect_gap = detect
trials.main(SIM_ARGS)

summary = {}
for k, rows in score.items():
    n = len(rows)
    errs = np.array([r["safe_err_px"] for r in rows if "safe_err_px" in r]).reshape(-1, 2)
    summary[k] = {
        "frames": n, "hit": sum(r["kind"] == "hit" for r in rows) / max(n, 1),
        "false": sum(r["kind"] == "false" for r in rows) / max(n, 1),
        "safe_err_mean_px": errs.mean(0).tolist() if len(errs) else None,
        "safe_err_median_abs_px": float(np.median(np.hypot(errs[:, 0], errs[:, 1]))) if len(errs) else None,
    }
    print(f"{k}: frames {n} hit {summary[k]['hit']:.2f} false {summary[k]['false']:.2f} safe-point error mean "
          f"{summary[k]['safe_err_mean_px']} px, median |e| {summary[k]['safe_err_median_abs_px']}")
json.dump({"model_b": MODEL_B, "b_set": os.environ.get("SHADOW_B_SET", ""), "sim_args": SIM_ARGS, "summary": summary, "frames": score}, open(OUT, "w"), indent=1)
