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
    scale_max: 7.437893390655518
    channels: 32
    fp32_max_abs_change_px: 13.983859062194824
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
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: models/shipped-fp16.pt
  step: 280500
  samples: 2244000
  params: 5077560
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
  weight_average_of:
  - step: 278500
    samples: 2228000
  - step: 279000
    samples: 2232000
  - step: 279500
    samples: 2236000
  - step: 280000
    samples: 2240000
  - step: 280500
    samples: 2244000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report runs/s31/cand-278500-280500/flow-dev.json --eval-report runs/s31/cand-278500-280500/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 4.597623825073242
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
        epe_fp32: 2.7364816926419735
        epe_int8: 2.7330883219838142
        int8_vs_fp32_px: 0.1460923608392477
        video_int8_vs_fp32_px: 0.1490335361185399
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.7230138493080934
        worst_ratio: 1.0037721616556323
      percentile:
        epe_fp32: 2.7364816926419735
        epe_int8: 2.7272356562316418
        int8_vs_fp32_px: 0.13105077296495438
        video_int8_vs_fp32_px: 0.11363205694678155
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.7256726877142986
        worst_ratio: 1.0074634712716841
      percentile-99.99:
        epe_fp32: 2.7364816926419735
        epe_int8: 2.711049012839794
        int8_vs_fp32_px: 0.18331061443313956
        video_int8_vs_fp32_px: 0.10479528329927813
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.7627284085998932
        worst_ratio: 1.0589085453745333
      entropy:
        epe_fp32: 2.7364816926419735
        epe_int8: 2.7330883219838142
        int8_vs_fp32_px: 0.1460923608392477
        video_int8_vs_fp32_px: 0.1490335361185399
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.7230138493080934
        worst_ratio: 1.0037721616556323
    size_bytes: 5191774
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.437893390655518
    channels: 32
    fp32_max_abs_change_px: 13.983859062194824
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 4.9591064453125e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.7364816926419735
        epe_int8: 2.774517647922039
        int8_vs_fp32_px: 0.2757073938846588
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.7797176136324803
        video_int8_vs_fp32_px: 0.2344682663679123
        worst_ratio: 1.08249494150884
      minmax:
        epe_fp32: 2.7364816926419735
        epe_int8: 2.7747601941227913
        int8_vs_fp32_px: 0.2886334955692291
        parallax_epe_fp32: 0.7202967734386524
        parallax_epe_int8: 0.789560821528236
        video_int8_vs_fp32_px: 0.2417801469564438
        worst_ratio: 1.0961604308720159
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 3.0267534255981445
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.17327117919921875
    epe_fp32: 3.004570722579956
    int8_vs_fp32_px: 0.3225405216217041
    flow_clip_px: 41.93055436015129
    size_bytes: 5197432
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s31/cand-278500-280500 --report runs/s31/cand-278500-280500/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s31/cand-278500-280500 --report runs/s31/cand-278500-280500/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.218482401635912
          fp32-2x2+0: 3.5751985576417713
          fp32-2x2+16: 3.4400363763173423
          fp32-2x2+32: 3.3442586925294666
          fp32-2x2+64: 3.2332500881618924
          fp32-2x2+0+coarse: 3.1187300549613104
          fp32-2x2+0+refine: 3.3465247419145374
          int8-full: 3.2211921479966907
          int8-2x2+0: 3.57137578063541
          int8-2x2+16: 3.439886622958713
          int8-2x2+32: 3.3413859605789185
          int8-2x2+64: 3.238498157925076
          int8-2x2+0+coarse: 3.1144386927286782
          int8-2x2+0+refine: 3.3532213237550526
          int8-2x2+0+coarse+refine: 2.9310109615325928
          int8-2x2@480x352: 3.5905912584728665
          int8-2x2+coarse@480x352: 3.218576126628452
          int8-2x2+refine@480x352: 3.410971270667182
          int8-2x2+coarse+refine@480x352: 3.004209372732374
          tflite-2x2@480x352: 3.6456346114476523
          tflite-2x2+coarse@480x352: 3.2810795307159424
          tflite-2x2+refine@480x352: 3.4428648551305137
          tflite-2x2+coarse+refine@480x352: 3.103504048453437
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 18.74506372172017
          fp32-2x2+0: 20.529192491284338
          fp32-2x2+16: 18.076993313013215
          fp32-2x2+32: 15.373837824920505
          fp32-2x2+64: 12.333945623263276
          fp32-2x2+0+coarse: 15.163667861216553
          fp32-2x2+0+refine: 9.463313345503312
          int8-full: 19.892195044604176
          int8-2x2+0: 24.958207689164226
          int8-2x2+16: 20.788728997854893
          int8-2x2+32: 18.939164971565408
          int8-2x2+64: 14.8779518709637
          int8-2x2+0+coarse: 18.87143600008027
          int8-2x2+0+refine: 11.78921448805475
          int8-2x2+0+coarse+refine: 10.509418083326045
          int8-2x2@480x352: 26.432510260736652
          int8-2x2+coarse@480x352: 20.578161887060453
          int8-2x2+refine@480x352: 13.36714817839052
          int8-2x2+coarse+refine@480x352: 11.621561063851768
          tflite-2x2@480x352: 52.95310431312383
          tflite-2x2+coarse@480x352: 46.58312759123176
          tflite-2x2+refine@480x352: 37.435570731322656
          tflite-2x2+coarse+refine@480x352: 30.708886599687578
          dis-fast: 177.4852820306488
          dis-medium: 87.79648384758849
        int8_vs_fp32_rel:
          full: 0.000841932943116756
          2x2+0: -0.001069248866805037
          2x2+16: -4.353249275507005e-05
          2x2+32: -0.0008590041066396497
          2x2+64: 0.0016231561494109877
          2x2+0+coarse: -0.0013759966900006014
          2x2+0+refine: 0.0020010555298282484
        ratio_to_dis_medium:
          fp32-full: 0.8701484349654593
          fp32-2x2+0: 0.9665901631282802
          fp32-2x2+16: 0.9300477354032787
          fp32-2x2+32: 0.9041532947158678
          fp32-2x2+64: 0.8741410245511942
          fp32-2x2+0+coarse: 0.8431794049968886
          fp32-2x2+0+refine: 0.904765943498714
          int8-full: 0.8708810415982583
          int8-2x2+0: 0.9655566376916903
          int8-2x2+16: 0.9300072481069753
          int8-2x2+32: 0.9033766233226751
          int8-2x2+64: 0.8755598919306469
          int8-2x2+0+coarse: 0.8420191929265363
          int8-2x2+0+refine: 0.9065764303931523
          int8-2x2+0+coarse+refine: 0.7924276981436499
          int8-2x2@480x352: 0.9707517314908293
          int8-2x2+coarse@480x352: 0.8701737744408389
          int8-2x2+refine@480x352: 0.9221896976583037
          int8-2x2+coarse+refine@480x352: 0.8122176099713714
          tflite-2x2@480x352: 0.9856332444119241
          tflite-2x2+coarse@480x352: 0.887072185697989
          tflite-2x2+refine@480x352: 0.9308124425246732
          tflite-2x2+coarse+refine@480x352: 0.8390629040873712
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.2007946074008942
          fp32-2x2+0: 1.244192659854889
          fp32-2x2+16: 1.215921550989151
          fp32-2x2+32: 1.2088428437709808
          fp32-2x2+64: 1.202538162469864
          fp32-2x2+0+coarse: 1.178226888179779
          fp32-2x2+0+refine: 1.144463136792183
          int8-full: 1.2057173401117325
          int8-2x2+0: 1.2569888830184937
          int8-2x2+16: 1.2248846292495728
          int8-2x2+32: 1.2175047844648361
          int8-2x2+64: 1.2079031318426132
          int8-2x2+0+coarse: 1.1831174492835999
          int8-2x2+0+refine: 1.1558628678321838
          int8-2x2+0+coarse+refine: 1.0968561470508575
          int8-2x2@480x352: 1.3491647690534592
          int8-2x2+coarse@480x352: 1.3170989602804184
          int8-2x2+refine@480x352: 1.276500478386879
          int8-2x2+coarse+refine@480x352: 1.2678029984235764
          tflite-2x2@480x352: 1.4422796070575714
          tflite-2x2+coarse@480x352: 1.409488469362259
          tflite-2x2+refine@480x352: 1.3765102922916412
          tflite-2x2+coarse+refine@480x352: 1.3673295080661774
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 13.158651056291715
          fp32-2x2+0: 12.745787780031327
          fp32-2x2+16: 11.109378140694853
          fp32-2x2+32: 10.15724218402815
          fp32-2x2+64: 8.184056551025382
          fp32-2x2+0+coarse: 8.817644613002237
          fp32-2x2+0+refine: 5.140710618575895
          int8-full: 11.33866090141686
          int8-2x2+0: 12.482891066553801
          int8-2x2+16: 10.978102193606917
          int8-2x2+32: 10.886908032318896
          int8-2x2+64: 9.250471097592818
          int8-2x2+0+coarse: 10.556620206837467
          int8-2x2+0+refine: 6.776264787490441
          int8-2x2+0+coarse+refine: 5.890147555351881
          int8-2x2@480x352: 23.204815570120978
          int8-2x2+coarse@480x352: 18.41476716258746
          int8-2x2+refine@480x352: 11.943084953981852
          int8-2x2+coarse+refine@480x352: 10.254791787283454
          tflite-2x2@480x352: 56.470948054804694
          tflite-2x2+coarse@480x352: 41.74134366949605
          tflite-2x2+refine@480x352: 35.910946885055836
          tflite-2x2+coarse+refine@480x352: 29.118808297405998
          dis-fast: 116.9632230161262
          dis-medium: 56.96275880266407
        int8_vs_fp32_rel:
          full: 0.004099562640020107
          2x2+0: 0.01028476021157139
          2x2+16: 0.007371428077025444
          2x2+32: 0.007165481219075917
          2x2+64: 0.004461371406068601
          2x2+0+coarse: 0.004150780425131987
          2x2+0+refine: 0.00996076734455007
        ratio_to_dis_medium:
          fp32-full: 1.2590275889956368
          fp32-2x2+0: 1.3045302461623987
          fp32-2x2+16: 1.274888119345635
          fp32-2x2+32: 1.2674661275852046
          fp32-2x2+64: 1.2608556984168788
          fp32-2x2+0+coarse: 1.2353654398279357
          fp32-2x2+0+refine: 1.199964302745063
          int8-full: 1.264189051462238
          int8-2x2+0: 1.317947026932921
          int8-2x2+16: 1.2842858654236455
          int8-2x2+32: 1.2765481323182313
          int8-2x2+64: 1.2664808439769746
          int8-2x2+0+coarse: 1.240493170513458
          int8-2x2+0+refine: 1.211916867986472
          int8-2x2+0+coarse+refine: 1.1500485943100485
          int8-2x2@480x352: 1.4145930168823033
          int8-2x2+coarse@480x352: 1.380972164773298
          int8-2x2+refine@480x352: 1.3384048443837244
          int8-2x2+coarse+refine@480x352: 1.3292855768911458
          tflite-2x2@480x352: 1.5122234936261894
          tflite-2x2+coarse@480x352: 1.4778421374987547
          tflite-2x2+refine@480x352: 1.4432646714518664
          tflite-2x2+coarse+refine@480x352: 1.4336386616769774
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.6264708638191223
          fp32-2x2+0: 0.663072943687439
          fp32-2x2+16: 0.658553421497345
          fp32-2x2+32: 0.6297577023506165
          fp32-2x2+64: 0.6297455430030823
          fp32-2x2+0+coarse: 0.663072943687439
          fp32-2x2+0+refine: 0.6645374298095703
          int8-full: 0.6139097809791565
          int8-2x2+0: 0.6674590110778809
          int8-2x2+16: 0.655370831489563
          int8-2x2+32: 0.6219244599342346
          int8-2x2+64: 0.6201114058494568
          int8-2x2+0+coarse: 0.6674590110778809
          int8-2x2+0+refine: 0.6695038676261902
          int8-2x2+0+coarse+refine: 0.6695038676261902
          int8-2x2@480x352: 0.5135971903800964
          int8-2x2+coarse@480x352: 0.5135971903800964
          int8-2x2+refine@480x352: 0.5030964016914368
          int8-2x2+coarse+refine@480x352: 0.5030964016914368
          tflite-2x2@480x352: 0.5626217722892761
          tflite-2x2+coarse@480x352: 0.5626217722892761
          tflite-2x2+refine@480x352: 0.5578261017799377
          tflite-2x2+coarse+refine@480x352: 0.5578261017799377
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 45.65781821227294
          fp32-2x2+0: 44.98609299903069
          fp32-2x2+16: 38.17653739574619
          fp32-2x2+32: 31.6626835011909
          fp32-2x2+64: 23.277903059406817
          fp32-2x2+0+coarse: 33.66221315605047
          fp32-2x2+0+refine: 21.00561393943071
          int8-full: 52.11325774454231
          int8-2x2+0: 53.33980238549404
          int8-2x2+16: 43.77784024427063
          int8-2x2+32: 37.77894556638594
          int8-2x2+64: 27.818521866973278
          int8-2x2+0+coarse: 39.10857937788974
          int8-2x2+0+refine: 25.265500618309407
          int8-2x2+0+coarse+refine: 21.702925237454277
          int8-2x2@480x352: 27.416535224904134
          int8-2x2+coarse@480x352: 21.09761524782604
          int8-2x2+refine@480x352: 12.706761565125284
          int8-2x2+coarse+refine@480x352: 11.270248649928616
          tflite-2x2@480x352: 68.98487106784486
          tflite-2x2+coarse@480x352: 47.0957998275151
          tflite-2x2+refine@480x352: 37.254803783179064
          tflite-2x2+coarse+refine@480x352: 29.689040257838073
          dis-fast: 412.1892607898653
          dis-medium: 204.06526579234443
        int8_vs_fp32_rel:
          full: -0.020050545947804074
          2x2+0: 0.006614758500098611
          2x2+16: -0.004832698311012895
          2x2+32: -0.012438501962173212
          2x2+64: -0.015298460244248737
          2x2+0+coarse: 0.006614758500098611
          2x2+0+refine: 0.007473526085721092
        ratio_to_dis_medium:
          fp32-full: 1.1113380101342198
          fp32-2x2+0: 1.176268855217182
          fp32-2x2+16: 1.168251376532097
          fp32-2x2+32: 1.1171687499246628
          fp32-2x2+64: 1.117147179655599
          fp32-2x2+0+coarse: 1.176268855217182
          fp32-2x2+0+refine: 1.1788668038000047
          int8-full: 1.0890550762984825
          int8-2x2+0: 1.1840495896256311
          int8-2x2+16: 1.162605570077892
          int8-2x2+32: 1.1032728442366462
          int8-2x2+64: 1.1000565479406632
          int8-2x2+0+coarse: 1.1840495896256311
          int8-2x2+0+refine: 1.1876770956097946
          int8-2x2+0+coarse+refine: 1.1876770956097946
          int8-2x2@480x352: 0.9111039515675559
          int8-2x2+coarse@480x352: 0.9111039515675559
          int8-2x2+refine@480x352: 0.8924759094987641
          int8-2x2+coarse+refine@480x352: 0.8924759094987641
          tflite-2x2@480x352: 0.9980718928608965
          tflite-2x2+coarse@480x352: 0.9980718928608965
          tflite-2x2+refine@480x352: 0.9895645364475163
          tflite-2x2+coarse+refine@480x352: 0.9895645364475163
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.9190358320871987
          fp32-2x2+0: 4.043367306391398
          fp32-2x2+16: 3.993867556254069
          fp32-2x2+32: 3.964263677597046
          fp32-2x2+64: 3.9602582454681396
          fp32-2x2+0+coarse: 3.801943381627401
          fp32-2x2+0+refine: 2.900031884511312
          int8-full: 3.7077550888061523
          int8-2x2+0: 3.8810744285583496
          int8-2x2+16: 3.8483194510142007
          int8-2x2+32: 3.8090184529622397
          int8-2x2+64: 3.7513102690378823
          int8-2x2+0+coarse: 3.7980265617370605
          int8-2x2+0+refine: 2.860581159591675
          int8-2x2+0+coarse+refine: 2.7511562506357827
          int8-2x2@480x352: 3.6870930989583335
          int8-2x2+coarse@480x352: 3.8447697957356772
          int8-2x2+refine@480x352: 2.8754217624664307
          int8-2x2+coarse+refine@480x352: 2.719015200932821
          tflite-2x2@480x352: 3.6398771603902182
          tflite-2x2+coarse@480x352: 3.877769867579142
          tflite-2x2+refine@480x352: 2.894311229387919
          tflite-2x2+coarse+refine@480x352: 2.775405446688334
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 18.408306962055743
          fp32-2x2+0: 19.639757743620063
          fp32-2x2+16: 16.829920448007556
          fp32-2x2+32: 15.097225300605839
          fp32-2x2+64: 11.803603012850342
          fp32-2x2+0+coarse: 14.825522502719219
          fp32-2x2+0+refine: 9.414335210752306
          int8-full: 15.829442693765479
          int8-2x2+0: 23.257093634430408
          int8-2x2+16: 21.45684204404235
          int8-2x2+32: 18.999586404292774
          int8-2x2+64: 14.414019929100059
          int8-2x2+0+coarse: 17.772244632966466
          int8-2x2+0+refine: 10.917054364299148
          int8-2x2+0+coarse+refine: 9.494001103027708
          int8-2x2@480x352: 26.55191401437553
          int8-2x2+coarse@480x352: 19.34066013418403
          int8-2x2+refine@480x352: 12.309997294722997
          int8-2x2+coarse+refine@480x352: 11.183604519704952
          tflite-2x2@480x352: 53.287272287768985
          tflite-2x2+coarse@480x352: 40.5648076140242
          tflite-2x2+refine@480x352: 35.9784834280938
          tflite-2x2+coarse+refine@480x352: 29.389608398824386
          dis-fast: 168.3557329839906
          dis-medium: 85.57517715180717
        int8_vs_fp32_rel:
          full: -0.05391140891113582
          2x2+0: -0.040138049683616554
          2x2+16: -0.036442897314396865
          2x2+32: -0.039161175254848
          2x2+64: -0.052761199770081584
          2x2+0+coarse: -0.0010302152076404
          2x2+0+refine: -0.013603548681770815
        ratio_to_dis_medium:
          fp32-full: 1.144303823375672
          fp32-2x2+0: 1.1806068804305134
          fp32-2x2+16: 1.1661536435209343
          fp32-2x2+32: 1.1575097236933527
          fp32-2x2+64: 1.1563401933558517
          fp32-2x2+0+coarse: 1.1101144603561937
          fp32-2x2+0+refine: 0.8467688777395727
          int8-full: 1.08261279203509
          int8-2x2+0: 1.133219622806974
          int8-2x2+16: 1.123655626037291
          int8-2x2+32: 1.1121802825446065
          int8-2x2+64: 1.095330297412029
          int8-2x2+0+coarse: 1.108970803556913
          int8-2x2+0+refine: 0.8352498160890339
          int8-2x2+0+coarse+refine: 0.8032992682870571
          int8-2x2@480x352: 1.0765797790710783
          int8-2x2+coarse@480x352: 1.122619176185615
          int8-2x2+refine@480x352: 0.839583065219277
          int8-2x2+coarse+refine@480x352: 0.7939145298875567
          tflite-2x2@480x352: 1.0627933832985779
          tflite-2x2+coarse@480x352: 1.1322547370735687
          tflite-2x2+refine@480x352: 0.8450985262014941
          tflite-2x2+coarse+refine@480x352: 0.8103796954496592
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
