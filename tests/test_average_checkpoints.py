"""efn-pilot average: the uniform mean of checkpoints' weights, its provenance, and clear refusals."""
from __future__ import annotations

from pathlib import Path

import pytest

torch = pytest.importorskip("torch")

from efn_pilot import cli  # noqa: E402
from efn_pilot.model.average import average_checkpoints  # noqa: E402
from efn_pilot.model.network import EdgeFlowNet, NetworkSpec  # noqa: E402
from efn_pilot.model.train import load_network, save_checkpoint  # noqa: E402
from efn_pilot.types import ModelError  # noqa: E402


def _ckpt(tmp_path: Path, name: str, seed: int, step: int, width: int = 8) -> tuple[Path, EdgeFlowNet]:
    torch.manual_seed(seed)
    net = EdgeFlowNet(NetworkSpec(width=width))
    path = tmp_path / name
    save_checkpoint(path, net, None, step=step, samples=8 * step, half=True)
    return path, net


def test_average_is_the_mean_of_the_weights_and_records_its_members(tmp_path: Path) -> None:
    a, net_a = _ckpt(tmp_path, "a.pt", 1, 300)
    b, net_b = _ckpt(tmp_path, "b.pt", 2, 100)
    c, net_c = _ckpt(tmp_path, "c.pt", 3, 200)
    blob = average_checkpoints([a, b, c])
    assert blob["step"] == 300 and blob["samples"] == 2400  # the latest member's
    assert [m["step"] for m in blob["average_of"]] == [100, 200, 300]  # oldest first
    sa, sb, sc = (n.state_dict() for n in (net_a, net_b, net_c))
    w = "enc2.weight"
    expect = (sa[w].half().float() + sb[w].half().float() + sc[w].half().float()) / 3
    assert not torch.allclose(sa[w], sb[w])  # the members differ, so the mean is a real check
    assert torch.allclose(blob["model"][w].float(), expect, atol=1e-3)
    assert blob["model"][w].dtype == torch.float16
    out = tmp_path / "avg.pt"
    assert cli.main(["average", str(out), str(a), str(b), str(c)]) == 0
    net, saved = load_network(out)
    assert saved["step"] == 300 and len(saved["average_of"]) == 3
    assert torch.allclose(net.state_dict()[w], expect, atol=1e-3)


def test_average_refuses_one_checkpoint_a_missing_file_and_mixed_layouts(tmp_path: Path, capsys) -> None:
    a, _ = _ckpt(tmp_path, "a.pt", 1, 100)
    wide, _ = _ckpt(tmp_path, "wide.pt", 2, 200, width=16)
    with pytest.raises(ModelError, match="at least 2 checkpoints"):
        average_checkpoints([a])
    with pytest.raises(ModelError, match="nope.pt: checkpoint not found"):
        average_checkpoints([a, tmp_path / "nope.pt"])
    with pytest.raises(ModelError, match="wide.pt: network spec differs"):
        average_checkpoints([a, wide])
    assert cli.main(["average", str(tmp_path / "o.pt"), str(a), str(wide)]) != 0
    assert "network spec differs" in capsys.readouterr().err
    assert not (tmp_path / "o.pt").exists()


def test_damaged_or_foreign_checkpoints_are_one_line_naming_the_file(tmp_path: Path, capsys) -> None:
    a, _ = _ckpt(tmp_path, "a.pt", 1, 100)
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(a.read_bytes()[:2000])  # an interrupted copy
    foreign = tmp_path / "foreign.pt"
    torch.save({"state_dict": {}}, foreign)
    misfit = tmp_path / "misfit.pt"
    blob = torch.load(a, weights_only=False)
    blob["model"]["enc2.weight"] = blob["model"]["enc2.weight"][:, :3]
    torch.save(blob, misfit)
    with pytest.raises(ModelError, match="truncated.pt: not a readable checkpoint"):
        average_checkpoints([a, truncated])
    with pytest.raises(ModelError, match="foreign.pt: not an efn-pilot checkpoint"):
        load_network(foreign)
    with pytest.raises(ModelError, match="misfit.pt: weights do not fit"):
        load_network(misfit)
    assert cli.main(["export", "--checkpoint", str(truncated), "--out-dir", str(tmp_path / "exp")]) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "truncated.pt" in err and "\n" not in err


def test_an_uncreatable_out_folder_is_one_line_before_the_members_are_read(tmp_path: Path, capsys) -> None:
    a, _ = _ckpt(tmp_path, "a.pt", 1, 100)
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    out = blocker / "avg.pt"
    assert cli.main(["average", str(out), str(a), str(tmp_path / "nope.pt")]) == cli.EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: OUT {out}: cannot create its folder") and "\n" not in err


def test_a_failed_write_keeps_the_old_out_and_leaves_no_partial_file(tmp_path: Path, capsys, monkeypatch) -> None:
    from efn_pilot.model import average

    a, _ = _ckpt(tmp_path, "a.pt", 1, 100)
    b, _ = _ckpt(tmp_path, "b.pt", 2, 200)
    out = tmp_path / "out" / "avg.pt"
    out.parent.mkdir()
    out.write_bytes(b"the previous average")
    real_save = torch.save

    def full_disk(obj, path, *args, **kwargs):
        Path(path).write_bytes(b"PK half a zip")
        raise RuntimeError("[enforce fail at inline_container.cc:595] . PytorchStreamWriter failed writing file "
                           "data/3: file write failed\nmore lines")

    monkeypatch.setattr(average.torch, "save", full_disk)
    assert cli.main(["average", str(out), str(a), str(b)]) == cli.EXIT_ERROR
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"error: OUT {out}: cannot write (") and "file write failed" in err and "\n" not in err
    assert out.read_bytes() == b"the previous average"
    assert sorted(p.name for p in out.parent.iterdir()) == ["avg.pt"]  # no temporary file left beside it
    monkeypatch.setattr(average.torch, "save", real_save)
    assert cli.main(["average", str(out), str(a), str(b)]) == 0
    assert load_network(out)[1]["step"] == 200
