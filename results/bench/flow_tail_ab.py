"""Interleaved A/B of onnxruntime int8 inference time: float flow tail vs all-int8 file, same weights.

Usage: python results/bench/flow_tail_ab.py FLOAT_TAIL.onnx ALL_INT8.onnx [--threads 2] [--rounds 15]
       [--labels A B]   (any two ONNX files: --labels names them in the output, e.g. "prefilter" "shipped")
Each round runs both files once on the same (4,176,240,6) batch (the 2x2 chunks of a 480x352 frame), in
alternating order, so that load on the shared machine hits both alike; prints per-file median and p90 ms.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from efn_pilot.backends import OnnxBackend


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("float_tail")
    ap.add_argument("all_int8")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--labels", nargs=2, default=["float tail", "all int8"])
    a = ap.parse_args()
    batch = np.random.default_rng(3).integers(0, 256, (4, 176, 240, 6), dtype=np.uint8)
    backends = {a.labels[0]: OnnxBackend(a.float_tail, threads=a.threads),
                a.labels[1]: OnnxBackend(a.all_int8, threads=a.threads)}
    times: dict[str, list[float]] = {k: [] for k in backends}
    for b in backends.values():
        b.infer(batch)  # warm-up
    for r in range(a.rounds):
        for name in (list(backends) if r % 2 == 0 else list(backends)[::-1]):
            t0 = time.perf_counter()
            backends[name].infer(batch)
            times[name].append((time.perf_counter() - t0) * 1e3)
    for name, ts in times.items():
        print(f"{name:<12} median {np.median(ts):7.1f} ms  p90 {np.percentile(ts, 90):7.1f} ms  ({a.rounds} runs, "
              f"{a.threads} threads)")
    ratio = np.median(times[a.labels[0]]) / np.median(times[a.labels[1]])
    print(f"{a.labels[0]} / {a.labels[1]}: {ratio:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
