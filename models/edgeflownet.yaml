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
    scale_max: 7.193637847900391
    channels: 32
    fp32_max_abs_change_px: 13.409113883972168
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
  step: 434000
  samples: 3472000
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
  - step: 432000
    samples: 3456000
  - step: 432500
    samples: 3460000
  - step: 433000
    samples: 3464000
  - step: 433500
    samples: 3468000
  - step: 434000
    samples: 3472000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/candidates/average-432000-434000/flow-dev.json --eval-report
    results/candidates/average-432000-434000/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 3.401461124420166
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
        epe_fp32: 2.617513906210661
        epe_int8: 2.6291869916021824
        int8_vs_fp32_px: 0.14131360035389662
        video_int8_vs_fp32_px: 0.1416376991705461
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.6582055451969305
        worst_ratio: 1.0116621170069746
      percentile:
        epe_fp32: 2.617513906210661
        epe_int8: 2.631274491548538
        int8_vs_fp32_px: 0.11838077567517757
        video_int8_vs_fp32_px: 0.11083154888315634
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.6541539439931512
        worst_ratio: 1.0054348047623518
      percentile-99.99:
        epe_fp32: 2.617513906210661
        epe_int8: 2.632339794188738
        int8_vs_fp32_px: 0.1599726532585919
        video_int8_vs_fp32_px: 0.1081676541573622
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.6912919208407402
        worst_ratio: 1.0625158861253885
      entropy:
        epe_fp32: 2.617513906210661
        epe_int8: 2.6291869916021824
        int8_vs_fp32_px: 0.14131360035389662
        video_int8_vs_fp32_px: 0.1416376991705461
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.6582055451969305
        worst_ratio: 1.0116621170069746
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.193637847900391
    channels: 32
    fp32_max_abs_change_px: 13.409113883972168
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 7.82012939453125e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.617513906210661
        epe_int8: 2.669693883508444
        int8_vs_fp32_px: 0.26001325249671936
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.7152231515695652
        video_int8_vs_fp32_px: 0.21058635413646698
        worst_ratio: 1.09929819481053
      minmax:
        epe_fp32: 2.617513906210661
        epe_int8: 2.6730694621801376
        int8_vs_fp32_px: 0.28671813011169434
        parallax_epe_fp32: 0.6506179623926679
        parallax_epe_int8: 0.7207037104914585
        video_int8_vs_fp32_px: 0.21332992613315582
        worst_ratio: 1.1077218154891515
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.865337371826172
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.17461776733398438
    epe_fp32: 2.8305013179779053
    int8_vs_fp32_px: 0.26772990822792053
    flow_clip_px: 39.462773501873016
    size_bytes: 5224760
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s40/cand2/out --report runs/s40/cand2/out/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s40/cand2/out --report runs/s40/cand2/out/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 2.953794068760342
          fp32-2x2+0: 3.426439391242133
          fp32-2x2+16: 3.270795133378771
          fp32-2x2+32: 3.2257796790864735
          fp32-2x2+64: 2.983504679467943
          fp32-2x2+0+coarse: 3.0820966296725802
          fp32-2x2+0+refine: 3.1627239916059704
          fp32-2x2+0+align: 2.9027176830503674
          int8-full: 2.9962035682466297
          int8-2x2+0: 3.4317418336868286
          int8-2x2+16: 3.289078858163622
          int8-2x2+32: 3.2526113059785633
          int8-2x2+64: 3.0214887460072837
          int8-2x2+0+coarse: 3.110092944569058
          int8-2x2+0+refine: 3.159484174516466
          int8-2x2+0+align: 2.916629910469055
          int8-2x2+0+coarse+refine: 2.800393727090624
          int8-2x2@480x352: 3.528138001759847
          int8-2x2+coarse@480x352: 3.062508132722643
          int8-2x2+refine@480x352: 3.311268448829651
          int8-2x2+coarse+refine@480x352: 2.811498072412279
          int8-2x2+align@480x352: 2.9971962902281017
          tflite-2x2@480x352: 3.6227877272499933
          tflite-2x2+coarse@480x352: 3.1722459660636053
          tflite-2x2+refine@480x352: 3.393011622958713
          tflite-2x2+coarse+refine@480x352: 2.92713909678989
          tflite-2x2+align@480x352: 3.1083736419677734
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 13.26061233158573
          fp32-2x2+0: 13.083428205587197
          fp32-2x2+16: 11.431577214841369
          fp32-2x2+32: 9.812609137682568
          fp32-2x2+64: 7.286255213831383
          fp32-2x2+0+coarse: 9.91988752841986
          fp32-2x2+0+refine: 6.298726885569258
          fp32-2x2+0+align: 12.893921755816894
          int8-full: 12.321459755105307
          int8-2x2+0: 15.2994575317065
          int8-2x2+16: 13.1670150701925
          int8-2x2+32: 11.39195606166039
          int8-2x2+64: 9.464838322757947
          int8-2x2+0+coarse: 11.84813632314957
          int8-2x2+0+refine: 7.420060540443398
          int8-2x2+0+align: 15.375818628908997
          int8-2x2+0+coarse+refine: 6.377230066617912
          int8-2x2@480x352: 17.254886316376723
          int8-2x2+coarse@480x352: 12.42356702358141
          int8-2x2+refine@480x352: 8.375149859481422
          int8-2x2+coarse+refine@480x352: 7.006145421003763
          int8-2x2+align@480x352: 15.96915386886503
          tflite-2x2@480x352: 31.511645018878173
          tflite-2x2+coarse@480x352: 28.758390703672323
          tflite-2x2+refine@480x352: 22.56490563813745
          tflite-2x2+coarse+refine@480x352: 17.92806621589769
          tflite-2x2+align@480x352: 44.03602219042693
          dis-fast: 97.24782602210695
          dis-medium: 48.32631370325155
        int8_vs_fp32_rel:
          full: 0.014357635806373644
          2x2+0: 0.001547508021956651
          2x2+16: 0.005589993881996444
          2x2+32: 0.008317873370598094
          2x2+64: 0.012731358124135507
          2x2+0+coarse: 0.009083529253088933
          2x2+0+refine: -0.001024375537701965
          2x2+0+align: 0.004792828286376069
        ratio_to_dis_medium:
          fp32-full: 0.7985873357069312
          fp32-2x2+0: 0.926371656491855
          fp32-2x2+16: 0.8842916975266216
          fp32-2x2+32: 0.872121325837843
          fp32-2x2+64: 0.8066198921055452
          fp32-2x2+0+coarse: 0.83327519745292
          fp32-2x2+0+refine: 0.8550735993227183
          fp32-2x2+0+align: 0.7847783314797724
          int8-full: 0.8100531618325936
          int8-2x2+0: 0.9278052240615894
          int8-2x2+16: 0.8892348827056956
          int8-2x2+32: 0.8793755205899603
          int8-2x2+64: 0.8168892588219925
          int8-2x2+0+coarse: 0.8408442770848571
          int8-2x2+0+refine: 0.8541976828446374
          int8-2x2+0+align: 0.7885396392654236
          int8-2x2+0+coarse+refine: 0.7571140415981222
          int8-2x2@480x352: 0.9538668780705627
          int8-2x2+coarse@480x352: 0.827979254260672
          int8-2x2+refine@480x352: 0.895234057217495
          int8-2x2+coarse+refine@480x352: 0.7601162107875648
          int8-2x2+align@480x352: 0.8103215540034175
          tflite-2x2@480x352: 0.9794563641163149
          tflite-2x2+coarse@480x352: 0.8576479589550347
          tflite-2x2+refine@480x352: 0.9173341299105627
          tflite-2x2+coarse+refine@480x352: 0.7913809013537876
          tflite-2x2+align@480x352: 0.8403794466831189
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.1038498282432556
          fp32-2x2+0: 1.1195842400193214
          fp32-2x2+16: 1.0939140543341637
          fp32-2x2+32: 1.0934450253844261
          fp32-2x2+64: 1.1018299832940102
          fp32-2x2+0+coarse: 1.0472995713353157
          fp32-2x2+0+refine: 1.0259651020169258
          fp32-2x2+0+align: 1.0013421848416328
          int8-full: 1.1427397951483727
          int8-2x2+0: 1.1516234204173088
          int8-2x2+16: 1.1351176872849464
          int8-2x2+32: 1.1351639479398727
          int8-2x2+64: 1.1409840360283852
          int8-2x2+0+coarse: 1.0740402564406395
          int8-2x2+0+refine: 1.0528462901711464
          int8-2x2+0+align: 1.0179781541228294
          int8-2x2+0+coarse+refine: 1.0089244917035103
          int8-2x2@480x352: 1.2296070903539658
          int8-2x2+coarse@480x352: 1.2086594849824905
          int8-2x2+refine@480x352: 1.1616558581590652
          int8-2x2+coarse+refine@480x352: 1.1576321572065353
          int8-2x2+align@480x352: 1.1591606587171555
          tflite-2x2@480x352: 1.2996382862329483
          tflite-2x2+coarse@480x352: 1.2757736593484879
          tflite-2x2+refine@480x352: 1.2364280670881271
          tflite-2x2+coarse+refine@480x352: 1.2311005145311356
          tflite-2x2+align@480x352: 1.2329347878694534
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 7.479538553591562
          fp32-2x2+0: 7.268232109056099
          fp32-2x2+16: 6.49727660155682
          fp32-2x2+32: 5.559312670328319
          fp32-2x2+64: 4.52853746813453
          fp32-2x2+0+coarse: 5.709845501859879
          fp32-2x2+0+refine: 3.5890235929537626
          fp32-2x2+0+align: 7.569846228417583
          int8-full: 8.832570788442448
          int8-2x2+0: 9.677474243322601
          int8-2x2+16: 8.28902960982507
          int8-2x2+32: 6.935017492129315
          int8-2x2+64: 6.361626334101407
          int8-2x2+0+coarse: 7.36222892596413
          int8-2x2+0+refine: 4.647704288021104
          int8-2x2+0+align: 9.584835578527144
          int8-2x2+0+coarse+refine: 4.094736444794172
          int8-2x2@480x352: 17.368061652415467
          int8-2x2+coarse@480x352: 12.198426125649535
          int8-2x2+refine@480x352: 8.52987870972569
          int8-2x2+coarse+refine@480x352: 7.097879918418968
          int8-2x2+align@480x352: 16.26321519383535
          tflite-2x2@480x352: 35.61454083302041
          tflite-2x2+coarse@480x352: 25.538930329250068
          tflite-2x2+refine@480x352: 20.406774563302196
          tflite-2x2+coarse+refine@480x352: 15.06351563374006
          tflite-2x2+align@480x352: 39.063257615711116
          dis-fast: 62.04229556520745
          dis-medium: 30.09578593256587
        int8_vs_fp32_rel:
          full: 0.03523121162867712
          2x2+0: 0.028617034121018393
          2x2+16: 0.03766624332828627
          2x2+32: 0.038153653441131495
          2x2+64: 0.03553547582479175
          2x2+0+coarse: 0.025532985821076194
          2x2+0+refine: 0.026200879641398476
          2x2+0+align: 0.016613670664267135
        ratio_to_dis_medium:
          fp32-full: 1.157381436675928
          fp32-2x2+0: 1.1738788946096903
          fp32-2x2+16: 1.1469638237115876
          fp32-2x2+32: 1.1464720490282923
          fp32-2x2+64: 1.1552636385937916
          fp32-2x2+0+coarse: 1.0980887540030808
          fp32-2x2+0+refine: 1.075719661651331
          fp32-2x2+0+align: 1.0499026469394233
          int8-full: 1.19815738700656
          int8-2x2+0: 1.2074718269906792
          int8-2x2+16: 1.19016564218425
          int8-2x2+32: 1.1902141462668616
          int8-2x2+64: 1.1963164816943022
          int8-2x2+0+coarse: 1.1261262385893247
          int8-2x2+0+refine: 1.1039044630341435
          int8-2x2+0+align: 1.0673453837452171
          int8-2x2+0+coarse+refine: 1.057852660595795
          int8-2x2@480x352: 1.2892373440376768
          int8-2x2+coarse@480x352: 1.2672738767439937
          int8-2x2+refine@480x352: 1.2179907915362416
          int8-2x2+coarse+refine@480x352: 1.2137719597078171
          int8-2x2+align@480x352: 1.2153745864683234
          tflite-2x2@480x352: 1.3626647288365161
          tflite-2x2+coarse@480x352: 1.3376427779854398
          tflite-2x2+refine@480x352: 1.2963891065783122
          tflite-2x2+coarse+refine@480x352: 1.2908031923763863
          tflite-2x2+align@480x352: 1.2927264194832269
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.5214920043945312
          fp32-2x2+0: 0.4630604386329651
          fp32-2x2+16: 0.5037592053413391
          fp32-2x2+32: 0.5444420576095581
          fp32-2x2+64: 0.5254712104797363
          fp32-2x2+0+coarse: 0.4630604386329651
          fp32-2x2+0+refine: 0.4635932743549347
          fp32-2x2+0+align: 0.4630604386329651
          int8-full: 0.49609866738319397
          int8-2x2+0: 0.43231746554374695
          int8-2x2+16: 0.4621823728084564
          int8-2x2+32: 0.4855988025665283
          int8-2x2+64: 0.489601731300354
          int8-2x2+0+coarse: 0.43231746554374695
          int8-2x2+0+refine: 0.4330204725265503
          int8-2x2+0+align: 0.43231746554374695
          int8-2x2+0+coarse+refine: 0.4330204725265503
          int8-2x2@480x352: 0.4143180847167969
          int8-2x2+coarse@480x352: 0.4143180847167969
          int8-2x2+refine@480x352: 0.40930476784706116
          int8-2x2+coarse+refine@480x352: 0.40930476784706116
          int8-2x2+align@480x352: 0.4143180847167969
          tflite-2x2@480x352: 0.49702557921409607
          tflite-2x2+coarse@480x352: 0.49702557921409607
          tflite-2x2+refine@480x352: 0.5005466341972351
          tflite-2x2+coarse+refine@480x352: 0.5005466341972351
          tflite-2x2+align@480x352: 0.49702557921409607
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 28.96543965486836
          fp32-2x2+0: 27.733416638177523
          fp32-2x2+16: 23.611786342323015
          fp32-2x2+32: 18.756869351848188
          fp32-2x2+64: 13.444958216854943
          fp32-2x2+0+coarse: 20.550503603438887
          fp32-2x2+0+refine: 12.25490766732773
          fp32-2x2+0+align: 27.5230769304094
          int8-full: 21.30981366257805
          int8-2x2+0: 28.9630537441053
          int8-2x2+16: 24.66846325439588
          int8-2x2+32: 20.91097884743756
          int8-2x2+64: 14.776211469887354
          int8-2x2+0+coarse: 21.95137734794647
          int8-2x2+0+refine: 14.509204748377408
          int8-2x2+0+align: 29.239701102287334
          int8-2x2+0+coarse+refine: 12.143737208388869
          int8-2x2@480x352: 15.16692566708711
          int8-2x2+coarse@480x352: 11.552627370008697
          int8-2x2+refine@480x352: 7.384141290899321
          int8-2x2+coarse+refine@480x352: 8.093799954117934
          int8-2x2+align@480x352: 20.024491554662617
          tflite-2x2@480x352: 33.493951344046465
          tflite-2x2+coarse@480x352: 35.79285230524098
          tflite-2x2+refine@480x352: 22.296788630127704
          tflite-2x2+coarse+refine@480x352: 16.174061889144323
          tflite-2x2+align@480x352: 44.19575591095166
          dis-fast: 243.23088456593038
          dis-medium: 114.83523038828298
        int8_vs_fp32_rel:
          full: -0.048693626742791096
          2x2+0: -0.066390843450105
          2x2+16: -0.08253314697189681
          2x2+32: -0.10807992185869798
          2x2+64: -0.0682615497557607
          2x2+0+coarse: -0.066390843450105
          2x2+0+refine: -0.06594746628049085
          2x2+0+align: -0.066390843450105
        ratio_to_dis_medium:
          fp32-full: 0.9251090831768608
          fp32-2x2+0: 0.8214534724009465
          fp32-2x2+16: 0.8936517006359634
          fp32-2x2+32: 0.9658216971952941
          fp32-2x2+64: 0.9321680594645794
          fp32-2x2+0+coarse: 0.8214534724009465
          fp32-2x2+0+refine: 0.822398704853374
          fp32-2x2+0+align: 0.8214534724009465
          int8-full: 0.8800621667842811
          int8-2x2+0: 0.76691648351323
          int8-2x2+16: 0.81989581348569
          int8-2x2+32: 0.8614357636329916
          int8-2x2+64: 0.8685368230927071
          int8-2x2+0+coarse: 0.76691648351323
          int8-2x2+0+refine: 0.7681635939959367
          int8-2x2+0+align: 0.76691648351323
          int8-2x2+0+coarse+refine: 0.7681635939959367
          int8-2x2@480x352: 0.7349861939704331
          int8-2x2+coarse@480x352: 0.7349861939704331
          int8-2x2+refine@480x352: 0.7260927403144734
          int8-2x2+coarse+refine@480x352: 0.7260927403144734
          int8-2x2+align@480x352: 0.7349861939704331
          tflite-2x2@480x352: 0.8817064768539382
          tflite-2x2+coarse@480x352: 0.8817064768539382
          tflite-2x2+refine@480x352: 0.8879527086653903
          tflite-2x2+coarse+refine@480x352: 0.8879527086653903
          tflite-2x2+align@480x352: 0.8817064768539382
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.695927937825521
          fp32-2x2+0: 3.935347557067871
          fp32-2x2+16: 3.860753615697225
          fp32-2x2+32: 3.8147830963134766
          fp32-2x2+64: 3.759282032648722
          fp32-2x2+0+coarse: 3.726451873779297
          fp32-2x2+0+refine: 2.6980515321095786
          fp32-2x2+0+align: 2.651066859563192
          int8-full: 3.8556010723114014
          int8-2x2+0: 4.034667571385701
          int8-2x2+16: 3.956270456314087
          int8-2x2+32: 3.9273069699605307
          int8-2x2+64: 3.865500291188558
          int8-2x2+0+coarse: 3.730860710144043
          int8-2x2+0+refine: 2.7194719711939492
          int8-2x2+0+align: 2.683950662612915
          int8-2x2+0+coarse+refine: 2.6508129437764487
          int8-2x2@480x352: 3.6060828367869058
          int8-2x2+coarse@480x352: 3.776595115661621
          int8-2x2+refine@480x352: 2.7491407791773477
          int8-2x2+coarse+refine@480x352: 2.6060051918029785
          int8-2x2+align@480x352: 2.6780861218770347
          tflite-2x2@480x352: 3.628594716389974
          tflite-2x2+coarse@480x352: 3.8087497552235923
          tflite-2x2+refine@480x352: 2.8109883467356362
          tflite-2x2+coarse+refine@480x352: 2.6808708906173706
          tflite-2x2+align@480x352: 2.7200887203216553
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 11.000808529965292
          fp32-2x2+0: 10.887920397092758
          fp32-2x2+16: 9.693572943657982
          fp32-2x2+32: 8.346335509812848
          fp32-2x2+64: 6.940119513020798
          fp32-2x2+0+coarse: 8.118373703879229
          fp32-2x2+0+refine: 5.487568885844609
          fp32-2x2+0+align: 10.332757215599552
          int8-full: 9.913019793830616
          int8-2x2+0: 14.208710719431812
          int8-2x2+16: 11.802626843000281
          int8-2x2+32: 10.188974329400647
          int8-2x2+64: 8.271769243199858
          int8-2x2+0+coarse: 9.652046987814845
          int8-2x2+0+refine: 6.555072557884664
          int8-2x2+0+align: 13.048134686372686
          int8-2x2+0+coarse+refine: 4.955492221825133
          int8-2x2@480x352: 14.684668909289266
          int8-2x2+coarse@480x352: 11.696283860151091
          int8-2x2+refine@480x352: 7.599312989656201
          int8-2x2+coarse+refine@480x352: 6.498096639268171
          int8-2x2+align@480x352: 15.782710709614154
          tflite-2x2@480x352: 36.20812837782683
          tflite-2x2+coarse@480x352: 28.950599537389195
          tflite-2x2+refine@480x352: 20.89405435720855
          tflite-2x2+coarse+refine@480x352: 17.517183334707585
          tflite-2x2+align@480x352: 39.83299935351478
          dis-fast: 107.72614032223956
          dis-medium: 50.93554849941987
        int8_vs_fp32_rel:
          full: 0.04320244798382709
          2x2+0: 0.025237926988037358
          2x2+16: 0.024740465236762373
          2x2+32: 0.029496794655453625
          2x2+64: 0.0282549320900503
          2x2+0+coarse: 0.0011831190940015375
          2x2+0+refine: 0.007939225337042475
          2x2+0+align: 0.012403988579579363
        ratio_to_dis_medium:
          fp32-full: 1.0791594288440804
          fp32-2x2+0: 1.1490666196503097
          fp32-2x2+16: 1.127286228766353
          fp32-2x2+32: 1.1138634780319274
          fp32-2x2+64: 1.0976579412432599
          fp32-2x2+0+coarse: 1.088071992574782
          fp32-2x2+0+refine: 0.7877934308687602
          fp32-2x2+0+align: 0.7740745615502701
          int8-full: 1.1257817579349734
          int8-2x2+0: 1.178066679101435
          int8-2x2+16: 1.155175814521028
          int8-2x2+32: 1.1467188803176445
          int8-2x2+64: 1.1286721918311926
          int8-2x2+0+coarse: 1.0893593113248454
          int8-2x2+0+refine: 0.794047900435469
          int8-2x2+0+align: 0.7836761735714826
          int8-2x2+0+coarse+refine: 0.7740004216806606
          int8-2x2@480x352: 1.052925911970287
          int8-2x2+coarse@480x352: 1.1027131201022726
          int8-2x2+refine@480x352: 0.802710778721101
          int8-2x2+coarse+refine@480x352: 0.7609171828186155
          int8-2x2+align@480x352: 0.7819638094406253
          tflite-2x2@480x352: 1.0594990669514814
          tflite-2x2+coarse@480x352: 1.1121018265511327
          tflite-2x2+refine@480x352: 0.8207694061630815
          tflite-2x2+coarse+refine@480x352: 0.7827769230872761
          tflite-2x2+align@480x352: 0.7942279825819805
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
