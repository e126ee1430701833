"""The daemon's one main loop: grab -> perceive -> behave -> submit/tick, with failsafes and per-stage timing.

Setpoints from the behaviour go out only while health is ACTIVE; otherwise a fresh zero-velocity hold every
iteration, and BRAKE once when unhealthy past mavlink.brake_after_s. Faults (perception exceptions, NaN in flow
or command, stale perception, silent link) never stop the loop: they are logged once per state change and
announced by STATUSTEXT. The grabber and the MAVLink reader are the only other threads.
"""
from __future__ import annotations

import collections
import dataclasses
import logging
import math
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Optional

import numpy as np

from .config import Config
from .flightlog import FlightLog, command_record, debug_scalars, run_paths
from .health import Health, HealthMonitor, HealthReport, Thresholds
from .types import Behaviour, Clock, Command, EfnError, Frame, FrameSource, Perception, SourceEnded, SourceError

if TYPE_CHECKING:
    from .estimator import PerceptionParams

log = logging.getLogger("efn_pilot.pilot")

STAGES = ("wait", "grab", "chunk", "infer", "stitch", "perceive", "behave", "send", "e2e", "frame_age", "loop")
STATS_WINDOW = 20_000  # samples kept per stage for percentiles (bounded for soak runs)
MAX_TRANSITIONS = 1000  # health transitions kept in PilotResult


class SampleRing:
    """The last `maxlen` latency samples (ms) of one stage in a preallocated float64 ring: constant memory from
    the first frame (a deque of Python floats grows ~32 B per sample until full, which reads as a leak)."""

    def __init__(self, maxlen: int) -> None:
        self._buf = np.full(int(maxlen), np.nan, np.float64)  # written now: its pages count in RSS from the start
        self._n = 0  # samples ever appended

    def append(self, value: float) -> None:
        self._buf[self._n % self._buf.size] = value
        self._n += 1

    def __len__(self) -> int:
        return min(self._n, self._buf.size)

    def values(self) -> np.ndarray:
        """Samples kept, oldest first (a copy)."""
        if self._n <= self._buf.size:
            return self._buf[:self._n].copy()
        i = self._n % self._buf.size
        return np.concatenate([self._buf[i:], self._buf[:i]])

    def __iter__(self) -> Any:
        return iter(self.values().tolist())


def percentile_summary(values: Any) -> dict[str, float]:
    """Latency samples (ms) -> {"n", "p50", "p99", "max"}; NaN percentiles when empty."""
    arr = values.values() if isinstance(values, SampleRing) else np.asarray(list(values), np.float64)
    if arr.size == 0:
        return {"n": 0, "p50": math.nan, "p99": math.nan, "max": math.nan}
    return {"n": int(arr.size), "p50": float(np.percentile(arr, 50)), "p99": float(np.percentile(arr, 99)),
            "max": float(arr.max())}


