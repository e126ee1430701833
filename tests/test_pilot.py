"""The main loop with real parts: Commander over loopback UDP to a SimArduCopter, OpenCV DIS perception on real
video frames, the real behaviours; faults injected around the real perception."""
from __future__ import annotations

import json
import logging
import time
from pathlib import Path
from typing import Callable, Optional

import cv2
import numpy as np
import pytest

from efn_pilot.config import load_config
from efn_pilot.estimator import PerceptionParams, make_perception
from efn_pilot.flightlog import FlightLog, read_flight_log
from efn_pilot.health import Health
from efn_pilot.mavlink import Commander
from efn_pilot.behaviours import make_behaviour
from efn_pilot.pilot import Pilot, build_pilot
from efn_pilot.sim.autopilot import SimArduCopter, free_udp_port
from efn_pilot.sim.dynamics import QuadDynamics, QuadParams
from efn_pilot.types import BackendError, Frame, SourceEnded
from efn_pilot.viz import Viz

VIDEO = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "video" / "bikes.mp4"
needs_video = pytest.mark.skipif(not VIDEO.is_file(), reason="shared video ../shared/data/video/bikes.mp4 absent")
BRAKE_MODE = 17


def video_frames(n: int, size: tuple[int, int] = (160, 112)) -> list[np.ndarray]:
    cap = cv2.VideoCapture(str(VIDEO))
    out = []
    while len(out) < n:
        ok, img = cap.read()
        if not ok:
            break
        out.append(cv2.resize(img, size, interpolation=cv2.INTER_AREA))
    cap.release()
    return out


class PacedSource:
    """FrameSource over decoded images, one every period_s of the clock; `pause` simulates a stalled camera."""

    def __init__(self, images: list[np.ndarray], clock: Callable[[], float], period_s: float = 1 / 30,
                 loop: bool = True) -> None:
        self.images, self.clock, self.period_s, self.loop = images, clock, period_s, loop
        self.i = 0
        self.pause: Optional[Callable[[int], bool]] = None
        self.next_s = 0.0

    def start(self) -> None:
        self.next_s = self.clock()

    def stop(self) -> None:
        pass

    @property
    def dropped(self) -> int:
        return 0

    def read(self, timeout_s: float) -> Optional[Frame]:
        wait = self.next_s - self.clock()
        if wait > timeout_s:
            time.sleep(timeout_s)
            return None
        time.sleep(max(wait, 0.0))
        self.next_s = max(self.next_s + self.period_s, self.clock())
        if self.pause is not None and self.pause(self.i):
            self.i += 1
            return None
        if self.i >= len(self.images) and not self.loop:
            raise SourceEnded("done")
        img = self.images[self.i % len(self.images)]
        self.i += 1
        return Frame(img, self.clock(), self.i - 1)


class FaultyPerception:
    """Real DIS perception; raises, returns NaN or stalls on the frame indices given."""

    def __init__(self, raise_on=(), nan_on=(), slow_on=(), slow_s: float = 0.3) -> None:
        self.inner = make_perception(PerceptionParams(backend="dis", dis_preset="ultrafast"))
        self.name = "faulty dis"
        self.raise_on, self.nan_on, self.slow_on, self.slow_s = set(raise_on), set(nan_on), set(slow_on), slow_s

    @property
    def last_timings_ms(self) -> dict:
        return self.inner.estimator.last_timings_ms

    def perceive(self, prev: Frame, cur: Frame):
        if cur.seq in self.raise_on:
            raise BackendError("injected inference failure")
        if cur.seq in self.slow_on:
            time.sleep(self.slow_s)
        ff = self.inner.perceive(prev, cur)
        if cur.seq in self.nan_on:
            ff.flow[3, 3, 0] = np.nan
        return ff


class RecordingCommander(Commander):
    """The real Commander, remembering the STATUSTEXTs, health states and brakes the pilot asked for."""

    def __init__(self, *a, **kw) -> None:
        super().__init__(*a, **kw)
        self.texts: list[str] = []
        self.states: list[int] = []
        self.brakes = 0

    def statustext(self, text: str, severity: int = 6) -> None:
        self.texts.append(text)
        super().statustext(text, severity)

    def set_health(self, mav_state: int) -> None:
        self.states.append(mav_state)
        super().set_health(mav_state)

    def brake(self) -> None:
        self.brakes += 1
        super().brake()


