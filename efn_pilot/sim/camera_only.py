"""Camera-only simulation: render what a real autopilot's camera would see, so the daemon can fly ArduPilot SITL.

The vehicle is real (SITL or hardware on a tether); only the camera is simulated. The pose comes from
LOCAL_POSITION_NED + ATTITUDE read with pymavlink, either from the daemon's own Commander (pose_fn, no second
link) or from a separate connection (url: its own reader thread, which requests both streams). Frames are
paced by the wall clock at cam.fps; the scene's world keeps collision and clearance metrics for the real pose.
LOCAL_POSITION_NED's origin (SITL home, on the ground) is the scene origin: the floor is z = 0.
"""
from __future__ import annotations

import json
import threading
import time
from types import SimpleNamespace
from typing import Any, Callable, Optional

import numpy as np

from ..types import Clock, Frame, SourceEnded, SourceError, VehicleState
from .renderer import CameraPose, Renderer, RenderOutput
from .scenes import make_scene
from .world import SimWorld

PoseFn = Callable[[], VehicleState]


class _PoseVehicle:
    """Adapter: the world reads .state.pos_ned_m; here it is the latest telemetry position."""

    def __init__(self, source: "CameraOnlySource") -> None:
        self._source = source

    @property
    def state(self) -> SimpleNamespace:
        st = self._source.vehicle_state()
        return SimpleNamespace(pos_ned_m=np.asarray(st.position_ned_m, float))


class MavlinkPoseReader:
    """Own pymavlink link: a reader thread keeps the newest ATTITUDE + LOCAL_POSITION_NED as a VehicleState."""

    def __init__(self, url: str, clock: Clock, rate_hz: float = 50.0, source_system: int = 1,
                 source_component: int = 192) -> None:
        from .. import mavlink_link

        self._link = mavlink_link
        self._conn = mavlink_link.open_connection(url, source_system, source_component)
        self._clock, self._rate_hz = clock, rate_hz
        self._state = VehicleState()
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._requested = False
        self._thread = threading.Thread(target=self._loop, name="efn-camera-pose", daemon=True)
        self._thread.start()

    def state(self) -> VehicleState:
        with self._lock:
            return self._state

    def _request(self, target_system: int, target_component: int) -> None:
        mav = self._link.mavlink
        for msg_id in (mav.MAVLINK_MSG_ID_ATTITUDE, mav.MAVLINK_MSG_ID_LOCAL_POSITION_NED):
            self._conn.mav.command_long_send(target_system, target_component, mav.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                             msg_id, int(1e6 / self._rate_hz), 0, 0, 0, 0, 0)
        self._requested = True

    def _loop(self) -> None:
        next_hb = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if now >= next_hb:  # a heartbeat so that udpin/udpout peers learn about us
                self._conn.mav.heartbeat_send(18, 8, 0, 0, 0)
                next_hb = now + 1.0
            try:
                msg = self._conn.recv_match(blocking=True, timeout=0.05)
            except (OSError, ValueError):
                continue
            if msg is None:
                continue
            kind = msg.get_type()
            if kind == "HEARTBEAT" and not self._requested and msg.get_srcComponent() == 1:
                self._request(msg.get_srcSystem(), msg.get_srcComponent())
            with self._lock:
                st = self._state
                if kind == "ATTITUDE":
                    self._state = VehicleState(**{**st.__dict__, "timestamp_s": self._clock(), "roll_rad": msg.roll,
                                                  "pitch_rad": msg.pitch, "yaw_rad": msg.yaw, "has_attitude": True,
                                                  "rates_frd_rad_s": (msg.rollspeed, msg.pitchspeed, msg.yawspeed)})
                elif kind == "LOCAL_POSITION_NED":
                    self._state = VehicleState(**{**st.__dict__, "timestamp_s": self._clock(), "has_position": True,
                                                  "position_ned_m": (msg.x, msg.y, msg.z),
                                                  "velocity_ned_m_s": (msg.vx, msg.vy, msg.vz)})

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        try:
            self._conn.close()
        except OSError:
            pass


