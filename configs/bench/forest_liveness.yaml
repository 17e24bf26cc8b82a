# Liveness in the scale forests (the paper's obstacle density, crossing groups of 5): every drone
# home? The scale suite's measured runs found drones that never arrived there (a topology
# flip-flop, fixed by L9, and a creep in a narrow gap between two boxes); fixed compute, so a
# failing run can be flown again with `swarmplan sim ... --seed i --map-seed (scenario seed + i)`.
# 40 runs, 81 s at --jobs 1 on this 2-core machine (loaded by other suites).
name: forest_liveness
scenarios:
  - ../scenarios/scale_10.yaml
  - ../scenarios/scale_32.yaml
modes: [cdd]
delays_ms: [50, 100]
trials: 10
vary_map_seed: true
compute: fixed
write_states: sample
