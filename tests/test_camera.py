"""Frame sources on real video files and image folders; device loss via a capture that unplugs mid-run."""
from __future__ import annotations

import logging
import threading
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.camera import CameraParams, CaptureSource, FolderCapture, gstreamer_available, open_source
from efn_pilot.types import SourceEnded, SourceError

VIDEO_DIR = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "video"
BIKES, TREE = VIDEO_DIR / "bikes.mp4", VIDEO_DIR / "tree.avi"
needs_video = pytest.mark.skipif(not BIKES.is_file() or not TREE.is_file(),
                                 reason="shared videos (../shared/data/video) not present")


class StepClock:
    """Injected clock that advances 1 ms per call: timestamps are deterministic and strictly increasing."""

    def __init__(self) -> None:
        self.t = 100.0
        self.lock = threading.Lock()

    def __call__(self) -> float:
        with self.lock:
            self.t += 0.001
            return self.t


def write_clip(path: Path, n: int, size: tuple[int, int] = (64, 48), fps: float = 25.0) -> Path:
    """A real mp4 of n frames whose mean brightness encodes the frame index (10, 20, ...)."""
    w = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
    for i in range(n):
        w.write(np.full((size[1], size[0], 3), min(8 * (i + 1), 255), np.uint8))
    w.release()
    return path


def drain(src, limit: int = 10_000) -> list:
    frames = []
    with pytest.raises(SourceEnded):
        for _ in range(limit):
            f = src.read(1.0)
            if f is not None:
                frames.append(f)
    return frames


def test_video_file_asap_plays_every_frame_in_order_then_ends(tmp_path: Path) -> None:
    clip = write_clip(tmp_path / "clip.mp4", 12)
    src = open_source(str(clip), CameraParams(file_pacing="asap"), StepClock())
    src.start()
    frames = drain(src)
    src.stop()
    assert len(frames) == 12 and src.dropped == 0
    assert [f.seq for f in frames] == list(range(12))
    ts = [f.timestamp_s for f in frames]
    assert all(b > a for a, b in zip(ts, ts[1:]))
    means = [float(f.image.mean()) for f in frames]
    assert all(b > a for a, b in zip(means, means[1:]))  # really in file order
    assert frames[0].image.shape == (48, 64, 3)


def test_realtime_file_drops_stale_frames_for_a_slow_consumer(tmp_path: Path) -> None:
    clip = write_clip(tmp_path / "clip.mp4", 30, fps=200.0)
    src = open_source(str(clip), CameraParams(file_pacing="realtime"), time.monotonic)
    src.start()
    got = []
    with pytest.raises(SourceEnded):
        while True:
            f = src.read(1.0)
            if f is not None:
                got.append(f)
                time.sleep(0.03)  # consumer at ~30 Hz against a 200 fps file
    src.stop()
    assert src.dropped > 0
    assert len(got) + src.dropped == 30  # every frame either consumed or counted as dropped
    assert [f.seq for f in got] == sorted(f.seq for f in got)


def test_loop_restarts_a_file(tmp_path: Path) -> None:
    clip = write_clip(tmp_path / "clip.mp4", 5)
    src = open_source(str(clip), CameraParams(file_pacing="asap", loop=True), StepClock())
    src.start()
    frames = [src.read(1.0) for _ in range(12)]
    src.stop()
    assert [f.seq for f in frames] == list(range(12))
    assert abs(float(frames[5].image.mean()) - float(frames[0].image.mean())) < 3


def test_image_folder_is_sorted_and_skips_unreadable_images(tmp_path: Path, caplog) -> None:
    for i in (3, 1, 2):
        cv2.imwrite(str(tmp_path / f"img_{i:03d}.png"), np.full((16, 24, 3), 40 * i, np.uint8))
    (tmp_path / "img_002b.png").write_bytes(b"not a png")
    (tmp_path / "notes.txt").write_text("ignored")
    src = open_source(str(tmp_path), CameraParams(file_pacing="asap"), StepClock())
    src.start()
    with caplog.at_level(logging.WARNING, logger="efn_pilot.camera"):
        frames = drain(src)
    assert [int(f.image.mean()) for f in frames] == [40, 80, 120]
    assert "img_002b.png" in caplog.text


