# Beyond both papers: 10, 32, 64 and 100 drones crossing forests at the paper's obstacle density
# with the area proportional to the drone count (scripts/gen_scale_scenarios.py). results.csv
# records each run's peak memory (worker process ru_maxrss) and real-time factor. The 100-drone
# runs take minutes each on 2 cores: start with --trials 2.
name: scale
scenarios:
  - ../scenarios/scale_10.yaml
  - ../scenarios/scale_32.yaml
  - ../scenarios/scale_64.yaml
  - ../scenarios/scale_100.yaml
modes: [none, all, cdd]
delays_ms: [50, 100]
trials: 10
vary_map_seed: true
compute: measured
write_states: sample
