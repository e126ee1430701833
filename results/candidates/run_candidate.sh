#!/bin/bash
# Measure a candidate checkpoint the way a shipped model is measured, in one go:
#   export (ONNX fp32/int8, TFLite, card) -> efn-pilot eval on flow-dev and the held-out stereo pairs -> closed-loop sims on the shipped
#   model's seeds (static/dodge 1-50, gap 101-250: SHIP_RULE.md item 6 as amended in session 35) -> open-loop gap A/B against the shipped model (seeds 1-8).
# Usage: bash results/candidates/run_candidate.sh CHECKPOINT OUT_DIR      (from the repository root)
# SKIP_SHADOW=1 leaves out the open-loop gap A/B (not part of the ship rule; saves ~5 min).
# A running trainer is paused (SIGSTOP) for the whole run so that export/eval timings are not disturbed and
# the sims get both cores; it is resumed on exit, also on error or Ctrl-C. About 45 minutes on 2 cores.
set -u
CK=${1:?checkpoint}; D=${2:?output folder}
mkdir -p "$D"
TR=$(pgrep -f "efn-pilot train" | tr '\n' ' ')
[ -n "$TR" ] && trap 'kill -CONT $TR 2>/dev/null' EXIT && kill -STOP $TR
cp "$CK" "$D/checkpoint.pt"
stamp() { echo "$(date +%T) $*" >> "$D/times.txt"; }
stamp start
efn-pilot export --checkpoint "$D/checkpoint.pt" --out-dir "$D" --calib-frames 64 --report "$D/export.json" > "$D/export.log" 2>&1 || { echo "export failed: $D/export.log"; exit 1; }
efn-pilot eval --data ../shared/data/flow-dev --models-dir "$D" --report "$D/flow-dev.json" > "$D/eval.log" 2>&1
# held-out real camera pairs (Middlebury stereo as flow; built once with `efn-pilot eval --fetch-heldout runs/heldout`)
[ -f runs/heldout/pairs.csv ] || efn-pilot eval --fetch-heldout runs/heldout > "$D/heldout-fetch.log" 2>&1
efn-pilot eval --data runs/heldout --models-dir "$D" --report "$D/heldout-stereo.json" > "$D/heldout.log" 2>&1
stamp eval
M="--set perception.model_path=$D/edgeflownet-int8.onnx --set perception.threads=1"
C="--backend tflite --width 240 --height 176"
efn-pilot sim --scenario static --trials 50 --seed 1 $C $M --report "$D/static-50.json" > "$D/static.log" 2>&1 &
efn-pilot sim --scenario dodge --trials 50 --seed 1 $C $M --report "$D/dodge-50.json" > "$D/dodge.log" 2>&1 &
wait
efn-pilot sim --scenario gap --trials 25 --seed 101 $C $M --report "$D/gap-101.json" > "$D/gap101.log" 2>&1 &
efn-pilot sim --scenario gap --trials 25 --seed 126 $C $M --report "$D/gap-126.json" > "$D/gap126.log" 2>&1 &
wait
efn-pilot sim --scenario gap --trials 50 --seed 151 $C $M --report "$D/gap-151.json" > "$D/gap151.log" 2>&1 &
efn-pilot sim --scenario gap --trials 50 --seed 201 $C $M --report "$D/gap-201.json" > "$D/gap201.log" 2>&1 &
wait
stamp sims
[ -n "${SKIP_SHADOW:-}" ] || python results/sim/gap_shadow.py "$D/edgeflownet-int8.onnx" "$D/gap-shadow-1-8.json" --scenario gap --trials 8 --seed 1 $C \
    --set perception.threads=1 > "$D/shadow.log" 2>&1
stamp done
python - "$D" <<'P'
import json, sys
from pathlib import Path
from efn_pilot.sim.trials import summarise
d = Path(sys.argv[1])
for name in ("static-50", "dodge-50"):
    s = json.loads((d / f"{name}.json").read_text())["summary"]
    print(name, {k: s.get(k) for k in ("successes", "trials", "sr", "dr", "collisions", "timeouts", "min_clearance_m", "flow_epe_px_mean")})
for name, firsts in (("gap-101-150", (101, 126)), ("gap-151-250", (151, 201))):
    recs = sum((json.loads((d / f"gap-{s}.json").read_text())["trials"] for s in firsts), [])
    g = summarise(recs)
    (d / f"{name}.json").write_text(json.dumps({"summary": g, "trials": recs}, indent=1))
    print(name, {k: g.get(k) for k in ("successes", "trials", "sr", "dr", "collisions", "timeouts", "min_clearance_m", "flow_epe_px_mean")})
P
