"""`efn-pilot export`: checkpoint -> fp32 ONNX -> static int8 QDQ ONNX (+ full-integer TFLite), each verified.

The exported graph takes raw 0-255 BGR frames "frames" (B,6,H,W) float32 and returns "flow_unc" (B,4,H,W)
[flow x px, flow y px, S_x, S_y] with dynamic B/H/W (H,W multiples of 16). torch is only imported here and
in the other model/ modules: the daemon reads the files this writes with onnxruntime alone.
"""
from __future__ import annotations

import argparse
import json
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import torch

from ..outputs import check_writable, check_writable_dir, write_text
from ..types import ConfigError, ModelError
from .network import EdgeFlowNet, ExportWrapper, count_parameters
from .quantize import FLOW_TAILS, METHODS, parse_method

INPUT_NAME = "frames"
OUTPUT_NAME = "flow_unc"
OPSET = 17
FP32_NAME = "edgeflownet-fp32.onnx"
INT8_NAME = "edgeflownet-int8.onnx"
TFLITE_NAME = "edgeflownet-int8.tflite"
CARD_NAME = "edgeflownet.yaml"
CHUNK_SHAPE_NHWC = (4, 176, 240, 6)  # the 2x2-chunk operating point of a 480x352 frame
CALIB_FRAMES_RANGE = (8, 4096)  # --calib-frames, as `efn-pilot qat` allows: the activation ranges of fewer are noise
EVAL_KEYS = ("pairs", "epe", "fps", "int8_vs_fp32_rel", "ratio_to_dis_medium")  # per dataset, into the card


def export_onnx(net: EdgeFlowNet, path: Path, sample_hw: tuple[int, int] = (176, 240)) -> Path:
    """Trace ExportWrapper(net) to ONNX opset 17 with dynamic batch/height/width; returns path."""
    wrapper = ExportWrapper(net).eval()
    x = torch.zeros(1, 6, *sample_hw)
    path.parent.mkdir(parents=True, exist_ok=True)
    with torch.no_grad(), warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # the TorchScript exporter: DepthToSpace CRD, no onnxscript
        torch.onnx.export(
            wrapper, (x,), str(path), dynamo=False, opset_version=OPSET, do_constant_folding=True,
            input_names=[INPUT_NAME], output_names=[OUTPUT_NAME],
            dynamic_axes={INPUT_NAME: {0: "batch", 2: "height", 3: "width"},
                          OUTPUT_NAME: {0: "batch", 2: "height", 3: "width"}},
        )
    _relu_before_depth_to_space(path)
    return path


def _relu_before_depth_to_space(path: Path) -> int:
    """Rewrite Conv -> DepthToSpace -> Relu as Conv -> Relu -> DepthToSpace in place; returns the count.

    Exact (ReLU commutes with a permutation) and lets onnxruntime fuse Conv+Relu in int8, so DepthToSpace
    moves int8 data instead of a DQ -> Relu -> Q round trip at up to full resolution.
    """
    import onnx

    model = onnx.load(str(path))
    nodes = list(model.graph.node)
    consumers: dict[str, list] = {}
    for n in nodes:
        for i in n.input:
            consumers.setdefault(i, []).append(n)
    count = 0
    for d in [n for n in nodes if n.op_type == "DepthToSpace"]:
        users = consumers.get(d.output[0], [])
        if len(users) != 1 or users[0].op_type != "Relu":
            continue
        r = users[0]
        x, z, mid = d.input[0], r.output[0], d.output[0]
        r.input[0], r.output[0] = x, mid
        d.input[0], d.output[0] = mid, z
        i, j = nodes.index(d), nodes.index(r)
        nodes[i], nodes[j] = nodes[j], nodes[i]
        count += 1
    if count:
        del model.graph.node[:]
        model.graph.node.extend(nodes)
        onnx.checker.check_model(model)
        onnx.save(model, str(path))
    return count


