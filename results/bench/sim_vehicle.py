"""Soak/replay endpoint: a SimArduCopter (armed, GUIDED, hovering at 1.5 m) in realtime on loopback, in its own
process so it does not share the daemon's GIL. Usage: python results/bench/sim_vehicle.py PORT SECONDS
Prints one line at the end: setpoints received/accepted/rejected (the daemon side reports the latencies)."""
from __future__ import annotations

import signal
import sys
import threading
import time

from efn_pilot.sim.autopilot import SimArduCopter
from efn_pilot.sim.dynamics import QuadDynamics, QuadParams


def main(argv: list[str]) -> int:
    port, seconds = int(argv[0]), float(argv[1])
    sim = SimArduCopter(f"udpin:127.0.0.1:{port}", QuadDynamics(QuadParams()), time.monotonic,
                        start_armed_guided=True, start_alt_m=1.5, heartbeat_hz=10.0)
    sim.start_realtime(rate_hz=100.0)
    done = threading.Event()
    for sig in (signal.SIGTERM, signal.SIGINT):  # background jobs of a script ignore SIGINT: TERM ends it too
        signal.signal(sig, lambda *_: done.set())
    try:
        done.wait(seconds)
    finally:
        sim.stop()
    print(f"sim vehicle: setpoints received {sim.setpoints_received}, accepted {len(sim.accepted)}, "
          f"rejected {len(sim.rejected)} ({sorted(set(sim.rejected))[:3]}), mode {sim.mode}, armed {sim.armed}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
