# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-21'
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
    scale_max: 7.55586576461792
    channels: 32
    fp32_max_abs_change_px: 10.791699409484863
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
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: models/shipped-fp16.pt
  step: 240500
  samples: 1924000
  params: 3765816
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
  weight_average_of:
  - step: 238500
    samples: 1908000
  - step: 239000
    samples: 1912000
  - step: 239500
    samples: 1916000
  - step: 240000
    samples: 1920000
  - step: 240500
    samples: 1924000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/eval/flow-dev.json --eval-report results/eval/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 2.4991469383239746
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
        epe_fp32: 2.7293498627841473
        epe_int8: 2.7302213720977306
        int8_vs_fp32_px: 0.16831569839268923
        video_int8_vs_fp32_px: 0.16073102758012034
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.7582178140679995
        worst_ratio: 1.0071136119330408
      percentile:
        epe_fp32: 2.7293498627841473
        epe_int8: 2.728226885199547
        int8_vs_fp32_px: 0.12768211029469967
        video_int8_vs_fp32_px: 0.13447716205634855
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.761882151166598
        worst_ratio: 1.0119808198807279
      percentile-99.99:
        epe_fp32: 2.7293498627841473
        epe_int8: 2.723420847207308
        int8_vs_fp32_px: 0.18297324143350124
        video_int8_vs_fp32_px: 0.13004034080288626
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.8011930299301943
        worst_ratio: 1.0641960545603983
      entropy:
        epe_fp32: 2.7293498627841473
        epe_int8: 2.7302213720977306
        int8_vs_fp32_px: 0.16831569839268923
        video_int8_vs_fp32_px: 0.16073102758012034
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.7582178140679995
        worst_ratio: 1.0071136119330408
    size_bytes: 3854687
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.55586576461792
    channels: 32
    fp32_max_abs_change_px: 10.791699409484863
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 3.0517578125e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.7293498627841473
        epe_int8: 2.7737295106053352
        int8_vs_fp32_px: 0.2613629996776581
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.8242433021465937
        video_int8_vs_fp32_px: 0.2585297226905823
        worst_ratio: 1.0948129069703258
      minmax:
        epe_fp32: 2.7293498627841473
        epe_int8: 2.7763621881604195
        int8_vs_fp32_px: 0.313119113445282
        parallax_epe_fp32: 0.752862244223555
        parallax_epe_int8: 0.8219262628505627
        video_int8_vs_fp32_px: 0.284910649061203
        worst_ratio: 1.0917352665204179
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 3.047029495239258
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.19279861450195312
    epe_fp32: 3.008449077606201
    int8_vs_fp32_px: 0.26721981167793274
    flow_clip_px: 46.27040505409241
    size_bytes: 3855096
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s26/cand --report runs/s26/cand/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s26/cand --report runs/s26/cand/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.266449146800571
          fp32-2x2+0: 3.634678363800049
          fp32-2x2+16: 3.4786890612708197
          fp32-2x2+32: 3.4064570400449963
          fp32-2x2+64: 3.2779200077056885
          int8-full: 3.2784030437469482
          int8-2x2+0: 3.655572493871053
          int8-2x2+16: 3.4919850826263428
          int8-2x2+32: 3.4172965023252697
          int8-2x2+64: 3.2894443008634777
          int8-2x2@480x352: 3.696330534087287
          tflite-2x2@480x352: 3.7040470838546753
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 7.486530533716308
          fp32-2x2+0: 7.434126404172034
          fp32-2x2+16: 6.542848184038206
          fp32-2x2+32: 6.028763936095952
          fp32-2x2+64: 4.457897368248416
          int8-full: 8.783718602281333
          int8-2x2+0: 9.58304031857718
          int8-2x2+16: 7.676540118274547
          int8-2x2+32: 6.680802591717745
          int8-2x2+64: 5.527682533709548
          int8-2x2@480x352: 10.237373653014476
          tflite-2x2@480x352: 9.205410552877613
          dis-fast: 80.42526233453745
          dis-medium: 37.74874219099301
        int8_vs_fp32_rel:
          full: 0.0036595998924660754
          2x2+0: 0.005748549934734695
          2x2+16: 0.0038221356152670504
          2x2+32: 0.0031820340467673294
          2x2+64: 0.0035157334927936306
        ratio_to_dis_medium:
          fp32-full: 0.8831167172261298
          fp32-2x2+0: 0.9826711148881428
          fp32-2x2+16: 0.9404978696971266
          fp32-2x2+32: 0.9209692309224994
          fp32-2x2+64: 0.88621797751552
          int8-full: 0.8863485710695256
          int8-2x2+0: 0.9883200488614987
          int8-2x2+16: 0.9440925801009787
          int8-2x2+32: 0.92389978637132
          int8-2x2+64: 0.8893336837409871
          int8-2x2@480x352: 0.9993393866986074
          tflite-2x2@480x352: 1.0014256319737138
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.2567138820886612
          fp32-2x2+0: 1.297749176621437
          fp32-2x2+16: 1.27517469227314
          fp32-2x2+32: 1.2606360763311386
          fp32-2x2+64: 1.2583941966295242
          int8-full: 1.3096836656332016
          int8-2x2+0: 1.344584122300148
          int8-2x2+16: 1.3326012939214706
          int8-2x2+32: 1.3151348382234573
          int8-2x2+64: 1.311944156885147
          int8-2x2@480x352: 1.4427851438522339
          tflite-2x2@480x352: 1.5168130993843079
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 4.830813580166833
          fp32-2x2+0: 4.7694017106427
          fp32-2x2+16: 4.108194368199007
          fp32-2x2+32: 3.4551487874415883
          fp32-2x2+64: 2.8920226520138224
          int8-full: 5.4762459978237255
          int8-2x2+0: 5.816034910314614
          int8-2x2+16: 5.114770056783124
          int8-2x2+32: 4.590410622341481
          int8-2x2+64: 3.8738835178383333
          int8-2x2@480x352: 11.110882319527606
          tflite-2x2@480x352: 10.257268053324685
          dis-fast: 51.9164301231028
          dis-medium: 23.980331140581907
        int8_vs_fp32_rel:
          full: 0.042149437751498785
          2x2+0: 0.036089366514291406
          2x2+16: 0.04503430157162343
          2x2+32: 0.04323116156641167
          2x2+64: 0.04255420153641106
        ratio_to_dis_medium:
          fp32-full: 1.3176586897306015
          fp32-2x2+0: 1.3606840061509957
          fp32-2x2+16: 1.337014763778751
          fp32-2x2+32: 1.3217710922432737
          fp32-2x2+64: 1.3194204917507788
          int8-full: 1.3731972626511229
          int8-2x2+0: 1.4097902299591134
          int8-2x2+16: 1.397226289856476
          int8-2x2+32: 1.3789127918858552
          int8-2x2+64: 1.3755673772680121
          int8-2x2@480x352: 1.5127535466159427
          tflite-2x2@480x352: 1.59037151541542
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.63559490442276
          fp32-2x2+0: 0.6856018900871277
          fp32-2x2+16: 0.6742509603500366
          fp32-2x2+32: 0.6467555165290833
          fp32-2x2+64: 0.6410478353500366
          int8-full: 0.6796337962150574
          int8-2x2+0: 0.7282586097717285
          int8-2x2+16: 0.7235968112945557
          int8-2x2+32: 0.6950616240501404
          int8-2x2+64: 0.6891952753067017
          int8-2x2@480x352: 0.5401142239570618
          tflite-2x2@480x352: 0.551776111125946
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 11.774073612305116
          fp32-2x2+0: 11.265406499528174
          fp32-2x2+16: 13.224822081138418
          fp32-2x2+32: 13.84320688299221
          fp32-2x2+64: 9.804914748816746
          int8-full: 21.99098360874517
          int8-2x2+0: 22.559531840892593
          int8-2x2+16: 21.606242648232396
          int8-2x2+32: 16.80594933282722
          int8-2x2+64: 10.357371362954558
          int8-2x2@480x352: 12.210034274561112
          tflite-2x2@480x352: 11.110895065838172
          dis-fast: 235.66286069748938
          dis-medium: 105.69138601268297
        int8_vs_fp32_rel:
          full: 0.06928767283352119
          2x2+0: 0.06221791436307144
          2x2+16: 0.07318617821308138
          2x2+32: 0.07468990412373994
          2x2+64: 0.07510740587771378
        ratio_to_dis_medium:
          fp32-full: 1.1275237479146096
          fp32-2x2+0: 1.216234440064364
          fp32-2x2+16: 1.196098276683533
          fp32-2x2+32: 1.147322294289948
          fp32-2x2+64: 1.137197061960175
          int8-full: 1.2056472444721427
          int8-2x2+0: 1.2919060103017068
          int8-2x2+16: 1.2836361383212536
          int8-2x2+32: 1.2330156864494934
          int8-2x2+64: 1.2226089832557614
          int8-2x2@480x352: 0.9581442674578021
          tflite-2x2@480x352: 0.978832058748954
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.9064505894978843
          fp32-2x2+0: 4.2098493576049805
          fp32-2x2+16: 4.099690198898315
          fp32-2x2+32: 4.029205163319905
          fp32-2x2+64: 3.9540565808614097
          int8-full: 3.9460652669270835
          int8-2x2+0: 4.195490996042888
          int8-2x2+16: 4.1017165184021
          int8-2x2+32: 4.046826998392741
          int8-2x2+64: 3.98321000734965
          int8-2x2@480x352: 3.8339411417643228
          tflite-2x2@480x352: 3.8476928075154624
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 6.586202315806381
          fp32-2x2+0: 7.821606835331708
          fp32-2x2+16: 6.658227348711556
          fp32-2x2+32: 6.185031781870081
          fp32-2x2+64: 4.643886899890361
          int8-full: 8.345249074040186
          int8-2x2+0: 10.078656963364544
          int8-2x2+16: 8.967652726051007
          int8-2x2+32: 7.324199009009279
          int8-2x2+64: 6.159038924837799
          int8-2x2@480x352: 12.023149805484856
          tflite-2x2@480x352: 9.140889842277337
          dis-fast: 94.76363028814515
          dis-medium: 42.24787776201753
        int8_vs_fp32_rel:
          full: 0.010140836680668498
          2x2+0: -0.003410659228495862
          2x2+16: 0.0004942616162383929
          2x2+32: 0.004373526380154885
          2x2+64: 0.007373042315415996
        ratio_to_dis_medium:
          fp32-full: 1.1406291080043167
          fp32-2x2+0: 1.22921731827529
          fp32-2x2+16: 1.1970523797830717
          fp32-2x2+32: 1.176471732103668
          fp32-2x2+64: 1.1545293937549215
          int8-full: 1.152196041501805
          int8-2x2+0: 1.2250248768848875
          int8-2x2+16: 1.1976440368270254
          int8-2x2+32: 1.18161706225953
          int8-2x2+64: 1.163041787829468
          int8-2x2@480x352: 1.1194573602001678
          tflite-2x2@480x352: 1.1234726548723866
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
