"""`efn-pilot eval`: EPE and FPS per dataset for fp32/int8 ONNX, full frame and 2x2 chunks, beside OpenCV DIS.

One run covers the paper's tables IV-V: full frame and 2x2 chunks with overlap 0/16/32/64 px, for the fp32 and
int8 models, plus DIS fast/medium on grey images. "+coarse" configs add a fifth pass, the whole frame at a chunk's
size, fused with the chunks by the coarse flow's speed (coarse_fusion.py; not the paper's layout). "+refine" configs
add a second chunked pass on frame 1 and frame 2 warped back by the first flow, whose residual is added where the
first flow is fast (warp_refine.py; 2x the network time). "+align" configs move each chunk's frame-2 window by the
chunk's dominant translation (phase correlation) first and add it back (prealign.py; host work, one network pass). Inputs stay at their native resolution (the chunker pads to
the chunk grid, flow comes back at the input size). Output: a table on stdout and a JSON report with per-pair
and per-dataset numbers, the int8-vs-fp32 relative EPE difference, the ratio to DIS medium, and the EPE in
MPI-Sintel's ground-truth speed bands (s0-10, s10-40, s40+ px), which show where the error comes from.
No torch: runs on the flight computer with the runtime dependencies only.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

from .backends import litert_available, make_backend, resolve_model_path
from .chunker import ChunkLayout
from .coarse_fusion import CoarseFusedEstimator, coarse_backend_for
from .estimator import FlowEstimator
from .flow import SPEED_BANDS_PX, endpoint_error, endpoint_error_sums_by_speed, speed_band_masks
from .model.datasets import FlowDataset, detect_datasets
from .outputs import check_writable, write_text
from .prealign import PreAlignment
from .types import ConfigError
from .warp_refine import WarpRefinedEstimator

OVERLAPS_PX = (0, 16, 32, 64)
QUICK_OVERLAPS_PX = (0, 32)
MODEL_FILES = {"fp32": "edgeflownet-fp32.onnx", "int8": "edgeflownet-int8.onnx"}
TFLITE_FILE = "edgeflownet-int8.tflite"
WORK_HW = (352, 480)  # the daemon's operating point: frames resized to 480x352, 2x2 chunks of 240x176
DIS_PRESETS = ("fast", "medium")
REFERENCE = "dis-medium"
SPEED_TABLE_CONFIGS = ("fp32-full", "int8-full", "int8-2x2+0", "int8-2x2+0+align", "int8-2x2+0+coarse", "int8-2x2+0+refine",
                       "int8-2x2+0+coarse+refine", "int8-2x2@480x352", "int8-2x2+align@480x352", "tflite-2x2@480x352", "tflite-2x2+align@480x352", "tflite-2x2+coarse@480x352",
                       "tflite-2x2+refine@480x352", "tflite-2x2+coarse+refine@480x352", "dis-fast", "dis-medium")  # rows of the printed speed-band table, where present

Timer = Callable[[], float]  # monotonic seconds, for the FPS numbers only


@dataclass(frozen=True)
class EvalConfig:
    """One configuration: a backend kind ("onnx", "tflite" or "dis"), its model or preset, the chunk layout.

    work_hw (H, W) px resizes frames like the daemon does (flow is scaled back); None = native resolution.
    """

    name: str
    kind: str
    model: str  # model path for onnx/tflite, preset for dis
    chunks: str = "1x1"
    overlap_px: int = 0
    work_hw: Optional[tuple[int, int]] = None
    coarse: bool = False  # fuse the chunks with a whole-frame pass at a chunk's size (coarse_fusion.py)
    refine: bool = False  # a second chunked pass on frame 2 warped by the first flow (warp_refine.py)
    prealign: bool = False  # each chunk's dominant translation removed before the network (prealign.py)


def default_configs(models_dir: Path, quick: bool = False) -> tuple[list[EvalConfig], dict[str, str]]:
    """All configurations whose model file exists, and {name: reason} for those skipped."""
    configs: list[EvalConfig] = []
    skipped: dict[str, str] = {}
    overlaps = QUICK_OVERLAPS_PX if quick else OVERLAPS_PX
    for prec, fname in MODEL_FILES.items():
        path = models_dir / fname
        names = [f"{prec}-full"] + [f"{prec}-2x2+{d}" for d in overlaps]
        extra = [f"{prec}-2x2+0+coarse", f"{prec}-2x2+0+refine", f"{prec}-2x2+0+align"] + (
            [f"{prec}-2x2+0+coarse+refine"] if prec == "int8" else [])
        if not path.is_file():
            skipped.update({n: f"{path} not found" for n in [*names, *extra]})
            continue
        configs.append(EvalConfig(names[0], "onnx", str(path)))
        configs += [EvalConfig(n, "onnx", str(path), "2x2", d) for n, d in zip(names[1:], overlaps)]
        configs.append(EvalConfig(f"{prec}-2x2+0+coarse", "onnx", str(path), "2x2", 0, coarse=True))
        configs.append(EvalConfig(f"{prec}-2x2+0+refine", "onnx", str(path), "2x2", 0, refine=True))
        configs.append(EvalConfig(f"{prec}-2x2+0+align", "onnx", str(path), "2x2", 0, prealign=True))
        if prec == "int8":
            configs.append(EvalConfig(f"{prec}-2x2+0+coarse+refine", "onnx", str(path), "2x2", 0, coarse=True,
                                      refine=True))
    at = f"@{WORK_HW[1]}x{WORK_HW[0]}"
    variants = {"": (False, False, False), "+coarse": (True, False, False), "+refine": (False, True, False),
                "+coarse+refine": (True, True, False), "+align": (False, False, True)}
    if (models_dir / MODEL_FILES["int8"]).is_file():
        for v, (c, r, al) in variants.items():
            configs.append(EvalConfig(f"int8-2x2{v}{at}", "onnx", str(models_dir / MODEL_FILES["int8"]), "2x2", 0,
                                      WORK_HW, coarse=c, refine=r, prealign=al))
    tfl = models_dir / TFLITE_FILE
    if tfl.is_file() and litert_available():
        for v, (c, r, al) in variants.items():
            configs.append(EvalConfig(f"tflite-2x2{v}{at}", "tflite", str(tfl), "2x2", 0, WORK_HW, coarse=c, refine=r,
                                      prealign=al))
    else:
        why = f"{tfl} not found" if not tfl.is_file() else "ai-edge-litert not installed"
        skipped.update({f"tflite-2x2{v}{at}": why for v in variants})
    configs += [EvalConfig(f"dis-{p}", "dis", p) for p in DIS_PRESETS]
    return configs, skipped


class _Runner:
    """A config made runnable: (H,W,3) u8 x2 -> (H,W,2) px at the input resolution."""

    def __init__(self, cfg: EvalConfig, backends: dict[str, object], threads: int) -> None:
        self.cfg = cfg
        if cfg.kind == "dis":
            self.backend = make_backend(f"dis-{cfg.model}", None, threads)
            self.estimator = None
        else:
            if cfg.model not in backends:  # one session per model file, shared by its layouts
                backends[cfg.model] = make_backend(cfg.kind, cfg.model, threads)
            self.backend = backends[cfg.model]
            layout = ChunkLayout.parse(cfg.chunks, cfg.overlap_px)
            self.estimator = FlowEstimator(self.backend, layout, cfg.work_hw,
                                           prealign=PreAlignment() if cfg.prealign else None)
            if cfg.coarse:
                self.estimator = CoarseFusedEstimator(self.estimator, coarse_backend=coarse_backend_for(self.backend))
            if cfg.refine:
                self.estimator = WarpRefinedEstimator(self.estimator)  # type: ignore[arg-type]

    def __call__(self, img1: np.ndarray, img2: np.ndarray) -> np.ndarray:
        if self.estimator is None:  # DIS: grey, native resolution, no padding
            flow, _ = self.backend.infer(np.concatenate([img1, img2], 2)[None])
            return flow[0]
        flow, _ = self.estimator.estimate(img1, img2)
        return flow


def evaluate(datasets: list[FlowDataset], configs: list[EvalConfig], max_pairs: Optional[int] = None,
             threads: int = 2, timer: Timer = time.perf_counter, log: Callable[[str], None] = print) -> dict:
    """EPE (px) and FPS of every config on every dataset -> report dict (per pair, per dataset, summaries)."""
    backends: dict[str, object] = {}
    runners = [_Runner(c, backends, threads) for c in configs]
    pairs: list[dict] = []
    per_ds: dict[str, dict] = {}
    for ds in datasets:
        samples = ds.samples[:max_pairs] if max_pairs else ds.samples
        epes: dict[str, list[float]] = {c.name: [] for c in configs}
        band_sums = {c.name: {b: [0.0, 0] for b, _, _ in SPEED_BANDS_PX} for c in configs}
        band_pixels = {b: 0 for b, _, _ in SPEED_BANDS_PX}
        secs: dict[str, float] = {c.name: 0.0 for c in configs}
        for i, s in enumerate(samples):
            pair = s.load()
            row: dict = {"dataset": ds.name, "id": s.id, "height": int(pair.img1.shape[0]),
                         "width": int(pair.img1.shape[1]), "epe": {}, "epe_by_speed": {}}
            for b, m in speed_band_masks(pair.flow, pair.valid).items():
                band_pixels[b] += int(m.sum())
            for r in runners:
                try:
                    if i == 0:
                        r(pair.img1, pair.img2)  # warm-up: first run at a new size allocates, keep it out of FPS
                    t0 = timer()
                    flow = r(pair.img1, pair.img2)
                    secs[r.cfg.name] += timer() - t0
                    e = endpoint_error(flow, pair.flow, pair.valid)
                    bands = endpoint_error_sums_by_speed(flow, pair.flow, pair.valid)
                except ConfigError as exc:  # e.g. an overlap too large for a small image: NaN, not a crash
                    row.setdefault("unsupported", {})[r.cfg.name] = str(exc)
                    e = float("nan")
                    bands = {}
                for b, (total, n_px) in bands.items():
                    band_sums[r.cfg.name][b][0] += total
                    band_sums[r.cfg.name][b][1] += n_px
                row["epe_by_speed"][r.cfg.name] = {b: (t / n if n else float("nan")) for b, (t, n) in bands.items()}
                epes[r.cfg.name].append(e)
                row["epe"][r.cfg.name] = e
            pairs.append(row)
            log(f"{ds.name} {s.id}: " + " ".join(f"{k} {v:.3f}" for k, v in row["epe"].items()))
        n = len(samples)
        all_px = sum(band_pixels.values())
        per_ds[ds.name] = {"pairs": n, "epe": {k: _nanmean(v) for k, v in epes.items()},
                           "fps": {k: (n / secs[k] if secs[k] > 0 else float("nan")) for k in secs},
                           "epe_by_speed": {k: {b: (t / c if c else float("nan")) for b, (t, c) in v.items()}
                                            for k, v in band_sums.items()},
                           "speed_share": {b: (c / all_px if all_px else float("nan")) for b, c in band_pixels.items()}}
    for d in per_ds.values():
        d["int8_vs_fp32_rel"] = _int8_vs_fp32(d["epe"])
        ref = d["epe"].get(REFERENCE, float("nan"))
        d["ratio_to_dis_medium"] = {k: (v / ref if ref and np.isfinite(ref) else float("nan"))
                                    for k, v in d["epe"].items()}
    return {"configs": [c.__dict__ for c in configs], "datasets": per_ds, "pairs": pairs}


def to_json(obj: object) -> object:
    """Report -> strict-JSON-safe structure (NaN/inf become null)."""
    if isinstance(obj, dict):
        return {str(k): to_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_json(v) for v in obj]
    if isinstance(obj, (float, np.floating)):
        return float(obj) if np.isfinite(obj) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def _nanmean(v: list[float]) -> float:
    arr = np.asarray(v, float)
    return float(np.nanmean(arr)) if np.isfinite(arr).any() else float("nan")


def _int8_vs_fp32(epe: dict[str, float]) -> dict[str, float]:
    """(EPE int8 - EPE fp32) / EPE fp32 per layout present for both precisions."""
    out = {}
    for name, e8 in epe.items():
        if name.startswith("int8-"):
            e32 = epe.get("fp32-" + name[5:])
            if e32 is not None and e32 > 0:
                out[name[5:]] = (e8 - e32) / e32
    return out


def format_table(report: dict) -> str:
    """Rows = configs, columns = EPE per dataset then FPS per dataset."""
    ds = list(report["datasets"])
    names = [c["name"] for c in report["configs"]]
    width = max([20, *(len(n) + 1 for n in names)])
    head = f"{'config':<{width}}" + "".join(f"{d[:12]:>13}" for d in ds) + "".join(f"{'fps ' + d[:8]:>13}" for d in ds)
    lines = ["EPE px (lower is better); fps = pairs/s at native resolution", head, "-" * len(head)]
    for n in names:
        epe = "".join(f"{report['datasets'][d]['epe'][n]:>13.3f}" for d in ds)
        fps = "".join(f"{report['datasets'][d]['fps'][n]:>13.1f}" for d in ds)
        lines.append(f"{n:<{width}}{epe}{fps}")
    for d in ds:
        rel = report["datasets"][d]["int8_vs_fp32_rel"]
        if rel:
            lines.append(f"{d}: int8 vs fp32 EPE " + ", ".join(f"{k} {100 * v:+.1f}%" for k, v in rel.items()))
    return "\n".join(lines + format_speed_table(report))


def format_speed_table(report: dict) -> list[str]:
    """EPE per ground-truth speed band (pixels pooled over a dataset's pairs) for the main configs."""
    bands = [b for b, _, _ in SPEED_BANDS_PX]
    names = [c["name"] for c in report["configs"] if c["name"] in SPEED_TABLE_CONFIGS]
    lines = []
    width = max([20, *(len(n) + 1 for n in names)])
    for d, rep in report["datasets"].items():
        if "epe_by_speed" not in rep or not names:
            continue
        share = rep["speed_share"]
        lines.append(f"{d}: EPE px by ground-truth speed (share of pixels: "
                     + ", ".join(f"{b} {100 * share[b]:.1f}%" for b in bands) + ")")
        lines.append(f"  {'config':<{width}}" + "".join(f"{b:>10}" for b in bands))
        for n in names:
            lines.append(f"  {n:<{width}}" + "".join(f"{rep['epe_by_speed'][n][b]:>10.2f}" for b in bands))
    return lines


def _datasets_from_args(data: Path, pairs: Optional[Path]) -> list[FlowDataset]:
    if pairs is not None:
        p = pairs if pairs.is_absolute() or pairs.exists() else data / pairs
        return detect_datasets(p)
    return detect_datasets(data)


def fetch_heldout_command(out_dir: Path) -> int:
    """`--fetch-heldout DIR`: build the held-out stereo set; a one-line error and exit 1 when a fetch fails."""
    from .model.heldout_stereo import build_heldout_set
    from .model.photo_bank import PhotoBankError
    try:
        csv_path = build_heldout_set(out_dir)
    except (PhotoBankError, OSError) as exc:
        print(f"error: --fetch-heldout {out_dir}: {exc}", file=sys.stderr)
        return 1
    print(f"next: efn-pilot eval --data {csv_path.parent} --report REPORT.json")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="efn-pilot eval", description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=None,
                    help="a pairs.csv folder, a FlyingChairs2/FlyingThings3D/Sintel/KITTI root, or a folder of them")
    ap.add_argument("--fetch-heldout", type=Path, default=None, metavar="DIR",
                    help="fetch the held-out real stereo pairs (Middlebury stereo from pinned packages, read as flow; "
                         "efn_pilot/model/heldout_stereo.py) into DIR and exit; then run with --data DIR")
    ap.add_argument("--pairs", type=Path, default=None, help="pairs csv (relative to --data if not found)")
    ap.add_argument("--report", type=Path, default=None, help="write the JSON report here")
    ap.add_argument("--models-dir", type=Path, default=None,
                    help="folder of the fp32/int8 ONNX and the TFLite file (default: models/ in the current folder "
                         "if there, else the installed package's, as the daemon finds its model)")
    ap.add_argument("--quick", action="store_true", help="2 pairs per dataset, overlaps 0 and 32 only")
    ap.add_argument("--max-pairs", type=int, default=None, help="at most this many pairs per dataset")
    ap.add_argument("--threads", type=int, default=2, help="inference threads per backend (>= 1)")
    a = ap.parse_args(argv)
    if a.fetch_heldout is not None:
        return fetch_heldout_command(a.fetch_heldout)
    if a.data is None:
        raise ConfigError("--data DIR is required (or --fetch-heldout DIR to build the held-out stereo set)")
    if a.max_pairs is not None and a.max_pairs < 1:
        raise ConfigError(f"--max-pairs {a.max_pairs}: must be >= 1")
    if a.threads < 1:  # ONNX and TFLite quietly ran 0 or -3 as 1 thread: the FPS would be of another setting
        raise ConfigError(f"--threads {a.threads}: must be >= 1")
    if a.report:
        check_writable(a.report, "--report")  # before the evaluation, which can take an hour
    datasets = _datasets_from_args(a.data, a.pairs)
    configs, skipped = default_configs(a.models_dir or resolve_model_path("models"), a.quick)
    for name, why in skipped.items():
        print(f"skip {name}: {why}", file=sys.stderr)
    max_pairs = a.max_pairs or (2 if a.quick else None)
    report = evaluate(datasets, configs, max_pairs, a.threads)
    report["skipped"] = skipped
    report["command"] = "efn-pilot eval " + " ".join(argv if argv is not None else sys.argv[1:])
    print(format_table(report))
    if a.report:
        write_text(a.report, json.dumps(to_json(report), indent=2, allow_nan=False) + "\n", "--report")
    return 0


if __name__ == "__main__":
    sys.exit(main())
