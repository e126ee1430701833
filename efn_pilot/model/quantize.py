"""Static 8-bit quantisation of the fp32 ONNX (QDQ, per-channel int8 weights, 8-bit activations), chosen by EPE.

Activations default to asymmetric uint8 (U8S8): measured with onnxruntime 1.32 on this project's x86 CPUs it runs
~3x faster than int8 activations (S8S8) with the same error vs fp32 (4x176x240 chunks, 1 thread: u8s8 16.8 fps,
s8s8 5.9, fp32 5.5 under load). `activations="int8"` gives S8S8 where a target prefers it.

Calibration frames are seeded generator pairs plus consecutive frames of the shared videos (real-looking
pairs; the dev flow set is never used, it is the evaluation data). Each calibration method (MinMax,
Percentile at 99.999 and at 99.99, Entropy) is tried and kept by its worst relative int8 error over two held-out
domains with exact flow: FlyingChairs-style generator pairs and rendered 3D parallax pairs (the simulator's
renderer, the scenes the drone flies in), each as int8 EPE / fp32 EPE. Near-ties (within 0.01 of the best) go to
the smallest int8-vs-fp32 deviation on held-out video pairs (real images need no ground truth for that).
Why the parallax domain: at step 111250 with the float flow tail, the generator pairs ranked all four methods
within 1% (2.666-2.688 px) while on 60 held-out parallax pairs percentile-99.99 was +18% over fp32 (1.254 vs
1.064 px; pixels over 5 px +22%) and MinMax +2.3%: the clipped activation ranges cost large sim-domain motion.
History: percentile-99.99 was chosen by generator EPE from step 82500 on, when the all-integer flow tail biased
low-contrast real images (Yosemite -0.4 px in y, int8 +37% over fp32 in 2x2); with the float tail MinMax has
Yosemite int8 2x2 +0.5% over fp32 (measured with runs of this module, flow-dev, onnxruntime 1.32).
"""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from typing import Iterator

import cv2
import numpy as np

from ..types import ModelError
from .generator import FlowPair, generate_pair
from .sharpen import sharpen_pair
from .textures import TextureBank

INPUT_NAME = "frames"
OUTPUT_NAME = "flow_unc"
VIDEO_DIR = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "video"
METHODS = ("minmax", "percentile", "percentile-99.99", "entropy")
DEFAULT_PERCENTILE = 99.999  # "percentile" without a value
ACTIVATIONS = ("uint8", "int8")
# The tensors that carry the flow itself (px, full-resolution units) in the exported graph: scale 1's head output,
# its upsampling, scale 2 (= up + increment), the fixed x2 upsampling of scale 2 and scale 3 before DepthToSpace.
# Names are the ONNX exporter's for EdgeFlowNet's modules (network.py). Their calibrated ranges were +-30-33 px
# (shipped step-47500 file): larger flow clipped there, while dev FlyingChairs moves up to 73 px and training
# labels go to 120. The increments (head2, head3) are small and keep their calibrated ranges.
FLOW_TENSORS = ("/net/head1/Conv_output_0", "/net/Resize_output_0", "/net/Add_output_0",
                "/net/head3_up/Conv_output_0", "/net/Add_1_output_0")
DEFAULT_FLOW_RANGE_PX = 64.0
FLOW_TAILS = ("float", "int8")
# The flow tail: the ops that make and combine the flow tensors above (the coarse head, both upsamplings, both
# adds). "float" leaves them unquantised in the ONNX int8 file, so onnxruntime runs them in fp32 on 4-16 channel
# tensors (about 12M multiply-adds per 176x240 chunk against 1.8G in the int8 trunk). Why: an 8-bit flow tensor
# spanning the calibrated +-35 px has 0.27 px steps, and the chain rounds to them five times. Measured at step
# 111000 (runs of this module, onnxruntime 1.32, percentile-99.99): int8-vs-fp32 flow deviation on 24 held-out
# video pairs 0.225 px all-int8 -> 0.161 px with the tail in float (pixels under 2 px: 0.167 -> 0.099); with the
# head increments (head2, head3) in float too, 0.161 (no gain: they are small and keep fine steps); with only the
# head1 conv int8, 0.189. "int8": the all-integer graph of earlier exports (and of the TFLite file, which the
# EdgeTPU needs whole-integer).
FLOW_TAIL_PRODUCERS = ("/net/head1/Conv", "/net/Resize", "/net/Add", "/net/head3_up/Conv", "/net/Add_1")
# network.Prefilter's nodes (edge slices, concatenations, two 6-channel depthwise convs on the full-resolution
# input) stay fp32: quantised, onnxruntime's 6-channel int8 depthwise kernels made them ~3x slower than fp32
# (measured alone on a 4x6x176x240 batch: 127 vs 40 ms under load); on the whole int8 graph the int8 5x5 version
# cost x1.136 and this fp32 separable one x0.997 (results/candidates/step-117000/timing-ab.txt)
PREFILTER_PREFIX = "/net/prefilter/"


