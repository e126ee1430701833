"""Training batches streamed from the procedural generator in a worker process, with a size/motion curriculum,
optionally mixed with rendered 3D parallax pairs and teacher-labelled real video pairs from pre-built caches."""
from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from pathlib import Path

import cv2
import numpy as np
import torch
from torch.utils.data import IterableDataset

from ..prealign import PreAlignment, ShiftEstimator
from .generator import GeneratorParams, generate_pair
from .parallax_cache import (PARALLAX_PREFIX, WIDE_PREFIX, GlobalMotion, ParallaxCache, add_global_motion,
                             cache_sizes, load_cache, sample_parallax)
from .sharpen import SharpenParams, sharpen_pair
from .textures import TextureBank, load_photos


@dataclass(frozen=True)
class Stage:
    """Curriculum stage: in force until `until_samples` samples have been seen."""

    until_samples: int
    height: int
    width: int
    max_fg_shift_px: float
    max_bg_shift_px: float
    large_shift_fraction: float = 0.0  # share of layers moved by the large-motion tail (GeneratorParams)
    max_large_shift_px: float = 0.0  # upper end of that tail, px


def stage_for(stages: list[Stage], samples_seen: int) -> Stage:
    """The first stage whose `until_samples` is above samples_seen (the last one forever after)."""
    for st in stages:
        if samples_seen < st.until_samples:
            return st
    return stages[-1]


def stages_ahead(stages: list[Stage], samples_seen: int) -> list[Stage]:
    """The current stage at samples_seen and every later one: the sizes a run resumed there will still train at."""
    current = stage_for(stages, samples_seen)
    return [st for st in stages if st.until_samples >= current.until_samples]


