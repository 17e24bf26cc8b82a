# Six drones on a circle of radius 4 m fly to the opposite side (antipodal swap), for
# `swarmplan launch --vehicle px4` (ctest Px4Sitl.CircleOfSixAt100msDelay, docs/px4.md). At
# 1 m/s: PX4 SITL lags its setpoint by 0.16-0.36 s (docs/px4.md, "Measured"), so the tracking
# error stays nearer the bound each drone's radius is widened by.
name: px4_circle6
map:
  bounds: {min: [-6, -6, 0], max: [6, 6, 2.5]}
  resolution_m: 0.2
vehicle:
  radius_m: 0.2
  v_max_mps: 1.0
  a_max_mps2: 1.5
agents:
  - {start: [4.0, 0.0, 1.2], goal: [-4.0, 0.0, 1.2]}
  - {start: [2.0, 3.46, 1.2], goal: [-2.0, -3.46, 1.2]}
  - {start: [-2.0, 3.46, 1.2], goal: [2.0, -3.46, 1.2]}
  - {start: [-4.0, 0.0, 1.2], goal: [4.0, 0.0, 1.2]}
  - {start: [-2.0, -3.46, 1.2], goal: [2.0, 3.46, 1.2]}
  - {start: [2.0, -3.46, 1.2], goal: [-2.0, 3.46, 1.2]}
network:
  delay_ms: 100
delay_check:
  mode: cdd
simulation:
  time_limit_s: 60
