# Golden set (configs/bench/golden.yaml): live_gap_lossy with every drone mapping the walls with
# its own depth camera.
name: gap_lossy_seen
map:
  bounds: {min: [-8, -8, 0], max: [8, 8, 2.5]}
  resolution_m: 0.1
  obstacles:
    - {type: box, min: [-0.1, -8, 0], max: [0.1, -0.6, 2.5]}
    - {type: box, min: [-0.1, 0.6, 0], max: [0.1, 8, 2.5]}
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  - {start: [-4, -2, 1.2], goal: [4, 2, 1.2]}
  - {start: [4, -2, 1.2], goal: [-4, 2, 1.2]}
  - {start: [-4, 0, 1.2], goal: [4, 0, 1.2]}
  - {start: [4, 0, 1.2], goal: [-4, 0, 1.2]}
  - {start: [-4, 2, 1.2], goal: [4, -2, 1.2]}
  - {start: [4, 2, 1.2], goal: [-4, -2, 1.2]}
network:
  delay_ms: 200
  jitter_ms: 100
  jitter: uniform
  loss_probability: 0.3
  seed: 3
delay_check:
  mode: cdd
simulation:
  time_limit_s: 90
  compute_model: fixed
  start_stagger_s: 0.5
perception: {enabled: on}
