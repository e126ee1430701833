"""Debug video `--viz OUT.mp4`: camera frame | flow colour side by side, with the behaviour's overlays.

Overlays: detected region outline (debug "region_mask"), bbox (x0,y0,x1,y1 px), safe point (px), the command as an
arrow (body y right -> image x, body z down -> image y; velocity, else acceleration) and the health state.
"""
from __future__ import annotations

import logging
from pathlib import Path
from typing import Any, Mapping, Optional

import cv2
import numpy as np

from .flow import FlowField, flow_to_colour
from .outputs import check_writable
from .types import Command, Frame

log = logging.getLogger("efn_pilot.viz")

ARROW_PX_PER_UNIT = 40.0  # arrow length per m/s (or m/s^2)


def compose(frame_bgr: np.ndarray, flow_px: np.ndarray, cmd: Optional[Command] = None,
            debug: Mapping[str, Any] | None = None, label: str = "",
            flow_image_hw: tuple[int, int] | None = None) -> np.ndarray:
    """(H,W,3) u8 + (h,w,2) px flow -> (H,2W,3) u8 BGR picture with overlays.

    flow_image_hw: (H', W') of the image whose px the debug points/boxes are in (FlowField.pixel_hw; the flow
    array may be a coarser grid of it); None = the flow array's own size."""
    h, w = frame_bgr.shape[:2]
    colour = flow_to_colour(flow_px)
    if colour.shape[:2] != (h, w):
        colour = cv2.resize(colour, (w, h), interpolation=cv2.INTER_NEAREST)
    left = frame_bgr.copy()
    debug = debug or {}
    for panel in (left, colour):
        _draw_debug(panel, debug, flow_image_hw or flow_px.shape[:2])
    if cmd is not None:
        _draw_command(left, cmd)
    if label:
        cv2.putText(left, label, (6, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 255, 255), 1, cv2.LINE_AA)
    return np.concatenate([left, colour], axis=1)


def _scale(flow_hw: tuple[int, int], img: np.ndarray) -> tuple[float, float]:
    return img.shape[1] / max(flow_hw[1], 1), img.shape[0] / max(flow_hw[0], 1)


def _draw_debug(img: np.ndarray, debug: Mapping[str, Any], flow_hw: tuple[int, int]) -> None:
    sx, sy = _scale(flow_hw, img)
    mask = debug.get("region_mask")
    if isinstance(mask, np.ndarray) and mask.ndim == 2 and mask.any():
        m = cv2.resize(mask.astype(np.uint8), (img.shape[1], img.shape[0]), interpolation=cv2.INTER_NEAREST)
        contours, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        cv2.drawContours(img, contours, -1, (0, 255, 0), 1)
    bbox = debug.get("bbox")
    if bbox is not None and len(bbox) == 4 and np.all(np.isfinite(bbox)):
        x0, y0, x1, y1 = bbox
        cv2.rectangle(img, (int(x0 * sx), int(y0 * sy)), (int(x1 * sx), int(y1 * sy)), (0, 0, 255), 2)
    safe = debug.get("safe_point_px")
    if safe is not None and len(safe) == 2 and np.all(np.isfinite(safe)):
        cv2.drawMarker(img, (int(safe[0] * sx), int(safe[1] * sy)), (255, 0, 255), cv2.MARKER_CROSS, 16, 2)


def _draw_command(img: np.ndarray, cmd: Command) -> None:
    vec = cmd.velocity_frd_m_s if cmd.velocity_frd_m_s is not None else cmd.accel_frd_m_s2
    if vec is None:
        return
    h, w = img.shape[:2]
    c = (w // 2, h // 2)
    tip = (int(c[0] + vec[1] * ARROW_PX_PER_UNIT), int(c[1] + vec[2] * ARROW_PX_PER_UNIT))
    colour = (0, 165, 255) if cmd.is_hold else (255, 255, 0)
    cv2.arrowedLine(img, c, tip, colour, 2, tipLength=0.3)
    cv2.putText(img, f"fwd {vec[0]:+.1f}", (6, h - 8), cv2.FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv2.LINE_AA)


class Viz:
    """Writes compose() pictures to an mp4 (mp4v); opened on the first frame, when the size is known."""

    def __init__(self, path: str | Path, fps: float = 15.0) -> None:
        self.path, self.fps = Path(path), fps
        self._writer: Optional[cv2.VideoWriter] = None
        self._size: Optional[tuple[int, int]] = None
        self.frames = 0
        self._failed = False
        # at startup, so a bad --viz path is a one-line config error rather than a failure in flight
        check_writable(self.path, "logging.viz_path")

    def write(self, frame: Frame, flow: FlowField, cmd: Optional[Command], debug: Mapping[str, Any] | None,
              label: str = "") -> None:
        if self._failed:
            return
        pic = compose(frame.image, flow.flow, cmd, debug, label, flow_image_hw=flow.pixel_hw)
        size = (pic.shape[1], pic.shape[0])
        if self._writer is None:
            self._writer = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*"mp4v"), self.fps, size)
            self._size = size
            if not self._writer.isOpened():
                log.error("viz: cannot write %s; debug video disabled", self.path)
                self._failed = True
                return
        if size != self._size:
            pic = cv2.resize(pic, self._size)
        self._writer.write(pic)
        self.frames += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.release()
            self._writer = None
