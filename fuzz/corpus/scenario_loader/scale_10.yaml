# Scale benchmark, 10 drones (written by scripts/gen_scale_scenarios.py; see there).
# Map 40 x 30 m = 1200 m^2 (120 m^2 per drone), 150 obstacles
# (paper density: 150 per 1200 m^2). Drones fly west -> east, goals mirrored in y within
# groups of 5 so that each group's paths cross.
name: scale_10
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
agents:
  - {start: [-12, -13.5, 1.0], goal: [12, -1.5, 1.0]}
  - {start: [-12, -10.5, 1.0], goal: [12, -4.5, 1.0]}
  - {start: [-12, -7.5, 1.0], goal: [12, -7.5, 1.0]}
  - {start: [-12, -4.5, 1.0], goal: [12, -10.5, 1.0]}
  - {start: [-12, -1.5, 1.0], goal: [12, -13.5, 1.0]}
  - {start: [-12, 1.5, 1.0], goal: [12, 13.5, 1.0]}
  - {start: [-12, 4.5, 1.0], goal: [12, 10.5, 1.0]}
  - {start: [-12, 7.5, 1.0], goal: [12, 7.5, 1.0]}
  - {start: [-12, 10.5, 1.0], goal: [12, 4.5, 1.0]}
  - {start: [-12, 13.5, 1.0], goal: [12, 1.5, 1.0]}
network:
  delay_ms: 50
delay_check:
  mode: cdd
simulation:
  time_limit_s: 60
  compute_model: fixed
