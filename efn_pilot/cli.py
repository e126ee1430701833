"""Entry point `efn-pilot`: the daemon by default, and the tools as subcommands.

Each subcommand lives in its own module with `main(argv) -> int`, imported lazily so the daemon never pays
for (or needs) another tool's imports; torch is only imported by `train`, `qat`, `export` and `average`.
Library code raises EfnError subclasses; this is the one place that turns them into one line and an exit code.
"""
from __future__ import annotations

import importlib
import os
import sys

from .types import ConfigError, EfnError

EXIT_OK = 0
EXIT_ERROR = 1  # runtime failure
EXIT_USAGE = 2  # bad arguments or config
EXIT_STARTUP = 3  # could not start (model, camera, link)

SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "run": ("efn_pilot.daemon_cli", "the daemon (default when no subcommand is given)"),
    "flow": ("efn_pilot.flow_cli", "optical flow between two images -> .flo (+ colour picture)"),
    "eval": ("efn_pilot.evaluate", "EPE per dataset: fp32/int8, full/chunked, beside OpenCV DIS"),
    "bench": ("efn_pilot.bench", "FPS and per-stage latency of the shipped model beside OpenCV DIS"),
    "sim": ("efn_pilot.sim.trials", "closed-loop trials in the built-in simulator -> report JSON"),
    "replay": ("efn_pilot.replay", "open loop: a recorded video as the camera against a MAVLink endpoint"),
    "maxspeed": ("efn_pilot.behaviours.maxspeed_cli", "the paper's maximum safe speed vs perception latency"),
    "train": ("efn_pilot.model.train", "train EdgeFlowNet (needs the [train] extra)"),
    "export": ("efn_pilot.model.export", "ONNX + int8 + TFLite export of a checkpoint (needs [train])"),
    "qat": ("efn_pilot.model.qat_train", "quantisation-aware fine-tune of a checkpoint before export (needs [train])"),
    "average": ("efn_pilot.model.average", "the uniform weight average of several checkpoints (needs [train])"),
}


def _usage() -> str:
    lines = ["usage: efn-pilot [--mode MODE --source SRC --mavlink URL ...] | efn-pilot SUBCOMMAND ...", ""]
    lines += [f"  {name:<9} {doc}" for name, (_, doc) in SUBCOMMANDS.items()]
    lines += ["", "efn-pilot SUBCOMMAND --help for its options; efn-pilot run --help for the daemon's."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the daemon or a subcommand; a closed stdout (`efn-pilot eval ... | head`) ends it quietly."""
    try:
        return _dispatch(list(sys.argv[1:] if argv is None else argv))
    except BrokenPipeError:
        # The reader went away: point stdout at /dev/null so the interpreter's final flush cannot raise again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_ERROR


def _dispatch(argv: list[str]) -> int:
    if argv and argv[0] in ("-h", "--help"):
        print(_usage())
        return EXIT_OK
    name = argv[0] if argv and argv[0] in SUBCOMMANDS else "run"
    rest = argv[1:] if argv and argv[0] in SUBCOMMANDS else argv
    module_name = SUBCOMMANDS[name][0]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name == "torch":
            print(f"error: efn-pilot {name} needs PyTorch: pip install 'efn-pilot[train]'", file=sys.stderr)
            return EXIT_USAGE
        raise
    try:
        return int(module.main(rest) or 0)
    except EfnError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return getattr(exc, "exit_code", EXIT_USAGE if isinstance(exc, ConfigError) else EXIT_ERROR)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
