"""`efn-pilot train`: resumable, seeded training on 2 CPU cores (bf16 autocast where the CPU has it) or CUDA."""
from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TextIO

import cv2
import numpy as np
import torch
import torch.nn.functional as F
import yaml

from ..flow import read_flo
from ..outputs import check_writable, check_writable_dir
from ..types import ModelError
from .datasets import DatasetError, read_csv
from .generator import GeneratorParams
from .loss import epe, multiscale_loss
from .network import (COST_FINE_STRIDE_PX, COST_STRIDE_PX, MAX_COST_FINE_RADIUS, MAX_COST_RADIUS,
                      MAX_FRAME2_SHIFT_PX, EdgeFlowNet, NetworkSpec, count_parameters)
from .parallax_cache import WIDE_PREFIX, GlobalMotion, build_cache
from .video_pairs import build_video_cache
from .stream import GeneratedBatches, Stage


@dataclass
class TrainConfig:
    """Keys of params/train.yaml (documented there)."""

    seed: int = 1
    batch_size: int = 8
    lr: float = 2e-4
    lr_warmup_steps: int = 300
    lr_anneal_from_samples: int = 0
    lr_final: float = 1e-6
    weight_decay: float = 0.0
    grad_clip: float = 10.0
    total_samples: int = 2_000_000
    threads: int = 2
    workers: int = 1
    bf16: bool | str = "auto"
    stages: list[dict] = field(default_factory=list)
    log_every: int = 20
    eval_every: int = 500
    checkpoint_every: int = 250
    run_dir: str = "runs/train"
    shipped_checkpoint: str = "models/checkpoint-fp16.pt"
    dev_pairs: str = "../shared/data/flow-dev/pairs.csv"
    dev_datasets: list[str] = field(default_factory=lambda: ["FlyingChairs", "Middlebury"])
    width: int = 32
    flow_scale: float = 4.0
    prefilter_sigma_px: float = 0.0
    enc1_int8_weights: bool = False
    enc1_int8_activations: bool = False
    trunk_int8_activations: bool = False
    context_dilations: list[int] = field(default_factory=list)
    context_lr_scale: float = 1.0
    decoder_skips: bool = False
    frame2_shifts_px: int = 0
    frame2_lr_scale: float = 30.0
    cost_radius: int = 0
    cost_fine_radius: int = 0
    cost_lr_scale: float = 100.0
    cost_aux_weight: float = 0.1
    parallax_cache: str = "runs/parallax-cache"
    parallax_fraction: float = 0.0
    video_dirs: list[str] = field(default_factory=list)
    video_cache: str = "runs/video-cache"
    video_fraction: float = 0.0
    video_motion_fraction: float = 0.0
    video_motion_max_px: float = 16.0
    wide_cache: str = "runs/wide-cache"
    wide_fraction: float = 0.0
    photo_dirs: list[str] = field(default_factory=list)
    photo_fraction: float = 0.0
    flat_fraction: float = 0.0
    clean_fraction: float = 0.0
    thin_fraction: float = 0.0
    small_object_fraction: float = 0.0
    object_flat_fraction: float = 0.0
    sharpen_fraction: float = 0.0
    prealign_fraction: float = 0.0
    ema_decay: float = 0.0
    label_clip_px: float = 50.0
    uncertainty_stop_grad: bool = False

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Type and range checks of every key (the ranges written in params/train.yaml); a ValueError names the key
        and its allowed range. Numbers written as strings ("1e-4": YAML 1.1 reads a float without a dot as text)
        are converted, so the fields hold int/float afterwards.

        Called on construction and again after --set, since setattr bypasses __post_init__. Why all of them: a bad
        value surfaced only inside training (log_every 0: ZeroDivisionError after the first step; lr "1e-4": a
        TypeError in AdamW; a bad stage at the first batch), hours into a run for the checkpoint or eval intervals.
        """
        self._validate_run()
        self._validate_paths()
        self.stage_list()  # the curriculum: its errors at startup, not at the first batch
        self.parallax_fraction = _share("parallax_fraction", self.parallax_fraction, "0 = generated pairs only")
        if not isinstance(self.parallax_cache, str):
            raise ValueError(f"parallax_cache: {self.parallax_cache!r} is not a folder path (string)")
        self.video_fraction = _share("video_fraction", self.video_fraction, "0 = no real video pairs")
        self.wide_fraction = _share("wide_fraction", self.wide_fraction, "0 = no wide-baseline pairs")
        if not isinstance(self.wide_cache, str):
            raise ValueError(f"wide_cache: {self.wide_cache!r} is not a folder path (string)")
        if self.parallax_fraction + self.video_fraction + self.wide_fraction > 1.0:
            raise ValueError(f"parallax_fraction + video_fraction + wide_fraction: {self.parallax_fraction} + "
                             f"{self.video_fraction} + {self.wide_fraction} is over 1 (the rest of the samples are "
                             f"generated pairs)")
        self.video_motion_fraction = _share("video_motion_fraction", self.video_motion_fraction,
                                            "0 = video pairs keep their own motion only")
        self.video_motion_max_px = _in_range("video_motion_max_px", self.video_motion_max_px, 0.0, 100.0, "px")
        if not isinstance(self.video_cache, str):
            raise ValueError(f"video_cache: {self.video_cache!r} is not a folder path (string)")
        self.photo_fraction = _share("photo_fraction", self.photo_fraction, "0 = procedural textures only")
        self.flat_fraction = _share("flat_fraction", self.flat_fraction, "0 = no textureless surfaces")
        self.clean_fraction = _share("clean_fraction", self.clean_fraction, "0 = every pair degraded")
        self.thin_fraction = _share("thin_fraction", self.thin_fraction, "0 = compact silhouettes only")
        self.small_object_fraction = _share("small_object_fraction", self.small_object_fraction,
                                            "0 = regular object sizes only")
        self.object_flat_fraction = _share("object_flat_fraction", self.object_flat_fraction,
                                           "0 = objects textured like the rest")
        self.sharpen_fraction = _share("sharpen_fraction", self.sharpen_fraction, "0 = frames as sourced")
        self.prealign_fraction = _share("prealign_fraction", self.prealign_fraction, "0 = pairs as sourced")
        f = self.ema_decay
        if isinstance(f, bool) or not isinstance(f, (int, float)) or not 0.0 <= float(f) < 1.0:
            raise ValueError(f"ema_decay: {f!r} is not in [0, 1) (0 = no weight averaging)")
        self.ema_decay = float(f)
        self.label_clip_px = _in_range("label_clip_px", self.label_clip_px, 1.0, 1000.0, "px")
        self.prefilter_sigma_px = _in_range("prefilter_sigma_px", self.prefilter_sigma_px, 0.0, 3.0, "px")
        if not isinstance(self.enc1_int8_weights, bool):
            raise ValueError(f"enc1_int8_weights: {self.enc1_int8_weights!r} is not true or false")
        if not isinstance(self.enc1_int8_activations, bool):
            raise ValueError(f"enc1_int8_activations: {self.enc1_int8_activations!r} is not true or false")
        if not isinstance(self.trunk_int8_activations, bool):
            raise ValueError(f"trunk_int8_activations: {self.trunk_int8_activations!r} is not true or false")
        d = self.context_dilations
        if not isinstance(d, list) or len(d) > 4 or not all(
                isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 8 for v in d):
            raise ValueError(f"context_dilations: {d!r} is not a list of at most 4 dilations, each an integer 1-8 "
                             f"([] = the paper's layout)")
        self.context_lr_scale = _in_range("context_lr_scale", self.context_lr_scale, 0.1, 100.0, "x lr")
        if not isinstance(self.decoder_skips, bool):
            raise ValueError(f"decoder_skips: {self.decoder_skips!r} is not true or false")
        f2 = self.frame2_shifts_px
        if isinstance(f2, bool) or not isinstance(f2, int) or not 0 <= f2 <= MAX_FRAME2_SHIFT_PX:
            raise ValueError(f"frame2_shifts_px: {f2!r} is not an integer 0-{MAX_FRAME2_SHIFT_PX} px (0 = off)")
        self.frame2_lr_scale = _in_range("frame2_lr_scale", self.frame2_lr_scale, 0.1, 1000.0, "x lr")
        cr = self.cost_radius
        if isinstance(cr, bool) or not isinstance(cr, int) or not 0 <= cr <= MAX_COST_RADIUS:
            raise ValueError(f"cost_radius: {cr!r} is not an integer 0-{MAX_COST_RADIUS} cells at 1/8 (0 = off)")
        cf = self.cost_fine_radius
        if isinstance(cf, bool) or not isinstance(cf, int) or not 0 <= cf <= MAX_COST_FINE_RADIUS:
            raise ValueError(f"cost_fine_radius: {cf!r} is not an integer 0-{MAX_COST_FINE_RADIUS} cells at 1/4 "
                             "(0 = off)")
        if cf and not cr:
            raise ValueError(f"cost_fine_radius: {cf} needs cost_radius > 0 (the fine volume reads its feature stack)")
        self.cost_lr_scale = _in_range("cost_lr_scale", self.cost_lr_scale, 0.1, 1000.0, "x lr")
        self.cost_aux_weight = _in_range("cost_aux_weight", self.cost_aux_weight, 0.0, 10.0, "(loss weight)")
        if not isinstance(self.uncertainty_stop_grad, bool):
            raise ValueError(f"uncertainty_stop_grad: {self.uncertainty_stop_grad!r} is not true or false")
        if self.bf16 not in (True, False, "auto"):
            raise ValueError(f"bf16: {self.bf16!r} is not one of auto, true, false")
        if isinstance(self.photo_dirs, str):
            self.photo_dirs = [self.photo_dirs]
        if not isinstance(self.photo_dirs, list) or not all(isinstance(d, str) for d in self.photo_dirs):
            raise ValueError(f"photo_dirs: {self.photo_dirs!r} is not a list of folder paths")
        if isinstance(self.video_dirs, str):
            self.video_dirs = [self.video_dirs]
        if not isinstance(self.video_dirs, list) or not all(isinstance(d, str) for d in self.video_dirs):
            raise ValueError(f"video_dirs: {self.video_dirs!r} is not a list of folder paths")

    def _validate_run(self) -> None:
        """The optimiser, schedule, run-length, hardware and network-size keys (int or float, each in its range)."""
        self.seed = _int_in("seed", self.seed, 0, MAX_SEED, "")
        self.batch_size = _int_in("batch_size", self.batch_size, 1, 64, "samples per step")
        self.lr = _in_range("lr", self.lr, 1e-6, 1e-3, "(AdamW learning rate)")
        self.lr_warmup_steps = _int_in("lr_warmup_steps", self.lr_warmup_steps, 0, 10_000, "steps")
        self.lr_anneal_from_samples = _int_in("lr_anneal_from_samples", self.lr_anneal_from_samples, 0, MAX_SAMPLES,
                                              "samples (0 = constant lr)")
        self.lr_final = _in_range("lr_final", self.lr_final, 0.0, 1e-3, "(AdamW learning rate at total_samples)")
        if self.lr_anneal_from_samples and self.lr_final > self.lr:
            raise ValueError(f"lr_final: {self.lr_final:g} is above lr {self.lr:g} (the anneal only lowers the rate)")
        self.weight_decay = _in_range("weight_decay", self.weight_decay, 0.0, 0.1, "(AdamW decoupled decay)")
        self.grad_clip = _in_range("grad_clip", self.grad_clip, 0.1, 1000.0, "(gradient L2 norm)")
        self.total_samples = _int_in("total_samples", self.total_samples, 1, MAX_SAMPLES, "samples")
        self.threads = _int_in("threads", self.threads, 1, 64, "torch threads")
        self.workers = _int_in("workers", self.workers, 0, 8, "worker processes")
        self.log_every = _int_in("log_every", self.log_every, 1, MAX_INTERVAL_STEPS, "steps")
        self.eval_every = _int_in("eval_every", self.eval_every, 1, MAX_INTERVAL_STEPS, "steps")
        self.checkpoint_every = _int_in("checkpoint_every", self.checkpoint_every, 1, MAX_INTERVAL_STEPS, "steps")
        self.width = _int_in("width", self.width, 4, 256, "channels")
        self.flow_scale = _in_range("flow_scale", self.flow_scale, 0.1, 100.0, "px per unit of head output")

    def _validate_paths(self) -> None:
        """The file and folder keys are strings, dev_datasets a list of dataset names."""
        for key in ("run_dir", "shipped_checkpoint", "dev_pairs"):
            if not isinstance(getattr(self, key), str) or not getattr(self, key):
                raise ValueError(f"{key}: {getattr(self, key)!r} is not a path (a non-empty string)")
        if isinstance(self.dev_datasets, str):
            self.dev_datasets = [self.dev_datasets]
        if not isinstance(self.dev_datasets, list) or not all(isinstance(d, str) for d in self.dev_datasets):
            raise ValueError(f"dev_datasets: {self.dev_datasets!r} is not a list of dataset names")

    def stage_list(self) -> list[Stage]:
        """The curriculum as Stage values; one full-size stage when the config has none.

        A ValueError names the stage (by position) and the bad key or value.
        """
        if not isinstance(self.stages, list):
            raise ValueError(f"stages: {self.stages!r} is not a list of stages ({{until_samples, height, width, "
                             f"max_fg_shift_px, max_bg_shift_px}} each)")
        out = [_stage(i, s) for i, s in enumerate(self.stages)]
        for i in range(1, len(out)):
            if out[i].until_samples <= out[i - 1].until_samples:
                raise ValueError(f"stages[{i}].until_samples: {out[i].until_samples} must be above stages[{i - 1}]'s "
                                 f"{out[i - 1].until_samples} (a stage is in force until that many samples)")
        return out or [Stage(10**12, 256, 320, 40.0, 15.0)]


MAX_SEED = 2**32 - 1  # numpy and torch both take seeds in [0, 2^32)
MAX_SAMPLES = 10**12  # total_samples and a stage's until_samples (the default single stage runs until 10^12)
MAX_INTERVAL_STEPS = 1_000_000_000  # log_every, eval_every, checkpoint_every: more steps than a run = never
STAGE_REQUIRED = ("until_samples", "height", "width", "max_fg_shift_px", "max_bg_shift_px")
MAX_STAGE_SHIFT_PX = 500.0  # max_fg/bg/large_shift_px of a stage


def _stage(i: int, s: object) -> Stage:
    """stages[i] of the config as a Stage, every value type- and range-checked; ValueError naming the stage key."""
    known = set(Stage.__dataclass_fields__)
    if not isinstance(s, dict) or set(s) - known or not set(STAGE_REQUIRED) <= set(s):
        raise ValueError(f"stages[{i}]: {s!r} needs {', '.join(STAGE_REQUIRED)} (optional large_shift_fraction, "
                         f"max_large_shift_px); allowed keys: {', '.join(sorted(known))}")
    key = f"stages[{i}]"
    if not all(_is_whole(s[k]) and int(_number(s[k])) > 0 and int(_number(s[k])) % 16 == 0  # type: ignore[arg-type]
               for k in ("height", "width")):
        raise ValueError(f"{key}: height/width {s['height']}x{s['width']} px must be positive multiples of 16")
    return Stage(
        until_samples=_int_in(f"{key}.until_samples", s["until_samples"], 1, MAX_SAMPLES, "samples"),
        height=int(_number(s["height"])), width=int(_number(s["width"])),  # type: ignore[arg-type]
        max_fg_shift_px=_in_range(f"{key}.max_fg_shift_px", s["max_fg_shift_px"], 0.0, MAX_STAGE_SHIFT_PX, "px"),
        max_bg_shift_px=_in_range(f"{key}.max_bg_shift_px", s["max_bg_shift_px"], 0.0, MAX_STAGE_SHIFT_PX, "px"),
        large_shift_fraction=_share(f"{key}.large_shift_fraction", s.get("large_shift_fraction", 0.0),
                                    "0 = no large-motion tail"),
        max_large_shift_px=_in_range(f"{key}.max_large_shift_px", s.get("max_large_shift_px", 0.0), 0.0,
                                     MAX_STAGE_SHIFT_PX, "px"))


def _share(key: str, value: object, zero_means: str) -> float:
    """value as a float share in [0, 1]; a ValueError naming the key, its range and what 0 means otherwise."""
    if not _is_number_in(value, 0.0, 1.0):
        raise ValueError(f"{key}: {value!r} is not a share in [0, 1] ({zero_means})")
    return float(_number(value))  # type: ignore[arg-type]


def _in_range(key: str, value: object, lo: float, hi: float, unit: str) -> float:
    """value as a float in [lo, hi]; a ValueError naming the key, its range and unit otherwise."""
    if not _is_number_in(value, lo, hi):
        raise ValueError(f"{key}: {value!r} is not in [{lo:g}, {hi:g}] {unit}".rstrip())
    return float(_number(value))  # type: ignore[arg-type]


def _int_in(key: str, value: object, lo: int, hi: int, unit: str) -> int:
    """value as an int in [lo, hi] (3000000, 3e6 and "3e6" alike); a ValueError naming the key, range and unit."""
    if not (_is_whole(value) and _is_number_in(value, lo, hi)):
        raise ValueError(f"{key}: {value!r} is not a whole number in [{lo}, {hi}] {unit}".rstrip())
    n = _number(value)
    return n if isinstance(n, int) else int(n)  # type: ignore[arg-type]


def _number(value: object) -> int | float | None:
    """An int or float as is, a numeric string ("1e-4", which YAML 1.1 leaves as text) as a float; else None.

    Booleans are not numbers here: `threads: yes` is a mistake, not 1."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return value
    if isinstance(value, str):
        try:
            return float(value.strip())
        except ValueError:
            return None
    return None


