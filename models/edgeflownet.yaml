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
  tflite: int8 (4,176,240,4) NHWC, dequantise with the output tensor's scale/zero point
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
    RESIZE_BILINEAR, DEPTH_TO_SPACE and one QUANTIZE; check DEPTH_TO_SPACE in that log (not verified here): an op
    the compiler cannot map runs on the CPU and splits the graph.'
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
  checkpoint: models/checkpoint-fp16.pt
  step: 8000
  samples: 64000
  params: 3765816
  width: 32
  data: procedural FlyingChairs-style pairs (efn_pilot/model/generator.py, seeded), curriculum in params/train.yaml
export:
  command: efn-pilot export --checkpoint models/checkpoint-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/checkpoint-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/eval/flow-dev.json
  fp32_onnx_vs_torch_max_abs_px: 2.002716064453125e-05
  int8:
    method: percentile
    activations: uint8
    calib_frames: 64
    eval_pairs: 8
    scores:
      minmax:
        epe_fp32: 3.0805723778903484
        epe_int8: 3.092451572418213
        int8_vs_fp32_px: 0.23116920329630375
      percentile:
        epe_fp32: 3.0805723778903484
        epe_int8: 3.0930579006671906
        int8_vs_fp32_px: 0.22243709117174149
      entropy:
        epe_fp32: 3.0805723778903484
        epe_int8: 3.092451572418213
        int8_vs_fp32_px: 0.23116920329630375
    size_bytes: 3846021
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 1.9073486328125e-05
    epe_int8: 3.24613618850708
    epe_fp32: 3.2432031631469727
    int8_vs_fp32_px: 0.2552187144756317
    size_bytes: 3851168
  eval:
    command: efn-pilot eval --data ../shared/data/flow-dev --report results/eval/flow-dev.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 6.059393114513821
          fp32-2x2+0: 6.4766732056935625
          fp32-2x2+16: 6.2401581870185
          fp32-2x2+32: 6.142987701627943
          fp32-2x2+64: 6.063678450054592
          int8-full: 6.046382718616062
          int8-2x2+0: 6.455710225635105
          int8-2x2+16: 6.235227637820774
          int8-2x2+32: 6.136514213350084
          int8-2x2+64: 6.050454563564724
          int8-2x2@480x352: 6.190194659762913
          tflite-2x2@480x352: 6.17783965004815
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 15.377779055013509
          fp32-2x2+0: 15.166648760473883
          fp32-2x2+16: 13.27383260196178
          fp32-2x2+32: 11.956889371492352
          fp32-2x2+64: 9.667746441839665
          int8-full: 22.136678444301968
          int8-2x2+0: 37.46007629912801
          int8-2x2+16: 29.728300968578278
          int8-2x2+32: 26.83609978186905
          int8-2x2+64: 20.832177484928994
          int8-2x2@480x352: 35.15026319651888
          tflite-2x2@480x352: 38.84877826834679
          dis-fast: 150.20875511171135
          dis-medium: 68.08157837365889
        int8_vs_fp32_rel:
          full: -0.0021471450443766825
          2x2+0: -0.0032366894843527277
          2x2+16: -0.000790132084789675
          2x2+32: -0.0010538012759073625
          2x2+64: -0.00218083570868589
        ratio_to_dis_medium:
          fp32-full: 1.6382166429602671
          fp32-2x2+0: 1.7510324278462555
          fp32-2x2+16: 1.6870882617258116
          fp32-2x2+32: 1.6608172633992555
          fp32-2x2+64: 1.6393752256550829
          int8-full: 1.6346991542137195
          int8-2x2+0: 1.745364879600285
          int8-2x2+16: 1.68575523916035
          int8-2x2+32: 1.6590670920480364
          int8-2x2+64: 1.6358000176230392
          int8-2x2@480x352: 1.673580129748857
          tflite-2x2@480x352: 1.6702398311156195
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 3.44534233212471
          fp32-2x2+0: 3.518796056509018
          fp32-2x2+16: 3.4316614866256714
          fp32-2x2+32: 3.442777246236801
          fp32-2x2+64: 3.44436451792717
          int8-full: 3.4174551963806152
          int8-2x2+0: 3.4787462651729584
          int8-2x2+16: 3.3984258472919464
          int8-2x2+32: 3.4133348166942596
          int8-2x2+64: 3.4170836806297302
          int8-2x2@480x352: 2.96324622631073
          tflite-2x2@480x352: 2.975249260663986
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 9.229265258062256
          fp32-2x2+0: 8.998539755204389
          fp32-2x2+16: 7.877772809865605
          fp32-2x2+32: 7.111251490363268
          fp32-2x2+64: 6.070498139679458
          int8-full: 18.25063385593038
          int8-2x2+0: 19.618283045176184
          int8-2x2+16: 20.045870564849146
          int8-2x2+32: 17.404172084633863
          int8-2x2+64: 13.8763439512954
          int8-2x2@480x352: 31.537648485604763
          tflite-2x2@480x352: 42.19531417711378
          dis-fast: 93.71899072613837
          dis-medium: 41.08571846054925
        int8_vs_fp32_rel:
          full: -0.008094155255363875
          2x2+0: -0.011381674496871181
          2x2+16: -0.009684999369330378
          2x2+32: -0.008551941481176037
          2x2+64: -0.007920426875683086
        ratio_to_dis_medium:
          fp32-full: 3.612425491374128
          fp32-2x2+0: 3.689441381472517
          fp32-2x2+16: 3.598081188178631
          fp32-2x2+32: 3.6097360106909906
          fp32-2x2+64: 3.6114002577129947
          int8-full: 3.583185958598512
          int8-2x2+0: 3.64744936059331
          int8-2x2+16: 3.5632337741403215
          int8-2x2+32: 3.5788657595650673
          int8-2x2+64: 3.582796426052956
          int8-2x2@480x352: 3.1069499554030386
          tflite-2x2@480x352: 3.1195350813765157
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 1.5882755517959595
          fp32-2x2+0: 1.7552980184555054
          fp32-2x2+16: 1.6417012214660645
          fp32-2x2+32: 1.6091474294662476
          fp32-2x2+64: 1.5883095264434814
          int8-full: 1.5746103525161743
          int8-2x2+0: 1.7342321872711182
          int8-2x2+16: 1.6252697706222534
          int8-2x2+32: 1.5993435382843018
          int8-2x2+64: 1.5752707719802856
          int8-2x2@480x352: 1.1751172542572021
          tflite-2x2@480x352: 1.277545690536499
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 38.89206161624697
          fp32-2x2+0: 32.01560619875201
          fp32-2x2+16: 31.102760502671018
          fp32-2x2+32: 24.85795789972837
          fp32-2x2+64: 19.018931977098124
          int8-full: 55.91016577913657
          int8-2x2+0: 80.78537604428595
          int8-2x2+16: 69.69278791770179
          int8-2x2+32: 59.642555016249595
          int8-2x2+64: 44.471360487620686
          int8-2x2@480x352: 42.53247003089159
          tflite-2x2@480x352: 67.26662668093529
          dis-fast: 340.66628880198346
          dis-medium: 142.5070234846294
        int8_vs_fp32_rel:
          full: -0.008603796277247413
          2x2+0: -0.012001284661007666
          2x2+16: -0.010008794918930192
          2x2+32: -0.006092599722324846
          2x2+64: -0.008209202454632367
        ratio_to_dis_medium:
          fp32-full: 2.817546821758311
          fp32-2x2+0: 3.113838998242869
          fp32-2x2+16: 2.912322143086591
          fp32-2x2+32: 2.854572823025882
          fp32-2x2+64: 2.817607091627754
          int8-full: 2.7933052229022968
          int8-2x2+0: 3.0764689300364094
          int8-2x2+16: 2.8831733080185784
          int8-2x2+32: 2.837181053436958
          int8-2x2+64: 2.794476784574974
          int8-2x2@480x352: 2.084618050804751
          tflite-2x2@480x352: 2.2663226138259924
          dis-fast: 1.086367251594561
          dis-medium: 1.0
