"""`efn-pilot flow FRAME1 FRAME2 --out OUT.flo [--viz OUT.png]`: optical flow between two images of any size.

The flow (frame1 -> frame2, px) is written as Middlebury .flo at the input resolution; the frames are padded
to the chunk grid (or resized with --work WxH and the flow scaled back). Bad input raises EfnError subclasses,
which `efn-pilot` prints as one `error: ...` line with a non-zero exit code.
"""
from __future__ import annotations

import argparse
import re
from pathlib import Path

import cv2
import numpy as np

from .backends import BACKEND_KINDS
from .backends.dis_backend import DIS_PRESETS
from .estimator import PerceptionParams, chunked_pass, make_perception
from .flow import flow_to_colour, write_flo
from .types import ConfigError, EfnError, SourceError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line through the CLI instead of argparse's usage + exit
        exc = ConfigError(f"flow: {message}")
        exc.exit_code = 2  # type: ignore[attr-defined]
        raise exc


def build_parser() -> argparse.ArgumentParser:
    d = PerceptionParams()
    p = _Parser(prog="efn-pilot flow", description=__doc__.splitlines()[0])
    p.add_argument("frame1", type=Path, help="first image (any format OpenCV reads)")
    p.add_argument("frame2", type=Path, help="second image, same size")
    p.add_argument("--out", type=Path, required=True, help="output Middlebury .flo (frame1 -> frame2, px)")
    p.add_argument("--viz", type=Path, default=None, help="also write the Middlebury colour coding here (.png)")
    p.add_argument("--backend", choices=BACKEND_KINDS, default="auto", help="flow engine (default auto)")
    p.add_argument("--model", default=None, help=f"model file (default {d.model_path} or its .tflite)")
    p.add_argument("--chunks", default=d.chunks, help="chunk grid ROWSxCOLS, 1x1 = full frame (default 2x2)")
    p.add_argument("--overlap", type=int, default=d.overlap_px, help="chunk overlap past the seams, px")
    p.add_argument("--threads", type=int, default=d.threads, help="backend threads")
    p.add_argument("--work", default=None, help="run at WxH px (e.g. 480x352) instead of the input size")
    p.add_argument("--dis-preset", choices=tuple(DIS_PRESETS), default=d.dis_preset, help="preset for --backend dis")
    p.add_argument("--coarse", action="store_true",
                   help="fuse the chunks with a whole-frame pass at one chunk's size (perception.coarse_pass)")
    p.add_argument("--refine", action="store_true",
                   help="a second chunked pass on frame 2 warped back by the first flow, its residual added where "
                        "the first flow is fast (perception.refine_pass; 2x the network time)")
    p.add_argument("--prealign", action="store_true",
                   help="move each chunk's frame-2 window by the chunk's dominant translation first and add it back "
                        "(perception.prealign; host work, one network pass)")
    return p


def read_image(path: Path) -> np.ndarray:
    """Image file -> (H,W,3) u8 BGR; SourceError naming the file when missing or unreadable."""
    if not path.is_file():
        raise SourceError(f"{path}: image file not found")
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise SourceError(f"{path}: not a readable image")
    return img


def _parse_work(text: str | None, default_hw: tuple[int, int]) -> tuple[int, int]:
    """'WxH' -> (H, W) px; None -> default_hw."""
    if text is None:
        return default_hw
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m.group(1)) < 16 or int(m.group(2)) < 16:
        raise ConfigError(f"flow: --work {text!r}: expected WIDTHxHEIGHT px, each >= 16, such as 480x352")
    return int(m.group(2)), int(m.group(1))


def main(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    img1, img2 = read_image(args.frame1), read_image(args.frame2)
    if img1.shape != img2.shape:
        raise SourceError(f"{args.frame1} is {img1.shape[1]}x{img1.shape[0]} but {args.frame2} is "
                          f"{img2.shape[1]}x{img2.shape[0]}: frames must have the same size")
    h, w = img1.shape[:2]
    work_h, work_w = _parse_work(args.work, (h, w))
    if args.overlap < 0 or args.threads < 1:
        raise ConfigError(f"flow: --overlap {args.overlap} must be >= 0 and --threads {args.threads} >= 1")
    params = PerceptionParams(backend=args.backend, model_path=args.model or PerceptionParams().model_path,
                              chunks=args.chunks, overlap_px=args.overlap, threads=args.threads,
                              work_width=work_w, work_height=work_h, dis_preset=args.dis_preset,
                              coarse_pass=args.coarse, refine_pass=args.refine, prealign=args.prealign)
    perception = make_perception(params)
    flow, _ = perception.estimator.estimate(img1, img2)
    try:
        write_flo(args.out, flow)
    except OSError as exc:
        raise EfnError(f"{args.out}: cannot write .flo ({exc.strerror})") from None
    if args.viz is not None:
        try:
            ok = cv2.imwrite(str(args.viz), flow_to_colour(flow))
        except cv2.error:
            ok = False
        if not ok:
            raise EfnError(f"{args.viz}: cannot write the colour picture (check the folder and the extension)")
    t = perception.estimator.last_timings_ms
    mag = float(np.nanmax(np.hypot(flow[..., 0], flow[..., 1]))) if flow.size else 0.0
    est = perception.estimator
    refined = hasattr(est, "refinement")
    coarse = " + coarse pass" if hasattr(getattr(est, "first", est), "fusion") else ""
    coarse += " + refine pass" if refined else ""
    if args.prealign and getattr(chunked_pass(est), "prealign", None) is None:
        coarse += " (--prealign ignored: DIS runs coarse-to-fine on the full frame itself)"
    elif args.prealign:
        shifts = chunked_pass(est).last_shifts
        coarse += f" + pre-aligned ({0 if shifts is None else int(np.abs(shifts).sum(1).astype(bool).sum())} chunks shifted)"
    print(f"{args.out}: {w}x{h} flow by {perception.name}{coarse} at {work_w}x{work_h}, max |flow| {mag:.2f} px, "
          f"infer {t['infer']:.1f} ms")
    return 0
