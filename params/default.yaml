# efn-pilot daemon parameters (generated from the schema; every key: unit, allowed range, doc)
mode: dodge  # -, one of free_space|gap|dodge: navigation mode
source: sim:dodge  # -, string: frame source: /dev/videoN, N, video file, image folder, gst:PIPELINE, sim:SCENARIO
camera:
  width: 640  # px, 16-4096: capture width requested from the device (files keep their own)
  height: 480  # px, 16-4096: capture height requested from the device (files keep their own)
  fps: 30.0  # Hz, 1-240: capture rate requested from the device
  fourcc: MJPG  # -, string: V4L2 pixel format (4 chars; empty = driver default)
  hfov_deg: 90.0  # deg, 10-179: horizontal field of view, for the intrinsics
  file_pacing: realtime  # -, one of realtime|asap: video files/folders: realtime = at their own fps (stale frames dropped), asap = one frame per read, as fast as consumed
  folder_fps: 30.0  # Hz, 0.1-1000: playback rate of an image folder in realtime pacing
  loop: false  # -, true/false: restart files/folders at their end instead of ending (soak runs)
  reconnect_initial_s: 0.2  # s, 0.01-10: first reconnect delay after a device vanished (doubles each try)
  reconnect_max_s: 5.0  # s, 0.1-120: longest reconnect delay
  read_timeout_s: 0.05  # s, 0.001-5: longest wait for a new frame in one main-loop iteration
