"""The behaviours' shared statistics: the cheaper per-frame forms give exactly the values of the plain formulas."""
from __future__ import annotations

import numpy as np
import pytest

from efn_pilot.behaviours import make_behaviour
from efn_pilot.behaviours.common import (_scale_xy, clean_flow, safe_command, confidence_weights, fast_median, median_divergence,
                                         pool_edges, pool_grid, sub_median)
from efn_pilot.behaviours.dodge import _residual_px_s
from efn_pilot.behaviours.free_space import _smooth3
from efn_pilot.behaviours.gap import _zero_border_u8
from efn_pilot.flow import FlowField, Intrinsics
from efn_pilot.types import VehicleState

INTR = Intrinsics.from_hfov(480, 352, 90.0)


def _pooled(flow: np.ndarray, unc: np.ndarray | None = None, image_hw=(352, 480)) -> FlowField:
    return FlowField(flow, unc, 0.0, 0.04, INTR, image_hw=image_hw)


def _reference_grid(flow: np.ndarray, sx: float, sy: float, limit: float) -> np.ndarray:
    """The plain form of clean_flow on a finite field already on its grid: scale per axis, clip |flow|."""
    g = flow.copy()
    g *= np.array([1.0 / sx, 1.0 / sy], np.float32)
    mag = np.hypot(g[..., 0], g[..., 1])
    over = mag > limit
    g[over] *= (limit / mag[over])[:, None]
    return g


@pytest.mark.parametrize("image_hw", [(352, 480), (350, 480), (88, 120)])
@pytest.mark.parametrize("peak_px", [3.0, 350.0, 420.0, 499.0, 500.5, 700.0, 3e6])
def test_clean_flow_scales_and_clips_exactly_as_the_plain_formula(image_hw, peak_px):
    """Peaks (input px) under, near and over the 500 px limit; the diagonal vector can be over it in magnitude
    while both its components are under it (the case the cheap no-clip bound must not miss)."""
    rng = np.random.default_rng(int(peak_px))
    gh = 87 if image_hw[0] == 350 else 88
    flow = rng.uniform(-1.0, 1.0, (gh, 120, 2)).astype(np.float32)
    flow[3, 4] = (peak_px, -0.5 * peak_px)
    flow[5, 6] = (-peak_px / 1.3, peak_px / 1.3)
    cf = clean_flow(_pooled(flow, image_hw=image_hw), 500.0, 0.3)
    sx, sy = image_hw[1] / 120, image_hw[0] / gh
    ref = _reference_grid(flow, sx, sy, 500.0 / (0.5 * (sx + sy)))
    assert cf.flow_px.tobytes() == ref.tobytes()
    assert cf.all_valid and cf.valid.all()
    assert not np.shares_memory(cf.flow_px, flow)


def test_clean_flow_with_non_finite_values_marks_them_invalid():
    flow = np.ones((88, 120, 2), np.float32)
    flow[10:14, 20:24, 0] = np.nan
    flow[40, 50, 1] = np.inf
    cf = clean_flow(_pooled(flow), 500.0, 0.3)
    assert not cf.all_valid and not cf.valid[10:14, 20:24].any() and not cf.valid[40, 50]
    assert np.isfinite(cf.flow_px).all() and cf.valid.sum() == 88 * 120 - 17


def test_scale_xy_equals_the_broadcast_product():
    g = np.random.default_rng(1).standard_normal((9, 11, 2)).astype(np.float32)
    for kx, ky in ((0.25, 0.25), (0.25, 0.2486)):
        ref = g * np.array([kx, ky], np.float32)
        out = _scale_xy(g, np.float32(kx), np.float32(ky), in_place=False)
        assert out.tobytes() == ref.tobytes() and out is not g


def test_uncertainty_non_finite_becomes_inf_and_weights_zero():
    unc = np.ones((88, 120, 2), np.float32)
    unc[1, 2, 0], unc[3, 4, 1] = np.nan, np.inf
    cf = clean_flow(_pooled(np.zeros((88, 120, 2), np.float32), unc), 500.0, 0.3)
    assert cf.unc_px[1, 2] == np.inf and cf.unc_px[3, 4] == np.inf
    assert cf.unc_px[0, 0] == np.hypot(np.float32(1), np.float32(1)) * np.float32(0.25)  # 2 / (sx + sy) = 0.25
    w = confidence_weights(cf.unc_px, cf.valid, 0.5)
    assert w[1, 2] == 0.0 and w[3, 4] == 0.0 and w.dtype == np.float32


@pytest.mark.parametrize("unc", [np.abs(np.random.default_rng(2).standard_normal((30, 40))).astype(np.float32),
                                 np.array([[np.nan, -np.inf, 1e30, 0.0]], np.float32)])
def test_confidence_weights_equal_the_plain_formula(unc):
    valid = np.ones(unc.shape, bool)
    valid.flat[::3] = False
    with np.errstate(over="ignore", invalid="ignore"):
        ref = np.nan_to_num(valid.astype(np.float32) / (1.0 + np.square(unc / 0.7)), nan=0.0, posinf=0.0)
    assert confidence_weights(unc, valid, 0.7).tobytes() == ref.tobytes()


def _plain_median(a: np.ndarray) -> float:
    s = np.sort(a)
    k = s.size // 2
    return float(s[k]) if s.size % 2 else 0.5 * (float(s[k - 1]) + float(s[k]))