def graph_summary(path: Path) -> dict[str, int]:
    """Op-type counts of an ONNX file; raises ModelError when it holds ops that int8 onnxruntime runs badly.

    Every upsampling must be DepthToSpace in CRD order (PixelShuffle) and there must be no ConvTranspose
    (onnxruntime has no int8 kernel for it, reference section 4).
    """
    import onnx

    model = onnx.load(str(path))
    ops = Counter(n.op_type for n in model.graph.node)
    if ops.get("ConvTranspose"):
        raise ModelError(f"{path}: graph has {ops['ConvTranspose']} ConvTranspose nodes (no int8 kernel)")
    for node in model.graph.node:
        if node.op_type == "DepthToSpace":
            mode = next((a.s.decode() for a in node.attribute if a.name == "mode"), "DCR")
            if mode != "CRD":
                raise ModelError(f"{path}: DepthToSpace {node.name} has mode {mode}, expected CRD (PixelShuffle)")
    names_in = [i.name for i in model.graph.input]
    names_out = [o.name for o in model.graph.output]
    if names_in != [INPUT_NAME] or names_out != [OUTPUT_NAME]:
        raise ModelError(f"{path}: I/O names {names_in} -> {names_out}, expected [{INPUT_NAME}] -> [{OUTPUT_NAME}]")
    return dict(ops)


def ort_session(path: Path, threads: int = 2):
    """onnxruntime CPU session with a fixed thread count (the 2-core budget) and exact int8 products: the
    calibration choice and the export report score the int8 model as every CPU runs it (exact_int8_options)."""
    import onnxruntime as ort

    from ..backends.onnx_backend import exact_int8_options

    return ort.InferenceSession(str(path), exact_int8_options(threads), providers=["CPUExecutionProvider"])


def run_onnx(session, frames_nchw: np.ndarray) -> np.ndarray:
    """(B,6,H,W) float32 0-255 -> (B,4,H,W) float32 through an onnxruntime session."""
    return session.run([OUTPUT_NAME], {INPUT_NAME: np.ascontiguousarray(frames_nchw, np.float32)})[0]


def torch_reference(net: EdgeFlowNet, frames_nchw: np.ndarray) -> np.ndarray:
    """(B,6,H,W) float32 0-255 -> (B,4,H,W) finest-scale output of the torch network itself (not the wrapper)."""
    net = net.eval()
    with torch.no_grad():
        return net(torch.from_numpy(frames_nchw.astype(np.float32)))[-1].numpy()


def verify_fp32(net: EdgeFlowNet, onnx_path: Path, frames_nchw: np.ndarray) -> float:
    """Max abs difference (px) between onnxruntime on the fp32 ONNX and torch on the same (B,6,H,W) input."""
    got = run_onnx(ort_session(onnx_path), frames_nchw)
    ref = torch_reference(net, frames_nchw)
    if got.shape != ref.shape:
        raise ModelError(f"{onnx_path}: output shape {got.shape} != torch {ref.shape}")
    return float(np.abs(got - ref).max())


def weights_nhwc(net: EdgeFlowNet) -> dict[str, np.ndarray]:
    """State dict of the folded ExportWrapper as numpy arrays (for the TFLite builder, which has no torch)."""
    wrapper = ExportWrapper(net)
    out = {k.removeprefix("net."): v.detach().float().numpy() for k, v in wrapper.state_dict().items()}
    if wrapper.net.prefilter is not None:  # non-persistent buffers: not in the state dict
        out["prefilter.taps"] = wrapper.net.prefilter.weight_x.detach().float().numpy()[0, 0, 0]
    for i, block in enumerate(wrapper.net.context):  # the builder needs each block's dilation
        out[f"context.{i}.dilation"] = np.array(block.conv.dilation[0])
    return out


def _test_frames(seed: int, n: int, hw: tuple[int, int]) -> np.ndarray:
    """(n,6,H,W) float32 0-255 generator pairs for the export checks."""
    from .quantize import generator_pairs

    pairs = generator_pairs(n, seed, hw)
    return np.stack([np.concatenate([p.img1, p.img2], 2).transpose(2, 0, 1) for p in pairs]).astype(np.float32)


