# Six drones on a circle of radius 3.5 m fly to the opposite side (antipodal swap), for
# `swarmplan launch --vehicle px4` (ctest Px4Sitl.CircleOfSixAt100msDelay, docs/px4.md).
name: px4_circle6
map:
  bounds: {min: [-6, -6, 0], max: [6, 6, 2.5]}
  resolution_m: 0.2
vehicle:
  radius_m: 0.2
  v_max_mps: 1.5
  a_max_mps2: 2.0
agents:
  - {start: [3.5, 0.0, 1.2], goal: [-3.5, 0.0, 1.2]}
  - {start: [1.75, 3.03, 1.2], goal: [-1.75, -3.03, 1.2]}
  - {start: [-1.75, 3.03, 1.2], goal: [1.75, -3.03, 1.2]}
  - {start: [-3.5, 0.0, 1.2], goal: [3.5, 0.0, 1.2]}
  - {start: [-1.75, -3.03, 1.2], goal: [1.75, 3.03, 1.2]}
  - {start: [1.75, -3.03, 1.2], goal: [-1.75, 3.03, 1.2]}
network:
  delay_ms: 100
delay_check:
  mode: cdd
simulation:
  time_limit_s: 90
