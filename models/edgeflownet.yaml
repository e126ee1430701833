# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-25'
files:
  fp32_onnx: models/edgeflownet-fp32.onnx
  int8_onnx: models/edgeflownet-int8.onnx
  int8_tflite: models/edgeflownet-int8.tflite
  edgetpu_tflite: models/edgeflownet-int8_edgetpu.tflite (made by edgetpu_compiler, see edgetpu)
input:
  onnx: frames float32 (B,6,H,W), dynamic B/H/W, H and W multiples of 16
  tflite: frames uint8 (4,176,240,6) NHWC, scale 1.0 zero point 0 (raw pixels, exact)
  channels: '[frame1 B,G,R, frame2 B,G,R] raw 0-255 (OpenCV BGR order, no normalisation)'
  prefilter: 'Gaussian sigma 1 px on all six channels, edge-replicated borders, inside both graphs (fixed separable
    depthwise conv before the first conv, also in training; feed unfiltered frames): training frames are smoother
    than the dev benchmark''s (flow-dev) and the network shrank the flow of sharper frames'
output:
  onnx: flow_unc float32 (B,4,H,W) = [flow x px, flow y px, S_x, S_y] from frame1 to frame2
  tflite: 'int8 (4,176,240,4) NHWC, dequantise with the output tensor''s scale/zero point; plus int8 (4,44,60,4):
    the same tensor box-averaged over 4x4 cells in the graph (depthwise conv, weights 1/16, quantised like the full
    output so it cannot clip sooner), which the hot path decodes for an exact 2x2 tiling at 480x352 (the behaviours''
    120x88 grid) instead of pooling 676 KB on the host'
  uncertainty: unc px = softplus(S + 1e-3) (the loss's scale term)
operating_point:
  frame: 480x352 (W x H) work resolution
  chunks: 2x2 with overlap 0 -> batch 4x176x240 (paper table V); overlap d -> (176+d)x(240+d), ONNX only (the TFLite
    file has the fixed no-overlap shape)
  stitch: hard cut at the seams, overlap discarded
quantisation:
  onnx_int8: onnxruntime quantize_static, QDQ, per-channel symmetric int8 weights, asymmetric uint8 activations
    (uint8 = U8S8, ~3x faster than S8S8 in onnxruntime on x86); quant_pre_process(skip_symbolic_shape=True); every
    ReLU moved before its DepthToSpace (exact) so it fuses with the Conv
  enc1_weights: 'trained on its int8-rounded weights (symmetric per output channel, straight-through gradients;
    the exports'' rounding is then exact): behind the prefilter enc1 learned high-gain deblurring kernels whose
    rounding at export alone cost dev Yosemite 0.85 -> 1.00 px (step 130000)'
  onnx_flow_tail: 'float: the coarse flow head (head1), both upsamplings and both adds stay fp32 in the QDQ file
    (4-16 channel tensors, under 1% of the multiply-adds); 8-bit flow tensors over the calibrated +-35 px have 0.27
    px steps and the chain rounded to them five times (int8-vs-fp32 flow on held-out video pairs 0.225 -> 0.161
    px, measured at step 111000). The TFLite file stays all-integer for the EdgeTPU'
  calibration:
    method: percentile
    frames: 64
    data: 'seeded procedural FlyingChairs-style pairs + consecutive frames of the shared videos, every other pair
      through a random unsharp mask as in training (real cameras are crisper: int8 2x2 dev Yosemite 0.913 -> 0.866
      px at step 117000); method chosen by its worst int8/fp32 EPE ratio over held-out generated pairs and rendered
      3D parallax pairs (the sim domain), near-ties by int8-vs-fp32 deviation on held-out video pairs (scores under
      measured.int8)'
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.095046520233154
    channels: 32
    fp32_max_abs_change_px: 9.769845008850098
    why: 'before both int8 exports, enc1''s output channels are scaled to a common range on the calibration frames
      and enc2''s input channels inversely (the same fp32 function, ReLU is positively homogeneous): int8 then keeps
      the small channels'' resolution (efn_pilot/model/equalize.py)'
  tflite: 'TFLiteConverter full-integer (TFLITE_BUILTINS_INT8) from a Keras NHWC rebuild of the same weights, representative
    dataset from the same calibration frames; activation ranges: minmax (the converter''s min/max over the representative
    data)'
edgetpu:
  command: edgetpu_compiler -s -o models models/edgeflownet-int8.tflite
  note: 'Coral''s edgetpu_compiler is not on PyPI/Debian and cannot run on the build machines; run it on a host
    that has it, ship the _edgetpu.tflite beside the .tflite and select backend edgetpu (loads libedgetpu.so.1 lazily,
    fails with a clear message when absent). -s prints which ops map to the TPU. The graph holds CONV_2D, ADD, PAD,
    RESIZE_BILINEAR, DEPTH_TO_SPACE, one QUANTIZE and the pooled output''s 4x4 stride-4 DEPTHWISE_CONV_2D; check
    DEPTH_TO_SPACE and the depthwise stride in that log (not verified here): an op the compiler cannot map runs
    on the CPU and splits the graph.'
