# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-13'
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
    the same tensor box-averaged over 4x4 cells in the graph (depthwise conv, weights 1/16, its own scale/zero point),
    which the hot path decodes for an exact 2x2 tiling at 480x352 (the behaviours'' 120x88 grid) instead of pooling
    676 KB on the host'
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
    method: minmax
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
  checkpoint: runs/best-17000-fp16.pt
  step: 17000
  samples: 136000
  params: 3765816
  width: 32
  data: procedural FlyingChairs-style pairs (efn_pilot/model/generator.py, seeded) and, from 102k samples on, rendered
    3D parallax pairs of the simulator's scenes (efn_pilot/sim/training_pairs.py via the seeded cache of efn_pilot/model/parallax_cache.py;
    share parallax_fraction); curriculum of crop size and motion caps in params/train.yaml
export:
  command: efn-pilot export --checkpoint models/checkpoint-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint runs/best-17000-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/eval/flow-dev.json
  fp32_onnx_vs_torch_max_abs_px: 2.09808349609375e-05
  int8:
    method: minmax
    activations: uint8
    calib_frames: 64
    eval_pairs: 8
    scores:
      minmax:
        epe_fp32: 2.923916459083557
        epe_int8: 2.9390055537223816
        int8_vs_fp32_px: 0.23135533556342125
      percentile:
        epe_fp32: 2.923916459083557
        epe_int8: 2.9366132989525795
        int8_vs_fp32_px: 0.23856525123119354
      entropy:
        epe_fp32: 2.923916459083557
        epe_int8: 2.9390055537223816
        int8_vs_fp32_px: 0.23135533556342125
    size_bytes: 3846017
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 2.956390380859375e-05
    epe_int8: 3.234639883041382
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.1538562774658203
    epe_fp32: 3.228667974472046
    int8_vs_fp32_px: 0.23112088441848755
    size_bytes: 3851888
    command: efn-pilot export --checkpoint runs/best-17000-fp16.pt --out-dir models --calib-frames 64 --tflite-only
      --report results/eval/export.json --eval-report results/eval/flow-dev.json
    step: 17000
  eval:
    command: efn-pilot eval --data ../shared/data/flow-dev --report results/eval/flow-dev.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 4.506701350212097
          fp32-2x2+0: 4.848772141668531
          fp32-2x2+16: 4.641762733459473
          fp32-2x2+32: 4.540267957581414
          fp32-2x2+64: 4.5132775571611194
          int8-full: 4.382258468204075
          int8-2x2+0: 4.754021671083239
          int8-2x2+16: 4.54465929667155
          int8-2x2+32: 4.431151098675198
          int8-2x2+64: 4.388638430171543
          int8-2x2@480x352: 4.606554521454705
          tflite-2x2@480x352: 4.573068473074171
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 13.102530702104527
          fp32-2x2+0: 12.502669215631267
          fp32-2x2+16: 11.462045725461289
          fp32-2x2+32: 11.109942797699986
          fp32-2x2+64: 8.226290781163868
          int8-full: 22.753519889947746
          int8-2x2+0: 32.6969284323886
          int8-2x2+16: 27.64427622927236
          int8-2x2+32: 23.578552920781863
          int8-2x2+64: 19.555387662888844
          int8-2x2@480x352: 35.1557391434043
          tflite-2x2@480x352: 38.058902918545726
          dis-fast: 133.48865281057468
          dis-medium: 59.99324956088843
        int8_vs_fp32_rel:
          full: -0.027612853024344675
          2x2+0: -0.01954112666401516
          2x2+16: -0.02091951751173468
          2x2+32: -0.024033131948525518
          2x2+64: -0.027616100585662887
        ratio_to_dis_medium:
          fp32-full: 1.2184311229263
          fp32-2x2+0: 1.3109133324552131
          fp32-2x2+16: 1.2549462988978195
          fp32-2x2+32: 1.227506186022704
          fp32-2x2+64: 1.220209065282546
          int8-full: 1.1847867634086489
          int8-2x2+0: 1.2852966089801596
          int8-2x2+16: 1.2286934278217398
          int8-2x2+32: 1.198005367886389
          int8-2x2+64: 1.1865116490001655
          int8-2x2@480x352: 1.245427411810443
          tflite-2x2@480x352: 1.2363741286305538
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 4.7796894907951355
          fp32-2x2+0: 5.115774095058441
          fp32-2x2+16: 4.905466973781586
          fp32-2x2+32: 4.84134966135025
          fp32-2x2+64: 4.793610155582428
          int8-full: 4.7220582365989685
          int8-2x2+0: 5.047505259513855
          int8-2x2+16: 4.846084833145142
          int8-2x2+32: 4.780779242515564
          int8-2x2+64: 4.7385170459747314
          int8-2x2@480x352: 5.145552158355713
          tflite-2x2@480x352: 4.989656567573547
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 9.438184716555474
          fp32-2x2+0: 9.053483779056956
          fp32-2x2+16: 7.990853541192822
          fp32-2x2+32: 6.924239261835618
          fp32-2x2+64: 5.624704627424558
          int8-full: 18.809422963783753
          int8-2x2+0: 19.158001614446977
          int8-2x2+16: 17.240075381196114
          int8-2x2+32: 17.636454282857404
          int8-2x2+64: 11.70785933547798
          int8-2x2@480x352: 31.860979078333767
          tflite-2x2@480x352: 44.68774588370949
          dis-fast: 91.18718903947544
          dis-medium: 39.4907782630643
        int8_vs_fp32_rel:
          full: -0.01205753099801879
          2x2+0: -0.013344771343701465
          2x2+16: -0.012105298222131718
          2x2+32: -0.012511060566072233
          2x2+64: -0.011493030893122903
        ratio_to_dis_medium:
          fp32-full: 5.011482312340622
          fp32-2x2+0: 5.36386546462681
          fp32-2x2+16: 5.143359421197009
          fp32-2x2+32: 5.076132715825611
          fp32-2x2+64: 5.0260780649500525
          int8-full: 4.951056209013553
          int8-2x2+0: 5.292285906482988
          int8-2x2+16: 5.081097521539808
          int8-2x2+32: 5.012624911976496
          int8-2x2+64: 4.968313194478334
          int8-2x2@480x352: 5.39508762619137
          tflite-2x2@480x352: 5.231631820687414
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 2.514739751815796
          fp32-2x2+0: 2.6853950023651123
          fp32-2x2+16: 2.623605251312256
          fp32-2x2+32: 2.6275346279144287
          fp32-2x2+64: 2.532137632369995
          int8-full: 2.6104466915130615
          int8-2x2+0: 2.7636287212371826
          int8-2x2+16: 2.670487642288208
          int8-2x2+32: 2.7509665489196777
          int8-2x2+64: 2.638683557510376
          int8-2x2@480x352: 2.176017999649048
          tflite-2x2@480x352: 1.991139531135559
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 30.07670401512682
          fp32-2x2+0: 33.32668799158348
          fp32-2x2+16: 27.861962696754162
          fp32-2x2+32: 22.694732091617112
          fp32-2x2+64: 17.65503588860271
          int8-full: 70.75852358895465
          int8-2x2+0: 73.07783375349636
          int8-2x2+16: 64.8955376638372
          int8-2x2+32: 56.94530250094179
          int8-2x2+64: 38.192386429429
          int8-2x2@480x352: 37.71923693566216
          tflite-2x2@480x352: 61.32676908326094
          dis-fast: 299.06425776449777
          dis-medium: 165.81770764857905
        int8_vs_fp32_rel:
          full: 0.038058387404962826
          2x2+0: 0.029133039572639186
          2x2+16: 0.017869453094173697
          2x2+32: 0.04697632514294264
          2x2+64: 0.04207746205353675
        ratio_to_dis_medium:
          fp32-full: 4.461062809451415
          fp32-2x2+0: 4.763799421028602
          fp32-2x2+16: 4.6541865037364145
          fp32-2x2+32: 4.661157084215617
          fp32-2x2+64: 4.491926057963543
          int8-full: 4.630843666091389
          int8-2x2+0: 4.902583378077543
          int8-2x2+16: 4.737354271156469
          int8-2x2+32: 4.880121114946061
          int8-2x2+64: 4.680934906214796
          int8-2x2@480x352: 3.860181938875356
          tflite-2x2@480x352: 3.5322138222707107
          dis-fast: 1.086367251594561
          dis-medium: 1.0