def _is_whole(value: object) -> bool:
    n = _number(value)
    return isinstance(n, int) or (isinstance(n, float) and n.is_integer())


def _is_number_in(value: object, lo: float, hi: float) -> bool:
    n = _number(value)
    return n is not None and lo <= float(n) <= hi  # NaN compares false: refused


NATIVE_BF16_CPU_FLAGS = ("amx_bf16", "avx512_bf16")


def cpu_flags(cpuinfo: str | Path = "/proc/cpuinfo") -> set[str]:
    """The CPU feature flags Linux reports (empty where there is no /proc/cpuinfo)."""
    try:
        text = Path(cpuinfo).read_text()
    except OSError:
        return set()
    for line in text.splitlines():
        if line.startswith("flags"):
            return set(line.split(":", 1)[1].split())
    return set()


def resolve_bf16(setting: bool | str, device: str, flags: set[str] | None = None) -> tuple[bool, str]:
    """Whether to train under bf16 autocast, and why (printed at start).

    bf16 pays only where the hardware computes it: on a CPU without AMX or AVX512-BF16, PyTorch emulates it, and a
    training step took 10x longer than fp32 (25 s against 2.5 s per batch of 8 at 256x320 on a 2-core AVX2 EPYC,
    measured). "auto" therefore picks bf16 on CUDA with bf16 support and on CPUs with one of those flags, else fp32.
    """
    if setting is False:
        return False, "fp32 (bf16: false)"
    if device == "cuda":
        ok = torch.cuda.is_bf16_supported()
        native = "the GPU supports bf16" if ok else "the GPU has no bf16"
    else:
        have = (cpu_flags() if flags is None else flags) & set(NATIVE_BF16_CPU_FLAGS)
        ok = bool(have)
        native = (f"CPU has {', '.join(sorted(have))}" if ok
                  else f"CPU has none of {', '.join(NATIVE_BF16_CPU_FLAGS)}: bf16 would be emulated, ~10x slower")
    if setting is True:
        return True, f"bf16 autocast (bf16: true; {native})"
    return ok, f"{'bf16 autocast' if ok else 'fp32'} (bf16: auto; {native})"