@dataclass
class PilotResult:
    """Counters and latency percentiles of one run.

    frames: frames read; perceived: frames that produced a finite command; holds: loop iterations that submitted
    a hold; deadline_misses: commands older than failsafe.max_age_ms when ready; faults: perception/behaviour
    exceptions and non-finite values. stage_ms: stage -> {n, p50, p99, max} ms. Per-frame work on perf_counter:
    "grab" (source.read minus "wait", the time blocked until a frame was available), "chunk"/"infer"/"stitch"
    (the estimator's), "perceive", "behave", "send" (submit + tick), "loop" (the whole iteration). On the
    injected clock, from the grabber's timestamp (Frame.timestamp_s, when the frame became available):
    "e2e" = frame available -> the setpoint carrying that frame's command sent (one sample per command that
    went out; commands superseded before the rate limiter let them out have none), and "frame_age" = frame
    available -> its command (or hold) submitted.
    """

    frames: int = 0
    perceived: int = 0
    dropped: int = 0
    holds: int = 0
    deadline_misses: int = 0
    faults: int = 0
    brakes: int = 0
    sent_setpoints: int = 0
    expired_drops: int = 0
    duration_s: float = 0.0
    end_reason: str = ""
    final_health: str = ""
    stage_ms: dict[str, dict[str, float]] = field(default_factory=dict)
    transitions: list[tuple[float, str, str, str]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


class Pilot:
    """Owns the order of work of one frame; see module docstring."""

    def __init__(self, cfg: Config, source: FrameSource, perception: Perception, behaviour: Behaviour,
                 commander: Any, clock: Clock, flight_log: Optional[FlightLog] = None, viz: Any = None,
                 notifier: Any = None) -> None:
        self.cfg, self.source, self.perception, self.behaviour = cfg, source, perception, behaviour
        self.commander, self.clock, self.flight_log, self.viz, self.notifier = commander, clock, flight_log, viz, notifier
        self.health = HealthMonitor(Thresholds.of(cfg.failsafe, cfg.mavlink), clock, cfg.failsafe.fault_clear_frames)
        self.result = PilotResult()
        self.samples: dict[str, SampleRing] = {s: SampleRing(STATS_WINDOW) for s in STAGES}
        # the last perception.pair_stride frames: the oldest one is the flow's first frame (a longer parallax
        # baseline when > 1, at the same latency: the newest frame is always the second one)
        self.history: collections.deque[Frame] = collections.deque(maxlen=int(cfg.perception.pair_stride))
        self.last_report: HealthReport = self.health.report
        self.last_fault_text = ""
        self.braked = False
        self.took_off = False
        self.started = False
        self.end_reason = ""
        self.start_s = 0.0
        self._pending: Optional[tuple[Command, float]] = None  # (submitted command, its frame's timestamp_s)

    # -- lifecycle --------------------------------------------------------------------------------------------
    def start(self) -> None:
        """Open the link and the camera (typed errors propagate: the CLI reports a startup failure)."""
        if self.started:
            return
        try:
            self.commander.start()
            self.source.start()
        except Exception:  # release whatever did open, then report the startup failure
            self.commander.close(final_hold=False)
            self.source.stop()
            self._close_outputs()
            raise
        self.commander.set_health(Health.BOOT.mav_state)
        self.start_s = self.clock()
        self.health.start_s = self.start_s
        self.started = True

    def run(self, stop: threading.Event | None = None, max_frames: int | None = None,
            max_seconds: float | None = None) -> PilotResult:
        """Loop until the source ends, stop is set, max_frames frames or max_seconds (injected clock) passed."""
        self.start()
        reason = "source ended"
        try:
            while True:
                if stop is not None and stop.is_set():
                    reason = "stop requested"
                    break
                if max_frames is not None and self.result.frames >= max_frames:
                    reason = f"max_frames {max_frames}"
                    break
                if max_seconds is not None and self.clock() - self.start_s >= max_seconds:
                    reason = f"max_seconds {max_seconds:g}"
                    break
                if not self.step():
                    reason = self.end_reason or "source ended"
                    break
                if self.notifier is not None:
                    self.notifier.ready()
                    self.notifier.watchdog()
        finally:
            self.shutdown()
        self.result.end_reason = reason
        return self.result

    def shutdown(self) -> None:
        """TERMINATION: final hold setpoint, close the link, stop the camera, close the logs."""
        if not self.started:
            return
        self.started = False
        if self.notifier is not None:
            self.notifier.stopping()
        self.health.shutting_down = True
        now = self.clock()
        self._transition(self.health.update(self._link_age_s(now), now), now)
        self._pending = None
        try:
            self.commander.submit(Command.hold(now, self.cfg.failsafe.hold_validity_s, "hold: shutdown"))
            self.commander.tick()
        finally:
            self.commander.close(final_hold=True)
            self.source.stop()
            self._close_outputs()
        self.result.sent_setpoints = int(getattr(self.commander, "sent_setpoints", 0))
        self.result.expired_drops = int(getattr(self.commander, "expired_drops", 0))
        self.result.dropped = int(self.source.dropped)
        self.result.duration_s = self.clock() - self.start_s
        self.result.final_health = self.health.report.state.value
        self.result.stage_ms = {s: percentile_summary(v) for s, v in self.samples.items() if v}

    def _close_outputs(self) -> None:
        if self.flight_log is not None:
            self.flight_log.close()
        if self.viz is not None:
            self.viz.close()

    # -- one iteration ----------------------------------------------------------------------------------------
    def step(self) -> bool:
        """One loop iteration; False when the source ended (or failed for good)."""
        if not self.started:
            self.start()
        t_loop = time.perf_counter()
        try:
            frame = self.source.read(self.cfg.camera.read_timeout_s)
        except SourceEnded as exc:
            log.info("source ended: %s", exc)
            self.end_reason = "source ended"
            return False
        except SourceError as exc:
            log.error("source failed: %s", exc)
            self.end_reason = f"source failed: {exc}"
            return False
        t_grabbed = time.perf_counter()
        wait_ms = float(getattr(self.source, "last_wait_s", 0.0)) * 1e3 if frame is not None else 0.0
        ms: dict[str, float] = {"wait": wait_ms, "grab": max((t_grabbed - t_loop) * 1e3 - wait_ms, 0.0)}
        cmd: Optional[Command] = None
        flow = None
        debug: dict[str, Any] = {}
        if frame is not None:
            self.result.frames += 1
            self.health.frame(frame.timestamp_s)
            if self.history:
                flow, cmd, debug = self._perceive_and_behave(self.history[0], frame, ms)
            self.history.append(frame)
        if self.cfg.mavlink.sitl_arm_takeoff and not self.took_off and self.commander.link_ok():
            self._sitl_takeoff()
        now = self.clock()
        report = self.health.update(self._link_age_s(now), now)
        self._transition(report, now)
        t_send = time.perf_counter()
        sent = self._dispatch(report, cmd, frame, now)
        ms["send"] = (time.perf_counter() - t_send) * 1e3
        if frame is not None:
            ms["frame_age"] = (now - frame.timestamp_s) * 1e3  # frame available -> command submitted
            ms["loop"] = (time.perf_counter() - t_loop) * 1e3
            for k, v in ms.items():
                self.samples[k].append(v)
            self._log_frame(frame, now, report, sent, ms, debug)
            if self.viz is not None and flow is not None:
                self._write_viz(frame, flow, sent, debug, report.state.value)
        return True

    def _write_viz(self, frame: Frame, flow: Any, sent: Optional[Command], debug: dict[str, Any], label: str) -> None:
        """The debug video is optional: its first failure turns it off with one error line, never ends a flight."""
        assert self.viz is not None
        try:
            self.viz.write(frame, flow, sent, debug, label)
        except Exception as exc:  # noqa: BLE001 - cv2.error, OSError, a bad debug value: all the same here
            log.error("debug video %s failed (%s: %s); turned off for this run", self.cfg.logging.viz_path,
                      type(exc).__name__, exc)
            try:
                self.viz.close()
            except Exception:  # noqa: BLE001
                pass
            self.viz = None

    def _sitl_takeoff(self) -> None:
        """SITL/sim only: GUIDED + arm + takeoff once the link is up (skipped when already armed in GUIDED)."""
        self.took_off = True
        st = self.commander.state()
        if st.armed and st.guided:
            return
        poll = getattr(getattr(self.source, "autopilot", None), "pump", None)  # a lockstep sim answers in pump()
        try:
            self.commander.arm_and_takeoff(self.cfg.mavlink.takeoff_alt_m, climb_timeout_s=0.0, poll=poll)
            log.info("SITL: GUIDED, armed, taking off to %.1f m", self.cfg.mavlink.takeoff_alt_m)
        except EfnError as exc:
            log.error("SITL takeoff failed: %s (holding)", exc)

    def _perceive_and_behave(self, prev: Frame, frame: Frame, ms: dict[str, float]) -> tuple[Any, Any, dict]:
        """Perception + behaviour; any exception or non-finite value -> fault (None command), never a crash."""
        t0 = time.perf_counter()
        try:
            flow = self.perception.perceive(prev, frame)
        except Exception as exc:  # backend failure of any kind must become a hold, not a dead daemon
            self._fault(f"perception failed: {type(exc).__name__}: {exc}")
            return None, None, {}
        ms["perceive"] = (time.perf_counter() - t0) * 1e3
        ms.update(self._perception_timings())
        if not np.isfinite(flow.flow).all():
            self._fault("non-finite values in the flow")
            return flow, None, {}
        t1 = time.perf_counter()
        try:
            cmd = self.behaviour.update(flow, self.commander.state(), self.clock())
        except Exception as exc:
            self._fault(f"behaviour failed: {type(exc).__name__}: {exc}")
            return flow, None, {}
        ms["behave"] = (time.perf_counter() - t1) * 1e3
        debug = dict(getattr(self.behaviour, "debug", {}) or {})
        if cmd is None or not cmd.is_finite():
            self._fault("non-finite command from the behaviour")
            return flow, None, debug
        self.result.perceived += 1
        self.health.perception_ok(frame.timestamp_s)
        self.last_fault_text = ""
        max_age_s = self.cfg.failsafe.max_age_ms / 1000.0
        if self.clock() - frame.timestamp_s > max_age_s:
            self.result.deadline_misses += 1  # too late to act on: health turns it into a hold
        cmd = dataclasses.replace(cmd, valid_until_s=min(cmd.valid_until_s, frame.timestamp_s + max_age_s))
        return flow, cmd, debug

    def _perception_timings(self) -> dict[str, float]:
        for obj in (self.perception, getattr(self.perception, "estimator", None)):
            timings = getattr(obj, "last_timings_ms", None)
            if isinstance(timings, dict):
                return {k: float(v) for k, v in timings.items() if k in ("chunk", "infer", "stitch")}
        return {}

    def _fault(self, text: str) -> None:
        self.result.faults += 1
        self.health.fault()
        if text != self.last_fault_text:  # once per change, not once per frame
            log.error("%s -> hold", text)
            self._statustext(text[:50], severity=3)
            self.last_fault_text = text

    def _dispatch(self, report: HealthReport, cmd: Optional[Command], frame: Optional[Frame],
                  now: float) -> Optional[Command]:
        """Submit the behaviour's command while ACTIVE, else a fresh hold; then tick the commander."""
        sent: Optional[Command] = None
        if report.state is Health.ACTIVE:
            if cmd is not None:
                self.commander.submit(cmd)
                sent = cmd
                if frame is not None:
                    self._pending = (cmd, frame.timestamp_s)
        else:
            sent = Command.hold(now, self.cfg.failsafe.hold_validity_s, f"hold: {report.reason_text}")
            self.commander.submit(sent)
            self.result.holds += 1
            self._pending = None  # superseded: the behaviour's command never goes out
            if report.state is Health.CRITICAL and not self.braked and self.commander.link_ok():
                log.error("unhealthy for more than %.1f s (%s): BRAKE", self.cfg.mavlink.brake_after_s,
                          report.reason_text)
                self.commander.brake()
                self.braked = True
                self.result.brakes += 1
        if report.state is not Health.CRITICAL:
            self.braked = False
        self._tick()
        return sent

    def _tick(self) -> None:
        """commander.tick(); when it sent the pending behaviour command: one "e2e" sample (injected clock)."""
        before = int(getattr(self.commander, "sent_setpoints", 0))
        self.commander.tick()
        if self._pending is not None and int(getattr(self.commander, "sent_setpoints", 0)) > before:
            self.samples["e2e"].append((self.clock() - self._pending[1]) * 1e3)  # frame available -> sent
            self._pending = None

    def _transition(self, report: HealthReport, now: float) -> None:
        """Log, STATUSTEXT and heartbeat MAV_STATE once per health state change."""
        old = self.last_report
        self.last_report = report
        if report.state is old.state:
            return
        text = f"{old.state.value}->{report.state.value}: {report.reason_text}"
        level = logging.INFO if report.state in (Health.ACTIVE, Health.TERMINATION) else logging.WARNING
        log.log(level, "health %s", text)
        self.result.transitions.append((round(now, 4), old.state.value, report.state.value, report.reason_text))
        del self.result.transitions[:-MAX_TRANSITIONS]  # a flapping soak run must not grow without bound
        self.commander.set_health(report.state.mav_state)
        self._statustext(f"efn {text}"[:50], severity=6 if level == logging.INFO else 4)
        if self.flight_log is not None:
            self.flight_log.write({"t_s": now, "event": "health", "from": old.state.value,
                                   "to": report.state.value, "reasons": list(report.reasons)})

    def _statustext(self, text: str, severity: int) -> None:
        try:
            self.commander.statustext(text, severity=severity)
        except Exception as exc:  # a STATUSTEXT must never take the loop down
            log.debug("statustext failed: %s", exc)

    def _link_age_s(self, now: float) -> float:
        state = self.commander.state()
        ts = float(getattr(state, "timestamp_s", 0.0))
        if not self.commander.link_ok():
            return max(now - ts, float(self.cfg.mavlink.vehicle_timeout_s) + 1e-3) if ts > 0 else math.inf
        return max(now - ts, 0.0) if ts > 0 else 0.0

    def _log_frame(self, frame: Frame, now: float, report: HealthReport, sent: Optional[Command],
                   ms: dict[str, float], debug: dict[str, Any]) -> None:
        if self.flight_log is None:
            return
        self.flight_log.write({"t_s": round(now, 4), "seq": frame.seq, "capture_s": round(frame.timestamp_s, 4),
                               "health": report.state.value, "ms": {k: round(v, 3) for k, v in ms.items()},
                               "cmd": command_record(sent), "dropped": int(self.source.dropped),
                               "debug": debug_scalars(debug)})


def describe_perception(p: PerceptionParams, perception: object) -> str:
    """One line of what the hot path runs (backend as resolved, chunks, work size, the optional passes), for the
    start-up log: a flight log then says which perception a run had without the params file beside it."""
    from .estimator import chunked_pass

    est = getattr(perception, "estimator", None)
    est = chunked_pass(est) if est is not None else None
    backend = getattr(getattr(est, "backend", None), "name", p.backend)
    if p.backend == "dis" or str(backend).startswith("dis"):
        return f"{backend}: OpenCV DIS {p.dis_preset}, full frame (chunks and passes do not apply)"
    hw = p.work_hw()
    at = f" at {hw[1]}x{hw[0]} px" if hw else " at the camera's size"
    on = lambda b: "on" if b else "off"  # noqa: E731
    aligned = getattr(est, "prealign", None) is not None if est is not None else p.prealign
    return (f"{backend}, {p.chunks} chunks, overlap {p.overlap_px} px{at}; prealign {on(aligned)}, "
            f"coarse pass {on(p.coarse_pass)}, refine pass {on(p.refine_pass)}")


def build_pilot(cfg: Config, clock: Clock | None = None, source: FrameSource | None = None,
                perception: Perception | None = None, notifier: Any = None) -> Pilot:
    """Every part from config, each overridable (the simulator passes its own source, clock and perception).

    A sim source without an explicit mavlink.url (schema default) gets the sim's own .mavlink_url.
    Parts already built are released again when a later one fails (typed errors propagate).
    """
    from .behaviours import make_behaviour
    from .camera import open_source
    from .mavlink import Commander, MavlinkParams

    if perception is None:
        from .estimator import make_perception
        from .flow import Intrinsics

        cam = cfg.camera
        perception = make_perception(cfg.perception, Intrinsics.from_hfov(cam.width, cam.height, cam.hfov_deg))
        log.info("perception: %s", describe_perception(cfg.perception, perception))
    behaviour = make_behaviour(cfg.mode, cfg.behaviour_sections())
    if source is None:
        source = open_source(cfg.source, cfg.camera, clock or time.monotonic, cfg.sim_vehicle)
    if clock is None:
        clock = getattr(source, "clock", None) or time.monotonic
    if hasattr(source, "set_pair_stride"):  # the simulator's exact flow must span the same frames as the estimate
        source.set_pair_stride(cfg.perception.pair_stride)
    sim_url = getattr(source, "mavlink_url", None)
    if sim_url and cfg.mavlink.url == MavlinkParams().url:
        cfg = cfg.replace(mavlink=dataclasses.replace(cfg.mavlink, url=sim_url))
    paths = run_paths(cfg.logging)
    commander = Commander(cfg.mavlink, clock, tlog_path=str(paths.tlog) if paths.tlog else None)
    flight_log = FlightLog(paths.flight_log) if paths.flight_log else None
    viz = None
    if cfg.logging.viz_path:
        from .viz import Viz

        viz = Viz(cfg.logging.viz_path, cfg.logging.viz_fps)
    return Pilot(cfg, source, perception, behaviour, commander, clock, flight_log=flight_log, viz=viz,
                 notifier=notifier)
