"""Per-tensor TFLite int8 error on dev Middlebury and FlyingChairs at 480x352 in 2x2 chunks: each conv output of the
int8 file (dequantised, experimental_preserve_all_tensors) against the float Keras graph built from the same weights.

Why: the TFLite files lost more on dev Middlebury than onnxruntime's int8 (2x2 at 480x352: 1.96-2.01 vs 1.77-1.81 px
from step 139000 on); this says which tensors carry it. Columns: relative RMS error, absolute RMS error, the float
tensor's largest value on these frames, the largest value the int8 tensor can hold (its calibrated range).
Session 21 outputs: s21-tflite-tensors-step117000-minmax.txt, s21-tflite-tensors-average-minmax.txt.
usage: python results/eval/tflite_tensor_error.py CKPT TFLITE"""
import sys, numpy as np, cv2
from efn_pilot.model.export import load_for_export, weights_nhwc
from efn_pilot.model.tflite_export import build_keras
from efn_pilot.model.datasets import pairs_csv
from ai_edge_litert.interpreter import Interpreter
ckpt, tfl = sys.argv[1], sys.argv[2]
from pathlib import Path; net, _, _ = load_for_export(Path(ckpt), 64, 7, True)
model = build_keras(weights_nhwc(net), pool_factor=0)
import tensorflow as tf
names = [l.name for l in model.layers if isinstance(l, tf.keras.layers.Conv2D) and not l.name.startswith("prefilter")]
probe = tf.keras.Model(model.input, [model.get_layer(n).output for n in names] + [model.output])
ds = {d.name: d for d in pairs_csv("../shared/data/flow-dev/pairs.csv")}
it = Interpreter(model_path=tfl, experimental_preserve_all_tensors=True); it.allocate_tensors()
inp = it.get_input_details()[0]
det = {d["name"]: d for d in it.get_tensor_details()}
acc = {}
for dname in ("Middlebury", "FlyingChairs"):
    for i in range(len(ds[dname])):
        p = ds[dname][i]
        a, b = (cv2.resize(im, (480, 352), interpolation=cv2.INTER_AREA) for im in (p.img1, p.img2))
        x = np.stack([np.concatenate([a[r*176:(r+1)*176, c*240:(c+1)*240], b[r*176:(r+1)*176, c*240:(c+1)*240]], 2) for r in range(2) for c in range(2)])
        ref = [np.asarray(t) for t in probe(x.astype(np.float32))]
        it.set_tensor(inp["index"], x.astype(inp["dtype"])); it.invoke()
        for n, r in zip(names + ["output"], ref):
            if n == "output":
                d = max(it.get_output_details(), key=lambda d: int(np.prod(d["shape"])))
            else:
                cands = [d for k, d in det.items() if f"/{n}/" in k.split(";")[0] and tuple(d["shape"]) == r.shape]
                if not cands: continue
                d = cands[0]
            q = it.get_tensor(d["index"]).astype(np.float32); s, z = d["quantization"]
            v = (q - z) * s
            acc.setdefault((dname, n), []).append((np.sqrt(np.mean((v - r) ** 2)), np.sqrt(np.mean(r ** 2)), r.max(), (127 - z) * s if d["dtype"] == np.int8 else (255 - z) * s))
for (dname, n), v in acc.items():
    v = np.array(v); print(f"{dname:12s} {n:12s} rel rmse {v[:,0].mean()/v[:,1].mean():.4f}  abs {v[:,0].mean():.4f}  ref max {v[:,2].max():7.2f}  q max {v[0,3]:7.2f}")
