"""Readers for the public optical-flow benchmarks (numpy/OpenCV only, no torch), so held-out sets run in one command.

Formats: Middlebury .flo, PFM (FlyingThings3D), KITTI 16-bit flow PNG with a valid mask. Layouts:
FlyingChairs2, FlyingThings3D, MPI-Sintel, KITTI 2012/2015 and the project's dev pairs.csv. Every dataset is a
list of `Sample`s (paths only); `Sample.load()` reads (img1, img2 (H,W,3) u8 BGR, flow (H,W,2) px, valid (H,W)).
"""
from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ..flow import FlowFileError, read_flo
from ..types import EfnError


class DatasetError(EfnError):
    """A dataset tree or file is missing, unknown or malformed; the message names the path."""


@dataclass(frozen=True)
class FlowSample:
    """A loaded pair: img1, img2 (H,W,3) u8 BGR; flow (H,W,2) float32 px (NaN unknown); valid (H,W) bool."""

    img1: np.ndarray
    img2: np.ndarray
    flow: np.ndarray
    valid: np.ndarray


@dataclass(frozen=True)
class Sample:
    """Paths of one pair and its ground truth; fmt in {"flo", "pfm", "kitti"}."""

    id: str
    img1: Path
    img2: Path
    flow: Path
    fmt: str
    dataset: str

    def load(self) -> FlowSample:
        """Read both images and the flow; unknown flow (NaN) is marked invalid."""
        a, b = read_image(self.img1), read_image(self.img2)
        flow, valid = read_flow(self.flow, self.fmt)
        if flow.shape[:2] != a.shape[:2] or b.shape != a.shape:
            raise DatasetError(f"{self.flow}: flow {flow.shape[:2]} vs images {a.shape[:2]}/{b.shape[:2]}")
        return FlowSample(a, b, flow, valid & np.isfinite(flow).all(-1))


@dataclass(frozen=True)
class FlowDataset:
    """A named list of samples (e.g. "Sintel-clean")."""

    name: str
    samples: tuple[Sample, ...]

    def __len__(self) -> int:
        return len(self.samples)

    def __getitem__(self, i: int) -> FlowSample:
        return self.samples[i].load()


def read_image(path: Path) -> np.ndarray:
    """Any OpenCV image file -> (H,W,3) u8 BGR."""
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise DatasetError(f"{path}: cannot read image")
    return img


def read_pfm(path: Path) -> np.ndarray:
    """PFM ("PF" colour or "Pf" grey, rows stored bottom-up) -> (H,W,C) float32, top row first."""
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise DatasetError(f"{path}: cannot read ({exc.strerror})") from None
    m = re.match(rb"(P[Ff])\s+(\d+)\s+(\d+)\s+(-?[\d.eE+-]+)\s", data)
    if not m:
        raise DatasetError(f"{path}: not a PFM file (bad header)")
    ch = 3 if m.group(1) == b"PF" else 1
    w, h, scale = int(m.group(2)), int(m.group(3)), float(m.group(4))
    body = data[m.end() : m.end() + w * h * ch * 4]
    if len(body) < w * h * ch * 4:
        raise DatasetError(f"{path}: truncated PFM (header says {w}x{h}x{ch})")
    arr = np.frombuffer(body, "<f4" if scale < 0 else ">f4").reshape(h, w, ch)
    return np.flipud(arr).astype(np.float32)


def write_pfm(path: Path, arr: np.ndarray) -> None:
    """(H,W,3) or (H,W) float32 -> little-endian PFM (used by tests and tools)."""
    arr = np.asarray(arr, np.float32)
    colour = arr.ndim == 3 and arr.shape[2] == 3
    h, w = arr.shape[:2]
    with open(path, "wb") as f:
        f.write(f"{'PF' if colour else 'Pf'}\n{w} {h}\n-1.0\n".encode())
        f.write(np.flipud(arr).astype("<f4").tobytes())


