"""Random unsharp masking of training pairs, so the network sees frames as crisp as the dev benchmark's (and many cameras').

Why: the training sources are smoother than the dev benchmark's frames (all renders or lab scenes, none a drone camera). Sharpness (mean |Laplacian| / mean |gradient|) is
0.12 on the video pairs, 0.15-0.19 on generated pairs and 0.18 on the parallax renders, against 0.23-0.26 on
flow-dev's FlyingChairs, Middlebury and Yosemite. On those frames the network returned a smaller share of the
true motion the sharper they were (results/train/prefilter-probe-922912.json). The fixed input low-pass
(network.Prefilter) narrows that gap but training kept adapting to its smoothed inputs (dev FlyingChairs
3.31 -> 3.38 in 24k samples after it came in). Sharpening both frames of a pair with the same random kernel
widens the training range of sharpness to cover real cameras', with the flow label unchanged: a linear,
shift-invariant filter commutes with the motion away from the borders.
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class SharpenParams:
    """Ranges of the unsharp mask img + amount * (img - GaussianBlur(img, sigma)), drawn uniformly per pair."""

    sigma_px: tuple[float, float] = (0.7, 1.5)  # blur radius of the mask, px
    amount: tuple[float, float] = (0.5, 2.5)  # gain of the detail added back (0 = unchanged)

    def __post_init__(self) -> None:
        lo, hi = self.sigma_px
        if not 0.0 < lo <= hi <= 5.0:
            raise ValueError(f"sharpen sigma_px: {self.sigma_px} is not a range within (0, 5] px")
        lo, hi = self.amount
        if not 0.0 <= lo <= hi <= 4.0:
            raise ValueError(f"sharpen amount: {self.amount} is not a range within [0, 4]")


def sharpness(img: np.ndarray) -> float:
    """mean |Laplacian| / mean |Sobel gradient| of the grey image (BGR or grey uint8): high for fine, crisp
    texture, independent of contrast. The measure behind the numbers in this module's docstring."""
    g = (cv2.cvtColor(img, cv2.COLOR_BGR2GRAY) if img.ndim == 3 else img).astype(np.float32)
    lap = np.abs(cv2.Laplacian(g, cv2.CV_32F, ksize=1)).mean()
    grad = np.abs(cv2.Sobel(g, cv2.CV_32F, 1, 0)).mean() + np.abs(cv2.Sobel(g, cv2.CV_32F, 0, 1)).mean()
    return float(lap / (grad + 1e-6))


def unsharp(img: np.ndarray, sigma_px: float, amount: float) -> np.ndarray:
    """img + amount * (img - blur), clipped to 0-255, in img's dtype (edges replicated like the prefilter)."""
    f = img.astype(np.float32)
    blur = cv2.GaussianBlur(f, (0, 0), sigma_px, borderType=cv2.BORDER_REPLICATE)
    return np.clip(f + amount * (f - blur), 0, 255).astype(img.dtype)


def sharpen_pair(rng: np.random.Generator, img1: np.ndarray, img2: np.ndarray,
                 params: SharpenParams = SharpenParams()) -> tuple[np.ndarray, np.ndarray]:
    """Both frames through the same random unsharp mask (two random draws); the flow label stays valid."""
    sigma = float(rng.uniform(*params.sigma_px))
    amount = float(rng.uniform(*params.amount))
    return unsharp(img1, sigma, amount), unsharp(img2, sigma, amount)
