# Perception in the narrow scenes: every drone plans in the map its own depth camera fused
# (the defaults: unknown space free but for the occluded layer behind each hit) through a wall's
# only 1.2 m gap (also over a bad radio: live_gap_lossy, 0-100 ms jitter, 30 % loss), a maze and
# a two-layer corridor
# (configs/scenarios/live_*.yaml). Thin walls seen from one side and corners passed close are
# where a fused map is most wrong. Target: 0 obstacle and 0 drone collisions, every drone home.
# 4 x 2 x 10 = 80 runs, about 6 min at --jobs 2 on 2 cores (README: --trials 20).
name: perception_liveness
scenarios:
  - ../scenarios/live_gap.yaml
  - ../scenarios/live_gap_lossy.yaml
  - ../scenarios/live_maze.yaml
  - ../scenarios/live_corridor.yaml
modes: [cdd]
delays_ms: [50, 200]
perception: [on]
trials: 10
vary_map_seed: false
compute: fixed
write_states: sample
