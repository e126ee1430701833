"""Fault tests: each gives a clear log line, a hold where a vehicle is connected, and no crash loop.

Real parts throughout: SimArduCopter on loopback UDP, the real Commander, OpenCV DIS perception, real (damaged)
video files, a subprocess daemon stopped with SIGTERM while systemd's notify socket is emulated.
"""
from __future__ import annotations

import logging
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot import daemon_cli
from efn_pilot.camera import CaptureSource
from efn_pilot.health import Health
from efn_pilot.sdnotify import Notifier
from efn_pilot.sim.autopilot import SimArduCopter, free_udp_port
from efn_pilot.sim.dynamics import QuadDynamics, QuadParams

from test_camera import Unpluggable
from test_pilot import make_pilot, run_until, settled_vel

REPO = Path(__file__).resolve().parents[1]
VIDEO_DIR = REPO / ".." / "shared" / "data" / "video"
BIKES, TREE = VIDEO_DIR / "bikes.mp4", VIDEO_DIR / "tree.avi"
needs_video = pytest.mark.skipif(not BIKES.is_file() or not TREE.is_file(),
                                 reason="shared videos (../shared/data/video) not present")
HOLD = (0.0, 0.0, 0.0)


def new_vehicle(port: int) -> SimArduCopter:
    sim = SimArduCopter(f"udpin:127.0.0.1:{port}", QuadDynamics(QuadParams()), time.monotonic,
                        start_armed_guided=True, start_alt_m=1.5, heartbeat_hz=10.0)
    sim.start_realtime(rate_hz=100.0)
    sim.port = port
    return sim


@pytest.fixture
def vehicle():
    sim = new_vehicle(free_udp_port())
    yield sim
    sim.stop()


def daemon_args(source: Path | str, port: int, *extra: str) -> list[str]:
    return ["--mode", "free_space", "--source", str(source), "--mavlink", f"udpout:127.0.0.1:{port}",
            "--backend", "dis", "--set", "perception.dis_preset=ultrafast", "--set", "failsafe.startup_grace_s=1",
            *extra]


