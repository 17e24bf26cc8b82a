# Which peers the cdd mode watches (issue 15): Alg. 2's end points with the literal t_max
# (100 ms) and with t_max = horizon / v_max, against the swept danger set, under both failure
# rules, in crowded circles at 50/100/200 ms with fixed compute. 12 variants x 3 delays x 30
# trials = 1080 runs. The `all` reference: fly circle10_<rule>_endpoints_horizon with --mode all
# (the danger set is not used in mode all). Generated variants: scripts/gen_danger_set_scenarios.py.
name: danger_set
scenarios:
  - ../scenarios/danger_set/circle10_publication_endpoints_literal.yaml
  - ../scenarios/danger_set/circle10_publication_endpoints_horizon.yaml
  - ../scenarios/danger_set/circle10_publication_swept.yaml
  - ../scenarios/danger_set/circle10_conflict_endpoints_literal.yaml
  - ../scenarios/danger_set/circle10_conflict_endpoints_horizon.yaml
  - ../scenarios/danger_set/circle10_conflict_swept.yaml
  - ../scenarios/danger_set/live_circle20_publication_endpoints_literal.yaml
  - ../scenarios/danger_set/live_circle20_publication_endpoints_horizon.yaml
  - ../scenarios/danger_set/live_circle20_publication_swept.yaml
  - ../scenarios/danger_set/live_circle20_conflict_endpoints_literal.yaml
  - ../scenarios/danger_set/live_circle20_conflict_endpoints_horizon.yaml
  - ../scenarios/danger_set/live_circle20_conflict_swept.yaml
modes: [cdd]
delays_ms: [50, 100, 200]
trials: 30
vary_map_seed: false
compute: fixed
write_states: sample
