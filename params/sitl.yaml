# Platform file: ArduPilot SITL or the built-in simulator (merged after the mode file).
# Lets the daemon set GUIDED, arm and take off by itself; never use it on a real vehicle.
mavlink:
  sitl_arm_takeoff: true  # -, true/false: daemon sets GUIDED, arms and takes off (SITL/sim only)
  takeoff_alt_m: 1.5  # m, 0.3-50: takeoff altitude
failsafe:
  startup_grace_s: 10.0  # s, 0-120: SITL boots slowly; hold without alarm this long
