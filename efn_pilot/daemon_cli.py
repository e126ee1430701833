"""`efn-pilot [run] --mode M --source SRC --mavlink URL ...`: the daemon's edge (args, signals, exit codes).

Param files merge in order: params/default.yaml, params/<mode>.yaml, params/<platform>.yaml, --params FILE...,
then --set section.key=value, then the shortcut options (--source, --mavlink, --backend, ...). The shortcuts
take their choices from the schema. Exit codes: 0 done, 1 runtime failure, 2 bad config/arguments, 3 startup
failure (model, camera, link). First SIGINT/SIGTERM: graceful stop (final hold, close); second: forced exit.
"""
from __future__ import annotations

import argparse
import logging
import math
import os
import signal
import sys
import threading
from pathlib import Path
from types import FrameType
from typing import Any, Callable, Optional

from .config import Config, field_of, load_config, render_yaml, schema_rows, standard_param_files
from .types import ConfigError, EfnError, Mode

EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_STARTUP = 0, 1, 2, 3
EXIT_FORCED = 130
PLATFORMS = ("coral", "sitl")
log = logging.getLogger("efn_pilot.daemon")


def _choices(dotted: str) -> Optional[list[str]]:
    ch = field_of(dotted).metadata.get("choices")
    return [str(c) for c in ch] if ch else None


def positive_seconds(text: str) -> float:
    """argparse type of --max-seconds: a finite number of seconds > 0 (0 or less would end the run unflown)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text}: must be a finite number of seconds > 0")
    return value


def positive_count(text: str) -> int:
    """argparse type of --max-frames: a whole number >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of frames") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text}: must be at least 1 frame")
    return value


def build_parser(prog: str = "efn-pilot run") -> argparse.ArgumentParser:
    """The daemon's options; choices and help of the shortcut options come from the config schema."""
    ap = argparse.ArgumentParser(prog=prog, description="EdgeFlowNet optical flow -> ArduPilot GUIDED setpoints")
    ap.add_argument("--mode", choices=_choices("mode"), help=field_of("mode").metadata["doc"])
    ap.add_argument("--source", help=field_of("source").metadata["doc"])
    ap.add_argument("--mavlink", metavar="URL", help=field_of("mavlink.url").metadata["doc"])
    ap.add_argument("--backend", choices=_choices("perception.backend"),
                    help=field_of("perception.backend").metadata["doc"])
    ap.add_argument("--platform", choices=PLATFORMS, help="add params/<platform>.yaml after the mode file")
    ap.add_argument("--sitl", action="store_true", help="same as --platform sitl (arm + take off in SITL/sim)")
    ap.add_argument("--params", action="append", default=[], metavar="FILE", help="extra params file (repeatable)")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                    help="override one key, value parsed as YAML (repeatable; see --list-params)")
    ap.add_argument("--viz", metavar="OUT.mp4", help=field_of("logging.viz_path").metadata["doc"])
    ap.add_argument("--log-dir", metavar="DIR", help=field_of("logging.log_dir").metadata["doc"])
    ap.add_argument("--max-seconds", type=positive_seconds, metavar="S",
                    help="stop after S seconds (of the source's clock; > 0)")
    ap.add_argument("--max-frames", type=positive_count, metavar="N", help="stop after N frames (>= 1)")
    ap.add_argument("--list-params", action="store_true", help="print every key: default, unit, range, doc")
    ap.add_argument("--print-config", action="store_true", help="print the merged config as documented YAML")
    return ap


def shortcut_overrides(args: argparse.Namespace) -> list[str]:
    """The shortcut options as --set overrides (so they are validated like every other key)."""
    pairs = [("mode", args.mode), ("source", args.source), ("mavlink.url", args.mavlink),
             ("perception.backend", args.backend), ("logging.viz_path", args.viz), ("logging.log_dir", args.log_dir)]
    text_keys = {"source", "mavlink.url", "logging.viz_path", "logging.log_dir"}  # quoted: "0" stays a string
    return [f"{k}={_yaml_quote(v) if k in text_keys else v}" for k, v in pairs if v is not None]


def _yaml_quote(text: str) -> str:
    return "'" + str(text).replace("'", "''") + "'"


def resolve_config(args: argparse.Namespace) -> Config:
    """Merge the param files and overrides in the documented order."""
    platform = "sitl" if args.sitl else args.platform
    extra = [Path(p) for p in args.params]
    overrides = list(args.set) + shortcut_overrides(args)
    mode = args.mode
    if mode is None:  # the mode may come from default.yaml, a --params file or --set
        mode = load_config(standard_param_files(Mode.DODGE, None)[:1] + extra, overrides).mode
    return load_config(standard_param_files(mode, platform, extra), overrides)


class SignalStop:
    """First SIGINT/SIGTERM sets the stop event (graceful); the second forces an immediate exit."""

    def __init__(self, stop: threading.Event, force_exit: Callable[[int], Any] = os._exit) -> None:
        self.stop, self.force_exit, self.count = stop, force_exit, 0
        self._old: dict[int, Any] = {}

    def __enter__(self) -> "SignalStop":
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum: int, _frame: Optional[FrameType]) -> None:
        self.count += 1
        if self.count == 1:
            log.warning("%s: stopping (final hold, close); send again to force", signal.Signals(signum).name)
            self.stop.set()
        else:
            log.error("second %s: forced exit", signal.Signals(signum).name)
            self.force_exit(EXIT_FORCED)

    def __exit__(self, *exc: Any) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)


def setup_logging(level: str) -> None:
    logging.basicConfig(level=getattr(logging, level.upper(), logging.INFO), stream=sys.stderr,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")


def run_daemon(cfg: Config, stop: threading.Event, max_seconds: float | None = None,
               max_frames: int | None = None, report: Callable[[Any], None] | None = None) -> int:
    """Build from config, run until done/stopped; typed startup errors -> EXIT_STARTUP with one line."""
    from .pilot import build_pilot
    from .sdnotify import Notifier

    notifier = Notifier()
    try:
        pilot = build_pilot(cfg, notifier=notifier)
        pilot.start()
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except EfnError as exc:
        print(f"error: startup failed: {exc}", file=sys.stderr)
        return EXIT_STARTUP
    try:
        result = pilot.run(stop=stop, max_frames=max_frames, max_seconds=max_seconds)
    except EfnError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except Exception as exc:  # noqa: BLE001 - a bug: pilot.run's shutdown has already sent the final hold
        log.exception("internal error, the vehicle was sent a final hold: %s: %s", type(exc).__name__, exc)
        print(f"error: internal error ({type(exc).__name__}: {exc}); final hold sent; the log above has the "
              "traceback for a bug report", file=sys.stderr)
        return EXIT_ERROR
    finally:
        notifier.close()
    if report is not None:
        report(result)
    log.info("done (%s): %d frames, %d holds, %d deadline misses, %d setpoints sent", result.end_reason,
             result.frames, result.holds, result.deadline_misses, result.sent_setpoints)
    return EXIT_ERROR if result.end_reason.startswith("source failed") else EXIT_OK


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    if args.list_params:
        for key, default, unit, allowed, doc in schema_rows():
            print(f"{key} = {default!r}  [{unit or '-'}; {allowed}]  {doc}")
        return EXIT_OK
    try:
        cfg = resolve_config(args)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    if args.print_config:
        print(render_yaml(cfg), end="")
        return EXIT_OK
    setup_logging(cfg.logging.level)
    stop = threading.Event()
    with SignalStop(stop):
        return run_daemon(cfg, stop, max_seconds=args.max_seconds, max_frames=args.max_frames)
