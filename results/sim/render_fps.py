"""Renderer speed: SimSource.read() (render + exact flow + autopilot/world step) at the default 480x352, one core.

Usage: OMP_NUM_THREADS=1 python results/sim/render_fps.py"""
import time, sys, numpy as np, cv2
cv2.setNumThreads(1)
from efn_pilot.sim.source import SimSource
for scen in ("static", "gap", "dodge"):
    src = SimSource(scen, seed=1, lockstep_wait_s=0.0)
    src.start()
    ts = []
    for i in range(60):
        t = time.perf_counter(); f = src.read(0.1); ts.append(time.perf_counter() - t)
    src.stop()
    ts = np.array(ts[5:]) * 1e3
    print(f"{scen}: {f.image.shape[1]}x{f.image.shape[0]} render+exact flow+step p50 {np.percentile(ts,50):.1f} ms p99 {np.percentile(ts,99):.1f} ms -> {1e3/np.mean(ts):.1f} frames/s")
