# launch3 (configs/scenarios/launch3.yaml) with drone 1's clock 400 ms behind the others': beyond
# agent.clock_offset_limit_ms (250 ms); every drone must exit 6 before its first plan.
name: launch3_one_400ms_behind
map:
  bounds: {min: [-6, -4, 0], max: [6, 4, 2]}
  resolution_m: 0.2
  obstacles:
    - {type: cylinder, center: [0.0, 2.2], radius_m: 0.4, z_min_m: 0.0, z_max_m: 2.0}
    - {type: cylinder, center: [0.0, -2.2], radius_m: 0.4, z_min_m: 0.0, z_max_m: 2.0}
vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0
agents:
  - {start: [-4.0, -2.0, 1.0], goal: [4.0, 2.0, 1.0]}
  - {start: [-4.0, 0.0, 1.0], goal: [4.0, 0.0, 1.0]}
  - {start: [-4.0, 2.0, 1.0], goal: [4.0, -2.0, 1.0]}
network:
  delay_ms: 20
  clock_offset_ms: [0, -400, 0]
delay_check:
  mode: cdd
simulation:
  time_limit_s: 30