perception:
  backend: auto  # -, one of auto|onnx|tflite|edgetpu|dis: flow engine; auto = tflite if available, else onnx, else dis
  model_path: models/edgeflownet-int8.onnx  # -, string: flow model file (.onnx; tflite/edgetpu use the .tflite beside it or models/edgeflownet-int8.tflite)
  chunks: 2x2  # -, string: chunk grid ROWSxCOLS run as one batch; 1x1 = full frame
  overlap_px: 0  # px, 0-128: each chunk extends this far past the interior seams (hard cut when stitching)
  threads: 2  # -, 1-64: intra-op threads of the backend
  work_width: 480  # px, 0-4096: frames are resized to this width before inference; 0 = input width
  work_height: 352  # px, 0-4096: frames are resized to this height before inference; 0 = input height
  flow_grid_width_px: 120  # px, 0-4096: flow handed to the behaviours is box-averaged to about this width (an integer reduction, see grid_shape; the behaviours' grid_width_px should match); 0 = full input resolution
  pair_stride: 1  # frames, 1-10: flow runs from the frame this many frames back to the newest one: a longer parallax baseline (the flow grows with it, the estimator's px error does not) at the same latency; 1 = consecutive frames
  work_interpolation: auto  # -, one of auto|area|linear: how frames are resized to the work size: area (box average when shrinking), linear (bilinear), auto = area only when shrinking 2x or more (a 640x480 camera -> 480x352: linear, 0.3 ms instead of 1.5 ms per frame; flow-dev Middlebury 640x480 EPE 4.99 vs 4.96 with area)
  dis_preset: medium  # -, one of ultrafast|fast|medium: OpenCV DIS preset when backend is dis (or auto falls back to it)
  coarse_pass: false  # -, true/false: also run the whole frame resized to one chunk's size and take large motion from it (coarse_fusion.py; +25% inference with a batch-1 interpreter, which the tflite backend opens itself; edgetpu opens the compiled batch-1 file models/edgeflownet-int8-b1_edgetpu.tflite when it exists (`efn-pilot export --coarse-tflite`, then edgetpu_compiler on both files), else pads the coarse frame to the compiled batch of 4 with a warning). Measured (session 27, efn-pilot eval): flow-dev int8 2x2 FlyingChairs 3.66 -> 3.24 px, Middlebury 1.35 -> 1.27; TFLite 2x2 at 480x352 3.70 -> 3.34, 1.52 -> 1.50; but the held-out real stereo pairs at 480x352 3.85 -> 4.04 (native-size 2x2 4.20 -> 3.94); closed loop: dodge 47/50 -> 47/50 (in-loop flow EPE 0.20 -> 0.13 px), gap 46/50 -> 46/50, static not run: off until a candidate-style comparison says otherwise
  coarse_blend_lo_px: 12.0  # px of the work frame, 0-1000: coarse_pass: below this coarse-pass speed the chunks' flow is kept
  coarse_blend_hi_px: 24.0  # px of the work frame, 0-1000: coarse_pass: from this coarse-pass speed on its flow is used alone (linear blend in between; must be > coarse_blend_lo_px)
  refine_pass: false  # -, true/false: run the chunks a second time on frame 1 and frame 2 warped back by the first flow, and add the residual flow where the first flow is fast (warp_refine.py; 2x the network time). Measured (session 28, efn-pilot eval, shipped int8 files): held-out real stereo pairs TFLite 2x2 at 480x352 3.85 -> 3.05 px (DIS medium 3.43; 2.76 with coarse_pass too); flow-dev FlyingChairs 3.70 -> 3.57, Middlebury 1.52 -> 1.43; closed loop (lockstep sim, results/sim/s28-refine-*.json): static 25/25 of seeds 1-25, dodge 47/50 -> 48/50, gap 46/50 -> 48/50. On a behaviours' grid the residual is decoded onto the grid and blended there (session 29: host work 5.7 ms p50 vs 1.7 plain, bench-s29-refine-grid.json); with that path and +10 ms control latency charged: dodge 1-50 48/50, gap 101-150 46/50 (as without it; s29-refine-grid-*.json). Off by default: it doubles the network time per frame (on a Coral ~10 -> ~20 ms: efn-pilot maxspeed V_max 15.9 -> 13.4 m/s at the same per-frame DR; it does not raise DR in the sim)
  refine_gate_lo_px: 4.0  # px of the work frame, 0-1000: refine_pass: below this first-pass speed the first flow is kept as is
  refine_gate_hi_px: 8.0  # px of the work frame, 0-1000: refine_pass: from this first-pass speed on the residual is added in full (linear in between; must be > refine_gate_lo_px)
  prealign: true  # -, true/false: move each chunk's frame-2 window by the chunk's dominant translation (phase correlation of the grey chunks) before the network, and add the shift back to its flow (prealign.py; host work only, the network runs once). On by default from session 39. Measured (session 38, efn-pilot eval, the session-35 int8 files, 2x2 chunks, no overlap): flow-dev FlyingChairs 3.476 -> 3.021 px (DIS medium 3.699), Middlebury 1.184 -> 1.054, Yosemite 0.619 -> 0.619; held-out real stereo pairs 3.998 -> 2.806 (DIS medium 3.425); TFLite at 480x352 FlyingChairs 3.584 -> 3.138, held-out 3.688 -> 2.788; the session-40 files (average of 421000-423000, trained on pre-aligned pairs): FlyingChairs 3.404 -> 2.981, held-out 3.983 -> 2.655; the average of 432000-434000: 3.432 -> 2.917, held-out 4.035 -> 2.684; the average of 447000-449000 (session 42): 3.428 -> 2.938, held-out 3.999 -> 2.679; the shipped average of 479000-481000 (session 45): 3.452 -> 2.887, held-out 3.914 -> 2.635; closed loop (session 39, TFLite 240x176, results/sim/s39-*.json): static 50/50 and dodge 45/50 as without it, gap 44/50 against 48/50 without (the gap's small flow becomes a large residual behind the wall's shift), so params/gap.yaml turns it off. Cost: about +0.5 ms p50 host work per frame at 480x352 (results/eval/prealign.md); false = the network sees the chunks as they are
  prealign_min_shift_px: 4.0  # px of the work frame, 0-1000: prealign: a measured shift shorter than this is not applied
  prealign_min_response: 0.05  # -, 0-1: prealign: a shift whose phase-correlation peak response is below this is not applied (no clear dominant translation)
  prealign_max_sad_ratio: 0.7  # -, 0-10: prealign: a shift is applied only where the chunks' mean absolute grey difference at it is under this times the one at zero shift (most of the chunk moves by it; prealign.py)
  prealign_downsample: 2  # -, one of 1|2|4: prealign: the grey chunks are box-averaged by this factor before the phase correlation (the shift is still applied in whole work px)
