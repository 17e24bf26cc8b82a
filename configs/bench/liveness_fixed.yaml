# Liveness (issue 13): crowded scenes in which drones must get past each other: circles of 10, 20
# and 32 drones, a wall with one 1.2 m gap, a corridor swap on two layers with stacked goals, a
# formation swap with goals on a 1 m grid, and a maze (configs/scenarios/live_*.yaml, written by
# scripts/gen_liveness_scenarios.py). Every scene staggers its drones' first plans by a seeded
# delay of up to 0.5 s, so trials differ under fixed compute. Target: every drone home in 100 %
# of the runs, 0 collisions.
name: liveness_fixed
scenarios:
  - ../scenarios/live_circle10.yaml
  - ../scenarios/live_circle20.yaml
  - ../scenarios/live_circle32.yaml
  - ../scenarios/live_gap.yaml
  - ../scenarios/live_corridor.yaml
  - ../scenarios/live_formation.yaml
  - ../scenarios/live_maze.yaml
modes: [all, cdd]
delays_ms: [0, 50, 100]
trials: 20
vary_map_seed: false
compute: fixed
write_states: sample
