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
    scale_max: 7.630475044250488
    channels: 32
    fp32_max_abs_change_px: 12.75626277923584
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
  step: 177500
  samples: 1420000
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
    0.7-1.5 px, amount 0.5-2.5; sharpen_fraction 0.5): the training frames were smoother than the dev benchmark''s (Laplacian/gradient
    0.12-0.19 against 0.23-0.26 on flow-dev)'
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
  weight_average_of:
  - step: 173000
    samples: 1384000
  - step: 173500
    samples: 1388000
  - step: 174000
    samples: 1392000
  - step: 174250
    samples: 1394000
  - step: 177500
    samples: 1420000
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json
  fp32_onnx_vs_torch_max_abs_px: 2.863593578338623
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
        epe_fp32: 2.7038886696100235
        epe_int8: 2.701954387128353
        int8_vs_fp32_px: 0.17560450825840235
        video_int8_vs_fp32_px: 0.18420801260931927
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.7906000117460886
        worst_ratio: 1.0171084254653107
      percentile:
        epe_fp32: 2.7038886696100235
        epe_int8: 2.706475432962179
        int8_vs_fp32_px: 0.1280818530358374
        video_int8_vs_fp32_px: 0.14505513926798647
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.7849075378229221
        worst_ratio: 1.0097850468883145
      percentile-99.99:
        epe_fp32: 2.7038886696100235
        epe_int8: 2.6995560713112354
        int8_vs_fp32_px: 0.16162053309381008
        video_int8_vs_fp32_px: 0.13078958168625832
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.8269661106169224
        worst_ratio: 1.063893481136052
      entropy:
        epe_fp32: 2.7038886696100235
        epe_int8: 2.701954387128353
        int8_vs_fp32_px: 0.17560450825840235
        video_int8_vs_fp32_px: 0.18420801260931927
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.7906000117460886
        worst_ratio: 1.0171084254653107
    size_bytes: 3854687
  prefilter_sigma_px: 1.0
  enc1_int8_weights: true
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.630475044250488
    channels: 32
    fp32_max_abs_change_px: 12.75626277923584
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
        epe_fp32: 2.7038886696100235
        epe_int8: 2.7329964339733124
        int8_vs_fp32_px: 0.27077725529670715
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.838736946384112
        video_int8_vs_fp32_px: 0.26438573002815247
        worst_ratio: 1.0790366838374226
      minmax:
        epe_fp32: 2.7038886696100235
        epe_int8: 2.7396378703415394
        int8_vs_fp32_px: 0.28876131772994995
        parallax_epe_fp32: 0.7773016051699718
        parallax_epe_int8: 0.8470947438230118
        video_int8_vs_fp32_px: 0.301322340965271
        worst_ratio: 1.0897890062092157
    selection: smallest worst_ratio (int8/fp32 EPE, generator and parallax pairs), ties within 0.01 by video_int8_vs_fp32_px
    epe_int8: 2.9889581203460693
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.18655967712402344
    epe_fp32: 2.9796206951141357
    int8_vs_fp32_px: 0.2909170985221863
    flow_clip_px: 46.26544737815857
    size_bytes: 3855096
    command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --tflite-only
      --report results/eval/export.json --eval-report results/eval/flow-dev.json
    step: 177500
  eval:
    command: efn-pilot eval --data ../shared/data/flow-dev --models-dir models --report results/eval/flow-dev.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.2248019774754844
          fp32-2x2+0: 3.541349516974555
          fp32-2x2+16: 3.457366850641039
          fp32-2x2+32: 3.3548104763031006
          fp32-2x2+64: 3.2312751611073813
          int8-full: 3.2631156577004328
          int8-2x2+0: 3.5728969838884144
          int8-2x2+16: 3.483055339919196
          int8-2x2+32: 3.394474400414361
          int8-2x2+64: 3.269576655493842
          int8-2x2@480x352: 3.6394600205951266
          tflite-2x2@480x352: 3.6644120348824396
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 5.991375961520025
          fp32-2x2+0: 6.502252802241074
          fp32-2x2+16: 5.487526744074931
          fp32-2x2+32: 5.290986873618443
          fp32-2x2+64: 4.091198519056091
          int8-full: 7.37514595132338
          int8-2x2+0: 8.237742266949127
          int8-2x2+16: 6.533257395734398
          int8-2x2+32: 4.979072119006842
          int8-2x2+64: 4.398178731772394
          int8-2x2@480x352: 6.768298321228926
          tflite-2x2@480x352: 20.553824256108737
          dis-fast: 72.32964786519425
          dis-medium: 34.311717078401614
        int8_vs_fp32_rel:
          full: 0.011880940439928045
          2x2+0: 0.008908317793158968
          2x2+16: 0.007430073344225618
          2x2+32: 0.011822999955266877
          2x2+64: 0.011853368245288836
        ratio_to_dis_medium:
          fp32-full: 0.8718569945722028
          fp32-2x2+0: 0.9574387414064496
          fp32-2x2+16: 0.9347331999260329
          fp32-2x2+32: 0.9070060734453879
          fp32-2x2+64: 0.8736070835593839
          int8-full: 0.8822154755968498
          int8-2x2+0: 0.9659679099823804
          int8-2x2+16: 0.941678336158766
          int8-2x2+32: 0.9177296062111595
          int8-2x2+64: 0.883962270022506
          int8-2x2@480x352: 0.9839638829252351
          tflite-2x2@480x352: 0.9907099058863379
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.6800312399864197
          fp32-2x2+0: 1.755273848772049
          fp32-2x2+16: 1.7071243077516556
          fp32-2x2+32: 1.6924314349889755
          fp32-2x2+64: 1.6801228523254395
          int8-full: 1.7161885052919388
          int8-2x2+0: 1.8091859221458435
          int8-2x2+16: 1.7452404648065567
          int8-2x2+32: 1.728365644812584
          int8-2x2+64: 1.7175516188144684
          int8-2x2@480x352: 1.7697167992591858
          tflite-2x2@480x352: 1.825132593512535
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 4.723909687073006
          fp32-2x2+0: 4.783904703722119
          fp32-2x2+16: 4.846564298955198
          fp32-2x2+32: 4.150088605992674
          fp32-2x2+64: 3.1377555253199416
          int8-full: 5.786758088801114
          int8-2x2+0: 6.745129475216501
          int8-2x2+16: 3.8746578711255366
          int8-2x2+32: 5.373291680805683
          int8-2x2+64: 3.940022157761113
          int8-2x2@480x352: 8.56240985243113
          tflite-2x2@480x352: 31.386555547149648
          dis-fast: 79.14780920596475
          dis-medium: 23.80433092255792
        int8_vs_fp32_rel:
          full: 0.0215217815269979
          2x2+0: 0.03071433748728739
          2x2+16: 0.022327698622662973
          2x2+32: 0.02123229873938289
          2x2+64: 0.02227739860643178
        ratio_to_dis_medium:
          fp32-full: 1.7615049805193497
          fp32-2x2+0: 1.8403965076341824
          fp32-2x2+16: 1.7899119366938057
          fp32-2x2+32: 1.7745065275956944
          fp32-2x2+64: 1.7616010356328615
          int8-full: 1.7994157058688058
          int8-2x2+0: 1.8969230670800838
          int8-2x2+16: 1.829876550977412
          int8-2x2+32: 1.812183380304591
          int8-2x2+64: 1.8008449240891578
          int8-2x2@480x352: 1.855539874382941
          tflite-2x2@480x352: 1.9136430782123528
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.7686285376548767
          fp32-2x2+0: 0.7780861854553223
          fp32-2x2+16: 0.7879830002784729
          fp32-2x2+32: 0.7773638963699341
          fp32-2x2+64: 0.7759791612625122
          int8-full: 0.8332793712615967
          int8-2x2+0: 0.845172643661499
          int8-2x2+16: 0.8465554714202881
          int8-2x2+32: 0.8421596884727478
          int8-2x2+64: 0.8409210443496704
          int8-2x2@480x352: 0.5922675728797913
          tflite-2x2@480x352: 0.5400433540344238
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 13.660705398454901
          fp32-2x2+0: 12.585757622207204
          fp32-2x2+16: 12.335136125170953
          fp32-2x2+32: 8.380979762048018
          fp32-2x2+64: 9.442743480854993
          int8-full: 27.48918712861262
          int8-2x2+0: 14.934730522842873
          int8-2x2+16: 12.808101606132338
          int8-2x2+32: 13.426175515670778
          int8-2x2+64: 7.369166672803173
          int8-2x2@480x352: 13.888028217752153
          tflite-2x2@480x352: 29.866901144835396
          dis-fast: 342.2066370855194
          dis-medium: 145.74310621852246
        int8_vs_fp32_rel:
          full: 0.08411193501086081
          2x2+0: 0.08621982944848064
          2x2+16: 0.07433215072040349
          2x2+32: 0.0833532305853043
          2x2+64: 0.08369024109036415
        ratio_to_dis_medium:
          fp32-full: 1.3635208896424855
          fp32-2x2+0: 1.380298435246158
          fp32-2x2+16: 1.3978550482148382
          fp32-2x2+32: 1.3790171189691272
          fp32-2x2+64: 1.3765606459745754
          int8-full: 1.4782092700980454
          int8-2x2+0: 1.4993075309210864
          int8-2x2+16: 1.5017606203440204
          int8-2x2+32: 1.493962650867643
          int8-2x2+64: 1.491765338311695
          int8-2x2@480x352: 1.050662535043757
          tflite-2x2@480x352: 0.9580185466248767
          dis-fast: 1.086367251594561
          dis-medium: 1.0
