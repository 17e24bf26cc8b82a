# Golden set (configs/bench/golden.yaml): Table I's world with every drone mapping the forest with
# its own depth camera, without the occluded-layer prior (as before it was added).
name: table1_seen_no_prior
map:
  bounds: {min: [-20, -15, 0], max: [20, 15, 2]}
  resolution_m: 0.2
  generator:
    type: forest
    seed: 1
    num_boxes: 100
    num_cylinders: 50
    box_side_min_m: 0.4
    box_side_max_m: 1.2
    cylinder_radius_min_m: 0.2
    cylinder_radius_max_m: 0.5
    clear_radius_m: 1.5
    min_gap_m: 0.6
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
  mass_kg: 0.98
  inertia_kgm2: [0.0025, 0.0021, 0.0043]
agents:
  - {start: [-10.0, -4.0, 1.0], goal: [10.0, 4.0, 1.0]}
  - {start: [-10.0,  0.0, 1.0], goal: [10.0, 0.0, 1.0]}
  - {start: [-10.0,  4.0, 1.0], goal: [10.0, -4.0, 1.0]}
network:
  delay_ms: 50
  jitter_ms: 0
  jitter: uniform
  loss_probability: 0.0
planner:
  max_topo_paths: 5
agent:
  horizon_m: 7.0
delay_check:
  mode: cdd
  failure_rule: conflict
simulation:
  time_limit_s: 60
  goal_tolerance_m: 0.3
  compute_model: fixed
  fixed_compute_ms: 10
  seed: 1
perception: {enabled: on, fusion: {occluded_layer: off}}
