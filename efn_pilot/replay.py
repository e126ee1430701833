"""`efn-pilot replay VIDEO --mavlink URL`: open loop, a recorded video as the camera at its own fps.

Runs the real daemon loop (perception, behaviour, Commander) against any MAVLink endpoint; at the end prints the
counters, RSS at start and end, deadline misses and per-stage p50/p99; --loop replays forever for soak runs.
RSS is also sampled every --rss-every-s seconds: the growth is measured from the first sample after the warm-up
(--rss-warmup-s: model loaded, buffers and allocator pools filled) to the end, which is what "flat" means.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import resource
import sys
import threading
import time
from pathlib import Path
from typing import Any

from .config import load_config, standard_param_files
from .daemon_cli import (EXIT_USAGE, PLATFORMS, SignalStop, _choices, _yaml_quote, positive_count,
                         positive_seconds, run_daemon, setup_logging)
from .outputs import check_writable, write_text
from .pilot import PilotResult
from .types import ConfigError, Mode


def rss_mib() -> float:
    """Resident set size of this process now, MiB (peak RSS where /proc is absent)."""
    try:
        pages = int(Path("/proc/self/statm").read_text().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="efn-pilot replay", description=__doc__.splitlines()[0])
    ap.add_argument("video", help="video file (or image folder) played as the camera")
    ap.add_argument("--mavlink", required=True, metavar="URL", help="MAVLink endpoint, e.g. udpout:127.0.0.1:14550")
    ap.add_argument("--mode", choices=_choices("mode"), default=Mode.FREE_SPACE.value)
    ap.add_argument("--backend", choices=_choices("perception.backend"))
    ap.add_argument("--platform", choices=PLATFORMS)
    ap.add_argument("--loop", action="store_true", help="restart the video at its end (soak run)")
    ap.add_argument("--asap", action="store_true", help="as fast as consumed instead of the video's own fps")
    ap.add_argument("--max-seconds", type=positive_seconds, metavar="S", help="stop after S seconds of video (> 0)")
    ap.add_argument("--max-frames", type=positive_count, metavar="N", help="stop after N frames (>= 1)")
    ap.add_argument("--viz", metavar="OUT.mp4")
    ap.add_argument("--log-dir", metavar="DIR")
    ap.add_argument("--report", metavar="OUT.json", help="write counters and latencies as JSON")
    ap.add_argument("--params", action="append", default=[], metavar="FILE")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    ap.add_argument("--rss-every-s", type=float, default=10.0, metavar="S", help="RSS sampling period")
    ap.add_argument("--rss-warmup-s", type=float, default=30.0, metavar="S",
                    help="RSS growth is measured from the first sample at or after this time")
    return ap


class RssSampler:
    """Background RSS samples [(t_s since start, MiB)] every period_s (a measurement: wall clock is fine)."""

    def __init__(self, period_s: float) -> None:
        self.period_s = max(float(period_s), 0.1)
        self.samples: list[tuple[float, float]] = []
        self._stop = threading.Event()
        self._t0 = time.monotonic()
        self._thread = threading.Thread(target=self._run, name="rss-sampler", daemon=True)

    def __enter__(self) -> "RssSampler":
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def _run(self) -> None:
        while not self._stop.wait(self.period_s):
            self.samples.append((round(time.monotonic() - self._t0, 2), round(rss_mib(), 2)))

    def growth(self, warmup_s: float) -> tuple[float, float]:
        """(RSS after warm-up MiB, growth to the last sample taken while the loop ran %); NaN when the run was
        shorter than the warm-up. The RSS after shutdown (model and buffers released) is not part of it."""
        warm = next((mib for t, mib in self.samples if t >= warmup_s), None)
        if warm is None:
            return math.nan, math.nan
        return warm, (self.samples[-1][1] - warm) / warm * 100.0


def format_stats(result: PilotResult, rss_start: float, rss_end: float, rss_warm: float = math.nan,
                 growth_pct: float = math.nan) -> str:
    """Human summary of a replay: counters, RSS, per-stage p50/p99 ms."""
    lines = [f"frames {result.frames}  perceived {result.perceived}  dropped {result.dropped}  holds {result.holds}"
             f"  deadline misses {result.deadline_misses}  expired setpoints {result.expired_drops}  faults "
             f"{result.faults}  setpoints sent {result.sent_setpoints}  ({result.end_reason}, "
             f"{result.duration_s:.1f} s)",
             f"RSS start {rss_start:.1f} MiB  after warm-up {rss_warm:.1f} MiB  end {rss_end:.1f} MiB  "
             f"growth {growth_pct:+.2f} %"]
    for stage, s in result.stage_ms.items():
        lines.append(f"  {stage:<9} p50 {s['p50']:8.2f} ms  p99 {s['p99']:8.2f} ms  (n {s['n']})")
    return "\n".join(lines)


def _json_safe(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    return obj


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(list(sys.argv[1:] if argv is None else argv))
    overrides = list(args.set) + [
        f"source={_yaml_quote(args.video)}", f"mavlink.url={_yaml_quote(args.mavlink)}",
        f"camera.file_pacing={'asap' if args.asap else 'realtime'}", f"camera.loop={str(args.loop).lower()}"]
    if args.backend:
        overrides.append(f"perception.backend={args.backend}")
    if args.viz:
        overrides.append(f"logging.viz_path={_yaml_quote(args.viz)}")
    if args.log_dir:
        overrides.append(f"logging.log_dir={_yaml_quote(args.log_dir)}")
    try:
        cfg = load_config(standard_param_files(args.mode, args.platform, [Path(p) for p in args.params]), overrides)
        if args.report:
            check_writable(args.report, "--report")  # before the replay: a soak run can last hours
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    setup_logging(cfg.logging.level)
    rss_start = rss_mib()
    box: dict[str, PilotResult] = {}
    stop = threading.Event()
    with SignalStop(stop), RssSampler(args.rss_every_s) as rss:
        code = run_daemon(cfg, stop, max_seconds=args.max_seconds, max_frames=args.max_frames,
                          report=lambda r: box.setdefault("result", r))
    if "result" not in box:
        return code
    rss_end = rss_mib()
    rss_warm, growth_pct = rss.growth(args.rss_warmup_s)
    result = box["result"]
    print(format_stats(result, rss_start, rss_end, rss_warm, growth_pct))
    if args.report:
        data = {"video": args.video, "mode": args.mode, "rss_start_mib": rss_start, "rss_end_mib": rss_end,
                "rss_warm_mib": rss_warm, "rss_growth_pct": growth_pct, "rss_warmup_s": args.rss_warmup_s,
                "rss_samples": rss.samples, "overrides": overrides, **result.to_dict()}
        write_text(args.report, json.dumps(_json_safe(data), indent=2) + "\n", "--report")
    return code
