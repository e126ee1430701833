"""SimSource: the `sim:` FrameSource. Owns a scene, a SimWorld, the renderer and a SimArduCopter on loopback.

Lockstep (default): every read() first waits briefly (real time, bounded) for the daemon's setpoint for the
previous frame to reach the simulated autopilot, then advances simulated time by 1/fps, steps the autopilot
(GUIDED + dynamics + telemetry) and the world, and renders. The daemon uses `.clock` (simulated seconds), so
a slow renderer or estimator never changes what happens: runs are reproducible by seed. Realtime: the
autopilot runs on its own thread at wall-clock time and read() renders whenever a frame is due.
Frame.meta: "gt_flow" (H,W,2) px exact flow from the frame `pair_stride` frames back (the previous one by
default; "gt_from_seq" is its seq, "dt_s" the time between them), "gt_valid" (H,W) bool, "depth" (H,W) m,
"pose" dict, "true_mask" (H,W) bool pixels of the object to detect, "intrinsics".
"""
from __future__ import annotations

import collections
import time
from typing import Any, Callable, Optional
from urllib.parse import parse_qsl

import numpy as np

from ..types import ConfigError, Frame, SourceEnded, SourceError
from .autopilot import SimArduCopter, free_udp_port
from .dynamics import QuadDynamics, QuadParams
from .renderer import CameraPose, Renderer, RenderOutput
from .scenes import SCENARIOS, Scene, make_scene
from .shapes import Plane
from .world import SimWorld

SIM_START_S = 100.0  # simulated clock origin: positive, so "time 0" never reads as "never happened"


class SimClock:
    """Simulated monotonic seconds, advanced only by the simulator (a Clock callable)."""

    def __init__(self, start_s: float = SIM_START_S) -> None:
        self.now_s = float(start_s)

    def __call__(self) -> float:
        return self.now_s

    def advance(self, dt_s: float) -> None:
        self.now_s += float(dt_s)


def _cam_value(cam: Any, name: str, default: float) -> float:
    return float(getattr(cam, name, default)) if cam is not None else float(default)


