"""Per-chunk pre-alignment: remove each chunk's dominant translation before the network sees it.

Why: the network is precise on small motion and imprecise on large motion, also when the motion is the simplest
there is. On pure translations of real photos (results/train/translation_probe.py, step 411160, fp32 full frame) its
EPE is 0.14 / 0.31 / 1.45 / 3.02 / 7.50 px at 2 / 10 / 25 / 35 / 50 px where DIS medium stays under 0.1 px to 35 px;
and the dev FlyingChairs pairs whose whole background moves 24-27 px (chairs_4, chairs_5) carry a third of its error.
A drone's camera turning or sliding moves the whole image like that. Phase correlation measures such a shift cheaply
and exactly (one FFT pair of a 2x-downsampled grey chunk), so each chunk's frame-2 window is moved by that integer
shift (s_x, s_y) before the network runs, and the shift is added back to the chunk's flow:

    F(x) = s + network(frame1[window], frame2[window + s])(x)

The network then measures only the motion relative to the dominant one, which is small where that dominant motion
is a translation. Frame 2's window is read from the whole work frame (edge-replicated beyond it), so the content the
shift brings into the chunk is the real content, as the chunk's size and the network's input stay the same.

Gates: a shift under min_shift_px is not applied (the network is already precise there, and the result is then the
same as without pre-alignment), nor one whose phase-correlation peak response is under min_response, nor one that
does not make most of the chunk match: the mean absolute difference of the slightly blurred grey chunks over their
overlap at the shift must be under max_sad_ratio times the one at zero shift. Why that gate: the peak response
alone does not tell a shift from noise (two unrelated random textures gave responses up to 0.31, while real shifts
on flow-dev and the held-out stereo pairs gave 0.12-1.0), and a peak can belong to a fast, strongly textured object
over a background that barely moves, where aligning to the object leaves the background a large residual. The
difference is dominated by what most pixels do. Tuned on 400 training-stream pairs, not on dev (results/eval/
prealign.md): of the 212 whose measured shift is 4 px or more, applying every shift raised the fp32 network's EPE
summed over the pairs by 151 px (248 px lost on pairs made worse, one wrong shift of (96, -21) px alone 143); with the
difference gate at 0.8 it fell by 63.3 px (7.5 lost), at 0.7 by 57.7 (0.5 lost), and applying exactly the shifts that
helped would gain 96.2. The response gate adds nothing there (min_response 0.05 is a floor for flat chunks).
"""
from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .types import ConfigError

DEFAULT_MIN_SHIFT_PX = 4.0  # shifts shorter than this (work px) are not applied
DEFAULT_MIN_RESPONSE = 0.05  # phase-correlation peak response (0-1) below which the shift is not trusted
DEFAULT_DOWNSAMPLE = 2  # the grey chunks are box-averaged by this factor before the phase correlation
DEFAULT_MAX_SAD_RATIO = 0.7  # the shifted chunks' mean abs difference must be under this x the unshifted one's
SAD_BLUR_SIGMA_PX = 1.0  # Gaussian on the grey chunks before the difference check, px of the downsampled chunk


@dataclass(frozen=True)
class PreAlignment:
    """Gates and cost of the per-chunk shift estimate (work-frame px)."""

    min_shift_px: float = DEFAULT_MIN_SHIFT_PX
    min_response: float = DEFAULT_MIN_RESPONSE
    downsample: int = DEFAULT_DOWNSAMPLE
    max_sad_ratio: float = DEFAULT_MAX_SAD_RATIO

    def __post_init__(self) -> None:
        if not (np.isfinite(self.min_shift_px) and 0.0 <= self.min_shift_px <= 1000.0):
            raise ConfigError(f"prealign min_shift_px {self.min_shift_px}: must be in [0, 1000] px")
        if not (np.isfinite(self.min_response) and 0.0 <= self.min_response <= 1.0):
            raise ConfigError(f"prealign min_response {self.min_response}: must be in [0, 1]")
        if not (np.isfinite(self.max_sad_ratio) and 0.0 <= self.max_sad_ratio <= 10.0):
            raise ConfigError(f"prealign max_sad_ratio {self.max_sad_ratio}: must be in [0, 10]")
        if self.downsample not in (1, 2, 4):
            raise ConfigError(f"prealign downsample {self.downsample}: must be 1, 2 or 4")


@dataclass(frozen=True)
class ChunkShift:
    """One chunk's measured translation (frame 1 -> frame 2, work px), its peak response, the mean absolute grey
    difference at that shift and at zero (0-255 levels, mean_abs_diff_at), and whether it is used."""

    dx_px: float
    dy_px: float
    response: float
    applied: bool
    sad_shift: float = 0.0
    sad_zero: float = 0.0


