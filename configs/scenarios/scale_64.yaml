# Scale benchmark, 64 drones (written by scripts/gen_scale_scenarios.py; see there).
# Map 40 x 192 m = 7680 m^2 (120 m^2 per drone), 960 obstacles
# (paper density: 150 per 1200 m^2). Drones fly west -> east, goals mirrored in y within
# groups of 5 so that each group's paths cross.
name: scale_64
map:
  bounds: {min: [-20, -96, 0], max: [20, 96, 2]}
  resolution_m: 0.2
  generator:
    type: forest
    seed: 1
    num_boxes: 640
    num_cylinders: 320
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
  - {start: [-12, -94.5, 1.0], goal: [12, -82.5, 1.0]}
  - {start: [-12, -91.5, 1.0], goal: [12, -85.5, 1.0]}
  - {start: [-12, -88.5, 1.0], goal: [12, -88.5, 1.0]}
  - {start: [-12, -85.5, 1.0], goal: [12, -91.5, 1.0]}
  - {start: [-12, -82.5, 1.0], goal: [12, -94.5, 1.0]}
  - {start: [-12, -79.5, 1.0], goal: [12, -67.5, 1.0]}
  - {start: [-12, -76.5, 1.0], goal: [12, -70.5, 1.0]}
  - {start: [-12, -73.5, 1.0], goal: [12, -73.5, 1.0]}
  - {start: [-12, -70.5, 1.0], goal: [12, -76.5, 1.0]}
  - {start: [-12, -67.5, 1.0], goal: [12, -79.5, 1.0]}
  - {start: [-12, -64.5, 1.0], goal: [12, -52.5, 1.0]}
  - {start: [-12, -61.5, 1.0], goal: [12, -55.5, 1.0]}
  - {start: [-12, -58.5, 1.0], goal: [12, -58.5, 1.0]}
  - {start: [-12, -55.5, 1.0], goal: [12, -61.5, 1.0]}
  - {start: [-12, -52.5, 1.0], goal: [12, -64.5, 1.0]}
  - {start: [-12, -49.5, 1.0], goal: [12, -37.5, 1.0]}
  - {start: [-12, -46.5, 1.0], goal: [12, -40.5, 1.0]}
  - {start: [-12, -43.5, 1.0], goal: [12, -43.5, 1.0]}
  - {start: [-12, -40.5, 1.0], goal: [12, -46.5, 1.0]}
  - {start: [-12, -37.5, 1.0], goal: [12, -49.5, 1.0]}
  - {start: [-12, -34.5, 1.0], goal: [12, -22.5, 1.0]}
  - {start: [-12, -31.5, 1.0], goal: [12, -25.5, 1.0]}
  - {start: [-12, -28.5, 1.0], goal: [12, -28.5, 1.0]}
  - {start: [-12, -25.5, 1.0], goal: [12, -31.5, 1.0]}
  - {start: [-12, -22.5, 1.0], goal: [12, -34.5, 1.0]}
  - {start: [-12, -19.5, 1.0], goal: [12, -7.5, 1.0]}
  - {start: [-12, -16.5, 1.0], goal: [12, -10.5, 1.0]}
  - {start: [-12, -13.5, 1.0], goal: [12, -13.5, 1.0]}
  - {start: [-12, -10.5, 1.0], goal: [12, -16.5, 1.0]}
  - {start: [-12, -7.5, 1.0], goal: [12, -19.5, 1.0]}
  - {start: [-12, -4.5, 1.0], goal: [12, 7.5, 1.0]}
  - {start: [-12, -1.5, 1.0], goal: [12, 4.5, 1.0]}
  - {start: [-12, 1.5, 1.0], goal: [12, 1.5, 1.0]}
  - {start: [-12, 4.5, 1.0], goal: [12, -1.5, 1.0]}
  - {start: [-12, 7.5, 1.0], goal: [12, -4.5, 1.0]}
  - {start: [-12, 10.5, 1.0], goal: [12, 22.5, 1.0]}
  - {start: [-12, 13.5, 1.0], goal: [12, 19.5, 1.0]}
  - {start: [-12, 16.5, 1.0], goal: [12, 16.5, 1.0]}
  - {start: [-12, 19.5, 1.0], goal: [12, 13.5, 1.0]}
  - {start: [-12, 22.5, 1.0], goal: [12, 10.5, 1.0]}
  - {start: [-12, 25.5, 1.0], goal: [12, 37.5, 1.0]}
  - {start: [-12, 28.5, 1.0], goal: [12, 34.5, 1.0]}
  - {start: [-12, 31.5, 1.0], goal: [12, 31.5, 1.0]}
  - {start: [-12, 34.5, 1.0], goal: [12, 28.5, 1.0]}
  - {start: [-12, 37.5, 1.0], goal: [12, 25.5, 1.0]}
  - {start: [-12, 40.5, 1.0], goal: [12, 52.5, 1.0]}
  - {start: [-12, 43.5, 1.0], goal: [12, 49.5, 1.0]}
  - {start: [-12, 46.5, 1.0], goal: [12, 46.5, 1.0]}
  - {start: [-12, 49.5, 1.0], goal: [12, 43.5, 1.0]}
  - {start: [-12, 52.5, 1.0], goal: [12, 40.5, 1.0]}
  - {start: [-12, 55.5, 1.0], goal: [12, 67.5, 1.0]}
  - {start: [-12, 58.5, 1.0], goal: [12, 64.5, 1.0]}
  - {start: [-12, 61.5, 1.0], goal: [12, 61.5, 1.0]}
  - {start: [-12, 64.5, 1.0], goal: [12, 58.5, 1.0]}
  - {start: [-12, 67.5, 1.0], goal: [12, 55.5, 1.0]}
  - {start: [-12, 70.5, 1.0], goal: [12, 82.5, 1.0]}
  - {start: [-12, 73.5, 1.0], goal: [12, 79.5, 1.0]}
  - {start: [-12, 76.5, 1.0], goal: [12, 76.5, 1.0]}
  - {start: [-12, 79.5, 1.0], goal: [12, 73.5, 1.0]}
  - {start: [-12, 82.5, 1.0], goal: [12, 70.5, 1.0]}
  - {start: [-12, 85.5, 1.0], goal: [12, 94.5, 1.0]}
  - {start: [-12, 88.5, 1.0], goal: [12, 91.5, 1.0]}
  - {start: [-12, 91.5, 1.0], goal: [12, 88.5, 1.0]}
  - {start: [-12, 94.5, 1.0], goal: [12, 85.5, 1.0]}
network:
  delay_ms: 50
  range_m: 75
delay_check:
  mode: cdd
simulation:
  time_limit_s: 60
  compute_model: fixed
