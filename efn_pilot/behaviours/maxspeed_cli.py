"""`efn-pilot maxspeed`: the paper's maximum safe speed example, and a V_max vs latency plot (cv2, no matplotlib)."""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import cv2
import numpy as np

from ..types import ConfigError
from .maxspeed import VehicleLimits, actuation_time_s, detections_needed, max_safe_speed_m_s, speed_curve

PAPER_EXAMPLES = (("PWC-Net", 0.9, 0.100), ("EdgeFlowNet", 0.7, 0.010))  # (name, DR, tau_p s)


def example_lines(z_m: float, dr: float, dr_safe: float, limits: VehicleLimits = VehicleLimits()) -> list[str]:
    """The printed report: the paper's two examples at Z, then the requested DR at a few latencies."""
    lines = [f"Z {z_m:g} m, DR_s {dr_safe:g}, A_max {limits.a_max_m_s2:.2f} m/s^2, I {limits.inertia_kg_m2:g} kg m^2, "
             f"M_max {limits.m_max_n_m:g} N m, R_b {limits.body_radius_m:g} m, tau_A {actuation_time_s(limits)*1e3:.1f} ms"]
    for name, e_dr, tau in PAPER_EXAMPLES:
        v = max_safe_speed_m_s(z_m, tau, e_dr, dr_safe, limits)
        lines.append(f"{name:<12} DR {e_dr:g} tau_p {tau*1e3:5.1f} ms  N {detections_needed(e_dr, dr_safe)}  "
                     f"V_max {v:5.1f} m/s")
    lines.append(f"DR {dr:g} (N {detections_needed(dr, dr_safe)}):")
    for tau_ms in (5, 10, 20, 33, 50, 100, 200):
        lines.append(f"  tau_p {tau_ms:4d} ms  V_max {max_safe_speed_m_s(z_m, tau_ms / 1e3, dr, dr_safe, limits):5.1f} m/s")
    return lines


