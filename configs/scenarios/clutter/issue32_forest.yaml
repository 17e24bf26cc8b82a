# Issue 32's forest: 8 drones cross a seeded 25 x 20 x 2.5 m forest two ways (120 boxes, 60
# cylinders, gaps >= 0.6 m, 0.1 m voxels, 100 ms), each drone with its own camera. Flown as
# swarmplan sim configs/scenarios/clutter/issue32_forest.yaml --map-seed S --seed S (docs/design.md
# section 8 quotes S = 2..5).
name: issue32_forest
map:
  bounds: {min: [-12.5, -10, 0], max: [12.5, 10, 2.5]}
  resolution_m: 0.1
  generator:
    type: forest
    seed: 7
    num_boxes: 120
    num_cylinders: 60
    box_side_min_m: 0.4
    box_side_max_m: 1.0
    cylinder_radius_min_m: 0.2
    cylinder_radius_max_m: 0.4
    clear_radius_m: 1.0
    min_gap_m: 0.6
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
  mass_kg: 0.98
  inertia_kgm2: [0.0025, 0.0021, 0.0043]
agents:
  - {start: [-11.0, -6.0, 1.2], goal: [11.0, 6.0, 1.2]}
  - {start: [-11.0, -2.0, 1.2], goal: [11.0, 2.0, 1.2]}
  - {start: [-11.0,  2.0, 1.2], goal: [11.0, -2.0, 1.2]}
  - {start: [-11.0,  6.0, 1.2], goal: [11.0, -6.0, 1.2]}
  - {start: [11.0, -6.0, 1.2], goal: [-11.0, 6.0, 1.2]}
  - {start: [11.0, -2.0, 1.2], goal: [-11.0, 2.0, 1.2]}
  - {start: [11.0,  2.0, 1.2], goal: [-11.0, -2.0, 1.2]}
  - {start: [11.0,  6.0, 1.2], goal: [-11.0, -6.0, 1.2]}
network:
  delay_ms: 100
agent:
  horizon_m: 7.0
delay_check:
  mode: cdd
perception: {enabled: true}
simulation:
  time_limit_s: 120
  goal_tolerance_m: 0.3
  compute_model: fixed
  fixed_compute_ms: 10
  seed: 1
