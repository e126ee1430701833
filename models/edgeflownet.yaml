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
    scale_max: 7.304421901702881
    channels: 32
    fp32_max_abs_change_px: 13.833837509155273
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
  step: 309000
  samples: 2472000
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
  - step: 307000
    samples: 2456000
  - step: 307500
    samples: 2460000
  - step: 308000
    samples: 2464000
  - step: 308500
    samples: 2468000
  - step: 309000
    samples: 2472000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report runs/s32/cand-307000-309000/flow-dev.json --eval-report runs/s32/cand-307000-309000/heldout-stereo.json
  fp32_onnx_vs_torch_max_abs_px: 1.8592948913574219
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
        epe_fp32: 2.780804358422756
        epe_int8: 2.7881454676389694
        int8_vs_fp32_px: 0.14765102230012417
        video_int8_vs_fp32_px: 0.1553697923029011
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7143348225702842
        worst_ratio: 1.0073325972242715
      percentile:
        epe_fp32: 2.780804358422756
        epe_int8: 2.7934599928557873
        int8_vs_fp32_px: 0.11123316828161478
        video_int8_vs_fp32_px: 0.12921870161186566
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7103442953278621
        worst_ratio: 1.0045510696912923
      percentile-99.99:
        epe_fp32: 2.780804358422756
        epe_int8: 2.776853486895561
        int8_vs_fp32_px: 0.15907998848706484
        video_int8_vs_fp32_px: 0.10623697733337228
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7511564427986741
        worst_ratio: 1.0592572929925788
      entropy:
        epe_fp32: 2.780804358422756
        epe_int8: 2.7881454676389694
        int8_vs_fp32_px: 0.14765102230012417
        video_int8_vs_fp32_px: 0.1553697923029011
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7143348225702842
        worst_ratio: 1.0073325972242715
    size_bytes: 5220118
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.304421901702881
    channels: 32
    fp32_max_abs_change_px: 13.833837509155273
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 6.103515625e-05
    calibration: percentile-99.9999
    calibration_scores:
      percentile-99.9999:
        epe_fp32: 2.780804358422756
        epe_int8: 2.841220296919346
        int8_vs_fp32_px: 0.26108402013778687
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7749411246428887
        video_int8_vs_fp32_px: 0.2267400622367859
        worst_ratio: 1.0927977065063386
      minmax:
        epe_fp32: 2.780804358422756
        epe_int8: 2.844694845378399
        int8_vs_fp32_px: 0.2933914065361023
        parallax_epe_fp32: 0.7091350210830569
        parallax_epe_int8: 0.7801252907762924
        video_int8_vs_fp32_px: 0.2521483600139618
        worst_ratio: 1.100108255244273
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 3.115550994873047
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.1760234832763672
    epe_fp32: 3.059558153152466
    int8_vs_fp32_px: 0.2769651412963867
    flow_clip_px: 42.244462966918945
    size_bytes: 5224760
  eval:
    command:
    - efn-pilot eval --data ../shared/data/flow-dev --models-dir runs/s32/cand-307000-309000 --report runs/s32/cand-307000-309000/flow-dev.json
    - efn-pilot eval --data runs/heldout --models-dir runs/s32/cand-307000-309000 --report runs/s32/cand-307000-309000/heldout-stereo.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.13107701142629
          fp32-2x2+0: 3.504203862614102
          fp32-2x2+16: 3.3645503918329873
          fp32-2x2+32: 3.3205699258380466
          fp32-2x2+64: 3.1641677485571966
          fp32-2x2+0+coarse: 3.131410664982266
          fp32-2x2+0+refine: 3.2421364651785956
          int8-full: 3.1487647427452936
          int8-2x2+0: 3.5288043949339123
          int8-2x2+16: 3.38097001446618
          int8-2x2+32: 3.330419990751478
          int8-2x2+64: 3.1830688979890613
          int8-2x2+0+coarse: 3.1627543105019464
          int8-2x2+0+refine: 3.231516374482049
          int8-2x2+0+coarse+refine: 2.9298541810777454
          int8-2x2@480x352: 3.5362466308805676
          int8-2x2+coarse@480x352: 3.2582930856280856
          int8-2x2+refine@480x352: 3.3283535639444985
          int8-2x2+coarse+refine@480x352: 3.0412910249498157
          tflite-2x2@480x352: 3.6084576977623835
          tflite-2x2+coarse@480x352: 3.304577430089315
          tflite-2x2+refine@480x352: 3.3643896447287664
          tflite-2x2+coarse+refine@480x352: 3.104979462093777
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 19.665592843254597
          fp32-2x2+0: 18.164215002525623
          fp32-2x2+16: 18.197588690195108
          fp32-2x2+32: 14.838215352144365
          fp32-2x2+64: 12.11093250854693
          fp32-2x2+0+coarse: 15.674025085100773
          fp32-2x2+0+refine: 9.897011924755551
          int8-full: 17.91642375328614
          int8-2x2+0: 24.948689070341484
          int8-2x2+16: 19.046235263003997
          int8-2x2+32: 17.205819858096945
          int8-2x2+64: 13.94774464754934
          int8-2x2+0+coarse: 20.78631752208085
          int8-2x2+0+refine: 13.091807179301579
          int8-2x2+0+coarse+refine: 11.460581465658374
          int8-2x2@480x352: 30.93672111964996
          int8-2x2+coarse@480x352: 22.74748254452392
          int8-2x2+refine@480x352: 14.700512774449003
          int8-2x2+coarse+refine@480x352: 12.632746727285314
          tflite-2x2@480x352: 49.29367638861081
          tflite-2x2+coarse@480x352: 48.58418216564506
          tflite-2x2+refine@480x352: 38.766826724688656
          tflite-2x2+coarse+refine@480x352: 29.496998404046234
          dis-fast: 190.17875093241742
          dis-medium: 91.32541395248133
        int8_vs_fp32_rel:
          full: 0.005649088557852605
          2x2+0: 0.007020291422616791
          2x2+16: 0.0048801832996911085
          2x2+32: 0.0029663778006258044
          2x2+64: 0.0059734979096741315
          2x2+0+coarse: 0.010009433087198738
          2x2+0+refine: -0.003275645800418692
        ratio_to_dis_medium:
          fp32-full: 0.8465175263546838
          fp32-2x2+0: 0.9473960476849965
          fp32-2x2+16: 0.9096393555943656
          fp32-2x2+32: 0.8977488031914388
          fp32-2x2+64: 0.8554639332425004
          fp32-2x2+0+coarse: 0.8466077328816499
          fp32-2x2+0+refine: 0.8765435441516329
          int8-full: 0.8512995788268357
          int8-2x2+0: 0.9540470440323805
          int8-2x2+16: 0.9140785623862789
          int8-2x2+32: 0.9004118653117643
          int8-2x2+64: 0.860574045259526
          int8-2x2+0+coarse: 0.8550817963350338
          int8-2x2+0+refine: 0.8736722979723485
          int8-2x2+0+coarse+refine: 0.7921149511477762
          int8-2x2@480x352: 0.9560591258627283
          int8-2x2+coarse@480x352: 0.8809116457113335
          int8-2x2+refine@480x352: 0.8998531864601571
          int8-2x2+coarse+refine@480x352: 0.8222430000827293
          tflite-2x2@480x352: 0.9755820994239509
          tflite-2x2+coarse@480x352: 0.8934250743620137
          tflite-2x2+refine@480x352: 0.9095958960305998
          tflite-2x2+coarse+refine@480x352: 0.8394617967050274
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.1505014896392822
          fp32-2x2+0: 1.1974565982818604
          fp32-2x2+16: 1.1686319708824158
          fp32-2x2+32: 1.1596460789442062
          fp32-2x2+64: 1.1534793078899384
          fp32-2x2+0+coarse: 1.1340502202510834
          fp32-2x2+0+refine: 1.0986428260803223
          int8-full: 1.1771448254585266
          int8-2x2+0: 1.230357900261879
          int8-2x2+16: 1.198900729417801
          int8-2x2+32: 1.1892003566026688
          int8-2x2+64: 1.1798845380544662
          int8-2x2+0+coarse: 1.1675263494253159
          int8-2x2+0+refine: 1.1225325465202332
          int8-2x2+0+coarse+refine: 1.0836670994758606
          int8-2x2@480x352: 1.349445328116417
          int8-2x2+coarse@480x352: 1.3294379264116287
          int8-2x2+refine@480x352: 1.2870008051395416
          int8-2x2+coarse+refine@480x352: 1.2811479568481445
          tflite-2x2@480x352: 1.3591650277376175
          tflite-2x2+coarse@480x352: 1.3345889896154404
          tflite-2x2+refine@480x352: 1.3003297299146652
          tflite-2x2+coarse+refine@480x352: 1.2937676757574081
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 13.945918349263435
          fp32-2x2+0: 13.676738549874617
          fp32-2x2+16: 11.99386942964048
          fp32-2x2+32: 11.125530509492407
          fp32-2x2+64: 8.383136938562366
          fp32-2x2+0+coarse: 10.219090452409356
          fp32-2x2+0+refine: 6.460299150518479
          int8-full: 15.572893039183292
          int8-2x2+0: 17.270774317228323
          int8-2x2+16: 15.194112017128278
          int8-2x2+32: 13.300776004220339
          int8-2x2+64: 10.572853484007812
          int8-2x2+0+coarse: 12.64529419304887
          int8-2x2+0+refine: 7.99713162088133
          int8-2x2+0+coarse+refine: 6.928441872823965
          int8-2x2@480x352: 28.212799157194258
          int8-2x2+coarse@480x352: 20.223954408658226
          int8-2x2+refine@480x352: 13.548595036937021
          int8-2x2+coarse+refine@480x352: 11.731873234583945
          tflite-2x2@480x352: 54.290948944056325
          tflite-2x2+coarse@480x352: 49.190609715170226
          tflite-2x2+refine@480x352: 39.25237223504717
          tflite-2x2+coarse+refine@480x352: 29.219914482550415
          dis-fast: 133.99133349832337
          dis-medium: 62.023572704355914
        int8_vs_fp32_rel:
          full: 0.023158019402128627
          2x2+0: 0.0274759870438947
          2x2+16: 0.025901018703544165
          2x2+32: 0.025485601335685164
          2x2+64: 0.022891810875074147
          2x2+0+coarse: 0.029519088816737527
          2x2+0+refine: 0.021744756232690586
        ratio_to_dis_medium:
          fp32-full: 1.2062954877618277
          fp32-2x2+0: 1.2555277018814874
          fp32-2x2+16: 1.2253052134436255
          fp32-2x2+32: 1.2158835473300285
          fp32-2x2+64: 1.2094177164173228
          fp32-2x2+0+coarse: 1.1890464079391145
          fp32-2x2+0+refine: 1.1519219190043066
          int8-full: 1.2342309020721165
          int8-2x2+0: 1.290024564751634
          int8-2x2+16: 1.257041866694579
          int8-2x2+32: 1.2468710706879
          int8-2x2+64: 1.2371034780505121
          int8-2x2+0+coarse: 1.224145974462292
          int8-2x2+0+refine: 1.1769701803321484
          int8-2x2+0+coarse+refine: 1.1362199389620375
          int8-2x2@480x352: 1.4148871817614839
          int8-2x2+coarse@480x352: 1.393909513661383
          int8-2x2+refine@480x352: 1.3494143883919927
          int8-2x2+coarse+refine@480x352: 1.3432777040434305
          tflite-2x2@480x352: 1.4250782418348877
          tflite-2x2+coarse@480x352: 1.3993103795932318
          tflite-2x2+refine@480x352: 1.3633897043370329
          tflite-2x2+coarse+refine@480x352: 1.3565094209200772
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.5569210052490234
          fp32-2x2+0: 0.5813126564025879
          fp32-2x2+16: 0.5616552233695984
          fp32-2x2+32: 0.5606736540794373
          fp32-2x2+64: 0.5637792944908142
          fp32-2x2+0+coarse: 0.5813126564025879
          fp32-2x2+0+refine: 0.5819761157035828
          int8-full: 0.5767702460289001
          int8-2x2+0: 0.5750306844711304
          int8-2x2+16: 0.5817775726318359
          int8-2x2+32: 0.587799608707428
          int8-2x2+64: 0.586535632610321
          int8-2x2+0+coarse: 0.5750306844711304
          int8-2x2+0+refine: 0.5757880806922913
          int8-2x2+0+coarse+refine: 0.5757880806922913
          int8-2x2@480x352: 0.47653985023498535
          int8-2x2+coarse@480x352: 0.47653985023498535
          int8-2x2+refine@480x352: 0.4721847474575043
          int8-2x2+coarse+refine@480x352: 0.4721847474575043
          tflite-2x2@480x352: 0.5347138047218323
          tflite-2x2+coarse@480x352: 0.5347138047218323
          tflite-2x2+refine@480x352: 0.5331562161445618
          tflite-2x2+coarse+refine@480x352: 0.5331562161445618
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 49.80684656069285
          fp32-2x2+0: 49.12489646254562
          fp32-2x2+16: 40.99711544333513
          fp32-2x2+32: 32.9815357825192
          fp32-2x2+64: 24.12190070207465
          fp32-2x2+0+coarse: 31.127066568627573
          fp32-2x2+0+refine: 23.621941968206507
          int8-full: 35.3770902426347
          int8-2x2+0: 57.72321624902162
          int8-2x2+16: 48.39933243261574
          int8-2x2+32: 40.8643847149421
          int8-2x2+64: 30.088493871569394
          int8-2x2+0+coarse: 44.53708951325801
          int8-2x2+0+refine: 27.724673476284018
          int8-2x2+0+coarse+refine: 18.370877896529137
          int8-2x2@480x352: 27.90787420813488
          int8-2x2+coarse@480x352: 21.974496881996764
          int8-2x2+refine@480x352: 14.183433091658161
          int8-2x2+coarse+refine@480x352: 12.2139437872497
          tflite-2x2@480x352: 78.3381102671076
          tflite-2x2+coarse@480x352: 63.783214632512134
          tflite-2x2+refine@480x352: 41.1433405140754
          tflite-2x2+coarse+refine@480x352: 30.92940989893136
          dis-fast: 440.18540655699525
          dis-medium: 211.49625984467073
        int8_vs_fp32_rel:
          full: 0.03564103453235932
          2x2+0: -0.010806528745362361
          2x2+16: 0.03582687105002849
          2x2+32: 0.04838100458372433
          2x2+64: 0.04036391251306873
          2x2+0+coarse: -0.010806528745362361
          2x2+0+refine: -0.010632798914454504
        ratio_to_dis_medium:
          fp32-full: 0.9879589259782381
          fp32-2x2+0: 1.03122888572008
          fp32-2x2+16: 0.9963572679435561
          fp32-2x2+32: 0.9946159973997252
          fp32-2x2+64: 1.0001252978864732
          fp32-2x2+0+coarse: 1.03122888572008
          fp32-2x2+0+refine: 1.032405839960023
          int8-full: 1.0231708041755812
          int8-2x2+0: 1.020084881123498
          int8-2x2+16: 1.0320536313019286
          int8-2x2+32: 1.0427365185289668
          int8-2x2+64: 1.0404942679124696
          int8-2x2+0+coarse: 1.020084881123498
          int8-2x2+0+refine: 1.0214284762656196
          int8-2x2+0+coarse+refine: 1.0214284762656196
          int8-2x2@480x352: 0.8453654902340607
          int8-2x2+coarse@480x352: 0.8453654902340607
          int8-2x2+refine@480x352: 0.837639685996095
          int8-2x2+coarse+refine@480x352: 0.837639685996095
          tflite-2x2@480x352: 0.9485641073683405
          tflite-2x2+coarse@480x352: 0.9485641073683405
          tflite-2x2+refine@480x352: 0.9458009981959219
          tflite-2x2+coarse+refine@480x352: 0.9458009981959219
          dis-fast: 1.086367251594561
          dis-medium: 1.0
      MiddleburyStereo:
        pairs: 3
        epe:
          fp32-full: 3.754941463470459
          fp32-2x2+0: 3.920692761739095
          fp32-2x2+16: 3.8602515856424966
          fp32-2x2+32: 3.8460934162139893
          fp32-2x2+64: 3.8267608483632407
          fp32-2x2+0+coarse: 3.6922404766082764
          fp32-2x2+0+refine: 2.8480513095855713
          int8-full: 3.835808436075846
          int8-2x2+0: 4.001797993977864
          int8-2x2+16: 3.965752204259237
          int8-2x2+32: 3.941612958908081
          int8-2x2+64: 3.8760898113250732
          int8-2x2+0+coarse: 3.6991823514302573
          int8-2x2+0+refine: 2.841938853263855
          int8-2x2+0+coarse+refine: 2.718421220779419
          int8-2x2@480x352: 3.5748554865519204
          int8-2x2+coarse@480x352: 3.7823259830474854
          int8-2x2+refine@480x352: 2.8539374669392905
          int8-2x2+coarse+refine@480x352: 2.6841224431991577
          tflite-2x2@480x352: 3.5558040936787925
          tflite-2x2+coarse@480x352: 3.813157876332601
          tflite-2x2+refine@480x352: 2.856299559275309
          tflite-2x2+coarse+refine@480x352: 2.732920487721761
          dis-fast: 4.308725516001384
          dis-medium: 3.424821058909098
        fps:
          fp32-full: 20.19782748644011
          fp32-2x2+0: 20.606945147954566
          fp32-2x2+16: 18.71816402919598
          fp32-2x2+32: 16.972704903352952
          fp32-2x2+64: 13.474462941838445
          fp32-2x2+0+coarse: 15.380221058215751
          fp32-2x2+0+refine: 10.609776122736715
          int8-full: 18.840485435117525
          int8-2x2+0: 26.167910935136852
          int8-2x2+16: 23.496085469713847
          int8-2x2+32: 20.77167132847723
          int8-2x2+64: 16.407728464626782
          int8-2x2+0+coarse: 19.48457644782042
          int8-2x2+0+refine: 12.129299349674186
          int8-2x2+0+coarse+refine: 10.717624483977094
          int8-2x2@480x352: 26.73148112343959
          int8-2x2+coarse@480x352: 22.113958506315203
          int8-2x2+refine@480x352: 14.445438183303342
          int8-2x2+coarse+refine@480x352: 12.307176087800038
          tflite-2x2@480x352: 64.54135706924805
          tflite-2x2+coarse@480x352: 49.40893572426366
          tflite-2x2+refine@480x352: 40.08644883282421
          tflite-2x2+coarse+refine@480x352: 32.364780245146285
          dis-fast: 187.78201336974666
          dis-medium: 90.96047806978171
        int8_vs_fp32_rel:
          full: 0.02153614733867167
          2x2+0: 0.020686454452705796
          2x2+16: 0.02732998517742485
          2x2+32: 0.02483547131003364
          2x2+64: 0.012890526718681995
          2x2+0+coarse: 0.0018801253238948856
          2x2+0+refine: -0.0021461889752982543
        ratio_to_dis_medium:
          fp32-full: 1.0963905555598614
          fp32-2x2+0: 1.144787623732945
          fp32-2x2+16: 1.127139642989726
          fp32-2x2+32: 1.1230056549112315
          fp32-2x2+64: 1.1173608146354286
          fp32-2x2+0+coarse: 1.0780827415796022
          fp32-2x2+0+refine: 0.8315912745796873
          int8-full: 1.1200025841051267
          int8-2x2+0: 1.168469220769318
          int8-2x2+16: 1.1579443527255233
          int8-2x2+32: 1.150896029634785
          int8-2x2+64: 1.1317641840708947
          int8-2x2+0+coarse: 1.0801096722433
          int8-2x2+0+refine: 0.8298065225542302
          int8-2x2+0+coarse+refine: 0.7937410959640947
          int8-2x2@480x352: 1.0438079610765452
          int8-2x2+coarse@480x352: 1.1043864534786125
          int8-2x2+refine@480x352: 0.8333099504615724
          int8-2x2+coarse+refine@480x352: 0.7837263311076831
          tflite-2x2@480x352: 1.0382452199740375
          tflite-2x2+coarse@480x352: 1.113388936456493
          tflite-2x2+refine@480x352: 0.8339996484911597
          tflite-2x2+coarse+refine@480x352: 0.7979746797610131
          dis-fast: 1.2580877779856428
          dis-medium: 1.0