network_deviations:
- 'every stride-2 transposed conv is a conv -> PixelShuffle(2) (ONNX DepthToSpace CRD), because onnxruntime has
  no int8 ConvTranspose; a 3x3 conv to 4*Cout covers a 3x3 or 5x5 stride-2 transposed conv exactly. The T4 -> T2
  upsampling (the paper''s 5x5 transposed conv) is a 1x1 conv -> PixelShuffle, i.e. a 2x2 stride-2 transposed conv
  (the 3x3 version cost 0.7 GMAC per 480x352 frame; the 3x3 head after it restores spatial mixing). The paper''s
  T2 -> T1 upsampling (7x7 transposed conv) is gone: see the sub-pixel finest scale below.'
- 'the three 7x7 heads are 3x3: 4-output-channel 7x7 heads took ~70% of int8 time (reference section 4).'
- 'the finest scale is a sub-pixel head: T2 (1/2 res) -> 3x3 conv to 16 ch, plus a fixed 3x3 conv that is the bilinear
  x2 upsampling of scale 2 written per output phase, -> DepthToSpace(2). It replaces the T2 -> T1 upsampling, the
  full-resolution head and the full-resolution bilinear resize + add, which cost ~5 of 16 ms in LiteRT int8 (results/bench/README.md
  section 4). Scale 3 is still up(scale 2) + increment (eq. 3); the fixed upsampling pads with zeros, so it differs
  from a clamped bilinear resize on the 1-px image border only.'
- 'no BatchNorm: BN ran in inference mode in the release, i.e. a fixed affine already folded into conv bias.'
- input scaling (1/255) and the head output scale are constant multiplies folded into the first conv and the heads
  at export, so the exported graph takes raw 0-255 BGR like the release.
- 'with NetworkSpec.prefilter_sigma_px > 0 (training from 930k samples: 1 px) a fixed Gaussian low-pass of the six
  input channels comes first (Prefilter: edge-replicated borders, separable depthwise, not trained), in training
  and in both exported graphs: real cameras'' frames are sharper than any training frame and the network shrank
  their flow.'
- 'with NetworkSpec.enc1_int8_weights the first conv computes with its weights rounded to the int8 grid (symmetric,
  per output channel, the exporters'' rounding) and passes gradients straight through to the float weights: behind
  the prefilter enc1 learned high-gain deblurring kernels whose rounding alone cost int8 Yosemite 0.85 -> 1.00 px
  at step 130000 (results/train/weight-rounding-130000.json). The exports round the same way, so the int8 file''s
  enc1 equals the trained one.'
- 'with NetworkSpec.enc1_int8_activations enc1''s output (after its ReLU) is rounded to 256 levels per channel over
  [0, the channel''s running maximum] in training and evaluation, straight-through gradients: with the weights trained
  rounded, this tensor''s int8 rounding was most of what int8 still lost (step 139000, 2x2: Middlebury 1.789 px
  int8, 1.671 with only this tensor in float, 1.616 fp32; results/train/activation_quant_probe.py). The export equalises
  enc1''s channels to a common range (equalize.py), so its one per-tensor scale is a per-channel step there too.'
- 'with NetworkSpec.trunk_int8_activations two more tensors are rounded the same way, per tensor (one range, as
  the int8 graphs quantise them): enc2''s output (after its ReLU) and res2''s second conv output (signed, before
  the skip add), each to 256 levels with a zero point over [running minimum, running maximum], straight-through
  gradients. With enc1''s output trained rounded, these two were what int8 still lost most on (step 143750, 2x2
  Middlebury: int8 1.785 px; 1.753 with only enc2''s output in float, 1.727 with only res2''s second conv in float;
  every other tensor within 0.01 of the int8 file). Neither can be equalised: enc2''s output also feeds the skip
  add.'
- 'with NetworkSpec.context_dilations (not in the paper; empty = the paper''s layout) one ContextBlock per entry
  sits after res4 at 1/16 resolution: a dilated 3x3 conv and a 1x1 conv with an identity skip, the 1x1 zero-initialised
  so that adding the blocks to trained weights leaves the function unchanged. Why: on its own training mix the network
  kept 0.84 of 40-60 px motion and 0.38 of 60+ px (along the true direction; 10-40 px: 0.98; step 254000), and those
  pixels carry most of dev FlyingChairs'' error; the trunk''s effective reach at 1/16 is a few cells (~50 px), and
  a dilation-d block adds +-16*d px of context for 7% more MACs per block (results/train/train_bands_probe.py, results/train/context-blocks.md).'
- 'with NetworkSpec.decoder_skips (not in the paper, whose decoder has no encoder-decoder skips) two 1x1 convs carry
  encoder features into the decoder: res3''s output (1/8) is added to up3''s output before dres3 and res2''s output
  (1/4) to up2''s output (trunk T4), each followed by a ReLU; both 1x1 convs start at zero, so adding them to trained
  weights leaves the function unchanged (both sums are post-ReLU). Why: on pure translations of real photos the
  1/2 and full-resolution heads add nothing to the 1/4 scale''s flow (EPE 1.83 / 1.81 / 1.81 px at 25 px, step 288000;
  results/train/decoder-skips.md): the decoder sees the image only through the 1/16 bottleneck, so the finer scales
  have nothing to refine against. +20.7k parameters, two adds.'
