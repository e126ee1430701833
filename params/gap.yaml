# Mode file: gap (merged after default.yaml)
mode: gap  # -, one of free_space|gap|dodge: navigation mode
perception:
  pair_stride: 3  # frames, 1-10: flow from the frame 3 back (0.1 s at 30 Hz): the gap's parallax is sub-pixel per frame, 3x the baseline lifts it above the int8 network's error
  overlap_px: 32  # px, 0-128: the gap is usually near the image centre, where the 2x2 chunk seams cross; 32 px of overlap gives the network context there
  work_width: 416  # px, 0-4096: 2 x (240 - 32): with 32 px overlap the 2x2 chunks stay 176x240, the shipped model's fixed input
  work_height: 288  # px, 0-4096: 2 x (176 - 32)
  prealign: false  # -, true/false: off in gap mode (on in default.yaml). The gap is the region whose flow is smaller than the wall's; with the 3-frame pair stride the wall moves enough for the chunk's shift to pass the gate, and after it the gap's own motion becomes a large residual the network under-estimates, so the gap looks like the wall. Measured (session 39, efn-pilot sim --scenario gap --trials 50 --seed 101, TFLite 240x176, threads 1): 44/50 with it (results/sim/s39-prealign-gap.json; fails 118, 125, 133, 134, 143, 146, the gap's flow kept at 0.16 of its motion on seed 125), 48/50 without (results/sim/s39-gap-noalign.json); the session-40 files, trained on pre-aligned pairs, the same: 44/50 with it (results/sim/s40-gap-prealign.json; seed 125's gap flow kept at 0.17 of its motion), 47/50 without (results/sim/s40-shipped-gap.json)
gap:
  gap_flow_ratio: 0.8  # -, 0.05-0.95: gap core below this x the wall's flow; the network blurs the gap (median ratio there 0.81 vs 0.57 with DIS), 0.8 separates it from the wall (seeds 1-8, 896 frames: 86% of frames find the true gap, 3% a wrong region)
  gap_extent_ratio: 0.84  # -, 0.05-0.99: gap extent (hysteresis) around a core. 0.84 from session 16 (was 0.85): re-scored on seeds 1-8 it gave both the step-47500 and the step-117000 networks more hits and fewer false regions (hit/false 0.55/0.31 -> 0.58/0.25 and 0.42/0.25 -> 0.45/0.17; results/sim/gap-thresholds-s16.txt); closed loop on seeds 101-150 with the step-117000 network: 45/50
