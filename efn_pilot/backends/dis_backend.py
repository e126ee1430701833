"""OpenCV DIS optical flow as a Backend, so the classical baseline runs anywhere the network does.

(B,H,W,6) u8 [frame1 BGR, frame2 BGR] -> flow (B,H,W,2) px on grey images; DIS has no uncertainty, so unc is
zeros. Any H, W (no multiple-of-16 constraint): build its Chunker with multiple_px=1 (see `size_multiple_px`).
"""
from __future__ import annotations

import cv2
import numpy as np

from ..types import BackendError, ConfigError

DIS_PRESETS: dict[str, int] = {
    "ultrafast": cv2.DISOPTICAL_FLOW_PRESET_ULTRAFAST,
    "fast": cv2.DISOPTICAL_FLOW_PRESET_FAST,
    "medium": cv2.DISOPTICAL_FLOW_PRESET_MEDIUM,
}


class DisBackend:
    """cv2.DISOpticalFlow with a preset; one instance per backend (no state carried between pairs)."""

    size_multiple_px = 1

    def __init__(self, preset: str = "medium") -> None:
        if preset not in DIS_PRESETS:
            raise ConfigError(f"DIS preset {preset!r}: allowed {sorted(DIS_PRESETS)}")
        self.preset = preset
        self.name = f"dis-{preset}"
        self.input_shape = (-1, -1, -1, 6)
        self._dis = cv2.DISOpticalFlow_create(DIS_PRESETS[preset])

    def flow_grey(self, grey1: np.ndarray, grey2: np.ndarray) -> np.ndarray:
        """(H,W) u8 x2 -> (H,W,2) float32 px."""
        return self._dis.calc(grey1, grey2, None)

    def infer(self, batch_u8: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B,H,W,6) u8 -> (flow (B,H,W,2) float32 px, zeros (B,H,W,2))."""
        if batch_u8.ndim != 4 or batch_u8.shape[3] != 6 or batch_u8.dtype != np.uint8:
            raise BackendError(f"{self.name}: expected a (B,H,W,6) u8 batch, got {batch_u8.shape} {batch_u8.dtype}")
        flow = np.empty((*batch_u8.shape[:3], 2), np.float32)
        for i, pair in enumerate(batch_u8):
            g1 = cv2.cvtColor(np.ascontiguousarray(pair[..., :3]), cv2.COLOR_BGR2GRAY)
            g2 = cv2.cvtColor(np.ascontiguousarray(pair[..., 3:]), cv2.COLOR_BGR2GRAY)
            flow[i] = self.flow_grey(g1, g2)
        return flow, np.zeros_like(flow)
