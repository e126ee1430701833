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
    scale_max: 7.2596306800842285
    channels: 32
    fp32_max_abs_change_px: 12.947093963623047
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
  step: 380500
  samples: 3044000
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
  weight_average_of:
  - step: 378500
    samples: 3028000
  - step: 379000
    samples: 3032000
  - step: 379500
    samples: 3036000
  - step: 380000
    samples: 3040000
  - step: 380500
    samples: 3044000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report runs/s35/cand-378500-380500/flow-dev.json --eval-report runs/s35/cand-378500-380500/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 2.061460018157959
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
        epe_fp32: 2.6999273151159286
        epe_int8: 2.699126999825239
        int8_vs_fp32_px: 0.13693283684551716
        video_int8_vs_fp32_px: 0.14924373071302066
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.674747164050738
        worst_ratio: 1.0079203165864565
      percentile:
        epe_fp32: 2.6999273151159286
        epe_int8: 2.7130594961345196
        int8_vs_fp32_px: 0.11341670993715525
        video_int8_vs_fp32_px: 0.12250755363228646
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.6756745114301642
        worst_ratio: 1.0093055647416997
      percentile-99.99:
        epe_fp32: 2.6999273151159286
        epe_int8: 2.709962736815214
        int8_vs_fp32_px: 0.16965239914134145
        video_int8_vs_fp32_px: 0.0949247849427841
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.7127782649671038
        worst_ratio: 1.0647302171210997
      entropy:
        epe_fp32: 2.6999273151159286
        epe_int8: 2.699126999825239
        int8_vs_fp32_px: 0.13693283684551716
        video_int8_vs_fp32_px: 0.14924373071302066
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.674747164050738
        worst_ratio: 1.0079203165864565
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.2596306800842285
    channels: 32
    fp32_max_abs_change_px: 12.947093963623047
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 6.580352783203125e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.6999273151159286
        epe_int8: 2.7479427233338356
        int8_vs_fp32_px: 0.2644237279891968
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.7384217592577139
        video_int8_vs_fp32_px: 0.20490007102489471
        worst_ratio: 1.103035822925515
      minmax:
        epe_fp32: 2.6999273151159286
        epe_int8: 2.7679994329810143
        int8_vs_fp32_px: 0.276363730430603
        parallax_epe_fp32: 0.6694449481243888
        parallax_epe_int8: 0.7463350867231687
        video_int8_vs_fp32_px: 0.24042339622974396
        worst_ratio: 1.114856552154447
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.978273391723633
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.18209266662597656
    epe_fp32: 2.937981605529785
    int8_vs_fp32_px: 0.2877270579338074
    flow_clip_px: 41.151484459638596
    size_bytes: 5224760
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --report runs/s39/flow-dev.json
    - efn-pilot eval --data runs/heldout --report runs/s39/heldout.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 2.968754291534424
          fp32-2x2+0: 3.4759606785244412
          fp32-2x2+16: 3.2707279523213706
          fp32-2x2+32: 3.248749335606893
          fp32-2x2+64: 3.010606050491333
          fp32-2x2+0+coarse: 3.1522988080978394
          fp32-2x2+0+refine: 3.289493454827203
          fp32-2x2+0+align: 3.0183517932891846
          int8-full: 2.9797243542141385
          int8-2x2+0: 3.4761339161131115
          int8-2x2+16: 3.2716833220587835
          int8-2x2+32: 3.2518837319480047
          int8-2x2+64: 3.018969496091207
          int8-2x2+0+coarse: 3.1263942586051092
          int8-2x2+0+refine: 3.282003164291382
          int8-2x2+0+align: 3.0210516187879772
          int8-2x2+0+coarse+refine: 2.8760500484042697
          int8-2x2@480x352: 3.5395508342319064
          int8-2x2+coarse@480x352: 3.247622662120395
          int8-2x2+refine@480x352: 3.357594993379381
          int8-2x2+coarse+refine@480x352: 2.957867834303114
          int8-2x2+align@480x352: 3.0962151686350503
          tflite-2x2@480x352: 3.583862132496304
          tflite-2x2+coarse@480x352: 3.317645854420132
          tflite-2x2+refine@480x352: 3.3791716496149697
          tflite-2x2+coarse+refine@480x352: 3.0105125109354653
          tflite-2x2+align@480x352: 3.138290034400092
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 6.157740287751938
          fp32-2x2+0: 5.802999775235682
          fp32-2x2+16: 5.235088251598814
          fp32-2x2+32: 4.719168986306127
          fp32-2x2+64: 3.344639682145111
          fp32-2x2+0+coarse: 4.397057129592194
          fp32-2x2+0+refine: 2.8005342683778993
          fp32-2x2+0+align: 5.6837282805186335
          int8-full: 7.20592135922962
          int8-2x2+0: 7.734739946784341
          int8-2x2+16: 6.880590736084245
          int8-2x2+32: 5.79947095808272
          int8-2x2+64: 4.669489627720695
          int8-2x2+0+coarse: 5.59278168005284
          int8-2x2+0+refine: 3.6254417068482745
          int8-2x2+0+align: 7.5873399183830745
          int8-2x2+0+coarse+refine: 3.1930504825808157
          int8-2x2@480x352: 8.581584999870577
          int8-2x2+coarse@480x352: 6.371414105223552
          int8-2x2+refine@480x352: 4.262064225279296
          int8-2x2+coarse+refine@480x352: 3.6498761888189213
          int8-2x2+align@480x352: 8.935282109095242
          tflite-2x2@480x352: 24.58013161415064
          tflite-2x2+coarse@480x352: 21.619493588257317
          tflite-2x2+refine@480x352: 14.174971600091792
          tflite-2x2+coarse+refine@480x352: 12.26866010037108
          tflite-2x2+align@480x352: 28.012579303977663
          dis-fast: 114.44018455675584
          dis-medium: 44.870395004936185
        int8_vs_fp32_rel:
          full: 0.0036951736662735784
          2x2+0: 4.983876536365537e-05
          2x2+16: 0.00029209697392743484
          2x2+32: 0.0009648009179280516
          2x2+64: 0.002777994018350255
          2x2+0+coarse: -0.008217669411981113
          2x2+0+refine: -0.002277034637302362
          2x2+0+align: 0.000894470122666048
        ratio_to_dis_medium:
          fp32-full: 0.8026319793647574
          fp32-2x2+0: 0.9397602245338219
          fp32-2x2+16: 0.8842735344656937
          fp32-2x2+32: 0.8783313988408142
          fp32-2x2+64: 0.8139470148418493
          fp32-2x2+0+coarse: 0.8522550482226044
          fp32-2x2+0+refine: 0.8893469729994855
          fp32-2x2+0+align: 0.8160411527404345
          int8-full: 0.8055978439186151
          int8-2x2+0: 0.9398070610231505
          int8-2x2+16: 0.8845318280892353
          int8-2x2+32: 0.8791788137806609
          int8-2x2+64: 0.8162081547803339
          int8-2x2+0+coarse: 0.845251497981619
          int8-2x2+0+refine: 0.8873218991373857
          int8-2x2+0+align: 0.8167710771704269
          int8-2x2+0+coarse+refine: 0.7775684736474792
          int8-2x2@480x352: 0.9569524498012136
          int8-2x2+coarse@480x352: 0.8780267915605336
          int8-2x2+refine@480x352: 0.9077588950779774
          int8-2x2+coarse+refine@480x352: 0.7996887183677956
          int8-2x2+align@480x352: 0.8370922835976036
          tflite-2x2@480x352: 0.9689324459684927
          tflite-2x2+coarse@480x352: 0.8969582516673006
          tflite-2x2+refine@480x352: 0.9135923567261263
          tflite-2x2+coarse+refine@480x352: 0.8139217255011015
          tflite-2x2+align@480x352: 0.8484676381989598
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.0996251627802849
          fp32-2x2+0: 1.1454482227563858
          fp32-2x2+16: 1.115429863333702
          fp32-2x2+32: 1.1048183143138885
          fp32-2x2+64: 1.1026958152651787
          fp32-2x2+0+coarse: 1.0693735033273697
          fp32-2x2+0+refine: 1.0532521903514862
          fp32-2x2+0+align: 1.0212383717298508
          int8-full: 1.1452549397945404
          int8-2x2+0: 1.183516725897789
          int8-2x2+16: 1.1620021909475327
          int8-2x2+32: 1.1513788402080536
          int8-2x2+64: 1.1474419236183167
          int8-2x2+0+coarse: 1.0964203029870987
          int8-2x2+0+refine: 1.076241821050644
          int8-2x2+0+align: 1.0535413771867752
          int8-2x2+0+coarse+refine: 1.0219805985689163
          int8-2x2@480x352: 1.2482006400823593
          int8-2x2+coarse@480x352: 1.2221065908670425
          int8-2x2+refine@480x352: 1.1889258176088333
          int8-2x2+coarse+refine@480x352: 1.1840652078390121
          int8-2x2+align@480x352: 1.1751767545938492
          tflite-2x2@480x352: 1.2925170809030533
          tflite-2x2+coarse@480x352: 1.2725352197885513
          tflite-2x2+refine@480x352: 1.231705293059349
          tflite-2x2+coarse+refine@480x352: 1.2288483828306198
          tflite-2x2+align@480x352: 1.225055769085884
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 4.250871430502783
          fp32-2x2+0: 4.13228824526688
          fp32-2x2+16: 3.528399431624814
          fp32-2x2+32: 3.227133412436813
          fp32-2x2+64: 2.6030695355615485
          fp32-2x2+0+coarse: 2.9818784892805312
          fp32-2x2+0+refine: 1.929424991958354
          fp32-2x2+0+align: 4.140322587603507
          int8-full: 5.052983698510292
          int8-2x2+0: 5.204619654235472
          int8-2x2+16: 4.497597192992496
          int8-2x2+32: 3.6808416993970976
          int8-2x2+64: 3.3587192076478165
          int8-2x2+0+coarse: 4.376927622177186
          int8-2x2+0+refine: 2.6334956401465632
          int8-2x2+0+align: 5.830850836440389
          int8-2x2+0+coarse+refine: 2.3462982898263673
          int8-2x2@480x352: 11.131787850452541
          int8-2x2+coarse@480x352: 5.794608356821563
          int8-2x2+refine@480x352: 3.957911450893829
          int8-2x2+coarse+refine@480x352: 3.204047640061453
          int8-2x2+align@480x352: 8.79578373930782
          tflite-2x2@480x352: 24.46095216262533
          tflite-2x2+coarse@480x352: 19.123232033870188
          tflite-2x2+refine@480x352: 13.868667168278138
          tflite-2x2+coarse+refine@480x352: 11.403182568383512
          tflite-2x2+align@480x352: 26.54562569233648
          dis-fast: 73.03418227957688
          dis-medium: 28.126368567554653
        int8_vs_fp32_rel:
          full: 0.04149575560719755
          2x2+0: 0.03323459095322165
          2x2+16: 0.041752806827888886
          2x2+32: 0.0421431517661616
          2x2+64: 0.04057883210736347
          2x2+0+coarse: 0.025292191713720727
          2x2+0+refine: 0.0218272802181268
          2x2+0+align: 0.03163121005941753
        ratio_to_dis_medium:
          fp32-full: 1.1529518944883013
          fp32-2x2+0: 1.200997160819891
          fp32-2x2+16: 1.169523049879844
          fp32-2x2+32: 1.1583968898391666
          fp32-2x2+64: 1.1561714594087893
          fp32-2x2+0+coarse: 1.1212331695461888
          fp32-2x2+0+refine: 1.1043300474948634
          fp32-2x2+0+align: 1.070763706819014
          int8-full: 1.200794504528843
          int8-2x2+0: 1.2409118101957206
          int8-2x2+16: 1.2183539198622406
          int8-2x2+32: 1.207215385773108
          int8-2x2+64: 1.203087546947464
          int8-2x2+0+coarse: 1.1495916138261337
          int8-2x2+0+refine: 1.128434568894831
          int8-2x2+0+align: 1.1046332585534067
          int8-2x2+0+coarse+refine: 1.0715419282250038
          int8-2x2@480x352: 1.3087325948833481
          int8-2x2+coarse@480x352: 1.2813731050353683
          int8-2x2+refine@480x352: 1.2465832178233356
          int8-2x2+coarse+refine@480x352: 1.2414868909729075
          int8-2x2+align@480x352: 1.2321673888780569
          tflite-2x2@480x352: 1.3551981780026088
          tflite-2x2+coarse@480x352: 1.3342472890932302
          tflite-2x2+refine@480x352: 1.2914372998645112
          tflite-2x2+coarse+refine@480x352: 1.288441842710486
          tflite-2x2+align@480x352: 1.2844653047500418
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.692349374294281
          fp32-2x2+0: 0.6400110721588135
          fp32-2x2+16: 0.6618411540985107
          fp32-2x2+32: 0.6759505271911621
          fp32-2x2+64: 0.6892522573471069
          fp32-2x2+0+coarse: 0.6400110721588135
          fp32-2x2+0+refine: 0.640634298324585
          fp32-2x2+0+align: 0.6400110721588135
          int8-full: 0.6636960506439209
          int8-2x2+0: 0.6185269951820374
          int8-2x2+16: 0.636434018611908
          int8-2x2+32: 0.647227942943573
          int8-2x2+64: 0.6614075303077698
          int8-2x2+0+coarse: 0.6185269951820374
          int8-2x2+0+refine: 0.618893027305603
          int8-2x2+0+align: 0.6185269951820374
          int8-2x2+0+coarse+refine: 0.618893027305603
          int8-2x2@480x352: 0.48847973346710205
          int8-2x2+coarse@480x352: 0.48847973346710205
          int8-2x2+refine@480x352: 0.48059403896331787
          int8-2x2+coarse+refine@480x352: 0.48059403896331787
          int8-2x2+align@480x352: 0.48847973346710205
          tflite-2x2@480x352: 0.5377232432365417
          tflite-2x2+coarse@480x352: 0.5377232432365417
          tflite-2x2+refine@480x352: 0.5300502181053162
          tflite-2x2+coarse+refine@480x352: 0.5300502181053162
          tflite-2x2+align@480x352: 0.5377232432365417
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 19.175508733423257
          fp32-2x2+0: 16.931119751954558
          fp32-2x2+16: 12.16893396013924
          fp32-2x2+32: 7.734317590215198
          fp32-2x2+64: 5.201228509368601
          fp32-2x2+0+coarse: 8.498931327379253
          fp32-2x2+0+refine: 5.6359749057557496
          fp32-2x2+0+align: 11.178669774519511
          int8-full: 20.806341872892187
          int8-2x2+0: 17.939121760524117
          int8-2x2+16: 14.44437355465992
          int8-2x2+32: 13.567581609656672
          int8-2x2+64: 10.210653021399532
          int8-2x2+0+coarse: 14.024194709010246
          int8-2x2+0+refine: 8.420667372747545
          int8-2x2+0+align: 18.506772544174027
          int8-2x2+0+coarse+refine: 7.758413733967805
          int8-2x2@480x352: 9.768046979620188
          int8-2x2+coarse@480x352: 7.039516983263176
          int8-2x2+refine@480x352: 4.612874622560186
          int8-2x2+coarse+refine@480x352: 3.821210249583031
          int8-2x2+align@480x352: 9.30392118224504
          tflite-2x2@480x352: 32.19402333407052
          tflite-2x2+coarse@480x352: 22.756598742292457
          tflite-2x2+refine@480x352: 14.431131853582858
          tflite-2x2+coarse+refine@480x352: 12.734655284781885
          tflite-2x2+align@480x352: 30.79724204538289
          dis-fast: 336.58372233581827
          dis-medium: 120.21188547052009
        int8_vs_fp32_rel:
          full: -0.04138564244326319
          2x2+0: -0.03356828953647387
          2x2+16: -0.03838857002056584
          2x2+32: -0.04249213972351297
          2x2+64: -0.040398456069639786
          2x2+0+coarse: -0.03356828953647387
          2x2+0+refine: -0.03393710120710156
          2x2+0+align: -0.03356828953647387
        ratio_to_dis_medium:
          fp32-full: 1.228204247608925
          fp32-2x2+0: 1.1353578793126529
          fp32-2x2+16: 1.1740837023717356
          fp32-2x2+32: 1.1991132504682547
          fp32-2x2+64: 1.2227100674578444
          fp32-2x2+0+coarse: 1.1353578793126529
          fp32-2x2+0+refine: 1.136463461338782
          fp32-2x2+0+align: 1.1353578793126529
          int8-full: 1.177374225770085
          int8-2x2+0: 1.0972458572923687
          int8-2x2+16: 1.129012307953233
          int8-2x2+32: 1.1481603626850416
          int8-2x2+64: 1.1733144685117423
          int8-2x2+0+coarse: 1.0972458572923687
          int8-2x2+0+refine: 1.0978951858331547
          int8-2x2+0+align: 1.0972458572923687
          int8-2x2+0+coarse+refine: 1.0978951858331547
          int8-2x2@480x352: 0.8665464370885128
          int8-2x2+coarse@480x352: 0.8665464370885128
          int8-2x2+refine@480x352: 0.8525574831810057
          int8-2x2+coarse+refine@480x352: 0.8525574831810057
          int8-2x2+align@480x352: 0.8665464370885128
          tflite-2x2@480x352: 0.9539027489616136
          tflite-2x2+coarse@480x352: 0.9539027489616136
          tflite-2x2+refine@480x352: 0.9402910632894956
          tflite-2x2+coarse+refine@480x352: 0.9402910632894956
          tflite-2x2+align@480x352: 0.9539027489616136
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.5955355167388916
          fp32-2x2+0: 3.847223917643229
          fp32-2x2+16: 3.798130671183268
          fp32-2x2+32: 3.765895207722982
          fp32-2x2+64: 3.6821107864379883
          fp32-2x2+0+coarse: 3.746331294377645
          fp32-2x2+0+refine: 2.843509078025818
          fp32-2x2+0+align: 2.7665961186091104
          int8-full: 3.826047341028849
          int8-2x2+0: 3.997675657272339
          int8-2x2+16: 3.9463706016540527
          int8-2x2+32: 3.9413556257883706
          int8-2x2+64: 3.8553220431009927
          int8-2x2+0+coarse: 3.760174830754598
          int8-2x2+0+refine: 2.8538392384847007
          int8-2x2+0+align: 2.806146820386251
          int8-2x2+0+coarse+refine: 2.7194906075795493
          int8-2x2@480x352: 3.696798324584961
          int8-2x2+coarse@480x352: 3.7569236755371094
          int8-2x2+refine@480x352: 2.874067187309265
          int8-2x2+coarse+refine@480x352: 2.660352269808451
          int8-2x2+align@480x352: 2.76999040444692
          tflite-2x2@480x352: 3.687713702519735
          tflite-2x2+coarse@480x352: 3.816980520884196
          tflite-2x2+refine@480x352: 2.887434164683024
          tflite-2x2+coarse+refine@480x352: 2.712673465410868
          tflite-2x2+align@480x352: 2.788073499997457
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 7.25609837094231
          fp32-2x2+0: 6.732534870407917
          fp32-2x2+16: 6.402346734952762
          fp32-2x2+32: 5.3662437286111695
          fp32-2x2+64: 4.187761468122599
          fp32-2x2+0+coarse: 5.417319124820134
          fp32-2x2+0+refine: 3.867943369565247
          fp32-2x2+0+align: 7.503392809127483
          int8-full: 6.8589170512565705
          int8-2x2+0: 7.175379327563947
          int8-2x2+16: 6.218143157160074
          int8-2x2+32: 5.377616354879801
          int8-2x2+64: 4.6876418963850925
          int8-2x2+0+coarse: 7.2177005213098555
          int8-2x2+0+refine: 5.078752129340156
          int8-2x2+0+align: 10.02574876293608
          int8-2x2+0+coarse+refine: 2.922623592983415
          int8-2x2@480x352: 8.226686770788188
          int8-2x2+coarse@480x352: 5.480162914502938
          int8-2x2+refine@480x352: 3.6431560115024597
          int8-2x2+coarse+refine@480x352: 3.0664465606759768
          int8-2x2+align@480x352: 6.730850788401268
          tflite-2x2@480x352: 22.817434957184176
          tflite-2x2+coarse@480x352: 21.66120049882771
          tflite-2x2+refine@480x352: 15.064475427575447
          tflite-2x2+coarse+refine@480x352: 12.707521180654899
          tflite-2x2+align@480x352: 28.52771541725984
          dis-fast: 115.06005751401351
          dis-medium: 39.378790651616384
        int8_vs_fp32_rel:
          full: 0.06411056801325357
          2x2+0: 0.039106572128319236
          2x2+16: 0.03902970784957276
          2x2+32: 0.046591954472222134
          2x2+64: 0.04704129416773091
          2x2+0+coarse: 0.0036952248184054064
          2x2+0+refine: 0.0036328916755401348
          2x2+0+align: 0.01429579891011503
        ratio_to_dis_medium:
          fp32-full: 1.0498462415680692
          fp32-2x2+0: 1.1233357455670043
          fp32-2x2+16: 1.1090012020637012
          fp32-2x2+32: 1.0995888961633884
          fp32-2x2+64: 1.0751250132790424
          fp32-2x2+0+coarse: 1.0938765062286078
          fp32-2x2+0+refine: 0.8302650062924909
          fp32-2x2+0+align: 0.8078074944710685
          int8-full: 1.1171524804415776
          int8-2x2+0: 1.1672655559253395
          int8-2x2+16: 1.1522851949850725
          int8-2x2+32: 1.1508208919515939
          int8-2x2+64: 1.1257002852957874
          int8-2x2+0+coarse: 1.0979186258426943
          int8-2x2+0+refine: 0.8332812691223432
          int8-2x2+0+align: 0.8193557479701108
          int8-2x2+0+coarse+refine: 0.7940533420002339
          int8-2x2@480x352: 1.0794135696428167
          int8-2x2+coarse@480x352: 1.0969693338471223
          int8-2x2+refine@480x352: 0.8391875481590084
          int8-2x2+coarse+refine@480x352: 0.7767857718837574
          int8-2x2+align@480x352: 0.8087985786122326
          tflite-2x2@480x352: 1.07676098665849
          tflite-2x2+coarse@480x352: 1.1145050953698619
          tflite-2x2+refine@480x352: 0.8430905191883961
          tflite-2x2+coarse+refine@480x352: 0.7920628315322643
          tflite-2x2+align@480x352: 0.8140785903966431
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
