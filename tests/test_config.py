"""Config loading: merge order, --set overrides, errors naming file/key/range, and the documented params files."""
from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
import yaml

from efn_pilot import daemon_cli
from efn_pilot.config import (PARAMS_DIR, SECTION_OWNERS, TopParams, field_of, load_config, range_text,
                              render_yaml, schema_rows, section_types, standard_param_files)
from efn_pilot.types import ConfigError, Mode

DAEMON_PARAM_FILES = sorted(p for p in PARAMS_DIR.glob("*.yaml") if p.name != "train.yaml")  # train.yaml: trainer


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_every_section_is_a_frozen_param_dataclass() -> None:
    types = section_types()
    assert set(types) == set(SECTION_OWNERS)
    for name, cls in types.items():
        assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen, name
        fields = dataclasses.fields(cls)
        assert fields, f"section {name} has no keys"
        for f in fields:
            assert f.metadata.get("doc"), f"{name}.{f.name} has no doc"


def test_merge_order_and_overrides(tmp_path: Path) -> None:
    a = write(tmp_path, "a.yaml", "mode: gap\nfailsafe:\n  max_age_ms: 300\ncamera:\n  fps: 25\n")
    b = write(tmp_path, "b.yaml", "failsafe:\n  max_age_ms: 150\n")
    cfg = load_config([a, b], ["camera.hfov_deg=70", "source=0", "perception.chunks=1x1",
                               "mavlink.url=udpout:127.0.0.1:9999"])
    assert cfg.mode is Mode.GAP
    assert cfg.failsafe.max_age_ms == 150.0  # later file wins
    assert cfg.camera.fps == 25.0 and isinstance(cfg.camera.fps, float)  # int accepted for a float key
    assert cfg.camera.hfov_deg == 70.0
    assert cfg.source == "0"  # a device index stays a string spec
    assert cfg.perception.chunks == "1x1"
    assert cfg.mavlink.url == "udpout:127.0.0.1:9999"
    assert cfg.files == (str(a), str(b))
    assert set(cfg.behaviour_sections()) == {"free_space", "gap", "dodge", "governor", "derotation"}


@pytest.mark.parametrize("text, match", [
    ("bogus:\n  x: 1\n", r"bad\.yaml: unknown section 'bogus'; known sections: camera"),
    ("camera:\n  fsp: 30\n", r"bad\.yaml: unknown key 'camera\.fsp'; keys of camera: width"),
    ("failsafe:\n  max_age_ms: 5\n", r"bad\.yaml: failsafe\.max_age_ms: 5 is out of range; allowed 20-2000 ms"),
    ("camera:\n  width: wide\n", r"bad\.yaml: camera\.width: 'wide' is not an integer; allowed 16-4096 px"),
    ("camera:\n  loop: 1\n", r"bad\.yaml: camera\.loop: 1 is not a boolean; allowed true/false"),
    ("perception:\n  backend: cuda\n", r"perception\.backend: 'cuda' is not a valid choice; allowed one of auto\|"),
    ("mode: hover\n", r"bad\.yaml: mode: 'hover' is not a valid choice; allowed one of free_space\|gap\|dodge"),
    ("camera: 3\n", r"bad\.yaml: section 'camera' must be a mapping"),
    ("camera:\n  width: [1\n", r"bad\.yaml: invalid YAML at line \d"),
    ("- 1\n- 2\n", r"bad\.yaml: a params file must be a mapping"),
    ("failsafe:\n  max_age_ms: .nan\n", r"bad\.yaml: failsafe\.max_age_ms: nan must be a finite number"),
    ("camera:\n  fps: .inf\n", r"bad\.yaml: camera\.fps: inf must be a finite number; allowed 1-240 Hz"),
])
def test_bad_files_name_file_key_and_range(tmp_path: Path, text: str, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        load_config([write(tmp_path, "bad.yaml", text)])


def test_bad_overrides_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"--set camera\.fps=999: camera\.fps: 999 is out of range; allowed 1-240"):
        load_config([], ["camera.fps=999"])
    with pytest.raises(ConfigError, match="expected section.key=value"):
        load_config([], ["camera.fps"])
    with pytest.raises(ConfigError, match=r"nope\.yaml: cannot read params file"):
        load_config([tmp_path / "nope.yaml"])
    binary = tmp_path / "photo.yaml"
    binary.write_bytes(b"camera:\n  fps: \xff\xd8\xff\n")  # e.g. a JPEG passed as --params
    with pytest.raises(ConfigError, match=r"photo\.yaml: not a text params file"):
        load_config([binary])
    with pytest.raises(ConfigError, match=r"failsafe\.hold_validity_s: nan must be a finite number"):
        load_config([], ["failsafe.hold_validity_s=.nan"])


