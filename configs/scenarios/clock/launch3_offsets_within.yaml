# launch3 (configs/scenarios/launch3.yaml) with the drones' clocks 100 ms ahead, agreeing and
# 100 ms behind: pairs disagree by up to 200 ms, within agent.clock_offset_limit_ms (250 ms).
# `swarmplan launch` injects each drone's offset (agent --clock-offset-ms); the drones must
# measure, correct and widen, and fly collision-free, every drone home.
name: launch3_offsets_within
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
  clock_offset_ms: [100, 0, -100]
delay_check:
  mode: cdd
simulation:
  time_limit_s: 30
