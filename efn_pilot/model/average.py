"""`efn-pilot average OUT.pt CKPT CKPT...`: the uniform average of several checkpoints' weights, as one checkpoint.

Why: the training run already evaluates an exponential weight average over ~1000 steps (train.WeightAverage);
averaging a few of those taken thousands of steps apart widens the window once more. Measured on the dev set
(fp32, 2x2 no-overlap, runs/ of session 21): the averaged EMA weights of steps 173000, 173500, 174000, 174250 and
177500 gave FlyingChairs / Middlebury / Yosemite 3.539 / 1.954 / 0.780 px against 3.548-3.582 / 1.930-2.017 /
0.777-0.862 for the five alone. Integer buffers are taken from the latest checkpoint; the result records its
members ("average_of") and takes the latest member's step and sample count (the data the average has seen).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import torch

from ..outputs import check_writable, replace_atomically
from ..types import ModelError
from .train import read_checkpoint


def average_checkpoints(paths: list[Path]) -> dict:
    """Checkpoint blob whose float tensors are the mean of the members' (fp32 arithmetic, stored fp16)."""
    if len(paths) < 2:
        raise ModelError(f"averaging needs at least 2 checkpoints, got {len(paths)}")
    blobs = []
    for p in paths:
        blobs.append(read_checkpoint(p))
    ref = blobs[0]
    for p, b in zip(paths[1:], blobs[1:]):
        if b.get("spec") != ref.get("spec"):
            raise ModelError(f"checkpoint {p}: network spec differs from {paths[0]}'s; only one layout averages")
        if set(b["model"]) != set(ref["model"]):
            raise ModelError(f"checkpoint {p}: weight names differ from {paths[0]}'s")
    order = sorted(range(len(blobs)), key=lambda i: int(blobs[i].get("samples", 0)))
    latest = blobs[order[-1]]
    model = {}
    for k, v in latest["model"].items():
        if v.is_floating_point():
            model[k] = (sum(b["model"][k].float() for b in blobs) / len(blobs)).half()
        else:
            model[k] = v.clone()
    return {"model": model, "step": int(latest.get("step", 0)), "samples": int(latest.get("samples", 0)),
            "spec": latest.get("spec", {}),
            "average_of": [{"step": int(blobs[i].get("step", 0)), "samples": int(blobs[i].get("samples", 0))}
                           for i in order]}


def _save(blob: dict, path: Path) -> None:
    """torch.save, whose zip writer reports a full disk as a RuntimeError: an OSError here, for one line."""
    try:
        torch.save(blob, path)
    except RuntimeError as exc:
        raise OSError(str(exc).splitlines()[0][:160]) from None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="efn-pilot average", description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="the averaged checkpoint to write (fp16 weights)")
    ap.add_argument("checkpoints", type=Path, nargs="+", help="two or more checkpoints of the same network")
    a = ap.parse_args(argv)
    check_writable(a.out, "OUT")  # before reading the members: a typo'd folder is one line, not a traceback
    blob = average_checkpoints(a.checkpoints)
    replace_atomically(a.out, lambda tmp: _save(blob, tmp), "OUT", ModelError)
    steps = ", ".join(str(m["step"]) for m in blob["average_of"])
    print(f"wrote {a.out}: the average of steps {steps} (step {blob['step']}, {blob['samples']} samples)")
    return 0
