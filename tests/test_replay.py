"""`efn-pilot replay --report`: an unwritable report path is refused before the replay, a failed write is one line."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from efn_pilot import cli, replay
from efn_pilot.pilot import PilotResult


def test_unwritable_report_is_refused_before_the_replay_starts(tmp_path: Path, capsys, monkeypatch) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    started = []
    monkeypatch.setattr(replay, "run_daemon", lambda *a, **k: started.append(1) or 0)
    rc = cli.main(["replay", str(tmp_path / "v.mp4"), "--mavlink", "udpout:127.0.0.1:9", "--report",
                   str(blocker / "r.json")])
    assert rc == cli.EXIT_USAGE and not started
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --report ") and "cannot create its folder" in err and "\n" not in err


def test_a_report_write_that_fails_after_the_replay_is_one_line(tmp_path: Path, capsys, monkeypatch) -> None:
    folder = tmp_path / "out"
    report = folder / "r.json"

    def run_and_lose_the_folder(cfg, stop, max_seconds=None, max_frames=None, report=None) -> int:
        shutil.rmtree(folder)  # the folder goes away while the replay runs (an unmounted disk, a cleanup job)
        folder.write_text("now a file")
        report(PilotResult(frames=3, end_reason="max_frames 3"))
        return 0

    monkeypatch.setattr(replay, "run_daemon", run_and_lose_the_folder)
    rc = cli.main(["replay", str(tmp_path / "v.mp4"), "--mavlink", "udpout:127.0.0.1:9", "--report", str(report)])
    assert rc == cli.EXIT_ERROR
    captured = capsys.readouterr()
    assert "frames 3" in captured.out  # the stats were printed before the write failed
    err = captured.err.strip()
    assert err.startswith(f"error: --report {report}: cannot write (") and "\n" not in err
