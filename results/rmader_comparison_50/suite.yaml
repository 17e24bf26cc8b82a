# RMADER's circle (10 drones, 10 m, antipodal swap, simultaneous starts) with the paper's
# definitions (issue 15): none, all under both failure rules, CDD literal / horizon t_max, swept,
# at RMADER's delays and δ_DC, measured compute (the planning time varies, so trials differ).
# RMADER as the paper describes it (publication rule, mode all) never leaves the starts: 2 trials.
# Variants: scripts/gen_danger_set_scenarios.py. 510 runs, about 15 min at --jobs 2.
name: rmader_comparison
scenarios:
  - {file: ../scenarios/danger_set/circle10@conflict.yaml, modes: [none, all, cdd]}
  - {file: ../scenarios/danger_set/circle10@publication.yaml, modes: [all], trials: 2}
  - {file: ../scenarios/danger_set/circle10@literal.yaml}
  - {file: ../scenarios/danger_set/circle10@swept.yaml}
modes: [cdd]
delays_ms: [0, 50, 100, 200, 300]
delta_dc_ms: [75, 125, 175, 250, 350]
trials: 20
vary_map_seed: false
compute: measured
write_states: sample