def load_for_export(checkpoint: Path, calib_frames: int, seed: int, equalise: bool) -> tuple[EdgeFlowNet, dict, dict]:
    """The checkpoint's net in eval mode, activation-equalised (equalize.py) unless equalise is False.

    Returns (net, checkpoint blob, equalisation report: what was done and the fp32 output change in px)."""
    from .equalize import equalise_enc1
    from .quantize import calibration_frames
    from .train import load_network

    if not checkpoint.exists():
        raise ModelError(f"{checkpoint}: checkpoint not found")
    net, blob = load_network(checkpoint)
    if net.spec.frame2_shifts_px:  # an experimental training branch: neither graph builder has the layer yet
        raise ModelError(f"{checkpoint}: trained with frame2_shifts_px {net.spec.frame2_shifts_px} (network."
                         "Frame2Shifts, an experimental training branch); the ONNX and TFLite exporters do not "
                         "support that layer yet")
    if net.spec.cost_radius:  # an experimental training branch: neither graph builder has the layer yet
        fine = f" and cost_fine_radius {net.spec.cost_fine_radius}" if net.spec.cost_fine_radius else ""
        raise ModelError(f"{checkpoint}: trained with cost_radius {net.spec.cost_radius}{fine} (network.CostVolume, "
                         "an experimental training branch); the ONNX and TFLite exporters do not support that layer "
                         "yet")
    net = net.float().eval()
    if not equalise:
        return net, blob, {"layers": "none (--no-equalise)"}
    check = _test_frames(seed + 1002, 2, (176, 240))
    before = torch_reference(net, check)
    eq = equalise_enc1(net, np.concatenate(calibration_frames(calib_frames, seed)))
    info = {**eq.as_dict(), "fp32_max_abs_change_px": float(np.abs(torch_reference(net, check) - before).max())}
    return net, blob, info


