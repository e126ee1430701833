"""The held-out stereo set: rectified pairs + disparity -> flow (-d, 0), built from pinned packages, read by eval."""
from __future__ import annotations

import hashlib
import io
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.evaluate import EvalConfig, evaluate
from efn_pilot.evaluate import main as eval_main
from efn_pilot.model import photo_bank
from efn_pilot.model.datasets import detect_datasets, read_kitti_flow
from efn_pilot.model.heldout_stereo import (DATASET, PAIRS, RAW_SOURCES, build_heldout_set, read_disparity,
                                            stereo_to_flow)
from efn_pilot.model.photo_bank import OPENCV_DOC, SCIKIT_IMAGE, PhotoBankError, PhotoSource
from fake_packages import write_deb, write_wheel


def _texture(h: int, w: int, seed: int = 0) -> np.ndarray:
    """A smooth random texture (BGR uint8) that DIS can match."""
    rng = np.random.default_rng(seed)
    small = rng.integers(0, 256, (h // 4 + 2, w // 4 + 2, 3)).astype(np.uint8)
    return cv2.GaussianBlur(cv2.resize(small, (w + 8, h + 8), interpolation=cv2.INTER_CUBIC), (0, 0), 1.0)


def _stereo(h: int, w: int, d: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A rectified pair of a fronto-parallel plane at disparity d px: right(x) = left(x + d)."""
    tex = _texture(h, w + 32, seed)
    xs, ys = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    left = cv2.remap(tex, xs + 16, ys, cv2.INTER_LINEAR)
    right = cv2.remap(tex, xs + 16 + d, ys, cv2.INTER_LINEAR)
    return left, right


def test_flow_is_minus_disparity_and_warps_right_onto_left():
    left, right = _stereo(64, 96, 6.0)
    disp = np.full((64, 96), 6.0, np.float32)
    disp[:5, :7] = np.nan
    img1, img2, flow, valid = stereo_to_flow(left, right, disp)
    assert img1.shape == left.shape and np.array_equal(img2, right)
    assert not valid[:5, :7].any() and valid[5:, 7:].all()
    assert np.allclose(flow[..., 0][valid], -6.0) and np.all(flow[..., 1] == 0)
    # the convention the eval scores: frame1(x) = frame2(x + flow(x))
    xs, ys = np.meshgrid(np.arange(96, dtype=np.float32), np.arange(64, dtype=np.float32))
    warped = cv2.remap(right.astype(np.float32), xs + flow[..., 0], ys + flow[..., 1], cv2.INTER_LINEAR)
    inner = valid.copy()
    inner[:, :8] = False
    err = np.abs(warped - left.astype(np.float32)).mean(-1)[inner]
    wrong = cv2.remap(right.astype(np.float32), xs - flow[..., 0], ys, cv2.INTER_LINEAR)
    assert err.mean() < 2.0 < np.abs(wrong - left.astype(np.float32)).mean(-1)[inner].mean()


def test_shrink_averages_blocks_scales_motion_and_drops_depth_edges():
    left, right = _stereo(66, 100, 8.0)  # 66x100 -> 33x50 with shrink 2, 16x25 with 4 (remainder cropped)
    disp = np.full((66, 100), 8.0, np.float32)
    disp[:, 50:] = 20.0  # a depth edge between columns 49 and 50: block 12 (cols 48-51) of shrink 4 mixes both
    disp[0, 0] = np.nan
    img1, img2, flow, valid = stereo_to_flow(left, right, disp, shrink=4)
    assert img1.shape == (16, 25, 3) and flow.shape == (16, 25, 2) and valid.shape == (16, 25)
    assert not valid[0, 0] and not valid[:, 12].any()
    assert np.allclose(flow[1:, :12, 0], -2.0) and np.allclose(flow[:, 13:, 0], -5.0)
    assert np.isclose(img1[5, 5].astype(float), left[20:24, 20:24].reshape(-1, 3).mean(0), atol=1).all()
    _, _, f2, v2 = stereo_to_flow(left, right, disp, shrink=2)
    assert f2.shape[:2] == (33, 50) and v2[1:, :].all()  # the edge falls between blocks 24 and 25: nothing dropped


def test_size_mismatch_and_bad_shrink_are_errors():
    left, right = _stereo(32, 48, 2.0)
    with pytest.raises(PhotoBankError, match="sizes differ"):
        stereo_to_flow(left, right[:, :40], np.zeros((32, 48), np.float32))
    with pytest.raises(PhotoBankError, match="shrink 0"):
        stereo_to_flow(left, right, np.zeros((32, 48), np.float32), shrink=0)


def test_read_disparity_npz_inf_and_png_zero_are_unknown(tmp_path: Path):
    d = np.array([[1.5, np.inf], [3.0, 4.0]], np.float32)
    np.savez(tmp_path / "d.npz", d)
    got = read_disparity(tmp_path / "d.npz")
    assert np.isnan(got[0, 1]) and got[0, 0] == 1.5 and got[1, 1] == 4.0
    cv2.imwrite(str(tmp_path / "d.png"), np.array([[0, 7], [9, 211]], np.uint8))
    got = read_disparity(tmp_path / "d.png")
    assert np.isnan(got[0, 0]) and got[1, 1] == 211.0
    cv2.imwrite(str(tmp_path / "rgb.png"), np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(PhotoBankError, match="single-channel"):
        read_disparity(tmp_path / "rgb.png")


def _fake_sources(tmp: Path) -> tuple[tuple[PhotoSource, ...], dict]:
    """The six raw files made up (a motorcycle and an aloe plane pair of known disparity), in fake packages."""
    ml, mr = _stereo(120, 160, 7.0, seed=1)
    md = np.full((120, 160), 7.0, np.float32)
    md[:10, :10] = np.inf
    al, ar = _stereo(128, 192, 12.0, seed=2)
    ad = np.full((128, 192), 12, np.uint8)
    buf = io.BytesIO()
    np.savez(buf, md)
    data = {"motorcycle_left.png": cv2.imencode(".png", ml)[1].tobytes(),
            "motorcycle_right.png": cv2.imencode(".png", mr)[1].tobytes(),
            "motorcycle_disp.npz": buf.getvalue(),
            "aloeL.jpg": cv2.imencode(".jpg", al, [cv2.IMWRITE_JPEG_QUALITY, 98])[1].tobytes(),
            "aloeR.jpg": cv2.imencode(".jpg", ar, [cv2.IMWRITE_JPEG_QUALITY, 98])[1].tobytes(),
            "aloeGT.png": cv2.imencode(".png", ad)[1].tobytes()}
    sources = tuple(PhotoSource(s.package, s.member, s.name, hashlib.sha256(data[s.name]).hexdigest())
                    for s in RAW_SOURCES)
    wheel = write_wheel(tmp / "scikit_image-0.26.0-cp311-none-any.whl",
                        {s.member: data[s.name] for s in sources if s.package == SCIKIT_IMAGE})
    deb = write_deb(tmp / "opencv-doc_4.6.0+dfsg-12_all.deb",
                    {s.member: data[s.name] for s in sources if s.package == OPENCV_DOC})
    return sources, {SCIKIT_IMAGE: wheel, OPENCV_DOC: deb}


def test_build_writes_pairs_the_eval_reads_and_dis_scores_them(tmp_path: Path):
    sources, files = _fake_sources(tmp_path)
    fetched: list[str] = []

    def fetch(pkg, folder):
        fetched.append(pkg.name)
        return files[pkg]

    out = tmp_path / "heldout"
    csv_path = build_heldout_set(out, fetch=fetch, progress=lambda s: None, sources=sources)
    assert sorted(fetched) == ["opencv-doc", "scikit-image"]
    (ds,) = detect_datasets(csv_path)
    assert ds.name == DATASET and [s.id for s in ds.samples] == [p.id for p in PAIRS]
    pair = ds.samples[1].load()  # motorcycle_half: 60x80, motion 3.5 px
    assert pair.flow.shape == (60, 80, 2) and np.allclose(pair.flow[..., 0][pair.valid], -3.5)
    flow, valid = read_kitti_flow(out / "aloe_quarter" / "flow.png")
    assert flow.shape == (32, 48, 2) and valid.all() and np.allclose(flow[..., 0], -3.0)
    # a real matcher on the built pairs agrees with their ground truth (a flipped sign would cost 2x the motion)
    report = evaluate([ds], [EvalConfig("dis-medium", "dis", "medium")], log=lambda s: None)
    assert report["datasets"][DATASET]["epe"]["dis-medium"] < 1.0
    # re-running keeps the verified raw files: nothing fetched again, same pairs
    before = (out / "motorcycle" / "flow.png").read_bytes()
    build_heldout_set(out, fetch=fetch, progress=lambda s: None, sources=sources)
    assert len(fetched) == 2 and (out / "motorcycle" / "flow.png").read_bytes() == before


def test_pinned_set_is_not_in_the_photo_bank():
    """The network must not have trained on the held-out scenes: none of their files is a photo bank texture."""
    bank = {s.sha256 for s in photo_bank.SOURCES} | {s.member for s in photo_bank.SOURCES}
    assert not any(s.sha256 in bank or s.member in bank for s in RAW_SOURCES)


def test_cli_fetch_failure_is_one_line_exit_1(tmp_path: Path, monkeypatch, capsys):
    def fail(pkg, folder):
        raise PhotoBankError(f"{pkg.spec()}: download failed (exit 100: no network)")
    monkeypatch.setattr(photo_bank, "download_package", fail)
    assert eval_main(["--fetch-heldout", str(tmp_path / "h")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: --fetch-heldout") and "download failed" in err[-1]


def test_cli_without_data_names_the_options():
    from efn_pilot.types import ConfigError
    with pytest.raises(ConfigError, match="--data DIR is required"):
        eval_main([])