mavlink:
  url: udpout:127.0.0.1:14550  # -, string: udpin:HOST:PORT | udpout:HOST:PORT | tcp:HOST:PORT | /dev/DEVICE,BAUD (udpin binds and answers peers it heard; udpout sends)
  setpoint_rate_hz: 20.0  # Hz, 2-100: setpoint stream rate (ArduPilot needs >= 10 Hz for GUID_TIMEOUT)
  fresh_max_rate_hz: 60.0  # Hz, 0-200: a new command goes out at once (no wait for the stream slot), at most this often; 0 = only at setpoint_rate_hz
  heartbeat_hz: 1.0  # Hz, 0.2-10: companion HEARTBEAT rate
  telemetry_rate_hz: 20.0  # Hz, 1-100: rate requested for ATTITUDE and LOCAL_POSITION_NED
  telemetry_stale_s: 0.5  # s, 0.05-10: an ATTITUDE / LOCAL_POSITION_NED older than this counts as absent: no derotation, no velocity-based logic (10 periods at 20 Hz)
  source_system: 1  # -, 1-255: our MAVLink system id (the vehicle's, for a companion computer)
  source_component: 191  # -, 1-255: our component id (191 = MAV_COMP_ID_ONBOARD_COMPUTER)
  target_system: 1  # -, 1-255: the flight controller's system id
  target_component: 1  # -, 1-255: the flight controller's component id
  vehicle_timeout_s: 3.0  # s, 0.5-30: no vehicle HEARTBEAT this long = link lost (stop sending)
  signing_key_file: ''  # -, string: MAVLink2 signing key: 32 raw bytes or 64 hex chars; empty = unsigned
  allow_unsigned_in: false  # -, true/false: with signing: also accept unsigned incoming messages
  sitl_arm_takeoff: false  # -, true/false: allow the daemon to set GUIDED, arm and take off (SITL/sim only)
  takeoff_alt_m: 1.5  # m, 0.3-50: takeoff altitude for sitl_arm_takeoff
  brake_after_s: 2.0  # s, 0-60: seconds of hold (failed health) before the pilot switches to BRAKE; 0 = never
  ack_timeout_s: 3.0  # s, 0.1-30: how long to wait for a COMMAND_ACK
  max_speed_m_s: 10.0  # m/s, 0.1-50: last-line envelope: a commanded velocity longer than this is scaled down to it, direction kept (the behaviours' own limits are lower; this catches a bug or a bad tune before it reaches the vehicle)
  max_accel_m_s2: 30.0  # m/s^2, 0.1-100: last-line envelope on the commanded acceleration vector (the dodge governor's A_max defaults to 19.62)
  max_yaw_rate_rad_s: 6.0  # rad/s, 0.1-20: last-line envelope on the commanded yaw rate
failsafe:
  max_age_ms: 200.0  # ms, 20-2000: oldest perception (capture -> setpoint) the behaviour may act on; older or no new frame for this long -> hold
  startup_grace_s: 5.0  # s, 0-120: BOOT state after start: hold without alarm while camera, model and link come up
  hold_validity_s: 0.3  # s, 0.05-3: validity of each hold setpoint (re-issued every loop while unhealthy)
  fault_clear_frames: 3  # frames, 1-100: consecutive good frames that clear a perception/NaN fault
logging:
  log_dir: ''  # -, string: folder for flight-*.jsonl and mavlink-*.tlog (empty = none)
  flight_log: true  # -, true/false: write the per-frame JSON-lines flight log into log_dir
  tlog: true  # -, true/false: record outgoing and incoming MAVLink into a .tlog in log_dir
  viz_path: ''  # -, string: write a debug video (frame | flow, overlays) to this .mp4 (empty = none)
  viz_fps: 15.0  # Hz, 1-120: frame rate written into the debug video
  level: info  # -, one of debug|info|warning|error: stderr log level
