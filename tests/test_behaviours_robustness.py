"""Every behaviour: finite, bounded, valid commands for any input; make_behaviour's wiring and errors."""
from __future__ import annotations

import math

import numpy as np
import pytest

from efn_pilot.behaviours import (DodgeBehaviour, DodgeParams, FreeSpaceBehaviour, GapBehaviour, GovernorParams,
                                  make_behaviour)
from efn_pilot.flow import FlowField, Intrinsics
from efn_pilot.types import Command, ConfigError, Mode, VehicleState

from test_behaviours_fields import DT, H, INTR, W

RNG_SEED = 7
NAN = float("nan")


def _flows(rng: np.random.Generator) -> list[tuple[str, np.ndarray]]:
    half = rng.normal(0, 5, (H, W, 2)).astype(np.float32)
    half[: H // 2] = np.nan
    spiky = rng.normal(0, 1, (H, W, 2)).astype(np.float32)
    spiky[rng.random((H, W)) < 0.05] = np.inf
    return [
        ("zero", np.zeros((H, W, 2), np.float32)),
        ("nan", np.full((H, W, 2), np.nan, np.float32)),
        ("+1e6", np.full((H, W, 2), 1e6, np.float32)),
        ("-1e6", np.full((H, W, 2), -1e6, np.float32)),
        ("checker 1e6", np.where((np.indices((H, W)).sum(0) % 2)[..., None] == 0, 1e6, -1e6).astype(np.float32)
         * np.ones((1, 1, 2), np.float32)),
        ("random", rng.normal(0, 30, (H, W, 2)).astype(np.float32)),
        ("half nan", half),
        ("spiky inf", spiky),
        ("float64 big", rng.normal(0, 1e30, (H, W, 2))),
    ]


def _uncs(rng: np.random.Generator) -> list[object]:
    return [None, np.full((H, W, 2), np.nan, np.float32), np.full((H, W, 2), np.inf, np.float32),
            rng.random((H, W, 2)).astype(np.float32) * 5, np.zeros((3, 3, 2), np.float32),
            np.full((H, W, 2), 1e30, np.float32)]


STATES = [VehicleState(), None,
          VehicleState(rates_frd_rad_s=(NAN, 1.0, 2.0), has_attitude=True),
          VehicleState(rates_frd_rad_s=(3.0, -4.0, 5.0), has_attitude=True, armed=True, guided=True)]


def _limit(b) -> float:
    """Largest magnitude any command value may take for this behaviour's params."""
    p = b.params
    vals = [getattr(p, k) for k in dir(p) if k.endswith(("_m_s", "_rad_s", "_m_s2")) and not k.startswith("_")]
    return max(float(v) for v in vals if isinstance(v, (int, float)))


def _check(cmd: Command, now_s: float, limit: float) -> None:
    assert isinstance(cmd, Command)
    assert cmd.is_finite(), cmd
    assert cmd.velocity_frd_m_s is not None or cmd.accel_frd_m_s2 is not None
    vals = list(cmd.velocity_frd_m_s or ()) + list(cmd.accel_frd_m_s2 or ()) + [cmd.yaw_rate_rad_s or 0.0]
    assert all(abs(v) <= limit + 1e-9 for v in vals), (cmd, limit)
    assert math.isfinite(cmd.valid_until_s)
    if math.isfinite(now_s):
        assert now_s < cmd.valid_until_s <= now_s + 3.0
    assert cmd.reason
    if cmd.is_hold:
        assert cmd.velocity_frd_m_s == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("mode", list(Mode))
def test_any_flow_any_uncertainty_any_state_gives_a_finite_bounded_command(mode):
    rng = np.random.default_rng(RNG_SEED)
    b = make_behaviour(mode, {})
    limit = _limit(b)
    t = 0.0
    for name, flow in _flows(rng):
        for unc in _uncs(rng):
            for state in STATES:
                cmd = b.update(FlowField(flow, unc, t, DT, INTR), state, t + 0.005)
                _check(cmd, t + 0.005, limit)
                t += DT
        assert isinstance(b.debug, dict) and "state" in b.debug, name


@pytest.mark.parametrize("mode", list(Mode))
@pytest.mark.parametrize("bad", ["shape", "tiny", "dt0", "dtnan", "dtneg", "intr", "notarray", "now"])
def test_bad_input_holds_with_a_reason(mode, bad):
    b = make_behaviour(mode, {})
    flow = np.zeros((H, W, 2), np.float32)
    ff = FlowField(flow, None, 0.0, DT, INTR)
    now = 1.0
    if bad == "shape":
        ff = FlowField(np.zeros((H, W, 3), np.float32), None, 0.0, DT, INTR)
    elif bad == "tiny":
        ff = FlowField(np.zeros((4, 4, 2), np.float32), None, 0.0, DT, INTR)
    elif bad == "dt0":
        ff = FlowField(flow, None, 0.0, 0.0, INTR)
    elif bad == "dtnan":
        ff = FlowField(flow, None, 0.0, NAN, INTR)
    elif bad == "dtneg":
        ff = FlowField(flow, None, 0.0, -0.1, INTR)
    elif bad == "intr":
        ff = FlowField(flow, None, 0.0, DT, Intrinsics(NAN, 100.0, 50.0, 50.0))
    elif bad == "notarray":
        ff = FlowField([[0.0]], None, 0.0, DT, INTR)  # type: ignore[arg-type]
    cmd = b.update(ff, VehicleState(), NAN if bad == "now" else now)
    _check(cmd, NAN if bad == "now" else now, _limit(b))
    if bad != "now":
        assert cmd.is_hold and cmd.reason.startswith("hold")


@pytest.mark.parametrize("mode", list(Mode))
def test_long_random_sequences_stay_bounded(mode):
    """Random flow, random clock steps (including repeats and jumps back): every state reached stays safe."""
    rng = np.random.default_rng(RNG_SEED + 1)
    b = make_behaviour(mode, {"gap": {"give_up_s": 2.0, "min_explore_s": 0.1}})
    limit = _limit(b)
    t = 0.0
    for _ in range(120):
        t += float(rng.choice([0.0, DT, DT, 0.5, -0.2]))
        flow = rng.normal(0, float(rng.choice([0.1, 3.0, 50.0])), (H, W, 2)).astype(np.float32)
        _check(b.update(FlowField(flow, None, t, DT, INTR), VehicleState(), t), t, limit)


def test_make_behaviour_picks_the_mode_class_and_defaults():
    assert isinstance(make_behaviour(Mode.FREE_SPACE, {}), FreeSpaceBehaviour)
    assert isinstance(make_behaviour("gap", {}), GapBehaviour)
    d = make_behaviour("dodge", {"dodge": DodgeParams(accel_m_s2=3.0), "governor": GovernorParams(detection_rate=0.9)})
    assert isinstance(d, DodgeBehaviour) and d.params.accel_m_s2 == 3.0 and d.window_frames == 2


@pytest.mark.parametrize("mode,sections,match", [
    ("hover", {}, "allowed"),
    (Mode.GAP, {"gap": {"no_such_key": 1}}, "no_such_key"),
    (Mode.DODGE, {"governor": 3}, "GovernorParams"),
    (Mode.FREE_SPACE, {"free_space": DodgeParams()}, "FreeSpaceParams"),
])
def test_make_behaviour_rejects_bad_config(mode, sections, match):
    with pytest.raises(ConfigError, match=match):
        make_behaviour(mode, sections)


def test_reset_restores_the_initial_state():
    for mode in Mode:
        b = make_behaviour(mode, {})
        for i in range(5):
            b.update(FlowField(np.ones((H, W, 2), np.float32), None, i * DT, DT, INTR), VehicleState(), i * DT)
        b.reset()
        assert b.governor.samples == 0
