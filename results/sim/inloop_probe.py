"""Flow error of model files on frames the simulator's trials actually show the daemon, by speed band.

Why: the session-16 network (step 117000) beats step 47500 on held-out renders, native and 2x magnified, yet the
trials' in-loop flow EPE was higher (static 0.36 vs 0.18 px). This replays the same frames through both files,
split by true speed and by where the error sits (chunk seams, image border), to say which pixels carry it.

collect: run `efn-pilot sim` (its arguments after OUT.npz; use --backend gt so the flight does not depend on a
network) and keep every Nth perceived pair: both frames (rendered size), exact flow and its valid mask.
score: each model through the daemon's own perception (make_perception: work size, chunks, pooling) -> JSON.

Usage, from the repository root:
    python results/sim/inloop_probe.py collect OUT.npz --every 5 -- --scenario static --trials 2 --seed 1 \
        --backend gt --width 240 --height 176
    python results/sim/inloop_probe.py score OUT.npz --report R.json MODEL.onnx [...]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from efn_pilot.estimator import PerceptionParams, make_perception
from efn_pilot.sim import trials
from efn_pilot.types import Frame

BANDS_PX = ((0, 0.5), (0.5, 2), (2, 5), (5, 1e9))


def collect(out: Path, every: int, sim_args: list[str]) -> None:
    """Run the sim with a patched TimedPerception that keeps every `every`-th pair with exact flow."""
    kept: dict[str, list] = {"img1": [], "img2": [], "flow": [], "valid": []}
    original = trials.TimedPerception.perceive

    def perceive(self, prev, cur):  # noqa: ANN001
        out_ = original(self, prev, cur)
        gt = cur.meta.get("gt_flow")
        if (gt is not None and self.calls % every == 0
                and cur.meta.get("gt_from_seq", prev.seq) == prev.seq):
            valid = cur.meta.get("gt_valid")
            kept["img1"].append(prev.image.copy())
            kept["img2"].append(cur.image.copy())
            kept["flow"].append(np.asarray(gt, np.float32))
            kept["valid"].append(np.ones(gt.shape[:2], bool) if valid is None else np.asarray(valid, bool))
        return out_

    trials.TimedPerception.perceive = perceive
    try:
        trials.main(sim_args)
    finally:
        trials.TimedPerception.perceive = original
    np.savez_compressed(out, **{k: np.stack(v) for k, v in kept.items()})
    print(f"kept {len(kept['img1'])} pairs -> {out}")


def band(lo: float, hi: float) -> str:
    return f"s{lo:g}+" if hi >= 1e9 else f"s{lo:g}-{hi:g}"


def score_model(model: Path, data: dict, grid_width_px: int) -> dict:
    """EPE px of one model file on the collected pairs: on the behaviours' pooled grid (as in the trials) and at
    full rendered resolution by true speed, at chunk seams (within 8 px of the 2x2 cut lines) and elsewhere."""
    full = make_perception(PerceptionParams(backend="onnx" if model.suffix == ".onnx" else "tflite",
                                            model_path=str(model), threads=1, flow_grid_width_px=0))
    pooled = make_perception(PerceptionParams(backend="onnx" if model.suffix == ".onnx" else "tflite",
                                              model_path=str(model), threads=1, flow_grid_width_px=grid_width_px))
    n, h, w = data["flow"].shape[:3]
    seam = np.zeros((h, w), bool)
    seam[max(h // 2 - 8, 0):h // 2 + 8, :] = True
    seam[:, max(w // 2 - 8, 0):w // 2 + 8] = True
    border = np.zeros((h, w), bool)
    border[:8, :] = border[-8:, :] = border[:, :8] = border[:, -8:] = True
    sums = {k: [0.0, 0] for k in [band(*b) for b in BANDS_PX] + ["seam", "border", "interior", "all"]}
    grid_epe, along, per_frame = [], [], []
    for i in range(n):
        f1 = Frame(data["img1"][i], 0.0, 2 * i)
        f2 = Frame(data["img2"][i], 1 / 30, 2 * i + 1)
        flow = full.perceive(f1, f2).flow
        gt, ok = data["flow"][i], data["valid"][i] & np.isfinite(data["flow"][i]).all(-1)
        err = np.linalg.norm(flow - np.nan_to_num(gt), axis=-1)
        speed = np.linalg.norm(np.nan_to_num(gt), axis=-1)
        masks = {band(lo, hi): (speed >= lo) & (speed < hi) for lo, hi in BANDS_PX}
        masks.update(seam=seam, border=border & ~seam, interior=~seam & ~border, all=np.ones_like(seam))
        for k, m in masks.items():
            m = m & ok
            sums[k][0] += float(err[m].sum())
            sums[k][1] += int(m.sum())
        moving = ok & (speed > 0.5)
        if moving.any():  # share of the true motion returned: projection of the estimate on the true direction
            along.append(float(np.median((flow[moving] * gt[moving]).sum(-1) / speed[moving] ** 2)))
        e = trials.grid_epe_px(pooled.perceive(f1, f2).flow, gt, data["valid"][i])
        if e is not None:
            grid_epe.append(e)
        per_frame.append({"i": i, "grid_epe_px": e, "full_epe_px": float(err[ok].mean()) if ok.any() else None,
                          "speed_p50_px": float(np.median(speed[ok])) if ok.any() else None,
                          "speed_p99_px": float(np.percentile(speed[ok], 99)) if ok.any() else None})
    total = max(sums["all"][1], 1)
    return {"grid_epe_px_mean": float(np.mean(grid_epe)) if grid_epe else None,
            "full_res": {k: {"epe_px": s / c if c else None, "share": c / total,
                             "contribution_px": s / total} for k, (s, c) in sums.items()},
            "along_median": float(np.median(along)) if along else None,
            "grid_epe_px_p50": float(np.median(grid_epe)) if grid_epe else None, "per_frame": per_frame}


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "collect":
        split = argv.index("--") if "--" in argv else len(argv)
        ap = argparse.ArgumentParser(prog="inloop_probe.py collect")
        ap.add_argument("out", type=Path)
        ap.add_argument("--every", type=int, default=5, help="keep every Nth perceived pair (1-1000)")
        a = ap.parse_args(argv[1:split])
        if not 1 <= a.every <= 1000:
            ap.error(f"--every {a.every}: must be in [1, 1000]")
        collect(a.out, a.every, argv[split + 1:])
        return 0
    ap = argparse.ArgumentParser(prog="inloop_probe.py score")
    ap.add_argument("cmd", choices=["score"])
    ap.add_argument("data", type=Path)
    ap.add_argument("models", nargs="+", type=Path)
    ap.add_argument("--grid-width-px", type=int, default=120)
    ap.add_argument("--report", type=Path, required=True)
    a = ap.parse_args(argv)
    data = dict(np.load(a.data))
    report = {"data": a.data.name, "pairs": int(data["flow"].shape[0]), "size_hw": list(data["flow"].shape[1:3]),
              "speed_px_median": float(np.median(np.linalg.norm(np.nan_to_num(data["flow"]), axis=-1))),
              "models": {}}
    for m in a.models:
        report["models"][str(m)] = r = score_model(m, data, a.grid_width_px)
        fr = r["full_res"]
        print(f"{m}: grid {r['grid_epe_px_mean']:.3f} px (p50 {r['grid_epe_px_p50']:.3f})  full {fr['all']['epe_px']:.3f}  along {r['along_median']:.2f}  "
              + "  ".join(f"{k} {v['epe_px']:.3f}({v['share']:.2f})" for k, v in fr.items()
                          if k != "all" and v["epe_px"] is not None))
    a.report.write_text(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