def load_train_config(path: str | Path) -> TrainConfig:
    """Read the YAML; a missing or unparsable file and unknown keys are ValueErrors naming the file and key."""
    try:
        raw = yaml.safe_load(Path(path).read_text()) or {}
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the train config ({exc.strerror or exc})") from None
    except yaml.YAMLError as exc:
        raise ValueError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(raw, dict):
        raise ValueError(f"{path}: the train config must be a mapping of key: value, got {type(raw).__name__}")
    known = set(TrainConfig.__dataclass_fields__)
    unknown = sorted(set(raw) - known)
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {', '.join(unknown)}; allowed: {', '.join(sorted(known))}")
    try:
        return TrainConfig(**raw)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None


def pad16(x: torch.Tensor) -> tuple[torch.Tensor, tuple[int, int]]:
    """Replicate-pad (B,C,H,W) on the bottom/right to multiples of 16; returns the original (H,W)."""
    h, w = x.shape[-2:]
    ph, pw = (-h) % 16, (-w) % 16
    if ph or pw:
        x = F.pad(x, (0, pw, 0, ph), mode="replicate")
    return x, (h, w)


def predict_torch(net: EdgeFlowNet, img1: np.ndarray, img2: np.ndarray, device: str = "cpu") -> np.ndarray:
    """Full-frame fp32 inference of two (H,W,3) u8 BGR images -> (H,W,2) px."""
    x = torch.from_numpy(np.concatenate([img1, img2], 2).transpose(2, 0, 1)[None].astype(np.float32)).to(device)
    x, (h, w) = pad16(x)
    with torch.no_grad():
        out = net(x)[-1][0, :2, :h, :w]
    return out.permute(1, 2, 0).cpu().numpy()


