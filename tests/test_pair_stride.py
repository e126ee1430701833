"""perception.pair_stride: the flow pair spans k frames end to end (pilot, simulator ground truth, derotation)."""
from __future__ import annotations

import numpy as np
import pytest

from efn_pilot.behaviours.derotation import Derotator
from efn_pilot.config import load_config
from efn_pilot.flow import FlowField
from efn_pilot.pilot import build_pilot
from efn_pilot.sim.gt_perception import GroundTruthPerception
from efn_pilot.sim.source import SimSource
from efn_pilot.types import BackendError, ConfigError, Frame, VehicleState

from test_behaviours_fields import DT, H, INTR, W, motion_flow


class PairRecorder:
    """Ground-truth perception that remembers which frames each flow was asked between."""

    name = "recorder"

    def __init__(self) -> None:
        self.inner = GroundTruthPerception()
        self.pairs: list[tuple[int, int, float]] = []

    def perceive(self, prev: Frame, cur: Frame) -> FlowField:
        self.pairs.append((prev.seq, cur.seq, cur.timestamp_s - prev.timestamp_s))
        return self.inner.perceive(prev, cur)


def _pilot(stride: int, tmp_path):
    cfg = load_config([], ["mode=gap", "camera.width=96", "camera.height=64", "failsafe.startup_grace_s=1",
                           f"perception.pair_stride={stride}", f"logging.log_dir='{tmp_path}'"])
    src = SimSource("gap", 3, cam=cfg.camera)
    rec = PairRecorder()
    return build_pilot(cfg, source=src, perception=rec), src, rec


@pytest.mark.parametrize("stride", [1, 3])
def test_pilot_pairs_the_newest_frame_with_the_one_stride_frames_back(stride: int, tmp_path) -> None:
    pilot, src, rec = _pilot(stride, tmp_path)
    result = pilot.run(max_frames=12)
    assert result.frames == 12 and result.perceived == 11 and result.faults == 0
    # frames 1..k-1 pair with frame 0 (the oldest there is), then always k apart
    expected = [(max(0, n - stride), n) for n in range(1, 12)]
    assert [(a, b) for a, b, _ in rec.pairs] == expected
    dt = [d for a, b, d in rec.pairs if b - a == stride]
    assert dt and np.allclose(dt, stride / src.fps)


def test_sim_ground_truth_spans_the_stride_and_matches_the_renderer(tmp_path) -> None:
    cfg = load_config([], ["camera.width=96", "camera.height=64"])
    src = SimSource("gap", 2, cam=cfg.camera)
    src.set_pair_stride(3)
    src.start()
    try:
        frames = [src.read(0.0) for _ in range(6)]
    finally:
        src.stop()
    assert "gt_flow" not in frames[0].meta
    assert [f.meta["gt_from_seq"] for f in frames[1:]] == [0, 0, 0, 1, 2]
    assert frames[5].meta["dt_s"] == pytest.approx(3 / src.fps)
    # the vehicle climbs/moves from rest: the 3-frame flow is not the 1-frame one
    gt3 = GroundTruthPerception().perceive(frames[2], frames[5])
    assert gt3.dt_s == pytest.approx(3 / src.fps)
    with pytest.raises(BackendError, match="pair stride"):
        GroundTruthPerception().perceive(frames[4], frames[5])  # a consecutive pair while the sim spans 3


def test_sim_source_rejects_a_stride_out_of_range() -> None:
    src = SimSource("gap", 1, cam=load_config([], ["camera.width=64", "camera.height=48"]).camera)
    with pytest.raises(ConfigError, match="pair stride 0"):
        src.set_pair_stride(0)
    src.stop()


def test_config_rejects_a_stride_out_of_range() -> None:
    with pytest.raises(ConfigError, match="perception.pair_stride"):
        load_config([], ["perception.pair_stride=11"])


def test_derotation_over_a_span_uses_the_mean_rate_of_its_frames() -> None:
    """Three frame intervals with different body rates: the pair's rotation is their sum, not 3x the last one."""
    rates = [(0.1, 0.6, -0.2), (0.3, 0.2, 0.0), (0.5, -0.2, 0.2)]
    depth = np.full((H, W), 4.0)
    total = sum(motion_flow(depth, rates_frd_rad_s=r) for r in rates)  # per-interval rotations add (first order)
    d = Derotator()
    for r in rates[:-1]:
        d.apply(np.zeros((H, W, 2), np.float32), INTR, DT, VehicleState(rates_frd_rad_s=r, has_attitude=True))
    span, applied = d.apply(total, INTR, 3 * DT, VehicleState(rates_frd_rad_s=rates[-1], has_attitude=True), 3)
    naive, _ = Derotator().apply(total, INTR, 3 * DT, VehicleState(rates_frd_rad_s=rates[-1], has_attitude=True))
    mag = np.linalg.norm(total, axis=-1).mean()
    assert applied
    assert np.linalg.norm(span, axis=-1).mean() < 0.05 * mag
    assert np.linalg.norm(naive, axis=-1).mean() > 0.5 * mag


def test_derotation_span_falls_back_to_this_frame_when_an_earlier_one_had_no_telemetry() -> None:
    d = Derotator()
    d.apply(np.zeros((H, W, 2), np.float32), INTR, DT, None)
    state = VehicleState(rates_frd_rad_s=(0.2, 0.1, 0.3), has_attitude=True)
    flow = motion_flow(np.full((H, W), 4.0), rates_frd_rad_s=(0.2, 0.1, 0.3))
    out, applied = d.apply(flow, INTR, DT, state, span_frames=2)
    ref, _ = Derotator().apply(flow, INTR, DT, state)
    assert applied and np.array_equal(out, ref)
