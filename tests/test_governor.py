"""Maximum safe speed model (paper numbers), the online latency governor, and `efn-pilot maxspeed`."""
from __future__ import annotations

import cv2
import numpy as np
import pytest

from efn_pilot import cli
from efn_pilot.behaviours import GovernorParams, LatencyGovernor
from efn_pilot.behaviours.maxspeed import (VehicleLimits, actuation_time_s, detections_needed, max_safe_speed_m_s,
                                           speed_curve)
from efn_pilot.behaviours.maxspeed_cli import main as maxspeed_main
from efn_pilot.types import ConfigError


def test_paper_examples():
    """Reference sec. 7: PWC-Net (DR 0.9, 100 ms) ~9.2 m/s, EdgeFlowNet (DR 0.7, 10 ms) ~15.9 m/s at Z 3.5 m."""
    assert max_safe_speed_m_s(3.5, 0.100, 0.9, 0.99) == pytest.approx(9.2, abs=0.05)
    assert max_safe_speed_m_s(3.5, 0.010, 0.7, 0.99) == pytest.approx(15.9, abs=0.05)


def test_detections_needed_and_actuation_time():
    assert detections_needed(0.9, 0.99) == 2
    assert detections_needed(0.7, 0.99) == 4
    assert detections_needed(0.5, 0.99) == 7
    assert detections_needed(0.995, 0.99) == 1
    assert actuation_time_s(VehicleLimits()) == pytest.approx(0.0768, abs=2e-4)


def test_speed_falls_with_latency_and_scales_with_range():
    v = speed_curve(3.5, 0.7, 0.99, np.linspace(0.0, 0.5, 20))
    assert np.all(np.diff(v) < 0)
    assert max_safe_speed_m_s(7.0, 0.02, 0.7) == pytest.approx(2 * max_safe_speed_m_s(3.5, 0.02, 0.7))


def test_governor_uses_the_prior_then_tracks_measured_latency():
    gp = GovernorParams(speed_cap_m_s=30.0, safety_factor=1.0, latency_prior_s=0.01)
    g = LatencyGovernor(gp)
    assert g.latency_s == 0.01
    assert g.cap_m_s() == pytest.approx(max_safe_speed_m_s(3.5, 0.01, 0.7))
    for _ in range(200):
        g.observe(0.1)
    assert g.latency_s == pytest.approx(0.1, abs=1e-3)
    assert g.cap_m_s() == pytest.approx(max_safe_speed_m_s(3.5, 0.1, 0.7), rel=1e-2)


def test_latency_estimate_is_conservative_for_jittery_latency():
    g = LatencyGovernor(GovernorParams())
    rng = np.random.default_rng(0)
    samples = rng.choice([0.02, 0.08], size=500)
    for s in samples:
        g.observe(float(s))
    assert np.quantile(samples, 0.8) <= g.latency_s < 0.08 * 1.3  # about the upper tail, not far past it


def test_governor_cap_never_exceeds_the_configured_cap_and_ignores_bad_samples():
    g = LatencyGovernor(GovernorParams(speed_cap_m_s=1.5))
    for s in (float("nan"), float("inf"), -1.0):
        g.observe(s)
    assert g.samples == 0 and g.cap_m_s() == 1.5
    for _ in range(100):
        g.observe(1e6)  # clamped to latency_max_s, never ignored
    assert g.latency_s == pytest.approx(GovernorParams().latency_max_s, rel=1e-6)
    assert 0.0 < g.cap_m_s() < 1.5


def test_offline_governor_ignores_measurements():
    g = LatencyGovernor(GovernorParams(online=False, latency_prior_s=0.03))
    for _ in range(50):
        g.observe(0.5)
    assert g.latency_s == 0.03


def test_maxspeed_cli_prints_the_example_and_draws_the_plot(tmp_path, capsys):
    out = tmp_path / "vmax.png"
    assert cli.main(["maxspeed", "--dr", "0.7", "--z", "3.5", "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "9.2 m/s" in text and "15.9 m/s" in text and str(out) in text
    img = cv2.imread(str(out))
    assert img is not None and img.shape == (500, 800, 3)
    assert (img < 128).any(axis=-1).mean() > 0.01  # something was drawn


def test_maxspeed_cli_rejects_bad_arguments(tmp_path, capsys):
    with pytest.raises(ConfigError, match="--dr"):
        maxspeed_main(["--dr", "1.5"])
    with pytest.raises(ConfigError, match="--z"):
        maxspeed_main(["--z", "0"])
    assert cli.main(["maxspeed", "--plot", str(tmp_path / "missing" / "x.png")]) != 0
    assert "does not exist" in capsys.readouterr().err