def dev_epe_per_pair(net: EdgeFlowNet, pairs_csv: str, datasets: list[str], device: str = "cpu",
                     skipped: list[str] | None = None) -> list[tuple[str, str, float]]:
    """(pair id, dataset, EPE px) of each dev pair in `datasets` (full frame, fp32); empty when the csv is absent.

    Why per pair: the dev sets have 1-9 pairs each, and which pair moved is what tells a data change apart from noise.
    A pair that cannot be scored (short csv row, missing or unreadable image, corrupt .flo, sizes that differ, no
    valid ground truth) is left out with one warning line naming it, and appended to `skipped` when given; an
    unreadable rest of the csv likewise. Why skip rather than fail: the dev set is only a progress measure read at
    every eval, and a file of it that went missing must not end a training run hours in (it did, at the first eval).
    """
    path = Path(pairs_csv)
    if not path.exists():
        return []
    out: list[tuple[str, str, float]] = []
    net.eval()
    try:
        for where, row in _dev_rows(path, skipped):
            try:
                _check_dev_row(row)  # a short row has no dataset to filter on: warned about whatever it was
                if row["dataset"] not in datasets:
                    continue
                a, b, gt = _load_dev_pair(path.parent, row)
            except ValueError as exc:
                _skip_dev(f"dev pair {row.get('id') or '?'} ({where})", str(exc), skipped)
                continue
            pred = predict_torch(net, a, b, device)
            ok = np.isfinite(gt).all(-1)
            out.append((row["id"], row["dataset"],
                        float(np.linalg.norm(pred - np.nan_to_num(gt), axis=-1)[ok].mean())))
    finally:
        net.train()
    return out


def _dev_rows(path: Path, skipped: list[str] | None) -> list[tuple[str, dict]]:
    """("FILE line N", row dict) of the dev csv; a file that cannot be read (not UTF-8, NUL bytes, not csv) gives
    no rows and one warning (see dev_epe_per_pair)."""
    try:
        _, rows = read_csv(path)
    except DatasetError as exc:
        _skip_dev(f"dev csv {path}", str(exc), skipped)
        return []
    return [(f"{path} line {line}", row) for line, row in rows]


DEV_COLUMNS = ("id", "img1", "img2", "flow", "dataset")


def _check_dev_row(row: dict) -> None:
    """ValueError naming the empty or missing fields of a dev csv row (csv.DictReader fills a short row with None)."""
    missing = [k for k in DEV_COLUMNS if not row.get(k)]
    if missing:
        raise ValueError(f"the row has no {', '.join(missing)} (short row?)")


