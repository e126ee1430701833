"""Closed-loop trials: the real daemon loop over loopback MAVLink against the simulator; metrics and report."""
from __future__ import annotations

import json
import math
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from efn_pilot.sim.autopilot import SimArduCopter, free_udp_port
from efn_pilot.sim.camera_only import CameraOnlySource
from efn_pilot.sim.dynamics import QuadDynamics
from efn_pilot.sim.trials import DetectionStats, grid_epe_px, iou, main, predicted_mask, summarise, target_flow
from efn_pilot.types import ConfigError

SMOKE = ["--trials", "2", "--seed", "0", "--backend", "gt", "--width", "160", "--height", "128", "--time-limit", "3"]


@pytest.mark.parametrize("scenario", ["static", "gap", "dodge"])
def test_smoke_two_trials_write_a_report_with_the_paper_metrics(scenario: str, tmp_path: Path, capsys) -> None:
    report = tmp_path / f"{scenario}.json"
    assert main(["--scenario", scenario, *SMOKE, "--report", str(report)]) == 0
    data = json.loads(report.read_text())
    s = data["summary"]
    for key in ("sr", "pli", "dr", "collisions", "min_clearance_m", "perception_ms_p50", "trials"):
        assert key in s
    assert s["trials"] == 2 and 0.0 <= s["sr"] <= 1.0
    assert data["sim_vehicle"]["attitude_tau_s"] == 0.1  # the simulated vehicle the trials flew is on record
    assert len(data["trials"]) == 2 and [t["seed"] for t in data["trials"]] == [0, 1]
    for t in data["trials"]:
        assert t["sent_setpoints"] > 10  # the daemon's setpoints reached the simulated ArduCopter over UDP
        assert t["frames"] > 30 and t["perception_ms"]["n"] == t["frames"] - 1
        assert t["success"] or t["collided"] or t["timed_out"]
        assert t["min_clearance_m"] is not None and math.isfinite(t["min_clearance_m"])
        assert t["flow_epe_px"]["n"] > 0 and t["flow_epe_px"]["mean"] < 1e-3  # gt flow scored against itself
        tf = t["target_flow"]
        if tf["frames"]:  # the target's own flow, scored the same way
            assert tf["epe_px_mean"] < 1e-3 and tf["motion_ratio_mean"] == pytest.approx(1.0, abs=1e-3)
    if scenario == "static":
        assert all(t["path_length_m"] > 0.3 for t in data["trials"])  # it flew forward on its own commands
    if scenario == "dodge":
        assert all(t["detection"]["visible_frames"] > 0 for t in data["trials"])
        assert all(t["target_flow"]["frames"] > 0 for t in data["trials"])  # the thrown object moves in view
        assert s["target_motion_ratio_mean"] == pytest.approx(1.0, abs=1e-3)
        assert s["sr"] == 1.0  # with exact flow the thrown ball is dodged
        for t in data["trials"]:  # seen, then detected, then dodged, in that order
            d = t["detection"]
            assert d["first_visible_frame"] <= d["first_prediction_frame"] <= d["dodge_frame"]
    out = capsys.readouterr().out
    assert "SR " in out and "PLI" in out


def test_gap_with_exact_flow_flies_through_the_detected_gap(tmp_path: Path) -> None:
    """GapFlyt closed loop: the region found is the gap (IoU with the true gap), and the vehicle passes the wall."""
    report = tmp_path / "gap.json"
    assert main(["--scenario", "gap", "--trials", "1", "--seed", "1", "--backend", "gt", "--width", "160",
                 "--height", "128", "--report", str(report)]) == 0
    t = json.loads(report.read_text())["trials"][0]
    assert t["success"] and not t["collided"] and not t["timed_out"]
    assert t["detection"]["predictions"] > 5 and t["detection"]["dr"] > 0.8