@pytest.mark.parametrize("n", [1, 2, 7, 2640])
def test_fast_median_is_the_median_and_leaves_its_input(n):
    a = np.random.default_rng(n).standard_normal(n).astype(np.float32)
    before = a.copy()
    assert fast_median(a) == _plain_median(a)
    np.testing.assert_array_equal(a, before)


def test_sub_median_without_a_mask_equals_an_all_true_mask():
    v = np.random.default_rng(3).standard_normal((88, 120)).astype(np.float32)
    for stride in (1, 2, 3):
        assert sub_median(v, None, stride) == sub_median(v, np.ones(v.shape, bool), stride)
        assert sub_median(v, None, stride) == _plain_median(v[::stride, ::stride].ravel())


def test_median_divergence_all_valid_shortcut_is_exact():
    f = np.random.default_rng(4).standard_normal((88, 120, 2)).astype(np.float32)
    ok = np.ones((88, 120), bool)
    assert median_divergence(f, ok, all_valid=True) == median_divergence(f, ok)


def test_pool_grid_with_precomputed_edges_matches():
    rng = np.random.default_rng(5)
    v, w = rng.random((57, 120)).astype(np.float32), rng.random((57, 120)).astype(np.float32)
    a = pool_grid(v, w, 4, 9)
    b = pool_grid(v, w, 4, 9, pool_edges(57, 120, 4, 9))
    assert all(x.tobytes() == y.tobytes() and x.dtype == np.float32 for x, y in zip(a, b))
    np.testing.assert_array_equal(pool_edges(57, 120, 4, 9).counts.sum(), 57 * 120)


def test_small_array_helpers_equal_the_numpy_calls_they_replace():
    a = np.random.default_rng(6).random(9).astype(np.float32)
    ref = np.convolve(np.pad(a, 1, mode="edge"), [0.25, 0.5, 0.25], mode="valid")
    assert _smooth3(a).tobytes() == ref.tobytes()
    mask = np.random.default_rng(7).random((8, 10)) < 0.5
    assert _zero_border_u8(mask).tobytes() == np.pad(mask, 1).astype(np.uint8).tobytes()
    f = np.random.default_rng(8).standard_normal((6, 7, 2)).astype(np.float32)
    bg = np.array([0.3, -0.7], np.float32)
    assert _residual_px_s(f, bg[0], bg[1], 0.033).tobytes() == ((f - bg) / 0.033).tobytes()


@pytest.mark.parametrize("mode,keys", [("free_space", ("nearness_grid", "column_cost", "target_col", "inv_ttc_1_s")),
                                       ("dodge", ("detected", "bbox", "motion_px_s", "region_mask"))])
def test_per_shape_caches_follow_a_change_of_input_size(mode, keys):
    """Fed 120x88 pooled fields, then 160x128 ones (a grid of their own size, other intrinsics), then 120x88
    again, a behaviour's per-frame values (those that do not depend on its filters or state machine) are
    those of a fresh behaviour on each frame."""
    rng = np.random.default_rng(9)
    intr_small = Intrinsics.from_hfov(160, 128, 70.0)
    state = VehicleState(has_attitude=True, rates_frd_rad_s=(0.1, -0.05, 0.2))
    b = make_behaviour(mode)
    for i in range(24):
        flow = (rng.standard_normal((88, 120, 2)) * 2).astype(np.float32)
        if i % 8 < 4:
            ff = FlowField(flow, None, 0.04 * i, 0.04, INTR, image_hw=(352, 480))
        else:
            flow = (rng.standard_normal((128, 160, 2)) * 2).astype(np.float32)
            flow[60:90, 100:150] += 40.0  # a moving block for dodge
            ff = FlowField(flow, None, 0.04 * i, 0.04, intr_small)
        b.update(ff, state, 0.04 * i + 0.01)
        fresh = make_behaviour(mode)
        fresh.update(ff, state, 0.04 * i + 0.01)
        for k in keys:
            np.testing.assert_array_equal(np.asarray(b.debug[k]), np.asarray(fresh.debug[k]), err_msg=f"{k} frame {i}")


def test_safe_command_limits_each_unit_by_its_own_number_and_keeps_direction() -> None:
    cmd = safe_command((3.0, 4.0, 0.0), None, 5.0, 10.0, 0.2, "t", max_speed_m_s=1.0, max_yaw_rate_rad_s=0.5)
    assert cmd.velocity_frd_m_s == pytest.approx((0.6, 0.8, 0.0))  # length 1 m/s, direction of (3, 4)
    assert cmd.yaw_rate_rad_s == pytest.approx(0.5)  # not the speed limit's number
    assert cmd.valid_until_s == pytest.approx(10.2) and not cmd.is_hold
    acc = safe_command(None, (0.0, -8.0, 6.0), None, 10.0, 0.2, "t", max_accel_m_s2=5.0)
    assert acc.accel_frd_m_s2 == pytest.approx((0.0, -4.0, 3.0))
    inside = safe_command((0.3, -0.2, 0.1), None, 0.1, 0.0, 0.2, "t", max_speed_m_s=1.0, max_yaw_rate_rad_s=1.0)
    assert inside.velocity_frd_m_s == pytest.approx((0.3, -0.2, 0.1)) and inside.yaw_rate_rad_s == pytest.approx(0.1)
    assert safe_command((float("nan"), 0.0, 0.0), None, None, 0.0, 0.2, "t", max_speed_m_s=1.0).is_hold
