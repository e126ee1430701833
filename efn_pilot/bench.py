"""`efn-pilot bench`: FPS and per-stage latency (chunk, infer, stitch, total, behave, non_infer) per engine x layout.

At 480x352 on one real frame pair (bikes.mp4 frames from the shared data when present, else a generated pair):
onnx fp32 / onnx int8 / tflite int8, each on the full frame (1x352x480) and on 2x2 chunks (4x176x240), beside
OpenCV DIS ultrafast / fast / medium (grey) in the same run; speed column = FPS / FPS of DIS medium.
Missing models are reported as skipped (an error only when no model at all is found). Uses time.perf_counter:
this is a measurement, not flight logic.
"""
from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from .backends import DEFAULT_ONNX, DEFAULT_ONNX_FP32, DEFAULT_TFLITE, DisBackend, OnnxBackend, TfliteBackend
from .backends import litert_available, resolve_model_path
from .chunker import ChunkLayout
from .behaviours import make_behaviour
from .coarse_fusion import CoarseFusedEstimator, coarse_backend_for
from .prealign import PreAlignment
from .warp_refine import WarpRefinedEstimator
from .estimator import FlowEstimator
from .flow import FlowField, Intrinsics, grid_shape
from .types import Backend, Behaviour, ConfigError, EfnError, ModelError, VehicleState

WORK_HW = (352, 480)
LAYOUTS = (("full", ChunkLayout(1, 1, 0)), ("2x2", ChunkLayout(2, 2, 0)),
           ("2x2+coarse", ChunkLayout(2, 2, 0)),  # + the whole frame at a chunk's size, fused (coarse_fusion.py)
           ("2x2+refine", ChunkLayout(2, 2, 0)),  # + a second pass on frame 2 warped by the first flow (warp_refine.py)
           ("2x2+align", ChunkLayout(2, 2, 0)))  # each chunk's dominant translation removed first (prealign.py)
STAGES = ("chunk", "infer", "stitch", "total", "behave", "non_infer")
DEFAULT_GRID_WIDTH_PX = 120  # the daemon's perception.flow_grid_width_px: flow is decoded onto the behaviours' grid
DEFAULT_VIDEO = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "video" / "bikes.mp4"