def export_all(checkpoint: Path, out_dir: Path, calib_frames: int = 64, tflite: bool = True, seed: int = 7,
               methods: tuple[str, ...] = METHODS,
               activations: str = "uint8", equalise: bool = True, flow_range_px: float = 0.0,
               flow_tail: str = "float") -> dict:
    """The whole export: fp32 ONNX, int8 QDQ ONNX (best calibration by EPE), TFLite; returns a report dict."""
    from .quantize import quantize_best

    net, blob, eq = load_for_export(checkpoint, calib_frames, seed, equalise)
    out_dir.mkdir(parents=True, exist_ok=True)
    fp32 = export_onnx(net, out_dir / FP32_NAME)
    report: dict = {"checkpoint": str(checkpoint), "step": int(blob.get("step", 0)),
                    "samples": int(blob.get("samples", 0)), "params": count_parameters(net),
                    "width": net.spec.width, "prefilter_sigma_px": net.spec.prefilter_sigma_px,
                    "enc1_int8_weights": net.spec.enc1_int8_weights,
                    "fp32_ops": graph_summary(fp32), "equalisation": eq}
    if "qat" in blob:  # a quantisation-aware fine-tune (efn-pilot qat) made these weights: the card says so
        report["qat"] = blob["qat"]
    if "average_of" in blob:  # efn-pilot average made these weights from several checkpoints
        report["average_of"] = blob["average_of"]
    frames = _test_frames(seed + 1000, 2, (176, 240))
    report["fp32_max_abs_diff_px"] = verify_fp32(net, fp32, frames)
    report["fp32_max_abs_diff_px_480x352"] = verify_fp32(net, fp32, _test_frames(seed + 1001, 1, (352, 480)))
    report["int8"] = quantize_best(fp32, out_dir / INT8_NAME, calib_frames=calib_frames, seed=seed, methods=methods,
                                  activations=activations, flow_range_px=flow_range_px, flow_tail=flow_tail)
    graph_summary(out_dir / INT8_NAME)
    if tflite:
        from .tflite_export import convert_tflite

        report["tflite"] = convert_tflite(weights_nhwc(net), out_dir / TFLITE_NAME, calib_frames=calib_frames,
                                          seed=seed, fp32_onnx=fp32)
    return report


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="efn-pilot export", description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", type=Path, default=Path("models/checkpoint-fp16.pt"))
    ap.add_argument("--out-dir", type=Path, default=Path("models"))
    ap.add_argument("--calib-frames", type=int, default=64, help="calibration pairs (generator + video)")
    ap.add_argument("--methods", default=",".join(METHODS),
                    help="int8 calibration methods to compare by EPE (comma list): minmax, entropy, percentile "
                         "(99.999) or percentile-P (90 <= P < 100)")
    ap.add_argument("--activations", choices=("uint8", "int8"), default="uint8",
                    help="ONNX activation type: uint8 (U8S8, fastest in onnxruntime on x86) or int8 (S8S8)")
    ap.add_argument("--flow-range-px", type=float, default=0.0,
                    help="fixed int8 range +-PX for the flow tensors of the ONNX int8 file (1-1000; default 0 = "
                         "calibrated, which clips at about +-34 px; 64 measured: FlyingChairs -0.1 to -0.3%%, "
                         "Yosemite +1-2%% at step 82500)")
    ap.add_argument("--flow-tail", choices=FLOW_TAILS, default="float",
                    help="the ONNX int8 file's flow tail (coarse head, upsamplings, adds): float (default; int8 "
                         "flow deviation from fp32 -28%%, efn_pilot/model/quantize.py) or int8 (all-integer, the "
                         "files before it; needed with --flow-range-px)")
    ap.add_argument("--no-tflite", action="store_true", help="skip the TFLite conversion (needs tensorflow-cpu)")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--report", type=Path, default=None, help="write the export report JSON here")
    ap.add_argument("--eval-report", type=Path, action="append", default=None,
                    help="an `efn-pilot eval --report` JSON whose per-dataset EPE/FPS go into the model card; "
                         "repeat it for several (e.g. flow-dev and the held-out stereo pairs)")
    ap.add_argument("--no-equalise", action="store_true",
                    help="skip the enc1 -> enc2 activation equalisation (model/equalize.py): the files of exports "
                         "before it")
    ap.add_argument("--no-card", action="store_true", help="do not (re)write OUT_DIR/edgeflownet.yaml")
    ap.add_argument("--tflite-only", action="store_true",
                    help="re-convert only the TFLite file from the checkpoint (the ONNX files in OUT_DIR stay; its "
                         "fp32 ONNX is the reference): updates the card's and the --report JSON's tflite entry")
    ap.add_argument("--coarse-tflite", action="store_true",
                    help="only write OUT_DIR/edgeflownet-int8-b1.tflite: OUT_DIR's TFLite file with input batch 1, "
                         "every weight and quantisation the same (checked output byte for byte), for the coarse pass "
                         "on an EdgeTPU (perception.coarse_pass; compile it together with the batch-4 file). Reads no "
                         "checkpoint and changes nothing else")
    a = ap.parse_args(argv)
    if a.coarse_tflite:
        return _coarse_tflite(a)
    _check_arguments(a)
    eval_measured = read_eval_reports(a.eval_report) if a.eval_report else None
    torch.set_num_threads(2)
    if a.tflite_only:
        return _tflite_only(a, argv if argv is not None else sys.argv[1:], eval_measured)
    methods = tuple(m.strip() for m in a.methods.split(",") if m.strip())
    for m in methods:
        parse_method(m)  # a bad name is an error before the export starts
    if a.flow_range_px and not 1.0 <= a.flow_range_px <= 1000.0:
        print(f"error: --flow-range-px {a.flow_range_px}: allowed 1-1000 px, or 0 for calibrated", file=sys.stderr)
        return 2
    if a.flow_range_px and a.flow_tail == "float":
        print(f"error: --flow-range-px {a.flow_range_px} needs --flow-tail int8 (a float tail quantises no flow "
              "tensor)", file=sys.stderr)
        return 2
    _check_outputs(a)
    report = export_all(a.checkpoint, a.out_dir, a.calib_frames, not a.no_tflite, a.seed, methods, a.activations,
                        not a.no_equalise, a.flow_range_px, a.flow_tail)
    text = json.dumps(report, indent=2, default=float)
    if a.report:
        write_text(a.report, text + "\n", "--report")
    print(text)
    if not a.no_card:
        _write_card(a.out_dir / CARD_NAME, report, eval_measured, argv if argv is not None else sys.argv[1:])
    return 0


def _coarse_tflite(a: argparse.Namespace) -> int:
    """--coarse-tflite: the batch-1 copy of OUT_DIR's TFLite file (tflite_export.rebatch_tflite), verified against
    the batch-4 file on generated pairs: every output byte of each item the same, else the copy is removed."""
    from .quantize import generator_pairs
    from ..coarse_fusion import coarse_tflite_path
    from .tflite_export import SHAPE_NHWC, rebatch_tflite, rebatched_mismatch

    if a.tflite_only or a.no_tflite:
        raise ConfigError("--coarse-tflite works alone: it copies OUT_DIR's existing TFLite file "
                          f"({'--tflite-only' if a.tflite_only else '--no-tflite'} given)")
    src = a.out_dir / TFLITE_NAME
    if not src.is_file():
        raise ModelError(f"{src}: no TFLite file to copy (run `efn-pilot export` first, or give --out-dir)")
    dst = coarse_tflite_path(src)
    check_writable_dir(a.out_dir, "--out-dir")
    rebatch_tflite(src, dst, 1)
    pairs = generator_pairs(SHAPE_NHWC[0], a.seed + 1, SHAPE_NHWC[1:3])
    x = np.stack([np.concatenate([p.img1, p.img2], 2) for p in pairs])
    bad = rebatched_mismatch(src, dst, x)
    if bad:
        dst.unlink()
        raise ModelError(f"{dst}: batch-1 copy differs from {src} in {bad} output values; not written")
    print(f"{dst}: batch-1 copy of {src} ({dst.stat().st_size} bytes; outputs identical on {len(pairs)} generated "
          "pairs)\nEdgeTPU: compile both together so they share the parameter cache:\n"
          f"    edgetpu_compiler -s -o {a.out_dir} {src} {dst}")
    return 0


