"""Model card writer: models/edgeflownet.yaml records what the shipped files are, how they were made and measured.

Why a generated card: the I/O contract, the deviations from the paper's network, the training command and
the measured EPE/FPS must match the files exactly; writing it from the export and eval reports keeps it so.
No torch here: the network's deviations are read from network.py's docstring as text.
"""
from __future__ import annotations

import ast
import datetime as _dt
from pathlib import Path
from typing import Any, Mapping

import yaml

NETWORK_PY = Path(__file__).with_name("network.py")
TRAIN_COMMAND = "efn-pilot train --config params/train.yaml"
EXPORT_COMMAND = "efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models"  # the shipped weights
EVAL_COMMAND = "efn-pilot eval --data ../shared/data/flow-dev --report runs/eval.json"
EDGETPU_COMMAND = "edgetpu_compiler -s -o models models/edgeflownet-int8.tflite"


# What the training data and recipe were from which sample count on (params/train.yaml records each change
# beside its key). The card lists the entries up to the shipped checkpoint's samples, so a card never claims a
# change its weights did not see.
TRAINING_HISTORY: tuple[tuple[int, str], ...] = (
    (0, "procedural FlyingChairs-style pairs (efn_pilot/model/generator.py, seeded), curriculum of crop size and "
        "motion caps (params/train.yaml stages); batch 8, AdamW, bf16 autocast, lr 2e-4 until 132k samples"),
    (102_000, "rendered 3D parallax pairs of the simulator's scenes mixed in (efn_pilot/sim/training_pairs.py via "
              "the seeded cache of efn_pilot/model/parallax_cache.py; parallax_fraction 0.15, 0.3 from 104k)"),
    (132_000, "lr 1e-4"),
    (220_000, "lr 5e-5"),
    (272_000, "30% of the generator's textures are crops of real video frames (photo_dirs / photo_fraction; "
              "synthetic exact motion, never the dev pairs)"),
    (326_000, "photo_fraction 0.6"),
    (330_000, "8% of the generator's textures are textureless surfaces (flat_fraction 0.08)"),
    (334_000, "the weights are an exponential average of the trained ones (ema_decay 0.999): that average is "
              "evaluated, kept as best and shipped"),
    (462_000, "lr 1e-4 again (the average filters the step-to-step noise)"),
    (464_000, "a large-motion tail: 10% of layers translate uniformly between their cap and 90 px; labels "
              "clamped at 120 px (was 50)"),
    (660_000, "fp32 forward on CPUs without native bf16 (bf16: auto; emulated bf16 was 10x slower there)"),
    (670_000, "lr 3e-5 (at 1e-4 the dev EPE had been flat for the last 8k samples)"),
    (686_000, "192x256 crops instead of 256x320, same motions (the network's input is 176x240; 1.6x the samples "
              "per CPU hour)"),
    (742_000, "half of the generated pairs clean: no blur, noise or brightness/contrast change (the degraded "
              "pairs were much harder than real ones: DIS medium's median error at 10-40 px 2.5 px on them, "
              "0.5 px on dev FlyingChairs)"),
    (810_000, "lr 1e-5 instead of 3e-5 (dev EPE flat at 3e-5 for 66k samples)"),
    (816_000, "15% of samples are real frame pairs of the two clips in shared/data/video, labelled by OpenCV DIS "
              "(finer than its medium preset) forward and backward, pixels where the two disagree masked out "
              "(efn_pilot/model/video_pairs.py)"),
    (890_000, "half of those video pairs get a known random affine on top of the teacher label (up to 16 px, "
              "+-4 deg, +-6% zoom; video_motion_fraction 0.5): the mostly still video pairs had taught a "
              "small-flow prior on real images"),
    (926_000, "a quarter of the generated foreground objects are thin structures (chair-like frames on legs, "
              "branches, wires; thin_fraction 0.25): dev FlyingChairs' error sat on chair legs and fast chairs"),
    (930_000, "the fixed input low-pass (network.Prefilter, sigma 1 px) in front of the network in training too: "
              "the weights before it were trained on unfiltered frames"),
    (960_000, "half of all training pairs sharpened: both frames through the same random unsharp mask (sigma "
              "0.7-1.5 px, amount 0.5-2.5; sharpen_fraction 0.5): the training frames were smoother than the "
              "dev benchmark's (Laplacian/gradient 0.12-0.19 against 0.23-0.26 on flow-dev)"),
    (986_000, "a quarter of the generated foreground objects textureless (one colour, some near black or white, "
              "some faintly shaded; object_flat_fraction 0.25): the worst dev FlyingChairs pairs erred inside "
              "black chairs, a black object and a pale sky"),
    (1_078_000, "enc1 computes with its weights rounded to the int8 grid (enc1_int8_weights, straight-through "
                "gradients): its rounding at export alone had cost dev Yosemite 0.85 -> 1.00 px"),
    (1_120_000, "enc1's output rounded to 256 levels per channel over its running range (enc1_int8_activations): "
                "that tensor's int8 rounding was most of what int8 still lost on dev Middlebury"),
    (1_170_000, "enc2's output and res2's second conv output rounded per tensor on the uint8 grid over their running "
                "ranges (trunk_int8_activations): after enc1's, the tensors whose int8 rounding cost most"),
    (1_192_000, "a fifth of the generated foreground objects small (17-49 px patches, small_object_fraction 0.2): "
                "in the dodge sim the network kept about a quarter of a thrown box's motion"),
    (1_298_000, "small objects off again (small_object_fraction 0): in 13k steps they had not moved the thrown "
                "object's motion kept (0.40 on 203 sim pairs) and dev FlyingChairs had risen 0.06 px"),
    (1_424_000, "video pairs moved further (video_motion_max_px 40, video_motion_fraction 0.7): a pure translation of "
                "sharp real frames had 2.2 px EPE at 25 px and 10 px at 40 px, and dev FlyingChairs moves whole "
                "backgrounds 24-27 px"),
    (1_474_000, "video pairs as before 1424k again (16 px, half of them): in 50k samples the translation error had not "
                "moved and dev Middlebury had risen 0.1-0.15 px"),
    (1_528_000, "learning rate 3e-5 (a warm restart; 1e-5 since 809k), because dev FlyingChairs had sat at 3.20-3.29 px "
                "for ~350k samples"),
    (1_576_000, "learning rate 1e-5 again, to anneal after the restart"),
    (1_659_000, "256x320 crops again (192x256 since 686k), parallax and video caches re-rendered at that size: "
                "the 2x2 chunk error is mostly backgrounds moving 20-40 px, and a larger crop keeps more of such a "
                "background in view"),
    (1_698_000, "192x256 crops again: at 256x320 training ran 3x slower and the 2x2 chunk error had not moved in 38k "
                "samples"),
    (1_708_000, "lr 3e-6 (1e-5 since 1576k): a lower-rate anneal of a plateau"),
    (1_795_000, "lr 1e-5 again; 42 real photographs of other scenes beside the two clips' frames as generator "
                "textures (photo bank: opencv-doc, scikit-image, scikit-learn), because every photo texture had been a "
                "frame of two clips"),
    (1_840_000, "23 more photographs in the photo bank (MATE and KDE Plasma wallpapers, mostly defocused "
                "backgrounds), 65 in all"),
    (1_862_000, "the photo bank's 42 photographs again: with the wallpapers dev FlyingChairs had risen ~0.05 px"),
    (1_928_000, "10% of samples are rendered wide-baseline pairs (the simulator's rooms from two camera centres a "
                "stereo-like step apart, the nearest surfaces moving 5-100 px; wide_fraction 0.1, from the generated "
                "pairs' share): on held-out real stereo pairs the network lost to DIS medium on 40-60 px motion"),
    (2_032_000, "two context blocks after res4 (network.ContextBlock, context_dilations [2, 4]: a dilated 3x3 conv and "
                "a zero-initialised 1x1 with an identity skip at 1/16, their lr 10x, 30x from step 254750): on its own training mix the "
                "network kept 0.38 of 60+ px motion (results/train/context-blocks.md)"),
    (2_314_000, "decoder skips (network decoder_skips: res3's output into the decoder at 1/8 and res2's into trunk T4, "
                "each through a zero-initialised 1x1 conv, at the context blocks' lr): on pure translations the 1/2 "
                "and full-resolution heads added nothing to the 1/4 scale's flow (results/train/decoder-skips.md)"),
    (3_296_000, "every training pair pre-aligned as the daemon's perception.prealign does a chunk (prealign_fraction "
                "1.0: frame 2 moved by the pair's gated phase-correlation shift, the label minus it), when that "
                "became the daemon's default (results/eval/prealign.md)"),
)