def test_rendered_yaml_documents_every_key_and_round_trips(tmp_path: Path) -> None:
    cfg = load_config([], ["mode=free_space", "failsafe.max_age_ms=120", "camera.fourcc=YUYV"])
    text = render_yaml(cfg)
    again = load_config([write(tmp_path, "dump.yaml", text)])
    assert again.replace(files=()) == cfg
    n_keys = sum(1 for line in text.splitlines() if re.match(r"^\s*\w+: \S", line))
    assert n_keys == len(schema_rows())


def test_default_params_file_is_the_rendered_schema() -> None:
    """params/default.yaml is generated: every schema key with its default and doc, nothing drifted or missing."""
    lines = lambda text: [ln for ln in text.splitlines() if not ln.lstrip().startswith("#")]  # noqa: E731
    shipped = lines((PARAMS_DIR / "default.yaml").read_text())
    rendered = lines(render_yaml(load_config([], [])))
    assert shipped == rendered, "regenerate params/default.yaml from config.render_yaml(default_config())"


def _key_lines(path: Path):
    """(dotted key, value text, comment or '') for each line of a params file that sets a key."""
    section = None
    for lineno, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        m = re.match(r"^(\s*)(\w+):\s*(.*)$", line)
        assert m, f"{path.name}:{lineno}: not a key line: {line!r}"
        indent, key, rest = m.groups()
        value, _, comment = rest.partition("  #")
        if not indent and not value.strip():
            section = key
            continue
        yield lineno, (f"{section}.{key}" if indent else key), value.strip(), comment.strip()


@pytest.mark.parametrize("path", DAEMON_PARAM_FILES, ids=lambda p: p.name)
def test_params_files_are_schema_keys_documented_with_unit_and_range(path: Path) -> None:
    rows = list(_key_lines(path))
    assert rows, f"{path.name} sets nothing"
    for lineno, dotted, _value, comment in rows:
        try:
            f = field_of(dotted)
        except KeyError:
            pytest.fail(f"{path.name}:{lineno}: '{dotted}' is not a schema key")
        assert comment, f"{path.name}:{lineno}: '{dotted}' has no '# unit, range: doc' comment"
        unit = f.metadata.get("unit") or "-"
        assert comment.startswith(f"{unit},"), f"{path.name}:{lineno}: comment must start with its unit '{unit},'"
        assert range_text(f) in comment, f"{path.name}:{lineno}: comment lacks the range '{range_text(f)}'"
    load_config([path])  # and the file is valid on its own


def test_standard_files_merge_default_mode_platform() -> None:
    files = standard_param_files("gap", "coral", [Path("extra.yaml")])
    assert [p.name for p in files] == ["default.yaml", "gap.yaml", "coral.yaml", "extra.yaml"]
    for mode in Mode:
        assert load_config(standard_param_files(mode)).mode is mode


def test_cli_shortcuts_come_from_the_schema_and_validate() -> None:
    ap = daemon_cli.build_parser()
    args = ap.parse_args(["--mode", "gap", "--source", "0", "--backend", "dis", "--set", "camera.fps=15",
                          "--mavlink", "udpout:127.0.0.1:1"])
    cfg = daemon_cli.resolve_config(args)
    assert (cfg.mode, cfg.source, cfg.perception.backend, cfg.camera.fps) == (Mode.GAP, "0", "dis", 15.0)
    assert cfg.mavlink.url == "udpout:127.0.0.1:1"
    backend_choices = next(a.choices for a in ap._actions if a.dest == "backend")
    assert list(backend_choices) == list(field_of("perception.backend").metadata["choices"])
    with pytest.raises(SystemExit):
        ap.parse_args(["--backend", "cuda"])
    assert list(next(a.choices for a in ap._actions if a.dest == "mode")) == list(
        field_of("mode").metadata["choices"])
    assert field_of("source") is not None and {f.name for f in dataclasses.fields(TopParams)} == {"mode", "source"}


def test_daemon_main_bad_config_exits_2_with_one_line(capsys, tmp_path: Path) -> None:
    bad = write(tmp_path, "bad.yaml", "failsafe:\n  max_age_ms: 99999\n")
    assert daemon_cli.main(["--params", str(bad)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.yaml: failsafe.max_age_ms: 99999 is out of range; allowed 20-2000 ms" in err[0]
    assert daemon_cli.main(["--set", "camera.nope=1"]) == 2
    assert "unknown key 'camera.nope'" in capsys.readouterr().err


def test_list_params_prints_every_key(capsys) -> None:
    assert daemon_cli.main(["--list-params"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == len(schema_rows())
    assert "failsafe.max_age_ms = 200.0  [ms; 20-2000]" in out
    assert yaml.safe_load(render_yaml())["failsafe"]["max_age_ms"] == 200.0