def _check_arguments(a: argparse.Namespace) -> None:
    """ConfigError naming the option whose value the export cannot use, before anything is loaded or written.

    Why here: --calib-frames 0 failed in np.concatenate (ValueError traceback) and a negative --seed in numpy's
    default_rng, both after the checkpoint was loaded."""
    lo, hi = CALIB_FRAMES_RANGE
    if not lo <= a.calib_frames <= hi:
        raise ConfigError(f"--calib-frames {a.calib_frames}: allowed {lo}-{hi}")
    if a.seed < 0:
        raise ConfigError(f"--seed {a.seed}: must be >= 0")


def _check_outputs(a: argparse.Namespace) -> None:
    """--out-dir and --report must be writable before the export: it replaces the model files one by one over
    minutes, and an unwritable --report used to fail after all of them (ConfigError naming the option)."""
    check_writable_dir(a.out_dir, "--out-dir")
    if a.report:
        check_writable(a.report, "--report")


def read_eval_report(path: Path) -> dict:
    """The card's measured.eval section (command and per-dataset numbers) from an `efn-pilot eval --report` JSON.

    Read before the export starts: parsed only when the card was written, a broken file was a JSONDecodeError
    traceback after every model file had been replaced. ConfigError naming --eval-report and the file otherwise.
    """
    try:
        ev = json.loads(Path(path).read_text())
    except OSError as exc:
        raise ConfigError(f"--eval-report {path}: cannot read ({exc.strerror or exc})") from None
    except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError
        raise ConfigError(f"--eval-report {path}: not JSON ({str(exc).splitlines()[0][:120]})") from None
    datasets = ev.get("datasets") if isinstance(ev, dict) else None
    if not isinstance(datasets, dict) or not all(isinstance(d, dict) for d in datasets.values()):
        raise ConfigError(f"--eval-report {path}: not an `efn-pilot eval --report` file (no 'datasets' mapping of "
                          "per-dataset results)")
    return {"command": ev.get("command"), "datasets": {
        name: {k: d[k] for k in EVAL_KEYS if k in d} for name, d in datasets.items()}}


def read_eval_reports(paths: list[Path]) -> dict:
    """Several eval reports -> one card eval section: their datasets together, "command" a list of their commands
    (a string for one report, as before). A dataset name in two reports is a ConfigError naming both files."""
    parts = [(p, read_eval_report(p)) for p in paths]
    if len(parts) == 1:
        return parts[0][1]
    merged: dict = {"command": [m["command"] for _, m in parts], "datasets": {}}
    origin: dict[str, Path] = {}
    for path, m in parts:
        for name, d in m["datasets"].items():
            if name in origin:
                raise ConfigError(f"--eval-report {path}: dataset {name!r} is also in {origin[name]}")
            origin[name] = path
            merged["datasets"][name] = d
    return merged