- 'with NetworkSpec.frame2_shifts_px = s > 0 (not in the paper; 0 = off, an experimental training branch from session
  44 that the exporters refuse) frame 2 also enters the first layer as 8 copies displaced by s px ((+-s, 0), (0,
  +-s), (+-s, +-s); edge-replicated), through a zero-initialised 3x3 stride-2 conv whose output is added to enc1''s
  before its ReLU (Frame2Shifts), so adding it to trained weights leaves the function unchanged. Why: the network
  stacks both frames as input channels (early fusion, no correlation of separate features), so a far match is resolved
  only at its coarse scales: on pure translations of real frames it misses 20-30 px by 0.8-1.6 px (median, 192x256
  crops; DIS medium 0.07; results/eval/s44-shift-probe.txt), which is the gap between plain and pre-aligned 2x2
  chunks on dev FlyingChairs (pairs 4-5, whole backgrounds moving 24-27 px). A displaced copy brings a 25 px match
  within ~9 px of one copy, where the first layers match well. +6.9k parameters, +4.0 % MACs (7.34 -> 7.63 GMAC
  per 480x352 frame as 2x2 chunks of 176x240, counted over the conv layers). Tried at 16 px for 4500 steps and dropped:
  the far-shift error did not move (results/train/frame2-shifts.md).'
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: results/candidates/average-479000-481000/checkpoint-fp16.pt
  step: 481000
  samples: 3848000
  params: 5098232
  width: 32
  data:
  - procedural FlyingChairs-style pairs (efn_pilot/model/generator.py, seeded), curriculum of crop size and motion
    caps (params/train.yaml stages); batch 8, AdamW, bf16 autocast, lr 2e-4 until 132k samples
  - 'from 102k samples: rendered 3D parallax pairs of the simulator''s scenes mixed in (efn_pilot/sim/training_pairs.py
    via the seeded cache of efn_pilot/model/parallax_cache.py; parallax_fraction 0.15, 0.3 from 104k)'
  - 'from 132k samples: lr 1e-4'
  - 'from 220k samples: lr 5e-5'
  - 'from 272k samples: 30% of the generator''s textures are crops of real video frames (photo_dirs / photo_fraction;
    synthetic exact motion, never the dev pairs)'
  - 'from 326k samples: photo_fraction 0.6'
  - 'from 330k samples: 8% of the generator''s textures are textureless surfaces (flat_fraction 0.08)'
  - 'from 334k samples: the weights are an exponential average of the trained ones (ema_decay 0.999): that average
    is evaluated, kept as best and shipped'
  - 'from 462k samples: lr 1e-4 again (the average filters the step-to-step noise)'
  - 'from 464k samples: a large-motion tail: 10% of layers translate uniformly between their cap and 90 px; labels
    clamped at 120 px (was 50)'
  - 'from 660k samples: fp32 forward on CPUs without native bf16 (bf16: auto; emulated bf16 was 10x slower there)'
  - 'from 670k samples: lr 3e-5 (at 1e-4 the dev EPE had been flat for the last 8k samples)'
  - 'from 686k samples: 192x256 crops instead of 256x320, same motions (the network''s input is 176x240; 1.6x the
    samples per CPU hour)'
  - 'from 742k samples: half of the generated pairs clean: no blur, noise or brightness/contrast change (the degraded
    pairs were much harder than real ones: DIS medium''s median error at 10-40 px 2.5 px on them, 0.5 px on dev
    FlyingChairs)'
  - 'from 810k samples: lr 1e-5 instead of 3e-5 (dev EPE flat at 3e-5 for 66k samples)'
  - 'from 816k samples: 15% of samples are real frame pairs of the two clips in shared/data/video, labelled by OpenCV
    DIS (finer than its medium preset) forward and backward, pixels where the two disagree masked out (efn_pilot/model/video_pairs.py)'
  - 'from 890k samples: half of those video pairs get a known random affine on top of the teacher label (up to 16
    px, +-4 deg, +-6% zoom; video_motion_fraction 0.5): the mostly still video pairs had taught a small-flow prior
    on real images'
  - 'from 926k samples: a quarter of the generated foreground objects are thin structures (chair-like frames on
    legs, branches, wires; thin_fraction 0.25): dev FlyingChairs'' error sat on chair legs and fast chairs'
  - 'from 930k samples: the fixed input low-pass (network.Prefilter, sigma 1 px) in front of the network in training
    too: the weights before it were trained on unfiltered frames'
  - 'from 960k samples: half of all training pairs sharpened: both frames through the same random unsharp mask (sigma
    0.7-1.5 px, amount 0.5-2.5; sharpen_fraction 0.5): the training frames were smoother than the dev benchmark''s
    (Laplacian/gradient 0.12-0.19 against 0.23-0.26 on flow-dev)'
  - 'from 986k samples: a quarter of the generated foreground objects textureless (one colour, some near black or
    white, some faintly shaded; object_flat_fraction 0.25): the worst dev FlyingChairs pairs erred inside black
    chairs, a black object and a pale sky'
  - 'from 1078k samples: enc1 computes with its weights rounded to the int8 grid (enc1_int8_weights, straight-through
    gradients): its rounding at export alone had cost dev Yosemite 0.85 -> 1.00 px'
  - 'from 1120k samples: enc1''s output rounded to 256 levels per channel over its running range (enc1_int8_activations):
    that tensor''s int8 rounding was most of what int8 still lost on dev Middlebury'
  - 'from 1170k samples: enc2''s output and res2''s second conv output rounded per tensor on the uint8 grid over
    their running ranges (trunk_int8_activations): after enc1''s, the tensors whose int8 rounding cost most'
  - 'from 1192k samples: a fifth of the generated foreground objects small (17-49 px patches, small_object_fraction
    0.2): in the dodge sim the network kept about a quarter of a thrown box''s motion'
  - 'from 1298k samples: small objects off again (small_object_fraction 0): in 13k steps they had not moved the
    thrown object''s motion kept (0.40 on 203 sim pairs) and dev FlyingChairs had risen 0.06 px'
  - 'from 1424k samples: video pairs moved further (video_motion_max_px 40, video_motion_fraction 0.7): a pure translation
    of sharp real frames had 2.2 px EPE at 25 px and 10 px at 40 px, and dev FlyingChairs moves whole backgrounds
    24-27 px'
  - 'from 1474k samples: video pairs as before 1424k again (16 px, half of them): in 50k samples the translation
    error had not moved and dev Middlebury had risen 0.1-0.15 px'
  - 'from 1528k samples: learning rate 3e-5 (a warm restart; 1e-5 since 809k), because dev FlyingChairs had sat
    at 3.20-3.29 px for ~350k samples'
  - 'from 1576k samples: learning rate 1e-5 again, to anneal after the restart'
  - 'from 1659k samples: 256x320 crops again (192x256 since 686k), parallax and video caches re-rendered at that
    size: the 2x2 chunk error is mostly backgrounds moving 20-40 px, and a larger crop keeps more of such a background
    in view'
  - 'from 1698k samples: 192x256 crops again: at 256x320 training ran 3x slower and the 2x2 chunk error had not
    moved in 38k samples'
  - 'from 1708k samples: lr 3e-6 (1e-5 since 1576k): a lower-rate anneal of a plateau'
  - 'from 1795k samples: lr 1e-5 again; 42 real photographs of other scenes beside the two clips'' frames as generator
    textures (photo bank: opencv-doc, scikit-image, scikit-learn), because every photo texture had been a frame
    of two clips'
  - 'from 1840k samples: 23 more photographs in the photo bank (MATE and KDE Plasma wallpapers, mostly defocused
    backgrounds), 65 in all'
  - 'from 1862k samples: the photo bank''s 42 photographs again: with the wallpapers dev FlyingChairs had risen
    ~0.05 px'
  - 'from 1928k samples: 10% of samples are rendered wide-baseline pairs (the simulator''s rooms from two camera
    centres a stereo-like step apart, the nearest surfaces moving 5-100 px; wide_fraction 0.1, from the generated
    pairs'' share): on held-out real stereo pairs the network lost to DIS medium on 40-60 px motion'
  - 'from 2032k samples: two context blocks after res4 (network.ContextBlock, context_dilations [2, 4]: a dilated
    3x3 conv and a zero-initialised 1x1 with an identity skip at 1/16, their lr 10x, 30x from step 254750): on its
    own training mix the network kept 0.38 of 60+ px motion (results/train/context-blocks.md)'
  - 'from 2314k samples: decoder skips (network decoder_skips: res3''s output into the decoder at 1/8 and res2''s
    into trunk T4, each through a zero-initialised 1x1 conv, at the context blocks'' lr): on pure translations the
    1/2 and full-resolution heads added nothing to the 1/4 scale''s flow (results/train/decoder-skips.md)'
  - 'from 3296k samples: every training pair pre-aligned as the daemon''s perception.prealign does a chunk (prealign_fraction
    1.0: frame 2 moved by the pair''s gated phase-correlation shift, the label minus it), when that became the daemon''s
    default (results/eval/prealign.md)'
  weight_average_of:
  - step: 479000
    samples: 3832000
  - step: 479500
    samples: 3836000
  - step: 480000
    samples: 3840000
  - step: 480500
    samples: 3844000
  - step: 481000
    samples: 3848000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint results/candidates/average-479000-481000/checkpoint-fp16.pt --out-dir
    models --calib-frames 64 --report results/eval/export.json --eval-report results/candidates/average-479000-481000/flow-dev.json
    --eval-report results/candidates/average-479000-481000/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 1.898612380027771
  int8:
    method: percentile
    activations: uint8
    flow_tail: float
    flow_range_px: none (float tail)
    flow_clip_px: null
    calib_frames: 64
    eval_pairs: 8
    parallax_pairs: 48
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    video_pairs: 22
    tie_break: video_int8_vs_fp32_px
    scores:
      minmax:
        epe_fp32: 2.589891906827688
        epe_int8: 2.5972337387502193
        int8_vs_fp32_px: 0.13390006963163614
        video_int8_vs_fp32_px: 0.1308677401393652
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6477498194823662
        worst_ratio: 1.0086721919629034
      percentile:
        epe_fp32: 2.589891906827688
        epe_int8: 2.5889309123158455
        int8_vs_fp32_px: 0.1155539178289473
        video_int8_vs_fp32_px: 0.11391733358190818
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6444272960846623
        worst_ratio: 1.0034983781576166
      percentile-99.99:
        epe_fp32: 2.589891906827688
        epe_int8: 2.59059090167284
        int8_vs_fp32_px: 0.15954875946044922
        video_int8_vs_fp32_px: 0.10183862469751727
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6802105596289039
        worst_ratio: 1.0592198647395807
      entropy:
        epe_fp32: 2.589891906827688
        epe_int8: 2.5972337387502193
        int8_vs_fp32_px: 0.13390006963163614
        video_int8_vs_fp32_px: 0.1308677401393652
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6477498194823662
        worst_ratio: 1.0086721919629034
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.095046520233154
    channels: 32
    fp32_max_abs_change_px: 9.769845008850098
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 6.866455078125e-05
    calibration: minmax
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.589891906827688
        epe_int8: 2.633956268429756
        int8_vs_fp32_px: 0.2407529205083847
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6953873708844185
        video_int8_vs_fp32_px: 0.20427249372005463
        worst_ratio: 1.0828531055613853
      minmax:
        epe_fp32: 2.589891906827688
        epe_int8: 2.641882173717022
        int8_vs_fp32_px: 0.2560037672519684
        parallax_epe_fp32: 0.6421807051325837
        parallax_epe_int8: 0.6991518077751001
        video_int8_vs_fp32_px: 0.20090247690677643
        worst_ratio: 1.0887150644470924
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.861820936203003
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.1650390625
    epe_fp32: 2.8185110092163086
    int8_vs_fp32_px: 0.27016380429267883
    flow_clip_px: 38.94861739873886
    size_bytes: 5224720
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s44/cand/out --report runs/s44/cand/out/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s44/cand/out --report runs/s44/cand/out/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 2.978060351477729
          fp32-2x2+0: 3.4549064901140003
          fp32-2x2+16: 3.2224222156736584
          fp32-2x2+32: 3.1712907950083413
          fp32-2x2+64: 3.023350967301263
          fp32-2x2+0+coarse: 3.0409278207355075
          fp32-2x2+0+refine: 3.2274934318330555
          fp32-2x2+0+align: 2.868350929684109
          int8-full: 2.9926946428087025
          int8-2x2+0: 3.452423175175985
          int8-2x2+16: 3.235009643766615
          int8-2x2+32: 3.1908284293280706
          int8-2x2+64: 3.032251477241516
          int8-2x2+0+coarse: 3.051095618142022
          int8-2x2+0+refine: 3.2162063784069486
          int8-2x2+0+align: 2.886605554156833
          int8-2x2+0+coarse+refine: 2.8004072507222495
          int8-2x2@480x352: 3.501427994834052
          int8-2x2+coarse@480x352: 3.0257004366980658
          int8-2x2+refine@480x352: 3.2412732707129583
          int8-2x2+coarse+refine@480x352: 2.7423444853888617
          int8-2x2+align@480x352: 2.974975479973687
          tflite-2x2@480x352: 3.563800745540195
          tflite-2x2+coarse@480x352: 3.0686285495758057
          tflite-2x2+refine@480x352: 3.2828033102883234
          tflite-2x2+coarse+refine@480x352: 2.8021429909600153
          tflite-2x2+align@480x352: 3.0185466872321234
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 14.305819571046248
          fp32-2x2+0: 14.59942094228909
          fp32-2x2+16: 12.177119976849449
          fp32-2x2+32: 10.594403617700314
          fp32-2x2+64: 8.325656453693822
          fp32-2x2+0+coarse: 11.006147278092635
          fp32-2x2+0+refine: 7.697613657430718
          fp32-2x2+0+align: 15.624529799048101
          int8-full: 14.820150922938963
          int8-2x2+0: 20.03324026511038
          int8-2x2+16: 17.24549910160837
          int8-2x2+32: 15.029370345586893
          int8-2x2+64: 11.708591759972848
          int8-2x2+0+coarse: 14.774204624037543
          int8-2x2+0+refine: 9.504559592309395
          int8-2x2+0+align: 19.42207534467581
          int8-2x2+0+coarse+refine: 8.063494745761286
          int8-2x2@480x352: 22.16721610882824
          int8-2x2+coarse@480x352: 16.504305046067874
          int8-2x2+refine@480x352: 10.890257653779317
          int8-2x2+coarse+refine@480x352: 9.30808947745295
          int8-2x2+align@480x352: 22.387618019845913
          tflite-2x2@480x352: 37.666966520087634
          tflite-2x2+coarse@480x352: 36.02980962367178
          tflite-2x2+refine@480x352: 26.485762629536676
          tflite-2x2+coarse+refine@480x352: 21.631296903881704
          tflite-2x2+align@480x352: 49.69649577025585
          dis-fast: 139.7737668465624
          dis-medium: 63.63965451430898
        int8_vs_fp32_rel:
          full: 0.004914034506960879
          2x2+0: -0.000718779204334852
          2x2+16: 0.0039062007553610097
          2x2+32: 0.006160782969030103
          2x2+64: 0.002943922169974906
          2x2+0+coarse: 0.003343649703614259
          2x2+0+refine: -0.003497157674987563
          2x2+0+align: 0.006364153104074454
        ratio_to_dis_medium:
          fp32-full: 0.805147964380318
          fp32-2x2+0: 0.9340680172110473
          fp32-2x2+16: 0.8712136025168673
          fp32-2x2+32: 0.8573897190471701
          fp32-2x2+64: 0.8173927287007439
          fp32-2x2+0+coarse: 0.8221448042440656
          fp32-2x2+0+refine: 0.8725846557816693
          fp32-2x2+0+align: 0.7754869410277713
          int8-full: 0.8091044892604923
          int8-2x2+0: 0.9333966285448417
          int8-2x2+16: 0.8746167377490994
          int8-2x2+32: 0.8626719110260974
          int8-2x2+64: 0.8197990692763423
          int8-2x2+0+coarse: 0.8248937684751042
          int8-2x2+0+refine: 0.8695330896556261
          int8-2x2+0+align: 0.7804222586506824
          int8-2x2+0+coarse+refine: 0.7571176978452057
          int8-2x2@480x352: 0.9466455644748806
          int8-2x2+coarse@480x352: 0.818027930905854
          int8-2x2+refine@480x352: 0.87631017102119
          int8-2x2+coarse+refine@480x352: 0.7414198570370863
          int8-2x2+align@480x352: 0.8043139389682334
          tflite-2x2@480x352: 0.9635086523028129
          tflite-2x2+coarse@480x352: 0.8296339692727562
          tflite-2x2+refine@480x352: 0.887538226492983
          tflite-2x2+coarse+refine@480x352: 0.7575869723239571
          tflite-2x2+align@480x352: 0.8160938442385599
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.0984249413013458
          fp32-2x2+0: 1.120800405740738
          fp32-2x2+16: 1.0918894857168198
          fp32-2x2+32: 1.0909344404935837
          fp32-2x2+64: 1.0966175943613052
          fp32-2x2+0+coarse: 1.0534430742263794
          fp32-2x2+0+refine: 1.0214954763650894
          fp32-2x2+0+align: 1.0096973180770874
          int8-full: 1.1212682574987411
          int8-2x2+0: 1.1407225131988525
          int8-2x2+16: 1.1132215932011604
          int8-2x2+32: 1.113721989095211
          int8-2x2+64: 1.1184841021895409
          int8-2x2+0+coarse: 1.0778132379055023
          int8-2x2+0+refine: 1.0368492901325226
          int8-2x2+0+align: 1.0238549709320068
          int8-2x2+0+coarse+refine: 0.9985837936401367
          int8-2x2@480x352: 1.2238164395093918
          int8-2x2+coarse@480x352: 1.19915272295475
          int8-2x2+refine@480x352: 1.1491040736436844
          int8-2x2+coarse+refine@480x352: 1.1453363746404648
          int8-2x2+align@480x352: 1.1391815096139908
          tflite-2x2@480x352: 1.2673438787460327
          tflite-2x2+coarse@480x352: 1.2459794878959656
          tflite-2x2+refine@480x352: 1.1896533817052841
          tflite-2x2+coarse+refine@480x352: 1.1889876872301102
          tflite-2x2+align@480x352: 1.1896091103553772
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 7.860393917473701
          fp32-2x2+0: 7.365629949938683
          fp32-2x2+16: 6.635929835984784
          fp32-2x2+32: 5.817523959879577
          fp32-2x2+64: 4.450725080176877
          fp32-2x2+0+coarse: 5.6755850269659724
          fp32-2x2+0+refine: 3.603449327284359
          fp32-2x2+0+align: 7.216760130064382
          int8-full: 8.507560859644844
          int8-2x2+0: 9.949983324430082
          int8-2x2+16: 8.658465738779984
          int8-2x2+32: 7.292794390957801
          int8-2x2+64: 6.083801660594347
          int8-2x2+0+coarse: 7.351126637436423
          int8-2x2+0+refine: 4.742255047443718
          int8-2x2+0+align: 9.659727361568988
          int8-2x2+0+coarse+refine: 4.089706221385832
          int8-2x2@480x352: 17.42309422252296
          int8-2x2+coarse@480x352: 11.940771540046425
          int8-2x2+refine@480x352: 8.619869522954115
          int8-2x2+coarse+refine@480x352: 7.164751844016702
          int8-2x2+align@480x352: 16.554019255396483
          tflite-2x2@480x352: 41.721597496487895
          tflite-2x2+coarse@480x352: 29.020325749448684
          tflite-2x2+refine@480x352: 22.455192094781697
          tflite-2x2+coarse+refine@480x352: 17.584836405487493
          tflite-2x2+align@480x352: 38.05162549625032
          dis-fast: 76.06227865890914
          dis-medium: 33.23572471911323
        int8_vs_fp32_rel:
          full: 0.020796428903309478
          2x2+0: 0.017774893153208744
          2x2+16: 0.01953687416482104
          2x2+32: 0.020888100838871056
          2x2+64: 0.01993995713790382
          2x2+0+coarse: 0.02313382115784446
          2x2+0+refine: 0.015030721253968244
          2x2+0+align: 0.014021680162409364
        ratio_to_dis_medium:
          fp32-full: 1.1516934678218456
          fp32-2x2+0: 1.175154038740599
          fp32-2x2+16: 1.1448410728853093
          fp32-2x2+32: 1.1438397123883668
          fp32-2x2+64: 1.1497984729189927
          fp32-2x2+0+coarse: 1.104530188354344
          fp32-2x2+0+refine: 1.0710332798392699
          fp32-2x2+0+align: 1.058662965472116
          int8-full: 1.1756445791438086
          int8-2x2+0: 1.196042276217775
          int8-2x2+16: 1.1672076888649883
          int8-2x2+32: 1.1677323516442404
          int8-2x2+64: 1.1727254051862246
          int8-2x2+0+coarse: 1.1300821921951736
          int8-2x2+0+refine: 1.0871316825222572
          int8-2x2+0+align: 1.073507198973754
          int8-2x2+0+coarse+refine: 1.0470104865295398
          int8-2x2@480x352: 1.2831658734242803
          int8-2x2+coarse@480x352: 1.257306080751931
          int8-2x2+refine@480x352: 1.2048303035572039
          int8-2x2+coarse+refine@480x352: 1.2008798885879424
          int8-2x2+align@480x352: 1.1944265410902817
          tflite-2x2@480x352: 1.328804192033889
          tflite-2x2+coarse@480x352: 1.3064037270946423
          tflite-2x2+refine@480x352: 1.247346065411548
          tflite-2x2+coarse+refine@480x352: 1.246648087834933
          tflite-2x2+align@480x352: 1.2472996471060434
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.5043447613716125
          fp32-2x2+0: 0.4706264138221741
          fp32-2x2+16: 0.5107858180999756
          fp32-2x2+32: 0.5228093862533569
          fp32-2x2+64: 0.5078367590904236
          fp32-2x2+0+coarse: 0.4706264138221741
          fp32-2x2+0+refine: 0.471048504114151
          fp32-2x2+0+align: 0.4706264138221741
          int8-full: 0.5678988695144653
          int8-2x2+0: 0.49555814266204834
          int8-2x2+16: 0.5514807105064392
          int8-2x2+32: 0.5742175579071045
          int8-2x2+64: 0.5581173300743103
          int8-2x2+0+coarse: 0.49555814266204834
          int8-2x2+0+refine: 0.4958794414997101
          int8-2x2+0+align: 0.49555814266204834
          int8-2x2+0+coarse+refine: 0.4958794414997101
          int8-2x2@480x352: 0.5177448391914368
          int8-2x2+coarse@480x352: 0.5177448391914368
          int8-2x2+refine@480x352: 0.5109575390815735
          int8-2x2+coarse+refine@480x352: 0.5109575390815735
          int8-2x2+align@480x352: 0.5177448391914368
          tflite-2x2@480x352: 0.5029973983764648
          tflite-2x2+coarse@480x352: 0.5029973983764648
          tflite-2x2+refine@480x352: 0.4956507384777069
          tflite-2x2+coarse+refine@480x352: 0.4956507384777069
          tflite-2x2+align@480x352: 0.5029973983764648
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 21.210892973204803
          fp32-2x2+0: 18.192152978201992
          fp32-2x2+16: 15.171313945497882
          fp32-2x2+32: 12.711967287528282
          fp32-2x2+64: 9.54061554539955
          fp32-2x2+0+coarse: 14.5266086219567
          fp32-2x2+0+refine: 9.489937226665415
          fp32-2x2+0+align: 18.804317681533004
          int8-full: 20.271333009114365
          int8-2x2+0: 27.19568215251536
          int8-2x2+16: 22.177998799677997
          int8-2x2+32: 18.245562870190604
          int8-2x2+64: 13.431141232182664
          int8-2x2+0+coarse: 19.77528473888203
          int8-2x2+0+refine: 12.764317259198032
          int8-2x2+0+align: 25.82443541835536
          int8-2x2+0+coarse+refine: 10.812354581180587
          int8-2x2@480x352: 13.158320824182116
          int8-2x2+coarse@480x352: 10.059220643782835
          int8-2x2+refine@480x352: 6.448763673018575
          int8-2x2+coarse+refine@480x352: 5.4268990939744555
          int8-2x2+align@480x352: 13.134770110139081
          tflite-2x2@480x352: 30.681117431659548
          tflite-2x2+coarse@480x352: 25.72884942003248
          tflite-2x2+refine@480x352: 16.685678049420794
          tflite-2x2+coarse+refine@480x352: 13.98325195163117
          tflite-2x2+align@480x352: 34.076648400437406
          dis-fast: 318.46190559348986
          dis-medium: 124.6418726894736
        int8_vs_fp32_rel:
          full: 0.1260132215312626
          2x2+0: 0.05297562590546545
          2x2+16: 0.07967114779701745
          2x2+32: 0.09833062107426437
          2x2+64: 0.0990093176278599
          2x2+0+coarse: 0.05297562590546545
          2x2+0+refine: 0.05271418371714371
          2x2+0+align: 0.05297562590546545
        ratio_to_dis_medium:
          fp32-full: 0.8946904571226403
          fp32-2x2+0: 0.8348752551160131
          fp32-2x2+16: 0.9061166727394728
          fp32-2x2+32: 0.9274460737986576
          fp32-2x2+64: 0.900885142335227
          fp32-2x2+0+coarse: 0.8348752551160131
          fp32-2x2+0+refine: 0.8356240289413799
          fp32-2x2+0+align: 0.8348752551160131
          int8-full: 1.007433283897942
          int8-2x2+0: 0.8791032943087691
          int8-2x2+16: 0.978308028094641
          int8-2x2+32: 1.0186424222481676
          int8-2x2+64: 0.9900811655389152
          int8-2x2+0+coarse: 0.8791032943087691
          int8-2x2+0+refine: 0.8796732675214556
          int8-2x2+0+align: 0.8791032943087691
          int8-2x2+0+coarse+refine: 0.8796732675214556
          int8-2x2@480x352: 0.918461739523775
          int8-2x2+coarse@480x352: 0.918461739523775
          int8-2x2+refine@480x352: 0.9064212999216915
          int8-2x2+coarse+refine@480x352: 0.9064212999216915
          int8-2x2+align@480x352: 0.918461739523775
          tflite-2x2@480x352: 0.8923002809844756
          tflite-2x2+coarse@480x352: 0.8923002809844756
          tflite-2x2+refine@480x352: 0.8792675561371539
          tflite-2x2+coarse+refine@480x352: 0.8792675561371539
          tflite-2x2+align@480x352: 0.8923002809844756
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.5856507619222007
          fp32-2x2+0: 3.7913906574249268
          fp32-2x2+16: 3.7321435610453286
          fp32-2x2+32: 3.70468799273173
          fp32-2x2+64: 3.6498523553212485
          fp32-2x2+0+coarse: 3.7185355027516684
          fp32-2x2+0+refine: 2.6737865606943765
          fp32-2x2+0+align: 2.5928155183792114
          int8-full: 3.7069733142852783
          int8-2x2+0: 3.913954416910807
          int8-2x2+16: 3.8428770701090493
          int8-2x2+32: 3.8334786891937256
          int8-2x2+64: 3.734345038731893
          int8-2x2+0+coarse: 3.7114803791046143
          int8-2x2+0+refine: 2.684967597325643
          int8-2x2+0+align: 2.634789228439331
          int8-2x2+0+coarse+refine: 2.6434914271036782
          int8-2x2@480x352: 3.6592578887939453
          int8-2x2+coarse@480x352: 3.711730718612671
          int8-2x2+refine@480x352: 2.7455546855926514
          int8-2x2+coarse+refine@480x352: 2.5491575797398887
          int8-2x2+align@480x352: 2.7071231603622437
          tflite-2x2@480x352: 3.6691441535949707
          tflite-2x2+coarse@480x352: 3.7225210666656494
          tflite-2x2+refine@480x352: 2.807160178820292
          tflite-2x2+coarse+refine@480x352: 2.5919755697250366
          tflite-2x2+align@480x352: 2.7744284868240356
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 13.873736777140055
          fp32-2x2+0: 15.039541662345924
          fp32-2x2+16: 13.439280919024633
          fp32-2x2+32: 11.892622981651394
          fp32-2x2+64: 9.11810555373405
          fp32-2x2+0+coarse: 11.374079362778598
          fp32-2x2+0+refine: 7.393700527242478
          fp32-2x2+0+align: 14.50889887354025
          int8-full: 14.229238505602464
          int8-2x2+0: 15.696543865850504
          int8-2x2+16: 14.28444983973264
          int8-2x2+32: 13.478004254095378
          int8-2x2+64: 10.563190181471812
          int8-2x2+0+coarse: 12.459775018130218
          int8-2x2+0+refine: 7.94944586997104
          int8-2x2+0+align: 15.878515888276043
          int8-2x2+0+coarse+refine: 6.34747661146945
          int8-2x2@480x352: 18.599861337952273
          int8-2x2+coarse@480x352: 13.74754358301916
          int8-2x2+refine@480x352: 9.759662265836203
          int8-2x2+coarse+refine@480x352: 7.809130096034715
          int8-2x2+align@480x352: 18.27699535797362
          tflite-2x2@480x352: 32.20157844641611
          tflite-2x2+coarse@480x352: 32.002423991581445
          tflite-2x2+refine@480x352: 25.603254931512318
          tflite-2x2+coarse+refine@480x352: 19.81859367364486
          tflite-2x2+align@480x352: 46.31331929734221
          dis-fast: 106.48398746777227
          dis-medium: 54.99918179437081
        int8_vs_fp32_rel:
          full: 0.03383557418682875
          2x2+0: 0.032326861186371236
          2x2+16: 0.029670216928286
          2x2+32: 0.034764249166102934
          2x2+64: 0.023149616802296033
          2x2+0+coarse: -0.0018972855420725401
          2x2+0+refine: 0.0041817237006243615
          2x2+0+align: 0.01618846761853605
        ratio_to_dis_medium:
          fp32-full: 1.0469600309758464
          fp32-2x2+0: 1.1070332120162187
          fp32-2x2+16: 1.089733885902384
          fp32-2x2+32: 1.0817172427431223
          fp32-2x2+64: 1.0657060011432624
          fp32-2x2+0+coarse: 1.0857605226055596
          fp32-2x2+0+refine: 0.7807083975202058
          fp32-2x2+0+align: 0.7570659820706359
          int8-full: 1.0823845247745743
          int8-2x2+0: 1.14282012098977
          int8-2x2+16: 1.1220665266912115
          int8-2x2+32: 1.119322330497114
          int8-2x2+64: 1.0903766866936362
          int8-2x2+0+coarse: 1.083700524863867
          int8-2x2+0+refine: 0.7839731043293925
          int8-2x2+0+align: 0.7693217202064816
          int8-2x2+0+coarse+refine: 0.7718626408895374
          int8-2x2@480x352: 1.0684522857843912
          int8-2x2+coarse@480x352: 1.0837736205099608
          int8-2x2+refine@480x352: 0.8016636893920489
          int8-2x2+coarse+refine@480x352: 0.744318472671348
          int8-2x2+align@480x352: 0.7904422198409801
          tflite-2x2@480x352: 1.0713389372709874
          tflite-2x2+coarse@480x352: 1.086924251701307
          tflite-2x2+refine@480x352: 0.8196516345045051
          tflite-2x2+coarse+refine@480x352: 0.7568207287742659
          tflite-2x2+align@480x352: 0.8100944367901572
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
