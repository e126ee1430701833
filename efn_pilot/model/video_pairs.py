"""Real video frame pairs with teacher flow (OpenCV DIS, forward-backward checked) for the training mix.

Why: every other training pair is synthetic (layers of textures under affine motion, or the ray-cast parallax
scenes), and on real footage the network stays far behind DIS (flow-dev Middlebury EPE 2.4-2.6 against DIS
medium's 0.95) while it beats DIS on its own generated pairs. Pairs of consecutive real frames carry what the
synthetic pairs lack: real camera noise and blur, real textures at their own px scale, real motion and
occlusion statistics. Their flow is not known, so a teacher labels it: DIS at a higher-quality setting than
its medium preset, run forward and backward, and only pixels whose two flows agree are kept (valid mask).
Measured on flow-dev with the teacher settings below (TeacherParams; results/train/teacher_probe.py ->
results/train/video-teacher.json): EPE over the kept pixels
FlyingChairs 0.68 px (80% of pixels kept), Middlebury 0.49 px (91%), against 3.37 / 0.80 over all pixels.
So the labels are good where they are kept, and the rest (occlusions, out-of-frame, ambiguous) is masked out.

The pairs are built once into .npz shards of the parallax cache's layout (prefix "video"), loaded and
augmented by parallax_cache.load_cache / sample_parallax. Deterministic: the same videos, seed and size give
identical files.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from .parallax_cache import FLOW_STORE_LIMIT_PX, _Progress, _save_atomic, _shard_problem, empty_shard, shard_name
from .textures import VIDEO_SUFFIXES

VIDEO_PREFIX = "video"  # shard-name prefix of these pairs (parallax_cache.shard_name)


@dataclass(frozen=True)
class TeacherParams:
    """The labelling DIS and its forward-backward check.

    DIS starts from the MEDIUM preset and refines further (finest scale 0 = full resolution, patch stride
    2 px, more gradient-descent and variational iterations): on flow-dev this setting has 0.80 px EPE on
    Middlebury against medium's 0.95, and 0.68 against 1.02 px over the kept pixels of FlyingChairs.
    A pixel is kept when |forward(x) + backward(x + forward(x))| < fb_abs_px + fb_rel * |forward(x)|.
    """

    finest_scale: int = 0
    patch_stride_px: int = 2
    gradient_descent_iterations: int = 25
    variational_iterations: int = 10
    fb_abs_px: float = 0.5
    fb_rel: float = 0.05


@dataclass(frozen=True)
class VideoPairParams:
    """Which frame pairs are drawn and how they are cut to the training size.

    gaps: frame distances drawn uniformly (a larger gap is a larger motion; DIS's kept share falls with it);
    min_valid_share: a pair with fewer kept pixels (0-1) is redrawn; max_draws_per_pair bounds those redraws;
    min_scale..1: the frames are shrunk by a factor in this range before the crop (flow scales with them).
    """

    gaps: tuple[int, ...] = (1, 2, 3, 4, 6)
    min_valid_share: float = 0.4
    max_draws_per_pair: int = 20
    min_scale: float = 0.75


def make_teacher(p: TeacherParams = TeacherParams()) -> "cv2.DISOpticalFlow":
    """The labelling DIS instance (single OpenCV thread is the caller's business)."""
    dis = cv2.DISOpticalFlow_create(cv2.DISOPTICAL_FLOW_PRESET_MEDIUM)
    dis.setFinestScale(p.finest_scale)
    dis.setPatchStride(p.patch_stride_px)
    dis.setGradientDescentIterations(p.gradient_descent_iterations)
    dis.setVariationalRefinementIterations(p.variational_iterations)
    return dis


def forward_backward_valid(forward: np.ndarray, backward: np.ndarray, abs_px: float, rel: float) -> np.ndarray:
    """(H,W) bool: where the backward flow, sampled at each pixel's forward target, brings it back.

    forward/backward (H,W,2) px. Targets outside the frame are never kept (no backward flow there)."""
    h, w = forward.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
    mx, my = xx + forward[..., 0], yy + forward[..., 1]
    back = cv2.remap(backward.astype(np.float32), mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                     borderValue=(0.0, 0.0))
    inside = (mx >= 0) & (mx <= w - 1) & (my >= 0) & (my <= h - 1)
    mismatch = np.linalg.norm(forward + back, axis=-1)
    return inside & (mismatch < abs_px + rel * np.linalg.norm(forward, axis=-1))


def teacher_flow(dis: "cv2.DISOpticalFlow", img1: np.ndarray, img2: np.ndarray,
                 p: TeacherParams = TeacherParams()) -> tuple[np.ndarray, np.ndarray]:
    """(flow (H,W,2) float32 px img1 -> img2, valid (H,W) bool) for two (H,W,3) u8 BGR frames."""
    g1, g2 = cv2.cvtColor(img1, cv2.COLOR_BGR2GRAY), cv2.cvtColor(img2, cv2.COLOR_BGR2GRAY)
    fwd = dis.calc(g1, g2, None)
    bwd = dis.calc(g2, g1, None)
    return fwd, forward_backward_valid(fwd, bwd, p.fb_abs_px, p.fb_rel)


def read_clips(dirs: "list[str] | tuple[str, ...]", min_height: int, min_width: int,
               max_frames: int = 2000) -> list[tuple[str, list[np.ndarray]]]:
    """(name, frames) of every readable video in dirs, in name order; frames (H,W,3) u8 BGR, all of a clip.

    Image files are skipped (a pair needs two frames of one scene); so are clips with fewer than two frames
    or frames smaller than min_height x min_width px. Missing folders are skipped."""
    files = sorted(f for d in dirs if Path(d).is_dir() for f in Path(d).iterdir()
                   if f.suffix.lower() in VIDEO_SUFFIXES)
    clips = []
    for f in files:
        cap = cv2.VideoCapture(str(f))
        frames: list[np.ndarray] = []
        while len(frames) < max_frames:
            ok, img = cap.read()
            if not ok or img is None:
                break
            frames.append(img)
        cap.release()
        if len(frames) >= 2 and frames[0].shape[0] >= min_height and frames[0].shape[1] >= min_width:
            clips.append((f.name, frames))
    return clips


def _cut(rng: np.random.Generator, img1: np.ndarray, img2: np.ndarray, flow: np.ndarray, valid: np.ndarray,
         height: int, width: int, min_scale: float):
    """Shrink by a random factor (when the frame allows) and take a random height x width crop."""
    h, w = img1.shape[:2]
    lo = max(min_scale, height / h, width / w)
    s = float(rng.uniform(lo, 1.0)) if lo < 1.0 else 1.0
    if s < 1.0:
        size = (max(width, round(w * s)), max(height, round(h * s)))
        img1 = cv2.resize(img1, size, interpolation=cv2.INTER_AREA)
        img2 = cv2.resize(img2, size, interpolation=cv2.INTER_AREA)
        flow = cv2.resize(flow, size, interpolation=cv2.INTER_LINEAR) * np.array(
            [size[0] / w, size[1] / h], np.float32)
        valid = cv2.resize(valid.astype(np.uint8), size, interpolation=cv2.INTER_NEAREST) > 0
    hh, ww = img1.shape[:2]
    y0, x0 = int(rng.integers(0, hh - height + 1)), int(rng.integers(0, ww - width + 1))
    sl = (slice(y0, y0 + height), slice(x0, x0 + width))
    return img1[sl], img2[sl], flow[sl], valid[sl]


def _build_shard(rng: np.random.Generator, clips, n: int, height: int, width: int, teacher: TeacherParams,
                 pairs: VideoPairParams, on_pair) -> dict[str, np.ndarray]:
    dis = make_teacher(teacher)
    weights = np.array([len(fr) for _, fr in clips], np.float64)
    weights /= weights.sum()
    out = empty_shard(n, height, width)
    for i in range(n):
        best = None
        for _ in range(pairs.max_draws_per_pair):
            frames = clips[int(rng.choice(len(clips), p=weights))][1]
            gap = int(rng.choice(pairs.gaps))
            gap = min(gap, len(frames) - 1)
            k = int(rng.integers(0, len(frames) - gap))
            a, b = (frames[k], frames[k + gap]) if rng.random() < 0.5 else (frames[k + gap], frames[k])
            flow, valid = teacher_flow(dis, a, b, teacher)
            cut = _cut(rng, a, b, flow, valid, height, width, pairs.min_scale)
            share = float(cut[3].mean())
            if best is None or share > best[0]:
                best = (share, cut)
            if share >= pairs.min_valid_share:
                break
        _, (a, b, flow, valid) = best
        valid = valid & (np.abs(flow) < FLOW_STORE_LIMIT_PX).all(-1)
        out["img1"][i], out["img2"][i] = a, b
        out["flow"][i] = np.clip(flow, -FLOW_STORE_LIMIT_PX, FLOW_STORE_LIMIT_PX)
        out["valid"][i] = valid
        on_pair()
    return out


def build_video_cache(out_dir: str | Path, video_dirs: "list[str] | tuple[str, ...]", count: int, height: int,
                      width: int, seed: int, shard_size: int = 200, progress: bool = True,
                      teacher: TeacherParams = TeacherParams(),
                      pairs: VideoPairParams = VideoPairParams()) -> list[Path]:
    """Label `count` real frame pairs of height x width px from the videos in video_dirs into shards.

    Shard i is drawn from rng [seed, i], so the same videos and arguments give identical files, and finished
    shards are skipped (an interrupted build resumes). A ValueError when no video is usable.
    """
    if count < 1 or shard_size < 1:
        raise ValueError(f"build_video_cache: count ({count}) and shard_size ({shard_size}) must be >= 1")
    clips = read_clips(video_dirs, height, width)
    if not clips:
        raise ValueError(f"build_video_cache: no video of at least {height}x{width} px with two or more frames "
                         f"in {', '.join(map(str, video_dirs)) or '(no folders)'}")
    cv2.setNumThreads(1)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    sizes = [min(shard_size, count - start) for start in range(0, count, shard_size)]
    paths = [out / shard_name(height, width, seed, i, VIDEO_PREFIX) for i in range(len(sizes))]
    todo = [i for i, (p, n) in enumerate(zip(paths, sizes)) if not p.exists() or _shard_problem(p, height, width, n)]
    if progress:
        print(f"video pairs: {', '.join(f'{name} ({len(fr)} frames)' for name, fr in clips)}; "
              f"{len(sizes) - len(todo)} of {len(sizes)} shards already complete in {out}", file=sys.stderr,
              flush=True)
    bar = _Progress(count, enabled=progress)
    bar.start(already=sum(n for i, n in enumerate(sizes) if i not in todo))
    for i in todo:
        arrays = _build_shard(np.random.default_rng([seed, i]), clips, sizes[i], height, width, teacher, pairs,
                              bar.tick)
        _save_atomic(paths[i], arrays)
    bar.tick(force=True)
    return paths
