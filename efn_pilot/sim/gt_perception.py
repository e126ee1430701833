"""GroundTruthPerception: the simulator's exact flow as a Perception, to test behaviours without estimator error."""
from __future__ import annotations

import numpy as np

from ..flow import FlowField, Intrinsics
from ..types import BackendError, Frame

VALID_UNC_PX = 0.05  # uncertainty reported where the ground truth is exact
INVALID_UNC_PX = 5.0  # where the pixel is occluded or leaves the view in the next frame


class GroundTruthPerception:
    """Frame.meta["gt_flow"] (H,W,2) px of the later frame -> FlowField; needs frames from SimSource."""

    name = "gt"

    def __init__(self, intrinsics: Intrinsics | None = None) -> None:
        self.intrinsics = intrinsics
        self.last_timings_ms: dict[str, float] = {}

    def perceive(self, prev: Frame, cur: Frame) -> FlowField:
        """(prev, cur) sim frames -> exact flow from prev to cur; BackendError without ground truth."""
        flow = cur.meta.get("gt_flow")
        if flow is None:
            raise BackendError("gt perception: the frame has no meta['gt_flow'] (only the sim: source provides it)")
        start = cur.meta.get("gt_from_seq")
        if start is not None and start != prev.seq:
            raise BackendError(f"gt perception: the exact flow starts at frame {start}, the pair at frame {prev.seq} "
                               "(the source's pair stride differs from perception.pair_stride)")
        valid = cur.meta.get("gt_valid")
        unc1 = np.full(flow.shape[:2], VALID_UNC_PX, np.float32)
        if valid is not None:
            unc1 = np.where(valid, VALID_UNC_PX, INVALID_UNC_PX).astype(np.float32)
        intr = cur.meta.get("intrinsics") or self.intrinsics
        if intr is None:
            h, w = flow.shape[:2]
            intr = Intrinsics.from_hfov(w, h, 90.0)
        return FlowField(flow.astype(np.float32, copy=False), np.stack([unc1, unc1], -1), cur.timestamp_s,
                         cur.timestamp_s - prev.timestamp_s, intr, {"perception": "gt"})
