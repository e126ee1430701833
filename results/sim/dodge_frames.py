"""Per-frame dodge detector internals for one dodge trial: python runs/s19/dodge_frames.py MODEL SEED OUT.json"""
import json, sys
import numpy as np
import efn_pilot.behaviours.dodge as dodge
from efn_pilot.behaviours.common import sub_median

model, seed, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
rows = []
orig = dodge.detect_obstacle

def traced(cf, flow_px, params):
    ok = None if cf.all_valid else cf.valid
    bg0, bg1 = sub_median(flow_px[..., 0], ok), sub_median(flow_px[..., 1], ok)
    resid = dodge._residual_px_s(flow_px, np.float32(bg0), np.float32(bg1), cf.dt_s)
    rmag = np.hypot(resid[..., 0], resid[..., 1])
    mad = sub_median(rmag, ok)
    thr0 = max(cf.px(params.residual_min_px_s), params.residual_mad_k * mad)
    unc_hi = float(np.mean(cf.unc_px > cf.px(params.uncertainty_hi_px))) if cf.unc_px is not None else None
    obs = orig(cf, flow_px, params)
    rows.append({"frame": len(rows), "thr0": float(thr0), "min_thr": float(cf.px(params.residual_min_px_s)),
                 "mad_k": float(params.residual_mad_k * mad), "rmag_max": float(rmag.max()),
                 "above_frac": float(np.mean(rmag > thr0)), "unc_hi_frac": unc_hi,
                 "unc_p99": float(np.percentile(cf.unc_px, 99)) if cf.unc_px is not None else None,
                 "detected": obs is not None, "area": obs.area_frac if obs is not None else 0.0})
    return obs

dodge.detect_obstacle = traced
from efn_pilot.cli import main
rc = main(["sim", "--scenario", "dodge", "--trials", "1", "--seed", str(seed), "--backend", "tflite", "--width", "240",
           "--height", "176", "--set", "perception.threads=1", "--set", f"perception.model_path={model}",
           "--report", out + ".sim.json"])
json.dump(rows, open(out, "w"), indent=0)
