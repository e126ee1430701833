"""Scenes are deterministic by seed and honour their geometry; the world detects collisions; SimSource steps."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from efn_pilot.sim.gt_perception import GroundTruthPerception
from efn_pilot.sim.scenes import SCENARIOS, make_scene
from efn_pilot.sim.source import SimClock, parse_sim_source
from efn_pilot.sim.world import SimWorld
from efn_pilot.types import BackendError, ConfigError, Frame, SourceEnded


class FixedVehicle:
    """Stands in for QuadDynamics: a position the test moves by hand."""

    def __init__(self, pos: np.ndarray) -> None:
        self.pos = np.asarray(pos, float)

    @property
    def state(self) -> SimpleNamespace:
        return SimpleNamespace(pos_ned_m=self.pos.copy())


def scene_signature(sc) -> list:
    sig = []
    for p in sc.primitives:
        sig.append((type(p).__name__, p.name, p.texture_id, round(p.texel_per_m, 6), tuple(np.round(p.offset_m, 6)),
                    tuple(np.round(np.concatenate([b.ravel() for b in p.bounds()]), 6)) if p.bounds() else None))
    return sig


@pytest.mark.parametrize("name", SCENARIOS)
def test_same_seed_same_scene_other_seed_other_scene(name: str) -> None:
    a, b, c = make_scene(name, 7, 64), make_scene(name, 7, 64), make_scene(name, 8, 64)
    assert scene_signature(a) == scene_signature(b)
    assert all(np.array_equal(x, y) for x, y in zip(a.textures, b.textures))
    assert scene_signature(a) != scene_signature(c) or a.info != c.info
    assert a.time_limit_s > 0 and a.success in ("reach_goal", "pass_plane", "survive")


def test_unknown_scenario_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="allowed static, gap, dodge"):
        make_scene("maze", 0)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_gap_has_paper_clearance_and_world_checks_it(seed: int) -> None:
    sc = make_scene("gap", seed, 64)
    wall = sc.primitives[sc.gap_plane]
    hole_area_m2 = (~wall.mask).sum() * 0.01 ** 2
    assert np.pi * 0.25 ** 2 * 0.9 < hole_area_m2 < np.pi * 0.425 ** 2 * 1.1
    centre = np.array(sc.info["gap_centre_ned_m"])
    clock = SimClock()
    veh = FixedVehicle(centre)  # a 0.1 m vehicle at the gap centre fits (min half-width 0.25 m)
    world = SimWorld(sc, veh, clock, vehicle_radius_m=0.1)
    assert not world.collided and 0.1 < world.min_clearance_m < 0.33
    veh.pos = centre + np.array([0.0, 0.0, 0.5])  # 0.5 m below the centre: solid wall
    world.step(0.05)
    assert world.collided and world.collided_with == "gap_wall" and world.done and not world.success


def test_static_collision_with_a_tree_and_success_at_goal() -> None:
    sc = make_scene("static", 4, 64)
    obstacle = next(p for p in sc.primitives if p.obstacle)
    lo, hi = obstacle.bounds()
    centre = (lo + hi) / 2
    veh = FixedVehicle(np.array([centre[0], centre[1], -1.0]))
    world = SimWorld(sc, veh, SimClock())
    assert world.collided and world.collided_with == obstacle.name
    veh2 = FixedVehicle(sc.start_ned_m.copy())
    clock = SimClock()
    world2 = SimWorld(sc, veh2, clock)
    assert not world2.done
    veh2.pos = np.array([sc.goal_ned_m[0] + 0.01, 1.9, -1.2])  # along the wall side, past the goal
    clock.advance(1.0)
    world2.step(1.0)
    m = world2.metrics()
    assert m.success and not m.collided and m.path_length_m > 9.0 and m.path_length_increase > 0


def test_thrown_object_hits_a_vehicle_that_does_not_move() -> None:
    sc = make_scene("dodge", 5, 64)
    assert 2.3 <= sc.info["throw_speed_m_s"] <= 3.5 and 2.0 <= sc.info["throw_distance_m"] <= 3.5
    clock = SimClock()
    world = SimWorld(sc, FixedVehicle(sc.start_ned_m), clock)
    dt = 1 / 100
    while not world.done:
        clock.advance(dt)
        world.step(dt)
    assert world.collided and world.collided_with == sc.info["object"]
    assert abs(world.elapsed_s - sc.info["impact_s"]) < 0.15
    # a vehicle 1 m to the side survives until the time limit
    sc2 = make_scene("dodge", 5, 64)
    clock2 = SimClock()
    world2 = SimWorld(sc2, FixedVehicle(sc2.start_ned_m + np.array([0.0, 1.0, 0.0])), clock2)
    while not world2.done:
        clock2.advance(dt)
        world2.step(dt)
    assert world2.success and not world2.collided and world2.min_clearance_m > 0.5


def test_sim_source_lockstep_frames_and_gt_perception() -> None:
    cam = SimpleNamespace(width=96, height=64, hfov_deg=90.0, fps=20.0)
    src = parse_sim_source("sim:dodge?seed=2", cam=cam)
    assert src.mavlink_url.startswith("udpout:127.0.0.1:")
    src.lockstep_wait_s = 0.0
    src.start()
    try:
        f0 = src.read(0.05)
        f1 = src.read(0.05)
        assert f0.image.shape == (64, 96, 3) and "gt_flow" not in f0.meta
        assert f1.timestamp_s - f0.timestamp_s == pytest.approx(1 / 20)
        assert f1.meta["gt_flow"].shape == (64, 96, 2) and f1.meta["depth"].shape == (64, 96)
        ff = GroundTruthPerception().perceive(f0, f1)
        assert ff.dt_s == pytest.approx(0.05) and ff.flow.shape == (64, 96, 2)
        np.testing.assert_allclose(ff.flow, f1.meta["gt_flow"])
        with pytest.raises(BackendError, match="gt_flow"):
            GroundTruthPerception().perceive(f0, Frame(f0.image, f0.timestamp_s, 0))
        # hovering, armed and GUIDED at the start altitude
        assert src.autopilot.armed and abs(f1.meta["pose"]["position_ned_m"][2] + 1.5) < 0.05
        with pytest.raises(SourceEnded):
            for _ in range(200):
                src.read(0.05)
        assert src.world.collided or src.world.success
    finally:
        src.stop()


@pytest.mark.parametrize("spec,match", [("sim:dodge?sed=1", "unknown option 'sed'"),
                                        ("sim:dodge?seed=x", "bad value 'x' for 'seed'"),
                                        ("sim:forest", "allowed static, gap, dodge")])
def test_parse_sim_source_errors_name_the_problem(spec: str, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        parse_sim_source(spec)


def test_sim_source_realtime_renders_while_the_autopilot_runs_on_its_thread() -> None:
    cam = SimpleNamespace(width=64, height=48, hfov_deg=90.0, fps=20.0)
    src = parse_sim_source("sim:static?seed=1&realtime=1", cam=cam)
    src.start()
    try:
        frames = [f for f in (src.read(0.06) for _ in range(40)) if f is not None]
        assert len(frames) >= 3
        stamps = [f.timestamp_s for f in frames]
        assert all(b > a for a, b in zip(stamps, stamps[1:]))
        assert all("gt_flow" in f.meta for f in frames[1:])
        assert src.autopilot.time_s > 0.1  # the realtime thread keeps the vehicle's clock running
    finally:
        src.stop()
