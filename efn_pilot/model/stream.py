"""Training batches streamed from the procedural generator in a worker process, with a size/motion curriculum."""
from __future__ import annotations

from dataclasses import dataclass, replace

import cv2
import numpy as np
import torch
from torch.utils.data import IterableDataset

from .generator import GeneratorParams, generate_pair
from .textures import TextureBank


@dataclass(frozen=True)
class Stage:
    """Curriculum stage: in force until `until_samples` samples have been seen."""

    until_samples: int
    height: int
    width: int
    max_fg_shift_px: float
    max_bg_shift_px: float


def stage_for(stages: list[Stage], samples_seen: int) -> Stage:
    """The first stage whose `until_samples` is above samples_seen (the last one forever after)."""
    for st in stages:
        if samples_seen < st.until_samples:
            return st
    return stages[-1]


def random_flip(rng: np.random.Generator, img1: np.ndarray, img2: np.ndarray, flow: np.ndarray):
    """Horizontal/vertical flips with the matching flow sign change."""
    if rng.random() < 0.5:
        img1, img2, flow = img1[:, ::-1], img2[:, ::-1], flow[:, ::-1] * np.array([-1, 1], np.float32)
    if rng.random() < 0.5:
        img1, img2, flow = img1[::-1], img2[::-1], flow[::-1] * np.array([1, -1], np.float32)
    return img1, img2, flow


class GeneratedBatches(IterableDataset):
    """Endless (B,6,H,W) float 0-255 / (B,2,H,W) px batches; deterministic given seed and start_samples."""

    def __init__(self, stages: list[Stage], batch_size: int, seed: int, start_samples: int = 0,
                 base: GeneratorParams = GeneratorParams(), texture_count: int = 96) -> None:
        self.stages = stages
        self.batch_size = batch_size
        self.seed = seed
        self.start_samples = start_samples
        self.base = base
        self.texture_count = texture_count

    def __iter__(self):
        cv2.setNumThreads(1)
        torch.set_num_threads(1)
        info = torch.utils.data.get_worker_info()
        wid = info.id if info is not None else 0
        rng = np.random.default_rng([self.seed, self.start_samples, wid])
        bank = TextureBank(rng, count=self.texture_count)
        seen = self.start_samples
        while True:
            st = stage_for(self.stages, seen)
            params = replace(self.base, max_fg_shift_px=st.max_fg_shift_px, max_bg_shift_px=st.max_bg_shift_px)
            ims, flows = [], []
            for _ in range(self.batch_size):
                pair = generate_pair(rng, bank, st.height, st.width, params)
                a, b, f = random_flip(rng, pair.img1, pair.img2, pair.flow)
                ims.append(np.concatenate([a, b], axis=2).transpose(2, 0, 1))
                flows.append(f.transpose(2, 0, 1))
            seen += self.batch_size
            yield (torch.from_numpy(np.ascontiguousarray(np.stack(ims))).float(),
                   torch.from_numpy(np.ascontiguousarray(np.stack(flows))))
