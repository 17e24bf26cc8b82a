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
modes: [cdd]
delays_ms: [50]
trials: 1
vary_map_seed: false
compute: fixed
time_limit_s: 40
write_states: none
