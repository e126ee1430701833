# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-24'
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
    scale_max: 7.187719345092773
    channels: 32
    fp32_max_abs_change_px: 12.060409545898438
    why: 'before both int8 exports, enc1''s output channels are scaled to a common range on the calibration frames
      and enc2''s input channels inversely (the same fp32 function, ReLU is positively homogeneous): int8 then keeps
      the small channels'' resolution (efn_pilot/model/equalize.py)'
  tflite: 'TFLiteConverter full-integer (TFLITE_BUILTINS_INT8) from a Keras NHWC rebuild of the same weights, representative
    dataset from the same calibration frames; activation ranges: percentile-99.9999: the trunk and decoder tensors''
    ranges cut to that percentile of their values on the calibration frames, the flow tensors and the input at min/max;
    chosen over minmax by held-out EPE as the ONNX method is (scores under measured.tflite.calibration_scores).
    Why: min/max left the decoder''s ranges 2-2.5x wider than their 99.9999th percentiles, and low-contrast real
    frames with small motion (dev Middlebury) lost most in int8 there'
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
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: models/shipped-fp16.pt
  step: 423000
  samples: 3384000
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
  - step: 421000
    samples: 3368000
  - step: 421500
    samples: 3372000
  - step: 422000
    samples: 3376000
  - step: 422500
    samples: 3380000
  - step: 423000
    samples: 3384000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/candidates/average-421000-423000/flow-dev.json --eval-report
    results/candidates/average-421000-423000/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 2.9363441467285156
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
        epe_fp32: 2.6482806503772736
        epe_int8: 2.66537094861269
        int8_vs_fp32_px: 0.15219366177916527
        video_int8_vs_fp32_px: 0.12685426206073977
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.6610528891906142
        worst_ratio: 1.0107234323025867
      percentile:
        epe_fp32: 2.6482806503772736
        epe_int8: 2.64648574963212
        int8_vs_fp32_px: 0.111504009924829
        video_int8_vs_fp32_px: 0.11270600159398535
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.6597804445773363
        worst_ratio: 1.0087779153734922
      percentile-99.99:
        epe_fp32: 2.6482806503772736
        epe_int8: 2.6580463349819183
        int8_vs_fp32_px: 0.15802779188379645
        video_int8_vs_fp32_px: 0.10113073656843467
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.6947939970220128
        worst_ratio: 1.0623122368818967
      entropy:
        epe_fp32: 2.6482806503772736
        epe_int8: 2.66537094861269
        int8_vs_fp32_px: 0.15219366177916527
        video_int8_vs_fp32_px: 0.12685426206073977
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.6610528891906142
        worst_ratio: 1.0107234323025867
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.187719345092773
    channels: 32
    fp32_max_abs_change_px: 12.060409545898438
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 5.245208740234375e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.6482806503772736
        epe_int8: 2.6860581785440445
        int8_vs_fp32_px: 0.24761974811553955
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.7151838367184004
        video_int8_vs_fp32_px: 0.19613972306251526
        worst_ratio: 1.0934874863952377
      minmax:
        epe_fp32: 2.6482806503772736
        epe_int8: 2.7129016071558
        int8_vs_fp32_px: 0.2766193151473999
        parallax_epe_fp32: 0.6540393425772587
        parallax_epe_int8: 0.7212643337746462
        video_int8_vs_fp32_px: 0.2134581059217453
        worst_ratio: 1.1027843232373233
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.9256913661956787
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.17072677612304688
    epe_fp32: 2.892639636993408
    int8_vs_fp32_px: 0.2543039321899414
    flow_clip_px: 39.949315935373306
    size_bytes: 5224760
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s40/cand/out --report runs/s40/cand/out/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s40/cand/out --report runs/s40/cand/out/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 2.9927136633131237
          fp32-2x2+0: 3.4214191834131875
          fp32-2x2+16: 3.2251542011896768
          fp32-2x2+32: 3.216723534795973
          fp32-2x2+64: 3.024980068206787
          fp32-2x2+0+coarse: 3.1421688530180187
          fp32-2x2+0+refine: 3.156512353155348
          fp32-2x2+0+align: 2.9779961109161377
          int8-full: 2.996598150995043
          int8-2x2+0: 3.404450429810418
          int8-2x2+16: 3.2215342786577015
          int8-2x2+32: 3.2067561546961465
          int8-2x2+64: 3.0209134022394815
          int8-2x2+0+coarse: 3.1236295302708945
          int8-2x2+0+refine: 3.139696823226081
          int8-2x2+0+align: 2.981481591860453
          int8-2x2+0+coarse+refine: 2.8206731743282742
          int8-2x2@480x352: 3.5363118251164756
          int8-2x2+coarse@480x352: 3.2337808741463556
          int8-2x2+refine@480x352: 3.305066373613146
          int8-2x2+coarse+refine@480x352: 2.914100249608358
          int8-2x2+align@480x352: 3.1185171206792197
          tflite-2x2@480x352: 3.58775077925788
          tflite-2x2+coarse@480x352: 3.3031035794152155
          tflite-2x2+refine@480x352: 3.332149346669515
          tflite-2x2+coarse+refine@480x352: 2.971374419000414
          tflite-2x2+align@480x352: 3.1449133157730103
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 8.511779963011033
          fp32-2x2+0: 8.33010619622695
          fp32-2x2+16: 7.28590680401209
          fp32-2x2+32: 6.368790900170416
          fp32-2x2+64: 4.867593619429753
          fp32-2x2+0+coarse: 6.511551039726989
          fp32-2x2+0+refine: 4.004800497397268
          fp32-2x2+0+align: 8.169341480799135
          int8-full: 8.30409728255735
          int8-2x2+0: 10.258969620845642
          int8-2x2+16: 8.659326408392628
          int8-2x2+32: 7.697926744567686
          int8-2x2+64: 6.09582808364302
          int8-2x2+0+coarse: 7.730860429442017
          int8-2x2+0+refine: 4.932392352932904
          int8-2x2+0+align: 10.271994223699366
          int8-2x2+0+coarse+refine: 4.217090069003875
          int8-2x2@480x352: 11.046683376011421
          int8-2x2+coarse@480x352: 8.455442734880307
          int8-2x2+refine@480x352: 5.595133241703896
          int8-2x2+coarse+refine@480x352: 4.655894965341962
          int8-2x2+align@480x352: 11.199445994755967
          tflite-2x2@480x352: 23.575863859378522
          tflite-2x2+coarse@480x352: 21.105863826029875
          tflite-2x2+refine@480x352: 15.834634088517928
          tflite-2x2+coarse+refine@480x352: 12.15971301523568
          tflite-2x2+align@480x352: 29.995689319452282
          dis-fast: 77.21203471532291
          dis-medium: 36.37315819467846
        int8_vs_fp32_rel:
          full: 0.001297981737958417
          2x2+0: -0.00495956580971802
          2x2+16: -0.0011224029321264695
          2x2+32: -0.0030986126075203853
          2x2+64: -0.0013443612439127163
          2x2+0+coarse: -0.005900167563979703
          2x2+0+refine: -0.0053272498403047945
          2x2+0+align: 0.0011704115165023458
        ratio_to_dis_medium:
          fp32-full: 0.8091096316413069
          fp32-2x2+0: 0.9250143938318702
          fp32-2x2+16: 0.871952221724449
          fp32-2x2+32: 0.869672907981901
          fp32-2x2+64: 0.8178331721851085
          fp32-2x2+0+coarse: 0.8495163150375182
          fp32-2x2+0+refine: 0.853394221652785
          fp32-2x2+0+align: 0.8051305963114104
          int8-full: 0.8101598411671835
          int8-2x2+0: 0.9204267240707247
          int8-2x2+16: 0.8709735399941112
          int8-2x2+32: 0.8669781285448094
          int8-2x2+64: 0.8167337089644366
          int8-2x2+0+coarse: 0.8445040264304623
          int8-2x2+0+refine: 0.8488479774217682
          int8-2x2+0+align: 0.8060729304336216
          int8-2x2+0+coarse+refine: 0.7625967900098696
          int8-2x2@480x352: 0.9560767517668859
          int8-2x2+coarse@480x352: 0.8742845277729138
          int8-2x2+refine@480x352: 0.8935572650621498
          int8-2x2+coarse+refine@480x352: 0.7878557205222886
          int8-2x2+align@480x352: 0.8431218361152886
          tflite-2x2@480x352: 0.9699837799425418
          tflite-2x2+coarse@480x352: 0.8930266043076835
          tflite-2x2+refine@480x352: 0.9008794137267605
          tflite-2x2+coarse+refine@480x352: 0.8033403566461688
          tflite-2x2+align@480x352: 0.8502583075896176
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.1412034779787064
          fp32-2x2+0: 1.167182520031929
          fp32-2x2+16: 1.1412230283021927
          fp32-2x2+32: 1.136918529868126
          fp32-2x2+64: 1.1411059647798538
          fp32-2x2+0+coarse: 1.0939579457044601
          fp32-2x2+0+refine: 1.0721976310014725
          fp32-2x2+0+align: 1.0417021065950394
          int8-full: 1.1532068103551865
          int8-2x2+0: 1.179157704114914
          int8-2x2+16: 1.1509787887334824
          int8-2x2+32: 1.1501190885901451
          int8-2x2+64: 1.1528713628649712
          int8-2x2+0+coarse: 1.1077971458435059
          int8-2x2+0+refine: 1.0669208019971848
          int8-2x2+0+align: 1.0479673445224762
          int8-2x2+0+coarse+refine: 1.0175159722566605
          int8-2x2@480x352: 1.296067163348198
          int8-2x2+coarse@480x352: 1.27040196955204
          int8-2x2+refine@480x352: 1.2162986248731613
          int8-2x2+coarse+refine@480x352: 1.2145464569330215
          int8-2x2+align@480x352: 1.225572869181633
          tflite-2x2@480x352: 1.3376419693231583
          tflite-2x2+coarse@480x352: 1.298797383904457
          tflite-2x2+refine@480x352: 1.2566001117229462
          tflite-2x2+coarse+refine@480x352: 1.253273844718933
          tflite-2x2+align@480x352: 1.255093201994896
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 5.751397568382659
          fp32-2x2+0: 5.2879285419737165
          fp32-2x2+16: 4.996383274278405
          fp32-2x2+32: 4.5445097367053435
          fp32-2x2+64: 3.5756421815976953
          fp32-2x2+0+coarse: 4.139146362070518
          fp32-2x2+0+refine: 2.6138859916063306
          fp32-2x2+0+align: 5.546704078962589
          int8-full: 6.002658721604942
          int8-2x2+0: 6.965624550552323
          int8-2x2+16: 6.222686189853138
          int8-2x2+32: 5.433124863387238
          int8-2x2+64: 4.377556054298213
          int8-2x2+0+coarse: 5.4887689468467675
          int8-2x2+0+refine: 3.389812398830083
          int8-2x2+0+align: 6.9265758389090415
          int8-2x2+0+coarse+refine: 2.956999348004256
          int8-2x2@480x352: 11.668965248606126
          int8-2x2+coarse@480x352: 8.849593762398056
          int8-2x2+refine@480x352: 6.211024337451256
          int8-2x2+coarse+refine@480x352: 5.156594714125527
          int8-2x2+align@480x352: 12.052290368254468
          tflite-2x2@480x352: 28.22135316760027
          tflite-2x2+coarse@480x352: 22.09817619697121
          tflite-2x2+refine@480x352: 16.008806252209297
          tflite-2x2+coarse+refine@480x352: 12.983094158012298
          tflite-2x2+align@480x352: 32.60341008992202
          dis-fast: 57.51592846179336
          dis-medium: 24.815377007266147
        int8_vs_fp32_rel:
          full: 0.01051813511621989
          2x2+0: 0.01025990697895076
          2x2+16: 0.008548513471379386
          2x2+32: 0.011610822038013896
          2x2+64: 0.010310521939465246
          2x2+0+coarse: 0.012650577833806844
          2x2+0+refine: -0.004921507800160839
          2x2+0+align: 0.006014423785621116
        ratio_to_dis_medium:
          fp32-full: 1.1965465655637122
          fp32-2x2+0: 1.22378547093445
          fp32-2x2+16: 1.1965670639874153
          fp32-2x2+32: 1.1920538172990338
          fp32-2x2+64: 1.1964443234259727
          fp32-2x2+0+coarse: 1.1470098436102292
          fp32-2x2+0+refine: 1.1241942543433945
          fp32-2x2+0+align: 1.0922198381260415
          int8-full: 1.2091320040131601
          int8-2x2+0: 1.2363413960284289
          int8-2x2+16: 1.2067959336533207
          int8-2x2+32: 1.205894542031428
          int8-2x2+64: 1.208780288872005
          int8-2x2+0+coarse: 1.1615201809129632
          int8-2x2+0+refine: 1.1186615235517474
          int8-2x2+0+align: 1.098788911099594
          int8-2x2+0+coarse+refine: 1.0668607881973575
          int8-2x2@480x352: 1.3589204230177832
          int8-2x2+coarse@480x352: 1.332010586092196
          int8-2x2+refine@480x352: 1.2752834795680517
          int8-2x2+coarse+refine@480x352: 1.2734463395912454
          int8-2x2+align@480x352: 1.2850074818074733
          tflite-2x2@480x352: 1.4025114146886346
          tflite-2x2+coarse@480x352: 1.3617830466364997
          tflite-2x2+refine@480x352: 1.3175394020286393
          tflite-2x2+coarse+refine@480x352: 1.3140518264677505
          tflite-2x2+align@480x352: 1.3159594141522384
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.6369020938873291
          fp32-2x2+0: 0.5338611006736755
          fp32-2x2+16: 0.5886072516441345
          fp32-2x2+32: 0.6427757143974304
          fp32-2x2+64: 0.6345884799957275
          fp32-2x2+0+coarse: 0.5338611006736755
          fp32-2x2+0+refine: 0.5346602201461792
          fp32-2x2+0+align: 0.5338611006736755
          int8-full: 0.6947910785675049
          int8-2x2+0: 0.549208402633667
          int8-2x2+16: 0.6079691648483276
          int8-2x2+32: 0.6968595385551453
          int8-2x2+64: 0.687647819519043
          int8-2x2+0+coarse: 0.549208402633667
          int8-2x2+0+refine: 0.549676239490509
          int8-2x2+0+align: 0.549208402633667
          int8-2x2+0+coarse+refine: 0.549676239490509
          int8-2x2@480x352: 0.5077417492866516
          int8-2x2+coarse@480x352: 0.5077417492866516
          int8-2x2+refine@480x352: 0.49874427914619446
          int8-2x2+coarse+refine@480x352: 0.49874427914619446
          int8-2x2+align@480x352: 0.5077417492866516
          tflite-2x2@480x352: 0.5432595610618591
          tflite-2x2+coarse@480x352: 0.5432595610618591
          tflite-2x2+refine@480x352: 0.5379597544670105
          tflite-2x2+coarse+refine@480x352: 0.5379597544670105
          tflite-2x2+align@480x352: 0.5432595610618591
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 22.813547862759528
          fp32-2x2+0: 22.902850140584007
          fp32-2x2+16: 18.23075915176782
          fp32-2x2+32: 14.353591187994079
          fp32-2x2+64: 9.400804827346917
          fp32-2x2+0+coarse: 17.143557579697184
          fp32-2x2+0+refine: 11.056565999878718
          fp32-2x2+0+align: 22.63103732790378
          int8-full: 22.78097992292671
          int8-2x2+0: 33.72178127724416
          int8-2x2+16: 27.42013392417188
          int8-2x2+32: 19.581611073002332
          int8-2x2+64: 14.773771744881127
          int8-2x2+0+coarse: 18.709699424168054
          int8-2x2+0+refine: 12.674718458890304
          int8-2x2+0+align: 27.3783684494327
          int8-2x2+0+coarse+refine: 9.923476795650869
          int8-2x2@480x352: 10.672802247307606
          int8-2x2+coarse@480x352: 9.289077887247464
          int8-2x2+refine@480x352: 6.021387921761125
          int8-2x2+coarse+refine@480x352: 5.34576550259951
          int8-2x2+align@480x352: 15.357708678926342
          tflite-2x2@480x352: 32.28885349967863
          tflite-2x2+coarse@480x352: 26.130685883722837
          tflite-2x2+refine@480x352: 15.672003767262078
          tflite-2x2+coarse+refine@480x352: 16.309654845999596
          tflite-2x2+align@480x352: 42.27392990731998
          dis-fast: 211.72723263923848
          dis-medium: 107.35835220128364
        int8_vs_fp32_rel:
          full: 0.0908914968811778
          2x2+0: 0.02874774344979397
          2x2+16: 0.032894452370592124
          2x2+32: 0.08414105098605924
          2x2+64: 0.08361220097104924
          2x2+0+coarse: 0.02874774344979397
          2x2+0+refine: 0.028085162835238365
          2x2+0+align: 0.02874774344979397
        ratio_to_dis_medium:
          fp32-full: 1.1298426575755736
          fp32-2x2+0: 0.9470514393819399
          fp32-2x2+16: 1.044169249635896
          fp32-2x2+32: 1.1402622606360988
          fp32-2x2+64: 1.1257383852031337
          fp32-2x2+0+coarse: 0.9470514393819399
          fp32-2x2+0+refine: 0.9484690501532018
          fp32-2x2+0+align: 0.9470514393819399
          int8-full: 1.2325357479628256
          int8-2x2+0: 0.97427703119505
          int8-2x2+16: 1.0785166252848808
          int8-2x2+32: 1.23620512564576
          int8-2x2+64: 1.2198638493075626
          int8-2x2+0+coarse: 0.97427703119505
          int8-2x2+0+refine: 0.9751069578709383
          int8-2x2+0+align: 0.97427703119505
          int8-2x2+0+coarse+refine: 0.9751069578709383
          int8-2x2@480x352: 0.9007165981740133
          int8-2x2+coarse@480x352: 0.9007165981740133
          int8-2x2+refine@480x352: 0.8847553920914512
          int8-2x2+coarse+refine@480x352: 0.8847553920914512
          int8-2x2+align@480x352: 0.9007165981740133
          tflite-2x2@480x352: 0.9637239885288463
          tflite-2x2+coarse@480x352: 0.9637239885288463
          tflite-2x2+refine@480x352: 0.9543223118422257
          tflite-2x2+coarse+refine@480x352: 0.9543223118422257
          tflite-2x2+align@480x352: 0.9637239885288463
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.5925165017445884
          fp32-2x2+0: 3.8418056964874268
          fp32-2x2+16: 3.7955284118652344
          fp32-2x2+32: 3.7436083952585855
          fp32-2x2+64: 3.6669747829437256
          fp32-2x2+0+coarse: 3.710822264353434
          fp32-2x2+0+refine: 2.707946459452311
          fp32-2x2+0+align: 2.6322573026021323
          int8-full: 3.8102974891662598
          int8-2x2+0: 3.9828166166941323
          int8-2x2+16: 3.9453252951304116
          int8-2x2+32: 3.9151357809702554
          int8-2x2+64: 3.85093355178833
          int8-2x2+0+coarse: 3.7348035176595054
          int8-2x2+0+refine: 2.6885362466176352
          int8-2x2+0+align: 2.654528816541036
          int8-2x2+0+coarse+refine: 2.633537491162618
          int8-2x2@480x352: 3.680826981862386
          int8-2x2+coarse@480x352: 3.8066323598225913
          int8-2x2+refine@480x352: 2.8150821924209595
          int8-2x2+coarse+refine@480x352: 2.5803734064102173
          int8-2x2+align@480x352: 2.717089295387268
          tflite-2x2@480x352: 3.66502316792806
          tflite-2x2+coarse@480x352: 3.8590684731801352
          tflite-2x2+refine@480x352: 2.8411170641581216
          tflite-2x2+coarse+refine@480x352: 2.6136574347813926
          tflite-2x2+align@480x352: 2.755932331085205
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 12.094633004609085
          fp32-2x2+0: 10.507847454878416
          fp32-2x2+16: 9.550250681363972
          fp32-2x2+32: 8.866310219092016
          fp32-2x2+64: 7.332884300101471
          fp32-2x2+0+coarse: 9.336377768421253
          fp32-2x2+0+refine: 5.7926254679950375
          fp32-2x2+0+align: 11.194099563294685
          int8-full: 10.954731147316402
          int8-2x2+0: 13.417793633075204
          int8-2x2+16: 10.762412764193707
          int8-2x2+32: 9.119702035240497
          int8-2x2+64: 7.848324125074075
          int8-2x2+0+coarse: 8.460017322199567
          int8-2x2+0+refine: 5.75117224324825
          int8-2x2+0+align: 10.980323582243097
          int8-2x2+0+coarse+refine: 4.628661717904642
          int8-2x2@480x352: 14.109028467627244
          int8-2x2+coarse@480x352: 9.623097188477413
          int8-2x2+refine@480x352: 6.528283351320701
          int8-2x2+coarse+refine@480x352: 5.877697896624318
          int8-2x2+align@480x352: 13.517961714529404
          tflite-2x2@480x352: 29.176728708312716
          tflite-2x2+coarse@480x352: 27.54861412109875
          tflite-2x2+refine@480x352: 20.777250052607194
          tflite-2x2+coarse+refine@480x352: 16.044276641583487
          tflite-2x2+align@480x352: 39.480121029812125
          dis-fast: 80.30192023167442
          dis-medium: 46.18768538435177
        int8_vs_fp32_rel:
          full: 0.06062073404977073
          2x2+0: 0.03670433419775296
          2x2+16: 0.039466674204544465
          2x2+32: 0.04581873091451433
          2x2+64: 0.05016635775633246
          2x2+0+coarse: 0.006462517360757968
          2x2+0+refine: -0.007167871715824683
          2x2+0+align: 0.0084609942640817
        ratio_to_dis_medium:
          fp32-full: 1.048964731281145
          fp32-2x2+0: 1.1217537005308973
          fp32-2x2+16: 1.108241378623798
          fp32-2x2+32: 1.093081457648777
          fp32-2x2+64: 1.0707055112864088
          fp32-2x2+0+coarse: 1.0835083645320247
          fp32-2x2+0+refine: 0.7906826116967607
          fp32-2x2+0+align: 0.7685824331623855
          int8-full: 1.1125537432837285
          int8-2x2+0: 1.1629269232427493
          int8-2x2+16: 1.1519799800539385
          int8-2x2+32: 1.1431650628244316
          int8-2x2+64: 1.1244189070172796
          int8-2x2+0+coarse: 1.0905105561483395
          int8-2x2+0+refine: 0.785015100168185
          int8-2x2+0+align: 0.7750854047208464
          int8-2x2+0+coarse+refine: 0.768956230373529
          int8-2x2@480x352: 1.0747501602418998
          int8-2x2+coarse@480x352: 1.111483576614981
          int8-2x2+refine@480x352: 0.8219647520263854
          int8-2x2+coarse+refine@480x352: 0.7534330588448725
          int8-2x2+align@480x352: 0.7933521923194251
          tflite-2x2@480x352: 1.0701356669114481
          tflite-2x2+coarse@480x352: 1.1267941906457901
          tflite-2x2+refine@480x352: 0.8295665715928228
          tflite-2x2+coarse+refine@480x352: 0.7631515310799671
          tflite-2x2+align@480x352: 0.8046938171896919
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
