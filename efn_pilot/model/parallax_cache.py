"""Pre-rendered 3D parallax pairs for the training mix: a seeded on-disk cache, its loader and an augmenting sampler.

Why a cache: `sim.training_pairs.generate_parallax_pair` gives true depth-dependent motion (parallax, looming,
occlusions) that the FlyingChairs-style generator cannot, but it is ray cast in numpy and far slower than the
trainer consumes samples. So the pairs are rendered once, ahead of training, into .npz shards, and the data
stream draws from them with cheap augmentation (flips, channel order, photometric) for variety.

The cache is regenerable from its seed (same seed and size -> identical files), so it is never committed.
Shard layout (np.savez, uncompressed): img1, img2 u8 (N,H,W,3) BGR; flow float16 (N,H,W,2) px; valid bool (N,H,W).
"""
from __future__ import annotations

import re
import sys
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from .generator import FlowPair
from .textures import TextureBank

SHARD_KEYS = ("img1", "img2", "flow", "valid")
FLOW_STORE_LIMIT_PX = 1024.0  # stored flow is clipped to this: float16 overflows past 65504 (only invalid px get there)
ZIP_TIMESTAMP = (1980, 1, 1, 0, 0, 0)  # fixed member time stamp: byte-identical rebuilds
PARALLAX_PREFIX = "parallax"  # shard-name prefix of rendered parallax pairs; video_pairs.py writes "video" shards
WIDE_PREFIX = "wide"  # shard-name prefix of rendered wide-baseline pairs (sim.training_pairs.generate_wide_baseline_pair)
RENDERED_PREFIXES = (PARALLAX_PREFIX, WIDE_PREFIX)  # the kinds build_cache renders


def _shard_re(prefix: str) -> "re.Pattern[str]":
    """Shard file names of one kind: PREFIX-HxW-sSEED-INDEX.npz."""
    return re.compile(rf"^{re.escape(prefix)}-(\d+)x(\d+)-s(-?\d+)-(\d{{4,}})\.npz$")


def shard_name(height: int, width: int, seed: int, index: int, prefix: str = PARALLAX_PREFIX) -> str:
    """File name of one shard; height/width px are in it so caches of several sizes can share one folder."""
    return f"{prefix}-{height}x{width}-s{seed}-{index:04d}.npz"


def _member_shapes(path: Path) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
    """(shape, dtype) of every array in an .npz from the .npy headers only, so a check costs no data reads."""
    out: dict[str, tuple[tuple[int, ...], np.dtype]] = {}
    with zipfile.ZipFile(path) as z:
        for name in z.namelist():
            with z.open(name) as f:
                version = np.lib.format.read_magic(f)
                if version == (1, 0):
                    shape, _, dtype = np.lib.format.read_array_header_1_0(f)
                else:
                    shape, _, dtype = np.lib.format.read_array_header_2_0(f)
            out[name.removesuffix(".npy")] = (tuple(shape), dtype)
    return out


def _shard_problem(path: Path, height: int, width: int, n: int | None = None) -> str | None:
    """Why the shard is unusable (missing key, wrong shape/dtype, unreadable), or None when it is fine.

    n: the expected pair count (None: any count). Used both to resume a build and to validate a load.
    """
    try:
        shapes = _member_shapes(path)
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        return f"unreadable ({exc})"
    missing = [k for k in SHARD_KEYS if k not in shapes]
    if missing:
        return f"missing key(s) {', '.join(missing)}"
    count = shapes["valid"][0][0] if shapes["valid"][0] else -1
    want = {"img1": ((count, height, width, 3), np.uint8), "img2": ((count, height, width, 3), np.uint8),
            "flow": ((count, height, width, 2), np.float16), "valid": ((count, height, width), np.bool_)}
    for key, (shape, dtype) in want.items():
        got_shape, got_dtype = shapes[key]
        if got_shape != shape or got_dtype != np.dtype(dtype):
            return f"{key} is {got_dtype}{list(got_shape)}, expected {np.dtype(dtype)}{list(shape)}"
    if n is not None and count != n:
        return f"holds {count} pairs, expected {n}"
    return None