free_space:
  cruise_speed_m_s: 1.0  # m/s, 0-20: forward speed when the view is clear (capped by the governor)
  goal_bearing_rad: 0.0  # rad, -1.5-1.5: goal direction relative to the heading (+ = right)
  goal_weight: 0.5  # 1/rad, 0-10: column cost per rad away from the goal (nearness cost is 0..1)
  grid_rows: 4  # -, 1-32: rows of the pooling grid over the band
  grid_cols: 9  # -, 2-64: columns of the pooling grid (steering resolution)
  band_top_frac: 0.15  # -, 0-0.9: top of the image band used (fraction of height; skips the ceiling)
  band_bottom_frac: 0.8  # -, 0.1-1: bottom of the band (fraction of height; skips the floor)
  eccentricity_min: 0.15  # -, 0.01-2: floor of the normalised radius in the nearness normalisation
  foe_from_velocity: true  # -, true/false: with velocity telemetry: normalise by the distance from the focus of expansion at the direction of travel (else the image centre)
  max_foe_offset: 1.0  # -, 0-5: the focus of expansion is clamped to this normalised offset (1 = 45 deg)
  nearness_ref_1_s: 0.5  # 1/s, 0.01-100: nearness at which a column costs 1 (costs scale with max(this, max column))
  steer: lateral  # -, one of lateral|yaw|both: how to steer: lateral velocity, yaw rate or both
  lateral_gain_m_s_rad: 2.0  # m/s/rad, 0-20: lateral speed per rad of target bearing
  max_lateral_m_s: 1.0  # m/s, 0-10: lateral speed limit
  lateral_slew_m_s2: 2.0  # m/s^2, 0.01-50: lateral speed rate limit
  yaw_gain_1_s: 1.5  # 1/s, 0-20: yaw rate per rad of target bearing
  max_yaw_rate_rad_s: 1.0  # rad/s, 0-6: yaw rate limit
  yaw_slew_rad_s2: 3.0  # rad/s^2, 0.01-100: yaw rate rate limit
  smoothing_tau_s: 0.15  # s, 0-5: low-pass time constant of the steering outputs
  deadband_rad: 0.03  # rad, 0-0.5: target bearings inside this steer straight
  loom_slow_1_s: 0.5  # 1/s, 0.01-100: inverse time to contact where forward speed starts to drop
  loom_stop_1_s: 1.0  # 1/s, 0.02-200: inverse time to contact where forward speed reaches zero
  use_uncertainty: true  # -, true/false: weight pixels down by their predicted flow uncertainty
  uncertainty_scale_px: 1.0  # px, 0.01-100: uncertainty at which a pixel's weight halves
  min_cell_weight: 0.2  # -, 0-1: cells with less valid weight than this count as blocked
  max_flow_px: 500.0  # px, 1-100000: flow magnitudes above this are clipped
  min_valid_frac: 0.3  # -, 0-1: hold when less of the flow than this is finite
  grid_width_px: 120  # px, 0-4096: flow is box-averaged to about this width first (0 = full resolution)
  command_validity_s: 0.3  # s, 0.02-3: validity of each command