@needs_video
def test_truncated_mp4_is_a_clear_source_error(tmp_path: Path) -> None:
    bad = tmp_path / "cut.mp4"
    data = BIKES.read_bytes()
    bad.write_bytes(data[: len(data) // 2])  # moov atom is at the end: the file cannot be opened
    src = open_source(str(bad), CameraParams(), StepClock())
    with pytest.raises(SourceError, match="cut.mp4: cannot open"):
        src.start()


@needs_video
def test_truncated_avi_ends_early_with_a_log_line(tmp_path: Path, caplog) -> None:
    bad = tmp_path / "cut.avi"
    data = TREE.read_bytes()
    bad.write_bytes(data[: len(data) // 20])
    src = open_source(str(bad), CameraParams(file_pacing="asap"), StepClock())
    src.start()
    with caplog.at_level(logging.WARNING, logger="efn_pilot.camera"):
        frames = drain(src)
    src.stop()
    assert 0 < len(frames) < 444
    assert "truncated or corrupt" in caplog.text


def test_missing_and_garbage_files_raise_source_error(tmp_path: Path) -> None:
    with pytest.raises(SourceError, match="no such video file"):
        open_source(str(tmp_path / "nope.mp4"), CameraParams(), StepClock())
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(np.random.default_rng(0).integers(0, 255, 5000, dtype=np.uint8).tobytes())
    with pytest.raises(SourceError, match="junk.mp4"):
        open_source(str(junk), CameraParams(), StepClock()).start()
    (tmp_path / "empty").mkdir()
    with pytest.raises(SourceError, match="holds no images"):
        open_source(str(tmp_path / "empty"), CameraParams(), StepClock())


@pytest.mark.skipif(gstreamer_available(), reason="this OpenCV has GStreamer: nothing to refuse")
def test_gstreamer_without_support_is_refused_clearly() -> None:
    with pytest.raises(SourceError, match="no GStreamer support"):
        open_source("gst:videotestsrc ! appsink", CameraParams(), StepClock())


def test_missing_v4l2_device_fails_at_startup() -> None:
    src = open_source("/dev/video-does-not-exist", CameraParams(), StepClock())
    with pytest.raises(SourceError, match="cannot open"):
        src.start()


class Unpluggable:
    """Capture over real decoded frames that 'unplugs' after `alive` reads; reopening fails while unplugged."""

    def __init__(self, folder: Path, plug: dict) -> None:
        self.inner, self.plug = FolderCapture(folder, 30.0), plug

    def isOpened(self) -> bool:
        return self.plug["present"]

    def read(self):
        self.plug["reads"] += 1
        if self.plug["reads"] == self.plug["unplug_at"]:
            self.plug["present"] = False
        if not self.plug["present"]:
            return False, None
        ok, img = self.inner.read()
        if not ok:  # wrap around: a live camera never ends
            self.inner.index = 0
            ok, img = self.inner.read()
        time.sleep(0.005)
        return ok, img

    def release(self) -> None:
        pass

    def get(self, prop: int) -> float:
        return 0.0


def test_live_device_vanishes_and_reconnects_with_backoff(tmp_path: Path, caplog) -> None:
    for i in range(4):
        cv2.imwrite(str(tmp_path / f"{i}.png"), np.full((8, 8, 3), 50 + i, np.uint8))
    plug = {"present": True, "reads": 0, "unplug_at": 10}
    opens = []

    def opener() -> Unpluggable:
        opens.append(time.monotonic())
        return Unpluggable(tmp_path, plug)

    src = CaptureSource("v4l2:test", opener, time.monotonic, live=True, reconnect_initial_s=0.02,
                        reconnect_max_s=0.08)
    with caplog.at_level(logging.WARNING, logger="efn_pilot.camera"):
        src.start()
        before = [src.read(1.0) for _ in range(3)]
        deadline = time.monotonic() + 5
        while src.reconnects < 4 and time.monotonic() < deadline:
            time.sleep(0.01)
        stale = src.read(0.01)  # at most the one frame queued before the unplug; nothing new while unplugged
        assert src.read(0.05) is None
        last_seq = stale.seq if stale is not None else before[-1].seq
        plug["present"] = True  # plugged back in
        after = None
        while after is None and time.monotonic() < deadline:
            after = src.read(0.5)
        src.stop()
    assert all(f is not None for f in before)
    assert after is not None and after.seq > last_seq
    assert "device lost" in caplog.text and "reconnected" in caplog.text
    gaps = np.diff(opens[1:])  # delays between failed reopen attempts grow, capped at reconnect_max_s
    assert len(gaps) >= 3 and gaps[-1] >= gaps[0]


def test_a_looping_file_deleted_under_the_grabber_ends_the_source_with_its_reason(tmp_path: Path) -> None:
    clip = write_clip(tmp_path / "clip.mp4", 3)
    src = open_source(str(clip), CameraParams(file_pacing="realtime", loop=True), time.monotonic)
    src.start()
    clip.unlink()  # the grabber's re-open at the end of the clip now fails
    with pytest.raises(SourceError, match="clip.mp4: grabber stopped: .*cannot open"):
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            src.read(0.1)
    src.stop()


def test_an_unlistable_image_folder_is_a_source_error(tmp_path: Path, monkeypatch) -> None:
    def refuse(self):  # what a folder without read permission does for a non-root user
        raise PermissionError(13, "Permission denied")
    monkeypatch.setattr(Path, "iterdir", refuse)
    with pytest.raises(SourceError, match="cannot list the image folder"):
        FolderCapture(tmp_path, 10.0)
