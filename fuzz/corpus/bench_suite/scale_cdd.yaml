# The scale suite cut to what fits a session on 2 cores: RMADER-like and CDD at 100 ms, one
# forest per drone count. Same scenarios as scale.yaml.
name: scale_cdd
scenarios:
  - ../scenarios/scale_10.yaml
  - ../scenarios/scale_32.yaml
  - ../scenarios/scale_64.yaml
  - ../scenarios/scale_100.yaml
modes: [all, cdd]
delays_ms: [100]
trials: 1
vary_map_seed: true
compute: measured
write_states: sample
