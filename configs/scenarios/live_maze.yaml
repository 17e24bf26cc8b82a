# 6 drones cross a maze (16 x 16 m, 4 m corridors, walls 2.5 m high, the paper's future
# work): the only way from the west hall to the east hall winds through every corridor.
# Written by scripts/gen_liveness_scenarios.py.
name: live_maze
map:
  bounds: {min: [-8, -8, 0], max: [8, 8, 2.5]}
  resolution_m: 0.1
  obstacles:
    - {type: box, min: [-8, -8, 0], max: [8, -7.8, 2.5]}
    - {type: box, min: [-8, 7.8, 0], max: [8, 8, 2.5]}
    - {type: box, min: [-8, -8, 0], max: [-7.8, 8, 2.5]}
    - {type: box, min: [7.8, -8, 0], max: [8, 8, 2.5]}
    - {type: box, min: [-4.1, -7.8, 0], max: [-3.9, 3.8, 2.5]}
    - {type: box, min: [-0.1, -3.8, 0], max: [0.1, 7.8, 2.5]}
    - {type: box, min: [3.9, -7.8, 0], max: [4.1, 3.8, 2.5]}
    - {type: box, min: [-2, -0.1, 0], max: [-0.1, 0.1, 2.5]}
    - {type: box, min: [0.1, 1.9, 0], max: [2, 2.1, 2.5]}
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  - {start: [-6, -6, 1], goal: [6, -6, 1]}
  - {start: [6, -6, 1], goal: [-6, -6, 1]}
  - {start: [-6, -3, 1.5], goal: [6, -3, 1.5]}
  - {start: [6, -3, 1.5], goal: [-6, -3, 1.5]}
  - {start: [-2, 6, 1], goal: [2, -6, 1]}
  - {start: [2, -6, 1], goal: [-2, 6, 1]}
network:
  delay_ms: 50
delay_check:
  mode: cdd
simulation:
  time_limit_s: 120
  compute_model: fixed
  start_stagger_s: 0.5