class SimSource:
    """FrameSource over a simulated scenario; see the module docstring. `.mavlink_url` is for the daemon."""

    def __init__(self, scenario: str, seed: int = 0, cam: Any = None, realtime: bool = False,
                 fps: Optional[float] = None, vehicle_radius_m: float = 0.1, lockstep_wait_s: float = 0.03,
                 texture_size: int = 256, quad: Optional[QuadParams] = None, time_limit_s: Optional[float] = None,
                 wall_clock: Callable[[], float] = time.monotonic) -> None:
        if scenario not in SCENARIOS:
            raise ConfigError(f"sim source scenario {scenario!r}: allowed {', '.join(SCENARIOS)}")
        self.scenario, self.seed, self.realtime = scenario, int(seed), bool(realtime)
        self.width = int(_cam_value(cam, "width", 480))
        self.height = int(_cam_value(cam, "height", 352))
        self.hfov_deg = _cam_value(cam, "hfov_deg", 90.0)
        self.fps = float(fps if fps is not None else _cam_value(cam, "fps", 30.0))
        self.lockstep_wait_s = float(lockstep_wait_s)
        self._wall = wall_clock
        self.scene: Scene = make_scene(scenario, self.seed, texture_size)
        if time_limit_s is not None:  # shorter trials (CI smoke tests); a dodge keeps at least its throw
            self.scene.time_limit_s = max(float(time_limit_s), float(self.scene.info.get("impact_s", 0.0)) + 0.5)
        self.renderer = Renderer(self.width, self.height, self.hfov_deg, self.scene.textures)
        self.clock: Callable[[], float] = wall_clock if self.realtime else SimClock()
        self.dynamics = QuadDynamics(quad or QuadParams(), pos_ned_m=self.scene.start_ned_m, yaw_rad=self.scene.start_yaw_rad)
        port = free_udp_port()
        self.autopilot = SimArduCopter(f"udpin:127.0.0.1:{port}", self.dynamics, self.clock, start_armed_guided=True,
                                       start_alt_m=float(-self.scene.start_ned_m[2]))
        self.mavlink_url = self.autopilot.peer_url
        self.world = SimWorld(self.scene, self.dynamics, self.clock, vehicle_radius_m)
        self.seq = 0
        self.last_frame: Optional[Frame] = None
        # (render, seq, sim time s) of the last pair_stride frames: the oldest is where gt_flow starts
        self._back: collections.deque[tuple[RenderOutput, int, float]] = collections.deque(maxlen=1)
        self._started = False
        self._stopped = False
        self._sp_seen = 0
        self._last_t = self.clock()
        self._next_due = self._last_t

    def set_pair_stride(self, stride: int) -> None:
        """gt_flow from the frame `stride` frames back (the Pilot's perception.pair_stride), from the next frame on."""
        stride = int(stride)
        if not 1 <= stride <= 10:
            raise ConfigError(f"sim source: pair stride {stride} out of range 1-10")
        self._back = collections.deque(self._back, maxlen=stride)

    # ---- FrameSource ---------------------------------------------------------------------------------
    @property
    def dropped(self) -> int:
        return 0

    def start(self) -> None:
        if self._started:
            return
        self._started = True
        if self.realtime:
            self.autopilot.start_realtime()

    def stop(self) -> None:
        if not self._stopped:
            self._stopped = True
            self.autopilot.stop()

    def read(self, timeout_s: float) -> Optional[Frame]:
        """Next frame (lockstep: always one; realtime: None until one is due); SourceEnded when the trial is over."""
        if not self._started or self._stopped:
            raise SourceError("sim source: read() before start() or after stop()")
        if not self._back:  # the first frame
            self._next_due = self.clock() + 1.0 / self.fps
            return self._emit(0.0)
        if self.world.done:
            raise SourceEnded(f"sim {self.scenario} seed {self.seed}: " + self._outcome())
        if self.realtime:
            now = self.clock()
            if now < self._next_due:
                time.sleep(min(max(timeout_s, 0.0), self._next_due - now))
                now = self.clock()
                if now < self._next_due:
                    return None
            self._next_due = max(self._next_due + 1.0 / self.fps, now)
            dt = now - self._last_t
            self.world.step(dt)
            return self._emit(dt)
        self._await_setpoint()
        dt = 1.0 / self.fps
        assert isinstance(self.clock, SimClock)
        self.clock.advance(dt)
        self.autopilot.step(dt)
        self.world.step(dt)
        self.autopilot.pump(0.0)
        return self._emit(dt)

    # ---- internals -----------------------------------------------------------------------------------
    def _outcome(self) -> str:
        w = self.world
        if w.collided:
            return f"collision with {w.collided_with} at {w.elapsed_s:.2f} s"
        return "success" if w.success else f"time limit {self.scene.time_limit_s:g} s"

    def _await_setpoint(self) -> None:
        """Bounded real-time wait for a new setpoint at the autopilot (the daemon's answer to the last frame)."""
        deadline = self._wall() + self.lockstep_wait_s
        self.autopilot.pump(0.0)
        while self.autopilot.setpoints_received <= self._sp_seen:
            left = deadline - self._wall()
            if left <= 0:
                break
            self.autopilot.pump(min(left, 0.005))
        self._sp_seen = self.autopilot.setpoints_received

    def camera_pose(self) -> CameraPose:
        st = self.dynamics.state
        return CameraPose.from_body(st.pos_ned_m, st.roll_rad, st.pitch_rad, st.yaw_rad)

    def true_mask(self, out: RenderOutput) -> np.ndarray:
        """(H,W) bool: the gap seen through the wall (gap), the thrown object (dodge), obstacles (static)."""
        sc = self.scene
        if sc.gap_plane is not None:
            wall = sc.primitives[sc.gap_plane]
            assert isinstance(wall, Plane)
            rays = self.renderer._rays_cam @ out.pose.r_world_cam.T.astype(np.float32)
            t, hole = wall.hits_unmasked(out.pose.position_m - wall.offset_m, rays)
            return hole & (out.depth_m > t)
        return self.renderer.mask_of(out, self.world.obstacle_prims())

    def _emit(self, dt_s: float) -> Frame:
        pose = self.camera_pose()
        out = self.renderer.render(self.scene.primitives, pose)
        st = self.dynamics.state
        meta: dict[str, Any] = {
            "depth": out.depth_m, "intrinsics": self.renderer.intrinsics, "true_mask": self.true_mask(out),
            "pose": {"position_ned_m": st.pos_ned_m.tolist(), "velocity_ned_m_s": st.vel_ned_m_s.tolist(),
                     "roll_rad": st.roll_rad, "pitch_rad": st.pitch_rad, "yaw_rad": st.yaw_rad},
            "sim_time_s": self.world.elapsed_s, "scenario": self.scenario,
        }
        now = self.clock()
        if self._back:
            first, first_seq, first_t = self._back[0]
            flow, valid = self.renderer.flow(first, pose, out.offsets, out)
            meta["gt_flow"], meta["gt_valid"] = flow, valid
            meta["gt_from_seq"], meta["dt_s"] = first_seq, now - first_t
        self._back.append((out, self.seq, now))
        self._last_t = now
        frame = Frame(out.image, now, self.seq, meta)
        self.seq += 1
        self.last_frame = frame
        return frame


_BOOL = {"1": True, "true": True, "yes": True, "0": False, "false": False, "no": False}


def parse_sim_source(spec: str, cam: Any = None, quad: Optional[QuadParams] = None) -> SimSource:
    """'sim:SCENARIO[?seed=N&realtime=0|1&fps=HZ]' -> SimSource (ConfigError naming a bad key or value)."""
    if not spec.startswith("sim:"):
        raise ConfigError(f"source {spec!r}: a simulator source starts with 'sim:'")
    body = spec[4:]
    name, _, query = body.partition("?")
    kwargs: dict[str, Any] = {}
    for key, value in parse_qsl(query, keep_blank_values=True):
        try:
            if key == "seed":
                kwargs["seed"] = int(value)
            elif key == "realtime":
                kwargs["realtime"] = _BOOL[value.lower()]
            elif key == "fps":
                kwargs["fps"] = float(value)
                if not 1.0 <= kwargs["fps"] <= 240.0:
                    raise ValueError
            else:
                raise ConfigError(f"source {spec!r}: unknown option {key!r} (allowed: seed, realtime, fps)")
        except (ValueError, KeyError):
            raise ConfigError(f"source {spec!r}: bad value {value!r} for {key!r} "
                              "(seed: integer, realtime: 0/1, fps: 1-240)") from None
    return SimSource(name or "dodge", cam=cam, quad=quad, **kwargs)