def _tflite_only(a: argparse.Namespace, argv: list[str], eval_measured: dict | None) -> int:
    """--tflite-only: convert the checkpoint's weights to OUT_DIR's TFLite; patch the existing report and card
    (and the card's eval section from --eval-report, already read: eval_measured)."""
    import yaml

    from .tflite_export import convert_tflite

    if not a.checkpoint.exists():
        raise ModelError(f"{a.checkpoint}: checkpoint not found")
    fp32 = a.out_dir / FP32_NAME
    if not fp32.is_file():
        raise ModelError(f"{fp32}: --tflite-only needs the fp32 ONNX of the same checkpoint in --out-dir")
    _check_outputs(a)
    net, blob, _ = load_for_export(a.checkpoint, a.calib_frames, a.seed, not a.no_equalise)
    step = int(blob.get("step", 0))
    # refuse a report or card of another checkpoint before anything is written
    full = _read_report(a.report) if a.report and a.report.is_file() else {}
    if _is_int(full.get("step", step)) and int(full.get("step", step)) != step:
        raise ModelError(f"{a.report}: report is of step {full.get('step')}, checkpoint is step {step}")
    card = a.out_dir / CARD_NAME
    old = None
    if not a.no_card and card.is_file():
        try:
            old = yaml.safe_load(card.read_text()) or {}
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            raise ModelError(f"{card}: cannot read the existing model card ({str(exc).splitlines()[0]}): "
                             "run the full export") from None
    training = (old or {}).get("training", {}) if isinstance(old, dict) else None
    if not isinstance(training, dict) or not _is_int(training.get("step", step)):
        raise ModelError(f"{card}: the existing model card has no training.step: run the full export")
    if not _is_int(full.get("step", step)):
        raise ModelError(f"{a.report}: the existing report's step is not a whole number: run the full export")
    if int(training.get("step", step)) != step:
        raise ModelError(f"{card}: card is of step {training.get('step')}, checkpoint is step {step}: "
                         "run the full export")
    rep = convert_tflite(weights_nhwc(net), a.out_dir / TFLITE_NAME, calib_frames=a.calib_frames, seed=a.seed,
                         fp32_onnx=fp32)
    rep["command"] = "efn-pilot export " + " ".join(argv)
    rep["step"] = step
    print(json.dumps(rep, indent=2, default=float))
    if a.report:
        full["tflite"] = rep
        write_text(a.report, json.dumps(full, indent=2, default=float) + "\n", "--report")
    if old is not None:
        measured = dict(old.get("measured", {}))
        measured["tflite"] = rep
        if eval_measured is not None:
            measured["eval"] = eval_measured
        _save_card(card, measured, {k: v for k, v in training.items() if k != "command"})
    return 0


def _read_report(path: Path) -> dict:
    """An existing export --report JSON that --tflite-only patches; ConfigError naming it when it is not one."""
    try:
        full = json.loads(path.read_text())
    except OSError as exc:
        raise ConfigError(f"--report {path}: cannot read ({exc.strerror or exc})") from None
    except ValueError as exc:
        raise ConfigError(f"--report {path}: not JSON ({str(exc).splitlines()[0][:120]})") from None
    if not isinstance(full, dict):
        raise ConfigError(f"--report {path}: not an export report (a JSON object)")
    return full


def _write_card(path: Path, report: dict, eval_measured: dict | None, argv: list[str]) -> None:
    """Model card from the export report (+ an eval report's per-dataset numbers, read by read_eval_report)."""
    from .card import training_history

    measured: dict = {"export_command": "efn-pilot export " + " ".join(argv),
                      "fp32_onnx_vs_torch_max_abs_px": report["fp32_max_abs_diff_px"],
                      "int8": report["int8"], "prefilter_sigma_px": report.get("prefilter_sigma_px", 0.0),
                      "enc1_int8_weights": report.get("enc1_int8_weights", False)}
    if "equalisation" in report:
        measured["equalisation"] = report["equalisation"]
    if "tflite" in report:
        measured["tflite"] = report["tflite"]
    if eval_measured is not None:
        measured["eval"] = eval_measured
    training = {"checkpoint": report["checkpoint"], "step": report["step"], "samples": report["samples"],
                "params": report["params"], "width": report["width"],
                "data": training_history(int(report["samples"]))}
    if "qat" in report:
        training["qat"] = report["qat"]
    if "average_of" in report:
        training["weight_average_of"] = report["average_of"]
    _save_card(path, measured, training)


def _save_card(path: Path, measured: dict, training: dict) -> None:
    """card.write_card, with an OSError (full disk, folder gone) as one line naming the card: it comes last."""
    from .card import write_card

    try:
        write_card(path, measured, training)
    except OSError as exc:
        raise ModelError(f"{path}: cannot write the model card ({exc.strerror or exc})") from None


if __name__ == "__main__":
    sys.exit(main())


def _is_int(value: object) -> bool:
    """A whole number as a card or report stores a step (int, or a float such as 117000.0); bool is not."""
    return isinstance(value, int) and not isinstance(value, bool) or isinstance(value, float) and value.is_integer()
