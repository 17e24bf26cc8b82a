#!/usr/bin/env python3
"""The clock table of a bench directory (configs/bench/clock_offsets.yaml): per scene, offset
bound and delay, from every run's summary.json `clock` block (swarm/clock_sync.h): flights,
flights whose true offsets stay within agent.clock_offset_limit_ms and their collisions, flights
beyond it and how many of them a drone detected, alarms on flights within it, the largest true
disagreement between two drones, and the estimates' largest error against the true offsets, their
largest bound and the bound violations (every drone's final estimate of every peer). Error and
bound are printed to the µs: at one decimal the 1 µs bound floor of symmetric fixed links and an
error of 1e-12 ms both read 0.0, which hid whether anything was measured.

    scripts/clock_table.py results/clock_offsets > results/clock_offsets/clock.md
"""
import json
import pathlib
import sys
from collections import defaultdict


def main(d):
    cells = defaultdict(lambda: defaultdict(float))
    for f in sorted(pathlib.Path(d, "runs").glob("*/*/delay_*ms/trial_*/summary.json")):
        s = json.loads(f.read_text())
        scene, delay = f.parts[-5], int(f.parts[-3][6:-2])
        c, cell = s["clock"], cells[(scene, delay)]
        cell["flights"] += 1
        cf = bool(s.get("collision_free", True))
        if c["within_limit"]:
            cell["within"] += 1
            cell["within_collisions"] += 0 if cf else 1
            cell["alarms"] += 1 if c["detected"] else 0
        else:
            cell["beyond"] += 1
            cell["beyond_detected"] += 1 if c["detected"] else 0
            cell["beyond_collisions"] += 0 if cf else 1
        cell["max_true"] = max(cell["max_true"], c["max_true_disagreement_ms"])
        cell["max_err"] = max(cell["max_err"], c["max_estimate_error_ms"])
        cell["max_bound"] = max(cell["max_bound"], c["max_bound_ms"])
        cell["violations"] += c["bound_violations"]
        cell["reached"] += 1 if s.get("all_reached_goal") else 0
    print("| scene | delay ms | flights | within limit | collisions within | alarms within "
          "| beyond limit | detected | collisions beyond | all home | max true offset ms "
          "| max error ms | max bound ms | bound violations |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    tot = defaultdict(float)
    for (scene, delay), c in sorted(cells.items()):
        print(f"| {scene} | {delay} | {c['flights']:.0f} | {c['within']:.0f} | "
              f"{c['within_collisions']:.0f} | {c['alarms']:.0f} | {c['beyond']:.0f} | "
              f"{c['beyond_detected']:.0f} | {c['beyond_collisions']:.0f} | {c['reached']:.0f} | "
              f"{c['max_true']:.1f} | {c['max_err']:.3f} | {c['max_bound']:.3f} | "
              f"{c['violations']:.0f} |")
        for k, v in c.items():
            tot[k] = max(tot[k], v) if k.startswith("max") else tot[k] + v
    print(f"| **all** | | {tot['flights']:.0f} | {tot['within']:.0f} | "
          f"{tot['within_collisions']:.0f} | {tot['alarms']:.0f} | {tot['beyond']:.0f} | "
          f"{tot['beyond_detected']:.0f} | {tot['beyond_collisions']:.0f} | {tot['reached']:.0f} | "
          f"{tot['max_true']:.1f} | {tot['max_err']:.3f} | {tot['max_bound']:.3f} | "
          f"{tot['violations']:.0f} |")


if __name__ == "__main__":
    main(sys.argv[1])
