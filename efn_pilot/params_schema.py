"""One definition per config key: default, range, unit and doc live on the dataclass field.

Every section of the daemon config is a frozen dataclass whose fields are made with `param(...)`; config.py
builds validation, `--set` parsing and the documented params files from that single definition.
"""
from __future__ import annotations

from dataclasses import field
from typing import Any, Optional, Sequence


def param(default: Any, doc: str, unit: str = "", lo: Optional[float] = None, hi: Optional[float] = None,
          choices: Optional[Sequence[Any]] = None) -> Any:
    """A dataclass field with its schema in metadata: doc, unit, inclusive range [lo, hi], allowed choices."""
    meta = {"doc": doc, "unit": unit, "lo": lo, "hi": hi, "choices": tuple(choices) if choices else None}
    if isinstance(default, (list, dict)):
        return field(default_factory=lambda d=default: type(d)(d), metadata=meta)
    return field(default=default, metadata=meta)
