"""The daemon config: one typed Config of frozen param() sections, loaded from params/*.yaml plus --set overrides.

Every key is defined once, on its section dataclass (default, unit, range, choices, doc); validation, `--set`
parsing, the CLI choices and the documented YAML dump all come from that one definition.
"""
from __future__ import annotations

import dataclasses
import importlib
import math
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable, Mapping, Optional

import yaml

from .params_schema import param
from .types import ConfigError, Mode

if TYPE_CHECKING:  # the section types, for checkers only: importing them here would load every owner module
    from .behaviours import DerotationParams, DodgeParams, FreeSpaceParams, GapParams, GovernorParams
    from .camera import CameraParams
    from .estimator import PerceptionParams
    from .flightlog import LoggingParams
    from .health import FailsafeParams
    from .mavlink import MavlinkParams
    from .sim.dynamics import QuadParams

PARAMS_DIR = Path(__file__).resolve().parent.parent / "params"

# section name -> (owner module, dataclass name); each owner defines its own keys.
SECTION_OWNERS: dict[str, tuple[str, str]] = {
    "camera": ("efn_pilot.camera", "CameraParams"),
    "perception": ("efn_pilot.estimator", "PerceptionParams"),
    "mavlink": ("efn_pilot.mavlink", "MavlinkParams"),
    "failsafe": ("efn_pilot.health", "FailsafeParams"),
    "logging": ("efn_pilot.flightlog", "LoggingParams"),
    "free_space": ("efn_pilot.behaviours", "FreeSpaceParams"),
    "gap": ("efn_pilot.behaviours", "GapParams"),
    "dodge": ("efn_pilot.behaviours", "DodgeParams"),
    "governor": ("efn_pilot.behaviours", "GovernorParams"),
    "derotation": ("efn_pilot.behaviours", "DerotationParams"),
    "sim_vehicle": ("efn_pilot.sim.dynamics", "QuadParams"),  # the built-in simulator's vehicle (sim: sources)
}
BEHAVIOUR_SECTIONS = ("free_space", "gap", "dodge", "governor", "derotation")


@dataclass(frozen=True)
class TopParams:
    """Top-level keys of a params file (not inside a section)."""

    mode: str = param("dodge", "navigation mode", choices=[m.value for m in Mode])
    source: str = param("sim:dodge", "frame source: /dev/videoN, N, video file, image folder, gst:PIPELINE, "
                        "sim:SCENARIO")


@dataclass(frozen=True)
class Config:
    """The whole validated daemon config: top-level mode/source and one params dataclass per section."""

    mode: Mode
    source: str
    camera: CameraParams
    perception: PerceptionParams
    mavlink: MavlinkParams
    failsafe: FailsafeParams
    logging: LoggingParams
    free_space: FreeSpaceParams
    gap: GapParams
    dodge: DodgeParams
    governor: GovernorParams
    derotation: DerotationParams
    sim_vehicle: Optional[QuadParams] = None  # the built-in simulator's vehicle; None = its defaults
    files: tuple[str, ...] = ()

    def behaviour_sections(self) -> dict[str, object]:
        """Section name -> params dataclass, as make_behaviour expects."""
        return {name: getattr(self, name) for name in BEHAVIOUR_SECTIONS}

    def replace(self, **changes: Any) -> "Config":
        """A copy with whole sections or top-level values replaced (no validation; use overrides for that)."""
        return dataclasses.replace(self, **changes)


def section_types() -> dict[str, type]:
    """Section name -> its params dataclass, imported from the owning module."""
    out: dict[str, type] = {}
    for name, (module_name, cls_name) in SECTION_OWNERS.items():
        module = importlib.import_module(module_name)
        try:
            out[name] = getattr(module, cls_name)
        except AttributeError:
            raise ConfigError(f"{module_name} defines no {cls_name} (config section '{name}')") from None
    return out


def range_text(f: dataclasses.Field) -> str:
    """Human text of a field's allowed values, e.g. '20-2000', 'one of onnx|dis', 'true/false'."""
    meta = f.metadata
    default = _default(f)
    if meta.get("choices"):
        return "one of " + "|".join(str(c.value if isinstance(c, Enum) else c) for c in meta["choices"])
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None or hi is not None:
        return f"{_num(lo) if lo is not None else '-inf'}-{_num(hi) if hi is not None else 'inf'}"
    if isinstance(default, bool):
        return "true/false"
    if isinstance(default, (list, tuple)):
        return f"list of {len(default)}" if isinstance(default, tuple) else "list"
    return "string" if isinstance(default, str) else "any"


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() and abs(v) < 1e15 else str(v)