def plot_speed_png(path: Path, z_m: float, dr: float, dr_safe: float, tau_max_ms: float = 200.0,
                   limits: VehicleLimits = VehicleLimits(), size: tuple[int, int] = (800, 500)) -> np.ndarray:
    """Draw V_max (m/s) vs perception latency (ms) for DR (and the paper's two DRs) -> (H,W,3) u8, written to path."""
    w, h = size
    left, right, top, bottom = 70, 20, 40, 60
    img = np.full((h, w, 3), 255, np.uint8)
    taus_ms = np.linspace(1.0, tau_max_ms, 200)
    curves = [(f"DR {dr:g}", dr, (200, 80, 0))] + [(f"DR {d:g} ({n})", d, c) for (n, d, _), c in
                                                   zip(PAPER_EXAMPLES, ((0, 0, 200), (0, 150, 0))) if d != dr]
    vals = [speed_curve(z_m, d, dr_safe, taus_ms / 1e3, limits) for _, d, _ in curves]
    v_top = float(np.ceil(max(v.max() for v in vals) / 5.0) * 5.0)

    def to_px(t_ms: np.ndarray, v: np.ndarray) -> np.ndarray:
        x = left + (t_ms / tau_max_ms) * (w - left - right)
        y = h - bottom - (v / v_top) * (h - top - bottom)
        return np.stack([x, y], -1).round().astype(np.int32)

    font = cv2.FONT_HERSHEY_SIMPLEX
    for k in range(6):  # grid and ticks
        t = tau_max_ms * k / 5
        x = int(to_px(np.array([t]), np.array([0.0]))[0, 0])
        cv2.line(img, (x, top), (x, h - bottom), (225, 225, 225), 1)
        cv2.putText(img, f"{t:g}", (x - 12, h - bottom + 20), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
        v = v_top * k / 5
        y = int(to_px(np.array([0.0]), np.array([v]))[0, 1])
        cv2.line(img, (left, y), (w - right, y), (225, 225, 225), 1)
        cv2.putText(img, f"{v:g}", (left - 40, y + 5), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.rectangle(img, (left, top), (w - right, h - bottom), (0, 0, 0), 1)
    for (label, _, colour), v, row in zip(curves, vals, range(len(curves))):
        cv2.polylines(img, [to_px(taus_ms, v).reshape(-1, 1, 2)], False, colour, 2, cv2.LINE_AA)
        cv2.putText(img, label, (w - right - 190, top + 20 + 20 * row), font, 0.5, colour, 1, cv2.LINE_AA)
    for name, e_dr, tau in PAPER_EXAMPLES:
        v = max_safe_speed_m_s(z_m, tau, e_dr, dr_safe, limits)
        x, y = to_px(np.array([tau * 1e3]), np.array([v]))[0]
        cv2.circle(img, (int(x), int(y)), 5, (0, 0, 0), -1, cv2.LINE_AA)
        cv2.putText(img, f"{name} {v:.1f} m/s", (int(x) + 8, int(y) - 8), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, f"V_max vs perception latency (Z {z_m:g} m, DR_s {dr_safe:g})", (left + 60, 22), font, 0.6,
                (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, "perception latency tau_p (ms)", (w // 2 - 120, h - 15), font, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, "V_max m/s", (left - 60, top - 8), font, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
    check_plot_path(path)
    try:
        ok = cv2.imwrite(str(path), img)
    except cv2.error:  # raised, not returned, for a name without a known image extension
        ok = False
    if not ok:
        raise ConfigError(f"--plot {path}: cannot write (use a .png name in a writable folder)")
    return img


def check_plot_path(path: Path) -> None:
    """ConfigError naming --plot when its folder is missing or OpenCV has no writer for its extension.

    Why before drawing: cv2.imwrite raises a cv2.error (a traceback) for `--plot out` or `out.xyz`."""
    path = Path(path)
    if path.parent and not path.parent.exists():
        raise ConfigError(f"--plot {path}: folder {path.parent} does not exist")
    if not cv2.haveImageWriter(str(path)):
        raise ConfigError(f"--plot {path}: unknown image type {path.suffix or '(no extension)'}; use a .png name")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="efn-pilot maxspeed", description=__doc__)
    ap.add_argument("--dr", type=float, default=0.7, help="per-frame detection rate DR (0..1), default 0.7")
    ap.add_argument("--dr-safe", type=float, default=0.99, help="required cumulative detection rate, default 0.99")
    ap.add_argument("--z", type=float, default=3.5, help="detection distance Z in m, default 3.5")
    ap.add_argument("--tau-max-ms", type=float, default=200.0, help="latency range of the plot in ms, default 200")
    ap.add_argument("--plot", type=Path, default=None, help="write V_max vs latency to this PNG")
    args = ap.parse_args(argv)
    if not 0.0 < args.dr < 1.0:
        raise ConfigError(f"--dr {args.dr}: allowed range (0, 1)")
    if not 0.0 < args.dr_safe < 1.0:
        raise ConfigError(f"--dr-safe {args.dr_safe}: allowed range (0, 1)")
    if not (math.isfinite(args.z) and args.z > 0.0):  # inf passed "> 0" and made V_max inf or NaN
        raise ConfigError(f"--z {args.z}: must be a finite number > 0 m")
    if not (math.isfinite(args.tau_max_ms) and args.tau_max_ms > 1.0):
        raise ConfigError(f"--tau-max-ms {args.tau_max_ms}: must be a finite number > 1 ms")
    if args.plot is not None:
        check_plot_path(args.plot)
    print("\n".join(example_lines(args.z, args.dr, args.dr_safe)))
    if args.plot is not None:
        plot_speed_png(args.plot, args.z, args.dr, args.dr_safe, args.tau_max_ms)
        print(f"wrote {args.plot}")
    return 0
