# RMADER's delay sweep (Kondo et al.): 10 drones on a 10 m circle flying to the antipodes, no
# obstacles, delays 0-300 ms with RMADER's δ_DC (75/125/175/250/350 ms), 100 trials per cell.
# Differences from RMADER's setup: starts are simultaneous (RMADER staggers them by 0.25 s).
name: rmader_circle
scenarios: [../scenarios/circle10.yaml]
modes: [none, all, cdd]
delays_ms: [0, 50, 100, 200, 300]
delta_dc_ms: [75, 125, 175, 250, 350]
trials: 100
vary_map_seed: false
compute: measured
write_states: sample
