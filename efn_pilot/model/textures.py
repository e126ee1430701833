"""Procedural natural-looking textures (dead leaves, 1/f noise, stripes) for the pair generator and the simulator.

Why procedural: no dataset can be downloaded here, and dead-leaves images with 1/f colour noise have the
scale-invariant edge and occlusion statistics of natural images (Lee, Mumford, Huang 2001), which is what a
flow network needs to learn matching that transfers to real footage.
"""
from __future__ import annotations

import cv2
import numpy as np


def pink_noise(rng: np.random.Generator, size: int, alpha: float) -> np.ndarray:
    """(size,size) float32 noise in [0,1] with a 1/f^alpha amplitude spectrum."""
    f = np.fft.fftfreq(size)
    fx, fy = np.meshgrid(f, f)
    r = np.sqrt(fx * fx + fy * fy)
    r[0, 0] = 1.0
    spec = (rng.standard_normal((size, size)) + 1j * rng.standard_normal((size, size))) / r**alpha
    spec[0, 0] = 0
    img = np.real(np.fft.ifft2(spec)).astype(np.float32)
    img -= img.min()
    img /= max(float(img.max()), 1e-6)
    return img


def _random_colour(rng: np.random.Generator) -> tuple[int, int, int]:
    base = rng.integers(0, 256, 3)
    if rng.random() < 0.4:  # desaturated, like most natural surfaces
        g = int(base.mean())
        base = (0.3 * base + 0.7 * g).astype(int)
    return int(base[0]), int(base[1]), int(base[2])


def dead_leaves(rng: np.random.Generator, size: int, n_shapes: int) -> np.ndarray:
    """(size,size,3) u8 occluding random discs, rectangles and polygons with power-law sizes."""
    img = np.full((size, size, 3), _random_colour(rng), np.uint8)
    rmin, rmax = 2.0, size / 4
    u = rng.random(n_shapes)
    radii = rmin * (rmax / rmin) ** u  # log-uniform sizes: scale invariance
    radii = np.sort(radii)[::-1]  # big first so that small ones stay visible
    for r in radii:
        cx, cy = rng.integers(0, size, 2)
        col = _random_colour(rng)
        kind = rng.integers(0, 3)
        if kind == 0:
            cv2.circle(img, (int(cx), int(cy)), int(r), col, -1, cv2.LINE_AA)
        elif kind == 1:
            ang = rng.uniform(0, 180)
            box = cv2.boxPoints(((float(cx), float(cy)), (float(r * 2), float(r * rng.uniform(0.3, 2))), ang))
            cv2.fillPoly(img, [box.astype(np.int32)], col, cv2.LINE_AA)
        else:
            n = int(rng.integers(3, 8))
            ang = np.sort(rng.uniform(0, 2 * np.pi, n))
            rad = r * rng.uniform(0.4, 1.0, n)
            pts = np.stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)], 1).astype(np.int32)
            cv2.fillPoly(img, [pts], col, cv2.LINE_AA)
    return img


def make_texture(rng: np.random.Generator, size: int = 512) -> np.ndarray:
    """(size,size,3) u8 texture: a random mix of dead leaves, coloured 1/f noise and stripes."""
    kind = rng.random()
    if kind < 0.55:
        img = dead_leaves(rng, size, int(rng.integers(150, 900))).astype(np.float32)
        amount = rng.uniform(0.0, 0.35)
    else:
        img = np.zeros((size, size, 3), np.float32)
        for c in range(3):
            img[..., c] = pink_noise(rng, size, rng.uniform(0.9, 1.6)) * 255
        lo, hi = np.array(_random_colour(rng), np.float32), np.array(_random_colour(rng), np.float32)
        grey = img.mean(axis=2, keepdims=True) / 255.0
        img = 0.5 * img + 0.5 * (lo + (hi - lo) * grey)
        amount = rng.uniform(0.0, 0.3)
    # fine 1/f detail on top: real surfaces have texture at every scale
    detail = pink_noise(rng, size, rng.uniform(0.6, 1.2))[..., None] - 0.5
    img = img + amount * 255 * detail
    if rng.random() < 0.15:
        period = rng.uniform(4, 40)
        ang = rng.uniform(0, np.pi)
        yy, xx = np.mgrid[0:size, 0:size].astype(np.float32)
        stripes = np.sin((xx * np.cos(ang) + yy * np.sin(ang)) * 2 * np.pi / period)
        img = img + rng.uniform(10, 50) * stripes[..., None]
    if rng.random() < 0.2:
        k = int(rng.choice([3, 5]))
        img = cv2.GaussianBlur(img, (k, k), 0)
    return np.clip(img, 0, 255).astype(np.uint8)


VIDEO_SUFFIXES = (".mp4", ".avi", ".mkv", ".mov")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