def _default(f: dataclasses.Field) -> Any:
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
        return f.default_factory()  # type: ignore[misc]
    return None


def _allows_none(f: dataclasses.Field) -> bool:
    t = f.type if isinstance(f.type, str) else repr(f.type)
    return "None" in t or "Optional" in t


def _coerce(f: dataclasses.Field, value: Any, where: str, key: str) -> Any:
    """YAML value -> the field's type, checked against its choices and range; ConfigError otherwise."""
    meta, default = f.metadata, _default(f)
    allowed = range_text(f)
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    raw = value

    def bad(why: str) -> ConfigError:
        return ConfigError(f"{where}: {key}: {raw!r} {why}; allowed {allowed}{unit}")

    if value is None:
        if default is None or _allows_none(f):
            return None
        raise bad("must not be empty")
    if isinstance(default, Enum):
        try:
            value = type(default)(value)
        except ValueError:
            raise bad("is not a valid choice") from None
    elif isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad("is not a boolean")
    elif isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad("is not an integer")
    elif isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("is not a number")
        value = float(value)
    elif isinstance(default, str):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            value = str(value)
        if not isinstance(value, str):
            raise bad("is not a string")
    elif isinstance(default, (list, tuple)):
        if not isinstance(value, (list, tuple)):
            raise bad("is not a list")
        if isinstance(default, tuple) and default and len(value) != len(default):
            raise bad(f"must have {len(default)} elements")
        if default:
            proto = default[0]
            if isinstance(proto, (int, float)) and not isinstance(proto, bool):
                if any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
                    raise bad("must hold numbers")
                value = [float(v) if isinstance(proto, float) else v for v in value]
        value = type(default)(value)
    choices = meta.get("choices")
    if choices and value not in choices and not (isinstance(value, Enum) and value.value in choices):
        raise bad("is not a valid choice")
    lo, hi = meta.get("lo"), meta.get("hi")
    nums = value if isinstance(value, (list, tuple)) else [value]
    for v in nums:
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            if not math.isfinite(v):  # NaN passes every comparison: a NaN age limit would never trip
                raise bad("must be a finite number")
            if (lo is not None and v < lo) or (hi is not None and v > hi):
                raise bad("is out of range")
    return value


class _Builder:
    """Accumulates validated values per section: defaults, then each file, then the overrides."""

    def __init__(self) -> None:
        self.types = section_types()
        self.values: dict[str, dict[str, Any]] = {name: {} for name in self.types}
        self.top: dict[str, Any] = {}
        self.top_fields = {f.name: f for f in dataclasses.fields(TopParams)}

    def set(self, section: Optional[str], key: str, value: Any, where: str) -> None:
        if section is None:
            f = self.top_fields.get(key)
            if f is None:
                known = ", ".join(list(self.top_fields) + list(self.types))
                raise ConfigError(f"{where}: unknown key '{key}'; known top-level keys and sections: {known}")
            self.top[key] = _coerce(f, value, where, key)
            return
        cls = self.types.get(section)
        if cls is None:
            raise ConfigError(f"{where}: unknown section '{section}'; known sections: {', '.join(self.types)}")
        fields = {f.name: f for f in dataclasses.fields(cls)}
        f = fields.get(key)
        if f is None:
            raise ConfigError(f"{where}: unknown key '{section}.{key}'; keys of {section}: {', '.join(fields)}")
        self.values[section][key] = _coerce(f, value, where, f"{section}.{key}")

    def apply_mapping(self, data: Mapping[str, Any], where: str) -> None:
        for name, body in data.items():
            name = str(name)
            if name in self.types:
                if body is None:
                    continue
                if not isinstance(body, Mapping):
                    raise ConfigError(f"{where}: section '{name}' must be a mapping of key: value")
                for key, value in body.items():
                    self.set(name, str(key), value, where)
            elif isinstance(body, Mapping) and name not in self.top_fields:
                raise ConfigError(f"{where}: unknown section '{name}'; known sections: {', '.join(self.types)}")
            else:
                self.set(None, name, body, where)

    def build(self, files: Iterable[str]) -> Config:
        sections = {}
        for name, cls in self.types.items():
            try:
                sections[name] = cls(**self.values[name])
            except (TypeError, ValueError) as exc:  # a section's own __post_init__ check
                raise ConfigError(f"section '{name}': {exc}") from None
        top = TopParams(**self.top)
        return Config(mode=Mode(top.mode), source=top.source, files=tuple(files), **sections)