def generator_pairs(n: int, seed: int, hw: tuple[int, int], texture_count: int = 12) -> list[FlowPair]:
    """n seeded FlyingChairs-style pairs of size hw=(H,W) with exact flow (small texture bank: fast)."""
    rng = np.random.default_rng(seed)
    bank = TextureBank(rng, count=texture_count, size=256, refresh_every=0)
    return [generate_pair(rng, bank, hw[0], hw[1]) for _ in range(n)]


def parallax_pairs(n: int, seed: int, hw: tuple[int, int], texture_count: int = 12) -> list[FlowPair]:
    """n seeded rendered 3D parallax pairs (efn_pilot/sim/training_pairs.py) of size hw with exact flow and valid
    masks; ~0.25 s each. A seed of its own: the training cache uses the training config's seed and shard index."""
    from ..sim.training_pairs import generate_parallax_pair  # sim imports are only paid here

    rng = np.random.default_rng([seed, 1009])
    bank = TextureBank(rng, count=texture_count, size=256, refresh_every=0)
    return [generate_parallax_pair(rng, hw[0], hw[1], bank) for _ in range(n)]


def video_pairs(n: int, hw: tuple[int, int], video_dir: Path = VIDEO_DIR, stride: int = 7,
                offset: int = 0) -> list[np.ndarray]:
    """Up to n (H,W,6) u8 pairs of consecutive frames from the shared videos, resized to hw; [] if absent.

    Pairs end at frame indices i with i % stride == offset: calibration takes offset 0, the held-out
    check another offset, so the two never share a pair."""
    out: list[np.ndarray] = []
    videos = sorted(p for p in video_dir.glob("*") if p.suffix in (".mp4", ".avi")) if video_dir.is_dir() else []
    per_video = max(1, -(-n // max(len(videos), 1)))
    for path in videos:
        cap = cv2.VideoCapture(str(path))
        prev, idx, got = None, 0, 0
        while got < per_video and len(out) < n:
            ok, frame = cap.read()
            if not ok:
                break
            frame = cv2.resize(frame, (hw[1], hw[0]), interpolation=cv2.INTER_AREA)
            if prev is not None and idx % stride == offset:
                out.append(np.concatenate([prev, frame], 2))
                got += 1
            prev, idx = frame, idx + 1
        cap.release()
    return out


def calibration_frames(n: int, seed: int, hw: tuple[int, int] = (176, 240),
                       sharpen_every: int = 2) -> list[np.ndarray]:
    """n (1,6,H,W) float32 0-255 calibration inputs: 3/4 generator pairs, 1/4 video pairs (if present).

    Every sharpen_every-th pair (0 = none) goes through a random unsharp mask (sharpen.py, seeded), as in
    training: generated and video frames are smoother than the dev benchmark's (Laplacian/gradient 0.12-0.19 vs
    0.23-0.26 on flow-dev), and the activation ranges must cover crisp frames too. Measured on dev (int8 2x2,
    FlyingChairs / Middlebury / Yosemite px, session 16): step 117000 3.610 / 1.878 / 0.913 -> 3.625 / 1.863 /
    0.866 (fp32 3.624 / 1.742 / 0.883); step 121500, trained on sharpened pairs, 3.660 / 1.923 / 0.979 ->
    3.670 / 1.952 / 0.899 (fp32 3.656 / 1.766 / 0.846)."""
    vids = video_pairs(n // 4, hw)
    gens = generator_pairs(n - len(vids), seed, hw)
    stacks = [np.concatenate([p.img1, p.img2], 2) for p in gens] + vids
    if sharpen_every:
        rng = np.random.default_rng([seed, 2027])
        for i in range(0, len(stacks), sharpen_every):
            a, b = sharpen_pair(rng, stacks[i][..., :3], stacks[i][..., 3:])
            stacks[i] = np.concatenate([a, b], 2)
    return [s.transpose(2, 0, 1)[None].astype(np.float32) for s in stacks]


class _Reader:
    """onnxruntime CalibrationDataReader over a list of (1,6,H,W) float32 inputs."""

    def __init__(self, frames: list[np.ndarray]) -> None:
        self._frames = frames
        self._it: Iterator[np.ndarray] = iter(frames)

    def get_next(self) -> dict[str, np.ndarray] | None:
        x = next(self._it, None)
        return None if x is None else {INPUT_NAME: x}

    def rewind(self) -> None:
        self._it = iter(self._frames)


def parse_method(name: str) -> tuple[str, float | None]:
    """'minmax' | 'entropy' | 'percentile' | 'percentile-P' -> (kind, percentile or None); ModelError otherwise."""
    allowed = "minmax, entropy, percentile (99.999), percentile-P with 90 <= P < 100"
    kind, _, value = name.partition("-")
    if kind in ("minmax", "entropy") and not value:
        return kind, None
    if kind == "percentile":
        try:
            pct = float(value) if value else DEFAULT_PERCENTILE
        except ValueError:
            pct = float("nan")
        if 90.0 <= pct < 100.0:
            return kind, pct
    raise ModelError(f"calibration method {name!r}: allowed {allowed}")


def _method(name: str):
    from onnxruntime.quantization import CalibrationMethod

    table = {"minmax": CalibrationMethod.MinMax, "percentile": CalibrationMethod.Percentile,
             "entropy": CalibrationMethod.Entropy}
    return table[parse_method(name)[0]]


def flow_range_overrides(onnx_path: Path, flow_range_px: float) -> dict:
    """onnxruntime TensorQuantOverrides giving every flow tensor (FLOW_TENSORS) the range +-flow_range_px.

    Why not calibrate them: calibration frames rarely move more than ~35 px, so the calibrated flow range clipped
    faster motion in int8 (a 73 px motion read as 33 px); a fixed range costs resolution instead (64 px: 0.5 px
    steps in the int8 tensors, which the next layers average)."""
    import onnx

    if not 1.0 <= flow_range_px <= 1000.0:
        raise ModelError(f"flow range {flow_range_px} px: allowed 1-1000 (0 = calibrated)")
    names = {o for n in onnx.load(str(onnx_path)).graph.node for o in n.output}
    missing = [t for t in FLOW_TENSORS if t not in names]
    if missing:
        raise ModelError(f"{onnx_path}: flow tensors {', '.join(missing)} not in the graph (not an EdgeFlowNet "
                         "export of this version?)")
    r = float(flow_range_px)
    return {t: [{"rmin": np.float32(-r), "rmax": np.float32(r)}] for t in FLOW_TENSORS}


def flow_clip_px(int8_path: Path) -> float | None:
    """The largest flow component (px) every flow tensor of a QDQ int8 file can hold: beyond it int8 clips.

    None for a float flow tail (no flow tensor is quantised, so int8 clips no flow; the head increments keep their
    calibrated ranges)."""
    import onnx
    from onnx import numpy_helper

    model = onnx.load(str(int8_path))
    inits = {i.name: numpy_helper.to_array(i) for i in model.graph.initializer}
    bounds = []
    for n in model.graph.node:
        if n.op_type == "QuantizeLinear" and n.input[0] in FLOW_TENSORS:
            scale, zero = float(inits[n.input[1]]), int(inits[n.input[2]])
            qmin, qmax = (0, 255) if inits[n.input[2]].dtype == np.uint8 else (-128, 127)
            bounds.append(min((zero - qmin) * scale, (qmax - zero) * scale))
    if not bounds:
        outputs = {o for n in model.graph.node for o in n.output}
        if all(t in outputs for t in FLOW_TENSORS):
            return None
        raise ModelError(f"{int8_path}: no flow tensor of an EdgeFlowNet export found")
    return float(min(bounds))


def quantize_int8(fp32_path: Path, out_path: Path, frames: list[np.ndarray], method: str = "minmax",
                  activations: str = "uint8", flow_range_px: float = 0.0, flow_tail: str = "int8") -> Path:
    """fp32 ONNX -> QDQ ONNX (per-channel symmetric int8 weights, asymmetric 8-bit activations) calibrated on frames.

    flow_tail "float": the flow tail (FLOW_TAIL_PRODUCERS) stays fp32; "int8": every op is quantised.
    flow_range_px > 0 (int8 tail only): the flow tensors get that fixed range instead of a calibrated one
    (flow_range_overrides)."""
    from onnxruntime.quantization import QuantFormat, QuantType, quantize_static
    from onnxruntime.quantization.shape_inference import quant_pre_process

    if activations not in ACTIVATIONS:
        raise ModelError(f"activation type {activations!r}: allowed {', '.join(ACTIVATIONS)}")
    check_flow_tail(flow_tail, flow_range_px)
    _, pct = parse_method(method)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        pre = Path(tmp) / "pre.onnx"
        # dynamic H/W Resize: the symbolic shape pass fails on it (reference section 4)
        quant_pre_process(str(fp32_path), str(pre), skip_symbolic_shape=True)
        extra = {"ActivationSymmetric": False, "WeightSymmetric": True}
        if pct is not None:
            extra["CalibPercentile"] = pct
        if flow_range_px:
            extra["TensorQuantOverrides"] = flow_range_overrides(pre, flow_range_px)
        quantize_static(
            str(pre), str(out_path), _Reader(frames), quant_format=QuantFormat.QDQ, per_channel=True,
            activation_type=QuantType.QUInt8 if activations == "uint8" else QuantType.QInt8,
            weight_type=QuantType.QInt8, calibrate_method=_method(method), extra_options=extra,
            nodes_to_exclude=(flow_tail_nodes(pre) if flow_tail == "float" else []) + prefilter_nodes(pre),
        )
    return out_path


def check_flow_tail(flow_tail: str, flow_range_px: float = 0.0) -> None:
    """ModelError naming the problem for an unknown tail or a fixed flow range on a float tail (nothing to range)."""
    if flow_tail not in FLOW_TAILS:
        raise ModelError(f"flow tail {flow_tail!r}: allowed {', '.join(FLOW_TAILS)}")
    if flow_tail == "float" and flow_range_px:
        raise ModelError("a fixed flow range applies to an int8 flow tail only (the float tail quantises no flow "
                         "tensor): use flow tail int8 with it")


def prefilter_nodes(onnx_path: Path) -> list[str]:
    """Names of the input prefilter's nodes (PREFILTER_PREFIX); [] for a graph without one."""
    import onnx

    return [n.name for n in onnx.load(str(onnx_path)).graph.node if n.name.startswith(PREFILTER_PREFIX)]


def flow_tail_nodes(onnx_path: Path) -> list[str]:
    """Names of the flow tail's nodes in an EdgeFlowNet graph; ModelError when one is missing (another graph)."""
    import onnx

    names = {n.name for n in onnx.load(str(onnx_path)).graph.node}
    missing = [n for n in FLOW_TAIL_PRODUCERS if n not in names]
    if missing:
        raise ModelError(f"{onnx_path}: flow tail nodes {', '.join(missing)} not in the graph (not an EdgeFlowNet "
                         "export of this version?)")
    return list(FLOW_TAIL_PRODUCERS)


def _epe(pred_nchw: np.ndarray, gt_hw2: np.ndarray, valid: np.ndarray | None = None) -> float:
    """Mean EPE px between (1,4,H,W) network output and (H,W,2) ground truth, over valid pixels when given."""
    e = np.linalg.norm(pred_nchw[0, :2].transpose(1, 2, 0) - gt_hw2, axis=-1)
    return float(e[valid].mean() if valid is not None and valid.any() else e.mean())


def score_int8(fp32_path: Path, int8_path: Path, pairs: list[FlowPair],
               videos: list[np.ndarray] | None = None, parallax: list[FlowPair] | None = None) -> dict[str, float]:
    """EPE of fp32 and int8 vs ground truth and the int8-vs-fp32 EPE on held-out pairs (px); with videos ((H,W,6)
    u8 real pairs, no ground truth), also their mean int8-vs-fp32 EPE as video_int8_vs_fp32_px; with parallax
    (rendered pairs with valid masks), their EPE as parallax_epe_fp32 / parallax_epe_int8."""
    from .export import ort_session, run_onnx

    s32, s8 = ort_session(fp32_path), ort_session(int8_path)

    def both(stack_hw6: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """fp32 and int8 outputs for one (H,W,6) pair, and their mean flow difference (px)."""
        x = stack_hw6.transpose(2, 0, 1)[None].astype(np.float32)
        y32, y8 = run_onnx(s32, x), run_onnx(s8, x)
        return y32, y8, _epe(y8, y32[0, :2].transpose(1, 2, 0))

    e32, e8, d = [], [], []
    for p in pairs:
        y32, y8, dev = both(np.concatenate([p.img1, p.img2], 2))
        e32.append(_epe(y32, p.flow))
        e8.append(_epe(y8, p.flow))
        d.append(dev)
    out = {"epe_fp32": float(np.mean(e32)), "epe_int8": float(np.mean(e8)), "int8_vs_fp32_px": float(np.mean(d))}
    if videos:
        out["video_int8_vs_fp32_px"] = float(np.mean([both(v)[2] for v in videos]))
    if parallax:
        runs = [(both(np.concatenate([p.img1, p.img2], 2)), p) for p in parallax]
        out["parallax_epe_fp32"] = float(np.mean([_epe(y32, p.flow, p.valid) for (y32, _, _), p in runs]))
        out["parallax_epe_int8"] = float(np.mean([_epe(y8, p.flow, p.valid) for (_, y8, _), p in runs]))
    return out


def worst_ratio(score: dict[str, float]) -> float:
    """The larger int8 / fp32 EPE ratio of a method's held-out domains (generator; parallax where scored)."""
    ratios = [score["epe_int8"] / max(score["epe_fp32"], 1e-9)]
    if "parallax_epe_int8" in score:
        ratios.append(score["parallax_epe_int8"] / max(score["parallax_epe_fp32"], 1e-9))
    return float(max(ratios))


def choose_method(scores: dict[str, dict[str, float]], order: tuple[str, ...], tie_key: str) -> str:
    """The method with the smallest worst_ratio; those within 0.01 of it go to the smallest scores[m][tie_key]
    (the rule of both int8 exports: this module's ONNX methods and tflite_export's calibrations)."""
    best_ratio = min(scores[m]["worst_ratio"] for m in order)
    return min((m for m in order if scores[m]["worst_ratio"] <= best_ratio + 0.01), key=lambda m: scores[m][tie_key])


def quantize_best(fp32_path: Path, out_path: Path, calib_frames: int = 64, seed: int = 7,
                  methods: tuple[str, ...] = METHODS, eval_pairs: int = 8, activations: str = "uint8",
                  flow_range_px: float = 0.0, flow_tail: str = "int8") -> dict:
    """Quantise with each method, keep the one with the smallest worst-domain int8/fp32 EPE ratio (worst_ratio over
    eval_pairs generator and 6 x eval_pairs parallax pairs) at out_path; returns scores per method and the choice.

    Ties (ratio within 0.01) go to the smaller int8-vs-fp32 deviation, which has far less noise: on held-out video
    pairs (3 x eval_pairs, real images) where the shared videos exist, else on the generator pairs.
    """
    if not methods:
        raise ModelError("no calibration method given")
    for m in methods:
        parse_method(m)  # a bad name fails before minutes of calibration
    check_flow_tail(flow_tail, flow_range_px)
    frames = calibration_frames(calib_frames, seed)
    held_out = generator_pairs(eval_pairs, seed + 1, (176, 240))
    videos = video_pairs(3 * eval_pairs, (176, 240), offset=3)
    parallax = parallax_pairs(6 * eval_pairs, seed + 2, (176, 240))
    tie_key = "video_int8_vs_fp32_px" if videos else "int8_vs_fp32_px"
    scores: dict[str, dict[str, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for m in methods:
            cand = Path(tmp) / f"{m}.onnx"
            quantize_int8(fp32_path, cand, frames, m, activations, flow_range_px, flow_tail)
            scores[m] = score_int8(fp32_path, cand, held_out, videos, parallax)
            scores[m]["worst_ratio"] = worst_ratio(scores[m])
        best = choose_method(scores, methods, tie_key)
        shutil.copyfile(Path(tmp) / f"{best}.onnx", out_path)
    return {"method": best, "activations": activations, "flow_tail": flow_tail,
            "flow_range_px": flow_range_px or ("none (float tail)" if flow_tail == "float" else "calibrated"),
            "flow_clip_px": flow_clip_px(out_path),
            "calib_frames": len(frames), "eval_pairs": eval_pairs, "parallax_pairs": len(parallax),
            "selection": "smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 "
                         "by " + tie_key,
            "video_pairs": len(videos), "tie_break": tie_key, "scores": scores, "size_bytes": out_path.stat().st_size}
