# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-14'
files:
  fp32_onnx: models/edgeflownet-fp32.onnx
  int8_onnx: models/edgeflownet-int8.onnx
  int8_tflite: models/edgeflownet-int8.tflite
  edgetpu_tflite: models/edgeflownet-int8_edgetpu.tflite (made by edgetpu_compiler, see edgetpu)
input:
  onnx: frames float32 (B,6,H,W), dynamic B/H/W, H and W multiples of 16
  tflite: frames uint8 (4,176,240,6) NHWC, scale 1.0 zero point 0 (raw pixels, exact)
  channels: '[frame1 B,G,R, frame2 B,G,R] raw 0-255 (OpenCV BGR order, no normalisation)'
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
  calibration:
    method: percentile
    frames: 64
    data: seeded procedural FlyingChairs-style pairs + consecutive frames of the shared videos; method chosen by
      EPE on held-out generated pairs (scores under measured.int8)
  tflite: TFLiteConverter full-integer (TFLITE_BUILTINS_INT8) from a Keras NHWC rebuild of the same weights, representative
    dataset from the same calibration frames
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
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: runs/best-47500-fp16.pt
  step: 47500
  samples: 380000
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
export:
  command: efn-pilot export --checkpoint models/checkpoint-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint runs/best-47500-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/eval/flow-dev.json
  fp32_onnx_vs_torch_max_abs_px: 2.6702880859375e-05
  int8:
    method: percentile
    activations: uint8
    calib_frames: 64
    eval_pairs: 8
    scores:
      minmax:
        epe_fp32: 2.7526400350034237
        epe_int8: 2.7798647843301296
        int8_vs_fp32_px: 0.21917772479355335
      percentile:
        epe_fp32: 2.7526400350034237
        epe_int8: 2.7881605215370655
        int8_vs_fp32_px: 0.1948745772242546
      entropy:
        epe_fp32: 2.7526400350034237
        epe_int8: 2.7798647843301296
        int8_vs_fp32_px: 0.21917772479355335
    size_bytes: 3846018
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 3.1948089599609375e-05
    epe_int8: 3.0050268173217773
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.14295387268066406
    epe_fp32: 2.992100477218628
    int8_vs_fp32_px: 0.23365625739097595
    size_bytes: 3851888
  eval:
    command: efn-pilot eval --data ../shared/data/flow-dev --report results/eval/flow-dev.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.6510910987854004
          fp32-2x2+0: 3.8688847621281943
          fp32-2x2+16: 3.7430965767966375
          fp32-2x2+32: 3.726746439933777
          fp32-2x2+64: 3.65333800845676
          int8-full: 3.716181092792087
          int8-2x2+0: 3.9121321704652576
          int8-2x2+16: 3.8037517733044095
          int8-2x2+32: 3.788826028505961
          int8-2x2+64: 3.7176806926727295
          int8-2x2@480x352: 3.869333412912157
          tflite-2x2@480x352: 3.84712635146247
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 15.405026808377604
          fp32-2x2+0: 15.77960384662136
          fp32-2x2+16: 13.30228697816835
          fp32-2x2+32: 11.039574843166669
          fp32-2x2+64: 9.334753986083925
          int8-full: 23.97281367806615
          int8-2x2+0: 36.96229683771839
          int8-2x2+16: 32.00379584798939
          int8-2x2+32: 29.382256758906525
          int8-2x2+64: 21.477269910611263
          int8-2x2@480x352: 36.352100042493426
          tflite-2x2@480x352: 39.73794959411638
          dis-fast: 149.85951670638843
          dis-medium: 69.51740177593898
        int8_vs_fp32_rel:
          full: 0.017827545861109854
          2x2+0: 0.011178262211478688
          2x2+16: 0.01620455023356117
          2x2+32: 0.016657851445693535
          2x2+64: 0.017612026061379724
        ratio_to_dis_medium:
          fp32-full: 0.9871084595365857
          fp32-2x2+0: 1.0459911227466747
          fp32-2x2+16: 1.0119830472177345
          fp32-2x2+32: 1.0075626265886026
          fp32-2x2+64: 0.9877159337092107
          int8-full: 1.0047061808688635
          int8-2x2+0: 1.057683485787616
          int8-2x2+16: 1.0283817773418866
          int8-2x2+32: 1.0243464551445483
          int8-2x2+64: 1.0051116124749373
          int8-2x2@480x352: 1.0461124199075085
          tflite-2x2@480x352: 1.0401085219971749
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 2.4072108566761017
          fp32-2x2+0: 2.5388336777687073
          fp32-2x2+16: 2.5094752311706543
          fp32-2x2+32: 2.4726920425891876
          fp32-2x2+64: 2.409439980983734
          int8-full: 2.533115893602371
          int8-2x2+0: 2.638056516647339
          int8-2x2+16: 2.6307707130908966
          int8-2x2+32: 2.586952656507492
          int8-2x2+64: 2.5339626371860504
          int8-2x2@480x352: 2.6324561536312103
          tflite-2x2@480x352: 2.6827786564826965
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 10.286546382364385
          fp32-2x2+0: 10.01947011007509
          fp32-2x2+16: 8.558839478309288
          fp32-2x2+32: 7.817685324212257
          fp32-2x2+64: 5.96815459853797
          int8-full: 18.01732483848942
          int8-2x2+0: 21.930696258381282
          int8-2x2+16: 19.858194224224448
          int8-2x2+32: 18.856322909055596
          int8-2x2+64: 15.694997419877485
          int8-2x2@480x352: 37.52522175564901
          tflite-2x2@480x352: 42.76434956183287
          dis-fast: 95.70515689490988
          dis-medium: 45.265782004581546
        int8_vs_fp32_rel:
          full: 0.05230328559589513
          2x2+0: 0.03908205557042835
          2x2+16: 0.04833499865374592
          2x2+32: 0.046208994872916194
          2x2+64: 0.051681161259503866
        ratio_to_dis_medium:
          fp32-full: 2.523949443481467
          fp32-2x2+0: 2.661955362291945
          fp32-2x2+16: 2.631173166894674
          fp32-2x2+32: 2.5926061638869444
          fp32-2x2+64: 2.5262866700023996
          int8-full: 2.655960292053479
          int8-2x2+0: 2.7659900496870384
          int8-2x2+16: 2.7583509183743002
          int8-2x2+32: 2.712407888821487
          int8-2x2+64: 2.656848098782529
          int8-2x2@480x352: 2.7601180949811805
          tflite-2x2@480x352: 2.8128810063457386
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.7827984094619751
          fp32-2x2+0: 0.8944892883300781
          fp32-2x2+16: 0.8231877088546753
          fp32-2x2+32: 0.8092138767242432
          fp32-2x2+64: 0.7872314453125
          int8-full: 0.7199828028678894
          int8-2x2+0: 0.8835502862930298
          int8-2x2+16: 0.7725722193717957
          int8-2x2+32: 0.7383374571800232
          int8-2x2+64: 0.7222672700881958
          int8-2x2@480x352: 0.5302945375442505
          tflite-2x2@480x352: 0.5031278133392334
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 39.919826619506914
          fp32-2x2+0: 34.81444059429336
          fp32-2x2+16: 30.304764101743835
          fp32-2x2+32: 24.684046060564437
          fp32-2x2+64: 15.925079762010668
          int8-full: 74.94914700481013
          int8-2x2+0: 82.40493869173073
          int8-2x2+16: 69.39143707861898
          int8-2x2+32: 58.8117601493559
          int8-2x2+64: 44.132994955532006
          int8-2x2@480x352: 40.83563428796048
          tflite-2x2@480x352: 64.46975655144249
          dis-fast: 359.87028806113005
          dis-medium: 174.20288678486432
        int8_vs_fp32_rel:
          full: -0.0802449338614005
          2x2+0: -0.01222932703584451
          2x2+16: -0.06148717836579754
          2x2+32: -0.08758675744802213
          2x2+64: -0.08252233267754691
        ratio_to_dis_medium:
          fp32-full: 1.3886577604012578
          fp32-2x2+0: 1.5867935816184089
          fp32-2x2+16: 1.4603070041412802
          fp32-2x2+32: 1.435517901102854
          fp32-2x2+64: 1.396521815260796
          int8-full: 1.2772250102617384
          int8-2x2+0: 1.5673881639704184
          int8-2x2+16: 1.3705168469088218
          int8-2x2+32: 1.3097855428866645
          int8-2x2+64: 1.281277577430393
          int8-2x2@480x352: 0.9407244776664183
          tflite-2x2@480x352: 0.8925316326938454
          dis-fast: 1.086367251594561
          dis-medium: 1.0