def _load_dev_pair(root: Path, row: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """img1, img2 (H,W,3) u8 and the (H,W,2) px ground truth of a dev csv row; ValueError saying what is wrong."""
    images = []
    for key in ("img1", "img2"):
        file = root / row[key]
        img = cv2.imread(str(file), cv2.IMREAD_COLOR) if file.is_file() else None  # no OpenCV warning for a gap
        if img is None:
            raise ValueError(f"cannot read {key} {file}")
        images.append(img)
    gt = read_flo(root / row["flow"])  # FlowFileError is a ValueError naming the file
    if images[0].shape != images[1].shape or gt.shape[:2] != images[0].shape[:2]:
        raise ValueError(f"sizes differ: img1 {images[0].shape[:2]}, img2 {images[1].shape[:2]}, flow {gt.shape[:2]}")
    if not np.isfinite(gt).all(-1).any():
        raise ValueError(f"{root / row['flow']}: no valid ground-truth pixel")
    return images[0], images[1], gt


def _skip_dev(what: str, why: str, skipped: list[str] | None) -> None:
    """One warning line per bad dev pair or csv (what, why) at each eval (no module state to remember it by);
    what is appended to skipped."""
    print(f"warning: {what} skipped: {why}", file=sys.stderr, flush=True)
    if skipped is not None:
        skipped.append(what)


def dev_epe(net: EdgeFlowNet, pairs_csv: str, datasets: list[str], device: str = "cpu",
            skipped: list[str] | None = None) -> dict[str, float]:
    """Mean EPE per dataset on the dev pairs (full frame, fp32); empty when the csv is absent. Pairs that cannot be
    scored are left out and listed in `skipped` (see dev_epe_per_pair)."""
    sums: dict[str, list[float]] = {}
    for _, dataset, epe in dev_epe_per_pair(net, pairs_csv, datasets, device, skipped):
        sums.setdefault(dataset, []).append(epe)
    return {k: float(np.mean(v)) for k, v in sums.items()}


def save_checkpoint(path: Path, net: EdgeFlowNet, opt: torch.optim.Optimizer | None, step: int, samples: int,
                    half: bool = False, ema: EdgeFlowNet | None = None, extra: dict | None = None) -> None:
    """Atomic save: full fp32 state with optimizer (local resume) or fp16 weights only (committed).

    ema: the averaged weights, stored beside the raw ones under "ema" (local resume); extra: more top-level
    records (e.g. "qat" from efn-pilot qat). A failed write (full disk, folder not writable) is one ModelError line
    naming the file, and the old file stays."""
    state = {k: (v.half() if half and v.is_floating_point() else v) for k, v in net.state_dict().items()}
    blob = {"model": state, "step": step, "samples": samples,
            "spec": asdict(net.spec)}  # every NetworkSpec field: load_network rebuilds the same net
    if opt is not None and not half:
        blob["optimizer"] = opt.state_dict()
        by_id = {id(p): n for n, p in net.named_parameters()}  # the state's numbering, by name (carry_optimizer_state)
        blob["optimizer_names"] = [by_id.get(id(p), "") for g in opt.param_groups for p in g["params"]]
    if ema is not None:
        blob["ema"] = ema.state_dict()
    blob.update(extra or {})
    tmp = path.with_suffix(".tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(blob, tmp)
        os.replace(tmp, path)
    except (OSError, RuntimeError) as exc:  # torch's zip writer reports a full disk as a RuntimeError
        if tmp.is_file():
            tmp.unlink()
        raise ModelError(f"{path}: cannot write the checkpoint ({_first_line(exc)})") from None


def _first_line(exc: BaseException) -> str:
    """The reason of an OSError, or the first line of another error's message (torch's are many lines)."""
    text = getattr(exc, "strerror", None) or str(exc)
    return text.splitlines()[0][:160] if text else type(exc).__name__


BEST_NAME = "best-fp16.pt"  # in run_dir: the evaluated weights with the lowest summed dev EPE so far


def keep_best(run: Path, net: EdgeFlowNet, step: int, samples: int, dev: dict[str, float]) -> bool:
    """Save fp16 weights as run/best-fp16.pt (+ best.json) when the summed dev EPE beats the stored best.

    Why: the dev EPE of one step fluctuates by +-10-50% from one eval to the next while the data mix changes,
    and the last checkpoint is not the best one; export takes this file when asked. The dev pairs are only a
    validation set here; the model is also measured on data that is not in shared/. A stored best summed over
    other datasets (dev_datasets changed) is not comparable: the first sum over the new set replaces it."""
    if not dev:
        return False
    score = float(sum(dev.values()))
    meta = run / "best.json"
    if meta.exists():
        try:
            stored = json.loads(meta.read_text())
            same_sets = set(stored.get("dev_epe", dev)) == set(dev)
            if same_sets and stored.get("score", float("inf")) <= score:
                return False
        except (OSError, ValueError, TypeError):
            pass
    save_checkpoint(run / BEST_NAME, net, None, step, samples, half=True)
    meta.write_text(json.dumps({"score": score, "step": step, "samples": samples, "dev_epe": dev}))
    return True


def read_checkpoint(path: str | Path, device: str = "cpu") -> dict:
    """The checkpoint blob at `path`; ModelError naming the file when it is missing, corrupt or not ours.

    Why one reader: export, qat, average and a resumed run all load checkpoints, and a truncated copy (a full disk,
    an interrupted scp) should be one line naming the file, not an unpickling traceback.
    """
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"{path}: checkpoint not found")
    try:
        blob = torch.load(path, map_location=device, weights_only=False)
    except Exception as exc:  # torch.load raises pickle, zip, EOF and runtime errors alike for a damaged file
        raise ModelError(f"{path}: not a readable checkpoint ({type(exc).__name__}: {str(exc)[:120]})") from None
    if not isinstance(blob, dict) or not isinstance(blob.get("model"), dict):
        raise ModelError(f"{path}: not an efn-pilot checkpoint (no 'model' weights)")
    return blob


def load_network(path: str | Path) -> tuple[EdgeFlowNet, dict]:
    """Build the network from a checkpoint file (fp16 or fp32); ModelError when it does not fit the network."""
    blob = read_checkpoint(path)
    try:
        net = EdgeFlowNet(NetworkSpec(**blob.get("spec", {})))
        net.load_state_dict({k: v.float() if v.is_floating_point() else v for k, v in blob["model"].items()})
    except (TypeError, RuntimeError, ValueError) as exc:
        raise ModelError(f"{path}: weights do not fit this version's network ({str(exc).splitlines()[0][:160]})") \
            from None
    return net, blob


def load_matching(net: torch.nn.Module, state: dict) -> list[str]:
    """Load every tensor whose name and shape match; returns the names left at their fresh init.

    Why: a layout change (e.g. a cheaper upsampling conv) should not throw away the trained encoder.
    """
    own = net.state_dict()
    keep = {k: v.float() for k, v in state.items() if k in own and own[k].shape == v.shape}
    net.load_state_dict(keep, strict=False)
    return sorted(k for k in own if k not in keep)


class WeightAverage:
    """Exponential moving average of the network's weights (fp32), updated after every optimiser step.

    Why: with batch 8 the raw weights wander; the dev EPE of consecutive evals swung by +-10% (FlyingChairs
    3.48-3.93 over steps 39500-41500). The average over the last ~1/(1-decay) steps is the model that is
    evaluated, kept as best and shipped, while training continues on the raw weights."""

    def __init__(self, net: EdgeFlowNet, decay: float, state: dict | None = None) -> None:
        import copy

        self.decay = decay
        self.net = copy.deepcopy(net).eval()
        for p in self.net.parameters():
            p.requires_grad_(False)
        if state is not None:
            load_matching(self.net, state)
        self._avg = list(self.net.parameters())
        self._src = [p.detach() for p in net.parameters()]  # share storage: they follow the optimiser's updates
        self._src_buffers = list(net.buffers())

    @torch.no_grad()
    def update(self) -> None:
        torch._foreach_lerp_(self._avg, self._src, 1.0 - self.decay)
        for mine, theirs in zip(self.net.buffers(), self._src_buffers):
            mine.copy_(theirs)  # running statistics (the *_act_range buffers) follow the trained net


def _progress(step: int, samples: int, total: int, rate: float, parts: dict, train_epe: float) -> str:
    frac = samples / max(total, 1)
    bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
    eta = (total - samples) / max(rate, 1e-6)
    return (f"[{bar}] {samples}/{total} step {step} loss {parts['loss']:.3f} l1 {parts['l1']:.3f} "
            f"epe {train_epe:.2f}" + (f" cost_aux {parts['cost_aux']:.2f}" if "cost_aux" in parts else "")
            + f" {rate:.1f} samples/s eta {eta / 3600:.1f} h")


def training_stream(cfg: TrainConfig, stages: list, seed: int, start_samples: int) -> GeneratedBatches:
    """The training data mix of cfg (every source and share) over the given curriculum stages.

    Why one function: the QAT fine-tune (qat_train.py) must see the same mix as training; its own copy of this
    call had fallen behind (no video pairs, sharpening, clean, thin or textureless objects) and fine-tuned the
    step-130000 weights on a different distribution (dev fp32 Middlebury 1.66 -> 1.83 px in 300 steps)."""
    return GeneratedBatches(stages, cfg.batch_size, seed, start_samples=start_samples,
                            parallax_cache_dir=cfg.parallax_cache, parallax_fraction=cfg.parallax_fraction,
                            photo_dirs=tuple(cfg.photo_dirs), photo_fraction=cfg.photo_fraction,
                            flat_fraction=cfg.flat_fraction, video_cache_dir=cfg.video_cache,
                            video_fraction=cfg.video_fraction, video_motion_fraction=cfg.video_motion_fraction,
                            video_motion=GlobalMotion(max_shift_px=cfg.video_motion_max_px),
                            sharpen_fraction=cfg.sharpen_fraction,
                            wide_cache_dir=cfg.wide_cache, wide_fraction=cfg.wide_fraction,
                            prealign_fraction=cfg.prealign_fraction,
                            base=replace(GeneratorParams(), clean_fraction=cfg.clean_fraction,
                                         thin_fraction=cfg.thin_fraction,
                                         small_object_fraction=cfg.small_object_fraction,
                                         object_flat_fraction=cfg.object_flat_fraction))


def evaluate_step(run: Path, judged: EdgeFlowNet, cfg: TrainConfig, step: int, samples: int, device: str,
                  log: TextIO) -> dict[str, float]:
    """The dev evaluation of one training step: print and log the EPE per dataset, keep the best weights.

    When a dev pair could not be scored (dev_epe_per_pair skips it with a warning) the best is left alone: a mean
    over fewer pairs is not comparable with the stored one, and a missing hard pair would crown worse weights."""
    skipped: list[str] = []
    dev = dev_epe(judged, cfg.dev_pairs, cfg.dev_datasets, device, skipped)
    print(f"eval step {step}: " + " ".join(f"{k} {v:.3f}" for k, v in dev.items()), flush=True)
    log.write(json.dumps({"t": time.time(), "step": step, "samples": samples, "dev_epe": dev,
                          **({"dev_skipped": skipped} if skipped else {})}) + "\n")
    log.flush()
    if skipped:
        print(f"{run / BEST_NAME} not updated: {len(skipped)} dev pair(s) could not be scored", flush=True)
    elif keep_best(run, judged, step, samples, dev):
        print(f"best so far (sum of dev EPE {sum(dev.values()):.3f}): {run / BEST_NAME}", flush=True)
    return dev


def learning_rate(cfg: TrainConfig, step: int, samples: int) -> float:
    """The base learning rate of the next step (step = steps done so far in the run, across resumes): linear warm-up
    over the run's first lr_warmup_steps steps, then cfg.lr, and, when
    lr_anneal_from_samples > 0, a cosine from cfg.lr at that many samples down to lr_final at total_samples.

    The anneal is keyed to samples, not steps, so that it lands on the same curve across resumes and batch sizes: a
    constant rate leaves the weights moving around the minimum at the rate's noise level, and the final descent of
    the rate is what settles them (the EMA averages that noise, the anneal shrinks it).
    """
    warm = min(1.0, (step + 1) / max(cfg.lr_warmup_steps, 1))
    start, end = cfg.lr_anneal_from_samples, cfg.total_samples
    if start <= 0 or samples <= start or end <= start:
        return cfg.lr * warm
    t = min(1.0, (samples - start) / (end - start))
    return warm * (cfg.lr_final + 0.5 * (cfg.lr - cfg.lr_final) * (1.0 + math.cos(math.pi * t)))


LATE_LAYERS = ("context.", "skip3.", "skip2.")  # added to trained weights: they train at context_lr_scale
FRAME2_LAYER = "shift2."  # network.Frame2Shifts: added to trained weights, trains at frame2_lr_scale
COST_LAYER = "cost."  # network.CostVolume (feature stack, injections, temperature): trains at cost_lr_scale


def param_groups(net: EdgeFlowNet, context_lr_scale: float, frame2_lr_scale: float | None = None,
                 cost_lr_scale: float | None = None) -> list[dict]:
    """AdamW groups: the context blocks' and decoder skips' weights at context_lr_scale x lr, Frame2Shifts' at
    frame2_lr_scale x lr, the cost volume's (its feature stack, injections and temperature) at cost_lr_scale x lr
    (None: context_lr_scale), the rest at lr ("lr_scale" per group). The feature stack trains from scratch, at a
    from-scratch rate (1e-3 at lr 1e-5 and 100x); its injections went with it from step 503000 of the session-46
    branch, where at the late layers' 30x their norm grew ~0.2 per 1000 steps (results/train/cost-volume.md).

    Why: they join trained weights late in training (lr 1e-5): Adam moves a weight by ~lr per step, so a layer
    starting from its identity init would need ~10^4 steps to move its weights by 0.1 at the trunk's rate.
    The groups number the parameters in registration order (rest, late layers, Frame2Shifts, the cost volume
    last), so a checkpoint saved with fewer groups numbers the same tensors alike (carry_optimizer_state relies on
    it when a checkpoint has no recorded optimizer_names)."""
    named = list(net.named_parameters())
    rest = [p for n, p in named if not n.startswith((*LATE_LAYERS, FRAME2_LAYER, COST_LAYER))]
    ctx = [p for n, p in named if n.startswith(LATE_LAYERS)]
    frame2 = [p for n, p in named if n.startswith(FRAME2_LAYER)]
    cost = [p for n, p in named if n.startswith(COST_LAYER)]
    groups = [{"params": rest, "lr_scale": 1.0}]
    if ctx:
        groups.append({"params": ctx, "lr_scale": float(context_lr_scale)})
    if frame2:
        scale = context_lr_scale if frame2_lr_scale is None else frame2_lr_scale
        groups.append({"params": frame2, "lr_scale": float(scale)})
    if cost:
        scale = context_lr_scale if cost_lr_scale is None else cost_lr_scale
        groups.append({"params": cost, "lr_scale": float(scale)})
    return groups


def cell_l1_px(flow: torch.Tensor, gt: torch.Tensor, valid: torch.Tensor | None, cell_px: int,
               reach_px: float) -> torch.Tensor:
    """L1 (px, per component) between a (B,2,H/cell,W/cell) flow and the ground truth averaged over cell x cell
    px, each component clamped to +-reach_px; cells with any invalid pixel are left out."""
    g = F.avg_pool2d(gt.float(), cell_px).clamp(-reach_px, reach_px)
    err = (flow - g).abs()
    if valid is None:
        return err.mean()
    m = (F.avg_pool2d(valid.float(), cell_px) > 0.999).float()
    return (err * m).sum() / (2 * m.sum()).clamp_min(1.0)


def cost_aux_loss(net: EdgeFlowNet, cost: torch.Tensor, gt: torch.Tensor, valid: torch.Tensor | None) -> torch.Tensor:
    """L1 (px, per component) between the cost volume's soft-argmax and the ground truth averaged over its 8x8
    cells, each component clamped to the volume's reach (+-8 r px); cells with any invalid pixel are left out.

    Why: the volume joins the trunk through zero-initialised 1x1 convs, so at first no gradient reaches its feature
    stack at all; this term trains the features to match from the first step (its gradient reaches nothing else)."""
    return cell_l1_px(net.cost.soft_argmax(cost), gt, valid, COST_STRIDE_PX,
                      float(COST_STRIDE_PX * net.spec.cost_radius))


def cost_fine_aux_loss(net: EdgeFlowNet, cost_fine: torch.Tensor, gt: torch.Tensor,
                       valid: torch.Tensor | None) -> torch.Tensor:
    """cost_aux_loss for the fine volume: its soft-argmax against the ground truth averaged over 4x4 cells, each
    component clamped to its reach (+-4 R px). Why: as for the 1/8 volume, its injection starts at zero."""
    return cell_l1_px(net.cost.soft_argmax_fine(cost_fine), gt, valid, COST_FINE_STRIDE_PX,
                      float(COST_FINE_STRIDE_PX * net.spec.cost_fine_radius))


def optimizer_order(net: EdgeFlowNet) -> list[str]:
    """Parameter names in the order an optimiser built from param_groups(net) numbers them in its state_dict."""
    by_id = {id(p): n for n, p in net.named_parameters()}
    return [by_id[id(p)] for g in param_groups(net, 1.0) for p in g["params"]]


def carry_optimizer_state(opt: torch.optim.Optimizer, saved: dict, saved_spec: dict, net: EdgeFlowNet,
                          saved_names: list[str] | None = None) -> int:
    """Load a saved optimiser state into opt for every parameter that kept its name and shape after a layout change
    (a layer added to trained weights, or its own lr group); new parameters start with fresh moments. Returns how
    many were kept.

    saved_names: the parameter name of each index of the saved state (checkpoints record them as
    "optimizer_names"); without them the numbering is rebuilt from saved_spec with today's grouping rule, which is
    right only if the rule has not changed since the save. A state whose moments do not have the parameter's shape
    is never loaded (fresh moments instead).

    Why: without it a grown network restarts Adam for every weight, and a fresh Adam moves each weight by about lr
    per step for its first hundreds of steps (against a fraction of that once its moments are built up): a jolt to
    the trained weights that has nothing to do with the new layer. Why the names: the session-46 branch moved the
    cost volume's injections to another group, which renumbered the saved state, and a resume crashed in Adam on a
    state of another tensor's shape."""
    n_saved = sum(len(g["params"]) for g in saved["param_groups"])
    if saved_names is not None and len(saved_names) == n_saved:
        old_names = list(saved_names)
    else:
        old_names = optimizer_order(EdgeFlowNet(NetworkSpec(**saved_spec)))
        if len(old_names) != n_saved:
            return 0  # not the network it was saved with: keep the fresh state
    old_state = {old_names[int(i)]: st for i, st in saved["state"].items()}
    params = dict(net.named_parameters())

    def fits(name: str) -> bool:
        st = old_state.get(name)
        return st is not None and all(v.shape == params[name].shape for k, v in st.items()
                                      if k in ("exp_avg", "exp_avg_sq") and torch.is_tensor(v))

    sd = opt.state_dict()
    sd["state"] = {i: old_state[n] for i, n in enumerate(optimizer_order(net)) if fits(n)}
    opt.load_state_dict(sd)
    return len(sd["state"])


def train(cfg: TrainConfig, resume: bool = True, max_minutes: float | None = None) -> dict:
    """Train until total_samples (or max_minutes); returns the last metrics."""
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    device = "cuda" if torch.cuda.is_available() else "cpu"
    cfg.validate()
    run = check_writable_dir(cfg.run_dir, "run_dir")
    check_writable(cfg.shipped_checkpoint, "shipped_checkpoint")
    net = EdgeFlowNet(NetworkSpec(width=cfg.width, flow_scale=cfg.flow_scale, prefilter_sigma_px=cfg.prefilter_sigma_px,
                                  enc1_int8_weights=cfg.enc1_int8_weights,
                                  enc1_int8_activations=cfg.enc1_int8_activations,
                                  trunk_int8_activations=cfg.trunk_int8_activations,
                                  context_dilations=tuple(cfg.context_dilations),
                                  decoder_skips=cfg.decoder_skips,
                                  frame2_shifts_px=cfg.frame2_shifts_px,
                                  cost_radius=cfg.cost_radius,
                                  cost_fine_radius=cfg.cost_fine_radius)).to(device)
    net = net.to(memory_format=torch.channels_last)  # 1.45x faster bf16 training on AMX CPUs (measured)
    groups = param_groups(net, cfg.context_lr_scale, cfg.frame2_lr_scale, cfg.cost_lr_scale)
    opt = torch.optim.AdamW(groups, lr=cfg.lr, weight_decay=cfg.weight_decay)
    step = samples = 0
    local, shipped = run / "ckpt.pt", Path(cfg.shipped_checkpoint)
    src = local if (resume and local.exists()) else (shipped if resume and shipped.exists() else None)
    blob: dict = {}
    if src is not None:
        blob = read_checkpoint(src, device)
        reinit = load_matching(net, blob["model"])
        params = {n for n, _ in net.named_parameters()}
        same_groups = "optimizer" in blob and [len(g["params"]) for g in blob["optimizer"]["param_groups"]] == [
            len(g["params"]) for g in groups]
        if same_groups and not params.intersection(reinit):  # a new buffer leaves the optimiser's state valid
            opt.load_state_dict(blob["optimizer"])
            for group, fresh in zip(opt.param_groups, groups):
                group["lr_scale"] = fresh["lr_scale"]  # the saved groups' scale would override the config's
        elif "optimizer" in blob:
            kept = carry_optimizer_state(opt, blob["optimizer"], blob.get("spec", {}), net, blob.get("optimizer_names"))
            print(f"optimiser state kept for {kept} of {len(params)} parameter tensors (the new ones start fresh)",
                  flush=True)
        step, samples = int(blob["step"]), int(blob["samples"])
        print(f"resumed from {src} at step {step}, {samples} samples"
              + (f"; layout changed, re-initialised: {', '.join(reinit)}" if reinit else ""), flush=True)
    print(f"EdgeFlowNet {count_parameters(net):,} params on {device}", flush=True)
    was = float(blob.get("spec", {}).get("prefilter_sigma_px", 0.0)) if blob else cfg.prefilter_sigma_px
    if cfg.prefilter_sigma_px or was:
        print(f"input prefilter: Gaussian sigma {cfg.prefilter_sigma_px:g} px"
              + (f" (the checkpoint was trained with {was:g})" if was != cfg.prefilter_sigma_px else ""), flush=True)
    if cfg.enc1_int8_weights:
        print("enc1 weights: int8-rounded in the forward pass (straight-through gradients)", flush=True)
    if cfg.enc1_int8_activations:
        print("enc1 output: rounded to 256 levels per channel over its running range (straight-through)", flush=True)
    if cfg.trunk_int8_activations:
        print("enc2 output, res2 conv2 output: rounded to 256 levels per tensor over their running ranges "
              "(straight-through)", flush=True)
    # the committed fp16 checkpoint holds the averaged weights as "model" (see below): resuming from it starts
    # both from them; the local one keeps the raw weights and the average apart
    ema = WeightAverage(net, cfg.ema_decay, blob.get("ema")) if cfg.ema_decay > 0 else None
    if ema is not None:
        print(f"weight average: decay {cfg.ema_decay} ({'resumed' if 'ema' in blob else 'from the current weights'})",
              flush=True)
    judged = ema.net if ema is not None else net  # the weights that are evaluated, kept as best and shipped
    use_bf16, why = resolve_bf16(cfg.bf16, device)
    print(f"precision: {why}", flush=True)

    def checkpoint() -> None:
        save_checkpoint(local, net, opt, step, samples, ema=ema.net if ema is not None else None)
        save_checkpoint(shipped, judged, None, step, samples, half=True)

    data = training_stream(cfg, cfg.stage_list(), cfg.seed, samples)
    loader = torch.utils.data.DataLoader(data, batch_size=None, num_workers=cfg.workers,
                                         prefetch_factor=4 if cfg.workers else None, persistent_workers=False)
    log = open(run / "log.jsonl", "a")
    t0, s0, deadline = time.time(), samples, (time.time() + 60 * max_minutes) if max_minutes else None
    metrics: dict = {}
    net.train()
    for x, gt, valid in loader:
        x = x.to(device, non_blocking=True).contiguous(memory_format=torch.channels_last)
        gt = gt.to(device, non_blocking=True)
        valid = valid.to(device, non_blocking=True)
        lr = learning_rate(cfg, step, samples)
        for g in opt.param_groups:
            g["lr"] = lr * g.get("lr_scale", 1.0)
        with torch.autocast(device_type=device, dtype=torch.bfloat16, enabled=use_bf16):
            outs, cost, cost_fine = net.forward_with_costs(x)
        loss, parts = multiscale_loss(outs, gt, valid, label_clip_px=cfg.label_clip_px,
                                      uncertainty_stop_grad=cfg.uncertainty_stop_grad)
        if cost is not None and cfg.cost_aux_weight > 0:
            aux = cost_aux_loss(net, cost, gt, valid)
            if cost_fine is not None:
                aux = aux + cost_fine_aux_loss(net, cost_fine, gt, valid)
            loss = loss + cfg.cost_aux_weight * aux
            parts["cost_aux"] = float(aux.detach())
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(net.parameters(), cfg.grad_clip)
        opt.step()
        if ema is not None:
            ema.update()
        step += 1
        samples += x.shape[0]
        if not math.isfinite(parts["loss"]):
            raise RuntimeError(f"loss became {parts['loss']} at step {step}; restart from the last checkpoint")
        if step % cfg.log_every == 0:
            train_epe = epe(outs[-1][:, :2].detach(), gt, valid)  # px, valid pixels only
            rate = (samples - s0) / max(time.time() - t0, 1e-6)
            print(_progress(step, samples, cfg.total_samples, rate, parts, train_epe), flush=True)
            metrics = {"step": step, "samples": samples, "lr": lr, "train_epe": train_epe, "rate": rate, **parts}
            log.write(json.dumps({"t": time.time(), **metrics}) + "\n")
            log.flush()
        if step % cfg.checkpoint_every == 0:
            checkpoint()
        if step % cfg.eval_every == 0:
            evaluate_step(run, judged, cfg, step, samples, device, log)
        if samples >= cfg.total_samples or (deadline and time.time() > deadline):
            break
    checkpoint()
    return metrics


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="efn-pilot train")
    ap.add_argument("--config", default="params/train.yaml")
    ap.add_argument("--no-resume", action="store_true", help="start from scratch even if a checkpoint exists")
    ap.add_argument("--resume", action="store_true", help="resume from the checkpoint (default)")
    ap.add_argument("--max-minutes", type=float, default=None, help="stop after this many minutes (> 0)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--build-parallax-cache", type=int, default=None, metavar="N",
                    help="render N 3D parallax pairs at the last stage's size into parallax_cache, then exit")
    ap.add_argument("--build-wide-cache", type=int, default=None, metavar="N",
                    help="render N wide-baseline pairs (a stereo-like camera step, 5-100 px of parallax) at the last "
                         "stage's size into wide_cache, then exit")
    ap.add_argument("--build-video-cache", type=int, default=None, metavar="N",
                    help="label N real frame pairs from the videos in video_dirs (DIS teacher, forward-backward "
                         "checked) at the last stage's size into video_cache, then exit")
    ap.add_argument("--fetch-photos", default=None, metavar="DIR",
                    help="fetch the pinned photo bank (real photographs for the generator's textures, from Debian's "
                         "opencv-doc and the scikit-image/scikit-learn wheels, SHA-256 checked) into DIR, then exit")
    a = ap.parse_args(argv)
    if a.max_minutes is not None and not (math.isfinite(a.max_minutes) and a.max_minutes > 0):
        print(f"error: --max-minutes {a.max_minutes}: must be a finite number > 0", file=sys.stderr)
        return 2
    if a.fetch_photos is not None:
        return fetch_photos_command(a.fetch_photos)
    try:
        cfg = load_train_config(a.config)
        for kv in a.set:
            apply_set(cfg, kv)
        cfg.validate()
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if a.build_parallax_cache is not None:
        return build_parallax_cache(cfg, a.build_parallax_cache)
    if a.build_video_cache is not None:
        return build_video_pair_cache(cfg, a.build_video_cache)
    if a.build_wide_cache is not None:
        return build_wide_cache(cfg, a.build_wide_cache)
    train(cfg, resume=not a.no_resume, max_minutes=a.max_minutes)
    return 0


