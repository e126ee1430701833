"""Shared fixtures: free loopback ports, a steppable clock, and simulated ArduCopter endpoints (lockstep or realtime)."""
from __future__ import annotations

import time
from typing import Any, Callable, Iterator

import pytest

from efn_pilot.sim.autopilot import SimArduCopter, free_udp_port
from efn_pilot.sim.dynamics import QuadDynamics, QuadParams


class ManualClock:
    """Monotonic seconds that only move when a test calls advance(dt_s): the injected clock for lockstep tests."""

    def __init__(self, start_s: float = 1000.0) -> None:
        self.now_s = start_s

    def __call__(self) -> float:
        return self.now_s

    def advance(self, dt_s: float) -> float:
        self.now_s += dt_s
        return self.now_s


def wait_until(predicate: Callable[[], bool], timeout_s: float = 3.0, poll: Callable[[], Any] | None = None) -> bool:
    """Poll predicate (calling poll between tries) until true or timeout_s wall seconds pass; loose, generous."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if poll is not None:
            poll()
        if predicate():
            return True
        time.sleep(0.005)
    return bool(predicate())


@pytest.fixture
def free_port() -> int:
    """A free UDP port on 127.0.0.1."""
    return free_udp_port()


@pytest.fixture
def manual_clock() -> ManualClock:
    return ManualClock()


@pytest.fixture
def sim_factory() -> Iterator[Callable[..., SimArduCopter]]:
    """make(port=None, clock=None, realtime=False, quad=None, yaw_rad=0.0, **SimArduCopter kwargs) -> a SimArduCopter on
    udpin:127.0.0.1:port (free port when None); realtime=True runs it on its own thread with time.monotonic.
    Every endpoint made is stopped at teardown. Reach it with sim.peer_url."""
    made: list[SimArduCopter] = []

    def make(port: int | None = None, clock: Callable[[], float] | None = None, realtime: bool = False,
             quad: QuadParams | None = None, yaw_rad: float = 0.0, **kwargs: Any) -> SimArduCopter:
        port = free_udp_port() if port is None else port
        clk = clock if clock is not None else time.monotonic
        dyn = QuadDynamics(quad or QuadParams(), yaw_rad=yaw_rad)
        sim = SimArduCopter(f"udpin:127.0.0.1:{port}", dyn, clk, **kwargs)
        made.append(sim)
        if realtime:
            sim.start_realtime()
        return sim

    yield make
    for sim in made:
        sim.stop()


@pytest.fixture
def sim_realtime(sim_factory: Callable[..., SimArduCopter]) -> SimArduCopter:
    """A realtime simulated ArduCopter already hovering at 1.5 m, armed, in GUIDED; connect to sim.peer_url."""
    return sim_factory(realtime=True, start_armed_guided=True, start_alt_m=1.5)


@pytest.fixture(name="wait_until")
def wait_until_fixture() -> Callable[..., bool]:
    """The wait_until(predicate, timeout_s=3.0, poll=None) helper, as a fixture."""
    return wait_until
