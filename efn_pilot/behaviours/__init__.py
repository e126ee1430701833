"""Flow behaviours (free_space, gap, dodge) with gyro derotation and the latency-aware speed governor.

`make_behaviour(mode, sections)` wires one mode's behaviour with its Derotator and LatencyGovernor from the
config sections "free_space", "gap", "dodge", "governor", "derotation" (missing sections take defaults).
"""
from __future__ import annotations

import dataclasses
from typing import Any, Mapping, Union

from ..types import Behaviour, ConfigError, Mode
from .derotation import DerotationParams, Derotator
from .dodge import DodgeBehaviour, DodgeParams
from .free_space import FreeSpaceBehaviour, FreeSpaceParams
from .gap import GapBehaviour, GapParams, GapState
from .governor import GovernorParams, LatencyGovernor

SECTION_TYPES: dict[str, type] = {
    "free_space": FreeSpaceParams,
    "gap": GapParams,
    "dodge": DodgeParams,
    "governor": GovernorParams,
    "derotation": DerotationParams,
}

_MODE_CLASSES = {Mode.FREE_SPACE: FreeSpaceBehaviour, Mode.GAP: GapBehaviour, Mode.DODGE: DodgeBehaviour}


def section_params(sections: Mapping[str, object], name: str) -> Any:
    """The params dataclass of section `name`: as given, built from a plain mapping, or the defaults."""
    cls = SECTION_TYPES[name]
    value = sections.get(name) if sections is not None else None
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(value) - known)
        if unknown:
            raise ConfigError(f"section {name}: unknown key(s) {', '.join(map(str, unknown))} "
                              f"(allowed: {', '.join(sorted(known))})")
        return cls(**value)
    raise ConfigError(f"section {name}: expected {cls.__name__} or a mapping, got {type(value).__name__}")


def make_behaviour(mode: Union[Mode, str], sections: Mapping[str, object] | None = None) -> Behaviour:
    """Mode + config sections -> the mode's Behaviour, with derotation and the governor wired in."""
    try:
        mode = Mode(mode)
    except ValueError:
        raise ConfigError(f"mode {mode!r}: allowed {', '.join(m.value for m in Mode)}") from None
    sections = sections or {}
    derotator = Derotator(section_params(sections, "derotation"))
    governor = LatencyGovernor(section_params(sections, "governor"))
    cls = _MODE_CLASSES[mode]
    return cls(section_params(sections, mode.value), derotator=derotator, governor=governor)


__all__ = [
    "DerotationParams", "Derotator", "DodgeBehaviour", "DodgeParams", "FreeSpaceBehaviour", "FreeSpaceParams",
    "GapBehaviour", "GapParams", "GapState", "GovernorParams", "LatencyGovernor", "SECTION_TYPES",
    "make_behaviour", "section_params",
]
