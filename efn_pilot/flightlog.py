"""Per-frame flight log (JSON lines) and the paths of a run's logs (flight log, MAVLink tlog)."""
from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any, Mapping, Optional, TextIO

import numpy as np

from .params_schema import param
from .outputs import check_writable_dir
from .types import Command

log = logging.getLogger("efn_pilot.flightlog")


@dataclass(frozen=True)
class LoggingParams:
    """Where a run writes its logs; empty log_dir = no files (stderr log only)."""

    log_dir: str = param("", "folder for flight-*.jsonl and mavlink-*.tlog (empty = none)")
    flight_log: bool = param(True, "write the per-frame JSON-lines flight log into log_dir")
    tlog: bool = param(True, "record outgoing and incoming MAVLink into a .tlog in log_dir")
    viz_path: str = param("", "write a debug video (frame | flow, overlays) to this .mp4 (empty = none)")
    viz_fps: float = param(15.0, "frame rate written into the debug video", "Hz", 1, 120)
    level: str = param("info", "stderr log level", choices=["debug", "info", "warning", "error"])


@dataclass(frozen=True)
class RunPaths:
    """Files of one run; None where that log is off."""

    flight_log: Optional[Path]
    tlog: Optional[Path]


def run_paths(p: LoggingParams, stamp: str | None = None) -> RunPaths:
    """LoggingParams -> this run's file names (timestamped, so restarts never overwrite a log)."""
    if not p.log_dir:
        return RunPaths(None, None)
    folder = check_writable_dir(p.log_dir, "logging.log_dir")  # ConfigError at startup, not in flight
    stamp = stamp or datetime.now().strftime("%Y%m%d-%H%M%S")
    return RunPaths(folder / f"flight-{stamp}.jsonl" if p.flight_log else None,
                    folder / f"mavlink-{stamp}.tlog" if p.tlog else None)


def debug_scalars(debug: Mapping[str, Any]) -> dict[str, Any]:
    """Behaviour debug dict -> the JSON-friendly scalars and short tuples (arrays such as masks are left out)."""
    out: dict[str, Any] = {}
    for key, value in debug.items():
        if isinstance(value, (bool, np.bool_)):
            out[key] = bool(value)
        elif isinstance(value, (int, np.integer)):
            out[key] = int(value)
        elif isinstance(value, (float, np.floating)):
            out[key] = _finite(float(value))
        elif isinstance(value, str):
            out[key] = value
        elif isinstance(value, (tuple, list)) and len(value) <= 8 and all(
                isinstance(v, (int, float, np.integer, np.floating)) for v in value):
            out[key] = [_finite(float(v)) for v in value]
    return out


def _finite(v: float) -> Optional[float]:
    return round(v, 4) if math.isfinite(v) else None


def command_record(cmd: Optional[Command]) -> Optional[dict[str, Any]]:
    """Command -> JSON dict (None stays None)."""
    if cmd is None:
        return None
    vec = lambda t: None if t is None else [_finite(float(x)) for x in t]  # noqa: E731
    return {"vel_frd_m_s": vec(cmd.velocity_frd_m_s), "acc_frd_m_s2": vec(cmd.accel_frd_m_s2),
            "yaw_rate_rad_s": None if cmd.yaw_rate_rad_s is None else _finite(float(cmd.yaw_rate_rad_s)),
            "valid_until_s": _finite(cmd.valid_until_s), "hold": cmd.is_hold, "reason": cmd.reason}


class FlightLog:
    """Appends one JSON object per frame; write errors are logged once and then ignored (never stop flying)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f: Optional[TextIO] = open(self.path, "a", buffering=1)
        self.records = 0

    def write(self, record: Mapping[str, Any]) -> None:
        if self._f is None:
            return
        try:
            self._f.write(json.dumps(record, separators=(",", ":"), default=_json_default) + "\n")
            self.records += 1
        except (OSError, ValueError) as exc:
            log.error("flight log %s: write failed (%s); logging disabled", self.path, exc)
            self.close()

    def close(self) -> None:
        if self._f is not None:
            try:
                self._f.close()
            except OSError:
                pass
            self._f = None


def _json_default(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray) and obj.size <= 16:
        return obj.tolist()
    return str(obj)


def read_flight_log(path: Path) -> list[dict[str, Any]]:
    """All records of a flight log (for tests and analysis)."""
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]
