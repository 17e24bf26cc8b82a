# The golden set: seed-pinned regression flights, each the case that a mechanism was added for,
# flown with and without it. Under fixed compute each flight is the same every time, so its
# outcome and figures are recorded in golden.csv beside this file; `make golden` flies the set
# and fails on any difference, `make golden-update` rewrites golden.csv on purpose (review the
# diff: a flipped outcome column means a case no longer shows what its name says). The
# mechanisms' own proofs are constructed scenes in the unit tests; these are the flights in
# which they were found.
name: golden
scenarios:
  # scale_10, forest 20, seed 19: with every solve in J_s's metric (as when the committed way was
  # added) and without it, drone 4 stops short of its goal from 17 s to the time limit; with the
  # committed way every drone is home. (Found by flying forests 1-24 that way: 1 of 24 stalled.
  # The first case, forest 6 seed 7, stopped showing it when the delay check's backoff came.)
  - {file: ../scenarios/scale_10.yaml, name: committed_way_shipped, map_seed: 20, seed: 19}
  - {file: ../scenarios/scale_10.yaml, name: committed_way_smooth, map_seed: 20, seed: 19,
     set: ['planner.solve=[smooth, slower, slower]']}
  - {file: ../scenarios/scale_10.yaml, name: committed_way_off, map_seed: 20, seed: 19,
     set: ['planner.solve=[smooth, slower, slower]',
           'planner.candidates=[straight, topo, peer_detours, waiting]']}
  # scale_32, forest 5, seed 4: with every solve preconditioned, converged plans dwell before a
  # narrow way between two boxes and a drone creeps and stalls short of its goal; solving plainly
  # first, every drone is home.
  - {file: ../scenarios/scale_32.yaml, name: plain_first_shipped, map_seed: 5, seed: 4}
  - {file: ../scenarios/scale_32.yaml, name: plain_first_off, map_seed: 5, seed: 4,
     set: ['planner.solve=[smooth, slower, slower]']}
  # live_circle20 at 300 ms (RMADER's largest delay), seed 1: without the delay check two drones
  # act on stale plans and collide; with it (δ_DC 350 ms) none do.
  - {file: ../scenarios/live_circle20.yaml, name: delay_check_cdd, seed: 1, delays_ms: [300]}
  - {file: ../scenarios/live_circle20.yaml, name: delay_check_none, seed: 1, delays_ms: [300],
     modes: [none]}
  # Table I's world seen by each drone's own camera (as before the occluded-layer prior), the
  # early back end (aim [give_way, guide, pin_goal], candidates [straight, topo], plain solve, no
  # polish margin, no preconditioner), cdd at 100 ms, forest 47, seed 46: drone 1 brakes for a
  # tree, and without the peer brake drone 2 flies into it (0.159 m); with it drone 2 brakes for
  # drone 1's brake (0.514 m). (Found by flying forests 31-70 without the peer brake at 321b54f:
  # 1 of 40 collided. The first case, forest 37 seed 36, needed no brake once the backoff came.)
  - {file: ../scenarios/golden/table1_seen_no_prior.yaml, name: peer_brake_on, map_seed: 47,
     seed: 46, delays_ms: [100], set: ['planner.aim=[give_way, guide, pin_goal]',
     'planner.candidates=[straight, topo]',
     'planner.solve=[plain, slower_if_infeasible, slower_if_infeasible]',
     'optimizer.polish_swarm_margin_m=0', 'optimizer.smoothness_preconditioner_mu=0']}
  - {file: ../scenarios/golden/table1_seen_no_prior.yaml, name: peer_brake_off, map_seed: 47,
     seed: 46, delays_ms: [100], set: ['planner.aim=[give_way, guide, pin_goal]',
     'planner.candidates=[straight, topo]',
     'planner.solve=[plain, slower_if_infeasible, slower_if_infeasible]',
     'optimizer.polish_swarm_margin_m=0', 'optimizer.smoothness_preconditioner_mu=0',
     'agent.peer_brake=off']}
  # live_gap_lossy seen by each drone's own camera, seed 4 (200 ms + jitter, 30 % loss): a drone
  # crosses the gap where the thin wall's far voxel layer was never seen; without the
  # occluded-layer prior that layer is free in its map and the drone grazes the corner (0.197 m
  # true clearance against its 0.2 m radius), with it 0.313 m. (Seeds 1-8 flown both ways at
  # 321b54f: only seed 4 grazed. The first case, seed 1, stopped grazing once the backoff came.)
  - {file: ../scenarios/golden/gap_lossy_seen.yaml, name: occluded_layer_on, seed: 4,
     delays_ms: [200]}
  - {file: ../scenarios/golden/gap_lossy_seen_no_prior.yaml, name: occluded_layer_off, seed: 4,
     delays_ms: [200]}
modes: [cdd]
delays_ms: [50]
trials: 1
vary_map_seed: false
compute: fixed
time_limit_s: 40
write_states: none
