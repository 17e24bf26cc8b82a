# 8 drones swap ends of a 2.4 m wide, 20 m long corridor, on two altitude layers
# (z = 1 and 2 m) with goals stacked 1.0 m apart vertically.
# Written by scripts/gen_liveness_scenarios.py.
name: live_corridor
map:
  bounds: {min: [-14, -6, 0], max: [14, 6, 3]}
  resolution_m: 0.2
  obstacles:
    - {type: box, min: [-10, -6, 0], max: [10, -1.2, 3]}
    - {type: box, min: [-10, 1.2, 0], max: [10, 6, 3]}
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  - {start: [-12, -0.6, 1], goal: [12, -0.6, 1]}
  - {start: [12, -0.6, 1], goal: [-12, -0.6, 1]}
  - {start: [-12, 0.6, 1], goal: [12, 0.6, 1]}
  - {start: [12, 0.6, 1], goal: [-12, 0.6, 1]}
  - {start: [-12, -0.6, 2], goal: [12, -0.6, 2]}
  - {start: [12, -0.6, 2], goal: [-12, -0.6, 2]}
  - {start: [-12, 0.6, 2], goal: [12, 0.6, 2]}
  - {start: [12, 0.6, 2], goal: [-12, 0.6, 2]}
network:
  delay_ms: 50
delay_check:
  mode: cdd
simulation:
  time_limit_s: 120
  compute_model: fixed
  start_stagger_s: 0.5
