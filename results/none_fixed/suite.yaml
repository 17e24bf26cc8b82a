# Which compute model makes the EGO-Swarm-like mode look safe or unsafe (issue 15)? Mode none
# on RMADER's circle with staggered starts (live_circle10: every trial a distinct flight) under
# fixed compute, and the unstaggered circle10 (one flight per delay under fixed compute, so
# one trial); configs/bench/none_measured.yaml is the same grid under measured compute.
name: none_fixed
scenarios: [../scenarios/live_circle10.yaml, {file: ../scenarios/circle10.yaml, trials: 1}]
modes: [none]
delays_ms: [0, 50, 100, 200, 300]
trials: 20
vary_map_seed: false
compute: fixed
write_states: sample
