# Smoke benchmark, a few trials of each shipped suite's scenario (< 5 min on 2 cores, see
# README.md): the paper forest, RMADER's circle and the 10-drone scale forest, every mode, at
# 100 ms delay, with the simulated time limit cut to 25 s (runs that deadlock otherwise fly the
# scenarios' full 60 s), plus the paper forest with perception on (every drone maps the forest
# with its own depth camera; results.csv column `perception`). δ_DC follows the scenario rule
# (delay + 50 ms).
name: quick
scenarios:
  - ../scenarios/paper_table1.yaml
  - ../scenarios/circle10.yaml
  - ../scenarios/scale_10.yaml
  - {file: ../scenarios/paper_table1.yaml, perception: on}
modes: [none, all, cdd]
delays_ms: [100]
time_limit_s: 25
trials: 2
vary_map_seed: true
compute: measured
write_states: sample