@pytest.fixture
def vehicle():
    port = free_udp_port()
    sim = SimArduCopter(f"udpin:127.0.0.1:{port}", QuadDynamics(QuadParams()), time.monotonic,
                        start_armed_guided=True, start_alt_m=1.5, heartbeat_hz=10.0)
    sim.start_realtime(rate_hz=100.0)
    sim.port = port
    yield sim
    sim.stop()


def make_pilot(vehicle, tmp_path: Path, perception=None, extra: tuple[str, ...] = (), viz: bool = False,
               images: Optional[list] = None) -> tuple[Pilot, PacedSource]:
    cfg = load_config([], [f"mavlink.url='udpout:127.0.0.1:{vehicle.port}'", "mode=free_space",
                           "failsafe.startup_grace_s=2.0", "mavlink.vehicle_timeout_s=0.6", *extra])
    clock = time.monotonic
    source = PacedSource(images if images is not None else video_frames(20), clock)
    commander = RecordingCommander(cfg.mavlink, clock)
    pilot = Pilot(cfg, source, perception or FaultyPerception(), make_behaviour(cfg.mode, cfg.behaviour_sections()),
                  commander, clock, flight_log=FlightLog(tmp_path / "flight.jsonl"),
                  viz=Viz(tmp_path / "viz.mp4", 10) if viz else None)
    return pilot, source