def training_history(samples: int) -> list[str]:
    """The TRAINING_HISTORY entries that a checkpoint of `samples` training samples has seen, as 'from Nk: ...'."""
    return [text if start == 0 else f"from {start // 1000}k samples: {text}"
            for start, text in TRAINING_HISTORY if start < samples]


def network_deviations(path: Path = NETWORK_PY) -> list[str]:
    """The '- ...' bullets under 'Deviations' in network.py's module docstring, one string each."""
    doc = ast.get_docstring(ast.parse(path.read_text())) or ""
    items: list[str] = []
    in_list = False
    for line in doc.splitlines():
        if line.lower().startswith("deviations"):
            in_list = True
            continue
        if not in_list:
            continue
        if line.startswith("- "):
            items.append(line[2:].strip())
        elif line.startswith("  ") and items:
            items[-1] += " " + line.strip()
        elif line.strip():
            break
    return items


def _flow_tail_text(tail: str) -> str:
    """The card's line on the ONNX int8 file's flow tail (efn_pilot/model/quantize.py FLOW_TAIL_PRODUCERS)."""
    if tail == "float":
        return ("float: the coarse flow head (head1), both upsamplings and both adds stay fp32 in the QDQ file "
                "(4-16 channel tensors, under 1% of the multiply-adds); 8-bit flow tensors over the calibrated "
                "+-35 px have 0.27 px steps and the chain rounded to them five times (int8-vs-fp32 flow on "
                "held-out video pairs 0.225 -> 0.161 px, measured at step 111000). The TFLite file stays "
                "all-integer for the EdgeTPU")
    return "int8: every op quantised, the flow tensors at the calibrated (or --flow-range-px) range"