def read_kitti_flow(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """KITTI 16-bit PNG (R=u, G=v, B=valid; px = (v - 2^15) / 64) -> flow (H,W,2) px, valid (H,W) bool."""
    raw = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if raw is None or raw.ndim != 3 or raw.dtype != np.uint16:
        raise DatasetError(f"{path}: not a KITTI 16-bit 3-channel flow PNG")
    flow = (raw[..., [2, 1]].astype(np.float32) - 2**15) / 64.0  # cv2 gives BGR: u in 2, v in 1
    valid = raw[..., 0] > 0
    return flow, valid


def write_kitti_flow(path: Path, flow: np.ndarray, valid: np.ndarray) -> None:
    """flow (H,W,2) px + valid (H,W) -> KITTI 16-bit PNG."""
    enc = np.clip(np.round(np.nan_to_num(flow) * 64.0 + 2**15), 0, 2**16 - 1).astype(np.uint16)
    out = np.stack([valid.astype(np.uint16), enc[..., 1], enc[..., 0]], -1)
    if not cv2.imwrite(str(path), out):
        raise DatasetError(f"{path}: cannot write PNG")


def read_flow(path: Path, fmt: str) -> tuple[np.ndarray, np.ndarray]:
    """Ground truth of any supported format -> flow (H,W,2) float32 px, valid (H,W) bool."""
    if fmt == "flo":
        try:
            flow = read_flo(path)
        except FlowFileError as exc:
            raise DatasetError(str(exc)) from None
        return flow, np.isfinite(flow).all(-1)
    if fmt == "pfm":
        flow = read_pfm(path)[..., :2].copy()
        return flow, np.isfinite(flow).all(-1)
    if fmt in ("kitti", "png"):
        return read_kitti_flow(path)
    raise DatasetError(f"{path}: unknown flow format {fmt!r}; allowed flo, pfm, kitti")


def _require(path: Path, what: str) -> Path:
    if not path.is_dir():
        raise DatasetError(f"{path}: {what} directory not found")
    return path


def flying_chairs2(root: Path, split: str = "val") -> FlowDataset:
    """FlyingChairs2: {train,val}/NNNNNNN-img_0.png, -img_1.png, -flow_01.flo."""
    d = _require(Path(root) / split, f"FlyingChairs2 {split}")
    samples = []
    for flo in sorted(d.glob("*-flow_01.flo")):
        stem = flo.name[: -len("-flow_01.flo")]
        samples.append(Sample(stem, d / f"{stem}-img_0.png", d / f"{stem}-img_1.png", flo, "flo", "FlyingChairs2"))
    return FlowDataset(f"FlyingChairs2-{split}", tuple(samples))


def sintel(root: Path, dstype: str = "clean", split: str = "training") -> FlowDataset:
    """MPI-Sintel: {split}/{clean,final}/scene/frame_XXXX.png; {split}/flow/scene/frame_XXXX.flo is i -> i+1."""
    img_root = _require(Path(root) / split / dstype, f"Sintel {split}/{dstype}")
    flow_root = _require(Path(root) / split / "flow", f"Sintel {split}/flow")
    samples = []
    for scene in sorted(p for p in flow_root.iterdir() if p.is_dir()):
        for flo in sorted(scene.glob("frame_*.flo")):
            i = int(flo.stem.split("_")[1])
            a, b = img_root / scene.name / f"frame_{i:04d}.png", img_root / scene.name / f"frame_{i + 1:04d}.png"
            samples.append(Sample(f"{scene.name}/{i:04d}", a, b, flo, "flo", f"Sintel-{dstype}"))
    return FlowDataset(f"Sintel-{dstype}", tuple(samples))


def flying_things3d(root: Path, split: str = "TEST", dstype: str = "frames_cleanpass",
                    camera: str = "left") -> FlowDataset:
    """FlyingThings3D: {dstype}/{split}/{A,B,C}/NNNN/{camera}/XXXX.png + optical_flow/.../into_future .pfm."""
    img_root = _require(Path(root) / dstype / split, f"FlyingThings3D {dstype}/{split}")
    flow_root = _require(Path(root) / "optical_flow" / split, f"FlyingThings3D optical_flow/{split}")
    cam = "L" if camera == "left" else "R"
    samples = []
    for seq in sorted(p for p in img_root.glob("*/*") if p.is_dir()):
        rel = seq.relative_to(img_root)
        fdir = flow_root / rel / "into_future" / camera
        for img in sorted((seq / camera).glob("*.png")):
            i = int(img.stem)
            nxt = img.with_name(f"{i + 1:04d}.png")
            flo = fdir / f"OpticalFlowIntoFuture_{i:04d}_{cam}.pfm"
            if nxt.exists() and flo.exists():
                samples.append(Sample(f"{rel.as_posix()}/{i:04d}", img, nxt, flo, "pfm", "FlyingThings3D"))
    return FlowDataset(f"FlyingThings3D-{dstype.removeprefix('frames_')}", tuple(samples))


def _kitti(root: Path, image_dir: str, name: str, split: str = "training") -> FlowDataset:
    base = Path(root) / split
    imgs, flows = _require(base / image_dir, f"{name} {image_dir}"), _require(base / "flow_occ", f"{name} flow_occ")
    samples = []
    for flo in sorted(flows.glob("*_10.png")):
        stem = flo.name[: -len("_10.png")]
        samples.append(Sample(stem, imgs / f"{stem}_10.png", imgs / f"{stem}_11.png", flo, "kitti", name))
    return FlowDataset(name, tuple(samples))


def kitti2012(root: Path) -> FlowDataset:
    """KITTI 2012: training/colored_0/NNNNNN_1{0,1}.png, training/flow_occ/NNNNNN_10.png."""
    return _kitti(root, "colored_0", "KITTI-2012")


def kitti2015(root: Path) -> FlowDataset:
    """KITTI 2015: training/image_2/NNNNNN_1{0,1}.png, training/flow_occ/NNNNNN_10.png."""
    return _kitti(root, "image_2", "KITTI-2015")


PAIRS_COLUMNS = ("id", "img1", "img2", "flow", "dataset")  # flow_format is optional (default flo)


def read_csv(path: Path) -> tuple[list[str], list[tuple[int, dict]]]:
    """(header, [(line number, row)]) of a csv file with a header row; DatasetError naming the file and line when it
    cannot be read, is not UTF-8 text, holds a NUL byte (a binary file) or is not valid csv.

    Why one reader: eval's pairs.csv and training's dev csv alike failed with a UnicodeDecodeError or csv.Error
    traceback. Read whole (these are lists of a few hundred pairs at most), so the line of a bad byte is exact.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise DatasetError(f"{path}: cannot read ({exc.strerror or exc})") from None
    data = data.removeprefix(b"\xef\xbb\xbf")  # a BOM (spreadsheet export) is not part of the first column's name
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise DatasetError(f"{path} line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x})") from None
    if "\x00" in text:
        line = text[:text.index("\x00")].count("\n") + 1
        raise DatasetError(f"{path} line {line}: NUL byte (not a text csv)")
    reader = csv.DictReader(io.StringIO(text, newline=""))
    rows = []
    try:
        for row in reader:
            rows.append((reader.line_num, row))
    except csv.Error as exc:
        raise DatasetError(f"{path} after line {reader.line_num}: not valid csv ({exc})") from None
    return list(reader.fieldnames or ()), rows


def pairs_csv(path: Path) -> list[FlowDataset]:
    """The dev format: csv id,img1,img2,flow,flow_format,dataset (paths relative to the csv) -> one per dataset.

    DatasetError naming the file (and line) for a missing column, a short row or an unreadable file."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: pairs csv not found")
    header, rows = read_csv(path)
    missing = set(PAIRS_COLUMNS) - set(header)
    if missing:
        raise DatasetError(f"{path}: missing column(s) {', '.join(sorted(missing))}")
    groups: dict[str, list[Sample]] = {}
    for line, row in rows:
        empty = [k for k in PAIRS_COLUMNS if not row.get(k)]  # csv.DictReader fills a short row with None
        if empty:
            raise DatasetError(f"{path} line {line}: no {', '.join(empty)} (short row?)")
        d = row["dataset"]
        groups.setdefault(d, []).append(Sample(
            row["id"], path.parent / row["img1"], path.parent / row["img2"], path.parent / row["flow"],
            row.get("flow_format") or "flo", d))
    return [FlowDataset(name, tuple(s)) for name, s in groups.items()]


