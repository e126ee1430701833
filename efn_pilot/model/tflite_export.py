"""Full-integer TFLite export for LiteRT / EdgeTPU: the same network rebuilt in Keras NHWC from numpy weights.

Why a rebuild instead of an ONNX->TF converter: the network is 19 convs, 4 DepthToSpace, 2 bilinear resizes
and adds, so a direct Keras graph is short, exact (verified against the fp32 ONNX) and needs only
tensorflow-cpu at export time (a [train]-time tool, never a runtime dependency). Porting details handled here:
- stride-2 convs: TF "same" pads asymmetrically; torch pads k//2 on both sides -> explicit ZeroPadding2D.
- PixelShuffle is DepthToSpace CRD; TF's depth_to_space is DCR -> the conv's output channels are permuted.
- bilinear x2 with half-pixel centres (UpSampling2D bilinear == torch align_corners=False).
Fixed shape (4,176,240,6) NHWC uint8 in (raw 0-255, scale 1, zero point 0), (4,176,240,4) int8 out, plus a
second int8 output (4,44,60,4): the same tensor box-averaged over 4x4 cells by a depthwise conv of weights 1/16
(the behaviours' 120x88 grid at 480x352 for 2x2 chunks), quantised like the full output
(pin_pooled_quantisation). Why in the graph: on the host that pool was a 676 KB pass right after the invoke
(0.3 ms on the 2-core CPU); XNNPACK runs the depthwise conv on the freshly written tensor for ~0.14 ms
(AVERAGE_POOL_2D cost 0.6 ms there: not delegated), and on an EdgeTPU the host then reads 42 KB. The full output
is unchanged (bit-identical to the model without the pooled output).
EdgeTPU: `edgetpu_compiler -s models/edgeflownet-int8.tflite` (not runnable here; see the model card).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..types import ModelError

SHAPE_NHWC = (4, 176, 240, 6)
POOL_FACTOR = 4  # k of the in-graph pooled output (0 = none): 480x352 -> the behaviours' 120x88 grid
_STRIDE2 = ("enc1", "enc2", "enc3", "enc4")
_UPCONVS = ("up3.conv", "up2.conv", "up1.conv", "head3", "head3_up")  # convs feeding a DepthToSpace


def _tf():
    try:
        import tensorflow as tf
    except ModuleNotFoundError:
        raise ModelError("TFLite export needs tensorflow-cpu at export time: pip install tensorflow-cpu "
                         "(or pass --no-tflite)") from None
    return tf


def _kernel(w: dict[str, np.ndarray], name: str) -> tuple[np.ndarray, np.ndarray]:
    """torch (O,I,kh,kw) conv weight -> TF (kh,kw,I,O) kernel and bias; DCR channel order for upconvs."""
    k = w[f"{name}.weight"].transpose(2, 3, 1, 0)
    b = w[f"{name}.bias"]
    if name in _UPCONVS:
        c = k.shape[-1] // 4
        perm = [ch * 4 + r for r in range(4) for ch in range(c)]  # torch o = c*4 + r  ->  TF o = r*C + c
        k, b = k[..., perm], b[perm]
    return np.ascontiguousarray(k), np.ascontiguousarray(b)


def build_keras(w: dict[str, np.ndarray], shape_nhwc: tuple[int, int, int, int] = SHAPE_NHWC,
                pool_factor: int = POOL_FACTOR):
    """Keras model (B,H,W,6) float 0-255 -> (B,H,W,4) px mirroring ExportWrapper.forward; with pool_factor k > 1
    also -> (B,H/k,W/k,4), the k x k box average of that output (a second model output)."""
    tf = _tf()
    keras = tf.keras
    L = keras.layers
    convs: list[tuple[object, str]] = []

    def conv(x, name: str, relu: bool = False):
        k, _ = _kernel(w, name)
        stride = 2 if name in _STRIDE2 else 1
        if stride == 2:
            x = L.ZeroPadding2D(k.shape[0] // 2)(x)
        layer = L.Conv2D(k.shape[-1], k.shape[0], strides=stride, padding="valid" if stride == 2 else "same",
                         activation="relu" if relu else None, name=name.replace(".", "_"))
        convs.append((layer, name))
        return layer(x)

    def res(x, name: str):
        y = conv(conv(x, f"{name}.conv1", relu=True), f"{name}.conv2")
        return L.ReLU()(L.Add()([x, y]))

    def up(x, name: str):
        y = conv(x, f"{name}.conv")
        return L.ReLU()(L.Lambda(lambda t: tf.nn.depth_to_space(t, 2))(y))

    def prefilter(x):
        """network.Prefilter: edge-replicated borders as slices + concatenation (EdgeTPU ops), then the fixed
        Gaussian as a 1xk and a kx1 depthwise conv."""
        g = w["prefilter.taps"]  # (k,)
        r, ch = (g.size - 1) // 2, x.shape[-1]

        def edge(t, axis: int):
            first, last = (t[:, :, :1], t[:, :, -1:]) if axis == 2 else (t[:, :1], t[:, -1:])
            return tf.concat([first] * r + [t] + [last] * r, axis)

        x = L.Lambda(lambda t: edge(edge(t, 2), 1), name="prefilter_pad")(x)
        for name, shape in (("prefilter_x", (1, g.size)), ("prefilter_y", (g.size, 1))):
            layer = L.DepthwiseConv2D(shape, padding="valid", use_bias=False, name=name)
            x = layer(x)
            layer.set_weights([np.ascontiguousarray(np.broadcast_to(g.reshape(*shape, 1, 1), (*shape, ch, 1)))])
        return x

    inp = keras.Input(batch_shape=shape_nhwc, name="frames")
    x = conv(prefilter(inp) if "prefilter.taps" in w else inp, "enc1", relu=True)
    x = conv(x, "enc2", relu=True)
    x = res(x, "res2")
    x = res(conv(x, "enc3", relu=True), "res3")
    x = res(conv(x, "enc4", relu=True), "res4")
    x = res(up(x, "up3"), "dres3")
    t4 = up(x, "up2")
    out1 = conv(t4, "head1")
    t2 = up(t4, "up1")
    bil = lambda: L.UpSampling2D(2, interpolation="bilinear")  # noqa: E731
    out2 = L.Add()([bil()(out1), conv(t2, "head2")])
    fine = L.Add()([conv(out2, "head3_up"), conv(t2, "head3")])  # sub-pixel scale 3 at 1/2 res
    out = L.Lambda(lambda t: tf.nn.depth_to_space(t, 2), name="flow_unc")(fine)
    pool = None
    if pool_factor > 1:
        if shape_nhwc[1] % pool_factor or shape_nhwc[2] % pool_factor:
            raise ModelError(f"pool factor {pool_factor} does not divide the model's {shape_nhwc[1]}x{shape_nhwc[2]}")
        pool = L.DepthwiseConv2D(pool_factor, strides=pool_factor, use_bias=False, name=f"flow_unc_pool{pool_factor}")
    model = keras.Model(inp, [out, pool(out)] if pool is not None else out)
    for layer, name in convs:
        layer.set_weights(list(_kernel(w, name)))
    if pool is not None:
        pool.set_weights([np.full((pool_factor, pool_factor, 4, 1), 1.0 / pool_factor**2, np.float32)])
    return model


def _representative(frames_nchw: list[np.ndarray], batch: int):
    """Generator of [(batch,H,W,6) float32] for the converter; the first holds exact 0 and 255 pixels."""
    stacks = [f[0].transpose(1, 2, 0) for f in frames_nchw]
    stacks[0] = stacks[0].copy()
    stacks[0][0, 0, :], stacks[0][0, 1, :] = 0.0, 255.0  # pins the uint8 input to scale 1, zero point 0

    def gen():
        for i in range(0, len(stacks) - batch + 1, batch):
            yield [np.stack(stacks[i : i + batch]).astype(np.float32)]

    return gen


def to_tflite(model, frames_nchw: list[np.ndarray], path: Path, batch: int = SHAPE_NHWC[0]) -> Path:
    """Full-integer conversion (int8 weights and activations, uint8 input, int8 output) -> path."""
    tf = _tf()
    if len(frames_nchw) < batch:
        raise ModelError(f"TFLite calibration needs >= {batch} frames, got {len(frames_nchw)}")
    conv = tf.lite.TFLiteConverter.from_keras_model(model)
    conv.optimizations = [tf.lite.Optimize.DEFAULT]
    conv.representative_dataset = _representative(frames_nchw, batch)
    conv.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    conv.inference_input_type = tf.uint8
    conv.inference_output_type = tf.int8
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(pin_pooled_quantisation(conv.convert()))
    return path


def pin_pooled_quantisation(model: bytes) -> bytes:
    """The flatbuffer with the pooled output quantised exactly like the full output (same scale, zero point).

    Why: the converter calibrates each tensor's range on the representative data, and a 4x4 mean has a narrower
    range than the pixels it averages (the shipped model: [-29.7, 41.0] px pooled vs [-32.3, 46.2] px full), so
    a large flow that the full output holds would clip in the pooled one. With the full output's parameters the
    pooled cell is the mean rounded to the full output's step, what the host pool of the full output gives. The
    depthwise conv's requantisation multiplier is derived from the tensors' parameters when the interpreter is
    prepared, so editing them is all it takes. A model without a second output is returned unchanged."""
    import flatbuffers  # both ship with tensorflow, which to_tflite has already required
    from tensorflow.lite.python import schema_py_generated as schema
    m = schema.ModelT.InitFromObj(schema.Model.GetRootAsModel(model, 0))
    sub = m.subgraphs[0]
    outs = [sub.tensors[i] for i in sub.outputs]
    if len(outs) != 2:
        return model
    full, pooled = sorted(outs, key=lambda t: -int(np.prod(t.shape)))
    pooled.quantization.scale = list(full.quantization.scale)
    pooled.quantization.zeroPoint = list(full.quantization.zeroPoint)
    builder = flatbuffers.Builder(len(model) + 1024)
    builder.Finish(m.Pack(builder), file_identifier=b"TFL3")
    return bytes(builder.Output())


def output_clip_px(path: Path) -> float:
    """The largest flow component (px) the TFLite file's full-resolution int8 output can hold (beyond it: clipped).

    Its range comes from the representative dataset (min/max): about +-34 px for the step-47500 file."""
    try:
        from ai_edge_litert.interpreter import Interpreter
    except ModuleNotFoundError:
        Interpreter = _tf().lite.Interpreter
    it = Interpreter(model_path=str(path))
    out = max(it.get_output_details(), key=lambda d: int(np.prod(d["shape"])))
    scale, zero = out["quantization"]
    if not scale:
        raise ModelError(f"{path}: the output is not quantised")
    info = np.iinfo(out["dtype"])
    return float(min((zero - info.min) * scale, (info.max - zero) * scale))


def run_tflite(path: Path, batch_nhwc_u8: np.ndarray, threads: int = 2, pooled: bool = False):
    """(4,176,240,6) u8 -> (4,176,240,4) float32 through the TFLite interpreter, dequantised with its params;
    pooled=True -> (full, in-graph pooled output or None)."""
    try:
        from ai_edge_litert.interpreter import Interpreter
    except ModuleNotFoundError:
        Interpreter = _tf().lite.Interpreter
    it = Interpreter(model_path=str(path), num_threads=threads)
    it.allocate_tensors()
    inp = it.get_input_details()[0]
    outs = sorted(it.get_output_details(), key=lambda d: -int(np.prod(d["shape"])))  # full-resolution first
    s_in, z_in = inp["quantization"]
    x = batch_nhwc_u8.astype(np.float32)
    if s_in:
        x = np.round(x / s_in + z_in)
    it.set_tensor(inp["index"], np.clip(x, np.iinfo(inp["dtype"]).min, np.iinfo(inp["dtype"]).max).astype(inp["dtype"]))
    it.invoke()

    def real(d: dict) -> np.ndarray:
        y = it.get_tensor(d["index"])
        s_out, z_out = d["quantization"]
        return (y.astype(np.float32) - z_out) * s_out if s_out else y.astype(np.float32)

    full = real(outs[0])
    if not pooled:
        return full
    return full, (real(outs[1]) if len(outs) > 1 else None)


def convert_tflite(weights: dict[str, np.ndarray], path: Path, calib_frames: int = 64, seed: int = 7,
                   fp32_onnx: Path | None = None) -> dict:
    """Build, check the float Keras graph against the fp32 ONNX, convert to full-int8, score it; report dict."""
    from .quantize import calibration_frames, generator_pairs

    model = build_keras(weights)
    frames = calibration_frames(max(calib_frames, SHAPE_NHWC[0]), seed, SHAPE_NHWC[1:3])
    pairs = generator_pairs(SHAPE_NHWC[0], seed + 1, SHAPE_NHWC[1:3])
    x_u8 = np.stack([np.concatenate([p.img1, p.img2], 2) for p in pairs])
    report: dict = {"shape_in": list(SHAPE_NHWC)}
    if fp32_onnx is not None:
        from .export import ort_session, run_onnx

        ref = run_onnx(ort_session(fp32_onnx), x_u8.transpose(0, 3, 1, 2).astype(np.float32)).transpose(0, 2, 3, 1)
        keras_out = model(x_u8.astype(np.float32))
        keras_full = np.asarray(keras_out[0] if isinstance(keras_out, (list, tuple)) else keras_out)
        report["keras_vs_onnx_max_abs_px"] = float(np.abs(keras_full - ref).max())
    to_tflite(model, frames, path)
    y, y_pool = run_tflite(path, x_u8, pooled=True)
    gt = np.stack([p.flow for p in pairs])
    report["epe_int8"] = float(np.linalg.norm(y[..., :2] - gt, axis=-1).mean())
    if y_pool is not None:  # the in-graph pool against the host box average of the int8 full output
        k = SHAPE_NHWC[1] // y_pool.shape[1]
        b, h, w_, c = y.shape
        host = y.reshape(b, h // k, k, w_ // k, k, c).mean(axis=(2, 4))
        report["pool_factor"] = int(k)
        report["pooled_vs_host_pool_max_abs_px"] = float(np.abs(y_pool - host).max())
    if fp32_onnx is not None:
        report["epe_fp32"] = float(np.linalg.norm(ref[..., :2] - gt, axis=-1).mean())
        report["int8_vs_fp32_px"] = float(np.linalg.norm(y[..., :2] - ref[..., :2], axis=-1).mean())
    report["flow_clip_px"] = output_clip_px(path)
    report["size_bytes"] = path.stat().st_size
    return report