def synthetic_pair(height: int, width: int, shift_px: tuple[float, float] = (3.0, 2.0),
                   seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Smooth multi-scale random texture and its copy translated by shift_px (x, y): (H,W,3) u8 BGR x2."""
    rng = np.random.default_rng(seed)
    pad = 16
    hh, ww = height + 2 * pad, width + 2 * pad
    tex = np.zeros((hh, ww, 3), np.float32)
    for sigma, weight in ((1.0, 0.3), (3.0, 0.4), (9.0, 0.6)):
        noise = rng.standard_normal((hh, ww, 3)).astype(np.float32)
        tex += weight * cv2.GaussianBlur(noise, (0, 0), sigma) * sigma
    tex = (tex - tex.min()) / max(float(np.ptp(tex)), 1e-6) * 255.0
    dx, dy = shift_px
    crop = np.float32([[1, 0, pad], [0, 1, pad]])
    moved = np.float32([[1, 0, pad - dx], [0, 1, pad - dy]])
    img1 = cv2.warpAffine(tex, crop, (width, height), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
    img2 = cv2.warpAffine(tex, moved, (width, height), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP)
    return np.clip(img1, 0, 255).astype(np.uint8), np.clip(img2, 0, 255).astype(np.uint8)


def load_pair(video: Path | None, hw: tuple[int, int] = WORK_HW) -> tuple[np.ndarray, np.ndarray, str]:
    """Two consecutive video frames resized to hw (H, W) px, else a generated pair; + where it came from."""
    if video is not None and Path(video).is_file():
        cap = cv2.VideoCapture(str(video))
        ok1, f1 = cap.read()
        ok2, f2 = cap.read()
        cap.release()
        if ok1 and ok2:
            size = (hw[1], hw[0])
            return (cv2.resize(f1, size, interpolation=cv2.INTER_AREA),
                    cv2.resize(f2, size, interpolation=cv2.INTER_AREA), f"{Path(video).name} frames 0-1")
    a, b = synthetic_pair(*hw, shift_px=(3.0, 2.0), seed=0)
    return a, b, "generated pair (3, 2) px shift"


def _readable_pair(video: Path) -> bool:
    """True when the file opens and yields two frames (what load_pair needs)."""
    if not Path(video).is_file():
        return False
    cap = cv2.VideoCapture(str(video))
    try:
        return bool(cap.read()[0] and cap.read()[0])
    finally:
        cap.release()


@dataclass(frozen=True)
class Engine:
    """One network engine to benchmark: label, kind ('onnx' | 'tflite'), model file, backend keyword options
    (OnnxBackend opt_level/allow_spinning, TfliteBackend xnnpack) and which LAYOUTS to run (None = all)."""

    label: str
    kind: str
    model: Path
    options: tuple[tuple[str, object], ...] = ()
    layouts: tuple[str, ...] | None = None


def variant_engines(onnx_int8: Path, tflite: Path, onnx_s8: Path | None) -> list[Engine]:
    """--variants: 2x2-only cases that answer which onnxruntime session options / activation type and whether
    XNNPACK are faster (each changes one thing against onnx-int8 / tflite-int8)."""
    two = ("2x2",)
    out = [Engine("ort-opt-basic", "onnx", onnx_int8, (("opt_level", "basic"),), two),
           Engine("ort-opt-extended", "onnx", onnx_int8, (("opt_level", "extended"),), two),
           Engine("ort-spin-off", "onnx", onnx_int8, (("allow_spinning", False),), two),
           Engine("ort-spin-on", "onnx", onnx_int8, (("allow_spinning", True),), two),
           Engine("tflite-no-xnnpack", "tflite", tflite, (("xnnpack", False),), two)]
    if onnx_s8 is not None:
        out.insert(0, Engine("onnx-int8-s8s8", "onnx", onnx_s8, (), two))
    return out


def _percentiles(values_ms: list[float]) -> dict[str, float]:
    v = np.asarray(values_ms, np.float64)
    return {"p50": round(float(np.percentile(v, 50)), 3), "p99": round(float(np.percentile(v, 99)), 3)}


def time_estimator(est: FlowEstimator, img1: np.ndarray, img2: np.ndarray, frames: int, warmup: int,
                   out_hw: tuple[int, int] | None = None, behaviour: Behaviour | None = None) -> dict:
    """Run est on the pair warmup + frames times -> fps and p50/p99 ms per stage.

    out_hw: decode onto that grid, as the daemon does (None = full resolution). behaviour: also time its update
    on each frame's flow ("behave"). non_infer = total - infer + behave: all the per-frame work but inference,
    the daemon bar's quantity. fps counts perception only (total)."""
    intr = Intrinsics.from_hfov(img1.shape[1], img1.shape[0], 90.0)
    image_hw = img1.shape[:2]

    def once(i: int) -> tuple[float, float]:
        t0 = time.perf_counter()
        flow, unc = est.estimate(img1, img2, out_hw=out_hw)
        total = (time.perf_counter() - t0) * 1e3
        behave = 0.0
        if behaviour is not None:
            ff = FlowField(flow, unc, 0.04 * i, 0.04, intr, image_hw=image_hw if flow.shape[:2] != image_hw else None)
            t1 = time.perf_counter()
            behaviour.update(ff, VehicleState(), 0.04 * i)
            behave = (time.perf_counter() - t1) * 1e3
        return total, behave

    for i in range(warmup):
        once(i)
    per_stage: dict[str, list[float]] = {s: [] for s in STAGES}
    for i in range(frames):
        total, behave = once(warmup + i)
        per_stage["total"].append(total)
        per_stage["behave"].append(behave)
        for s in ("chunk", "infer", "stitch"):
            per_stage[s].append(est.last_timings_ms[s])
        per_stage["non_infer"].append(total - est.last_timings_ms["infer"] + behave)
    mean_total_ms = float(np.mean(per_stage["total"]))
    return {"fps": round(1e3 / mean_total_ms, 2), "latency_ms": {s: _percentiles(v) for s, v in per_stage.items()}}


def _backend(engine: Engine, threads: int) -> Backend:
    opts = dict(engine.options)
    if engine.kind == "tflite":
        return TfliteBackend(engine.model, threads, name=engine.label, **opts)  # type: ignore[arg-type]
    return OnnxBackend(engine.model, threads, name=engine.label, **opts)  # type: ignore[arg-type]


def run_bench(engines: list[Engine], frames: int, warmup: int, threads: int, video: Path | None,
              grid_width_px: int = DEFAULT_GRID_WIDTH_PX, mode: str = "free_space") -> dict:
    """Benchmark every engine x layout plus DIS presets -> report dict (results, skipped, pair, settings).

    grid_width_px > 0 decodes the flow onto the behaviours' grid (the daemon's hot path); mode names the
    behaviour timed on every frame ("none" = no behaviour)."""
    img1, img2, pair_desc = load_pair(video)
    grid = grid_shape(*WORK_HW, grid_width_px) if grid_width_px > 0 else None
    out_hw = grid if grid != WORK_HW else None

    def behaviour() -> Behaviour | None:
        return None if mode == "none" else make_behaviour(mode)
    results, skipped = [], []
    found_any = False
    for engine in engines:
        if engine.kind == "tflite" and not litert_available():
            skipped.append({"engine": engine.label, "reason": "ai-edge-litert not installed"})
            continue
        if not engine.model.is_file():
            skipped.append({"engine": engine.label, "reason": f"{engine.model.name} not found"})
            continue
        found_any = True
        backend = _backend(engine, threads)
        for layout_name, layout in LAYOUTS:
            if engine.layouts is not None and layout_name not in engine.layouts:
                continue
            try:
                fine = FlowEstimator(backend, layout, WORK_HW,
                                     prealign=PreAlignment() if layout_name.endswith("+align") else None)
                est = (CoarseFusedEstimator(fine, coarse_backend=coarse_backend_for(backend))
                       if layout_name.endswith("+coarse") else fine)
                if layout_name.endswith("+refine"):
                    est = WarpRefinedEstimator(est)
            except ModelError as exc:
                skipped.append({"engine": engine.label, "layout": layout_name, "reason": str(exc)})
                continue
            batch = fine.chunker_for(*WORK_HW).batch_shape
            row = {"engine": engine.label, "model": engine.model.name, "layout": layout_name,
                   "batch_shape": list(batch), "options": {k: v for k, v in engine.options},
                   "in_place_path": fine._fast_path(fine.chunker_for(*WORK_HW))}
            if isinstance(backend, TfliteBackend):
                row["options"].update(threads=backend.threads, xnnpack=backend.xnnpack)
            row.update(time_estimator(est, img1, img2, frames, warmup, out_hw, behaviour()))
            results.append(row)
    if not found_any:
        raise ModelError("bench found no flow model: " + "; ".join(s["reason"] for s in skipped)
                         + " (pass --model-onnx / --model-tflite)")
    for preset in ("ultrafast", "fast", "medium"):
        est = FlowEstimator(DisBackend(preset), ChunkLayout(1, 1, 0), WORK_HW)
        row = {"engine": f"dis-{preset}", "model": "opencv (grey)", "layout": "full", "batch_shape": [1, *WORK_HW, 6]}
        row.update(time_estimator(est, img1, img2, frames, warmup, out_hw, behaviour()))
        results.append(row)
    ref_fps = next(r["fps"] for r in results if r["engine"] == "dis-medium")
    for r in results:
        r["speed_vs_dis_medium"] = round(r["fps"] / ref_fps, 3)
    return {"work_hw": list(WORK_HW), "flow_out_hw": list(out_hw or WORK_HW), "behaviour": mode,
            "pair": pair_desc, "threads": threads, "frames": frames, "warmup": warmup,
            "opencv": cv2.__version__, "results": results, "skipped": skipped}


def format_table(report: dict) -> str:
    """Report dict -> fixed-width text table (ms as p50/p99)."""
    head = f"{'engine':<16} {'layout':<10} {'batch':<12} {'fps':>8} " + " ".join(f"{s + ' p50/p99':>17}" for s in STAGES)
    out = report.get("flow_out_hw", report["work_hw"])
    lines = [f"bench at {report['work_hw'][1]}x{report['work_hw'][0]}, flow out {out[1]}x{out[0]}, behaviour "
             f"{report.get('behaviour', 'none')}, {report['threads']} threads, {report['frames']} frames "
             f"({report['warmup']} warm-up), pair: {report['pair']}", head + "  x DIS-med"]
    for r in report["results"]:
        cells = " ".join(f"{r['latency_ms'][s]['p50']:>8.2f}/{r['latency_ms'][s]['p99']:<8.2f}" for s in STAGES)
        batch = "x".join(str(d) for d in r["batch_shape"][:3])
        lines.append(f"{r['engine']:<16} {r['layout']:<10} {batch:<12} {r['fps']:>8.1f} {cells} "
                     f"{r['speed_vs_dis_medium']:>9.2f}")
    for s in report["skipped"]:
        lines.append(f"skipped {s['engine']}{' ' + s['layout'] if 'layout' in s else ''}: {s['reason']}")
    return "\n".join(lines)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one-line error through the CLI instead of argparse's exit
        exc = ConfigError(f"bench: {message}")
        exc.exit_code = 2  # type: ignore[attr-defined]
        raise exc


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="efn-pilot bench", description=__doc__.splitlines()[0])
    p.add_argument("--model-onnx", default=DEFAULT_ONNX, help="int8 (QDQ) ONNX model")
    p.add_argument("--model-onnx-fp32", default=DEFAULT_ONNX_FP32, help="fp32 ONNX model (skipped when absent)")
    p.add_argument("--model-tflite", default=DEFAULT_TFLITE, help="full-integer TFLite model")
    p.add_argument("--frames", type=int, default=100, help="timed frames per case")
    p.add_argument("--warmup", type=int, default=10, help="untimed frames per case first")
    p.add_argument("--threads", type=int, default=2, help="backend intra-op threads")
    p.add_argument("--video", type=Path, default=None,
                   help="video whose first two frames are used (default: the shared bikes.mp4 if present, else a "
                        "generated pair)")
    p.add_argument("--report", type=Path, default=None, help="write the report JSON here")
    p.add_argument("--variants", action="store_true",
                   help="also 2x2 runs of onnxruntime session options, the S8S8 model and LiteRT without XNNPACK")
    p.add_argument("--model-onnx-s8", type=Path, default=None,
                   help="int8 ONNX exported with --activations int8 (S8S8), compared under --variants")
    p.add_argument("--grid-width", type=int, default=DEFAULT_GRID_WIDTH_PX,
                   help="decode the flow onto the behaviours' grid of about this width, px, as the daemon does "
                        "(perception.flow_grid_width_px); 0 = full 480x352 flow")
    p.add_argument("--mode", default="free_space", choices=("free_space", "gap", "dodge", "none"),
                   help="behaviour timed on every frame's flow (the behave and non_infer columns)")
    p.add_argument("--note", default="", help="free text stored in the report (e.g. the machine's load)")
    p.add_argument("--only", default="", help="comma list of engine labels to run (default: all)")
    return p