def fetch_photos_command(out_dir: str) -> int:
    """`--fetch-photos DIR`: the photo bank (photo_bank.SOURCES) into DIR; a one-line error and exit 1 on failure."""
    from .photo_bank import PhotoBankError, fetch_photo_bank

    try:
        fetch_photo_bank(out_dir)
    except (PhotoBankError, OSError) as exc:
        print(f"error: --fetch-photos {out_dir}: {exc}", file=sys.stderr)
        return 1
    return 0


def apply_set(cfg: TrainConfig, kv: str) -> None:
    """`--set KEY=VALUE` onto cfg, VALUE read as YAML; a ValueError naming the --set when the key is unknown or the
    value is not YAML (e.g. `--set stages=[{` was a yaml.YAMLError traceback). cfg.validate() checks the value."""
    k, _, v = kv.partition("=")
    if k not in TrainConfig.__dataclass_fields__:
        raise ValueError(f"--set {k}: unknown train key")
    try:
        value = yaml.safe_load(v)
    except yaml.YAMLError as exc:
        raise ValueError(f"--set {kv}: the value is not valid YAML ({str(exc).splitlines()[0]})") from None
    setattr(cfg, k, value)


def _build_cache_command(flag: str, kind: str, count: int, out_dir: str, height: int, width: int,
                         verb: str, source: str, build, input_key: str | None = None) -> int:
    """The shared body of --build-parallax-cache / --build-video-cache: progress lines, one-line errors, time taken.

    build() -> shard paths. With input_key, a ValueError from it is about that config key (e.g. video_dirs with
    no usable video) and becomes 'error: KEY: ...' with exit code 2. Both builds resume: finished shards are skipped.
    """
    if count < 1:
        print(f"error: {flag} {count}: need at least 1 pair", file=sys.stderr)
        return 2
    print(f"{verb} {count} {kind} pairs of {height}x{width} px ({source}) into {out_dir}", file=sys.stderr, flush=True)
    t0 = time.time()
    try:
        paths = build()
    except ValueError as exc:
        if input_key is None:
            raise
        print(f"error: {input_key}: {exc}", file=sys.stderr)
        return 2
    print(f"{kind} cache ready: {len(paths)} shards in {out_dir} ({(time.time() - t0) / 60:.1f} min)",
          file=sys.stderr, flush=True)
    return 0


