"""fp32 onnxruntime time (1 thread) of the 2x2 chunk batch (4x6x176x240) for two checkpoints, e.g. the paper's
layout against one with context blocks: what the blocks cost before any int8 export is made.

usage: python results/train/context_cost_probe.py CKPT_A CKPT_B   (~1 min; run with nothing else busy if possible)
"""
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import onnxruntime as ort

from efn_pilot.model import export
from efn_pilot.model.train import load_network

d = Path(tempfile.mkdtemp())
x = np.random.default_rng(0).uniform(0, 255, (4, 6, 176, 240)).astype(np.float32)
for i, ck in enumerate(sys.argv[1:]):
    net, blob = load_network(ck)
    net.eval()
    path = export.export_onnx(net, d / f"m{i}.onnx")
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    sess = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])
    name = sess.get_inputs()[0].name
    for _ in range(3):
        sess.run(None, {name: x})
    ms = []
    for _ in range(15):
        t = time.perf_counter()
        sess.run(None, {name: x})
        ms.append(1000 * (time.perf_counter() - t))
    print(f"{ck} (context {tuple(net.spec.context_dilations)}): p50 {np.median(ms):.1f} ms, min {min(ms):.1f} ms")
