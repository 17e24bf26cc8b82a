# The paper's comparison with its own definitions (issue 15), on the paper's Table I world:
# EGO-Swarm-like (none), RMADER-like (all) under both failure rules, CDD with the literal t_max
# (100 ms) and with the horizon t_max (horizon / v_max), and the swept danger set, at the paper's
# delays, 100 trials per cell (trial i: forest seed 1 + i, simulation seed i), measured compute.
# RMADER as the paper describes it (publication rule) never gets home (60 s runs): 3 trials.
# Variants: scripts/gen_danger_set_scenarios.py. 1518 runs, about 15 min at --jobs 2.
name: paper_comparison
scenarios:
  - {file: ../scenarios/danger_set/paper_table1@conflict.yaml, modes: [none, all, cdd]}
  - {file: ../scenarios/danger_set/paper_table1@publication.yaml, modes: [all, cdd], trials: 3}
  - {file: ../scenarios/danger_set/paper_table1@literal.yaml}
  - {file: ../scenarios/danger_set/paper_table1@swept.yaml}
modes: [cdd]
delays_ms: [20, 50, 100]
trials: 100
vary_map_seed: true
compute: measured
write_states: sample
