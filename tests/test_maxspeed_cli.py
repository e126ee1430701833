"""`efn-pilot maxspeed`: infinite distances or latencies and unwritable plot names are one-line usage errors."""
from __future__ import annotations

from pathlib import Path

import cv2
import pytest

from efn_pilot import cli


@pytest.mark.parametrize("argv, message", [
    (["--z", "inf"], "error: --z inf: must be a finite number > 0 m"),
    (["--tau-max-ms", "inf"], "error: --tau-max-ms inf: must be a finite number > 1 ms"),
    (["--z", "nan"], "error: --z nan: must be a finite number > 0 m"),
])
def test_non_finite_distance_or_latency_is_a_usage_error(argv, message, capsys) -> None:
    assert cli.main(["maxspeed", *argv]) == cli.EXIT_USAGE
    captured = capsys.readouterr()
    assert captured.err.strip() == message and captured.out == ""


@pytest.mark.parametrize("name, kind", [("out", "(no extension)"), ("out.xyz", ".xyz")])
def test_a_plot_name_opencv_cannot_write_is_refused_before_the_report(tmp_path: Path, capsys, name, kind) -> None:
    path = tmp_path / name
    assert cli.main(["maxspeed", "--plot", str(path)]) == cli.EXIT_USAGE
    captured = capsys.readouterr()
    assert captured.err.strip() == f"error: --plot {path}: unknown image type {kind}; use a .png name"
    assert captured.out == "" and not path.exists()


def test_a_png_plot_is_written(tmp_path: Path, capsys) -> None:
    path = tmp_path / "vmax.png"
    assert cli.main(["maxspeed", "--plot", str(path)]) == 0
    assert f"wrote {path}" in capsys.readouterr().out
    assert cv2.imread(str(path)).shape == (500, 800, 3)
