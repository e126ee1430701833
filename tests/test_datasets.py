"""Dataset loaders: every format and layout written as a tiny fake tree, read back exactly."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.flow import write_flo
from efn_pilot.model.datasets import (DatasetError, detect_datasets, flying_chairs2, flying_things3d, kitti2012,
                                      kitti2015, pairs_csv, read_kitti_flow, read_pfm, sintel, write_kitti_flow,
                                      write_pfm)
from efn_pilot.types import EfnError

H, W = 12, 20


def _pair(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    a = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    b = rng.integers(0, 256, (H, W, 3), dtype=np.uint8)
    flow = rng.uniform(-30, 30, (H, W, 2)).astype(np.float32)
    return a, b, flow


def _img(path: Path, img: np.ndarray) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    assert cv2.imwrite(str(path), img)


def test_pfm_reads_bottom_up_rows_and_both_endiannesses(tmp_path: Path) -> None:
    top_first = np.arange(2 * 3 * 3, dtype=np.float32).reshape(2, 3, 3)
    for scale, dtype in (("-1.0", "<f4"), ("1.0", ">f4")):
        p = tmp_path / f"x{scale}.pfm"
        p.write_bytes(f"PF\n3 2\n{scale}\n".encode() + top_first[::-1].astype(dtype).tobytes())
        np.testing.assert_array_equal(read_pfm(p), top_first)
    grey = np.array([[1.5, -2.0], [3.0, 4.0]], np.float32)
    write_pfm(tmp_path / "g.pfm", grey)
    np.testing.assert_array_equal(read_pfm(tmp_path / "g.pfm")[..., 0], grey)


def test_pfm_errors_name_the_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pfm"
    bad.write_bytes(b"P6\n1 1\n255\n")
    with pytest.raises(DatasetError, match="bad.pfm.*not a PFM"):
        read_pfm(bad)
    short = tmp_path / "short.pfm"
    short.write_bytes(b"PF\n4 4\n-1.0\n" + b"\0" * 10)
    with pytest.raises(DatasetError, match="truncated"):
        read_pfm(short)


def test_kitti_png_decodes_known_raw_values(tmp_path: Path) -> None:
    raw = np.zeros((2, 2, 3), np.uint16)  # cv2 order: B = valid, G = v, R = u
    raw[0, 0] = (1, 2**15 - 64, 2**15 + 96)  # u = +1.5, v = -1.0, valid
    raw[1, 1] = (0, 2**15, 2**15)  # invalid
    cv2.imwrite(str(tmp_path / "k.png"), raw)
    flow, valid = read_kitti_flow(tmp_path / "k.png")
    np.testing.assert_allclose(flow[0, 0], (1.5, -1.0))
    assert valid.tolist() == [[True, False], [False, False]]
    f = np.round(np.random.default_rng(0).uniform(-100, 100, (H, W, 2)) * 64) / 64
    v = np.random.default_rng(1).random((H, W)) > 0.3
    write_kitti_flow(tmp_path / "rt.png", f, v)
    f2, v2 = read_kitti_flow(tmp_path / "rt.png")
    np.testing.assert_array_equal(f2, f.astype(np.float32))
    np.testing.assert_array_equal(v2, v)
    cv2.imwrite(str(tmp_path / "u8.png"), np.zeros((2, 2, 3), np.uint8))
    with pytest.raises(DatasetError, match="16-bit"):
        read_kitti_flow(tmp_path / "u8.png")


def _check(ds, expected: dict[str, tuple]) -> None:
    assert sorted(s.id for s in ds.samples) == sorted(expected)
    for s in ds.samples:
        got = s.load()
        a, b, flow, valid = expected[s.id]
        np.testing.assert_array_equal(got.img1, a)
        np.testing.assert_array_equal(got.img2, b)
        np.testing.assert_array_equal(got.flow, flow)
        np.testing.assert_array_equal(got.valid, valid)


def test_flying_chairs2(tmp_path: Path) -> None:
    exp = {}
    for i in range(2):
        a, b, f = _pair(i)
        _img(tmp_path / "val" / f"{i:07d}-img_0.png", a)
        _img(tmp_path / "val" / f"{i:07d}-img_1.png", b)
        write_flo(tmp_path / "val" / f"{i:07d}-flow_01.flo", f)
        exp[f"{i:07d}"] = (a, b, f, np.ones((H, W), bool))
    _check(flying_chairs2(tmp_path, "val"), exp)
    with pytest.raises(DatasetError, match="train"):
        flying_chairs2(tmp_path, "train")


def _sintel_tree(root: Path) -> dict:
    exp = {}
    imgs = {i: _pair(10 + i)[0] for i in (1, 2, 3)}
    for dstype in ("clean", "final"):
        for i, im in imgs.items():
            _img(root / "training" / dstype / "alley_1" / f"frame_{i:04d}.png", im)
    (root / "training" / "flow" / "alley_1").mkdir(parents=True)
    for i in (1, 2):
        f = _pair(20 + i)[2]
        f[0, 0] = np.nan  # unknown flow -> invalid
        write_flo(root / "training" / "flow" / "alley_1" / f"frame_{i:04d}.flo", f)
        valid = np.ones((H, W), bool)
        valid[0, 0] = False
        exp[f"alley_1/{i:04d}"] = (imgs[i], imgs[i + 1], f, valid)
    return exp


def test_sintel_pairs_frame_i_with_i_plus_1(tmp_path: Path) -> None:
    exp = _sintel_tree(tmp_path)
    ds = sintel(tmp_path, "final")
    assert ds.name == "Sintel-final" and len(ds) == 2
    for s in ds.samples:
        got = s.load()
        a, b, f, valid = exp[s.id]
        np.testing.assert_array_equal(got.img1, a)
        np.testing.assert_array_equal(got.img2, b)
        np.testing.assert_array_equal(got.valid, valid)
        np.testing.assert_array_equal(got.flow[valid], f[valid])


def test_flying_things3d_into_future_pfm(tmp_path: Path) -> None:
    seq = tmp_path / "frames_cleanpass" / "TEST" / "A" / "0000" / "left"
    fdir = tmp_path / "optical_flow" / "TEST" / "A" / "0000" / "into_future" / "left"
    fdir.mkdir(parents=True)
    imgs = {i: _pair(30 + i)[0] for i in (6, 7)}
    for i, im in imgs.items():
        _img(seq / f"{i:04d}.png", im)
    exp = {}
    for i in (6, 7):  # frame 7 has flow but no frame 8: not a sample
        f = _pair(40 + i)[2]
        write_pfm(fdir / f"OpticalFlowIntoFuture_{i:04d}_L.pfm", np.dstack([f, np.zeros((H, W), np.float32)]))
        if i == 6:
            exp["A/0000/0006"] = (imgs[6], imgs[7], f, np.ones((H, W), bool))
    _check(flying_things3d(tmp_path), exp)


@pytest.mark.parametrize("year,image_dir", [(2012, "colored_0"), (2015, "image_2")])
def test_kitti_layouts(tmp_path: Path, year: int, image_dir: str) -> None:
    a, b, f = _pair(year)
    f = np.round(f * 64) / 64
    valid = np.random.default_rng(year).random((H, W)) > 0.5
    _img(tmp_path / "training" / image_dir / "000003_10.png", a)
    _img(tmp_path / "training" / image_dir / "000003_11.png", b)
    (tmp_path / "training" / "flow_occ").mkdir(parents=True)
    write_kitti_flow(tmp_path / "training" / "flow_occ" / "000003_10.png", f, valid)
    ds = (kitti2012 if year == 2012 else kitti2015)(tmp_path)
    assert ds.name == f"KITTI-{year}"
    _check(ds, {"000003": (a, b, f.astype(np.float32), valid)})


def test_pairs_csv_groups_by_dataset_and_resolves_relative_paths(tmp_path: Path) -> None:
    rows, exp = ["id,img1,img2,flow,flow_format,dataset"], {}
    for i, name in enumerate(["Chairs", "Chairs", "Yos"]):
        a, b, f = _pair(50 + i)
        _img(tmp_path / "d" / f"{i}a.ppm", a)
        _img(tmp_path / "d" / f"{i}b.ppm", b)
        write_flo(tmp_path / "d" / f"{i}.flo", f)
        rows.append(f"p{i},d/{i}a.ppm,d/{i}b.ppm,d/{i}.flo,flo,{name}")
        exp[f"p{i}"] = (a, b, f, np.ones((H, W), bool))
    (tmp_path / "pairs.csv").write_text("\n".join(rows) + "\n")
    sets = pairs_csv(tmp_path / "pairs.csv")
    assert [(d.name, len(d)) for d in sets] == [("Chairs", 2), ("Yos", 1)]
    for d in sets:
        _check(d, {s.id: exp[s.id] for s in d.samples})
    assert [d.name for d in detect_datasets(tmp_path)] == ["Chairs", "Yos"]


def test_detect_finds_every_dataset_under_a_parent_folder(tmp_path: Path) -> None:
    _sintel_tree(tmp_path / "Sintel")
    a, b, f = _pair(3)
    _img(tmp_path / "KITTI" / "training" / "image_2" / "000000_10.png", a)
    _img(tmp_path / "KITTI" / "training" / "image_2" / "000000_11.png", b)
    (tmp_path / "KITTI" / "training" / "flow_occ").mkdir(parents=True)
    write_kitti_flow(tmp_path / "KITTI" / "training" / "flow_occ" / "000000_10.png", f, np.ones((H, W), bool))
    names = sorted(d.name for d in detect_datasets(tmp_path))
    assert names == ["KITTI-2015", "Sintel-clean", "Sintel-final"]


def test_unknown_layout_and_size_mismatch_are_typed_errors(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    with pytest.raises(EfnError, match="no known flow dataset layout"):
        detect_datasets(tmp_path / "empty")
    with pytest.raises(DatasetError, match="no such file"):
        detect_datasets(tmp_path / "missing")
    a, b, _ = _pair(0)
    _img(tmp_path / "val" / "0000000-img_0.png", a)
    _img(tmp_path / "val" / "0000000-img_1.png", b)
    write_flo(tmp_path / "val" / "0000000-flow_01.flo", np.zeros((H + 1, W, 2), np.float32))
    with pytest.raises(DatasetError, match="flow_01.flo: flow"):
        flying_chairs2(tmp_path)[0]


@pytest.mark.parametrize("body, message", [
    (b"p0,a.png,b.png,f.flo,flo,D\np1,a.png\n", "pairs.csv line 3: no img2, flow, dataset (short row?)"),
    (b"p0,a.png,b.png,f.flo,flo,D\np1,a\x00.png,b.png,f.flo,flo,D\n", "pairs.csv line 3: NUL byte"),
    (b"p0,a.png,b.png,f.flo,flo,D\np1,caf\xe9.png,b.png,f.flo,flo,D\n", "pairs.csv line 3: not UTF-8 text (byte 0xe9)"),
    (b'p0,a.png,b.png,f.flo,flo,D\np1,"' + b"x" * 200_000 + b"\n", "pairs.csv after line 2: not valid csv ("),
], ids=["short-row", "nul", "not-utf8", "csv-error"])
def test_a_malformed_pairs_csv_is_one_line_naming_the_file_and_line(tmp_path: Path, capsys, body, message) -> None:
    from efn_pilot import cli

    path = tmp_path / "pairs.csv"
    path.write_bytes(b"id,img1,img2,flow,flow_format,dataset\n" + body)
    with pytest.raises(DatasetError, match="^" + str(tmp_path).replace(".", r"\.") + "/"):
        pairs_csv(path)
    assert cli.main(["eval", "--data", str(path), "--models-dir", str(tmp_path / "none")]) == cli.EXIT_ERROR
    err = capsys.readouterr().err.strip().splitlines()[-1]  # after the skip lines of the absent models
    assert err == f"error: {tmp_path}/{message}" or err.startswith(f"error: {tmp_path}/{message}"), err


def test_a_pairs_csv_written_by_a_spreadsheet_keeps_its_first_column(tmp_path: Path) -> None:
    path = tmp_path / "pairs.csv"
    path.write_bytes(b"\xef\xbb\xbfid,img1,img2,flow,flow_format,dataset\r\np0,a.png,b.png,f.flo,flo,D\r\n")
    (d,) = pairs_csv(path)
    assert d.samples[0].id == "p0" and d.samples[0].img1 == tmp_path / "a.png"
