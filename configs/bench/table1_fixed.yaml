# The paper's Table I: 3 drones crossing the 40 x 30 m forest, EGO-Swarm-like (none),
# RMADER-like (all) and CDD delay handling at 20/50/100 ms one-way delay, 100 trials per cell.
# Trial i flies forest seed 1 + i and simulation seed i. Scenario paths are relative to this file
# (or to the repository root). See README.md "Benchmark suites".
name: table1_fixed
scenarios: [../scenarios/paper_table1.yaml]
modes: [none, all, cdd]
delays_ms: [20, 50, 100]
trials: 100
vary_map_seed: true
compute: fixed
write_states: sample
