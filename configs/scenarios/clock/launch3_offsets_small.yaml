# launch3 (configs/scenarios/launch3.yaml) with clocks 30 ms behind, 20 ms ahead and agreeing
# (an NTP-synchronized swarm's worst case is smaller): within agent.clock_offset_limit_ms; the
# drones must fly collision-free, every drone home.
name: launch3_offsets_small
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
  clock_offset_ms: [-30, 20, 0]
delay_check:
  mode: cdd
simulation:
  time_limit_s: 30
