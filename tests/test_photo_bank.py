"""The photo bank: pinned photographs pulled out of .deb and wheel packages, SHA-256 checked, resumable."""
from __future__ import annotations

import hashlib
import re
import zipfile
from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.model import photo_bank
from efn_pilot.model.photo_bank import (SOURCES, Package, PhotoBankError, PhotoSource, deb_files,
                                        download_package, fetch_photo_bank)
from efn_pilot.model.textures import load_photos
from efn_pilot.model.train import main as train_main
from fake_packages import ar_archive, tar_xz

DEB = Package("deb", "fake-doc", "1.0-1")
WHEEL = Package("wheel", "fake-wheel", "2.0")


def _png(seed: int) -> bytes:
    img = np.random.default_rng(seed).integers(0, 256, (80, 96, 3), dtype=np.uint8)
    ok, buf = cv2.imencode(".png", img)
    assert ok
    return buf.tobytes()


def _fake_packages(tmp: Path) -> tuple[dict[str, Path], tuple[PhotoSource, ...], dict[str, bytes]]:
    """A .deb with two photos (one odd-sized, to exercise ar padding) and a wheel with one; their sources."""
    a, b, c = _png(1), _png(2) + b"x", _png(3)
    deb = tmp / "fake-doc_1.0-1_all.deb"
    deb.write_bytes(ar_archive({"debian-binary": b"2.0\n", "control.tar.xz": tar_xz({"control": b"Package: fake\n"}),
                         "data.tar.xz": tar_xz({"usr/share/doc/a.png": a, "usr/share/doc/sub/b.png": b})}))
    whl = tmp / "fake_wheel-2.0-py3-none-any.whl"
    with zipfile.ZipFile(whl, "w") as z:
        z.writestr("pkg/data/c.png", c)
    h = lambda d: hashlib.sha256(d).hexdigest()  # noqa: E731
    sources = (PhotoSource(DEB, "usr/share/doc/a.png", "deb-a.png", h(a)),
               PhotoSource(DEB, "usr/share/doc/sub/b.png", "deb-b.png", h(b)),
               PhotoSource(WHEEL, "pkg/data/c.png", "whl-c.png", h(c)))
    return {DEB.name: deb, WHEEL.name: whl}, sources, {"deb-a.png": a, "deb-b.png": b, "whl-c.png": c}


def test_fetch_extracts_verified_files_and_resumes(tmp_path: Path) -> None:
    pkgs, sources, contents = _fake_packages(tmp_path)
    calls: list[str] = []

    def fetch(pkg: Package, folder: Path) -> Path:
        calls.append(pkg.name)
        return pkgs[pkg.name]

    out = tmp_path / "bank"
    paths = fetch_photo_bank(out, sources, fetch, progress=lambda s: None)
    assert [p.name for p in paths] == ["deb-a.png", "deb-b.png", "whl-c.png"]
    assert {p.name: p.read_bytes() for p in paths} == contents
    assert calls == ["fake-doc", "fake-wheel"]  # each package once, for all its photos
    # the generator's photo loader reads the bank as images
    photos = load_photos([str(out)], np.random.default_rng(0))
    assert len(photos) == 3 and all(p.shape == (80, 96, 3) for p in photos)

    # a second run keeps verified files and downloads nothing; a damaged file is fetched again
    fetch_photo_bank(out, sources, lambda p, f: pytest.fail("downloaded again"), progress=lambda s: None)
    (out / "whl-c.png").write_bytes(b"damaged")
    calls.clear()
    fetch_photo_bank(out, sources, fetch, progress=lambda s: None)
    assert calls == ["fake-wheel"] and (out / "whl-c.png").read_bytes() == contents["whl-c.png"]


def test_hash_mismatch_and_missing_member_are_errors_naming_the_file(tmp_path: Path) -> None:
    pkgs, sources, _ = _fake_packages(tmp_path)
    fetch = lambda pkg, folder: pkgs[pkg.name]  # noqa: E731
    bad = (PhotoSource(DEB, "usr/share/doc/a.png", "deb-a.png", "0" * 64),)
    with pytest.raises(PhotoBankError, match=r"fake-doc=1\.0-1: usr/share/doc/a\.png has SHA-256 .*pinned 0{16}"):
        fetch_photo_bank(tmp_path / "bank", bad, fetch, progress=lambda s: None)
    assert not (tmp_path / "bank" / "deb-a.png").exists()  # nothing unverified is written
    missing = (PhotoSource(WHEEL, "pkg/data/nope.png", "whl-nope.png", "0" * 64),)
    with pytest.raises(PhotoBankError, match=r"fake-wheel==2\.0: has no pkg/data/nope\.png"):
        fetch_photo_bank(tmp_path / "bank", missing, fetch, progress=lambda s: None)


def test_not_a_deb_is_an_error(tmp_path: Path) -> None:
    junk = tmp_path / "junk.deb"
    junk.write_bytes(b"PK\x03\x04 this is a zip")
    with pytest.raises(PhotoBankError, match="not an ar archive"):
        deb_files(junk, {"x"})
    no_data = tmp_path / "nodata.deb"
    no_data.write_bytes(ar_archive({"debian-binary": b"2.0\n"}))
    with pytest.raises(PhotoBankError, match="no data.tar"):
        deb_files(no_data, {"x"})


def test_download_failures_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(PhotoBankError, match="unknown package kind 'zip'"):
        download_package(Package("zip", "x", "1"), tmp_path)
    # a package that does not exist fails the same way with or without a network
    with pytest.raises(PhotoBankError, match=r"efn-pilot-no-such-package-q7==0\.0\.1: download failed"):
        download_package(Package("wheel", "efn-pilot-no-such-package-q7", "0.0.1"), tmp_path)


def test_cli_reports_a_failed_fetch_in_one_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    def offline(pkg: Package, folder: Path) -> Path:
        raise PhotoBankError(f"{pkg.spec()}: download failed (exit 100: no network)")

    monkeypatch.setattr(photo_bank, "download_package", offline)
    assert train_main(["--fetch-photos", str(tmp_path / "bank")]) == 1
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("error: --fetch-photos ") and "opencv-doc=4.6.0+dfsg-12: download failed" in err


def test_pinned_sources_leave_out_held_out_benchmark_images() -> None:
    """Middlebury frames (flow and stereo) ship in opencv-doc and scikit-image; the model is measured on them."""
    names = [s.name for s in SOURCES]
    assert len(names) == len(set(names)) == 42
    held_out = re.compile(r"rubberwhale|basketball|aloe|motorcycle|grove|urban|yosemite", re.I)
    assert not [s.member for s in SOURCES if held_out.search(s.member)]
    assert all(re.fullmatch(r"[0-9a-f]{64}", s.sha256) for s in SOURCES)
