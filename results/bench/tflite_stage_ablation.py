# Where LiteRT int8 time goes: the network cut after each stage, random weights, 4x176x240, 2 threads (training paused).
# Run: python results/bench/tflite_stage_ablation.py   (needs tensorflow-cpu and ai-edge-litert)
import time, numpy as np, torch, tensorflow as tf
from efn_pilot.model.network import EdgeFlowNet, ExportWrapper
from efn_pilot.model import tflite_export as te
from ai_edge_litert.interpreter import Interpreter
torch.manual_seed(0)
w = {k: v.detach().numpy() for k, v in ExportWrapper(EdgeFlowNet()).net.state_dict().items()}
L = tf.keras.layers
def build(stop):
    inp = tf.keras.Input(batch_shape=te.SHAPE_NHWC)
    def conv(x, name, relu=False):
        k, b = te._kernel(w, name); s = 2 if name in te._STRIDE2 else 1
        if s == 2: x = L.ZeroPadding2D(k.shape[0] // 2)(x)
        l = L.Conv2D(k.shape[-1], k.shape[0], strides=s, padding="valid" if s == 2 else "same", activation="relu" if relu else None)
        y = l(x); l.set_weights([k, b]); return y
    def res(x, n): return L.ReLU()(L.Add()([x, conv(conv(x, n + ".conv1", True), n + ".conv2")]))
    def up(x, n): return L.ReLU()(L.Lambda(lambda t: tf.nn.depth_to_space(t, 2))(conv(x, n + ".conv")))
    x = conv(inp, "enc1", True); x = conv(x, "enc2", True); x = res(x, "res2")
    x = res(conv(x, "enc3", True), "res3"); x = res(conv(x, "enc4", True), "res4")
    if stop == "enc": return tf.keras.Model(inp, x)
    x = res(up(x, "up3"), "dres3"); t4 = up(x, "up2")
    if stop == "t4": return tf.keras.Model(inp, t4)
    o1 = conv(t4, "head1")
    if stop == "o1": return tf.keras.Model(inp, o1)
    t2 = up(t4, "up1")
    if stop == "t2": return tf.keras.Model(inp, t2)
    bil = lambda: L.UpSampling2D(2, interpolation="bilinear")
    o2 = L.Add()([bil()(o1), conv(t2, "head2")])
    if stop == "o2": return tf.keras.Model(inp, o2)
    t1 = up(t2, "up0")
    if stop == "t1": return tf.keras.Model(inp, t1)
    return tf.keras.Model(inp, L.Add()([bil()(o2), conv(t1, "head3")]))
rng = np.random.default_rng(0)
frames = [rng.uniform(0, 255, (1, 6, 176, 240)).astype(np.float32) for _ in range(8)]
for stop in ["enc", "t4", "o1", "t2", "o2", "t1", "full"]:
    p = te.to_tflite(build(stop), frames, __import__("pathlib").Path(f"/tmp/{stop}.tflite"))
    it = Interpreter(str(p), num_threads=2); it.allocate_tensors()
    d = it.get_input_details()[0]; it.set_tensor(d["index"], rng.integers(0, 255, d["shape"]).astype(d["dtype"]))
    for _ in range(3): it.invoke()
    ts = []
    for _ in range(15):
        t = time.perf_counter(); it.invoke(); ts.append(time.perf_counter() - t)
    print(stop, "p50 ms", round(1000 * float(np.median(ts)), 2), flush=True)
