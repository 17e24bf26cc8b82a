# A short 3-drone crossing for the distributed runtime (`swarmplan launch`) and its tests: the
# drones fly ~8 m across a 12 x 8 m room with two pillars, their straight paths meeting in the
# middle. About 6 s of flight at 2 m/s.
name: launch3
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
delay_check:
  mode: cdd
simulation:
  time_limit_s: 30
