# Table I with and without perception: the paper's 3 drones crossing the 40 x 30 m forest in
# every delay-handling mode at 20/50/100 ms, once on the shared ground-truth map (perception off)
# and once with every drone sensing the forest with its own depth camera (160 x 120 px, 90 deg,
# 5 m, 15 Hz) and planning in the map it fused (perception on). Trial i flies forest seed 1 + i
# and simulation seed i in both, so each pair of runs sees the same forest. See README.md
# "Perception".
name: table1_perception
scenarios: [../scenarios/paper_table1.yaml]
modes: [none, all, cdd]
delays_ms: [20, 50, 100]
perception: [off, on]
trials: 100
vary_map_seed: true
compute: measured
write_states: sample
