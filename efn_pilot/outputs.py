"""Output files of the long-running tools (reports, checkpoints, model folders): checked before, written safely after.

Why one module: eval, replay, sim, export, qat and average each run for minutes to hours before they write their
result. A --report in a missing or read-only folder used to surface only at the end, as a traceback that threw
the work away. These helpers turn both moments into one-line errors naming the option: check_writable before the
work starts (a ConfigError, exit 2: the argument is wrong), and write_text / replace_atomically for the write
itself (an EfnError, exit 1 by default: the disk failed while it ran).
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Callable

from .types import ConfigError, EfnError


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def check_writable(path: str | Path, what: str) -> Path:
    """Make path's folder and make sure a file can be created there; ConfigError naming `what` (e.g. "--report")
    and the path otherwise. Returns the path.

    A folder at path, or a path whose existing file or folder is not writable, is refused too: the write at the end
    would fail the same way.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{what} {path}: cannot create its folder ({_reason(exc)})") from None
    if path.is_dir():
        raise ConfigError(f"{what} {path}: is a folder, not a file path")
    target = path if path.exists() else path.parent
    if not os.access(target, os.W_OK):
        raise ConfigError(f"{what} {path}: not writable")
    return path


def check_writable_dir(path: str | Path, what: str) -> Path:
    """Create the folder path (and its parents) and make sure it is writable; ConfigError naming `what` otherwise.

    For tools that write several files into one folder (export's --out-dir)."""
    path = Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{what} {path}: cannot create the folder ({_reason(exc)})") from None
    if not os.access(path, os.W_OK):
        raise ConfigError(f"{what} {path}: folder not writable")
    return path


def write_text(path: str | Path, text: str, what: str, error: type[EfnError] = EfnError) -> None:
    """path.write_text(text) after making its folder; an OSError (full disk, folder removed meanwhile) becomes
    one line of `error` naming `what` and the path."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    except OSError as exc:
        raise error(f"{what} {path}: cannot write ({_reason(exc)})") from None


def replace_atomically(path: str | Path, write: Callable[[Path], None], what: str,
                       error: type[EfnError] = EfnError) -> None:
    """write(tmp) to a temporary file beside path, then os.replace it onto path.

    Why: a checkpoint cut short by a full disk or a kill must not replace a good one with half a file. An OSError
    becomes one line of `error` naming `what` and the path; the temporary file is removed.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise error(f"{what} {path}: cannot write ({_reason(exc)})") from None
    finally:
        if tmp.exists():
            try:
                tmp.unlink()
            except OSError:
                pass