def run_until(pilot: Pilot, cond: Callable[[], bool], timeout_s: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        pilot.step()
        if cond():
            return True
    return False


def last_vel(vehicle) -> tuple[float, float, float]:
    sp = vehicle.last_setpoint
    assert sp is not None, "the vehicle never accepted a setpoint"
    return sp.vel_m_s


def settled_vel(vehicle, want: tuple[float, float, float], timeout_s: float = 2.0) -> tuple[float, float, float]:
    """The vehicle's last accepted velocity 0.1 s after it first equals `want` (or after timeout_s).

    The setpoints travel over UDP to a vehicle that drains its socket on its own 100 Hz thread, so the last
    packet the pilot sent can still be in flight when the pilot returns; waiting for it (bounded) keeps the
    assertion about what the vehicle ends up obeying, not about thread timing. The extra 0.1 s lets a stray
    later setpoint, if the pilot sent one, overwrite the hold and fail the caller's assertion."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if vehicle.last_setpoint is not None and last_vel(vehicle) == want:
            time.sleep(0.1)
            break
        time.sleep(0.01)
    return last_vel(vehicle)


@needs_video
def test_active_loop_streams_behaviour_setpoints_and_logs(vehicle, tmp_path: Path) -> None:
    pilot, _ = make_pilot(vehicle, tmp_path, viz=True)
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)
    n0 = len(vehicle.accepted)
    assert run_until(pilot, lambda: len(vehicle.accepted) >= n0 + 10)
    pilot.shutdown()
    r = pilot.result
    assert r.frames > 10 and r.perceived > 5 and r.faults == 0
    moving = [a for a in vehicle.accepted[n0:] if a.kind != "vel" or any(v != 0.0 for v in a.vel_m_s)]
    assert moving, "only holds reached the vehicle while ACTIVE"  # the behaviour's commands got through
    assert settled_vel(vehicle, (0.0, 0.0, 0.0)) == (0.0, 0.0, 0.0)  # shutdown leaves a hold
    assert {"grab", "chunk", "infer", "stitch", "perceive", "behave", "send", "e2e"} <= set(r.stage_ms)
    assert r.stage_ms["e2e"]["p99"] >= r.stage_ms["e2e"]["p50"] > 0
    states = pilot.commander.states
    assert states[0] == 1 and 4 in states and states[-1] == 7  # BOOT -> ACTIVE -> POWEROFF in the heartbeat
    assert [t[2] for t in r.transitions][-2:] == ["ACTIVE", "TERMINATION"]
    recs = read_flight_log(tmp_path / "flight.jsonl")
    frames = [x for x in recs if "seq" in x]
    assert len(frames) == r.frames
    assert {"grab", "perceive", "behave", "send"} <= set(frames[-1]["ms"]) and frames[-1]["health"] == "ACTIVE"
    assert frames[-1]["cmd"] is not None and "state" in frames[-1]["debug"]
    cap = cv2.VideoCapture(str(tmp_path / "viz.mp4"))
    assert cap.isOpened() and int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)) == 2 * 160
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == pilot.viz.frames > 0


@needs_video
@pytest.mark.parametrize("fault", ["raise", "nan"])
def test_perception_fault_holds_once_logged_and_recovers(vehicle, tmp_path: Path, fault: str, caplog) -> None:
    bad = set(range(25, 31))
    perc = FaultyPerception(raise_on=bad) if fault == "raise" else FaultyPerception(nan_on=bad)
    pilot, src = make_pilot(vehicle, tmp_path, perception=perc, extra=("failsafe.fault_clear_frames=2",))
    pilot.start()
    with caplog.at_level(logging.INFO, logger="efn_pilot.pilot"):
        assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE and src.i >= 20)
        assert src.i < 25, "too slow to reach ACTIVE before the injected fault"
        assert run_until(pilot, lambda: src.i >= 28)
        assert pilot.health.report.state is Health.DEGRADED
        assert settled_vel(vehicle, (0.0, 0.0, 0.0)) == (0.0, 0.0, 0.0)  # the hold reaches the vehicle
        assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)  # recovers by itself
    pilot.shutdown()
    assert pilot.result.faults == 6
    errors = [rec for rec in caplog.records if rec.levelno == logging.ERROR]
    assert len(errors) == 1 and "-> hold" in errors[0].getMessage()  # once per change, not per frame
    assert any("DEGRADED" in t for t in pilot.commander.texts)
    assert pilot.result.transitions[-3][1:3] == ("ACTIVE", "DEGRADED") or any(
        t[1:3] == ("ACTIVE", "DEGRADED") for t in pilot.result.transitions)


@needs_video
def test_stale_perception_is_a_deadline_miss_and_a_hold(vehicle, tmp_path: Path) -> None:
    perc = FaultyPerception(slow_on={30}, slow_s=0.35)
    pilot, src = make_pilot(vehicle, tmp_path, perception=perc, extra=("failsafe.max_age_ms=200",))
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE and src.i >= 20)
    assert run_until(pilot, lambda: src.i >= 31)
    assert pilot.result.deadline_misses >= 1
    assert any(t[2] == "DEGRADED" and "age" in t[3] for t in pilot.result.transitions)
    pilot.shutdown()


@needs_video
def test_camera_stall_brakes_after_brake_after_s(vehicle, tmp_path: Path) -> None:
    pilot, src = make_pilot(vehicle, tmp_path, extra=("mavlink.brake_after_s=0.5",))
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE and src.i >= 5)
    src.pause = lambda i: True  # the camera stops delivering
    assert run_until(pilot, lambda: pilot.health.report.state is Health.CRITICAL, timeout_s=5)
    assert run_until(pilot, lambda: vehicle.mode == BRAKE_MODE, timeout_s=3)
    assert pilot.commander.brakes == 1  # once per episode
    reasons = [t[3] for t in pilot.result.transitions if t[2] == "DEGRADED"]
    assert reasons and "frame age" in reasons[0]
    pilot.shutdown()


def test_build_pilot_with_a_sim_source_uses_the_sims_link(tmp_path: Path) -> None:
    from efn_pilot.sim.gt_perception import GroundTruthPerception
    from efn_pilot.sim.source import parse_sim_source

    cfg = load_config([], ["mode=dodge", "camera.width=96", "camera.height=64", "failsafe.startup_grace_s=1",
                           f"logging.log_dir='{tmp_path}'"])
    src = parse_sim_source("sim:dodge?seed=1", cam=cfg.camera)
    pilot = build_pilot(cfg, source=src, perception=GroundTruthPerception())
    assert pilot.clock is src.clock
    assert pilot.cfg.mavlink.url == src.mavlink_url
    result = pilot.run(max_frames=25)
    assert result.frames == 25 and result.perceived == 24
    assert src.autopilot.setpoints_received > 0
    assert any(t[2] == "ACTIVE" for t in result.transitions)
    logs = sorted(tmp_path.glob("flight-*.jsonl")), sorted(tmp_path.glob("mavlink-*.tlog"))
    assert len(logs[0]) == 1 and len(logs[1]) == 1 and logs[1][0].stat().st_size > 0


@needs_video
def test_replay_open_loop_reports_stats(vehicle, tmp_path: Path, capsys) -> None:
    from efn_pilot import replay

    report = tmp_path / "replay.json"
    short = tmp_path / "short.mp4"
    w = cv2.VideoWriter(str(short), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (160, 112))
    for img in video_frames(8):
        w.write(img)
    w.release()
    # video-paced (30 fps: 1 s for 30 frames), not --asap: setpoints go out only once the vehicle's heartbeat has
    # arrived (~0.1 s here), and 30 frames --asap can end before that on a fast machine (a CI run did)
    rc = replay.main([str(short), "--mavlink", f"udpout:127.0.0.1:{vehicle.port}", "--loop",
                      "--max-frames", "30", "--backend", "dis", "--set", "perception.dis_preset=ultrafast",
                      "--set", "failsafe.startup_grace_s=1", "--report", str(report)])
    assert rc == 0
    out = capsys.readouterr().out
    assert "frames 30" in out and "RSS start" in out and "deadline misses" in out and "p99" in out
    data = json.loads(report.read_text())
    assert data["frames"] == 30 and data["end_reason"] == "max_frames 30"  # looped past the 8-frame file
    assert data["rss_end_mib"] > 0 and data["stage_ms"]["perceive"]["n"] == data["perceived"] > 0
    assert vehicle.setpoints_received > 0


@needs_video
def test_build_pilot_runs_a_real_onnx_model_chunked(vehicle, tmp_path: Path) -> None:
    from model_fixtures import spatial_model

    model = spatial_model(tmp_path / "tiny.onnx")
    cfg = load_config([], [f"mavlink.url='udpout:127.0.0.1:{vehicle.port}'", "mode=free_space",
                           "perception.backend=onnx", f"perception.model_path='{model}'", "perception.chunks=2x2",
                           "perception.work_width=96", "perception.work_height=64", "failsafe.startup_grace_s=1",
                           "failsafe.max_age_ms=1000"])
    source = PacedSource(video_frames(10), time.monotonic)
    pilot = build_pilot(cfg, source=source)
    assert "onnx" in pilot.perception.name.lower()
    result = pilot.run(max_frames=40)
    assert result.perceived >= 30 and result.faults == 0
    for stage in ("chunk", "infer", "stitch"):  # taken from the estimator's last_timings_ms
        assert result.stage_ms[stage]["n"] == result.perceived
    assert vehicle.setpoints_received > 0


@needs_video
def test_e2e_counts_only_commands_that_went_out(vehicle, tmp_path: Path) -> None:
    """Setpoints limited to 10 Hz (no early send of fresh commands) with frames at 30 Hz: "e2e" (frame available -> its setpoint sent) has one
    sample per behaviour command that was sent, fewer than the frames perceived; superseded ones have none."""
    pilot, _ = make_pilot(vehicle, tmp_path, extra=("mavlink.setpoint_rate_hz=10", "mavlink.fresh_max_rate_hz=0"))
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)
    sent0, perceived0, n0 = pilot.commander.sent_setpoints, pilot.result.perceived, len(pilot.samples["e2e"])
    assert run_until(pilot, lambda: pilot.result.perceived >= perceived0 + 30)
    sent = pilot.commander.sent_setpoints - sent0
    e2e = list(pilot.samples["e2e"])[n0:]
    pilot.shutdown()
    assert 0 < len(e2e) <= sent < 30 * 0.6  # about a third of the commands went out
    assert all(v >= 0.0 for v in e2e)
    r = pilot.result
    assert r.stage_ms["e2e"]["n"] < r.perceived and r.stage_ms["wait"]["n"] == r.frames


def test_sample_ring_keeps_the_newest_in_order_and_summarises() -> None:
    from efn_pilot.pilot import SampleRing, percentile_summary

    ring = SampleRing(4)
    assert len(ring) == 0 and percentile_summary(ring)["n"] == 0
    for v in range(1, 7):
        ring.append(float(v))
    assert len(ring) == 4 and list(ring) == [3.0, 4.0, 5.0, 6.0]
    s = percentile_summary(ring)
    assert s["n"] == 4 and s["max"] == 6.0 and s["p50"] == 4.5


def test_viz_boxes_land_in_image_px_for_a_pooled_flow():
    """A pooled FlowField (grid 22x30 of an 88x120 image): debug boxes are image px, drawn where they belong."""
    from efn_pilot.viz import compose
    frame = np.zeros((88, 120, 3), np.uint8)
    flow = np.zeros((22, 30, 2), np.float32)
    pic = compose(frame, flow, None, {"bbox": (60, 40, 100, 80)}, flow_image_hw=(88, 120))
    red = (pic[:, :120, 2] > 200) & (pic[:, :120, 1] < 50)
    ys, xs = np.nonzero(red)
    assert xs.min() >= 58 and xs.max() <= 102 and ys.min() >= 38 and ys.max() <= 82
    assert pic.shape == (88, 240, 3)
