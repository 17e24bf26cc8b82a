# The paper's comparison against the drone count (issue 15): RMADER-like (`all`, conflict rule),
# the EGO-Swarm-like baseline (`none`), the default cdd, the paper's literal CDD and the swept
# danger set, in the scale scenes of 10, 32 and 64 drones (forests at the paper's density, crossing
# groups of 5; scripts/gen_scale_scenarios.py), at 50 and 100 ms, measured compute (the charged
# planning time and the delay check's CPU are the figures compared). Variants:
# scripts/gen_danger_set_scenarios.py. 300 runs, about 30 min at --jobs 1 on this 2-core machine;
# scale_100 is left out for time (one flight of it is ~25 s; add it with its own --trials).
name: scale_comparison
scenarios:
  - {file: ../scenarios/danger_set/scale_10@conflict.yaml, modes: [none, all, cdd]}
  - {file: ../scenarios/danger_set/scale_10@literal.yaml}
  - {file: ../scenarios/danger_set/scale_10@swept.yaml}
  - {file: ../scenarios/danger_set/scale_32@conflict.yaml, modes: [none, all, cdd]}
  - {file: ../scenarios/danger_set/scale_32@literal.yaml}
  - {file: ../scenarios/danger_set/scale_32@swept.yaml}
  - {file: ../scenarios/danger_set/scale_64@conflict.yaml, modes: [none, all, cdd]}
  - {file: ../scenarios/danger_set/scale_64@literal.yaml}
  - {file: ../scenarios/danger_set/scale_64@swept.yaml}
modes: [cdd]
delays_ms: [50, 100]
trials: 10
vary_map_seed: true
compute: measured
write_states: sample
