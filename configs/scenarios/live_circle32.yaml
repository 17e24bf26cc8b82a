# 32 drones evenly spaced on a circle of radius 10.0 m at z = 1 m, each flying to
# the antipodal point (RMADER's circle, crowded).
# Written by scripts/gen_liveness_scenarios.py.
name: live_circle32
map:
  bounds: {min: [-12.0, -12.0, 0], max: [12.0, 12.0, 2]}
  resolution_m: 0.2
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  circle: {count: 32, radius_m: 10.0, z_m: 1.0, center: [0, 0]}
network:
  delay_ms: 50
delay_check:
  mode: cdd
simulation:
  time_limit_s: 120
  compute_model: fixed
  start_stagger_s: 0.5