def read_params_file(path: Path) -> Mapping[str, Any]:
    """One YAML params file -> mapping; ConfigError naming the file for missing/invalid YAML."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read params file ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not a text params file (byte {exc.start} is not UTF-8)") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" at line {mark.line + 1}" if mark is not None else ""
        raise ConfigError(f"{path}: invalid YAML{at}: {getattr(exc, 'problem', exc)}") from None
    if data is None:
        return {}
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path}: a params file must be a mapping of sections")
    return data


def parse_override(text: str) -> tuple[Optional[str], str, Any]:
    """'section.key=value' or 'key=value' (top level) -> (section, key, YAML-parsed value)."""
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected section.key=value")
    lhs, raw = text.split("=", 1)
    lhs = lhs.strip()
    if not lhs:
        raise ConfigError(f"--set {text!r}: empty key")
    try:
        value = yaml.safe_load(raw) if raw.strip() else ""
    except yaml.YAMLError:
        value = raw
    section, _, key = lhs.rpartition(".")
    return (section or None), key, value


def load_config(param_files: list[Path], overrides: list[str] | None = None) -> Config:
    """Defaults, then each params file in order, then `--set` overrides -> validated Config (or ConfigError)."""
    b = _Builder()
    for path in param_files:
        b.apply_mapping(read_params_file(Path(path)), str(path))
    for text in overrides or []:
        section, key, value = parse_override(text)
        b.set(section, key, value, f"--set {text}")
    return b.build(str(p) for p in param_files)


def default_config() -> Config:
    """Config of schema defaults only (no files)."""
    return load_config([], [])


def standard_param_files(mode: Mode | str, platform: str | None = None, extra: Iterable[Path] = (),
                         params_dir: Path = PARAMS_DIR) -> list[Path]:
    """default.yaml + <mode>.yaml + <platform>.yaml (when given) + extra files, in merge order."""
    files = [params_dir / "default.yaml", params_dir / f"{Mode(mode).value}.yaml"]
    if platform:
        files.append(params_dir / f"{platform}.yaml")
    return files + [Path(p) for p in extra]


def schema_rows() -> list[tuple[str, Any, str, str, str]]:
    """Every key: (dotted key, default, unit, allowed range text, doc); drives --list-params and the docs test."""
    rows = [(f.name, _default(f), f.metadata.get("unit", ""), range_text(f), f.metadata.get("doc", ""))
            for f in dataclasses.fields(TopParams)]
    for name, cls in section_types().items():
        for f in dataclasses.fields(cls):
            rows.append((f"{name}.{f.name}", _default(f), f.metadata.get("unit", ""), range_text(f),
                         f.metadata.get("doc", "")))
    return rows


def field_of(dotted: str) -> dataclasses.Field:
    """'section.key' or top-level 'key' -> its dataclass field (KeyError when unknown)."""
    section, _, key = dotted.rpartition(".")
    cls = section_types()[section] if section else TopParams
    return {f.name: f for f in dataclasses.fields(cls)}[key]


def _yaml_scalar(v: Any) -> str:
    if isinstance(v, Enum):
        v = v.value
    if isinstance(v, tuple):
        v = list(v)
    return yaml.safe_dump(v, default_flow_style=True, width=10_000).strip().removesuffix("...").strip()


def render_yaml(cfg: Config | None = None) -> str:
    """The full documented params file of a config: every key with '# unit, range: doc'."""
    cfg = cfg or default_config()
    lines = ["# efn-pilot daemon parameters (generated from the schema; every key: unit, allowed range, doc)"]

    def line(indent: str, f: dataclasses.Field, value: Any) -> str:
        unit = f.metadata.get("unit") or "-"
        return f"{indent}{f.name}: {_yaml_scalar(value)}  # {unit}, {range_text(f)}: {f.metadata.get('doc', '')}"

    for f in dataclasses.fields(TopParams):
        lines.append(line("", f, getattr(cfg, f.name)))
    for name in SECTION_OWNERS:
        section = getattr(cfg, name)
        lines.append(f"{name}:")
        for f in dataclasses.fields(section):
            lines.append(line("  ", f, getattr(section, f.name)))
    return "\n".join(lines) + "\n"
