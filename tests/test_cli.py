"""The `efn-pilot` entry point: usage text, and a reader that closes stdout early (`| head`)."""
from __future__ import annotations

import os
import subprocess
import sys

from efn_pilot import cli


def test_help_lists_every_subcommand(capsys) -> None:
    assert cli.main(["--help"]) == cli.EXIT_OK
    out = capsys.readouterr().out
    for name in cli.SUBCOMMANDS:
        assert f"  {name} " in out


def test_closed_stdout_ends_without_a_traceback() -> None:
    read_fd, write_fd = os.pipe()
    os.close(read_fd)  # the reader is gone before the first write, as after `| head -1` has its line
    try:
        done = subprocess.run([sys.executable, "-m", "efn_pilot.cli", "--help"], stdout=write_fd,
                              stderr=subprocess.PIPE, text=True, timeout=60)
    finally:
        os.close(write_fd)
    assert done.returncode == cli.EXIT_ERROR
    assert "Traceback" not in done.stderr


def test_config_errors_of_a_tool_exit_2_like_the_daemons(capsys) -> None:
    assert cli.main(["maxspeed", "--dr", "-1"]) == cli.EXIT_USAGE
    assert capsys.readouterr().err.strip() == "error: --dr -1.0: allowed range (0, 1)"