def test_gap_with_exact_flow_over_a_three_frame_pair_stride(tmp_path: Path) -> None:
    """perception.pair_stride 3: the exact flow spans 3 frames, derotation and safe-point tracking follow it."""
    report = tmp_path / "gap3.json"
    assert main(["--scenario", "gap", "--trials", "1", "--seed", "2", "--backend", "gt", "--width", "160",
                 "--height", "128", "--set", "perception.pair_stride=3", "--report", str(report)]) == 0
    t = json.loads(report.read_text())["trials"][0]
    assert t["success"] and not t["collided"] and not t["timed_out"]
    assert t["detection"]["predictions"] > 5 and t["detection"]["dr"] > 0.8


def test_detection_metric_uses_iou_of_mask_or_bbox() -> None:
    true = np.zeros((40, 60), bool)
    true[10:20, 10:30] = True
    assert iou(true, true) == 1.0
    box = predicted_mask({"bbox": (10, 10, 30, 20)}, true.shape)
    assert iou(box, true) == 1.0
    half = predicted_mask({"region_mask": np.pad(true[:, :40], ((0, 0), (0, 20)))[:, :60] & (np.arange(60) < 20)}, true.shape)
    assert 0.4 < iou(half, true) < 0.6
    small = predicted_mask({"region_mask": np.ones((20, 30), bool)}, true.shape)  # coarser mask is resized
    assert small.shape == true.shape and small.all()
    stats = DetectionStats()
    stats.add(true, {}, 4)
    stats.add(true, {"bbox": (10, 10, 30, 20)}, 5)
    stats.add(true, {"bbox": (40, 30, 60, 40), "state": "dodge"}, 6)
    stats.add(true, {"state": "dodge"}, 7)
    stats.add(np.zeros_like(true), {"bbox": (10, 10, 30, 20)}, 8)  # nothing to detect: not counted
    assert (stats.visible, stats.predicted, stats.hits) == (4, 2, 1)
    assert (stats.first_visible_frame, stats.first_prediction_frame, stats.dodge_frame) == (4, 5, 6)


def test_summary_success_rate_and_pli_over_successes() -> None:
    def rec(ok: bool, pli, clear: float, collided: bool = False) -> dict:
        return {"success": ok, "path_length_increase": pli, "min_clearance_m": clear, "collided": collided,
                "timed_out": not ok and not collided, "detection": {"predictions": 4, "hits": 3},
                "perception_ms": {"p50": 2.0}}
    s = summarise([rec(True, 0.1, 0.5), rec(True, 0.3, 0.2), rec(False, None, -0.01, collided=True)])
    assert s["sr"] == pytest.approx(2 / 3) and s["pli"] == pytest.approx(0.2)
    assert s["collisions"] == 1 and s["min_clearance_m"] == pytest.approx(-0.01) and s["dr"] == pytest.approx(0.75)


def test_camera_only_renders_from_a_real_autopilot_pose_over_mavlink() -> None:
    port = free_udp_port()
    dyn = QuadDynamics(pos_ned_m=(0.5, 0.2, -1.4), yaw_rad=0.3)
    vehicle = SimArduCopter(f"udpin:127.0.0.1:{port}", dyn, time.monotonic, start_armed_guided=True, start_alt_m=1.4)
    vehicle.start_realtime()
    cam = SimpleNamespace(width=64, height=48, hfov_deg=90.0, fps=20.0)
    src = CameraOnlySource("static", 1, cam, url=vehicle.peer_url)
    try:
        src.start()
        frames = []
        deadline = time.monotonic() + 8.0
        while len(frames) < 3 and time.monotonic() < deadline:
            f = src.read(0.05)
            if f is not None:
                frames.append(f)
        assert len(frames) == 3
        pos = frames[-1].meta["pose"]["position_ned_m"]
        np.testing.assert_allclose(pos, [0.5, 0.2, -1.4], atol=0.05)
        assert abs(frames[-1].meta["pose"]["yaw_rad"] - 0.3) < 0.05
        assert frames[-1].image.shape == (48, 64, 3) and "gt_flow" in frames[-1].meta
        assert src.world is not None and not src.world.collided
    finally:
        src.stop()
        vehicle.stop()


