"""efn_pilot.outputs: output paths are checked before the long work and written without tracebacks after it."""
from __future__ import annotations

from pathlib import Path

import pytest

from efn_pilot.outputs import check_writable, check_writable_dir, replace_atomically, write_text
from efn_pilot.types import ConfigError, EfnError, ModelError


def test_check_writable_makes_the_folder_and_refuses_what_cannot_be_written(tmp_path: Path) -> None:
    assert check_writable(tmp_path / "new" / "r.json", "--report") == tmp_path / "new" / "r.json"
    assert (tmp_path / "new").is_dir()
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    with pytest.raises(ConfigError, match=r"^--report .*a-file/r.json: cannot create its folder"):
        check_writable(blocker / "r.json", "--report")
    with pytest.raises(ConfigError, match=r"^--out .*: is a folder, not a file path"):
        check_writable(tmp_path, "--out")
    with pytest.raises(ConfigError, match=r"^--out-dir .*a-file: cannot create the folder"):
        check_writable_dir(blocker, "--out-dir")
    assert check_writable_dir(tmp_path / "models", "--out-dir").is_dir()


def test_write_text_failure_is_one_line_naming_the_option(tmp_path: Path) -> None:
    write_text(tmp_path / "sub" / "r.json", "{}", "--report")
    assert (tmp_path / "sub" / "r.json").read_text() == "{}"
    with pytest.raises(EfnError, match=r"^--report .*: cannot write \(") as info:
        write_text(tmp_path, "{}", "--report")  # a folder: IsADirectoryError
    assert "\n" not in str(info.value)


def test_replace_atomically_keeps_the_old_file_when_the_write_fails(tmp_path: Path) -> None:
    out = tmp_path / "avg.pt"
    out.write_text("good")

    def fail(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError(28, "No space left on device")

    with pytest.raises(ModelError, match=r"^OUT .*avg.pt: cannot write \(No space left on device\)"):
        replace_atomically(out, fail, "OUT", ModelError)
    assert out.read_text() == "good" and sorted(p.name for p in tmp_path.iterdir()) == ["avg.pt"]
    replace_atomically(out, lambda tmp: tmp.write_text("new"), "OUT", ModelError)
    assert out.read_text() == "new" and sorted(p.name for p in tmp_path.iterdir()) == ["avg.pt"]