def random_flip(rng: np.random.Generator, img1: np.ndarray, img2: np.ndarray,
                flow: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Horizontal/vertical flips with the matching flow sign change."""
    if rng.random() < 0.5:
        img1, img2, flow = img1[:, ::-1], img2[:, ::-1], flow[:, ::-1] * np.array([-1, 1], np.float32)
    if rng.random() < 0.5:
        img1, img2, flow = img1[::-1], img2[::-1], flow[::-1] * np.array([1, -1], np.float32)
    return img1, img2, flow


def prealign_pair(aligner: ShiftEstimator, img1: np.ndarray, img2: np.ndarray,
                  flow: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(img1, img2, flow px) -> the pair as a pre-aligned chunk: frame 2 moved by the pair's measured integer shift
    s (edge-replicated: a training crop has no content beyond it) and the label's flow minus s; unchanged where
    the gates reject the shift (prealign.ShiftEstimator, the daemon's defaults)."""
    h, w = img1.shape[:2]
    m = min(h, w) // 2
    dx, dy = (int(v) for v in aligner.shifts(img1, img2, ((slice(0, h), slice(0, w)),), m)[0])
    if dx == 0 and dy == 0:
        return img1, img2, flow
    big = cv2.copyMakeBorder(img2, m, m, m, m, cv2.BORDER_REPLICATE)
    moved = np.ascontiguousarray(big[m + dy:m + dy + h, m + dx:m + dx + w])
    return img1, moved, (flow - np.array([dx, dy], flow.dtype)).astype(flow.dtype, copy=False)


class GeneratedBatches(IterableDataset):
    """Endless (x, gt, valid) batches: x (B,6,H,W) float 0-255, gt (B,2,H,W) px, valid (B,1,H,W) float32 0/1.

    Each sample is a generated FlyingChairs-style pair, or, with probability parallax_fraction, a rendered 3D
    parallax pair from the cache in parallax_cache_dir (see parallax_cache.py); valid is all ones for generated
    pairs and the occlusion/out-of-view mask for rendered ones. Deterministic given seed, start_samples and the
    cache contents; with parallax off (fraction 0 or no cache) the stream is the same as before the mix existed.
    With photo_fraction > 0 that share of the generator's textures are crops of real images from photo_dirs
    (videos or image files; TextureBank), the same images for a given seed and folder contents. With
    flat_fraction > 0 that share of them are textureless surfaces (textures.flat_texture). base.clean_fraction > 0
    leaves that share of the generated pairs without blur, noise and brightness/contrast change. With
    video_fraction > 0 that share of the samples are real video frame pairs labelled by a teacher flow
    (video_pairs.py; valid = its forward-backward check) from the cache in video_cache_dir; one random number
    picks parallax, video or generated, drawn only when a cache is in use, so without the video cache the
    stream is the same as before it existed. With sharpen_fraction > 0 that share of all pairs, whatever their
    source, get both frames through the same random unsharp mask (sharpen.py; label unchanged). With
    wide_fraction > 0 that share of the samples are rendered wide-baseline pairs (a camera step of 5-100 px of
    parallax, sim.training_pairs.generate_wide_baseline_pair) from the cache in wide_cache_dir, picked by the
    same random number after parallax and video, so streams without that cache are unchanged too. With
    prealign_fraction > 0 that share of all pairs is pre-aligned as the daemon's perception.prealign does it to a
    chunk (prealign_pair; the same gates), so the network learns the residual motion it is given then; the random
    number is drawn only for a share strictly between 0 and 1, so at 0 and at 1 the samples are those of the same
    stream without it.
    """

    def __init__(self, stages: list[Stage], batch_size: int, seed: int, start_samples: int = 0,
                 base: GeneratorParams = GeneratorParams(), texture_count: int = 96,
                 parallax_cache_dir: str = "", parallax_fraction: float = 0.0,
                 photo_dirs: tuple[str, ...] = (), photo_fraction: float = 0.0,
                 flat_fraction: float = 0.0, video_cache_dir: str = "", video_fraction: float = 0.0,
                 video_motion_fraction: float = 0.0, video_motion: GlobalMotion = GlobalMotion(),
                 sharpen_fraction: float = 0.0, sharpen: SharpenParams = SharpenParams(),
                 wide_cache_dir: str = "", wide_fraction: float = 0.0, prealign_fraction: float = 0.0) -> None:
        if not 0.0 <= prealign_fraction <= 1.0:
            raise ValueError(f"prealign_fraction must be in [0, 1], got {prealign_fraction}")
        if not 0.0 <= sharpen_fraction <= 1.0:
            raise ValueError(f"sharpen_fraction must be in [0, 1], got {sharpen_fraction}")
        if not 0.0 <= video_motion_fraction <= 1.0:
            raise ValueError(f"video_motion_fraction must be in [0, 1], got {video_motion_fraction}")
        if not 0.0 <= flat_fraction <= 1.0:
            raise ValueError(f"flat_fraction must be in [0, 1], got {flat_fraction}")
        if not 0.0 <= photo_fraction <= 1.0:
            raise ValueError(f"photo_fraction must be in [0, 1], got {photo_fraction}")
        if not 0.0 <= parallax_fraction <= 1.0:
            raise ValueError(f"parallax_fraction must be in [0, 1], got {parallax_fraction}")
        if not 0.0 <= video_fraction <= 1.0:
            raise ValueError(f"video_fraction must be in [0, 1], got {video_fraction}")
        if not 0.0 <= wide_fraction <= 1.0:
            raise ValueError(f"wide_fraction must be in [0, 1], got {wide_fraction}")
        if parallax_fraction + video_fraction + wide_fraction > 1.0:
            raise ValueError(f"parallax_fraction + video_fraction + wide_fraction must be at most 1, got "
                             f"{parallax_fraction} + {video_fraction} + {wide_fraction}")
        self.stages = stages
        self.batch_size = batch_size
        self.seed = seed
        self.start_samples = start_samples
        self.base = base
        self.texture_count = texture_count
        self.parallax_cache_dir = parallax_cache_dir
        self.parallax_fraction = parallax_fraction
        self.photo_dirs = tuple(photo_dirs)
        self.photo_fraction = photo_fraction
        self.flat_fraction = flat_fraction
        self.video_cache_dir = video_cache_dir
        self.video_fraction = video_fraction
        self.video_motion_fraction = video_motion_fraction
        self.video_motion = video_motion
        self.sharpen_fraction = sharpen_fraction
        self.sharpen = sharpen
        self.wide_cache_dir = wide_cache_dir
        self.wide_fraction = wide_fraction
        self.prealign_fraction = prealign_fraction

    def _load_parallax(self, announce: bool) -> ParallaxCache | None:
        """The rendered parallax cache, loaded once per worker; None (after one warning line) when there is none."""
        return self._load_cache(self.parallax_cache_dir, self.parallax_fraction, PARALLAX_PREFIX,
                                "parallax", announce)

    def _load_video(self, announce: bool) -> ParallaxCache | None:
        """The teacher-labelled video pair cache, loaded once per worker; None (after a warning) when absent."""
        from .video_pairs import VIDEO_PREFIX

        return self._load_cache(self.video_cache_dir, self.video_fraction, VIDEO_PREFIX, "video", announce)

    def _load_wide(self, announce: bool) -> ParallaxCache | None:
        """The rendered wide-baseline pair cache, loaded once per worker; None (after a warning) when absent."""
        return self._load_cache(self.wide_cache_dir, self.wide_fraction, WIDE_PREFIX, "wide", announce)

    def _load_cache(self, cache_dir: str, fraction: float, prefix: str, kind: str,
                    announce: bool) -> ParallaxCache | None:
        """A pair cache of one kind; None when its fraction is 0 or it has no shards (with one warning line).

        Of the sizes present, the smallest one that covers the largest stage still ahead (the stage of
        start_samples and the ones after it) is taken, so a resumed run is not served centre crops of a larger
        cache left from a stage it has passed; stages smaller than the chosen size get a centre crop. Failing
        that, the largest size, which then serves only the stages it covers.
        """
        if fraction <= 0.0:
            return None
        sizes = cache_sizes(cache_dir, prefix) if cache_dir else []
        if not sizes:
            if announce:
                print(f"warning: {kind}_fraction {fraction} but no {kind} cache in '{cache_dir}'; training "
                      f"without it (build it: efn-pilot train --config params/train.yaml --build-{kind}-cache N)",
                      file=sys.stderr, flush=True)
            return None
        ahead = stages_ahead(self.stages, self.start_samples)
        need_h, need_w = max(st.height for st in ahead), max(st.width for st in ahead)
        covering = [hw for hw in sizes if hw[0] >= need_h and hw[1] >= need_w]
        h, w = covering[0] if covering else sizes[-1]
        cache = load_cache(cache_dir, h, w, verbose=announce, prefix=prefix)
        if cache is not None and announce:
            print(f"{kind} mix: {len(cache)} pairs of {h}x{w} px from {cache_dir} "
                  f"({len(cache.files)} shards, {cache.nbytes / 2**30:.1f} GiB), fraction {fraction}",
                  file=sys.stderr, flush=True)
        return cache

    def __iter__(self):
        cv2.setNumThreads(1)
        torch.set_num_threads(1)
        info = torch.utils.data.get_worker_info()
        wid = info.id if info is not None else 0
        rng = np.random.default_rng([self.seed, self.start_samples, wid])
        photos = load_photos(self.photo_dirs, np.random.default_rng([self.seed, 7])) if self.photo_fraction else []
        if self.photo_fraction and wid == 0:
            print(f"photo textures: {len(photos)} real images from {', '.join(self.photo_dirs) or '(none)'}, "
                  f"fraction {self.photo_fraction}" + ("" if photos else ": none found, procedural only"),
                  file=sys.stderr, flush=True)
            for d in self.photo_dirs:
                if not Path(d).is_dir():  # a fresh clone has no photo bank: say so, instead of training without it
                    print(f"warning: photo_dirs: '{d}' is not a folder, skipped (the photo bank: efn-pilot train "
                          f"--fetch-photos {d})", file=sys.stderr, flush=True)
        if self.base.clean_fraction and wid == 0:
            print(f"clean pairs: fraction {self.base.clean_fraction} of the generated pairs (no blur, noise or "
                  f"photometric change)", file=sys.stderr, flush=True)
        if self.base.thin_fraction and wid == 0:
            print(f"thin objects: fraction {self.base.thin_fraction} of the generated foreground objects (chair-like "
                  f"frames, branches, wires)", file=sys.stderr, flush=True)
        if self.base.small_object_fraction and wid == 0:
            print(f"small objects: fraction {self.base.small_object_fraction} of the generated foreground objects",
                  file=sys.stderr, flush=True)
        if self.base.object_flat_fraction and wid == 0:
            print(f"textureless objects: fraction {self.base.object_flat_fraction} of the generated foreground objects",
                  file=sys.stderr, flush=True)
        if self.sharpen_fraction and wid == 0:
            print(f"sharpened pairs: fraction {self.sharpen_fraction} of all pairs (unsharp mask, sigma "
                  f"{self.sharpen.sigma_px} px, amount {self.sharpen.amount})", file=sys.stderr, flush=True)
        if self.flat_fraction and wid == 0:
            print(f"textureless surfaces: fraction {self.flat_fraction} of the generator's textures", file=sys.stderr,
                  flush=True)
        bank = TextureBank(rng, count=self.texture_count, photos=photos, photo_fraction=self.photo_fraction,
                           flat_fraction=self.flat_fraction)
        cache = self._load_parallax(announce=wid == 0)
        video = self._load_video(announce=wid == 0)
        wide = self._load_wide(announce=wid == 0)
        wide_lo = self.parallax_fraction + self.video_fraction  # the wide pairs' slice of the one random number
        told: set[tuple[int, int]] = set()
        aligner = ShiftEstimator(PreAlignment())
        if self.prealign_fraction and wid == 0:
            print(f"pre-aligned pairs: fraction {self.prealign_fraction} of all pairs (frame 2 moved by the pair's "
                  f"phase-correlation shift, as perception.prealign does per chunk)", file=sys.stderr, flush=True)
        seen = self.start_samples
        while True:
            st = stage_for(self.stages, seen)
            params = replace(self.base, max_fg_shift_px=st.max_fg_shift_px, max_bg_shift_px=st.max_bg_shift_px,
                             large_shift_fraction=st.large_shift_fraction, max_large_shift_px=st.max_large_shift_px)
            mix = cache is not None and cache.height >= st.height and cache.width >= st.width
            if cache is not None and not mix and (st.height, st.width) not in told and wid == 0:
                told.add((st.height, st.width))
                print(f"parallax mix: cache is {cache.height}x{cache.width} px, smaller than the "
                      f"{st.height}x{st.width} px stage; generated pairs only in this stage", file=sys.stderr, flush=True)
            video_mix = video is not None and video.height >= st.height and video.width >= st.width
            wide_mix = wide is not None and wide.height >= st.height and wide.width >= st.width
            ims, flows, valids = [], [], []
            for _ in range(self.batch_size):
                u = rng.random() if (mix or video_mix or wide_mix) else 1.0
                source = cache if mix and u < self.parallax_fraction else video if (
                    video_mix and self.parallax_fraction <= u < wide_lo) else wide if (
                    wide_mix and wide_lo <= u < wide_lo + self.wide_fraction) else None
                if source is not None:
                    pair = sample_parallax(rng, source, st.height, st.width)
                    # drawn only when the share is on, so streams without it are unchanged
                    if source is video and self.video_motion_fraction > 0 and rng.random() < self.video_motion_fraction:
                        pair = add_global_motion(rng, pair, self.video_motion)
                    a, b, f, v = pair.img1, pair.img2, pair.flow, pair.valid.astype(np.float32)
                else:
                    pair = generate_pair(rng, bank, st.height, st.width, params)
                    a, b, f = random_flip(rng, pair.img1, pair.img2, pair.flow)
                    v = np.ones(f.shape[:2], np.float32)
                # every source; drawn only when the share is on, so streams without it are unchanged
                if self.sharpen_fraction > 0 and rng.random() < self.sharpen_fraction:
                    a, b = sharpen_pair(rng, a, b, self.sharpen)
                if self.prealign_fraction >= 1.0 or (self.prealign_fraction > 0
                                                     and rng.random() < self.prealign_fraction):
                    a, b, f = prealign_pair(aligner, a, b, f)
                ims.append(np.concatenate([a, b], axis=2).transpose(2, 0, 1))
                flows.append(f.transpose(2, 0, 1))
                valids.append(v[None])
            seen += self.batch_size
            yield (torch.from_numpy(np.ascontiguousarray(np.stack(ims))).float(),
                   torch.from_numpy(np.ascontiguousarray(np.stack(flows))),
                   torch.from_numpy(np.ascontiguousarray(np.stack(valids))))
