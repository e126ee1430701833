"""Derotation against exactly projected rotation-only and rotation+translation fields."""
from __future__ import annotations

import numpy as np
import pytest

from efn_pilot.behaviours.derotation import DerotationParams, Derotator, camera_rates_rad_s, rotational_flow_px
from efn_pilot.types import VehicleState

from test_behaviours_fields import DT, H, INTR, W, motion_flow

RATES = [(1.2, 0.0, 0.0), (0.0, -0.8, 0.0), (0.0, 0.0, 1.0), (0.4, -0.5, 0.7)]


def _state(rates, has_attitude=True) -> VehicleState:
    return VehicleState(rates_frd_rad_s=rates, has_attitude=has_attitude)


def test_body_axes_map_to_camera_axes():
    assert camera_rates_rad_s((1.0, 2.0, 3.0)) == (2.0, 3.0, 1.0)


@pytest.mark.parametrize("rates", RATES)
def test_rotation_only_field_is_removed(rates):
    """An exact rotation (any depth) leaves only the second-order residual (a few % of it)."""
    rng = np.random.default_rng(0)
    depth = rng.uniform(1.0, 20.0, (H, W))
    flow = motion_flow(depth, rates_frd_rad_s=rates)
    out, applied = Derotator().apply(flow, INTR, DT, _state(rates))
    assert applied
    mag = np.linalg.norm(flow, axis=-1)
    res = np.linalg.norm(out, axis=-1)
    assert mag.mean() > 1.5
    assert res.mean() < 0.03 * mag.mean()  # second order: about (|w| dt)/2 of the flow
    assert res.max() < 0.05 * mag.max()


def test_rotation_plus_translation_leaves_the_translation():
    rng = np.random.default_rng(1)
    depth = rng.uniform(2.0, 10.0, (H, W))
    vel, rates = (1.5, 0.3, -0.2), (0.3, 0.4, -0.6)
    combined = motion_flow(depth, vel, rates)
    trans = motion_flow(depth, vel)
    out, applied = Derotator().apply(combined, INTR, DT, _state(rates))
    assert applied
    err_before = np.linalg.norm(combined - trans, axis=-1).mean()
    err_after = np.linalg.norm(out - trans, axis=-1).mean()
    assert err_after < 0.05 * err_before


def test_small_angle_field_matches_first_order_formula_at_the_centre():
    """At the principal point yaw r gives dx = -fx r dt and pitch q gives dy = +fy q dt."""
    f = rotational_flow_px(INTR, H, W, (0.0, 0.2, 0.5), DT)
    cy, cx = int(round(INTR.cy)), int(round(INTR.cx))
    assert f[cy, cx, 0] == pytest.approx(-INTR.fx * 0.5 * DT, rel=0.02)
    assert f[cy, cx, 1] == pytest.approx(INTR.fy * 0.2 * DT, rel=0.02)


@pytest.mark.parametrize("state", [
    VehicleState(rates_frd_rad_s=(0.5, 0.5, 0.5), has_attitude=False),  # no attitude telemetry yet
    VehicleState(rates_frd_rad_s=(float("nan"), 0.0, 0.0), has_attitude=True),
    VehicleState(rates_frd_rad_s=(1e9, 0.0, 0.0), has_attitude=True),
    None,
])
def test_no_op_without_usable_telemetry(state):
    flow = motion_flow(np.full((H, W), 3.0), rates_frd_rad_s=(0.5, 0.5, 0.5))
    out, applied = Derotator().apply(flow, INTR, DT, state)
    assert not applied and out is flow


def test_disabled_is_a_no_op():
    flow = motion_flow(np.full((H, W), 3.0), rates_frd_rad_s=(0.0, 0.0, 1.0))
    out, applied = Derotator(DerotationParams(enabled=False)).apply(flow, INTR, DT, _state((0.0, 0.0, 1.0)))
    assert not applied and np.array_equal(out, flow)
