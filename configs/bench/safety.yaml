# Safety under a network worse than the configured delta_DC (issue 14): circle10 (10 drones,
# antipodal swap) at 80 ms delay with delta_DC configured at 100 ms, fixed compute.
#  - jitter sweep: uniform jitter 0..100 ms (latency up to 180 ms), latency-aware delta_DC on/off;
#  - loss sweep: 0/10/20/30 % of deliveries lost, re-publication of the committed trajectory
#    every 0.5 s on/off.
# The network and inbound settings are scenario variants (scripts/gen_safety_scenarios.py):
# the suite format has mode and delay axes only. Full size: 20 x 2 x 10 = 400 runs.
name: safety
scenarios:
  - ../scenarios/safety/circle10_jitter0_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter0_adaptive_off.yaml
  - ../scenarios/safety/circle10_jitter20_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter20_adaptive_off.yaml
  - ../scenarios/safety/circle10_jitter40_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter40_adaptive_off.yaml
  - ../scenarios/safety/circle10_jitter60_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter60_adaptive_off.yaml
  - ../scenarios/safety/circle10_jitter80_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter80_adaptive_off.yaml
  - ../scenarios/safety/circle10_jitter100_adaptive_on.yaml
  - ../scenarios/safety/circle10_jitter100_adaptive_off.yaml
  - ../scenarios/safety/circle10_loss0_republish_on.yaml
  - ../scenarios/safety/circle10_loss0_republish_off.yaml
  - ../scenarios/safety/circle10_loss10_republish_on.yaml
  - ../scenarios/safety/circle10_loss10_republish_off.yaml
  - ../scenarios/safety/circle10_loss20_republish_on.yaml
  - ../scenarios/safety/circle10_loss20_republish_off.yaml
  - ../scenarios/safety/circle10_loss30_republish_on.yaml
  - ../scenarios/safety/circle10_loss30_republish_off.yaml
modes: [all, cdd]
delays_ms: [80]
delta_dc_ms: [100]
trials: 10
vary_map_seed: false
compute: fixed
write_states: none
