"""The network's EPE by true-speed band on its own training mix (a held-out stream seed), and how much of the
motion it keeps ("along": median of the prediction projected on the true direction over its length).

Why: dev FlyingChairs pixels over 40 px carry ~0.9 px of its EPE, and 9 dev pairs cannot tell "never learned
large motion" from "large motion looks different in FlyingChairs". The same bands on the training distribution
can: if the network misses 60+ px there too, it is underfitting that motion, not failing to generalise.
Deterministic: the stream seed (987654) and start sample are fixed, so two checkpoints see the same pairs.

usage (repository root, 1 thread, ~3 s per batch of 8):
    python results/train/train_bands_probe.py CKPT [CKPT...] [--batches N] [--config params/train.yaml]
"""
from __future__ import annotations

import argparse

import numpy as np
import torch

from efn_pilot.model.train import load_network, load_train_config, training_stream

BANDS_PX = ((0.0, 10.0), (10.0, 40.0), (40.0, 60.0), (60.0, float("inf")))
SEED, START_SAMPLES = 987654, 2_100_000


def bands(ckpt: str, cfg, batches: int) -> dict:
    """{band: {share, epe, contrib, along}} of one checkpoint over `batches` batches of the held-out stream."""
    net, blob = load_network(ckpt)
    net.eval()
    data = iter(training_stream(cfg, cfg.stage_list(), SEED, START_SAMPLES))
    acc = {b: [0, 0.0, []] for b in BANDS_PX}
    total = 0
    for _ in range(batches):
        x, f, v = next(data)
        with torch.no_grad():
            o = net(x)[-1][:, :2]
        e = torch.linalg.norm(o - f, dim=1).numpy()
        g, ok = f.numpy(), v[:, 0].numpy() > 0.5
        mag = np.linalg.norm(g, axis=1)
        along = (o.numpy() * g).sum(1) / np.maximum(mag, 1e-6) ** 2
        total += int(ok.sum())
        for b in BANDS_PX:
            m = ok & (mag >= b[0]) & (mag < b[1])
            acc[b][0] += int(m.sum())
            acc[b][1] += float(e[m].sum())
            acc[b][2].append(along[m])
    out = {"step": blob.get("step"), "mean_epe": sum(a[1] for a in acc.values()) / max(total, 1)}
    for (lo, hi), (n, s, al) in acc.items():
        if n:
            name = f"s{lo:g}-{hi:g}" if np.isfinite(hi) else f"s{lo:g}+"
            out[name] = {"share": n / total, "epe": s / n, "contrib": s / total,
                         "along": float(np.median(np.concatenate(al)))}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoints", nargs="+")
    ap.add_argument("--batches", type=int, default=25)
    ap.add_argument("--config", default="params/train.yaml")
    a = ap.parse_args()
    torch.set_num_threads(1)
    cfg = load_train_config(a.config)
    for ck in a.checkpoints:
        r = bands(ck, cfg, a.batches)
        parts = [f"{k} {v['share']*100:.1f}% epe {v['epe']:.2f} along {v['along']:.2f}"
                 for k, v in r.items() if isinstance(v, dict)]
        print(f"{ck} (step {r['step']}): mean {r['mean_epe']:.3f}; " + "; ".join(parts), flush=True)


if __name__ == "__main__":
    main()
