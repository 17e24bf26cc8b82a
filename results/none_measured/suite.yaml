# Which compute model makes the EGO-Swarm-like mode look safe or unsafe (issue 15)? Mode none
# on RMADER's circle with staggered starts (live_circle10) and simultaneous ones (circle10)
# under measured compute;
# configs/bench/none_fixed.yaml is the same grid under fixed compute.
name: none_measured
scenarios: [../scenarios/live_circle10.yaml, ../scenarios/circle10.yaml]
modes: [none]
delays_ms: [0, 50, 100, 200, 300]
trials: 10
vary_map_seed: false
compute: measured
write_states: sample
