"""`efn-pilot qat`: a short quantisation-aware fine-tune of a checkpoint before `efn-pilot export` (see qat.py).

    efn-pilot qat --checkpoint models/checkpoint-fp16.pt --out runs/qat/checkpoint.pt --steps 300
    efn-pilot export --checkpoint runs/qat/checkpoint.pt --out-dir runs/qat ...

The fine-tune starts from the checkpoint's weights, equalised as the exporter equalises them (so the export's own
equalisation finds them already balanced), observes the activation ranges on the exporter's calibration frames,
then trains `--steps` steps on the training stream of params/train.yaml (its last curriculum stage, a seed of its
own) with the rounding in the forward pass. It writes a checkpoint in the usual format plus a "qat" record, and
prints the dev EPE in fp32 and simulated int8 before and after.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np
import torch

from ..outputs import check_writable
from ..types import ModelError
from .equalize import equalise_enc1
from .loss import multiscale_loss
from .qat import QatReport, float_state, freeze, prepare
from .quantize import calibration_frames
from .train import TrainConfig, dev_epe, load_network, load_train_config, save_checkpoint, training_stream

QAT_SEED_OFFSET = 5000  # the fine-tune's data stream is seeded apart from the main run's
DEV_DATASETS = ["FlyingChairs", "Middlebury", "Yosemite"]  # Yosemite is where post-training int8 lost most


def _dev(net: torch.nn.Module, cfg: TrainConfig) -> dict[str, float]:
    return dev_epe(net, cfg.dev_pairs, DEV_DATASETS)  # type: ignore[arg-type]


def _fmt(dev: dict[str, float]) -> str:
    return " ".join(f"{k} {v:.3f}" for k, v in dev.items()) or "(no dev pairs)"


def finetune(cfg: TrainConfig, checkpoint: Path, out: Path, steps: int, lr: float, calib_frames: int = 64,
             calib_seed: int = 7, evaluate: bool = True, calib_hw: tuple[int, int] = (176, 240)) -> dict:
    """Run the fine-tune; returns a report dict (also stored in the output checkpoint under "qat")."""
    if not checkpoint.exists():
        raise ModelError(f"{checkpoint}: checkpoint not found")
    torch.manual_seed(cfg.seed + QAT_SEED_OFFSET)
    torch.set_num_threads(cfg.threads)
    net, blob = load_network(checkpoint)
    samples0 = int(blob.get("samples", 0))
    # the generator worker is forked before torch computes anything here: a fork after the intra-op thread pool
    # has run hung the worker (measured: no progress in 5 min)
    last = cfg.stage_list()[-1]
    data = training_stream(cfg, [replace(last, until_samples=10**12)], cfg.seed + QAT_SEED_OFFSET, samples0)
    loader = torch.utils.data.DataLoader(data, batch_size=None, num_workers=cfg.workers,
                                         prefetch_factor=4 if cfg.workers else None)
    batches = iter(loader)
    frames = np.concatenate(calibration_frames(calib_frames, calib_seed, calib_hw))
    eq = equalise_enc1(net, frames)
    report: dict = {"from": str(checkpoint), "equalisation": eq.as_dict()}
    if evaluate:
        report["dev_fp32_before"] = _dev(net, cfg)
        print(f"fp32 before: {_fmt(report['dev_fp32_before'])}", flush=True)
    quants = prepare(net)
    net.eval()
    with torch.no_grad():
        for i in range(0, len(frames), 8):
            net(torch.from_numpy(frames[i:i + 8]))
    freeze(quants)
    if evaluate:
        report["dev_int8sim_before"] = _dev(net, cfg)
        print(f"simulated int8 before: {_fmt(report['dev_int8sim_before'])}", flush=True)
    opt = torch.optim.AdamW([p for p in net.parameters() if p.requires_grad], lr=lr, weight_decay=0.0)
    net.train()
    t0 = time.time()
    step = 0
    while step < steps:
        x, gt, valid = next(batches)
        loss, parts = multiscale_loss(net(x), gt, valid, label_clip_px=cfg.label_clip_px,
                                      uncertainty_stop_grad=cfg.uncertainty_stop_grad)
        if not math.isfinite(parts["loss"]):
            raise RuntimeError(f"QAT loss became {parts['loss']} at step {step}")
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(net.parameters(), cfg.grad_clip)
        opt.step()
        step += 1
        if step % cfg.log_every == 0 or step == steps:
            rate = step * cfg.batch_size / max(time.time() - t0, 1e-6)
            done = int(30 * step / steps)
            print(f"[{'#' * done}{'-' * (30 - done)}] qat step {step}/{steps} loss {parts['loss']:.3f} "
                  f"{rate:.1f} samples/s eta {(steps - step) * cfg.batch_size / max(rate, 1e-6) / 60:.1f} min",
                  flush=True)
    del batches, loader  # stops the generator worker
    net.eval()
    if evaluate:
        report["dev_int8sim_after"] = _dev(net, cfg)
        print(f"simulated int8 after: {_fmt(report['dev_int8sim_after'])}", flush=True)
    state = float_state(net)
    plain, _ = load_network(checkpoint)
    plain.load_state_dict(state)
    if evaluate:
        report["dev_fp32_after"] = _dev(plain, cfg)
        print(f"fp32 after: {_fmt(report['dev_fp32_after'])}", flush=True)
    report["run"] = asdict(QatReport(steps=step, lr=lr, calib_batches=len(frames), start_samples=samples0))
    save_checkpoint(out, plain, None, int(blob.get("step", 0)), samples0 + step * cfg.batch_size,
                    extra={"qat": report})
    print(f"wrote {out}", flush=True)
    return report


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="efn-pilot qat", description=__doc__.split("\n\n")[0])
    ap.add_argument("--checkpoint", type=Path, default=Path("models/checkpoint-fp16.pt"),
                    help="weights to fine-tune (default: the committed checkpoint)")
    ap.add_argument("--out", type=Path, required=True, help="fine-tuned checkpoint to write (.pt)")
    ap.add_argument("--config", default="params/train.yaml", help="training config: data mix, batch, threads")
    ap.add_argument("--steps", type=int, default=300, help="fine-tune steps (1-100000)")
    ap.add_argument("--lr", type=float, default=1e-5, help="AdamW learning rate (1e-7 - 1e-3)")
    ap.add_argument("--calib-frames", type=int, default=64, help="frames that set the activation ranges (8-4096)")
    ap.add_argument("--no-eval", action="store_true", help="skip the dev EPE before/after")
    a = ap.parse_args(argv)
    problems = []
    if not 1 <= a.steps <= 100_000:
        problems.append(f"--steps {a.steps}: allowed 1-100000")
    if not 1e-7 <= a.lr <= 1e-3:
        problems.append(f"--lr {a.lr}: allowed 1e-7 - 1e-3")
    if not 8 <= a.calib_frames <= 4096:
        problems.append(f"--calib-frames {a.calib_frames}: allowed 8-4096")
    if problems:
        print("error: " + "; ".join(problems), file=sys.stderr)
        return 2
    try:
        cfg = load_train_config(a.config)
        cfg.validate()
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    check_writable(a.out, "--out")  # before the fine-tune, not after it (ConfigError naming --out)
    finetune(cfg, a.checkpoint, a.out, a.steps, a.lr, a.calib_frames, evaluate=not a.no_eval)
    return 0


if __name__ == "__main__":
    sys.exit(main())
