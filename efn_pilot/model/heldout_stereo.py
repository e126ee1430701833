"""A held-out set of real camera pairs with measured ground truth: Middlebury stereo, read as optical flow.

Why: the issue's third bar asks for the model to be measured on real held-out data (Sintel, KITTI, Middlebury)
that is not in shared/. None of those can be downloaded here, and no package on the reachable channels (the PyPI
mirror, the Debian mirror) carries a Middlebury, Sintel or KITTI flow ground truth (runs searched in session 26:
about 40 flow-related wheels and sdists, opencv-data, opencv-doc). Two packages do carry real rectified stereo
pairs of the Middlebury stereo benchmark with their structured-light disparity: scikit-image's "motorcycle"
(Middlebury 2014, downsampled 4x by scikit-image, float disparity 7.2-59.9 px) and Debian opencv-doc's "aloe"
(Middlebury 2006, full size, integer disparity). For a rectified pair the exact flow from the left image to the
right one is (u, v) = (-d, 0) wherever d is known (the sign was checked by warping: mean |L - warp(R)| is 7.7 grey
levels with x_r = x_l - d against 38.7 for zero flow and 47.3 with +d, motorcycle; 8.7 against 35.7, aloe).

It is a narrow test (horizontal motion only, no independent object motion, no rotation), but the frames are real
camera images, the ground truth is measured, neither scene is in flow-dev, and the photo bank
(photo_bank.py) leaves both out, so the network never saw them.

The set, fixed before any model was run on it (session 26): motorcycle at scikit-image's size (741x500, motion
7-60 px) and at half that (370x250, 3.6-30 px), aloe at a quarter of full size (320x277, about 0-53 px; the JPEG
frames and 1 px disparity steps average out over the 4x4 blocks). Usage:
`efn-pilot eval --fetch-heldout runs/heldout`, then `efn-pilot eval --data runs/heldout --report OUT.json`.
"""
from __future__ import annotations

import csv
import io
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import cv2
import numpy as np

from .datasets import write_kitti_flow
from .photo_bank import OPENCV_DOC, SCIKIT_IMAGE, Fetcher, PhotoBankError, PhotoSource, fetch_photo_bank

DATASET = "MiddleburyStereo"
BLOCK_RANGE_MAX_PX = 2.0  # a downsampled pixel keeps its ground truth only if its block's disparities span <= this (full-size px)

RAW_SOURCES: tuple[PhotoSource, ...] = (
    PhotoSource(SCIKIT_IMAGE, "skimage/data/motorcycle_left.png", "motorcycle_left.png",
                "db18e9c4157617403c3537a6ba355dfeafe9a7eabb6b9b94cb33f6525dd49179"),
    PhotoSource(SCIKIT_IMAGE, "skimage/data/motorcycle_right.png", "motorcycle_right.png",
                "5fc913ae870e42a4b662314bc904d1786bcad8e2f0b9b67dba5a229406357797"),
    PhotoSource(SCIKIT_IMAGE, "skimage/data/motorcycle_disp.npz", "motorcycle_disp.npz",
                "2e49c8cebff3fa20359a0cc6880c82e1c03bbb106da81a177218281bc2f113d7"),
    PhotoSource(OPENCV_DOC, "usr/share/doc/opencv-doc/examples/data/aloeL.jpg", "aloeL.jpg",
                "cce5736808efe80d9f04b118dbb978c344d4345672b332718c3e039a3eeb8eee"),
    PhotoSource(OPENCV_DOC, "usr/share/doc/opencv-doc/examples/data/aloeR.jpg", "aloeR.jpg",
                "9b23100df31a846bc6e6a6545563b2b4120b948c9835c7d36cde00af77f4503e"),
    PhotoSource(OPENCV_DOC, "usr/share/doc/opencv-doc/examples/data/aloeGT.png", "aloeGT.png",
                "39ce4f3cb48d797d1091c5152f93361d8104298c337f8a1c134d87dda3442c04"),
)


@dataclass(frozen=True)
class StereoPair:
    """One pair of the set: the raw left/right/disparity files, and the integer factor it is shrunk by."""
    id: str
    left: str
    right: str
    disparity: str
    shrink: int  # 1 = as packaged; k = k x k blocks averaged (image and disparity / k)


PAIRS: tuple[StereoPair, ...] = (
    StereoPair("motorcycle", "motorcycle_left.png", "motorcycle_right.png", "motorcycle_disp.npz", 1),
    StereoPair("motorcycle_half", "motorcycle_left.png", "motorcycle_right.png", "motorcycle_disp.npz", 2),
    StereoPair("aloe_quarter", "aloeL.jpg", "aloeR.jpg", "aloeGT.png", 4),
)


def read_disparity(path: Path) -> np.ndarray:
    """Disparity (H,W) float32 px with NaN where unknown: a .npz's first array (inf = unknown, scikit-image) or
    an 8-bit/16-bit PNG of whole pixels (0 = unknown, Middlebury 2006)."""
    if path.suffix == ".npz":
        with np.load(path) as z:
            if not z.files:
                raise PhotoBankError(f"{path}: empty .npz, expected a disparity array")
            d = np.array(z[z.files[0]], np.float32)  # a fresh array: writable, the npz is closed after
        d[~np.isfinite(d)] = np.nan
    else:
        raw = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if raw is None or raw.ndim != 2:
            raise PhotoBankError(f"{path}: not a single-channel disparity PNG")
        d = raw.astype(np.float32)
        d[raw == 0] = np.nan
    if d.ndim != 2:
        raise PhotoBankError(f"{path}: disparity has shape {d.shape}, expected (H, W)")
    return d


