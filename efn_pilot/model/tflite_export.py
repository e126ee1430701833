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
Activation ranges: percentile-99.9999 on the trunk and decoder tensors (the flow tensors and the input keep the
converter's min/max) when held-out EPE prefers it to plain min/max (convert_tflite, percentile_ranges).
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
# Keras layers (build_keras names) whose outputs carry the flow itself or its increments (px), and the outputs:
# percentile calibration leaves their min/max ranges alone (a cut range clips fast motion)
FLOW_LAYERS = ("head1", "flow1_up", "head2", "flow2_add", "head3_up", "head3", "flow3_add", "flow_unc",
               f"flow_unc_pool{POOL_FACTOR}")
PINNED_PREFIXES = ("frames", "serving_default", "prefilter", "enc1_pad", "tfl.")  # the 0-255 input and its copies
# tried in this order by convert_tflite, kept by held-out EPE (the first one alone without an fp32 reference)
TFLITE_CALIBRATIONS = ("percentile-99.9999", "minmax")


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


def context_dilations(w: dict[str, np.ndarray]) -> list[int]:
    """The dilations of the network's context blocks (weights_nhwc records them as context.I.dilation)."""
    n = sum(1 for k in w if k.startswith("context.") and k.endswith(".conv.weight"))
    return [int(w[f"context.{i}.dilation"]) for i in range(n)]


def build_keras(w: dict[str, np.ndarray], shape_nhwc: tuple[int, int, int, int] = SHAPE_NHWC,
                pool_factor: int = POOL_FACTOR):
    """Keras model (B,H,W,6) float 0-255 -> (B,H,W,4) px mirroring ExportWrapper.forward; with pool_factor k > 1
    also -> (B,H/k,W/k,4), the k x k box average of that output (a second model output)."""
    tf = _tf()
    keras = tf.keras
    L = keras.layers
    convs: list[tuple[object, str]] = []

    def conv(x, name: str, relu: bool = False, dilation: int = 1):
        k, _ = _kernel(w, name)
        stride = 2 if name in _STRIDE2 else 1
        if stride == 2:
            x = L.ZeroPadding2D(k.shape[0] // 2, name=f"{name}_pad")(x)
        # stride 1 "same" pads (k-1)*dilation/2 on each side for odd k: torch's padding=dilation for 3x3
        layer = L.Conv2D(k.shape[-1], k.shape[0], strides=stride, padding="valid" if stride == 2 else "same",
                         dilation_rate=dilation, activation="relu" if relu else None, name=name.replace(".", "_"))
        convs.append((layer, name))
        return layer(x)

    def res(x, name: str):
        y = conv(conv(x, f"{name}.conv1", relu=True), f"{name}.conv2")
        return L.ReLU(name=f"{name}_relu")(L.Add(name=f"{name}_add")([x, y]))

    def up(x, name: str):
        y = conv(x, f"{name}.conv")
        d2s = L.Lambda(lambda t: tf.nn.depth_to_space(t, 2), name=f"{name}_d2s")
        return L.ReLU(name=f"{name}_relu")(d2s(y))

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
    x = s2 = res(x, "res2")
    x = s3 = res(conv(x, "enc3", relu=True), "res3")
    x = res(conv(x, "enc4", relu=True), "res4")
    for i, d in enumerate(context_dilations(w)):  # network.ContextBlock: relu(x + mix(relu(dilated conv(x))))
        y = conv(conv(x, f"context.{i}.conv", relu=True, dilation=d), f"context.{i}.mix")
        x = L.ReLU(name=f"context_{i}_relu")(L.Add(name=f"context_{i}_add")([x, y]))
    skips = "skip3.weight" in w  # network.decoder_skips: relu(decoder + 1x1 conv(encoder feature))
    x = up(x, "up3")
    if skips:
        x = L.ReLU(name="skip3_relu")(L.Add(name="skip3_add")([x, conv(s3, "skip3")]))
    x = res(x, "dres3")
    t4 = up(x, "up2")
    if skips:
        t4 = L.ReLU(name="skip2_relu")(L.Add(name="skip2_add")([t4, conv(s2, "skip2")]))
    out1 = conv(t4, "head1")
    t2 = up(t4, "up1")
    up1 = L.UpSampling2D(2, interpolation="bilinear", name="flow1_up")
    out2 = L.Add(name="flow2_add")([up1(out1), conv(t2, "head2")])
    fine = L.Add(name="flow3_add")([conv(out2, "head3_up"), conv(t2, "head3")])  # sub-pixel scale 3 at 1/2 res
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


def to_tflite(model, frames_nchw: list[np.ndarray], path: Path, batch: int = SHAPE_NHWC[0],
              calibration: str = "minmax") -> Path:
    """Full-integer conversion (int8 weights and activations, uint8 input, int8 output) -> path.

    calibration: "minmax" (the converter's own ranges: min/max over the representative data) or "percentile-P"
    (the feature tensors' ranges cut to their P-th percentiles, percentile_ranges; the flow tensors keep min/max)."""
    tf = _tf()
    kind, pct = parse_calibration(calibration)
    if len(frames_nchw) < batch:
        raise ModelError(f"TFLite calibration needs >= {batch} frames, got {len(frames_nchw)}")
    conv = tf.lite.TFLiteConverter.from_keras_model(model)
    conv.optimizations = [tf.lite.Optimize.DEFAULT]
    conv.representative_dataset = _representative(frames_nchw, batch)
    conv.target_spec.supported_ops = [tf.lite.OpsSet.TFLITE_BUILTINS_INT8]
    conv.inference_input_type = tf.uint8
    conv.inference_output_type = tf.int8
    if kind == "minmax":
        flat = conv.convert()
    else:
        from tensorflow.lite.python.convert import mlir_quantize

        conv._experimental_calibrate_only = True  # float model + per-tensor min/max statistics, quantised below
        calibrated = percentile_ranges(conv.convert(), _representative(frames_nchw, batch), pct)
        # what TFLiteConverter does after its own calibration (experimental_new_quantizer, int8 activations)
        flat = mlir_quantize(calibrated, False, input_data_type=tf.uint8, output_data_type=tf.int8)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(pin_pooled_quantisation(flat))
    return path


def parse_calibration(name: str) -> tuple[str, float | None]:
    """'minmax' | 'percentile-P' (90 <= P < 100) -> (kind, P or None); ModelError naming the choices otherwise.

    The ONNX method names' parser (quantize.parse_method), less entropy and the bare 'percentile' default."""
    from .quantize import parse_method

    try:
        kind, pct = parse_method(name)
    except ModelError:
        kind, pct = "", None
    if kind == "minmax" or (kind == "percentile" and "-" in name):
        return kind, pct
    raise ModelError(f"TFLite calibration {name!r}: allowed minmax, percentile-P with 90 <= P < 100")


def _is_feature_tensor(name: str) -> bool:
    """A trunk/decoder activation whose range percentile calibration may cut (not input, prefilter or flow)."""
    layers = [part.split("/")[1] for part in name.split(";") if part.count("/") >= 2]
    return bool(layers) and not any(l in FLOW_LAYERS or l.startswith(PINNED_PREFIXES) for l in layers)


def percentile_ranges(calibrated: bytes, batches, pct: float) -> bytes:
    """The calibrated float flatbuffer with every feature tensor's min/max replaced by its (100-P)-th / P-th
    percentile over the representative batches (lo <= 0 <= hi kept).

    Why: min/max over 64 calibration frames is set by a few extreme activations, and the decoder's ranges came out
    2-2.5x wider than their 99.9999th percentiles (the average of steps 173000-177500: dres3 conv2 [-13.2, 9.7] vs
    [-5.7, 3.1]). Low-contrast real frames with small motion use a small part of those ranges: on dev Middlebury
    the int8 decoder tensors were 25-31% off in RMS (results/eval/tflite_tensor_error.py). With percentile-99.9999
    ranges (efn-pilot eval, TFLite 2x2 at 480x352, those weights): dev FlyingChairs / Middlebury / Yosemite 3.700 /
    1.997 / 0.575 -> 3.664 / 1.825 / 0.540 px. The flow tensors keep min/max: cutting them would clip fast motion
    (flow_clip_px), as the ONNX int8 history found for percentile calibration (quantize.py)."""
    from tensorflow.lite.python import schema_py_generated as schema
    import flatbuffers

    m = schema.ModelT.InitFromObj(schema.Model.GetRootAsModel(calibrated, 0))
    sub = m.subgraphs[0]
    targets = {}
    for i, t in enumerate(sub.tensors):
        q, name = t.quantization, t.name.decode() if isinstance(t.name, bytes) else str(t.name)
        if q is not None and q.min is not None and len(q.min) == 1 and _is_feature_tensor(name):
            targets[i] = name
    it = _interpreter(calibrated, preserve=True)
    inp = it.get_input_details()[0]
    tails: dict[int, tuple[list[np.ndarray], list[np.ndarray]]] = {i: ([], []) for i in targets}
    counts = dict.fromkeys(targets, 0)
    for batch in batches():
        it.set_tensor(inp["index"], batch[0])
        it.invoke()
        for i in targets:
            v = it.get_tensor(i).ravel()
            counts[i] += v.size
            k = min(v.size, max(1, int(np.ceil(v.size * (100.0 - pct) / 100.0)) * 2))  # >= this batch's share
            tails[i][0].append(np.partition(v, k - 1)[:k])
            tails[i][1].append(np.partition(v, v.size - k)[-k:])
    for i in targets:
        k = max(1, int(np.ceil(counts[i] * (100.0 - pct) / 100.0)))
        lo, hi = np.sort(np.concatenate(tails[i][0]))[k - 1], np.sort(np.concatenate(tails[i][1]))[-k]
        q = sub.tensors[i].quantization
        q.min = np.array([min(float(lo), 0.0)], np.float32)
        q.max = np.array([max(float(hi), 0.0)], np.float32)
    builder = flatbuffers.Builder(len(calibrated) + 1024)
    builder.Finish(m.Pack(builder), file_identifier=b"TFL3")
    return bytes(builder.Output())


def _interpreter(model: Path | bytes, threads: int = 2, preserve: bool = False):
    """A LiteRT interpreter (tensorflow's where ai-edge-litert is absent) on a file or flatbuffer, allocated."""
    try:
        from ai_edge_litert.interpreter import Interpreter
    except ModuleNotFoundError:
        Interpreter = _tf().lite.Interpreter
    import warnings

    src = {"model_content": model} if isinstance(model, bytes) else {"model_path": str(model)}
    with warnings.catch_warnings():  # preserve=True warns that it is for debugging: reading tensors is the point
        warnings.simplefilter("ignore", UserWarning)
        it = Interpreter(**src, num_threads=threads, experimental_preserve_all_tensors=preserve)
    it.allocate_tensors()
    return it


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
    it = _interpreter(path)
    out = max(it.get_output_details(), key=lambda d: int(np.prod(d["shape"])))
    scale, zero = out["quantization"]
    if not scale:
        raise ModelError(f"{path}: the output is not quantised")
    info = np.iinfo(out["dtype"])
    return float(min((zero - info.min) * scale, (info.max - zero) * scale))


def run_tflite(path: Path, batch_nhwc_u8: np.ndarray, threads: int = 2, pooled: bool = False, interpreter=None):
    """(4,176,240,6) u8 -> (4,176,240,4) float32 through the TFLite interpreter, dequantised with its params;
    pooled=True -> (full, in-graph pooled output or None); interpreter: one already made for path (reused)."""
    it = interpreter if interpreter is not None else _interpreter(path, threads)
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


def score_tflite(path: Path, fp32_onnx: Path, pairs: list, parallax: list, videos: list[np.ndarray]) -> dict:
    """Held-out EPE (px) of the TFLite file and of the fp32 ONNX on generator pairs and rendered parallax pairs,
    and their mean flow difference on real video pairs (no ground truth needed); the ONNX scorer's keys."""
    from .export import ort_session, run_onnx
    from .quantize import _epe

    s32 = ort_session(fp32_onnx)
    it = _interpreter(path)

    def both(stacks: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
        """(fp32 (H,W,4), int8 (H,W,4)) per (176,240,6) u8 pair, in batches of the file's fixed 4."""
        out = []
        for i in range(0, len(stacks), SHAPE_NHWC[0]):
            chunk = stacks[i:i + SHAPE_NHWC[0]]
            x = np.stack(chunk + [chunk[-1]] * (SHAPE_NHWC[0] - len(chunk)))
            y8 = run_tflite(path, x, interpreter=it)
            y32 = run_onnx(s32, x.transpose(0, 3, 1, 2).astype(np.float32)).transpose(0, 2, 3, 1)
            out += [(y32[j], y8[j]) for j in range(len(chunk))]
        return out

    def epe(y: np.ndarray, gt: np.ndarray, valid: np.ndarray | None = None) -> float:
        return _epe(y.transpose(2, 0, 1)[None], gt, valid)

    gen = both([np.concatenate([p.img1, p.img2], 2) for p in pairs])
    rep = {"epe_fp32": float(np.mean([epe(a, p.flow) for (a, _), p in zip(gen, pairs)])),
           "epe_int8": float(np.mean([epe(b, p.flow) for (_, b), p in zip(gen, pairs)])),
           "int8_vs_fp32_px": float(np.mean([np.linalg.norm(b[..., :2] - a[..., :2], axis=-1).mean() for a, b in gen]))}
    if parallax:
        par = both([np.concatenate([p.img1, p.img2], 2) for p in parallax])
        rep["parallax_epe_fp32"] = float(np.mean([epe(a, p.flow, p.valid) for (a, _), p in zip(par, parallax)]))
        rep["parallax_epe_int8"] = float(np.mean([epe(b, p.flow, p.valid) for (_, b), p in zip(par, parallax)]))
    if videos:
        rep["video_int8_vs_fp32_px"] = float(np.mean([np.linalg.norm(b[..., :2] - a[..., :2], axis=-1).mean()
                                                      for a, b in both(videos)]))
    return rep


def convert_tflite(weights: dict[str, np.ndarray], path: Path, calib_frames: int = 64, seed: int = 7,
                   fp32_onnx: Path | None = None, calibrations: tuple[str, ...] = TFLITE_CALIBRATIONS,
                   eval_pairs: int = 8) -> dict:
    """Build, check the float Keras graph against the fp32 ONNX, convert to full-int8, score it; report dict.

    With an fp32 ONNX and several calibrations, each is converted and scored on held-out pairs (score_tflite) and
    the one kept is chosen as the ONNX int8 method is (quantize.quantize_best): the smallest worst int8/fp32 EPE
    ratio over the generator and parallax pairs, ties within 0.01 by the int8-vs-fp32 difference on real video
    pairs. Without an fp32 reference the first calibration is used."""
    import shutil
    import tempfile

    from .quantize import calibration_frames, choose_method, generator_pairs, parallax_pairs, video_pairs, worst_ratio

    for c in calibrations:
        parse_calibration(c)  # a bad name fails before minutes of conversion
    if not calibrations:
        raise ModelError("no TFLite calibration given")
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
    if fp32_onnx is None or len(calibrations) == 1:
        to_tflite(model, frames, path, calibration=calibrations[0])
        report["calibration"] = calibrations[0]
    else:
        held_out = generator_pairs(eval_pairs, seed + 1, SHAPE_NHWC[1:3])
        parallax = parallax_pairs(6 * eval_pairs, seed + 2, SHAPE_NHWC[1:3])
        videos = video_pairs(3 * eval_pairs, SHAPE_NHWC[1:3], offset=3)
        tie_key = "video_int8_vs_fp32_px" if videos else "int8_vs_fp32_px"
        scores: dict[str, dict[str, float]] = {}
        with tempfile.TemporaryDirectory() as tmp:
            for c in calibrations:
                cand = Path(tmp) / f"{c}.tflite"
                to_tflite(model, frames, cand, calibration=c)
                scores[c] = score_tflite(cand, fp32_onnx, held_out, parallax, videos)
                scores[c]["worst_ratio"] = worst_ratio(scores[c])
            best = choose_method(scores, calibrations, tie_key)
            path.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(Path(tmp) / f"{best}.tflite", path)
        report.update(calibration=best, calibration_scores=scores,
                      selection="smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within "
                                "0.01 by " + tie_key)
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


# Ops whose computation is per batch item, so a graph of them runs unchanged on any batch (rebatch_tflite);
# STRIDED_SLICE and CONCATENATION are checked further (batch bit in the slice masks, concat axis not 0).
_BATCH_FREE_OPS = ("CONV_2D", "DEPTHWISE_CONV_2D", "ADD", "PAD", "STRIDED_SLICE", "CONCATENATION", "DEPTH_TO_SPACE",
                   "RESIZE_BILINEAR", "QUANTIZE", "DEQUANTIZE", "AVERAGE_POOL_2D", "RELU", "MUL")
def rebatch_tflite(src: Path, dst: Path, batch: int = 1) -> Path:
    """A copy of the full-integer TFLite file src with input batch `batch`, every weight and quantisation the same.

    Why: the coarse pass (coarse_fusion.py) runs one whole frame at the chunks' size. LiteRT on the CPU resizes the
    batch-4 file's input at load time, but an EdgeTPU-compiled file has fixed shapes, so there the coarse frame was
    zero-padded to a batch of four: 4x the work of one. edgetpu_compiler takes this batch-1 file (compile both
    together so they share the TPU's parameter cache). Only the activation tensors' leading dimension changes
    (constant tensors, e.g. a head's (4,3,3,C) filter, are never touched); an op that is not computed per batch item
    is a ModelError rather than a silently wrong file. rebatched_mismatch checks the result."""
    import flatbuffers

    try:  # the runtime's copy of the schema: no tensorflow needed on the PC that compiles for the EdgeTPU
        from ai_edge_litert import schema_py_generated as schema
    except ModuleNotFoundError:
        from tensorflow.lite.python import schema_py_generated as schema

    if not 1 <= int(batch) <= 64:
        raise ModelError(f"batch {batch}: allowed 1-64")
    try:
        raw = Path(src).read_bytes()
        m = schema.ModelT.InitFromObj(schema.Model.GetRootAsModel(raw, 0))
    except OSError as exc:
        raise ModelError(f"{src}: cannot read ({exc.strerror or exc})") from None
    except Exception as exc:  # flatbuffers raises struct/index errors on a file that is not a model
        raise ModelError(f"{src}: not a TFLite model ({type(exc).__name__})") from None
    if len(m.subgraphs) != 1:
        raise ModelError(f"{src}: {len(m.subgraphs)} subgraphs, expected 1")
    sub = m.subgraphs[0]
    old = int(sub.tensors[sub.inputs[0]].shape[0])
    names = {v: k for k, v in vars(schema.BuiltinOperator).items() if not k.startswith("_")}

    def const(i: int) -> bool:
        d = m.buffers[sub.tensors[i].buffer].data
        return d is not None and len(d) > 0

    for op in sub.operators:
        code = m.operatorCodes[op.opcodeIndex]
        name = names.get(max(code.builtinCode, code.deprecatedBuiltinCode), "?")
        opts = op.builtinOptions
        if name not in _BATCH_FREE_OPS:
            raise ModelError(f"{src}: op {name} is not known to be per batch item; cannot change the batch")
        if name == "STRIDED_SLICE" and not (opts.beginMask & 1 and opts.endMask & 1) or (
                name == "CONCATENATION" and opts.axis == 0):
            raise ModelError(f"{src}: a {name} works across the batch dimension; cannot change the batch")
    for i, t in enumerate(sub.tensors):
        if const(i) or t.shape is None or len(t.shape) == 0 or int(t.shape[0]) != old:
            continue
        t.shape = np.array([batch, *t.shape[1:]], np.int32)
        if t.shapeSignature is not None and len(t.shapeSignature) and int(t.shapeSignature[0]) == old:
            t.shapeSignature = np.array([batch, *t.shapeSignature[1:]], np.int32)
    builder = flatbuffers.Builder(len(raw) + 1024)
    builder.Finish(m.Pack(builder), file_identifier=b"TFL3")
    dst = Path(dst)
    dst.parent.mkdir(parents=True, exist_ok=True)
    dst.write_bytes(bytes(builder.Output()))
    return dst


def rebatched_mismatch(src: Path, dst: Path, batch_nhwc_u8: np.ndarray) -> int:
    """Output bytes that differ between src on a batch and dst run on each item of it (0 = the same model)."""
    a, b = _interpreter(Path(src), threads=1), _interpreter(Path(dst), threads=1)
    ia, ib = a.get_input_details()[0], b.get_input_details()[0]
    n = int(ia["shape"][0])
    x = batch_nhwc_u8[:n].astype(ia["dtype"])
    a.set_tensor(ia["index"], x)
    a.invoke()
    outs_a = [a.get_tensor(o["index"]) for o in a.get_output_details()]
    bad = 0
    k = int(ib["shape"][0])
    for s in range(0, n - k + 1, k):
        b.set_tensor(ib["index"], x[s : s + k])
        b.invoke()
        for oa, o in zip(outs_a, b.get_output_details()):
            bad += int(np.count_nonzero(oa[s : s + k] != b.get_tensor(o["index"])))
    return bad
