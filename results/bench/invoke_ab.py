"""Invoke time alone of several TFLite files, interleaved in one process (LiteRT, 2 threads).

Usage: python results/bench/invoke_ab.py A.tflite B.tflite ...  (run with other jobs paused)
10 rounds x 30 invokes per model, alternating order, first 2 rounds untimed -> p50/p99 ms per model.
"""
import sys
import time

import numpy as np
from ai_edge_litert.interpreter import Interpreter

interps = {p: Interpreter(model_path=p, num_threads=2) for p in sys.argv[1:]}
for it in interps.values():
    it.allocate_tensors()
rec: dict[str, list[float]] = {p: [] for p in interps}
for rnd in range(10):
    order = list(interps.items()) if rnd % 2 == 0 else list(reversed(interps.items()))
    for p, it in order:
        for _ in range(30):
            t0 = time.perf_counter()
            it.invoke()
            if rnd >= 2:
                rec[p].append((time.perf_counter() - t0) * 1e3)
for p, v in rec.items():
    print(f"{p:45s} invoke p50 {np.percentile(v, 50):.2f} p99 {np.percentile(v, 99):.2f} ms")