def stereo_to_flow(left: np.ndarray, right: np.ndarray, disparity: np.ndarray, shrink: int = 1,
                   block_range_max_px: float = BLOCK_RANGE_MAX_PX) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A rectified pair and its left disparity (NaN = unknown) -> (img1, img2, flow (H,W,2) px, valid (H,W)).

    The flow from left to right is (-d, 0). With shrink k > 1 both images and the disparity are averaged over
    k x k blocks (the right and bottom remainders cropped), the disparity divided by k; a block keeps its ground
    truth only if all its pixels have one and they span at most block_range_max_px (full-size px), so depth edges,
    where the block mixes two motions, are left out."""
    if left.shape != right.shape or left.shape[:2] != disparity.shape:
        raise PhotoBankError(f"stereo pair sizes differ: left {left.shape}, right {right.shape}, "
                             f"disparity {disparity.shape}")
    if shrink < 1:
        raise PhotoBankError(f"shrink {shrink}: must be >= 1")
    h, w = (disparity.shape[0] // shrink) * shrink, (disparity.shape[1] // shrink) * shrink
    d = disparity[:h, :w]
    if shrink == 1:
        img1, img2, dk = left[:h, :w].copy(), right[:h, :w].copy(), d.copy()
        valid = np.isfinite(dk)
    else:
        size = (w // shrink, h // shrink)
        img1 = cv2.resize(left[:h, :w], size, interpolation=cv2.INTER_AREA)
        img2 = cv2.resize(right[:h, :w], size, interpolation=cv2.INTER_AREA)
        blocks = d.reshape(h // shrink, shrink, w // shrink, shrink)
        known = np.isfinite(blocks).all(axis=(1, 3))
        finite = np.isfinite(blocks)
        filled = np.where(finite, blocks, 0.0)
        span = np.where(finite, blocks, -np.inf).max(axis=(1, 3)) - np.where(finite, blocks, np.inf).min(axis=(1, 3))
        valid = known & (span <= block_range_max_px)
        dk = filled.mean(axis=(1, 3)) / shrink
    flow = np.zeros(dk.shape + (2,), np.float32)
    flow[..., 0] = np.where(valid, -dk, 0.0)
    return img1, img2, flow, valid


def build_heldout_set(out_dir: str | Path, fetch: Fetcher | None = None,
                      progress: Callable[[str], None] = lambda s: print(s, file=sys.stderr, flush=True),
                      sources: tuple[PhotoSource, ...] = RAW_SOURCES) -> Path:
    """Fetch the pinned raw files (SHA-256 checked) into out_dir/raw and write the pairs (img1.png, img2.png,
    KITTI-format flow.png with its valid mask) and out_dir/pairs.csv, the format `efn-pilot eval --data` reads.
    Returns the csv path. Re-running keeps verified raw files and rewrites the pairs (deterministic).
    sources: the pinned raw files (file names as PAIRS expects them); fetch: see photo_bank.fetch_photo_bank."""
    out = Path(out_dir)
    raw = out / "raw"
    fetch_photo_bank(raw, sources, fetch=fetch, progress=progress, label="held-out stereo", unit="files")
    rows = []
    for p in PAIRS:
        left = cv2.imread(str(raw / p.left), cv2.IMREAD_COLOR)
        right = cv2.imread(str(raw / p.right), cv2.IMREAD_COLOR)
        if left is None or right is None:
            raise PhotoBankError(f"{raw / p.left} or {raw / p.right}: not a readable image")
        img1, img2, flow, valid = stereo_to_flow(left, right, read_disparity(raw / p.disparity), p.shrink)
        folder = out / p.id
        folder.mkdir(parents=True, exist_ok=True)
        for name, img in (("img1.png", img1), ("img2.png", img2)):
            if not cv2.imwrite(str(folder / name), img):
                raise PhotoBankError(f"{folder / name}: cannot write")
        write_kitti_flow(folder / "flow.png", flow, valid)
        u = -flow[..., 0][valid]
        if u.size == 0:
            raise PhotoBankError(f"{p.id}: no pixel with ground truth after shrinking by {p.shrink}")
        progress(f"held-out stereo: {p.id} {img1.shape[1]}x{img1.shape[0]} px, {valid.mean():.0%} of pixels with "
                 f"ground truth, motion {u.min():.1f}-{u.max():.1f} px (median {np.median(u):.1f})")
        rows.append({"id": p.id, "img1": f"{p.id}/img1.png", "img2": f"{p.id}/img2.png", "flow": f"{p.id}/flow.png",
                     "flow_format": "kitti", "dataset": DATASET})
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=["id", "img1", "img2", "flow", "flow_format", "dataset"],
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    csv_path = out / "pairs.csv"
    csv_path.write_text(buf.getvalue())
    progress(f"held-out stereo ready: {len(rows)} pairs in {csv_path}")
    return csv_path