gap:
  explore_speed_m_s: 0.6  # m/s, 0-3: lateral speed of the exploratory manoeuvre
  explore_period_s: 2.4  # s, 0.2-20: period of the left/right exploratory square wave
  min_explore_s: 0.5  # s, 0-10: exploration before detection starts
  give_up_s: 20.0  # s, 1-600: hold when no gap is centred within this time from the start
  min_parallax_rad_s: 0.06  # rad/s, 0.001-10: wall flow (angular, |flow|/f) below this cannot separate the gap
  min_translation_m_s: 0.12  # m/s, 0-5: with velocity telemetry: detect only while translating at least this fast across the view
  max_detect_rate_rad_s: 0.35  # rad/s, 0.01-20: with attitude telemetry: detect only while body rates are below this (derotation residue looks like parallax)
  gap_flow_ratio: 0.65  # -, 0.05-0.95: gap core: flow magnitude below this times the wall's
  gap_extent_ratio: 0.8  # -, 0.05-0.99: gap extent (hysteresis): connected pixels below this ratio around a core (flow estimators blur the gap's edge)
  ratio_alpha: 0.35  # -, 0.01-1: weight of each usable frame in the running average of the flow-ratio map (1 = this frame only; averaging beats flow noise on sub-pixel parallax)
  blur_px: 5  # px, 1-31: box blur of the flow magnitude before thresholding (odd, 1 = none)
  min_gap_area_frac: 0.01  # -, 0.0001-0.9: smallest gap region, fraction of the image
  min_clearance_px: 4.0  # px, 0-500: smallest distance from safe point to the gap's edge
  allow_border_gap: false  # -, true/false: accept regions touching the image border (e.g. above the wall)
  confirm_frames: 3  # -, 1-100: consecutive detections that confirm the gap
  lost_frames: 10  # -, 1-1000: consecutive failed detections (with parallax) that lose it
  miss_min_speed_m_s: 0.3  # m/s, 0-5: with velocity telemetry: a failed detection counts toward lost_frames only while moving across the view at least this fast (aligning is slow, and a learned estimator's gap fades below its noise well before exact flow's)
  align_gate_rad: 0.1  # rad, 0.005-3: while aligning, a detection whose safe point is farther than this from the tracked one is a miss, not an update (a wrong region must not yank the target)
  safe_point_blend: 0.5  # -, 0-1: weight of a new detection in the tracked safe point
  k_lateral_m_s_rad: 1.5  # m/s/rad, 0-20: K2: lateral speed per rad of horizontal safe-point error
  k_vertical_m_s_rad: 1.5  # m/s/rad, 0-20: K1: vertical speed per rad of vertical safe-point error
  max_align_m_s: 0.6  # m/s, 0-5: lateral/vertical speed limit while aligning
  align_forward_m_s: 0.0  # m/s, 0-3: K3*V: forward speed while aligning
  centre_tol_rad: 0.03  # rad, 0.001-0.5: safe point within this of the image centre counts as centred
  settle_frames: 5  # -, 1-100: consecutive centred frames before traversing
  settle_speed_m_s: 0.15  # m/s, 0.01-5: with velocity telemetry: a frame counts as centred only while the speed across the view is below this (the drift while braking would carry the vehicle off the safe point)
  traverse_speed_m_s: 1.0  # m/s, 0-10: forward speed through the gap (capped by the governor)
  traverse_s: 3.0  # s, 0.1-60: forward flight through the gap when the wall distance is unknown
  traverse_margin_m: 1.0  # m, 0-20: flight past the wall distance estimated from parallax and speed
  traverse_max_s: 10.0  # s, 0.1-120: longest forward flight through the gap
  use_uncertainty: true  # -, true/false: exclude high-uncertainty pixels (flow boundaries) from the gap region
  uncertainty_max_px: 2.0  # px, 0.01-100: pixels with more uncertainty than this are not gap
  max_flow_px: 500.0  # px, 1-100000: flow magnitudes above this are clipped
  min_valid_frac: 0.3  # -, 0-1: hold when less of the flow than this is finite
  grid_width_px: 120  # px, 0-4096: flow is box-averaged to about this width first (0 = full resolution)
  command_validity_s: 0.3  # s, 0.02-3: validity of each command
  max_accel_m_s2: 1.5  # m/s^2, 0.1-50: slew limit of the commanded velocity (holds are immediate): a velocity step tilts the vehicle in one frame, and the flow of that frame (rates of several rad/s) is useless for detection and for tracking the gap
