"""Training's dev evaluation: a dev pair that cannot be scored is skipped with one warning, never the end of the run."""
from __future__ import annotations

import io
from pathlib import Path

import cv2
import numpy as np
import pytest

torch = pytest.importorskip("torch")

from efn_pilot.flow import write_flo  # noqa: E402
from efn_pilot.model import train as tr  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402

HEADER = "id,img1,img2,flow,flow_format,dataset\n"


def _pair(root: Path, name: str, hw: tuple[int, int] = (32, 48)) -> str:
    """Write one good pair (two random images and a zero .flo); returns its csv row."""
    rng = np.random.default_rng(len(name))
    for k in ("a", "b"):
        cv2.imwrite(str(root / f"{name}-{k}.png"), rng.integers(0, 256, (*hw, 3), dtype=np.uint8))
    write_flo(root / f"{name}.flo", np.zeros((*hw, 2), np.float32))
    return f"{name},{name}-a.png,{name}-b.png,{name}.flo,flo,D\n"


@pytest.fixture
def net() -> EdgeFlowNet:
    torch.manual_seed(0)
    return EdgeFlowNet(NetworkSpec(width=8))


def test_bad_pairs_are_skipped_with_one_warning_each(tmp_path: Path, net: EdgeFlowNet, capsys) -> None:
    rows = _pair(tmp_path, "good")
    rows += "noimg,missing-a.png,good-b.png,good.flo,flo,D\n"
    (tmp_path / "bad.flo").write_bytes(b"not a flo file")
    rows += "badflo,good-a.png,good-b.png,bad.flo,flo,D\n"
    rows += "short,good-a.png\n"  # DictReader fills the missing fields with None
    _pair(tmp_path, "small", (16, 16))
    rows += "sizes,good-a.png,good-b.png,small.flo,flo,D\n"
    csv_path = tmp_path / "pairs.csv"
    csv_path.write_text(HEADER + rows)
    skipped: list[str] = []
    out = tr.dev_epe_per_pair(net, str(csv_path), ["D"], skipped=skipped)
    assert [p[0] for p in out] == ["good"] and np.isfinite(out[0][2])
    assert [s.split(" ")[2] for s in skipped] == ["noimg", "badflo", "short", "sizes"]
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4 and all(e.startswith("warning: dev pair ") and " skipped: " in e for e in err)
    assert "missing-a.png" in err[0] and "bad.flo" in err[1] and "line 5" in err[2] and "sizes differ" in err[3]
    assert tr.dev_epe(net, str(csv_path), ["D"]) == {"D": pytest.approx(out[0][2])}
    assert len(capsys.readouterr().err.strip().splitlines()) == 4  # the same 4 lines at the next eval
    assert net.training  # left in training mode, as the loop needs it


@pytest.mark.parametrize("tail, why", [
    (b'x,"' + b"y" * 200_000 + b"\n", "after line 2: not valid csv (field larger than field limit"),
    (b"caf\xe9,a,b,c,flo,D\n", "line 3: not UTF-8 text (byte 0xe9)"),
    (b"x,\x00,y\n", "line 3: NUL byte"),
], ids=["csv-error", "not-utf8", "nul"])
def test_an_unreadable_csv_is_one_warning_and_no_pairs(tmp_path: Path, net, capsys, tail, why) -> None:
    csv_path = tmp_path / "pairs.csv"
    csv_path.write_bytes((HEADER + _pair(tmp_path, "good")).encode() + tail)
    skipped: list[str] = []
    assert tr.dev_epe_per_pair(net, str(csv_path), ["D"], skipped=skipped) == []
    assert skipped == [f"dev csv {csv_path}"]
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"warning: dev csv {csv_path} skipped: {csv_path} {why}") and "\n" not in err


def test_an_eval_with_a_skipped_pair_leaves_the_best_alone(tmp_path: Path, net, capsys) -> None:
    data = tmp_path / "dev"
    data.mkdir()
    csv_path = data / "pairs.csv"
    csv_path.write_text(HEADER + _pair(data, "good") + "noimg,missing-a.png,good-b.png,good.flo,flo,D\n")
    run = tmp_path / "run"
    run.mkdir()
    cfg = tr.TrainConfig(dev_pairs=str(csv_path), dev_datasets=["D"], width=8)
    log = io.StringIO()
    dev = tr.evaluate_step(run, net, cfg, 500, 4000, "cpu", log)
    assert set(dev) == {"D"} and not (run / tr.BEST_NAME).exists()
    assert '"dev_skipped": ["dev pair noimg' in log.getvalue()
    assert "not updated: 1 dev pair(s) could not be scored" in capsys.readouterr().out
    csv_path.write_text(HEADER + _pair(data, "good"))
    tr.evaluate_step(run, net, cfg, 1000, 8000, "cpu", log)
    assert (run / tr.BEST_NAME).exists()