def _save_atomic(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Uncompressed .npz (what np.savez writes) to a temporary name, then rename.

    Why not np.savez itself: it stamps each member with the current time, so two builds of the same seed
    would differ in bytes; a fixed stamp keeps them identical. The rename means an interrupted build never
    leaves a half-written shard behind.
    """
    tmp = path.with_name(path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_STORED) as z:
        for key, arr in arrays.items():
            info = zipfile.ZipInfo(key + ".npy", date_time=ZIP_TIMESTAMP)
            with z.open(info, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.ascontiguousarray(arr), allow_pickle=False)
    tmp.replace(path)


def empty_shard(n: int, height: int, width: int) -> dict[str, np.ndarray]:
    """Uninitialised arrays of one shard of n pairs in the layout of SHARD_KEYS (see the module docstring)."""
    return {"img1": np.empty((n, height, width, 3), np.uint8), "img2": np.empty((n, height, width, 3), np.uint8),
            "flow": np.empty((n, height, width, 2), np.float16), "valid": np.empty((n, height, width), bool)}


def _render_shard(seed: int, index: int, n: int, height: int, width: int, texture_count: int,
                  texture_size: int, on_pair, prefix: str = PARALLAX_PREFIX) -> dict[str, np.ndarray]:
    """n rendered pairs from rng [seed, index]: each shard is independent, so any one can be rebuilt alone.

    prefix picks the renderer: PARALLAX_PREFIX the flying camera's small step, WIDE_PREFIX the wide baseline.
    """
    from ..sim.training_pairs import generate_parallax_pair, generate_wide_baseline_pair  # paid only when rendering

    generate = {PARALLAX_PREFIX: generate_parallax_pair, WIDE_PREFIX: generate_wide_baseline_pair}[prefix]
    rng = np.random.default_rng([seed, index])
    bank = TextureBank(rng, count=texture_count, size=texture_size)
    out = empty_shard(n, height, width)
    for i in range(n):
        pair = generate(rng, height, width, bank)
        flow = np.nan_to_num(pair.flow, nan=0.0, posinf=0.0, neginf=0.0)
        valid = pair.valid & np.isfinite(pair.flow).all(-1) & (np.abs(flow) < FLOW_STORE_LIMIT_PX).all(-1)
        out["img1"][i], out["img2"][i] = pair.img1, pair.img2
        out["flow"][i] = np.clip(flow, -FLOW_STORE_LIMIT_PX, FLOW_STORE_LIMIT_PX)
        out["valid"][i] = valid
        on_pair()
    return out


@dataclass
class _Progress:
    """Trainer-style progress lines on stderr: `[#####-----] 400/2000 pairs 4.1 pairs/s eta 6.5 min`."""

    total: int
    done: int = 0
    enabled: bool = True
    every_s: float = 10.0
    _t0: float = 0.0
    _made: int = 0
    _last: float = 0.0

    def start(self, already: int) -> None:
        """Count pairs of skipped shards as done, without letting them inflate the rate."""
        self.done, self._t0, self._last = already, time.time(), 0.0
        self._made = 0

    def tick(self, force: bool = False) -> None:
        """One pair made; prints at most every every_s seconds (and on force) so a log stays readable."""
        if not force:
            self.done += 1
            self._made += 1
        now = time.time()
        if not self.enabled or (not force and now - self._last < self.every_s):
            return
        self._last = now
        rate = self._made / max(now - self._t0, 1e-6)
        frac = self.done / max(self.total, 1)
        bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
        eta_min = (self.total - self.done) / max(rate, 1e-6) / 60
        print(f"[{bar}] {self.done}/{self.total} pairs {rate:.1f} pairs/s eta {eta_min:.1f} min",
              file=sys.stderr, flush=True)


def build_cache(out_dir: str | Path, count: int, height: int, width: int, seed: int, shard_size: int = 200,
                progress: bool = True, texture_count: int = 64, texture_size: int = 512,
                prefix: str = PARALLAX_PREFIX) -> list[Path]:
    """Render `count` pairs of height x width px into shards of `shard_size`; returns all shard paths.

    prefix: PARALLAX_PREFIX (the flying camera's parallax pairs) or WIDE_PREFIX (wide-baseline pairs); it names
    the shards, so both kinds may share a folder without mixing.

    Deterministic: shard i is rendered from rng [seed, i] with its own TextureBank (texture_count textures of
    texture_size px), so the same arguments give byte-identical files. Shards already present with the right
    pair count and shapes are skipped, so an interrupted build resumes where it stopped. Uses one OpenCV thread
    so that it can run beside a training job.
    """
    if prefix not in RENDERED_PREFIXES:
        raise ValueError(f"build_cache: prefix {prefix!r} is not one of {', '.join(RENDERED_PREFIXES)}")
    if count < 1 or shard_size < 1:
        raise ValueError(f"build_cache: count ({count}) and shard_size ({shard_size}) must be >= 1")
    if height < 16 or width < 16:
        raise ValueError(f"build_cache: height/width {height}x{width} px must be >= 16")
    cv2.setNumThreads(1)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sizes = [min(shard_size, count - start) for start in range(0, count, shard_size)]
    paths = [out / shard_name(height, width, seed, i, prefix) for i in range(len(sizes))]
    todo = [i for i, (p, n) in enumerate(zip(paths, sizes)) if not p.exists() or _shard_problem(p, height, width, n)]
    bar = _Progress(count, enabled=progress)
    bar.start(already=sum(n for i, n in enumerate(sizes) if i not in todo))
    if progress and len(todo) < len(sizes):
        print(f"{prefix} cache: {len(sizes) - len(todo)} of {len(sizes)} shards already complete in {out}",
              file=sys.stderr, flush=True)
    for i in todo:
        arrays = _render_shard(seed, i, sizes[i], height, width, texture_count, texture_size, bar.tick, prefix)
        _save_atomic(paths[i], arrays)
    bar.tick(force=True)
    return paths


@dataclass
class ParallaxCache:
    """All pairs of one cache size, stacked: img1/img2 (N,H,W,3) u8 BGR, flow (N,H,W,2) float16 px, valid (N,H,W)."""

    img1: np.ndarray
    img2: np.ndarray
    flow: np.ndarray
    valid: np.ndarray
    files: list[Path]

    def __len__(self) -> int:
        return int(self.valid.shape[0])

    @property
    def height(self) -> int:
        """Rendered height, px."""
        return int(self.valid.shape[1])

    @property
    def width(self) -> int:
        """Rendered width, px."""
        return int(self.valid.shape[2])

    @property
    def nbytes(self) -> int:
        """Memory held, bytes (about 0.9 MB per 256x320 pair)."""
        return sum(int(a.nbytes) for a in (self.img1, self.img2, self.flow, self.valid))


def cache_sizes(cache_dir: str | Path, prefix: str = PARALLAX_PREFIX) -> list[tuple[int, int]]:
    """(height, width) px of every cache size present in cache_dir, smallest area first; [] when none."""
    d = Path(cache_dir)
    if not d.is_dir():
        return []
    pattern = _shard_re(prefix)
    found = {(int(m.group(1)), int(m.group(2))) for p in d.iterdir() if (m := pattern.match(p.name))}
    return sorted(found, key=lambda hw: (hw[0] * hw[1], hw))


def load_cache(cache_dir: str | Path, height: int, width: int, verbose: bool = True,
               prefix: str = PARALLAX_PREFIX) -> ParallaxCache | None:
    """Every shard of height x width px in cache_dir (any seed) stacked in memory; None when there is none.

    The arrays are filled shard by shard into preallocated buffers, so peak memory is the cache plus one shard.
    A malformed shard is an error naming the file (delete it and rerun the build: it resumes).
    """
    d = Path(cache_dir)
    pattern = _shard_re(prefix)
    files = sorted(p for p in d.glob(f"{prefix}-{height}x{width}-s*-*.npz") if pattern.match(p.name)) if d.is_dir() else []
    if not files:
        if verbose:
            print(f"{prefix} cache: no {height}x{width} shards in {d} "
                  f"(make them with: efn-pilot train --config params/train.yaml --build-{prefix}-cache N)",
                  file=sys.stderr, flush=True)
        return None
    counts = []
    for p in files:
        problem = _shard_problem(p, height, width)
        if problem:
            raise ValueError(f"{p}: bad {prefix} shard: {problem}; delete it and rerun --build-{prefix}-cache")
        counts.append(_member_shapes(p)["valid"][0][0])
    total = int(sum(counts))
    cache = ParallaxCache(np.empty((total, height, width, 3), np.uint8), np.empty((total, height, width, 3), np.uint8),
                          np.empty((total, height, width, 2), np.float16), np.empty((total, height, width), bool), files)
    at = 0
    for p, n in zip(files, counts):
        with np.load(p) as z:
            for key in SHARD_KEYS:
                getattr(cache, key)[at:at + n] = z[key]
        at += n
    return cache


@dataclass(frozen=True)
class ParallaxAugment:
    """Cheap per-draw augmentation, so that a few thousand cached pairs look different each time they come up.

    gain/bias act on both frames together (scene brightness); frame_change is the extra per-frame gain/bias
    fraction (lighting/exposure change between frames, as in generator._photometric); noise in 0-255 units.
    """

    flip: bool = True
    channel_shuffle: bool = True
    max_gain: float = 0.25  # common gain 1 +- this
    max_bias: float = 20.0  # common bias +- this, 0-255 units
    frame_change: float = 0.08  # per-frame gain/bias +- this fraction
    noise_max: float = 4.0  # gaussian noise sigma drawn in [0, noise_max], 0-255 units


def _center_crop(a: np.ndarray, height: int, width: int) -> np.ndarray:
    """The central height x width px of an (H,W,...) array; flow values need no change under a crop."""
    top, left = (a.shape[0] - height) // 2, (a.shape[1] - width) // 2
    return a[top:top + height, left:left + width]


def _photometric_pair(rng: np.random.Generator, img1: np.ndarray, img2: np.ndarray,
                      aug: ParallaxAugment) -> tuple[np.ndarray, np.ndarray]:
    """Common gain/bias, a small per-frame gain/bias change and gaussian noise of one sigma for both frames."""
    gain = 1.0 + rng.uniform(-aug.max_gain, aug.max_gain)
    bias = rng.uniform(-aug.max_bias, aug.max_bias)
    sigma = np.float32(rng.uniform(0.0, aug.noise_max))
    out = []
    for img in (img1, img2):
        g = gain * (1.0 + rng.uniform(-aug.frame_change, aug.frame_change))
        b = bias + rng.uniform(-aug.frame_change, aug.frame_change) * 255 * 0.5
        x = img.astype(np.float32) * np.float32(g) + np.float32(b)
        if sigma > 0:
            x += rng.standard_normal(x.shape, dtype=np.float32) * sigma
        out.append(np.clip(x, 0, 255).astype(np.uint8))
    return out[0], out[1]


def sample_parallax(rng: np.random.Generator, cache: ParallaxCache, height: int | None = None,
                    width: int | None = None, aug: ParallaxAugment = ParallaxAugment()) -> FlowPair:
    """One augmented pair from the cache: img1, img2 (h,w,3) u8 BGR, flow (h,w,2) float32 px, valid (h,w) bool.

    height/width px (default: the cache's) take the central crop, which must fit inside the cache size.
    Flips negate the matching flow component; the channel order and photometric changes leave flow as is.
    """
    h = cache.height if height is None else height
    w = cache.width if width is None else width
    if h > cache.height or w > cache.width:
        raise ValueError(f"sample_parallax: {h}x{w} px does not fit in the {cache.height}x{cache.width} px cache")
    k = int(rng.integers(len(cache)))
    img1, img2 = _center_crop(cache.img1[k], h, w), _center_crop(cache.img2[k], h, w)
    flow = _center_crop(cache.flow[k], h, w).astype(np.float32)
    valid = _center_crop(cache.valid[k], h, w)
    if aug.flip:
        if rng.random() < 0.5:
            img1, img2, valid = img1[:, ::-1], img2[:, ::-1], valid[:, ::-1]
            flow = flow[:, ::-1] * np.array([-1, 1], np.float32)
        if rng.random() < 0.5:
            img1, img2, valid = img1[::-1], img2[::-1], valid[::-1]
            flow = flow[::-1] * np.array([1, -1], np.float32)
    if aug.channel_shuffle:
        order = rng.permutation(3)
        img1, img2 = img1[..., order], img2[..., order]
    img1, img2 = _photometric_pair(rng, img1, img2, aug)
    return FlowPair(img1, img2, np.ascontiguousarray(flow), np.ascontiguousarray(valid))


@dataclass(frozen=True)
class GlobalMotion:
    """A known camera-like motion added on top of a labelled pair (add_global_motion); px at the pair's size.

    Translation magnitude uniform in [0, max_shift_px] in a random direction, rotation uniform in +-max_rot_deg
    and zoom 1 +- max_scale, all about the frame centre (the generator's background ranges)."""

    max_shift_px: float = 16.0
    max_rot_deg: float = 4.0
    max_scale: float = 0.06


def add_global_motion(rng: np.random.Generator, pair: FlowPair, motion: GlobalMotion = GlobalMotion()) -> FlowPair:
    """The pair with its second frame moved by a random affine A: img2'(A p) = img2(p), flow'(x) = A(x + f(x)) - x.

    Why: the teacher-labelled real video pairs are mostly still (median kept flow 1.3 px, and the forward-backward
    check keeps static pixels more often than moving ones), so on real textures the network learned a small-flow
    prior: on dev Middlebury its flow is 0.70 / 0.56 (x / y regression slope) of the true flow, DIS medium's 1.03 /
    0.91 (results/train/shrinkage-probe.json). An exact affine on top keeps the real texture and the teacher's
    label, and makes the motion as large and as zoom-like as the synthetic pairs'. A pixel stays valid when its
    label was valid and both x + f(x) (in img2) and A(x + f(x)) (in img2') are inside the frame; the composition is
    exact for an affine A (a warp of img2 by bilinear interpolation, i.e. a slight blur)."""
    from .generator import _affine_about

    h, w = pair.flow.shape[:2]
    mag, ang = rng.uniform(0.0, motion.max_shift_px), rng.uniform(0.0, 2.0 * np.pi)
    a = _affine_about(w / 2, h / 2, rng.uniform(-motion.max_rot_deg, motion.max_rot_deg),
                      1.0 + rng.uniform(-motion.max_scale, motion.max_scale), mag * np.cos(ang), mag * np.sin(ang))
    img2 = cv2.warpAffine(pair.img2, a.astype(np.float64), (w, h), flags=cv2.INTER_LINEAR,
                          borderMode=cv2.BORDER_REFLECT)
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    px, py = xx + pair.flow[..., 0], yy + pair.flow[..., 1]
    qx = a[0, 0] * px + a[0, 1] * py + a[0, 2]
    qy = a[1, 0] * px + a[1, 1] * py + a[1, 2]
    inside = lambda x, y: (x >= 0) & (x <= w - 1) & (y >= 0) & (y <= h - 1)  # noqa: E731
    valid = inside(px, py) & inside(qx, qy)
    if pair.valid is not None:
        valid &= pair.valid
    flow = np.stack([qx - xx, qy - yy], axis=-1).astype(np.float32)
    return FlowPair(pair.img1, img2, flow, valid)
