"""Real-photo textures for the pair generator: loading from videos/images, the bank's mix, the stream and config."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from efn_pilot.model.textures import TextureBank, load_photos, photo_texture


def _photo_dir(tmp_path: Path) -> Path:
    """A folder with a 10-frame video (each frame a different flat grey level) and one image."""
    d = tmp_path / "photos"
    d.mkdir()
    vw = cv2.VideoWriter(str(d / "clip.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 10, (96, 80))
    for i in range(10):
        vw.write(np.full((80, 96, 3), 20 * i + 10, np.uint8))
    vw.release()
    rng = np.random.default_rng(0)
    cv2.imwrite(str(d / "still.png"), rng.integers(0, 256, (70, 90, 3), dtype=np.uint8))
    (d / "notes.txt").write_text("not an image")
    return d


def test_load_photos_reads_frames_and_images_and_skips_the_rest(tmp_path: Path) -> None:
    d = _photo_dir(tmp_path)
    photos = load_photos([str(d), str(tmp_path / "missing")], np.random.default_rng(1), max_photos=6)
    shapes = sorted(p.shape for p in photos)
    # 6 over 2 files -> 3 per file: the image, and 3 frames spread through the clip (first, middle, last)
    assert len(photos) == 4 and (70, 90, 3) in shapes and shapes.count((80, 96, 3)) == 3
    levels = sorted(int(p[40, 48, 0]) for p in photos if p.shape == (80, 96, 3))
    assert len(set(levels)) == 3 and levels[0] < 30 and levels[-1] > 170
    again = load_photos([str(d)], np.random.default_rng(1), max_photos=6)
    assert all(np.array_equal(a, b) for a, b in zip(photos, again))  # seeded
    assert load_photos([str(tmp_path / "missing")], np.random.default_rng(1)) == []


def test_photo_texture_is_a_resized_crop():
    photo = np.random.default_rng(2).integers(0, 256, (60, 80, 3), dtype=np.uint8)
    tex = photo_texture(np.random.default_rng(3), photo, 128)
    assert tex.shape == (128, 128, 3) and tex.dtype == np.uint8 and tex.flags.c_contiguous
    assert abs(float(tex.mean()) - float(photo.mean())) < 20  # made of the photo's pixels


def test_bank_draws_photos_at_the_fraction_and_never_without_photos():
    photos = [np.full((64, 64, 3), 7, np.uint8)]  # flat 7: procedural textures are never flat 7
    bank = TextureBank(np.random.default_rng(4), count=3, size=32, photos=photos, photo_fraction=0.4)
    draws = [bank.draw() for _ in range(500)]
    share = np.mean([bool((t == 7).all()) for t in draws])
    assert 0.33 < share < 0.47
    none = TextureBank(np.random.default_rng(4), count=3, size=32, photos=[], photo_fraction=0.4)
    assert none.photo_fraction == 0.0 and not any((none.draw() == 7).all() for _ in range(50))
    with pytest.raises(ValueError, match="photo_fraction"):
        TextureBank(np.random.default_rng(4), count=1, size=32, photos=photos, photo_fraction=1.5)


def test_stream_and_config_take_photo_dirs(tmp_path: Path) -> None:
    torch = pytest.importorskip("torch")
    from efn_pilot.model.stream import GeneratedBatches, Stage
    from efn_pilot.model.train import TrainConfig

    d = _photo_dir(tmp_path)
    stages = [Stage(10**9, 48, 64, 4.0, 2.0)]
    with_photos = GeneratedBatches(stages, 2, seed=0, texture_count=2, photo_dirs=(str(d),), photo_fraction=1.0)
    plain = GeneratedBatches(stages, 2, seed=0, texture_count=2)
    x1, _, _ = next(iter(with_photos))
    x2, _, _ = next(iter(with_photos))
    assert torch.equal(x1, x2) and not torch.equal(x1, next(iter(plain))[0])  # seeded, and photos change it
    assert TrainConfig(photo_dirs="a", photo_fraction=0.5).photo_dirs == ["a"]
    with pytest.raises(ValueError, match=r"photo_fraction.*\[0, 1\]"):
        TrainConfig(photo_fraction=2.0)
    with pytest.raises(ValueError, match="photo_dirs"):
        TrainConfig(photo_dirs=[1, 2])


def test_stream_warns_about_a_missing_photo_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("torch")
    from efn_pilot.model.stream import GeneratedBatches, Stage

    d = _photo_dir(tmp_path)
    missing = tmp_path / "no-photo-bank"
    stream = GeneratedBatches([Stage(10**9, 48, 64, 4.0, 2.0)], 2, seed=0, texture_count=2,
                              photo_dirs=(str(d), str(missing)), photo_fraction=0.5)
    next(iter(stream))
    err = capsys.readouterr().err
    assert f"warning: photo_dirs: '{missing}' is not a folder, skipped" in err
    assert f"--fetch-photos {missing}" in err and f"'{d}' is not a folder" not in err
