# EdgeFlowNet model card, written by efn_pilot/model/card.py (do not edit by hand)
name: EdgeFlowNet (efn-pilot int8 layout)
written: '2026-12-20'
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
    than real cameras'' and the network shrank sharp real-image flow'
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
    scale_max: 7.845970630645752
    channels: 32
    fp32_max_abs_change_px: 3.147125244140625e-05
    why: 'before both int8 exports, enc1''s output channels are scaled to a common range on the calibration frames
      and enc2''s input channels inversely (the same fp32 function, ReLU is positively homogeneous): int8 then keeps
      the small channels'' resolution (efn_pilot/model/equalize.py)'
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
- 'with NetworkSpec.prefilter_sigma_px > 0 (training from 930k samples: 1 px) a fixed Gaussian low-pass of the six
  input channels comes first (Prefilter: edge-replicated borders, separable depthwise, not trained), in training
  and in both exported graphs: real cameras'' frames are sharper than any training frame and the network shrank
  their flow.'
training:
  command: efn-pilot train --config params/train.yaml
  checkpoint: models/shipped-fp16.pt
  step: 117000
  samples: 936000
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
export:
  command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models
measured:
  export_command: efn-pilot export --checkpoint models/shipped-fp16.pt --out-dir models --calib-frames 64 --report
    results/eval/export.json --eval-report results/eval/flow-dev.json
  fp32_onnx_vs_torch_max_abs_px: 3.4332275390625e-05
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
        epe_fp32: 2.684655226767063
        epe_int8: 2.6826928444206715
        int8_vs_fp32_px: 0.17993892915546894
        video_int8_vs_fp32_px: 0.2719089365140958
        parallax_epe_fp32: 0.8248231696585814
        parallax_epe_int8: 0.8315121506651243
        worst_ratio: 1.00810959397432
      percentile:
        epe_fp32: 2.684655226767063
        epe_int8: 2.691444233059883
        int8_vs_fp32_px: 0.14852056186646223
        video_int8_vs_fp32_px: 0.19916777532886376
        parallax_epe_fp32: 0.8248231696585814
        parallax_epe_int8: 0.83104642915229
        worst_ratio: 1.0075449620265695
      percentile-99.99:
        epe_fp32: 2.684655226767063
        epe_int8: 2.681794047355652
        int8_vs_fp32_px: 0.18297690153121948
        video_int8_vs_fp32_px: 0.18794601275162262
        parallax_epe_fp32: 0.8248231696585814
        parallax_epe_int8: 0.8756371705482403
        worst_ratio: 1.0616059329549294
      entropy:
        epe_fp32: 2.684655226767063
        epe_int8: 2.6826928444206715
        int8_vs_fp32_px: 0.17993892915546894
        video_int8_vs_fp32_px: 0.2719089365140958
        parallax_epe_fp32: 0.8248231696585814
        parallax_epe_int8: 0.8315121506651243
        worst_ratio: 1.00810959397432
    size_bytes: 3854687
  prefilter_sigma_px: 1.0
  equalisation:
    layers: enc1 -> enc2
    alpha: 1.0
    scale_min: 1.0
    scale_max: 7.845970630645752
    channels: 32
    fp32_max_abs_change_px: 3.147125244140625e-05
  tflite:
    shape_in:
    - 4
    - 176
    - 240
    - 6
    keras_vs_onnx_max_abs_px: 4.1961669921875e-05
    epe_int8: 3.0133395195007324
    pool_factor: 4
    pooled_vs_host_pool_max_abs_px: 0.1833820343017578
    epe_fp32: 2.948617458343506
    int8_vs_fp32_px: 0.280005544424057
    flow_clip_px: 44.37735244631767
    size_bytes: 3855112
  eval:
    command: efn-pilot eval --data ../shared/data/flow-dev --models-dir models --report results/eval/flow-dev.json
    datasets:
      FlyingChairs:
        pairs: 9
        epe:
          fp32-full: 3.3236580822202892
          fp32-2x2+0: 3.624204251501295
          fp32-2x2+16: 3.5401857826444836
          fp32-2x2+32: 3.457457012600369
          fp32-2x2+64: 3.327932940589057
          int8-full: 3.3407622708214655
          int8-2x2+0: 3.624796907107035
          int8-2x2+16: 3.5380219750934176
          int8-2x2+32: 3.4792058865229287
          int8-2x2+64: 3.3446141878763833
          int8-2x2@480x352: 3.6972296237945557
          tflite-2x2@480x352: 3.7707455688052707
          dis-fast: 4.069361527760823
          dis-medium: 3.6987739933861628
        fps:
          fp32-full: 2.4533847633496704
          fp32-2x2+0: 2.5502560701119377
          fp32-2x2+16: 2.0935201484409665
          fp32-2x2+32: 1.9047922302633826
          fp32-2x2+64: 1.6150388657940131
          int8-full: 2.4619555587147794
          int8-2x2+0: 2.2854479275706807
          int8-2x2+16: 2.238143652783786
          int8-2x2+32: 1.8728969887418843
          int8-2x2+64: 1.4726724267622837
          int8-2x2@480x352: 2.7548509575181686
          tflite-2x2@480x352: 3.703143247454029
          dis-fast: 42.204960456637465
          dis-medium: 14.16059840836081
        int8_vs_fp32_rel:
          full: 0.005146193795527307
          2x2+0: 0.00016352709853330267
          2x2+16: -0.0006112129938699403
          2x2+32: 0.006290424969362765
          2x2+64: 0.005012495018716842
        ratio_to_dis_medium:
          fp32-full: 0.8985837167027171
          fp32-2x2+0: 0.979839335407298
          fp32-2x2+16: 0.9571241143618796
          fp32-2x2+32: 0.9347575761002709
          fp32-2x2+64: 0.8997394667908305
          int8-full: 0.9032080026503745
          int8-2x2+0: 0.9799995656908459
          int8-2x2+16: 0.9565391076664354
          int8-2x2+32: 0.940637598497273
          int8-2x2+64: 0.9042494063862625
          int8-2x2@480x352: 0.9995824644613679
          tflite-2x2@480x352: 1.0194582246841255
          dis-fast: 1.1001919920052736
          dis-medium: 1.0
      Middlebury:
        pairs: 4
        epe:
          fp32-full: 1.6595092862844467
          fp32-2x2+0: 1.7419124096632004
          fp32-2x2+16: 1.687345340847969
          fp32-2x2+32: 1.6683239787817001
          fp32-2x2+64: 1.659130945801735
          int8-full: 1.7658003270626068
          int8-2x2+0: 1.8634385764598846
          int8-2x2+16: 1.802200049161911
          int8-2x2+32: 1.7868371605873108
          int8-2x2+64: 1.7676200568675995
          int8-2x2@480x352: 1.8128501623868942
          tflite-2x2@480x352: 1.9099909663200378
          dis-fast: 1.0679696425795555
          dis-medium: 0.9537476524710655
        fps:
          fp32-full: 1.6103656940025037
          fp32-2x2+0: 1.5445390453548757
          fp32-2x2+16: 1.4537168602494288
          fp32-2x2+32: 1.3188297045617734
          fp32-2x2+64: 1.0016271209707308
          int8-full: 1.5688008680668133
          int8-2x2+0: 1.63845353180271
          int8-2x2+16: 1.4202931832956858
          int8-2x2+32: 1.3755056951230011
          int8-2x2+64: 1.0896167048561505
          int8-2x2@480x352: 2.6179413160185896
          tflite-2x2@480x352: 3.19826386469903
          dis-fast: 26.20335278370696
          dis-medium: 10.723682915670377
        int8_vs_fp32_rel:
          full: 0.06404968122603284
          2x2+0: 0.06976594582053722
          2x2+16: 0.06806828782080979
          2x2+32: 0.07103727052592948
          2x2+64: 0.0653891191291353
        ratio_to_dis_medium:
          fp32-full: 1.7399878070313701
          fp32-2x2+0: 1.8263871005606966
          fp32-2x2+16: 1.7691737814255424
          fp32-2x2+32: 1.749229971323377
          fp32-2x2+64: 1.7395911187860764
          int8-full: 1.8514334714089133
          int8-2x2+0: 1.9538067240657424
          int8-2x2+16: 1.8895984115846467
          int8-2x2+32: 1.8734904940083397
          int8-2x2+64: 1.853341449688365
          int8-2x2@480x352: 1.9007650060159826
          tflite-2x2@480x352: 2.002616689405673
          dis-fast: 1.11976122804869
          dis-medium: 1.0
      Yosemite:
        pairs: 1
        epe:
          fp32-full: 0.8711146712303162
          fp32-2x2+0: 0.8828065395355225
          fp32-2x2+16: 0.8866192698478699
          fp32-2x2+32: 0.8696466684341431
          fp32-2x2+64: 0.8778973817825317
          int8-full: 0.8536366820335388
          int8-2x2+0: 0.8662552833557129
          int8-2x2+16: 0.8425974249839783
          int8-2x2+32: 0.8568561673164368
          int8-2x2+64: 0.866205632686615
          int8-2x2@480x352: 0.5663295984268188
          tflite-2x2@480x352: 0.5639899373054504
          dis-fast: 0.6123946309089661
          dis-medium: 0.5637086629867554
        fps:
          fp32-full: 4.7283576274169485
          fp32-2x2+0: 4.9226955883446815
          fp32-2x2+16: 4.209952361837383
          fp32-2x2+32: 2.9930041939144494
          fp32-2x2+64: 2.2565559466040357
          int8-full: 6.545145181675672
          int8-2x2+0: 5.834661686439564
          int8-2x2+16: 5.764304461786207
          int8-2x2+32: 3.7846880664224907
          int8-2x2+64: 2.306388126817934
          int8-2x2@480x352: 2.686907167045294
          tflite-2x2@480x352: 5.043104472963816
          dis-fast: 146.56831539880096
          dis-medium: 27.764278939573163
        int8_vs_fp32_rel:
          full: -0.020063936211856422
          2x2+0: -0.018748452167694413
          2x2+16: -0.0496513513308199
          2x2+32: -0.014707698634361988
          2x2+64: -0.013317899493192667
        ratio_to_dis_medium:
          fp32-full: 1.545327805705167
          fp32-2x2+0: 1.5660687825126869
          fp32-2x2+16: 1.5728324364401358
          fp32-2x2+32: 1.5427236186621738
          fp32-2x2+64: 1.557360103588045
          int8-full: 1.5143224471850905
          int8-2x2+0: 1.5367074168524282
          int8-2x2+16: 1.4947391805539372
          int8-2x2+32: 1.5200337046027783
          int8-2x2+64: 1.5366193382537514
          int8-2x2@480x352: 1.0046494503493644
          tflite-2x2@480x352: 1.0004989710770182
          dis-fast: 1.086367251594561
          dis-medium: 1.0
