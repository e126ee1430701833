"""`efn-pilot sim`: closed-loop trials of the real daemon loop against the built-in simulator -> report JSON.

Each trial builds a SimSource (scene by seed + simulated ArduCopter on a free loopback port) and runs
efn_pilot.pilot.build_pilot(...) in-process over real MAVLink until the world is done. Metrics follow the
paper: SR (success rate), PLI (path length / straight collision-free path - 1, successful trials), DR (share
of the behaviour's detections whose region_mask or bbox has IoU > 0.5 with the true mask), collisions,
minimum clearance (m) and perception latency (wall ms). `--camera-only --mavlink URL` instead renders what
the camera of a real autopilot (ArduPilot SITL) would see and lets the daemon fly it.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path
from typing import Any, Callable, Optional

import cv2
import numpy as np

from ..daemon_cli import positive_seconds
from ..outputs import check_writable, write_text
from ..types import ConfigError, Frame, Mode, Perception
from .scenes import SCENARIOS

MODE_OF = {"static": Mode.FREE_SPACE, "gap": Mode.GAP, "dodge": Mode.DODGE}
BACKENDS = ("onnx", "tflite", "gt", "dis")
MIN_MASK_PX = 20  # a true mask smaller than this is not a detection opportunity
IOU_HIT = 0.5


class TimedPerception:
    """Wraps a Perception: wall latency per call (ms) and the true mask of the frame the flow lives on."""

    def __init__(self, inner: Perception, timer: Callable[[], float] = time.perf_counter) -> None:
        self.inner, self.timer = inner, timer
        self.name = getattr(inner, "name", "perception")
        self.latencies_ms: list[float] = []
        self.last_true_mask: Optional[np.ndarray] = None
        self.calls = 0
        self.epe_px: list[float] = []  # per frame: flow error against the simulator's exact flow (see grid_epe_px)
        self.target_flow: list[TargetFlow] = []  # per frame with the target in view (see target_flow)

    @property
    def estimator(self) -> Any:
        return getattr(self.inner, "estimator", None)

    @property
    def last_timings_ms(self) -> Any:
        return getattr(self.inner, "last_timings_ms", None)

    def perceive(self, prev: Frame, cur: Frame) -> Any:
        t0 = self.timer()
        out = self.inner.perceive(prev, cur)
        self.latencies_ms.append((self.timer() - t0) * 1e3)
        self.last_true_mask = prev.meta.get("true_mask")  # forward flow lives on the earlier frame's pixels
        self.calls += 1
        gt = cur.meta.get("gt_flow")
        if (gt is not None and getattr(out, "flow", None) is not None
                and cur.meta.get("gt_from_seq", prev.seq) == prev.seq):
            exact = exact_on_grid(gt, cur.meta.get("gt_valid"), out.flow.shape[:2])  # once for both scores
            e = _grid_epe(out.flow, exact)
            if e is not None:
                self.epe_px.append(e)
            if self.last_true_mask is not None:
                o = _target_flow(out.flow, exact, self.last_true_mask)
                if o is not None:
                    self.target_flow.append(o)
        return out


@dataclasses.dataclass(frozen=True)
class TargetFlow:
    """One frame's flow on the target's grid cells (the true mask: the thrown object in dodge, the obstacles in
    static, what is seen through the gap in gap): end-point error px, and the target's motion against the rest of
    the frame, estimated over true (1 = all of it, < 1 = the flow shrank it: what dodge's residual threshold sees)."""

    epe_px: float
    motion_ratio: float
    cells: int


TARGET_MIN_CELLS = 2  # grid cells at least half covered by the target before a frame counts


def target_flow(flow_px: np.ndarray, gt_px: np.ndarray, gt_valid: Optional[np.ndarray],
                true_mask: np.ndarray) -> Optional[TargetFlow]:
    """Flow on the cells of the flow grid that the target's true (H,W) mask covers by at least half -> TargetFlow.

    The motion is the target cells' mean flow minus the median flow of the valid cells outside them, for the
    estimate and the exact flow alike (the ratio projects the estimate onto the true motion); None when the target
    covers fewer than TARGET_MIN_CELLS cells or barely moves against the rest (exact motion under 0.05 px).
    Why: the whole-frame EPE is dominated by the background; a thrown ball is a few dozen cells, and a network
    whose flow is better on average can still shrink it below dodge's detection threshold (seeds 31 and 45)."""
    return _target_flow(flow_px, exact_on_grid(gt_px, gt_valid, flow_px.shape[:2]), true_mask)


def _target_flow(flow_px: np.ndarray, exact: tuple[np.ndarray, np.ndarray], true_mask: np.ndarray) -> Optional[TargetFlow]:
    gt, cells = exact
    gh, gw = cells.shape
    mask = np.asarray(true_mask, np.float32)
    if mask.shape != (gh, gw):
        mask = cv2.resize(mask, (gw, gh), interpolation=cv2.INTER_AREA)
    est = np.asarray(flow_px, np.float32)
    valid = cells & np.isfinite(est).all(axis=-1)
    obj, bg = valid & (mask >= 0.5), valid & (mask < 0.01)
    if int(obj.sum()) < TARGET_MIN_CELLS or not bg.any():
        return None
    true_motion = gt[obj].mean(axis=0) - np.median(gt[bg], axis=0)
    est_motion = est[obj].mean(axis=0) - np.median(est[bg], axis=0)
    true_px = float(np.hypot(*true_motion))
    if true_px < 0.05:
        return None
    return TargetFlow(float(np.linalg.norm(est[obj] - gt[obj], axis=-1).mean()),
                      float(np.dot(est_motion, true_motion) / (true_px * true_px)), int(obj.sum()))


def grid_epe_px(flow_px: np.ndarray, gt_px: np.ndarray, gt_valid: Optional[np.ndarray]) -> Optional[float]:
    """Mean end-point error (image px) of a flow array on its own grid against the exact (H,W,2) flow.

    The exact flow is box-averaged onto the estimate's grid (the daemon's perception hands the behaviours a
    pooled field), counting only grid cells whose pixels are all valid; None when no cell is.
    Why here: it says how much of a trial's outcome is the flow's error, in the domain the vehicle flies in."""
    return _grid_epe(flow_px, exact_on_grid(gt_px, gt_valid, flow_px.shape[:2]))


def exact_on_grid(gt_px: np.ndarray, gt_valid: Optional[np.ndarray],
                  grid_hw: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The exact (H,W,2) flow box-averaged onto a (gh,gw) flow grid, and the (gh,gw) bool cells whose pixels are
    all valid: what grid_epe_px and target_flow score against."""
    gh, gw = grid_hw
    gt = np.nan_to_num(np.asarray(gt_px, np.float32))
    ok = np.ones(gt.shape[:2], np.float32) if gt_valid is None else np.asarray(gt_valid, np.float32)
    if gt.shape[:2] != (gh, gw):
        gt = cv2.resize(gt, (gw, gh), interpolation=cv2.INTER_AREA)
        ok = cv2.resize(ok, (gw, gh), interpolation=cv2.INTER_AREA)
    return gt, ok > 0.999


def _grid_epe(flow_px: np.ndarray, exact: tuple[np.ndarray, np.ndarray]) -> Optional[float]:
    gt, cells = exact
    if not cells.any():
        return None
    err = np.linalg.norm(np.asarray(flow_px, np.float32) - gt, axis=-1)[cells]
    return float(err.mean()) if np.isfinite(err).all() else None


def predicted_mask(debug: dict, shape: tuple[int, int]) -> Optional[np.ndarray]:
    """The behaviour's region_mask (resized to shape) or bbox (x0,y0,x1,y1) px as an (H,W) bool mask; None if none."""
    m = debug.get("region_mask")
    if m is not None:
        m = np.asarray(m).astype(bool)
        if m.shape != shape:
            m = cv2.resize(m.astype(np.uint8), (shape[1], shape[0]), interpolation=cv2.INTER_NEAREST) > 0
        return m
    box = debug.get("bbox")
    if box is not None:
        x0, y0, x1, y1 = (int(round(float(v))) for v in box)
        out = np.zeros(shape, bool)
        out[max(y0, 0):max(y1, 0), max(x0, 0):max(x1, 0)] = True
        return out
    return None


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 0.0


@dataclasses.dataclass
class DetectionStats:
    """Per-trial detection counts: frames with a visible target, predictions, predictions with IoU > 0.5, and
    when (trial frame index) the target was first visible, first predicted, and the behaviour first dodged.

    Why the frame indices: two weight files with the same counts per trial failed different dodge trials; a
    late first detection, not a rarer one, is what loses such a trial."""

    visible: int = 0
    predicted: int = 0
    hits: int = 0
    ious: list = dataclasses.field(default_factory=list)
    first_visible_frame: Optional[int] = None
    first_prediction_frame: Optional[int] = None
    dodge_frame: Optional[int] = None

    def add(self, true_mask: Optional[np.ndarray], debug: dict, frame: Optional[int] = None) -> None:
        if self.dodge_frame is None and debug.get("state") == "dodge":
            self.dodge_frame = frame
        if true_mask is None or true_mask.sum() < MIN_MASK_PX:
            return
        self.visible += 1
        if self.first_visible_frame is None:
            self.first_visible_frame = frame
        pred = predicted_mask(debug, true_mask.shape)
        if pred is None or not pred.any():
            return
        if self.first_prediction_frame is None:
            self.first_prediction_frame = frame
        v = iou(pred, true_mask)
        self.predicted += 1
        self.ious.append(v)
        self.hits += int(v > IOU_HIT)


def _pctl(values: list[float], q: float) -> Optional[float]:
    return float(np.percentile(values, q)) if values else None


def _clean(v: Any) -> Any:
    """JSON-safe: inf/nan -> None, numpy scalars -> Python."""
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return float(v) if math.isfinite(float(v)) else None
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def make_trial_perception(backend: str, cfg: Any) -> Perception:
    """--backend -> Perception: gt from the simulator, else the estimator path with that backend."""
    if backend == "gt":
        from .gt_perception import GroundTruthPerception

        return GroundTruthPerception()
    from ..estimator import make_perception
    from ..flow import Intrinsics

    cam = cfg.camera
    return make_perception(cfg.perception, Intrinsics.from_hfov(cam.width, cam.height, cam.hfov_deg))


def run_trial(cfg: Any, scenario: str, seed: int, perception: Perception, video: Optional[str] = None,
              lockstep_wait_s: float = 0.03, time_limit_s: Optional[float] = None) -> dict[str, Any]:
    """One closed-loop trial of the real daemon loop -> record dict (metrics, detection, latency)."""
    from ..pilot import build_pilot
    from .source import SimSource

    source = SimSource(scenario, seed, cam=cfg.camera, lockstep_wait_s=lockstep_wait_s, time_limit_s=time_limit_s,
                       quad=cfg.sim_vehicle)
    trial_cfg = cfg.replace(source=f"sim:{scenario}?seed={seed}")
    if video:
        trial_cfg = trial_cfg.replace(logging=dataclasses.replace(cfg.logging, viz_path=video))
    timed = TimedPerception(perception)
    pilot = build_pilot(trial_cfg, clock=source.clock, source=source, perception=timed)
    det = DetectionStats()
    max_frames = int((source.scene.time_limit_s + 2.0) * source.fps) + 10
    frames = 0
    t_wall = time.perf_counter()
    try:
        pilot.start()
        while frames < max_frames:
            calls = timed.calls
            if not pilot.step():
                break
            frames += 1
            if timed.calls > calls:
                det.add(timed.last_true_mask, dict(getattr(pilot.behaviour, "debug", {}) or {}), frames)
    finally:
        pilot.shutdown()
    m = source.world.metrics()
    res = pilot.result
    return _clean({
        "scenario": scenario, "seed": seed, "mode": cfg.mode.value, "backend": timed.name,
        **m.as_dict(), "frames": frames, "sim_fps": source.fps,
        "detection": {"visible_frames": det.visible, "predictions": det.predicted, "hits": det.hits,
                      "dr": det.hits / det.predicted if det.predicted else None,
                      "mean_iou": float(np.mean(det.ious)) if det.ious else None,
                      "first_visible_frame": det.first_visible_frame,
                      "first_prediction_frame": det.first_prediction_frame, "dodge_frame": det.dodge_frame},
        "flow_epe_px": {"n": len(timed.epe_px), "p50": _pctl(timed.epe_px, 50),
                        "mean": float(np.mean(timed.epe_px)) if timed.epe_px else None},
        "target_flow": {"frames": len(timed.target_flow),
                        "epe_px_mean": float(np.mean([o.epe_px for o in timed.target_flow])) if timed.target_flow else None,
                        "motion_ratio_mean": (float(np.mean([o.motion_ratio for o in timed.target_flow]))
                                              if timed.target_flow else None)},
        "perception_ms": {"n": len(timed.latencies_ms), "p50": _pctl(timed.latencies_ms, 50),
                          "p99": _pctl(timed.latencies_ms, 99), "mean": float(np.mean(timed.latencies_ms)) if timed.latencies_ms else None},
        "sent_setpoints": res.sent_setpoints, "holds": res.holds, "faults": res.faults,
        "final_health": res.final_health, "wall_s": time.perf_counter() - t_wall, "scene": source.scene.info,
    })


def summarise(records: list[dict[str, Any]]) -> dict[str, Any]:
    """Per-trial records -> SR, PLI, DR, collisions, clearance, latency."""
    n = len(records)
    ok = [r for r in records if r["success"]]
    plis = [r["path_length_increase"] for r in ok if r.get("path_length_increase") is not None]
    preds = sum(r["detection"]["predictions"] for r in records)
    hits = sum(r["detection"]["hits"] for r in records)
    clear = [r["min_clearance_m"] for r in records if r["min_clearance_m"] is not None]
    lat = [r["perception_ms"]["p50"] for r in records if r["perception_ms"]["p50"] is not None]
    epe = [r["flow_epe_px"]["mean"] for r in records if (r.get("flow_epe_px") or {}).get("mean") is not None]
    obj = [r["target_flow"] for r in records if (r.get("target_flow") or {}).get("frames")]
    return _clean({
        "trials": n, "successes": len(ok), "sr": len(ok) / n if n else None,
        "pli": float(np.mean(plis)) if plis else None, "dr": hits / preds if preds else None,
        "detections": preds, "collisions": sum(1 for r in records if r["collided"]),
        "timeouts": sum(1 for r in records if r["timed_out"]),
        "min_clearance_m": min(clear) if clear else None, "mean_min_clearance_m": float(np.mean(clear)) if clear else None,
        "perception_ms_p50": float(np.median(lat)) if lat else None,
        "flow_epe_px_mean": float(np.mean(epe)) if epe else None,
        "target_epe_px_mean": float(np.mean([o["epe_px_mean"] for o in obj])) if obj else None,
        "target_motion_ratio_mean": float(np.mean([o["motion_ratio_mean"] for o in obj])) if obj else None,
    })


def _fmt(v: Any, spec: str = ".2f") -> str:
    return "-" if v is None else format(v, spec) if isinstance(v, float) else str(v)


def results_table(records: list[dict[str, Any]], summary: dict[str, Any]) -> str:
    head = f"{'trial':>5} {'seed':>5} {'ok':>3} {'collision':<12} {'time_s':>7} {'path_m':>7} {'PLI':>6} {'clear_m':>7} {'DR':>5} {'perc_ms':>7}"
    lines = [head, "-" * len(head)]
    for i, r in enumerate(records):
        lines.append(f"{i:>5} {r['seed']:>5} {'yes' if r['success'] else 'no':>3} {r['collided_with'] or '-':<12} "
                     f"{_fmt(r['elapsed_s']):>7} {_fmt(r['path_length_m']):>7} {_fmt(r['path_length_increase']):>6} "
                     f"{_fmt(r['min_clearance_m']):>7} {_fmt(r['detection']['dr']):>5} {_fmt(r['perception_ms']['p50'], '.1f'):>7}")
    s = summary
    lines.append("-" * len(head))
    lines.append(f"SR {_fmt(s['sr'])} ({s['successes']}/{s['trials']})  PLI {_fmt(s['pli'])}  DR {_fmt(s['dr'])} "
                 f"({s['detections']} detections)  collisions {s['collisions']}  min clearance {_fmt(s['min_clearance_m'])} m  "
                 f"perception p50 {_fmt(s['perception_ms_p50'], '.1f')} ms  flow EPE {_fmt(s.get('flow_epe_px_mean'))} px")
    if s.get("target_epe_px_mean") is not None:
        lines.append(f"target (true mask): flow EPE {_fmt(s['target_epe_px_mean'])} px, motion as estimated / true "
                     f"{_fmt(s['target_motion_ratio_mean'])}")
    return "\n".join(lines)


def _progress(i: int, n: int, text: str) -> None:
    width = 24
    done = int(width * i / max(n, 1))
    sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {i}/{n} {text:<40}")
    if i == n:
        sys.stderr.write("\n")
    sys.stderr.flush()


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="efn-pilot sim", description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", choices=SCENARIOS, default="dodge")
    ap.add_argument("--trials", type=int, default=5, help="number of trials (seeds K, K+1, ...)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the first trial")
    ap.add_argument("--backend", choices=BACKENDS, default="gt", help="gt = the simulator's exact flow")
    ap.add_argument("--chunks", default=None, help="chunk grid RxC for onnx/tflite (e.g. 2x2, 1x1)")
    ap.add_argument("--report", type=Path, default=None, help="write per-trial records + summary JSON here")
    ap.add_argument("--video", default=None, help="debug video (frame | flow); trial index appended when > 1")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--params", action="append", default=[], type=Path, help="extra params file (merged last)")
    ap.add_argument("--width", type=int, default=None, help="rendered camera width (px)")
    ap.add_argument("--height", type=int, default=None, help="rendered camera height (px)")
    ap.add_argument("--fps", type=float, default=None, help="simulated camera rate (Hz)")
    ap.add_argument("--time-limit", type=positive_seconds, default=None, help="cap each trial's simulated time (s, > 0)")
    ap.add_argument("--camera-only", action="store_true", help="render for a real autopilot's pose (needs --mavlink)")
    ap.add_argument("--mavlink", default=None, help="with --camera-only: the autopilot's MAVLink URL")
    ap.add_argument("--max-seconds", type=positive_seconds, default=None,
                    help="with --camera-only: stop after this long (s, > 0)")
    return ap


def load_trial_config(args: argparse.Namespace) -> Any:
    """Params files for the scenario's mode + simulator defaults + the user's --set (last wins)."""
    from ..config import load_config, standard_param_files

    mode = MODE_OF[args.scenario]
    sets = [f"mode={mode.value}", f"source=sim:{args.scenario}", "logging.log_dir=", "mavlink.setpoint_rate_hz=100",
            "mavlink.telemetry_rate_hz=100"]  # every frame gets a setpoint and fresh rates
    if args.backend != "gt":
        sets.append(f"perception.backend={args.backend}")
    if args.chunks:
        sets.append(f"perception.chunks={args.chunks}")
    if args.width is not None:  # 0 or less goes to the config check, which names the key and its range
        sets.append(f"camera.width={args.width}")
    if args.height is not None:
        sets.append(f"camera.height={args.height}")
    if args.fps is not None:
        sets.append(f"camera.fps={args.fps}")
    if args.width is None and args.height is None:
        sets += ["camera.width=480", "camera.height=352"]
    if args.camera_only and args.mavlink:
        sets.append(f"mavlink.url={args.mavlink}")
    return load_config(standard_param_files(mode, extra=args.params), sets + list(args.overrides))


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.trials < 1:
        raise ConfigError(f"--trials {args.trials}: must be at least 1")
    if args.seed < 0:  # numpy's default_rng refuses negative seeds, deep inside the first trial's scene
        raise ConfigError(f"--seed {args.seed}: must be >= 0")
    cfg = load_trial_config(args)
    if args.report:
        check_writable(args.report, "--report")  # before the trials, not after an hour of them
    if args.camera_only:
        if not args.mavlink:
            raise ConfigError("--camera-only needs --mavlink URL (the autopilot to follow)")
        from .camera_only import run_camera_only

        return run_camera_only(cfg, args.scenario, args.seed, make_trial_perception(args.backend, cfg), args.max_seconds)
    perception = make_trial_perception(args.backend, cfg)
    records: list[dict[str, Any]] = []
    _progress(0, args.trials, f"{args.scenario} x{args.trials} ({args.backend})")
    for i in range(args.trials):
        video = None
        if args.video:
            p = Path(args.video)
            video = str(p if args.trials == 1 else p.with_name(f"{p.stem}-{i}{p.suffix}"))
        rec = run_trial(cfg, args.scenario, args.seed + i, perception, video, time_limit_s=args.time_limit)
        records.append(rec)
        status = "ok" if rec["success"] else f"collision {rec['collided_with']}" if rec["collided"] else "timeout"
        _progress(i + 1, args.trials, f"seed {rec['seed']}: {status}")
    summary = summarise(records)
    print(results_table(records, summary))
    if args.report:
        report = {"scenario": args.scenario, "backend": args.backend, "mode": cfg.mode.value,
                  "camera": {"width": cfg.camera.width, "height": cfg.camera.height, "fps": cfg.camera.fps},
                  "perception": dataclasses.asdict(cfg.perception),
                  "sim_vehicle": dataclasses.asdict(cfg.sim_vehicle) if cfg.sim_vehicle is not None else None,
                  "summary": summary, "trials": records}
        write_text(args.report, json.dumps(_clean(report), indent=2), "--report")
    return 0
