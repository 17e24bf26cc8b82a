# Two formations of 6 drones on 1 m grids (y in {-1, 0, 1}, z in {0.8, 1.8}) 8 m apart
# swap places, each goal mirrored in y: neighbours' goals are 1 m apart.
# Written by scripts/gen_liveness_scenarios.py.
name: live_formation
map:
  bounds: {min: [-7, -5, 0], max: [7, 5, 2.6]}
  resolution_m: 0.2
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  - {start: [-4, -1, 0.8], goal: [4, 1, 0.8]}
  - {start: [4, -1, 0.8], goal: [-4, 1, 0.8]}
  - {start: [-4, 0, 0.8], goal: [4, 0, 0.8]}
  - {start: [4, 0, 0.8], goal: [-4, 0, 0.8]}
  - {start: [-4, 1, 0.8], goal: [4, -1, 0.8]}
  - {start: [4, 1, 0.8], goal: [-4, -1, 0.8]}
  - {start: [-4, -1, 1.8], goal: [4, 1, 1.8]}
  - {start: [4, -1, 1.8], goal: [-4, 1, 1.8]}
  - {start: [-4, 0, 1.8], goal: [4, 0, 1.8]}
  - {start: [4, 0, 1.8], goal: [-4, 0, 1.8]}
  - {start: [-4, 1, 1.8], goal: [4, -1, 1.8]}
  - {start: [4, 1, 1.8], goal: [-4, -1, 1.8]}
network:
  delay_ms: 50
delay_check:
  mode: cdd
simulation:
  time_limit_s: 60
  compute_model: fixed
  start_stagger_s: 0.5