# ---------------------------------------------------------------- startup failures: one line, exit 3 / 2
@needs_video
def test_truncated_mp4_fails_startup_with_one_line(tmp_path: Path, capsys) -> None:
    cut = tmp_path / "cut.mp4"
    data = BIKES.read_bytes()
    cut.write_bytes(data[: len(data) * 2 // 3])
    assert daemon_cli.main(daemon_args(cut, 9)) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: startup failed: file:cut.mp4: cannot open")


@pytest.mark.parametrize("kind", ["missing", "corrupt"])
def test_missing_or_corrupt_model_fails_startup_with_one_line(tmp_path: Path, capsys, kind: str) -> None:
    model = tmp_path / "model.onnx"
    if kind == "corrupt":
        model.write_bytes(b"\x08\x07garbage, not a protobuf" * 50)
    args = daemon_args(tmp_path, 9)
    args[args.index("dis")] = "onnx"
    assert daemon_cli.main(args + ["--set", f"perception.model_path='{model}'"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: startup failed:") and "model.onnx" in err[0]


def test_invalid_config_exits_2_before_touching_anything(capsys) -> None:
    assert daemon_cli.main(["--mode", "dodge", "--set", "mavlink.setpoint_rate_hz=0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "mavlink.setpoint_rate_hz: 0 is out of range" in err[0]


@pytest.mark.parametrize("flag, key", [("--log-dir", "logging.log_dir"), ("--viz", "logging.viz_path")])
def test_unusable_log_or_viz_path_exits_2_before_flying(tmp_path: Path, capsys, flag: str, key: str) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")  # a path under a regular file can never be created
    target = blocker / "logs" if flag == "--log-dir" else blocker / "viz.mp4"
    assert daemon_cli.main(["--mode", "dodge", "--source", "sim:dodge?seed=2", "--max-frames", "4",
                            flag, str(target)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith(f"error: {key} {target}: cannot create")


@pytest.mark.parametrize("flag, value", [("--max-seconds", "-1"), ("--max-seconds", "nan"), ("--max-frames", "0")])
def test_run_limits_that_would_end_the_run_unflown_are_usage_errors(capsys, flag: str, value: str) -> None:
    with pytest.raises(SystemExit) as done:
        daemon_cli.main(["--source", "sim:dodge", flag, value])
    assert done.value.code == 2
    assert f"argument {flag}: {value}: must be" in capsys.readouterr().err


def test_a_failing_debug_video_is_turned_off_and_the_flight_goes_on(tmp_path: Path, monkeypatch, caplog) -> None:
    from efn_pilot import viz

    def broken_write(self, *args, **kwargs):
        raise cv2.error("codec gone")
    monkeypatch.setattr(viz.Viz, "write", broken_write)
    with caplog.at_level(logging.INFO):
        rc = daemon_cli.main(["--mode", "dodge", "--source", "sim:dodge?seed=2", "--max-frames", "8",
                              "--viz", str(tmp_path / "v.mp4")])
    assert rc == 0
    assert sum("debug video" in r.getMessage() and "turned off" in r.getMessage() for r in caplog.records) == 1
    assert "done (max_frames 8): 8 frames" in caplog.text


def test_an_internal_error_in_the_loop_exits_1_with_one_line_after_the_final_hold(monkeypatch, capsys) -> None:
    from efn_pilot import pilot

    def broken_step(self):
        raise ZeroDivisionError("a bug")
    from efn_pilot.mavlink import Commander

    monkeypatch.setattr(pilot.Pilot, "step", broken_step)
    reasons: list[str] = []
    real_submit = Commander.submit
    monkeypatch.setattr(Commander, "submit", lambda self, cmd: (reasons.append(cmd.reason), real_submit(self, cmd)))
    assert daemon_cli.main(["--mode", "dodge", "--source", "sim:dodge?seed=2", "--max-frames", "8"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: internal error (ZeroDivisionError: a bug); final hold sent")
    assert reasons and reasons[-1] == "hold: shutdown"


def test_unreachable_camera_fails_startup(capsys) -> None:
    assert daemon_cli.main(daemon_args("/dev/video-missing", 9)) == 3
    assert "v4l2:/dev/video-missing: cannot open" in capsys.readouterr().err


def test_unopenable_link_fails_startup(tmp_path: Path, capsys) -> None:
    cv2.imwrite(str(tmp_path / "a.png"), np.zeros((32, 32, 3), np.uint8))
    args = daemon_args(tmp_path, 9)
    args[args.index("--mavlink") + 1] = "/dev/ttyNOPE,57600"
    assert daemon_cli.main(args) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: startup failed: cannot open mavlink url '/dev/ttyNOPE")


def test_sim_source_runs_with_no_hardware_and_no_mavlink_option(capsys, caplog) -> None:
    with caplog.at_level(logging.INFO, logger="efn_pilot.daemon"):
        rc = daemon_cli.main(["--mode", "dodge", "--source", "sim:dodge?seed=2", "--max-frames", "8",
                              "--backend", "dis", "--set", "camera.width=96", "--set", "camera.height=64"])
    assert rc == 0, capsys.readouterr().err
    sent = re.search(r"done \(max_frames 8\): 8 frames, .* (\d+) setpoints sent", caplog.text)
    assert sent and int(sent.group(1)) > 0  # talked to the simulator's own autopilot without --mavlink


# ---------------------------------------------------------------- runtime faults with a vehicle connected
@needs_video
def test_truncated_avi_mid_run_ends_cleanly_with_final_hold(tmp_path: Path, caplog, vehicle) -> None:
    cut = tmp_path / "cut.avi"
    data = TREE.read_bytes()
    cut.write_bytes(data[: len(data) // 3])  # ~1.5 s at the file's own 15 fps: the link is up by then
    with caplog.at_level(logging.INFO):
        rc = daemon_cli.main(daemon_args(cut, vehicle.port))
    assert rc == 0
    assert "truncated or corrupt" in caplog.text and "source ended" in caplog.text
    assert vehicle.setpoints_received > 0 and settled_vel(vehicle, HOLD) == HOLD


def test_camera_vanishes_mid_run_then_returns(tmp_path: Path, vehicle, caplog) -> None:
    for i in range(6):
        img = np.zeros((112, 160, 3), np.uint8)
        cv2.circle(img, (40 + 10 * i, 56), 20, (255, 255, 255), -1)
        cv2.imwrite(str(tmp_path / f"{i}.png"), img)
    plug = {"present": True, "reads": 0, "unplug_at": 10**9}
    pilot, _ = make_pilot(vehicle, tmp_path, extra=("mavlink.brake_after_s=0",))
    cam = CaptureSource("v4l2:fake", lambda: Unpluggable(tmp_path, plug), time.monotonic, live=True,
                        reconnect_initial_s=0.02, reconnect_max_s=0.1)
    pilot.source = cam
    pilot.start()
    with caplog.at_level(logging.WARNING):
        assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)
        plug["unplug_at"] = plug["reads"] + 1  # the device vanishes
        assert run_until(pilot, lambda: pilot.health.report.state is Health.DEGRADED, timeout_s=3)
        assert settled_vel(vehicle, HOLD) == HOLD
        run_until(pilot, lambda: cam.reconnects >= 3, timeout_s=3)
        plug["present"] = True
        assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE, timeout_s=5)
    pilot.shutdown()
    assert "device lost" in caplog.text and "reconnected" in caplog.text
    assert "ACTIVE->DEGRADED: frame age" in caplog.text


@needs_video
def test_mavlink_peer_disappears_and_returns(tmp_path: Path, vehicle) -> None:
    pilot, _ = make_pilot(vehicle, tmp_path, extra=("mavlink.brake_after_s=0",))
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)
    vehicle.stop()  # the flight controller goes silent; its port closes
    assert run_until(pilot, lambda: pilot.health.report.state is Health.DEGRADED, timeout_s=3)
    assert "link" in pilot.health.report.reason_text
    sent_while_down = pilot.commander.sent_setpoints
    run_until(pilot, lambda: False, timeout_s=0.3)
    assert pilot.commander.sent_setpoints == sent_while_down  # nothing streamed into the void
    back = new_vehicle(vehicle.port)  # it comes back on the same port
    try:
        assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE, timeout_s=5)
        assert run_until(pilot, lambda: len(back.accepted) >= 5, timeout_s=5)
    finally:
        pilot.shutdown()
        back.stop()
    assert any(t[1:3] == ("DEGRADED", "ACTIVE") for t in pilot.result.transitions)


@needs_video
def test_garbage_bytes_on_the_link_do_not_disturb_the_loop(tmp_path: Path, vehicle) -> None:
    pilot, _ = make_pilot(vehicle, tmp_path)
    pilot.start()
    assert run_until(pilot, lambda: pilot.health.report.state is Health.ACTIVE)
    addr = pilot.commander._conn.port.getsockname()  # the daemon's own UDP socket
    rng = np.random.default_rng(7)
    junk = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    n0 = len(vehicle.accepted)
    for _ in range(40):
        junk.sendto(rng.integers(0, 256, int(rng.integers(1, 300)), dtype=np.uint8).tobytes(), addr)
        junk.sendto(b"\xfd\x09\x00\x00\x00\x01\x01\x00\x00\x00" + bytes(20), addr)  # a v2 start, bad CRC
        pilot.step()
    junk.close()
    assert run_until(pilot, lambda: len(vehicle.accepted) >= n0 + 10, timeout_s=5)
    assert pilot.health.report.state is Health.ACTIVE
    pilot.shutdown()
    assert pilot.result.faults == 0


# ---------------------------------------------------------------- signals and sd_notify
def test_second_signal_forces_exit() -> None:
    stop, codes = threading.Event(), []
    handler = daemon_cli.SignalStop(stop, force_exit=codes.append)
    handler._handle(signal.SIGTERM, None)
    assert stop.is_set() and codes == []
    handler._handle(signal.SIGINT, None)
    assert codes == [130]


def test_notifier_abstract_socket_and_watchdog_rate() -> None:
    name = f"@efn-test-{os.getpid()}-{time.monotonic_ns()}"
    rx = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    rx.bind("\0" + name[1:])
    rx.settimeout(1.0)
    t = [0.0]
    n = Notifier({"NOTIFY_SOCKET": name, "WATCHDOG_USEC": "1000000"}, clock=lambda: t[0])
    n.ready(), n.ready(), n.watchdog(), n.watchdog()
    t[0] = 0.6
    n.watchdog()
    n.stopping()
    got = [rx.recv(256).decode() for _ in range(4)]
    rx.close()
    assert got == ["READY=1\nSTATUS=running", "WATCHDOG=1", "WATCHDOG=1", "STOPPING=1"]
    assert not Notifier({}).enabled and Notifier({}).notify("READY=1") is False


@needs_video
def test_sigterm_to_subprocess_daemon_sends_final_hold(vehicle, tmp_path: Path) -> None:
    name = f"@efn-test-{os.getpid()}-{time.monotonic_ns()}"
    rx = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    rx.bind("\0" + name[1:])
    rx.settimeout(0.2)
    env = dict(os.environ, NOTIFY_SOCKET=name, WATCHDOG_USEC="400000", PYTHONUNBUFFERED="1")
    env.pop("WATCHDOG_PID", None)
    cmd = [sys.executable, "-m", "efn_pilot.cli", "run",
           *daemon_args(TREE, vehicle.port, "--set", "camera.loop=true", "--log-dir", str(tmp_path))]
    proc = subprocess.Popen(cmd, cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    msgs: list[str] = []
    try:
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline and (len(vehicle.accepted) < 10 or "READY=1\nSTATUS=running" not in msgs):
            assert proc.poll() is None, proc.stdout.read()
            try:
                msgs.append(rx.recv(256).decode())
            except socket.timeout:
                pass
        assert len(vehicle.accepted) >= 10, "daemon never streamed setpoints"
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=15)
    finally:
        if proc.poll() is None:
            proc.kill()
    while True:
        try:
            msgs.append(rx.recv(256).decode())
        except (socket.timeout, BlockingIOError):
            break
    rx.close()
    assert proc.returncode == 0, out
    assert "SIGTERM: stopping" in out and "ACTIVE->TERMINATION" in out
    assert settled_vel(vehicle, HOLD) == HOLD  # the final setpoint the vehicle obeyed is a zero-velocity hold
    assert "READY=1\nSTATUS=running" in msgs and "WATCHDOG=1" in msgs and msgs[-1] == "STOPPING=1"
    assert list(tmp_path.glob("flight-*.jsonl")) and list(tmp_path.glob("mavlink-*.tlog"))
