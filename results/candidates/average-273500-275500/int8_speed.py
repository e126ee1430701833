"""int8 ONNX and TFLite latency (1 thread each) of the 2x2 chunk batch (4 chunks of 176x240) for model folders,
interleaved over 5 rounds so that machine noise falls on all of them alike: what a layout change costs in int8.

usage (repository root; pause the trainer first): python results/candidates/average-273500-275500/int8_speed.py DIR [DIR...]
each DIR holds edgeflownet-int8.onnx and edgeflownet-int8.tflite (e.g. models and a candidate folder)
"""
import sys, time
import numpy as np, onnxruntime as ort
from ai_edge_litert.interpreter import Interpreter
res = {}
dirs = sys.argv[1:]
sess, interp = {}, {}
for d in dirs:
    o = ort.SessionOptions(); o.intra_op_num_threads = 1; o.inter_op_num_threads = 1
    sess[d] = ort.InferenceSession(f"{d}/edgeflownet-int8.onnx", o, providers=["CPUExecutionProvider"])
    it = Interpreter(model_path=f"{d}/edgeflownet-int8.tflite", num_threads=1); it.allocate_tensors(); interp[d] = it
rng = np.random.default_rng(0)
for rnd in range(5):
    for d in dirs:
        s = sess[d]; i = s.get_inputs()[0]
        shp = [4, 6, 176, 240]
        x = rng.uniform(0, 255, shp).astype(np.float32)
        for _ in range(2): s.run(None, {i.name: x})
        t = []
        for _ in range(6):
            a = time.perf_counter(); s.run(None, {i.name: x}); t.append((time.perf_counter() - a) * 1e3)
        res.setdefault((d, "onnx " + str(shp)), []).extend(t)
        it = interp[d]; det = it.get_input_details()[0]
        xi = rng.integers(-128, 127, det["shape"]).astype(det["dtype"]) if det["dtype"] != np.float32 else rng.uniform(0, 255, det["shape"]).astype(np.float32)
        t = []
        for _ in range(8):
            it.set_tensor(det["index"], xi); a = time.perf_counter(); it.invoke(); t.append((time.perf_counter() - a) * 1e3)
        res.setdefault((d, "tflite " + str(list(det["shape"]))), []).extend(t)
for k, v in res.items():
    print(f"{k[0]:40s} {k[1]:28s} p50 {np.median(v):7.1f} ms  min {min(v):7.1f}  n {len(v)}")