class CameraOnlySource:
    """FrameSource: renders the scenario from the real vehicle's pose at cam.fps (wall clock)."""

    def __init__(self, scenario: str, seed: int, cam: Any, pose_fn: Optional[PoseFn] = None, url: Optional[str] = None,
                 clock: Clock = time.monotonic, vehicle_radius_m: float = 0.1, texture_size: int = 256) -> None:
        self.scenario, self.seed = scenario, int(seed)
        self.clock = clock
        self.fps = float(getattr(cam, "fps", 30.0))
        self.scene = make_scene(scenario, self.seed, texture_size)
        self.renderer = Renderer(int(cam.width), int(cam.height), float(getattr(cam, "hfov_deg", 90.0)), self.scene.textures)
        self.pose_fn = pose_fn
        self._url = url
        self._reader: Optional[MavlinkPoseReader] = None
        self.world: Optional[SimWorld] = None
        self._prev: Optional[RenderOutput] = None
        self._next_due = 0.0
        self._last_t = 0.0
        self.seq = 0
        self._started = False

    @property
    def dropped(self) -> int:
        return 0

    def vehicle_state(self) -> VehicleState:
        if self.pose_fn is None:
            raise SourceError("camera-only source: no pose (give pose_fn or a MAVLink url)")
        return self.pose_fn()

    def start(self) -> None:
        if self._started:
            return
        if self.pose_fn is None and self._url:
            self._reader = MavlinkPoseReader(self._url, self.clock)
            self.pose_fn = self._reader.state
        self._started = True
        self._next_due = self.clock()

    def stop(self) -> None:
        if self._reader is not None:
            self._reader.close()
            self._reader = None
        self._started = False

    def read(self, timeout_s: float) -> Optional[Frame]:
        """The view from the newest pose when a frame is due; None while waiting or before the first position."""
        if not self._started:
            raise SourceError("camera-only source: read() before start()")
        now = self.clock()
        if now < self._next_due:
            time.sleep(min(max(timeout_s, 0.0), self._next_due - now))
            now = self.clock()
            if now < self._next_due:
                return None
        st = self.vehicle_state()
        if not (st.has_position and st.has_attitude):
            return None
        self._next_due = max(self._next_due + 1.0 / self.fps, now)
        if self.world is None:
            self.world = SimWorld(self.scene, _PoseVehicle(self), self.clock)
        else:
            self.world.step(now - self._last_t)
        if self.world.done:
            raise SourceEnded(f"camera-only {self.scenario}: {'success' if self.world.success else 'done'}")
        pose = CameraPose.from_body(st.position_ned_m, st.roll_rad, st.pitch_rad, st.yaw_rad)
        out = self.renderer.render(self.scene.primitives, pose)
        meta: dict[str, Any] = {"depth": out.depth_m, "intrinsics": self.renderer.intrinsics,
                                "pose": {"position_ned_m": list(st.position_ned_m), "yaw_rad": st.yaw_rad}}
        if self._prev is not None:
            meta["gt_flow"], meta["gt_valid"] = self.renderer.flow(self._prev, pose, out.offsets, out)
            meta["gt_from_seq"] = self.seq - 1  # consecutive frames only: gt perception refuses a pair stride > 1
        self._prev, self._last_t = out, now
        frame = Frame(out.image, now, self.seq, meta)
        self.seq += 1
        return frame


def run_camera_only(cfg: Any, scenario: str, seed: int, perception: Any, max_seconds: Optional[float] = None) -> int:
    """The daemon (cfg.mavlink.url = the real autopilot) flying on rendered frames; prints the world's metrics."""
    from ..pilot import build_pilot

    source = CameraOnlySource(scenario, seed, cfg.camera)
    pilot = build_pilot(cfg.replace(source=f"sim:{scenario}?seed={seed}"), clock=time.monotonic, source=source,
                        perception=perception)
    source.pose_fn = pilot.commander.state  # the daemon's own link already receives both streams
    result = pilot.run(max_seconds=max_seconds)
    out = {"end_reason": result.end_reason, "frames": result.frames,
           "world": source.world.metrics().as_dict() if source.world is not None else None}
    print(json.dumps(out, default=float))
    return 0
