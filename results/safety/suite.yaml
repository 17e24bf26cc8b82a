# The jitter half of configs/bench/safety.yaml with the latency-aware delta_DC only, at the size
# issue 14 asks for: circle10 at 80 ms delay + uniform jitter 0..100 ms with delta_DC configured
# at 100 ms, modes all and cdd, 25 trials each = 50 runs per jitter step (300 runs). Run it into
# the same --out as safety.yaml (--trials 5) so the table shows the fixed-delta_DC curve beside.
name: safety_jitter
scenarios:
  - ../scenarios/safety/circle10_jitter0_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter20_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter40_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter60_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter80_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter100_adaptive_on.yaml
modes: [all, cdd]
delays_ms: [80]
delta_dc_ms: [100]
trials: 25
vary_map_seed: false
compute: fixed
write_states: none