def _detect_one(root: Path) -> list[FlowDataset]:
    """Datasets whose layout starts exactly at root ([] when none)."""
    if (root / "pairs.csv").is_file():
        return pairs_csv(root / "pairs.csv")
    if (root / "training" / "flow").is_dir():
        return [sintel(root, t) for t in ("clean", "final") if (root / "training" / t).is_dir()]
    if (root / "training" / "colored_0").is_dir():
        return [kitti2012(root)]
    if (root / "training" / "image_2").is_dir():
        return [kitti2015(root)]
    if (root / "optical_flow").is_dir():
        return [flying_things3d(root, dstype=t) for t in ("frames_cleanpass", "frames_finalpass")
                if (root / t).is_dir()]
    for split in ("val", "train"):
        if any((root / split).glob("*-flow_01.flo")):
            return [flying_chairs2(root, split)]
    return []


def detect_datasets(path: Path) -> list[FlowDataset]:
    """A pairs csv, a dataset root, or a folder of dataset roots -> the datasets found (non-empty ones)."""
    path = Path(path)
    if path.is_file():
        found = pairs_csv(path)
    elif path.is_dir():
        found = _detect_one(path)
        if not found:
            for sub in sorted(p for p in path.iterdir() if p.is_dir()):
                found += _detect_one(sub)
    else:
        raise DatasetError(f"{path}: no such file or directory")
    found = [d for d in found if len(d)]
    if not found:
        raise DatasetError(f"{path}: no known flow dataset layout (pairs.csv, FlyingChairs2, FlyingThings3D, "
                           "Sintel, KITTI 2012/2015)")
    return found
