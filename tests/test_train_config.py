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


SHIPPED = Path(__file__).resolve().parents[1] / "params" / "train.yaml"
STAGE = {"until_samples": 1000, "height": 64, "width": 80, "max_fg_shift_px": 5.0, "max_bg_shift_px": 2.0}


@pytest.fixture
def no_training(monkeypatch) -> list:
    """tr.train replaced by a recorder: these tests must never start a real run."""
    calls: list = []
    monkeypatch.setattr(tr, "train", lambda *a, **k: calls.append((a, k)) or {})
    return calls


@pytest.mark.parametrize("key, value, allowed", [
    ("seed", "-1", "[0, 4294967295]"),
    ("batch_size", "0", "[1, 64] samples per step"),
    ("batch_size", "65", "[1, 64]"),
    ("lr", "0.5", "[1e-06, 0.001]"),
    ("lr", "fast", "[1e-06, 0.001]"),
    ("lr_warmup_steps", "-5", "[0, 10000] steps"),
    ("lr_anneal_from_samples", "-1", "[0, 1000000000000] samples"),
    ("lr_final", "0.01", "[0, 0.001]"),
    ("lr_final", "2e-5", "is above lr 1e-05"),
    ("weight_decay", "0.5", "[0, 0.1]"),
    ("grad_clip", "0", "[0.1, 1000]"),
    ("total_samples", "0", "[1, 1000000000000] samples"),
    ("threads", "0", "[1, 64]"),
    ("workers", "9", "[0, 8]"),
    ("log_every", "0", "[1, 1000000000] steps"),
    ("eval_every", "2.5", "[1, 1000000000] steps"),
    ("checkpoint_every", "-1", "[1, 1000000000] steps"),
    ("width", "2", "[4, 256] channels"),
    ("flow_scale", "0", "[0.1, 100] px"),
    ("threads", "true", "[1, 64]"),
    ("dev_datasets", "[1, 2]", "list of dataset names"),
    ("stages", "5", "not a list of stages"),
])
def test_a_bad_value_is_one_line_naming_the_key_and_range(key, value, allowed, capsys, no_training) -> None:
    assert tr.main(["--config", str(SHIPPED), "--set", f"{key}={value}"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: {key}: ") and allowed in err and "\n" not in err, err
    assert not no_training


@pytest.mark.parametrize("stage, match", [
    ({**STAGE, "until_samples": 0}, r"stages\[0\].until_samples: 0 is not a whole number in \[1, "),
    ({**STAGE, "max_fg_shift_px": -1.0}, r"stages\[0\].max_fg_shift_px: -1.0 is not in \[0, 500\] px"),
    ({**STAGE, "max_bg_shift_px": "far"}, r"stages\[0\].max_bg_shift_px: 'far' is not in \[0, 500\] px"),
])
def test_a_bad_stage_value_names_the_stage_key(stage, match) -> None:
    with pytest.raises(ValueError, match=match):
        tr.TrainConfig(stages=[stage])


def test_stages_must_run_in_order_of_until_samples() -> None:
    with pytest.raises(ValueError, match=r"stages\[1\].until_samples: 500 must be above stages\[0\]'s 1000"):
        tr.TrainConfig(stages=[STAGE, {**STAGE, "until_samples": 500}])


def test_numbers_that_yaml_reads_as_text_are_converted(tmp_path: Path) -> None:
    path = tmp_path / "train.yaml"
    path.write_text("lr: 1e-4\ntotal_samples: 3e6\nseed: 7\nstages:\n"
                    "  - {until_samples: 2e5, height: 64, width: 80, max_fg_shift_px: 5, max_bg_shift_px: 2e0}\n")
    cfg = tr.load_train_config(path)
    assert cfg.lr == 1e-4 and isinstance(cfg.lr, float)
    assert cfg.total_samples == 3_000_000 and isinstance(cfg.total_samples, int)
    st = cfg.stage_list()[0]
    assert st.until_samples == 200_000 and isinstance(st.until_samples, int) and st.max_bg_shift_px == 2.0


def test_the_shipped_config_passes_every_check() -> None:
    cfg = tr.load_train_config(SHIPPED)
    assert cfg.batch_size == 8 and 1e-6 <= cfg.lr <= 1e-3 and len(cfg.stage_list()) >= 2


@pytest.mark.parametrize("argv, message", [
    (["--set", "stages=[{"], "error: --set stages=[{: the value is not valid YAML ("),
    (["--max-minutes", "0"], "error: --max-minutes 0.0: must be a finite number > 0"),
    (["--max-minutes", "-3"], "error: --max-minutes -3.0: must be a finite number > 0"),
    (["--max-minutes", "inf"], "error: --max-minutes inf: must be a finite number > 0"),
    (["--max-minutes", "nan"], "error: --max-minutes nan: must be a finite number > 0"),
])
def test_bad_set_yaml_and_max_minutes_are_one_line(argv, message, capsys, no_training) -> None:
    assert tr.main(["--config", str(SHIPPED), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(message) and "\n" not in err, err
    assert not no_training


def test_the_learning_rate_warms_up_holds_then_anneals_on_a_cosine_to_lr_final() -> None:
    cfg = tr.TrainConfig(lr=1e-4, lr_warmup_steps=10, lr_anneal_from_samples=1000, lr_final=1e-6,
                         total_samples=2000)
    assert tr.learning_rate(cfg, 0, 0) == pytest.approx(1e-5)       # first step of the warm-up
    assert tr.learning_rate(cfg, 50, 400) == pytest.approx(1e-4)    # warmed up, before the anneal
    assert tr.learning_rate(cfg, 200, 1000) == pytest.approx(1e-4)  # the anneal starts at lr
    assert tr.learning_rate(cfg, 250, 1500) == pytest.approx(0.5 * (1e-4 + 1e-6))  # half-way: the mean
    assert tr.learning_rate(cfg, 300, 2000) == pytest.approx(1e-6)  # ends at lr_final
    assert tr.learning_rate(cfg, 301, 2100) == pytest.approx(1e-6)  # and stays there past total_samples
    rates = [tr.learning_rate(cfg, 100, s) for s in range(1000, 2001, 50)]
    assert all(a > b for a, b in zip(rates, rates[1:]))


def test_without_an_anneal_the_learning_rate_stays_constant_after_the_warm_up() -> None:
    cfg = tr.TrainConfig(lr=1e-4, lr_warmup_steps=0, total_samples=2000)
    assert {tr.learning_rate(cfg, s // 8, s) for s in (0, 999, 1999, 5000)} == {1e-4}


RANGED_KEYS = {"seed": int, "batch_size": int, "lr": float, "lr_warmup_steps": int,
               "lr_anneal_from_samples": int, "lr_final": float, "weight_decay": float,
               "grad_clip": float, "total_samples": int, "threads": int, "workers": int, "log_every": int,
               "eval_every": int, "checkpoint_every": int, "width": int, "flow_scale": float,
               "wide_fraction": float}


def _comment_range(key: str) -> tuple[float, float]:
    """(lo, hi) of the 'lo-hi' written in the comment of `key:` in params/train.yaml."""
    line = next(x for x in SHIPPED.read_text().splitlines() if x.startswith(f"{key}:"))
    number = r"(\d+(?:\.\d+)?(?:e[+-]?\d+)?)"
    found = re.search(number + r"\s*-\s*" + number, line.split("#", 1)[1])
    assert found, f"params/train.yaml: the comment of {key} has no lo-hi range"
    return float(found.group(1)), float(found.group(2))


@pytest.mark.parametrize("key", sorted(RANGED_KEYS))
def test_the_range_in_the_shipped_comment_is_the_one_checked(key: str) -> None:
    lo, hi = _comment_range(key)
    kind = RANGED_KEYS[key]
    for ok in (lo, hi):
        assert getattr(tr.TrainConfig(**{key: kind(ok)}), key) == kind(ok)
    below, above = (lo - 1, hi + 1) if kind is int else (lo / 2 if lo else -0.01, hi * 2)
    for bad in (below, above):
        with pytest.raises(ValueError, match=f"^{key}: "):
            tr.TrainConfig(**{key: kind(bad)})


def test_the_shipped_stages_line_documents_the_stage_ranges() -> None:
    line = next(x for x in SHIPPED.read_text().splitlines() if x.startswith("stages:"))
    assert "1-1e12" in line and "0-500 px" in line and "multiples of 16" in line
    with pytest.raises(ValueError, match=r"stages\[0\].max_fg_shift_px: 501.0 is not in \[0, 500\] px"):
        tr.TrainConfig(stages=[{**STAGE, "max_fg_shift_px": 501.0}])
    assert tr.TrainConfig(stages=[{**STAGE, "until_samples": 10**12}]).stage_list()[0].until_samples == 10**12


def test_an_uncreatable_run_dir_is_one_line_before_training(tmp_path: Path, capsys) -> None:
    from efn_pilot import cli

    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    rc = cli.main(["train", "--config", str(Path(__file__).parents[1] / "params" / "train.yaml"),
                   "--set", f"run_dir={blocker / 'run'}", "--max-minutes", "1"])
    assert rc == 2
    assert capsys.readouterr().err.strip().splitlines()[-1].startswith(f"error: run_dir {blocker / 'run'}: cannot create")
