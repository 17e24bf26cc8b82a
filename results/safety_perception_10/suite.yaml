# Safety with perception (issue 14): the paper's Table I scene (3 drones crossing the 40 x 30 m
# forest) with every drone planning in the map its own depth camera fused, in the all and cdd
# modes at 20/50/100 ms, perception on and off ("both ways"). Emergency brakes happen with
# perception on (obstacles seen late); the target is 0
# drone-drone and 0 obstacle collisions. 2 x 3 x 2 x 70 = 840 runs. Trial i flies forest seed 1 + i
# and simulation seed i. Run it with `compute: measured` too (--compute is not a bench option:
# copy this file and change the key).
name: safety_perception
scenarios: [../scenarios/paper_table1.yaml]
modes: [all, cdd]
delays_ms: [20, 50, 100]
perception: [off, on]
trials: 70
vary_map_seed: true
compute: fixed
write_states: sample