def mean_abs_diff_at(a: np.ndarray, b: np.ndarray, dx: int, dy: int) -> float:
    """Mean |a(x) - b(x + (dx, dy))| over the overlap of the two (h, w) float32 arrays; inf when it is under 8x8 px.

    Not normalised for brightness on purpose: a brightness change between the frames raises the difference at every
    shift alike, so the ratio the gate reads moves towards 1 and the shift is left out, the safe way to fail. A
    variant normalised to zero mean and unit deviation let more wrong shifts through on the tuning pairs (see the
    module docstring)."""
    h, w = a.shape[:2]
    hh, ww = h - abs(dy), w - abs(dx)
    if hh < 8 or ww < 8:
        return float("inf")
    p = a[max(0, -dy):max(0, -dy) + hh, max(0, -dx):max(0, -dx) + ww]
    q = b[max(0, dy):max(0, dy) + hh, max(0, dx):max(0, dx) + ww]
    return float(cv2.absdiff(p, q).mean())


class ShiftEstimator:
    """(H,W,3) u8 work-frame pair + chunk windows -> per-chunk integer shifts (n, 2) [dx, dy] px.

    Keeps the Hanning windows per chunk size, so a stream of one size allocates them once."""

    def __init__(self, params: PreAlignment = PreAlignment()) -> None:
        self.params = params
        self._hann: dict[tuple[int, int], np.ndarray] = {}
        self.last: tuple[ChunkShift, ...] = ()  # the last call's measurements, for logs and tests

    def _grey(self, img: np.ndarray) -> np.ndarray:
        g = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY) if img.ndim == 3 else img
        k = self.params.downsample
        if k > 1:
            h, w = g.shape[:2]
            g = cv2.resize(g, (w // k, h // k), interpolation=cv2.INTER_AREA)
        return g.astype(np.float32)

    def _window(self, hw: tuple[int, int]) -> np.ndarray:
        win = self._hann.get(hw)
        if win is None:
            win = self._hann[hw] = cv2.createHanningWindow((hw[1], hw[0]), cv2.CV_32F)
        return win

    def shifts(self, img1: np.ndarray, img2: np.ndarray,
               windows: tuple[tuple[slice, slice], ...], max_shift_px: int) -> np.ndarray:
        """(n, 2) int32 [dx, dy] px per window, zero where a gate rejects the shift; |d| <= max_shift_px.

        windows are (rows, cols) slices of the frames (a Chunker's windows may reach past the frame's bottom/right
        edge into its padding: those are cut to the frame here, the estimate only needs the pixels there are)."""
        k = self.params.downsample
        g1, g2 = self._grey(img1), self._grey(img2)
        blurred: list[np.ndarray] = []  # the gate's blurred frames, made when a chunk first needs them
        h, w = g1.shape[:2]
        out = np.zeros((len(windows), 2), np.int32)
        measured = []
        for i, (ys, xs) in enumerate(windows):
            y0, y1 = ys.start // k, min(ys.stop // k, h)
            x0, x1 = xs.start // k, min(xs.stop // k, w)
            if y1 - y0 < 8 or x1 - x0 < 8:
                measured.append(ChunkShift(0.0, 0.0, 0.0, False))
                continue
            a, b = g1[y0:y1, x0:x1], g2[y0:y1, x0:x1]
            (dx, dy), response = cv2.phaseCorrelate(a, b, self._window(a.shape[:2]))
            dx, dy = float(dx) * k, float(dy) * k
            use = bool(response >= self.params.min_response and np.hypot(dx, dy) >= self.params.min_shift_px
                       and np.isfinite(dx) and np.isfinite(dy))
            d_s = d_0 = 0.0
            if use:
                if not blurred:
                    blurred.extend(cv2.GaussianBlur(g, (0, 0), SAD_BLUR_SIGMA_PX) for g in (g1, g2))
                p, q = blurred[0][y0:y1, x0:x1], blurred[1][y0:y1, x0:x1]
                d_s, d_0 = mean_abs_diff_at(p, q, int(round(dx / k)), int(round(dy / k))), mean_abs_diff_at(p, q, 0, 0)
                use = d_s < self.params.max_sad_ratio * d_0
            if use:
                out[i] = (int(np.clip(round(dx), -max_shift_px, max_shift_px)),
                          int(np.clip(round(dy), -max_shift_px, max_shift_px)))
                use = bool(out[i].any())
            measured.append(ChunkShift(dx, dy, float(response), use, d_s, d_0))
        self.last = tuple(measured)
        return out
