"""Frame sources: V4L2 device, GStreamer pipeline, video file, image folder, simulator (lazy).

Live sources run one grabber thread that keeps only the newest frame (older ones are dropped and counted) and
reconnects with exponential backoff when the device vanishes. Files either play at their own fps (same grabber,
frames dropped when the consumer is slow) or synchronously, one frame per read, as fast as consumed.
"""
from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Optional, Protocol

import cv2
import numpy as np

from .params_schema import param
from .types import Clock, Frame, FrameSource, SourceEnded, SourceError

log = logging.getLogger("efn_pilot.camera")

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff")


@dataclass(frozen=True)
class CameraParams:
    """Camera capture settings (device sources) and file playback options."""

    width: int = param(640, "capture width requested from the device (files keep their own)", "px", 16, 4096)
    height: int = param(480, "capture height requested from the device (files keep their own)", "px", 16, 4096)
    fps: float = param(30.0, "capture rate requested from the device", "Hz", 1, 240)
    fourcc: str = param("MJPG", "V4L2 pixel format (4 chars; empty = driver default)")
    hfov_deg: float = param(90.0, "horizontal field of view, for the intrinsics", "deg", 10, 179)
    file_pacing: str = param("realtime", "video files/folders: realtime = at their own fps (stale frames dropped), "
                             "asap = one frame per read, as fast as consumed", choices=["realtime", "asap"])
    folder_fps: float = param(30.0, "playback rate of an image folder in realtime pacing", "Hz", 0.1, 1000)
    loop: bool = param(False, "restart files/folders at their end instead of ending (soak runs)")
    reconnect_initial_s: float = param(0.2, "first reconnect delay after a device vanished (doubles each try)",
                                       "s", 0.01, 10)
    reconnect_max_s: float = param(5.0, "longest reconnect delay", "s", 0.1, 120)
    read_timeout_s: float = param(0.05, "longest wait for a new frame in one main-loop iteration", "s", 0.001, 5)


class Capture(Protocol):
    """The part of cv2.VideoCapture the grabber uses (a folder reader implements it too)."""

    def isOpened(self) -> bool: ...

    def read(self) -> tuple[bool, Optional[np.ndarray]]: ...

    def release(self) -> None: ...

    def get(self, prop: int) -> float: ...


