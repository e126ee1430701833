# Training of the shipped EdgeFlowNet (`efn-pilot train --config params/train.yaml`).
# Resumes from runs/train/ckpt.pt, else from models/checkpoint-fp16.pt (committed), else starts fresh.
seed: 1                 # RNG seed of weights init and the data stream (int)
batch_size: 8           # samples per step (1-64)
lr: 1.0e-5              # Adam learning rate after warm-up (1e-6 - 1e-3); 2e-4 until 132k samples, 1e-4 (the paper's) until 220k, 5e-5 until 462k: the summed dev EPE had not improved on step 17000's in 80k samples at 1e-4 and swung +-40% between evals; 1e-4 again from 462k: with the weight average filtering that noise, dev FlyingChairs sat at 3.60-3.64 for 110k samples at 5e-5; 3e-5 from 670k: at 1e-4 the dev EPE had stopped falling (FlyingChairs 3.44-3.47, Middlebury 2.58-2.66 over the last 8k samples), a lower rate anneals the averaged weights; 1e-5 from 809k: at 3e-5 dev FlyingChairs sat at 3.51-3.59 and Middlebury at 2.35-2.70 for 66k samples (742k-808k)
lr_warmup_steps: 300    # linear warm-up, steps (0-10000)
weight_decay: 0.0       # AdamW decoupled weight decay (0-0.1)
grad_clip: 10.0         # gradient L2-norm clip (0.1-1000)
ema_decay: 0.999        # weight average: after each step avg = decay*avg + (1-decay)*weights ([0, 1); 0 = off). The average (over ~1/(1-decay) steps) is what is evaluated, kept as best and written to shipped_checkpoint; the raw weights train on in run_dir. 0.999 from 331k samples: raw dev FlyingChairs EPE swung 3.48-3.93 between evals 500 steps apart
label_clip_px: 120.0     # each gt flow component is clamped to +-this in the loss, px (1-1000). 50 until 464k samples; 120 with the large-motion tail (stages), which moves layers up to 90 px plus rotation/zoom
uncertainty_stop_grad: false  # true: the loss's uncertainty term (|F-G|/sigma) trains sigma only, the flow gets the plain L1 weight (true/false; false = the paper's loss, where the flow weight 1 + 1/sigma was 2.96 on dev FlyingChairs pixels under 10 px and 1.61 / 1.27 at 10-40 / over 40 px). Tried from 856k samples for 24k samples (3000 steps, a discarded branch in results/train/curve.json): dev FlyingChairs 3.473 -> 3.429, Middlebury 2.317 -> 2.480; the same start and data stream with the paper's loss gave 3.441 / 2.394 at step 109000 against the branch's 3.448 / 2.427, so the paper's loss stays (efn_pilot/model/loss.py)
total_samples: 3000000  # stop after this many samples in total, across resumes (int)
threads: 2              # torch intra-op threads (1-64)
workers: 1              # generator worker processes (0-8)
bf16: auto              # bf16 autocast for the forward pass: auto (bf16 where the CPU has AMX or AVX512-BF16, or on a bf16 GPU; else fp32), true, false. Emulated bf16 is ~10x slower
log_every: 25           # steps between progress lines
eval_every: 500         # steps between dev-set EPE evaluations (fp32, full frame)
checkpoint_every: 250   # steps between checkpoints (runs/train/ckpt.pt and the fp16 shipped one)
run_dir: runs/train     # logs and the full-precision resume checkpoint (ignored by git)
shipped_checkpoint: models/checkpoint-fp16.pt  # fp16 weights committed for resuming on a new machine (with ema_decay > 0: the averaged weights; a resume from it starts the raw weights there too)
dev_pairs: ../shared/data/flow-dev/pairs.csv   # dev benchmark for progress only (not trained on)
dev_datasets: [FlyingChairs, Middlebury, Yosemite]  # flow-dev datasets evaluated every eval_every steps (list; their EPE sum picks best-fp16.pt). Yosemite from 890k samples: every candidate since step 47500 failed the ship rule on it (int8 2x2 0.97-1.16 vs the shipped 0.88) without a curve to show when it moved
width: 32               # channels after conv1 (the shipped layout is 32)
flow_scale: 4.0         # px per unit head output (folded into the heads at export)
prefilter_sigma_px: 1.0  # fixed Gaussian low-pass of both input frames inside the network, sigma px (0-3; 0 = none; network.Prefilter, exported in the ONNX and TFLite graphs): the training frames are smoother than real cameras' (Laplacian/gradient 0.12-0.18 vs 0.23-0.26 on flow-dev) and the network shrank real-image flow by sharpness (Yosemite slow pixels: 0.49 of the motion, 0.90 with both frames blurred by 1.5 px). 1.0 from 930k samples: with it the 922k weights gave dev fp32 Middlebury 2.29 -> 1.64, Yosemite 1.08 -> 0.87, FlyingChairs 3.41 -> 3.33, held-out parallax 1.137 -> 1.147 (results/train/prefilter-probe-922912.json)
parallax_cache: runs/parallax-cache  # folder of rendered 3D parallax pairs (efn-pilot train --build-parallax-cache N makes it; ignored by git)
parallax_fraction: 0.3  # share of training samples drawn from that cache (0-1); 0 = generator only. 0.3 from 104k samples: in the sim the network's flow error was 4.6x DIS medium's (0.88 vs 0.19 px, gap scenario)
video_dirs: [../shared/data/video]  # folders of real videos whose consecutive frames become teacher-labelled training pairs (list of paths; missing ones are skipped; efn-pilot train --build-video-cache N labels them)
video_cache: runs/video-cache  # folder of those labelled pairs (ignored by git; rebuilt from the videos and seed)
video_fraction: 0.15    # share of training samples drawn from the video cache (0-1, parallax_fraction + video_fraction <= 1); 0 = none. 0.15 from 816k samples: dev Middlebury (real, small motion) stayed at 2.4-2.6 px against DIS medium's 0.95 on synthetic pairs alone; the 1600 cached pairs are 84% pixels under 5 px, 84% of pixels kept by the check. Labels: OpenCV DIS (finer than its medium preset) forward and backward, pixels whose two flows disagree by over 0.5 px + 5% are masked out
video_motion_fraction: 0.5  # share of the video pairs whose second frame gets a known random affine on top (0-1; 0 = their own motion only): translation up to video_motion_max_px, rotation +-4 deg, zoom +-6% about the centre, label composed exactly (parallax_cache.add_global_motion). 0.5 from ~897k samples: the video pairs are mostly still (median kept flow 1.3 px) and the network shrinks slow real-image flow (dev Middlebury regression slope x/y 0.70/0.56, DIS medium 1.03/0.91; Yosemite 0.87/0.76 at 808k -> 0.74/0.55 at 890k, after the video pairs came in; results/train/shrinkage-probe.json)
video_motion_max_px: 16.0  # cap of that added translation, px at the training crop (0-100)
photo_dirs: [../shared/data/video]  # folders of real videos/images whose frames become generator textures (list of paths; missing ones are skipped). Not the dev benchmark: flow-dev is never trained on
photo_fraction: 0.6     # share of generator textures that are crops of those real frames (0-1); 0 = procedural only. 0.3 from 272k samples: dev Middlebury (real, small motion) stayed at EPE 4.8-7.4 vs DIS 0.95 on procedural textures, and fell to 2.3-3.8 with them; 0.6 from 326k samples: dev Middlebury was still 2.5x DIS medium, with most of the error in smooth regions of real texture; the crops are magnified 1.9-2.1x to the 512 px texture; a branch from 702k samples that kept the photo's px scale (mirror-extended) took dev Middlebury from 2.56-2.61 to 3.51 in 18k samples and was discarded (training resumed from 702k)
flat_fraction: 0.08     # share of generator textures that are textureless: one colour, sometimes near black/white, sometimes faintly shaded (0-1); 0 = none. 0.08 from 330k samples: in flow-dev Yosemite's black sky the network invented 5.7 px of flow (8 px in int8) where the rest of the frame had about 1
clean_fraction: 0.5     # share of generated pairs left without blur, noise (sigma up to noise 4/255) and brightness/contrast change (0-1); 0 = every pair degraded. 0.5 from 742k samples: on dev FlyingChairs the network lost to DIS medium on pixels moving 10-40 px (EPE 6.3 vs 3.9) while beating it there on its own generated pairs (5.2-10.7 vs 6.6-15.5): DIS's median error at 10-40 px is 0.49 px on the real pairs, 2.50 on generated ones and 0.84 on generated ones without noise and photometric change, so the training pairs were much harder than real ones. Measured over 50k samples (742k-792k): dev fp32 full FlyingChairs 3.51-3.59 (3.54-3.56 before), Middlebury 2.43-2.70 (2.49-2.64 before), FlyingChairs s10-40 5.92 -> 5.90: no clear effect on FlyingChairs; kept (real cameras are noisy, half the pairs still are)
# Curriculum: small crops and small motions first (reference section 9), then full motions.
# until_samples (int), height/width px (multiples of 16), max_*_shift_px = translation caps in px.
thin_fraction: 0.25     # share of generated foreground objects drawn as thin structures: a chair-like frame (seat slab, legs, back) or 2-6 straight bars like branches and wires, bars 2 px to 8% of the object wide (0-1); 0 = ellipses, polygons and blobs only (generator._thin_mask). 0.25 from 926k samples: at 922k, 40+ px pixels carried 0.90 px of dev FlyingChairs' 3.41 px (fp32 full) and 10-40 px pixels 1.63; the worst pair (8.9 px) is a chair on thin legs moving 72 px, predicted at 0.11 of its motion, and the error maps light up chair legs that the compact silhouettes never showed (results/train/fc-bands-922912.json)
stages:
  - {until_samples: 40000, height: 192, width: 256, max_fg_shift_px: 12.0, max_bg_shift_px: 5.0}
  - {until_samples: 96000, height: 256, width: 320, max_fg_shift_px: 25.0, max_bg_shift_px: 10.0}
  # from 96k samples: large background motion. Dev FlyingChairs error was dominated by the two pairs whose whole
  # background moves 25-30 px on average (EPE 11-18 there vs 2-6 elsewhere); the 10-15 px caps never showed that.
  - {until_samples: 140000, height: 256, width: 320, max_fg_shift_px: 40.0, max_bg_shift_px: 25.0}
  - {until_samples: 464000, height: 256, width: 320, max_fg_shift_px: 50.0, max_bg_shift_px: 40.0}
  # from 464k samples: a large-motion tail (large_shift_fraction 0-1: share of layers whose translation is uniform
  # between the layer's cap and max_large_shift_px, px). Dev FlyingChairs pixels moving over 40 px (2% of them) had
  # an error about as large as their motion and made ~1 px of the 3.6 px EPE: training labels stopped at 50 px.
  - {until_samples: 686000, height: 256, width: 320, max_fg_shift_px: 50.0, max_bg_shift_px: 40.0,
     large_shift_fraction: 0.1, max_large_shift_px: 90.0}
  # from 686k samples: 192x256 crops, the same motions. At the operating point the network sees 176x240 chunks
  # (2x2 of the 480x352 work frame), so 192x256 still covers its whole input; a step costs 0.6x (pixels), i.e.
  # ~1.6x the samples per CPU hour (1.5 vs 2.5 s per batch of 8, measured paused on the 2-core CPU).
  - {until_samples: 1000000000, height: 192, width: 256, max_fg_shift_px: 50.0, max_bg_shift_px: 40.0,
     large_shift_fraction: 0.1, max_large_shift_px: 90.0}
