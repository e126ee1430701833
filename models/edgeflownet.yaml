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
    scale_max: 7.151935577392578
    channels: 32
    fp32_max_abs_change_px: 10.923171997070312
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
  step: 449000
  samples: 3592000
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
  - step: 447000
    samples: 3576000
  - step: 447500
    samples: 3580000
  - step: 448000
    samples: 3584000
  - step: 448500
    samples: 3588000
  - step: 449000
    samples: 3592000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/candidates/average-447000-449000/flow-dev.json --eval-report
    results/candidates/average-447000-449000/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 1.6640510559082031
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
        epe_fp32: 2.6319640688598156
        epe_int8: 2.6415028646588326
        int8_vs_fp32_px: 0.13311970885843039
        video_int8_vs_fp32_px: 0.14303097856993024
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.6568045765161514
        worst_ratio: 1.0104153766339259
      percentile:
        epe_fp32: 2.6319640688598156
        epe_int8: 2.639766901731491
        int8_vs_fp32_px: 0.11661664163693786
        video_int8_vs_fp32_px: 0.12184507814659314
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.6529432193686565
        worst_ratio: 1.0044751399547007
      percentile-99.99:
        epe_fp32: 2.6319640688598156
        epe_int8: 2.6474564373493195
        int8_vs_fp32_px: 0.16516106529161334
        video_int8_vs_fp32_px: 0.09552212194962935
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.6893385462462902
        worst_ratio: 1.0604650024337952
      entropy:
        epe_fp32: 2.6319640688598156
        epe_int8: 2.6415028646588326
        int8_vs_fp32_px: 0.13311970885843039
        video_int8_vs_fp32_px: 0.14303097856993024
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.6568045765161514
        worst_ratio: 1.0104153766339259
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.151935577392578
    channels: 32
    fp32_max_abs_change_px: 10.923171997070312
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 7.05718994140625e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.6319640688598156
        epe_int8: 2.6774735376238823
        int8_vs_fp32_px: 0.24484476447105408
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.6994412404795488
        video_int8_vs_fp32_px: 0.18907715380191803
        worst_ratio: 1.0760067906059492
      minmax:
        epe_fp32: 2.6319640688598156
        epe_int8: 2.679574154317379
        int8_vs_fp32_px: 0.24746069312095642
        parallax_epe_fp32: 0.6500342252353827
        parallax_epe_int8: 0.7035942506045103
        video_int8_vs_fp32_px: 0.2196262776851654
        worst_ratio: 1.082395700549049
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.911223888397217
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.16747283935546875
    epe_fp32: 2.8648769855499268
    int8_vs_fp32_px: 0.26427125930786133
    flow_clip_px: 38.51726219058037
    size_bytes: 5224760
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s42/cand/out --report runs/s42/cand/out/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s42/cand/out --report runs/s42/cand/out/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 2.926810542742411
          fp32-2x2+0: 3.4147036737865872
          fp32-2x2+16: 3.2451985279719033
          fp32-2x2+32: 3.184519052505493
          fp32-2x2+64: 2.9387567308213978
          fp32-2x2+0+coarse: 3.0533852577209473
          fp32-2x2+0+refine: 3.1621429522832236
          fp32-2x2+0+align: 2.8940307829115124
          int8-full: 2.9464664591683283
          int8-2x2+0: 3.4275771511925592
          int8-2x2+16: 3.2778704166412354
          int8-2x2+32: 3.2009518808788724
          int8-2x2+64: 2.958806355794271
          int8-2x2+0+coarse: 3.0760559108522205
          int8-2x2+0+refine: 3.1958998839060464
          int8-2x2+0+align: 2.9377430412504406
          int8-2x2+0+coarse+refine: 2.683052764998542
          int8-2x2@480x352: 3.507980465888977
          int8-2x2+coarse@480x352: 3.1236672931247287
          int8-2x2+refine@480x352: 3.2655342287487454
          int8-2x2+coarse+refine@480x352: 2.7599519756105213
          int8-2x2+align@480x352: 3.0350457429885864
          tflite-2x2@480x352: 3.5300457345114813
          tflite-2x2+coarse@480x352: 3.158349633216858
          tflite-2x2+refine@480x352: 3.2515107923083835
          tflite-2x2+coarse+refine@480x352: 2.797293742497762
          tflite-2x2+align@480x352: 3.059121953116523
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 15.019015776112898
          fp32-2x2+0: 16.857183968878648
          fp32-2x2+16: 15.194580480785387
          fp32-2x2+32: 12.81146460500644
          fp32-2x2+64: 9.807093554444398
          fp32-2x2+0+coarse: 12.948777489296091
          fp32-2x2+0+refine: 8.263013368114846
          fp32-2x2+0+align: 17.229908383327878
          int8-full: 16.345144269796755
          int8-2x2+0: 21.471777552789874
          int8-2x2+16: 19.224646139910035
          int8-2x2+32: 16.16988617094229
          int8-2x2+64: 12.216010352308565
          int8-2x2+0+coarse: 16.46446465535672
          int8-2x2+0+refine: 10.524684684905745
          int8-2x2+0+align: 21.02033946966077
          int8-2x2+0+coarse+refine: 8.901140524193663
          int8-2x2@480x352: 24.350862288951326
          int8-2x2+coarse@480x352: 17.62449073225656
          int8-2x2+refine@480x352: 11.908715235924419
          int8-2x2+coarse+refine@480x352: 10.055552446971882
          int8-2x2+align@480x352: 23.134455739697774
          tflite-2x2@480x352: 38.84974537220797
          tflite-2x2+coarse@480x352: 40.775515509852106
          tflite-2x2+refine@480x352: 30.452280209413154
          tflite-2x2+coarse+refine@480x352: 24.644759213653717
          tflite-2x2+align@480x352: 60.92149075253363
          dis-fast: 157.32523604925646
          dis-medium: 73.79253278599802
        int8_vs_fp32_rel:
          full: 0.006715814412606156
          2x2+0: 0.0037700130482175975
          2x2+16: 0.010067762692395406
          2x2+32: 0.005160222973214848
          2x2+64: 0.0068224854281386
          2x2+0+coarse: 0.007424760132691109
          2x2+0+refine: 0.010675333826526915
          2x2+0+align: 0.01510428244130559
        ratio_to_dis_medium:
          fp32-full: 0.7912920735291986
          fp32-2x2+0: 0.9231987896239332
          fp32-2x2+16: 0.8773714030039941
          fp32-2x2+32: 0.8609661088241084
          fp32-2x2+64: 0.7945218432043255
          fp32-2x2+0+coarse: 0.8255127950993368
          fp32-2x2+0+refine: 0.8549165096157544
          fp32-2x2+0+align: 0.782429742419076
          int8-full: 0.796606244241187
          int8-2x2+0: 0.9266792611069141
          int8-2x2+16: 0.8862045700825323
          int8-2x2+32: 0.865408885918022
          int8-2x2+64: 0.7999424569019249
          int8-2x2+0+coarse: 0.8316420295894168
          int8-2x2+0+refine: 0.8640430287497117
          int8-2x2+0+align: 0.7942477822390517
          int8-2x2+0+coarse+refine: 0.7253897561181493
          int8-2x2@480x352: 0.9484170895982434
          int8-2x2+coarse@480x352: 0.8445142359901439
          int8-2x2+refine@480x352: 0.8828693601144324
          int8-2x2+coarse+refine@480x352: 0.7461802155378068
          int8-2x2+align@480x352: 0.8205545265581515
          tflite-2x2@480x352: 0.9543826524204001
          tflite-2x2+coarse@480x352: 0.8538909484235462
          tflite-2x2+refine@480x352: 0.8790779858738226
          tflite-2x2+coarse+refine@480x352: 0.7562759302135378
          tflite-2x2+align@480x352: 0.8270637672338423
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.0917723029851913
          fp32-2x2+0: 1.1258565336465836
          fp32-2x2+16: 1.0910063907504082
          fp32-2x2+32: 1.0897753983736038
          fp32-2x2+64: 1.0910686254501343
          fp32-2x2+0+coarse: 1.0650465041399002
          fp32-2x2+0+refine: 1.0312220752239227
          fp32-2x2+0+align: 1.011548474431038
          int8-full: 1.1171499714255333
          int8-2x2+0: 1.1334022134542465
          int8-2x2+16: 1.1118117570877075
          int8-2x2+32: 1.1148320436477661
          int8-2x2+64: 1.1136199086904526
          int8-2x2+0+coarse: 1.0727966874837875
          int8-2x2+0+refine: 1.0350838974118233
          int8-2x2+0+align: 1.0144636183977127
          int8-2x2+0+coarse+refine: 0.9902661815285683
          int8-2x2@480x352: 1.2269320040941238
          int8-2x2+coarse@480x352: 1.2069318741559982
          int8-2x2+refine@480x352: 1.1592663377523422
          int8-2x2+coarse+refine@480x352: 1.1553741842508316
          int8-2x2+align@480x352: 1.1517934650182724
          tflite-2x2@480x352: 1.2491545677185059
          tflite-2x2+coarse@480x352: 1.2296276986598969
          tflite-2x2+refine@480x352: 1.188287764787674
          tflite-2x2+coarse+refine@480x352: 1.1820735037326813
          tflite-2x2+align@480x352: 1.1833467781543732
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 11.526526950276093
          fp32-2x2+0: 11.155497907678336
          fp32-2x2+16: 9.4381241207326
          fp32-2x2+32: 8.876088051128317
          fp32-2x2+64: 7.03950183191837
          fp32-2x2+0+coarse: 8.766289082792433
          fp32-2x2+0+refine: 5.19935313651701
          fp32-2x2+0+align: 10.811894454846305
          int8-full: 12.43351303244206
          int8-2x2+0: 14.389674493389535
          int8-2x2+16: 11.95839523623706
          int8-2x2+32: 10.474681919962139
          int8-2x2+64: 8.357016334146216
          int8-2x2+0+coarse: 10.631714465917
          int8-2x2+0+refine: 6.791782875911493
          int8-2x2+0+align: 13.737304506966911
          int8-2x2+0+coarse+refine: 5.843087223182722
          int8-2x2@480x352: 24.255925384522325
          int8-2x2+coarse@480x352: 17.40549951649602
          int8-2x2+refine@480x352: 12.10826299438099
          int8-2x2+coarse+refine@480x352: 10.048516599538168
          int8-2x2+align@480x352: 22.207920198246576
          tflite-2x2@480x352: 51.70277332010984
          tflite-2x2+coarse@480x352: 35.49089052214008
          tflite-2x2+refine@480x352: 28.35055647360274
          tflite-2x2+coarse+refine@480x352: 21.491955426643745
          tflite-2x2+align@480x352: 53.31055124720653
          dis-fast: 91.76470712438763
          dis-medium: 44.584229378702425
        int8_vs_fp32_rel:
          full: 0.023244469905448928
          2x2+0: 0.006702168155673395
          2x2+16: 0.01906988493714427
          2x2+32: 0.022992485709951962
          2x2+64: 0.020668987004382498
          2x2+0+coarse: 0.007276849709155326
          2x2+0+refine: 0.0037448986796194943
          2x2+0+align: 0.0028818628472693565
        ratio_to_dis_medium:
          fp32-full: 1.1447182073334783
          fp32-2x2+0: 1.1804553654518584
          fp32-2x2+16: 1.1439151518996864
          fp32-2x2+32: 1.142624462089216
          fp32-2x2+64: 1.1439804046943485
          fp32-2x2+0+coarse: 1.1166963309219902
          fp32-2x2+0+refine: 1.0812315737314044
          fp32-2x2+0+align: 1.0606038943427187
          int8-full: 1.1713265752540607
          int8-2x2+0: 1.1883669758113835
          int8-2x2+16: 1.1657294822242692
          int8-2x2+32: 1.1688962387056439
          int8-2x2+64: 1.167625320812244
          int8-2x2+0+coarse: 1.1248223622928746
          int8-2x2+0+refine: 1.085280676424234
          int8-2x2+0+align: 1.063660409301494
          int8-2x2+0+coarse+refine: 1.0382895087216066
          int8-2x2@480x352: 1.2864325284736111
          int8-2x2+coarse@480x352: 1.265462484787205
          int8-2x2+refine@480x352: 1.2154853904476706
          int8-2x2+coarse+refine@480x352: 1.2114044855128836
          int8-2x2+align@480x352: 1.2076501179678816
          tflite-2x2@480x352: 1.309732783595399
          tflite-2x2+coarse@480x352: 1.2892589517510775
          tflite-2x2+refine@480x352: 1.2459142223930388
          tflite-2x2+coarse+refine@480x352: 1.2393985984343407
          tflite-2x2+align@480x352: 1.240733620773209
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.5643673539161682
          fp32-2x2+0: 0.5605222582817078
          fp32-2x2+16: 0.5649714469909668
          fp32-2x2+32: 0.5714012980461121
          fp32-2x2+64: 0.5687540173530579
          fp32-2x2+0+coarse: 0.5605222582817078
          fp32-2x2+0+refine: 0.5611931681632996
          fp32-2x2+0+align: 0.5605222582817078
          int8-full: 0.6077622771263123
          int8-2x2+0: 0.582810640335083
          int8-2x2+16: 0.5661646127700806
          int8-2x2+32: 0.5983418226242065
          int8-2x2+64: 0.6027001738548279
          int8-2x2+0+coarse: 0.582810640335083
          int8-2x2+0+refine: 0.5830695033073425
          int8-2x2+0+align: 0.582810640335083
          int8-2x2+0+coarse+refine: 0.5830695033073425
          int8-2x2@480x352: 0.5164240598678589
          int8-2x2+coarse@480x352: 0.5164240598678589
          int8-2x2+refine@480x352: 0.5110976099967957
          int8-2x2+coarse+refine@480x352: 0.5110976099967957
          int8-2x2+align@480x352: 0.5164240598678589
          tflite-2x2@480x352: 0.4940617084503174
          tflite-2x2+coarse@480x352: 0.4940617084503174
          tflite-2x2+refine@480x352: 0.48154228925704956
          tflite-2x2+coarse+refine@480x352: 0.48154228925704956
          tflite-2x2+align@480x352: 0.4940617084503174
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 30.40865152879554
          fp32-2x2+0: 29.66159120224367
          fp32-2x2+16: 23.881609880321808
          fp32-2x2+32: 20.386122538506317
          fp32-2x2+64: 16.83373276697063
          fp32-2x2+0+coarse: 29.56741715545139
          fp32-2x2+0+refine: 18.976525032867833
          fp32-2x2+0+align: 34.755669726799404
          int8-full: 32.10314097137945
          int8-2x2+0: 48.75415580456662
          int8-2x2+16: 40.27463758609936
          int8-2x2+32: 32.4609380488123
          int8-2x2+64: 26.042928120979475
          int8-2x2+0+coarse: 28.717959085962253
          int8-2x2+0+refine: 19.45822427239101
          int8-2x2+0+align: 38.749627034876525
          int8-2x2+0+coarse+refine: 14.982294673298775
          int8-2x2@480x352: 17.012769052889517
          int8-2x2+coarse@480x352: 15.298132687003514
          int8-2x2+refine@480x352: 6.2064978420139205
          int8-2x2+coarse+refine@480x352: 8.439459679478524
          int8-2x2+align@480x352: 21.378630946733725
          tflite-2x2@480x352: 38.03223353530158
          tflite-2x2+coarse@480x352: 39.22122646487564
          tflite-2x2+refine@480x352: 25.8346116730895
          tflite-2x2+coarse+refine@480x352: 19.097253719471986
          tflite-2x2+align@480x352: 57.542398678474825
          dis-fast: 185.7551783842788
          dis-medium: 91.50672130354066
        int8_vs_fp32_rel:
          full: 0.07689127110033012
          2x2+0: 0.03976359854415189
          2x2+16: 0.0021119045669804387
          2x2+32: 0.04714816831921229
          2x2+64: 0.05968512830863701
          2x2+0+coarse: 0.03976359854415189
          2x2+0+refine: 0.03898182726571834
          2x2+0+align: 0.03976359854415189
        ratio_to_dis_medium:
          fp32-full: 1.0011684953108984
          fp32-2x2+0: 0.9943474264025591
          fp32-2x2+16: 1.002240135884236
          fp32-2x2+32: 1.0136464730178139
          fp32-2x2+64: 1.008950287085478
          fp32-2x2+0+coarse: 0.9943474264025591
          fp32-2x2+0+refine: 0.9955375977191344
          fp32-2x2+0+align: 0.9943474264025591
          int8-full: 1.0781496135009583
          int8-2x2+0: 1.0338862582794413
          int8-2x2+16: 1.0043567714044213
          int8-2x2+32: 1.0614380475438336
          int8-2x2+64: 1.069169614427211
          int8-2x2+0+coarse: 1.0338862582794413
          int8-2x2+0+refine: 1.03434547238995
          int8-2x2+0+align: 1.0338862582794413
          int8-2x2+0+coarse+refine: 1.03434547238995
          int8-2x2@480x352: 0.9161187219150339
          int8-2x2+coarse@480x352: 0.9161187219150339
          int8-2x2+refine@480x352: 0.9066697809623766
          int8-2x2+coarse+refine@480x352: 0.9066697809623766
          int8-2x2+align@480x352: 0.9161187219150339
          tflite-2x2@480x352: 0.8764486709013475
          tflite-2x2+coarse@480x352: 0.8764486709013475
          tflite-2x2+refine@480x352: 0.8542396469581374
          tflite-2x2+coarse+refine@480x352: 0.8542396469581374
          tflite-2x2+align@480x352: 0.8764486709013475
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.608221928278605
          fp32-2x2+0: 3.9006807804107666
          fp32-2x2+16: 3.8310228188832602
          fp32-2x2+32: 3.7846291065216064
          fp32-2x2+64: 3.6838682492574057
          fp32-2x2+0+coarse: 3.709461291631063
          fp32-2x2+0+refine: 2.692741791407267
          fp32-2x2+0+align: 2.63842781384786
          int8-full: 3.791032870610555
          int8-2x2+0: 3.9991872310638428
          int8-2x2+16: 3.9536654949188232
          int8-2x2+32: 3.9178621768951416
          int8-2x2+64: 3.8400046825408936
          int8-2x2+0+coarse: 3.707098960876465
          int8-2x2+0+refine: 2.6807703574498496
          int8-2x2+0+align: 2.678883115450541
          int8-2x2+0+coarse+refine: 2.6113945643107095
          int8-2x2@480x352: 3.737881898880005
          int8-2x2+coarse@480x352: 3.802151838938395
          int8-2x2+refine@480x352: 2.8046241203943887
          int8-2x2+coarse+refine@480x352: 2.5759697755177817
          int8-2x2+align@480x352: 2.7032652695973716
          tflite-2x2@480x352: 3.7059152921040854
          tflite-2x2+coarse@480x352: 3.818786064783732
          tflite-2x2+refine@480x352: 2.7930543422698975
          tflite-2x2+coarse+refine@480x352: 2.612605094909668
          tflite-2x2+align@480x352: 2.7211667696634927
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 13.985723122113134
          fp32-2x2+0: 13.842691661224368
          fp32-2x2+16: 13.324174236718695
          fp32-2x2+32: 11.517744925038327
          fp32-2x2+64: 8.887684245566312
          fp32-2x2+0+coarse: 12.172553393975106
          fp32-2x2+0+refine: 7.321162146921665
          fp32-2x2+0+align: 15.340338447771096
          int8-full: 13.687642834833147
          int8-2x2+0: 17.66907376183986
          int8-2x2+16: 17.42971185461512
          int8-2x2+32: 15.686402215576692
          int8-2x2+64: 12.040876512072458
          int8-2x2+0+coarse: 13.610017549991406
          int8-2x2+0+refine: 9.439874208013288
          int8-2x2+0+align: 18.17488000398478
          int8-2x2+0+coarse+refine: 7.926799012727991
          int8-2x2@480x352: 21.946222945985973
          int8-2x2+coarse@480x352: 15.346995098771036
          int8-2x2+refine@480x352: 9.861146283891566
          int8-2x2+coarse+refine@480x352: 7.576678754491208
          int8-2x2+align@480x352: 21.410211101990274
          tflite-2x2@480x352: 40.554545559507
          tflite-2x2+coarse@480x352: 31.173539101943682
          tflite-2x2+refine@480x352: 27.314271286098915
          tflite-2x2+coarse+refine@480x352: 19.741124370808066
          tflite-2x2+align@480x352: 48.366039604711204
          dis-fast: 129.03265765181607
          dis-medium: 61.616714132502196
        int8_vs_fp32_rel:
          full: 0.05066510485378177
          2x2+0: 0.02525365601506689
          2x2+16: 0.032013037205378285
          2x2+32: 0.035203732419631366
          2x2+64: 0.04238382665149922
          2x2+0+coarse: -0.000636839306000523
          2x2+0+refine: -0.004445815783607332
          2x2+0+align: 0.01533310913050205
        ratio_to_dis_medium:
          fp32-full: 1.0535504968624332
          fp32-2x2+0: 1.1389444041941401
          fp32-2x2+16: 1.1186052506064503
          fp32-2x2+32: 1.1050589334226757
          fp32-2x2+64: 1.075638167919588
          fp32-2x2+0+coarse: 1.0831109794719116
          fp32-2x2+0+refine: 0.7862430606126269
          fp32-2x2+0+align: 0.7703841364162464
          int8-full: 1.1069287432547223
          int8-2x2+0: 1.1677069143979442
          int8-2x2+16: 1.154415202112246
          int8-2x2+32: 1.1439611324228107
          int8-2x2+64: 1.1212278295684281
          int8-2x2+0+coarse: 1.0824212118274232
          int8-2x2+0+refine: 0.7827475688040035
          int8-2x2+0+align: 0.7821965204523242
          int8-2x2+0+coarse+refine: 0.7624908044516966
          int8-2x2@480x352: 1.0914094005456232
          int8-2x2+coarse@480x352: 1.110175326984671
          int8-2x2+refine@480x352: 0.8189111408021242
          int8-2x2+coarse+refine@480x352: 0.7521472600201485
          int8-2x2+align@480x352: 0.7893157695247406
          tflite-2x2@480x352: 1.0820755970487181
          tflite-2x2+coarse@480x352: 1.115032289015451
          tflite-2x2+refine@480x352: 0.8155329268967891
          tflite-2x2+coarse+refine@480x352: 0.7628442625092524
          tflite-2x2+align@480x352: 0.7945427579595241
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