def _tflite_calibration_text(calibration: str) -> str:
    """The card's line on how the TFLite file's activation ranges were set (tflite_export.to_tflite)."""
    if calibration == "minmax":
        return "minmax (the converter's min/max over the representative data)"
    return (f"{calibration}: the trunk and decoder tensors' ranges cut to that percentile of their values on the "
            "calibration frames, the flow tensors and the input at min/max; chosen over minmax by held-out "
            "EPE as the ONNX method is (scores under measured.tflite.calibration_scores). Why: min/max left "
            "the decoder's ranges 2-2.5x wider than their 99.9999th percentiles, and low-contrast real frames "
            "with small motion (dev Middlebury) lost most in int8 there")


def _prefilter_text(sigma_px: float) -> str:
    """The card's line on the input low-pass inside the graphs (network.Prefilter)."""
    if sigma_px <= 0:
        return "none: the first conv sees the raw frames"
    return (f"Gaussian sigma {sigma_px:g} px on all six channels, edge-replicated borders, inside both graphs "
            "(fixed separable depthwise conv before the first conv, also in training; feed unfiltered frames): training "
            "frames are smoother than the dev benchmark's (flow-dev) and the network shrank the flow of sharper frames")


def _enc1_rounding_text(trained_rounded: bool) -> str:
    """The card's line on how the first conv met int8 rounding (NetworkSpec.enc1_int8_weights)."""
    if not trained_rounded:
        return "rounded at export only, like every other conv"
    return ("trained on its int8-rounded weights (symmetric per output channel, straight-through gradients; the "
            "exports' rounding is then exact): behind the prefilter enc1 learned high-gain deblurring kernels whose "
            "rounding at export alone cost dev Yosemite 0.85 -> 1.00 px (step 130000)")