def test_camera_only_needs_a_mavlink_url() -> None:
    with pytest.raises(ConfigError, match="--mavlink"):
        main(["--scenario", "static", "--camera-only"])


def test_grid_epe_pools_the_exact_flow_onto_the_estimate_grid() -> None:
    gt = np.zeros((40, 60, 2), np.float32)
    gt[..., 0] = 2.0
    valid = np.ones((40, 60), bool)
    valid[:4, :6] = False  # grid cell (0, 0) covers these 4x6 px: not fully valid, skipped
    est = np.zeros((10, 10, 2), np.float32)
    est[..., 0] = 2.0
    est[0, 0] = (100.0, 0.0)  # the skipped cell: would dominate the mean if counted
    est[5, 5] = (2.0, 3.0)
    assert grid_epe_px(est, gt, valid) == pytest.approx(3.0 / 99)
    assert grid_epe_px(est, gt, np.zeros_like(valid)) is None
    assert grid_epe_px(gt, gt, None) == 0.0


def test_target_flow_scores_the_targets_own_motion_against_the_rest() -> None:
    gt = np.zeros((40, 60, 2), np.float32)
    gt[...] = (1.0, -0.5)  # background
    mask = np.zeros((40, 60), bool)
    mask[8:20, 12:30] = True  # a target covering whole cells of the 10x10 grid below (4x6 px each)
    gt[mask] = (9.0, 3.5)  # moving (8, 4) px against the background
    grid = lambda f: f.reshape(10, 4, 10, 6, 2).mean(axis=(1, 3))  # noqa: E731
    exact = target_flow(grid(gt), gt, None, mask)
    assert exact is not None and exact.epe_px == pytest.approx(0.0, abs=1e-6)
    assert exact.motion_ratio == pytest.approx(1.0) and exact.cells == 3 * 3
    shrunk = gt.copy()
    shrunk[mask] = (5.0, 1.5)  # half of the target's motion: what a network that misses small fast objects returns
    half = target_flow(grid(shrunk), gt, None, mask)
    assert half.motion_ratio == pytest.approx(0.5) and half.epe_px == pytest.approx(np.hypot(4.0, 2.0))
    moved = gt + np.float32(3.0)  # a uniform error moves the background too: the motion against it is kept
    assert target_flow(grid(moved), gt, None, mask).motion_ratio == pytest.approx(1.0)
    tiny = np.zeros_like(mask)
    tiny[8:12, 12:18] = True  # one cell: too few to score
    assert target_flow(grid(gt), gt, None, tiny) is None
    still = np.zeros_like(gt)
    assert target_flow(grid(still), still, None, mask) is None  # no motion against the rest: nothing to recover


@pytest.mark.parametrize("args, match", [
    (["--fps", "0"], "camera.fps: 0.0 is out of range"),
    (["--width", "0"], "camera.width: 0 is out of range"),
])
def test_camera_options_out_of_range_name_the_key(args: list[str], match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        main(["--scenario", "gap", "--trials", "1", *args])


def test_unwritable_report_is_refused_before_any_trial_runs(tmp_path: Path, capsys) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    with pytest.raises(ConfigError, match="--report .*cannot create its folder"):
        main(["--scenario", "gap", "--trials", "50", "--report", str(blocker / "r.json")])
    assert "seed 0:" not in capsys.readouterr().err  # refused before the first trial's progress line


def test_negative_seed_is_a_usage_error_naming_it(capsys) -> None:
    with pytest.raises(ConfigError, match=r"--seed -1: must be >= 0"):
        main(["--scenario", "gap", "--trials", "1", "--seed", "-1"])
    assert "seed -1:" not in capsys.readouterr().err  # refused before the first trial


def test_report_that_is_a_folder_is_refused_before_any_trial_runs(tmp_path: Path, capsys) -> None:
    with pytest.raises(ConfigError, match="--report .*is a folder"):
        main(["--scenario", "gap", "--trials", "50", "--report", str(tmp_path)])
    assert "seed 0:" not in capsys.readouterr().err
