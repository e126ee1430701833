"""A 640x480 camera through NetworkPerception + free_space: camera-size grid (128x96) vs work grid (120x88).

Usage: python results/bench/camera640_grid.py  (other jobs paused). 8 timed rounds x 40 bikes.mp4 pairs each,
alternating; prints p50/p99 ms of non_infer (perceive + behave - invoke) and its stages per grid rule.
"""
import time, numpy as np, cv2
from efn_pilot.backends import TfliteBackend
from efn_pilot.chunker import ChunkLayout
from efn_pilot.estimator import FlowEstimator, NetworkPerception
from efn_pilot.behaviours import make_behaviour
from efn_pilot.flow import Intrinsics, grid_shape
from efn_pilot.types import Frame, VehicleState
cap = cv2.VideoCapture("../shared/data/video/bikes.mp4")
fr = [cv2.resize(cap.read()[1], (640, 480), interpolation=cv2.INTER_LINEAR) for _ in range(41)]
intr = Intrinsics.from_hfov(640, 480, 90.0)
mk = lambda: NetworkPerception(FlowEstimator(TfliteBackend("models/edgeflownet-int8.tflite", 2), ChunkLayout(2, 2, 0), (352, 480)), intr, grid_width_px=120)
per = {"camera grid": mk(), "work grid": mk()}
per["camera grid"].estimator.working_grid = lambda h, w, g: grid_shape(h, w, g)
beh = {k: make_behaviour("free_space") for k in per}
rec = {k: {"non_infer": [], "resize+chunk": [], "stitch": [], "behave": [], "infer": []} for k in per}
for rnd in range(10):
    for k in (list(per) if rnd % 2 == 0 else list(per)[::-1]):
        for i in range(40):
            f1, f2 = Frame(fr[i], 0.04 * i, i), Frame(fr[i + 1], 0.04 * (i + 1), i + 1)
            t0 = time.perf_counter(); ff = per[k].perceive(f1, f2); t1 = time.perf_counter()
            beh[k].update(ff, VehicleState(), 0.04 * (i + 1)); t2 = time.perf_counter()
            tm = ff.meta["timings_ms"]
            if rnd >= 2:
                r = rec[k]; r["infer"].append(tm["infer"]); r["resize+chunk"].append(tm["chunk"]); r["stitch"].append(tm["stitch"])
                r["behave"].append((t2 - t1) * 1e3); r["non_infer"].append((t2 - t0) * 1e3 - tm["infer"])
for k, r in rec.items():
    print(f"{k:12s} grid {per[k].perceive(Frame(fr[0],0,0), Frame(fr[1],0.04,1)).shape}: " + ", ".join(f"{s} {np.percentile(v,50):.2f}/{np.percentile(v,99):.2f}" for s, v in r.items()))