def main(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    if args.frames < 1 or args.warmup < 0 or args.threads < 1:
        raise ConfigError(f"bench: --frames {args.frames} must be >= 1, --warmup {args.warmup} >= 0, "
                          f"--threads {args.threads} >= 1")
    engines = [Engine("onnx-fp32", "onnx", resolve_model_path(args.model_onnx_fp32)),
               Engine("onnx-int8", "onnx", resolve_model_path(args.model_onnx)),
               Engine("tflite-int8", "tflite", resolve_model_path(args.model_tflite))]
    if args.variants:
        engines += variant_engines(engines[1].model, engines[2].model,
                                   resolve_model_path(args.model_onnx_s8) if args.model_onnx_s8 else None)
    if args.only:
        keep = {x.strip() for x in args.only.split(",") if x.strip()}
        unknown = sorted(keep - {e.label for e in engines})
        if unknown:
            raise ConfigError(f"bench: --only {', '.join(unknown)}: no such engine; allowed: "
                              f"{', '.join(e.label for e in engines)} (DIS always runs as the baseline)")
        engines = [e for e in engines if e.label in keep]
    video = args.video
    if video is not None and not _readable_pair(video):
        raise ConfigError(f"bench: --video {video}: missing or has fewer than two readable frames")
    if video is None and DEFAULT_VIDEO.is_file():
        video = DEFAULT_VIDEO
    if args.grid_width < 0:
        raise ConfigError(f"bench: --grid-width {args.grid_width} must be >= 0 (0 = full resolution)")
    report = run_bench(engines, args.frames, args.warmup, args.threads, video, args.grid_width, args.mode)
    if args.note:
        report["note"] = args.note
    print(format_table(report))
    if args.report:
        try:
            args.report.parent.mkdir(parents=True, exist_ok=True)
            args.report.write_text(json.dumps(report, indent=2))
        except OSError as exc:
            raise EfnError(f"{args.report}: cannot write report ({exc.strerror})") from None
        print(f"wrote {args.report}")
    return 0
