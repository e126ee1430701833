"""A/B of the per-frame non-inference work: a base checkout vs this one, same process, interleaved rounds.

Usage: python results/bench/ab_non_inference.py BASE_CHECKOUT MODEL_DIR tflite|onnx
(BASE_CHECKOUT e.g. from `git worktree add <dir> e978786`; MODEL_DIR holds edgeflownet-int8.{tflite,onnx}).
Non-inference = estimate() total minus the interpreter's invoke() time (measured by wrapping invoke)."""
import importlib, sys, time, json
import numpy as np, cv2

def load(root):
    for m in [k for k in sys.modules if k == "efn_pilot" or k.startswith("efn_pilot.")]:
        del sys.modules[m]
    sys.path.insert(0, root)
    b = importlib.import_module("efn_pilot.backends"); c = importlib.import_module("efn_pilot.chunker")
    e = importlib.import_module("efn_pilot.estimator")
    sys.path.pop(0)
    return b, c, e

ests = {}
from pathlib import Path
BASE, MODELS, KIND = sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "tflite"
HEAD = str(Path(__file__).resolve().parents[2])
VIDEO = Path(HEAD).parent / "shared" / "data" / "video" / "bikes.mp4"
for name, root in (("base", BASE), ("head", HEAD)):
    b, c, e = load(root)
    kind = KIND
    be = (b.TfliteBackend(MODELS / "edgeflownet-int8.tflite", 2) if kind == "tflite"
          else b.OnnxBackend(MODELS / "edgeflownet-int8.onnx", 2))
    assert sys.modules["efn_pilot.estimator"].__file__.startswith(root), sys.modules["efn_pilot.estimator"].__file__
    box = {"t": 0.0}
    if kind == "tflite":
        inv = be._interp.invoke
        def timed(inv=inv, box=box):
            t0 = time.perf_counter(); inv(); box["t"] = time.perf_counter() - t0
        be._interp.invoke = timed
    else:
        run = be._session.run
        class S:  # wrap session.run
            def __init__(s, sess): s.sess = sess
            def run(s, *a, **k):
                t0 = time.perf_counter(); out = s.sess.run(*a, **k); box["t"] = time.perf_counter() - t0; return out
        be._session = S(be._session)
    ests[name] = (e.FlowEstimator(be, c.ChunkLayout(2, 2, 0), (352, 480)), box)
cap = cv2.VideoCapture(str(VIDEO)); fr = [cap.read()[1] for _ in range(6)]
res = {k: {"total": [], "non_infer": [], "chunk": [], "stitch": []} for k in ests}
for rnd in range(6):
    for name, (est, box) in ests.items():
        for i in range(15):
            t0 = time.perf_counter(); est.estimate(fr[i % 5], fr[i % 5 + 1]); tot = (time.perf_counter() - t0) * 1e3
            if i < 2: continue
            res[name]["total"].append(tot); res[name]["non_infer"].append(tot - box["t"] * 1e3)
            res[name]["chunk"].append(est.last_timings_ms["chunk"]); res[name]["stitch"].append(est.last_timings_ms["stitch"])
out = {n: {k: {"p50": round(float(np.percentile(v, 50)), 3), "p99": round(float(np.percentile(v, 99)), 3)} for k, v in r.items()} for n, r in res.items()}
print(json.dumps({"backend": KIND, "input": "bikes.mp4 640x272 -> work 480x352, 2x2", "n_per_side": len(res["base"]["total"]), **out}, indent=1))
