"""In-process A/B of two TFLite model files through FlowEstimator's hot path (LiteRT 2x2, 480x352, 120x88 grid).

Usage: python results/bench/ab_pooled_output.py OLD.tflite NEW.tflite  (run with other jobs paused)
12 alternating rounds of 50 bikes.mp4 frame pairs per model (the first 2 rounds untimed) -> p50/p99 ms of the
estimator's chunk, infer and stitch stages and of chunk + stitch per frame, as JSON on stdout.
"""
import json
import sys

import cv2
import numpy as np

from efn_pilot.backends import TfliteBackend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator

models = {"old": sys.argv[1], "new": sys.argv[2]}
est = {k: FlowEstimator(TfliteBackend(p, 2), ChunkLayout(2, 2, 0)) for k, p in models.items()}
cap = cv2.VideoCapture("../shared/data/video/bikes.mp4")
frames = [cv2.resize(cap.read()[1], (480, 352), interpolation=cv2.INTER_AREA) for _ in range(51)]
rec = {k: {"chunk": [], "infer": [], "stitch": []} for k in est}
for rnd in range(12):
    for k in (("old", "new") if rnd % 2 == 0 else ("new", "old")):
        for i in range(50):
            est[k].estimate(frames[i], frames[i + 1], out_hw=(88, 120))
            if rnd >= 2:
                for stage, v in est[k].last_timings_ms.items():
                    rec[k][stage].append(v)
out = {}
for k, d in rec.items():
    out[k] = {s: [round(float(np.percentile(v, q)), 3) for q in (50, 99)] for s, v in d.items()}
    both = np.array(d["chunk"]) + np.array(d["stitch"])
    out[k]["chunk+stitch"] = [round(float(np.percentile(both, q)), 3) for q in (50, 99)]
print(json.dumps(out))
