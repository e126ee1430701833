"""`efn-pilot train --config F`: a file that is missing, not YAML or not a mapping is one line naming it, exit 2."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

pytest.importorskip("torch")

from efn_pilot.model import train as tr  # noqa: E402


@pytest.mark.parametrize("text, match", [
    (None, "cannot read the train config"),
    ("lr: [1,\n", "not valid YAML"),
    ("- 1\n- 2\n", "must be a mapping"),
    ("lr: 1.0e-5\nlearning_rate: 3\n", "unknown key.*learning_rate"),
])
def test_bad_train_config_is_one_line_naming_the_file(tmp_path: Path, capsys, text, match) -> None:
    path = tmp_path / "train.yaml"
    if text is not None:
        path.write_text(text)
    assert tr.main(["--config", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and str(path) in err
    assert re.search(match, err)