class FolderCapture:
    """Sorted image files of a folder as a Capture; unreadable images are skipped with a log line."""

    def __init__(self, folder: Path, fps: float) -> None:
        try:
            self.files = sorted(p for p in Path(folder).iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
        except OSError as exc:
            raise SourceError(f"{folder}: cannot list the image folder ({exc.strerror or exc})") from None
        self.index, self.fps, self.skipped = 0, fps, 0

    def isOpened(self) -> bool:
        """True when the folder held at least one image file."""
        return bool(self.files)

    def read(self) -> tuple[bool, Optional[np.ndarray]]:
        while self.index < len(self.files):
            path = self.files[self.index]
            self.index += 1
            img = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if img is not None:
                return True, img
            self.skipped += 1
            log.warning("image folder: skipping unreadable image %s", path.name)
        return False, None

    def release(self) -> None:
        """Nothing to close: the next read() ends the folder."""
        self.index = len(self.files)

    def get(self, prop: int) -> float:
        """The cv2.CAP_PROP_FPS (Hz) and CAP_PROP_FRAME_COUNT a VideoCapture would report; 0 for the rest."""
        if prop == cv2.CAP_PROP_FPS:
            return self.fps
        if prop == cv2.CAP_PROP_FRAME_COUNT:
            return float(len(self.files))
        return 0.0


class CaptureSource:
    """FrameSource over a Capture factory: live (reconnecting), file at own fps, or file as fast as read."""

    def __init__(self, name: str, opener: Callable[[], Capture], clock: Clock, *, live: bool,
                 threaded: bool = True, loop: bool = False, pace_fps: float | None = None,
                 reconnect_initial_s: float = 0.2, reconnect_max_s: float = 5.0) -> None:
        self.name, self._opener, self._clock = name, opener, clock
        self.live, self.threaded, self.loop, self.pace_fps = live, threaded, loop, pace_fps
        self.reconnect_initial_s, self.reconnect_max_s = reconnect_initial_s, reconnect_max_s
        self._cap: Optional[Capture] = None
        self._cond = threading.Condition()
        self._latest: Optional[Frame] = None
        self._returned_seq = -1
        self._seq = 0
        self._dropped = 0
        self._ended = False
        self._error: Optional[str] = None
        self._stop = threading.Event()
        self._thread: Optional[threading.Thread] = None
        self.reconnects = 0
        self._expected_frames = 0
        self.last_wait_s = 0.0  # how long the last read() blocked before its frame was available (clock s)

    # -- lifecycle --------------------------------------------------------------------------------------------
    def start(self) -> None:
        """Open the capture now (SourceError at startup when it cannot open) and start the grabber."""
        self._cap = self._open_checked()
        if self.threaded:
            self._thread = threading.Thread(target=self._grab_loop, name=f"grab:{self.name}", daemon=True)
            self._thread.start()

    def stop(self) -> None:
        """Stop the grabber (joined for up to 2 s) and release the capture; safe to call twice."""
        self._stop.set()
        with self._cond:
            self._cond.notify_all()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        if self._cap is not None:
            self._cap.release()
            self._cap = None

    @property
    def dropped(self) -> int:
        """Frames the grabber replaced before the consumer read them (stale frames dropped)."""
        return self._dropped

    # -- consumer ---------------------------------------------------------------------------------------------
    def read(self, timeout_s: float) -> Optional[Frame]:
        """The newest frame not returned before, None if none arrived within timeout_s; SourceEnded at the end."""
        if not self.threaded:
            self.last_wait_s = 0.0  # decoding is the read's own work, not waiting
            return self._read_sync()
        t_call = self._clock()
        with self._cond:
            if not self._has_new():
                self._cond.wait_for(lambda: self._has_new() or self._ended or self._error is not None
                                    or self._stop.is_set(), timeout=timeout_s)
            if self._has_new():
                assert self._latest is not None
                self._returned_seq = self._latest.seq
                self.last_wait_s = max(self._latest.timestamp_s - t_call, 0.0)
                return self._latest
            if self._error is not None:
                raise SourceError(self._error)
            if self._ended:
                raise SourceEnded(f"{self.name}: end of stream")
            return None

    def _has_new(self) -> bool:
        return self._latest is not None and self._latest.seq > self._returned_seq

    def _read_sync(self) -> Frame:
        if self._cap is None:
            raise SourceEnded(f"{self.name}: not started or already ended")
        img = self._next_image()
        if img is None:
            raise SourceEnded(f"{self.name}: end of stream")
        frame = Frame(img, self._clock(), self._seq, {"source": self.name})
        self._seq += 1
        return frame

    # -- producer ---------------------------------------------------------------------------------------------
    def _open_checked(self) -> Capture:
        try:
            cap = self._opener()
        except cv2.error as exc:
            raise SourceError(f"{self.name}: cannot open ({exc})") from None
        if cap is None or not cap.isOpened():
            raise SourceError(f"{self.name}: cannot open (missing, busy, corrupt or unsupported format)")
        self._expected_frames = int(max(cap.get(cv2.CAP_PROP_FRAME_COUNT), 0)) if not self.live else 0
        return cap

    def _next_image(self) -> Optional[np.ndarray]:
        """Next decoded image of a file (restarting when looping), None at its end; logs early ends."""
        assert self._cap is not None
        for attempt in range(2):
            try:
                ok, img = self._cap.read()
            except cv2.error as exc:
                log.error("%s: decode error after %d frames: %s", self.name, self._seq, exc)
                ok, img = False, None
            if ok and img is not None:
                return img
            if self._expected_frames and self._seq + 1 < self._expected_frames and attempt == 0:
                log.warning("%s: stream ended after %d of %d frames (truncated or corrupt file)",
                            self.name, self._seq, self._expected_frames)
            if not self.loop or attempt == 1:
                return None
            self._cap.release()
            self._cap = self._open_checked()
        return None

    def _grab_loop(self) -> None:
        """The grabber thread: any failure it cannot recover from ends the source with its reason.

        Why: an exception that killed this thread silently (a looping file deleted under it, a folder that became
        unreadable) left read() returning None forever, so the daemon held in CRITICAL instead of ending with
        "source failed" for systemd to restart it.
        """
        try:
            self._grab_frames()
        except Exception as exc:  # noqa: BLE001 - reported to the consumer, which decides
            with self._cond:
                self._error = f"{self.name}: grabber stopped: {exc}"
                self._cond.notify_all()

    def _grab_frames(self) -> None:
        backoff_s = self.reconnect_initial_s
        t0 = self._clock()
        n_played = 0
        while not self._stop.is_set():
            if self._cap is None:  # live device vanished: reconnect with exponential backoff
                if self._stop.wait(backoff_s):
                    break
                try:
                    self._cap = self._open_checked()
                    log.warning("%s: reconnected after %d tries", self.name, self.reconnects)
                    backoff_s = self.reconnect_initial_s
                except SourceError:
                    self.reconnects += 1
                    backoff_s = min(backoff_s * 2, self.reconnect_max_s)
                continue
            if self.live:
                try:
                    ok, img = self._cap.read()
                except cv2.error as exc:
                    log.error("%s: capture error: %s", self.name, exc)
                    ok, img = False, None
                if not ok or img is None:
                    log.warning("%s: device lost; reconnecting (backoff %.2f-%.1f s)", self.name,
                                self.reconnect_initial_s, self.reconnect_max_s)
                    self._cap.release()
                    self._cap = None
                    self.reconnects += 1
                    continue
            else:
                img = self._next_image()
                if img is None:
                    with self._cond:
                        self._ended = True
                        self._cond.notify_all()
                    return
                if self.pace_fps:  # play at the file's own rate
                    n_played += 1
                    due = t0 + n_played / self.pace_fps
                    wait = due - self._clock()
                    if wait > 0 and self._stop.wait(wait):
                        break
            self._publish(img)

    def _publish(self, img: np.ndarray) -> None:
        with self._cond:
            if self._latest is not None and self._latest.seq > self._returned_seq:
                self._dropped += 1  # the consumer never saw the previous one
            self._latest = Frame(img, self._clock(), self._seq, {"source": self.name})
            self._seq += 1
            self._cond.notify_all()


def gstreamer_available() -> bool:
    """True when this OpenCV build has the GStreamer backend."""
    for line in cv2.getBuildInformation().splitlines():
        if line.strip().startswith("GStreamer:"):
            return "YES" in line
    return False


def _v4l2_opener(dev: int | str, cam: CameraParams) -> Callable[[], Capture]:
    def open_device() -> Capture:
        cap = cv2.VideoCapture(dev, cv2.CAP_V4L2)
        if cap.isOpened():
            if cam.fourcc:
                cap.set(cv2.CAP_PROP_FOURCC, cv2.VideoWriter_fourcc(*cam.fourcc[:4].ljust(4)))
            cap.set(cv2.CAP_PROP_FRAME_WIDTH, cam.width)
            cap.set(cv2.CAP_PROP_FRAME_HEIGHT, cam.height)
            cap.set(cv2.CAP_PROP_FPS, cam.fps)
            cap.set(cv2.CAP_PROP_BUFFERSIZE, 1)
        return cap
    return open_device


def open_source(spec: str, cam: CameraParams, clock: Clock, sim_vehicle: Any = None) -> FrameSource:
    """Source spec -> FrameSource (not started). SourceError for specs that cannot work on this machine.

    sim_vehicle: the config's QuadParams for a sim: source (None = the simulator's defaults)."""
    spec = str(spec).strip()
    if spec.startswith("sim:"):
        from .sim.source import parse_sim_source  # lazy: the runtime on a vehicle never loads the simulator

        src: Any = parse_sim_source(spec, cam=cam, quad=sim_vehicle)
        return src
    common = dict(reconnect_initial_s=cam.reconnect_initial_s, reconnect_max_s=cam.reconnect_max_s)
    if spec.startswith("gst:"):
        if not gstreamer_available():
            raise SourceError(f"{spec[:40]}: this OpenCV build has no GStreamer support (cv2 GStreamer: NO); "
                              "use a V4L2 device or install an OpenCV built with GStreamer")
        pipeline = spec[4:]
        return CaptureSource(spec, lambda: cv2.VideoCapture(pipeline, cv2.CAP_GSTREAMER), clock, live=True,
                             **common)
    if spec.isdigit() or spec.startswith("/dev/"):
        dev: int | str = int(spec) if spec.isdigit() else spec
        return CaptureSource(f"v4l2:{spec}", _v4l2_opener(dev, cam), clock, live=True, **common)
    path = Path(spec)
    realtime = cam.file_pacing == "realtime"
    if path.is_dir():
        folder = FolderCapture(path, cam.folder_fps)
        if not folder.files:
            raise SourceError(f"{path}: image folder holds no images ({', '.join(IMAGE_SUFFIXES)})")
        return CaptureSource(f"folder:{path.name}", lambda: FolderCapture(path, cam.folder_fps), clock,
                             live=False, threaded=realtime, loop=cam.loop,
                             pace_fps=cam.folder_fps if realtime else None, **common)
    if not path.is_file():
        raise SourceError(f"{spec}: no such video file, folder or device")
    probe = cv2.VideoCapture(str(path))
    fps = float(probe.get(cv2.CAP_PROP_FPS)) if probe.isOpened() else 0.0
    probe.release()
    return CaptureSource(f"file:{path.name}", lambda: cv2.VideoCapture(str(path)), clock, live=False,
                         threaded=realtime, loop=cam.loop,
                         pace_fps=(fps if 0 < fps < 1000 else 30.0) if realtime else None, **common)
