# Platform file: Coral Dev Board Mini companion computer (merged after the mode file).
# The EdgeTPU delegate (libedgetpu.so.1) must be installed on the board; without it startup fails with one line.
source: /dev/video0  # -, string: the forward camera (V4L2)
camera:
  width: 640  # px, 16-4096: capture width requested from the camera
  height: 480  # px, 16-4096: capture height requested from the camera
  fps: 30.0  # Hz, 1-240: capture rate requested from the camera
  fourcc: MJPG  # -, string: MJPG keeps USB bandwidth low at 640x480@30
  hfov_deg: 90.0  # deg, 10-179: horizontal field of view of the shipped lens
perception:
  backend: edgetpu  # -, one of auto|onnx|tflite|edgetpu|dis: full-int8 TFLite on the EdgeTPU delegate
  model_path: models/edgeflownet-int8_edgetpu.tflite  # -, string: output of `edgetpu_compiler -s models/edgeflownet-int8.tflite` (see models/README.md)
  chunks: 2x2  # -, string: 4 chunks of 240x176, the fixed batch of the .tflite
  threads: 4  # -, 1-64: CPU threads for the parts off the TPU (4 A53 cores)
mavlink:
  url: /dev/ttyS1,921600  # -, string: UART to the flight controller's TELEM port, baud 921600
failsafe:
  max_age_ms: 200.0  # ms, 20-2000: oldest perception the behaviour may act on
logging:
  log_dir: /var/log/efn-pilot  # -, string: systemd LogsDirectory of the unit