def card_dict(measured: Mapping[str, Any], training: Mapping[str, Any]) -> dict:
    """The card as a plain dict (what write_card dumps)."""
    int8 = dict(measured.get("int8", {}))
    return {
        "name": "EdgeFlowNet (efn-pilot int8 layout)",
        "written": _dt.date.today().isoformat(),
        "files": {
            "fp32_onnx": "models/edgeflownet-fp32.onnx",
            "int8_onnx": "models/edgeflownet-int8.onnx",
            "int8_tflite": "models/edgeflownet-int8.tflite",
            "edgetpu_tflite": "models/edgeflownet-int8_edgetpu.tflite (made by edgetpu_compiler, see edgetpu)",
        },
        "input": {
            "onnx": "frames float32 (B,6,H,W), dynamic B/H/W, H and W multiples of 16",
            "tflite": "frames uint8 (4,176,240,6) NHWC, scale 1.0 zero point 0 (raw pixels, exact)",
            "channels": "[frame1 B,G,R, frame2 B,G,R] raw 0-255 (OpenCV BGR order, no normalisation)",
            "prefilter": _prefilter_text(float(measured.get("prefilter_sigma_px", 0.0))),
        },
        "output": {
            "onnx": "flow_unc float32 (B,4,H,W) = [flow x px, flow y px, S_x, S_y] from frame1 to frame2",
            "tflite": "int8 (4,176,240,4) NHWC, dequantise with the output tensor's scale/zero point; plus int8 "
                      "(4,44,60,4): the same tensor box-averaged over 4x4 cells in the graph (depthwise conv, "
                      "weights 1/16, quantised like the full output so it cannot clip sooner), which the hot path "
                      "decodes for an exact 2x2 tiling at 480x352 (the behaviours' 120x88 grid) instead of pooling "
                      "676 KB on the host",
            "uncertainty": "unc px = softplus(S + 1e-3) (the loss's scale term)",
        },
        "operating_point": {
            "frame": "480x352 (W x H) work resolution",
            "chunks": "2x2 with overlap 0 -> batch 4x176x240 (paper table V); overlap d -> (176+d)x(240+d), "
                      "ONNX only (the TFLite file has the fixed no-overlap shape)",
            "stitch": "hard cut at the seams, overlap discarded",
        },
        "quantisation": {
            "onnx_int8": f"onnxruntime quantize_static, QDQ, per-channel symmetric int8 weights, asymmetric "
                         f"{int8.get('activations', 'uint8')} activations (uint8 = U8S8, ~3x faster than S8S8 in "
                         "onnxruntime on x86); quant_pre_process(skip_symbolic_shape=True); every ReLU moved "
                         "before its DepthToSpace (exact) so it fuses with the Conv",
            "enc1_weights": _enc1_rounding_text(bool(measured.get("enc1_int8_weights", False))),
            "onnx_flow_tail": _flow_tail_text(int8.get("flow_tail", "int8")),
            "calibration": {"method": int8.get("method"), "frames": int8.get("calib_frames"),
                            "data": "seeded procedural FlyingChairs-style pairs + consecutive frames of the "
                                    "shared videos, every other pair through a random unsharp mask as in "
                                    "training (real cameras are crisper: int8 2x2 dev Yosemite 0.913 -> 0.866 "
                                    "px at step 117000); method chosen by its worst int8/fp32 EPE ratio over held-out "
                                    "generated pairs and rendered 3D parallax pairs (the sim domain), near-ties "
                                    "by int8-vs-fp32 deviation on held-out video pairs (scores under "
                                    "measured.int8)"},
            "equalisation": dict(measured.get("equalisation") or {"layers": "none"}) | {
                "why": "before both int8 exports, enc1's output channels are scaled to a common range on the "
                       "calibration frames and enc2's input channels inversely (the same fp32 function, ReLU is "
                       "positively homogeneous): int8 then keeps the small channels' resolution "
                       "(efn_pilot/model/equalize.py)"},
            "tflite": "TFLiteConverter full-integer (TFLITE_BUILTINS_INT8) from a Keras NHWC rebuild of the "
                      "same weights, representative dataset from the same calibration frames; activation ranges: "
                      + _tflite_calibration_text((measured.get("tflite") or {}).get("calibration", "minmax")),
        },
        "edgetpu": {
            "command": EDGETPU_COMMAND,
            "note": "Coral's edgetpu_compiler is not on PyPI/Debian and cannot run on the build machines; run it "
                    "on a host that has it, ship the _edgetpu.tflite beside the .tflite and select backend "
                    "edgetpu (loads libedgetpu.so.1 lazily, fails with a clear message when absent). -s prints "
                    "which ops map to the TPU. The graph holds CONV_2D, ADD, PAD, RESIZE_BILINEAR, DEPTH_TO_SPACE, "
                    "one QUANTIZE and the pooled output's 4x4 stride-4 DEPTHWISE_CONV_2D; check DEPTH_TO_SPACE and "
                    "the depthwise stride in that log (not verified here): an op the compiler cannot map runs on "
                    "the CPU and splits the graph.",
        },
        "network_deviations": network_deviations(),
        "training": {"command": TRAIN_COMMAND, **dict(training)},
        "export": {"command": EXPORT_COMMAND},
        "measured": dict(measured),
    }


def write_card(path: Path, measured: Mapping[str, Any], training: Mapping[str, Any]) -> Path:
    """Write the model card YAML to path (measured: export/eval numbers incl. their commands; training: data,
    steps, samples)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(_plain(card_dict(measured, training)), sort_keys=False, width=110, allow_unicode=True)
    path.write_text("# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)\n" + text)
    return path


def _plain(obj: Any) -> Any:
    """numpy scalars/tuples/paths -> YAML-safe builtins; NaN stays .nan."""
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, Path):
        return str(obj)
    if hasattr(obj, "item") and callable(obj.item):
        return obj.item()
    return obj