dodge:
  residual_min_px_s: 60.0  # px/s, 1-100000: obstacle pixels: flow minus the background median above this
  residual_mad_k: 4.0  # -, 0-50: ... and above k times the residual's median absolute deviation
  min_area_frac: 0.002  # -, 1e-05-0.5: smallest obstacle region, fraction of the image
  max_area_frac: 0.6  # -, 0.01-1: regions larger than this are ego-motion, not an obstacle
  use_uncertainty: true  # -, true/false: lower the threshold where the predicted uncertainty is high (object boundaries)
  uncertainty_hi_px: 1.5  # px, 0.01-100: uncertainty above which a pixel counts as uncertain
  uncertainty_relax: 0.5  # -, 0.05-1: threshold multiplier at uncertain pixels
  confirm_fraction: 0.5  # -, 0.01-1: confirmed when seen in ceil(fraction*N) of the last N frames
  accel_m_s2: 6.0  # m/s^2, 0.1-100: dodge acceleration (clamped to the governor's A_max)
  dodge_s: 0.4  # s, 0.02-5: duration of the acceleration
  hold_s: 2.0  # s, 0-60: zero-velocity brake and hold after the dodge
  rearm: true  # -, true/false: watch again after the hold (False: stay in hold until reset)
  motion_min_px_s: 30.0  # px/s, 0-10000: obstacle motion below this: escape straight away from it
  default_escape: up  # -, one of up|down|left|right: escape direction when the obstacle sits on the image centre
  max_flow_px: 500.0  # px, 1-100000: flow magnitudes above this are clipped
  min_valid_frac: 0.3  # -, 0-1: hold when less of the flow than this is finite
  grid_width_px: 120  # px, 0-4096: flow is box-averaged to about this width first (0 = full resolution)
  command_validity_s: 0.2  # s, 0.02-3: validity of each command
governor:
  speed_cap_m_s: 2.0  # m/s, 0-30: configured forward speed cap, whatever the latency
  safety_factor: 0.8  # -, 0.05-1: fraction of the model's V_max actually allowed
  detection_range_m: 3.5  # m, 0.1-50: Z: distance at which obstacles are first seen
  detection_rate: 0.7  # -, 0.01-0.999: per-frame detection rate DR of the perception
  detection_rate_safe: 0.99  # -, 0.5-0.99999: required cumulative detection rate DR_s
  a_max_m_s2: 19.62  # m/s^2, 0.5-100: A_max: maximum lateral acceleration
  inertia_kg_m2: 0.002  # kg m^2, 1e-06-1: I: moment of inertia about the roll/pitch axis
  m_max_n_m: 1.5  # N m, 0.001-100: M_max: maximum roll/pitch moment
  body_radius_m: 0.105  # m, 0.01-2: R_b: radius of the vehicle plus margin
  online: true  # -, true/false: use the measured latency (False: latency_prior_s only)
  latency_prior_s: 0.05  # s, 0-2: perception latency assumed before any measurement
  latency_alpha: 0.1  # -, 0.001-1: EWMA weight of each new latency sample
  latency_dev_k: 1.3  # -, 0-5: estimate = mean + k * mean absolute deviation (1.3 ~ p90)
  latency_max_s: 2.0  # s, 0.01-10: latency samples are clamped to this (never ignored)
derotation:
  enabled: true  # -, true/false: subtract the rotational flow predicted from the body rates
  max_rate_rad_s: 10.0  # rad/s, 0.1-100: body rates above this are treated as bad telemetry (no derotation)
sim_vehicle:
  tau_s: 0.25  # s, 0.01-5: first-order time constant of the velocity (and accel) response
  accel_max_m_s2: 19.6133  # m/s^2, 0.1-50: limit on |horizontal acceleration|
  accel_z_max_m_s2: 8.0  # m/s^2, 0.1-50: limit on |vertical acceleration|
  tilt_max_deg: 45.0  # deg, 1-80: lean-angle limit; caps horizontal accel at g*tan(tilt)
  latency_s: 0.03  # s, 0-1: control latency: a target takes effect this long after it is given
  attitude_tau_s: 0.1  # s, 0-1: time constant of the lean angle (and so the horizontal acceleration) following a velocity target's demand, like ArduCopter's ATC_INPUT_TC (Copter default 0.15 s, freestyle tunes 0.04 s; 0.1 = a crisp small quad); 0 = at once, as every trial before session 17 flew: a braking step from 1 m/s then pitches the camera up to 20 deg in one 33 ms frame (image flow 30+ px at 240 px width), which no flight controller does, and the trials' flow error was 2-4x what it is at 0.1 on the same seeds (results/sim/inloop-probe-s17.json)
  yaw_rate_max_rad_s: 3.5  # rad/s, 0.01-20: limit on |yaw rate|
  yaw_p_per_s: 4.0  # 1/s, 0.1-50: gain from yaw error to yaw rate for absolute yaw targets
  ground: true  # -, true/false: clamp the vehicle at the ground plane z = 0 (NED)