def load_photos(dirs: "list[str] | tuple[str, ...]", rng: np.random.Generator, max_photos: int = 200) -> list[np.ndarray]:
    """Up to max_photos real (H,W,3) u8 BGR images from the videos and image files in dirs (missing dirs are
    skipped): frames spread evenly through each video, drawn in a seeded order. [] when none is readable."""
    from pathlib import Path

    files = sorted(f for d in dirs if Path(d).is_dir() for f in Path(d).iterdir()
                   if f.suffix.lower() in VIDEO_SUFFIXES + IMAGE_SUFFIXES)
    if not files:
        return []
    per_file = max(1, -(-max_photos // len(files)))
    photos: list[np.ndarray] = []
    for f in files:
        if f.suffix.lower() in IMAGE_SUFFIXES:
            img = cv2.imread(str(f), cv2.IMREAD_COLOR)
            if img is not None:
                photos.append(img)
            continue
        cap = cv2.VideoCapture(str(f))
        n = int(cap.get(cv2.CAP_PROP_FRAME_COUNT) or 0)
        for idx in sorted(set(np.linspace(0, max(n - 1, 0), per_file).astype(int).tolist())):
            cap.set(cv2.CAP_PROP_POS_FRAMES, idx)
            ok, img = cap.read()
            if ok and img is not None and min(img.shape[:2]) >= 64:
                photos.append(img)
        cap.release()
    order = rng.permutation(len(photos))[:max_photos]
    return [photos[i] for i in order]


def photo_texture(rng: np.random.Generator, photo: np.ndarray, size: int) -> np.ndarray:
    """(size,size,3) u8 from a random crop of a real photo, random flips; the crop is resized to size.

    The crop is 1/(0.5-1.5) of size, capped at the photo's short side, so the video frames here (320x240 and
    640x272 px) are magnified 1.9-2.1x into the 512 px texture. Why not keep their px scale: a training branch
    from 702k samples mirror-extended the photo to the crop instead (np.pad symmetric: sharp, but repeated
    mirrored copies of one frame), and dev Middlebury (fp32, weight average) rose from 2.56-2.61 to 2.88, 3.30
    and 3.51 in 18k samples (Urban2 3.5 -> 5.3 px) while FlyingChairs went 3.47 -> 3.51; that branch was
    discarded and training resumed from the 702k checkpoint with these magnified textures.
    """
    h, w = photo.shape[:2]
    scale = float(rng.uniform(0.5, 1.5))
    side = int(min(h, w, max(32, round(size / scale))))
    y0, x0 = int(rng.integers(0, h - side + 1)), int(rng.integers(0, w - side + 1))
    crop = photo[y0:y0 + side, x0:x0 + side]
    interp = cv2.INTER_AREA if side > size else cv2.INTER_LINEAR
    tex = cv2.resize(crop, (size, size), interpolation=interp)
    if rng.random() < 0.5:
        tex = tex[:, ::-1]
    if rng.random() < 0.5:
        tex = tex[::-1]
    return np.ascontiguousarray(tex)


def flat_texture(rng: np.random.Generator, size: int) -> np.ndarray:
    """(size,size,3) u8 textureless surface: one colour, in a quarter of the draws near black or white
    (shadow, sky, blown-out wall), in half of them with a faint linear shading of up to 20 grey levels.

    Why: in a region with no texture the flow is known only from its edges. Without such regions in
    training the network invents flow there (flow-dev Yosemite's black sky: 5.7 px of error where the
    rest of the frame has about 1, and 8 px once quantised to int8), and the drone's walls are often plain."""
    if rng.random() < 0.25:
        v = int(rng.integers(0, 13)) if rng.random() < 0.5 else int(rng.integers(243, 256))
        col = np.array([v, v, v], np.float32)
    else:
        col = np.array(_random_colour(rng), np.float32)
    img = np.broadcast_to(col, (size, size, 3)).astype(np.float32)
    if rng.random() < 0.5:
        ang = rng.uniform(0, 2 * np.pi)
        yy, xx = np.mgrid[0:size, 0:size].astype(np.float32) / size - 0.5
        img = img + rng.uniform(0, 20) * (xx * np.cos(ang) + yy * np.sin(ang))[..., None]
    return np.clip(img, 0, 255).astype(np.uint8)


class TextureBank:
    """A bank of procedural textures, refreshed slowly so a long stream keeps seeing new ones.

    photos (real images, load_photos) with photo_fraction > 0: that share of the draws is a fresh random crop of
    one of them instead. Why: on flow-dev's real Middlebury pairs the network trained on procedural textures
    only stays far behind DIS (EPE ~5 vs 0.95) while it is close on FlyingChairs; real surfaces under synthetic,
    exact motion close that texture gap without needing real flow ground truth.

    flat_fraction > 0: that share of the draws is a textureless surface (flat_texture), drawn first; 0 leaves
    the draws exactly as without it."""

    def __init__(self, rng: np.random.Generator, count: int = 96, size: int = 512, refresh_every: int = 400,
                 photos: "list[np.ndarray] | None" = None, photo_fraction: float = 0.0,
                 flat_fraction: float = 0.0) -> None:
        if not 0.0 <= photo_fraction <= 1.0:
            raise ValueError(f"photo_fraction must be in [0, 1], got {photo_fraction}")
        if not 0.0 <= flat_fraction <= 1.0:
            raise ValueError(f"flat_fraction must be in [0, 1], got {flat_fraction}")
        self.flat_fraction = flat_fraction
        self.rng = rng
        self.size = size
        self.refresh_every = refresh_every
        self._draws = 0
        self.textures = [make_texture(rng, size) for _ in range(count)]
        self.photos = list(photos or [])
        self.photo_fraction = photo_fraction if self.photos else 0.0

    def draw(self) -> np.ndarray:
        """One texture (size,size,3) u8; every refresh_every draws one procedural slot is regenerated."""
        self._draws += 1
        if self.flat_fraction and self.rng.random() < self.flat_fraction:
            return flat_texture(self.rng, self.size)
        if self.photo_fraction and self.rng.random() < self.photo_fraction:
            return photo_texture(self.rng, self.photos[int(self.rng.integers(len(self.photos)))], self.size)
        if self.refresh_every and self._draws % self.refresh_every == 0:
            self.textures[int(self.rng.integers(len(self.textures)))] = make_texture(self.rng, self.size)
        return self.textures[int(self.rng.integers(len(self.textures)))]