def build_parallax_cache(cfg: TrainConfig, count: int) -> int:
    """`--build-parallax-cache N`: N rendered pairs at the last curriculum stage's size (the one most samples see).

    Earlier, smaller stages are served by centre crops of it. Resumable: rerunning skips finished shards.
    """
    last = cfg.stage_list()[-1]
    return _build_cache_command("--build-parallax-cache", "parallax", count, cfg.parallax_cache, last.height,
                                last.width, "building", f"seed {cfg.seed}",
                                lambda: build_cache(cfg.parallax_cache, count, last.height, last.width, cfg.seed))


def build_wide_cache(cfg: TrainConfig, count: int) -> int:
    """`--build-wide-cache N`: N rendered wide-baseline pairs at the last curriculum stage's size, resumable.

    Seeded like the parallax cache but its own shards (prefix WIDE_PREFIX), so the two never mix in one load.
    """
    last = cfg.stage_list()[-1]
    return _build_cache_command("--build-wide-cache", "wide", count, cfg.wide_cache, last.height, last.width,
                                "rendering", f"seed {cfg.seed}",
                                lambda: build_cache(cfg.wide_cache, count, last.height, last.width, cfg.seed,
                                                    prefix=WIDE_PREFIX))


def build_video_pair_cache(cfg: TrainConfig, count: int) -> int:
    """`--build-video-cache N`: N teacher-labelled real frame pairs at the last curriculum stage's size.

    Resumable like the parallax cache. A one-line error when N < 1 or no video in video_dirs is usable.
    """
    last = cfg.stage_list()[-1]
    return _build_cache_command("--build-video-cache", "video", count, cfg.video_cache, last.height, last.width,
                                "labelling", f"seed {cfg.seed}, from {', '.join(cfg.video_dirs) or 'no video_dirs'}",
                                lambda: build_video_cache(cfg.video_cache, cfg.video_dirs, count, last.height,
                                                          last.width, cfg.seed), input_key="video_dirs")


if __name__ == "__main__":
    sys.exit(main())
