# Which peers the cdd mode watches, and whether the paper's literal CDD is safe (issue 15):
# crowded scenes at 50/100/200 ms with fixed compute (every trial a distinct flight: seeded start
# stagger in the circles, forest seed 1 + i in scale_32). Variants (scripts/gen_danger_set_
# scenarios.py): literal = the paper's CDD (publication rule, t_max 100 ms), swept = the swept
# danger set (publication rule), conflict = RMADER's rule (mode all: the RMADER-like mode; cdd:
# the horizon end points, which check what all checks), publication in mode all = RMADER as the
# paper describes it (never gets home in a crowd: few trials).
# Full size: literal 1002 runs, swept 1005, conflict 132, publication 12; about 100 min at --jobs 2
# on 2 cores (run it in stages: --trials 40 first; runs already on disk are skipped).
name: danger_set
scenarios:
  - {file: ../scenarios/danger_set/live_circle10@literal.yaml, trials: 270}
  - {file: ../scenarios/danger_set/live_circle10@swept.yaml, trials: 170}
  - {file: ../scenarios/danger_set/live_circle10@conflict.yaml, modes: [all, cdd], trials: 10}
  - {file: ../scenarios/danger_set/live_circle10@publication.yaml, modes: [all], trials: 2}
  - {file: ../scenarios/danger_set/live_circle20@literal.yaml, trials: 24}
  - {file: ../scenarios/danger_set/live_circle20@swept.yaml, trials: 20}
  - {file: ../scenarios/danger_set/live_circle20@conflict.yaml, modes: [all, cdd], trials: 4}
  - {file: ../scenarios/danger_set/live_circle20@publication.yaml, modes: [all], trials: 1}
  - {file: ../scenarios/danger_set/scale_32@literal.yaml, trials: 40}
  - {file: ../scenarios/danger_set/scale_32@swept.yaml, trials: 145}
  - {file: ../scenarios/danger_set/scale_32@conflict.yaml, modes: [all, cdd], trials: 8}
  - {file: ../scenarios/danger_set/scale_32@publication.yaml, modes: [all], trials: 1}
modes: [cdd]
delays_ms: [50, 100, 200]
trials: 30
vary_map_seed: true
compute: fixed
time_limit_s: 60
write_states: sample
