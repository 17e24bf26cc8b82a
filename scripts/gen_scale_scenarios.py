#!/usr/bin/env python3
"""Writes configs/scenarios/scale_<N>.yaml: forests for N drones at the paper's densities.

Map: x in [-20, 20] (40 m, as in the paper), y extent 3 m per drone, so the area (120 N m^2) is
proportional to N and N = 10 gives the paper's 40 x 30 m. Obstacles: the paper's density, 150 per
1200 m^2 (2/3 boxes, 1/3 cylinders, paper sizes). Drones: start at x = -12 every 3 m along the
west side, goals at x = +12 on the east side, mirrored in y within groups of 5 neighbours (as the
paper mirrors its 3 drones), so each group's paths cross in the middle of the forest.

Network: 50 ms delay and a radio range of RANGE_M (network.range_m): above the smallest range
the peers-in-range rule needs at these limits (docs/design.md, "10 to 1000 drones"; every run's
summary gives it as peers_in_range.min_radio_range_m, 72.3 m with the defaults), so the range
loses no message a drone would keep, and each drone's links are those to its neighbours.

Usage: scripts/gen_scale_scenarios.py [N ...]   (default: 10 32 64 100 1000)
"""
import sys

SPACING_M = 3.0
GROUP = 5
HALF_X = 20.0
START_X, GOAL_X = -12.0, 12.0
RANGE_M = 75.0


def scenario(n):
    width = SPACING_M * n
    ys = [-width / 2 + SPACING_M / 2 + SPACING_M * i for i in range(n)]
    agents = []
    for g in range(0, n, GROUP):
        members = ys[g:g + GROUP]
        centre = sum(members) / len(members)
        for y in members:
            agents.append((y, 2 * centre - y))
    area = 2 * HALF_X * width
    obstacles = round(150 * area / 1200)
    boxes = round(obstacles * 2 / 3)
    cylinders = obstacles - boxes
    lines = [
        f"# Scale benchmark, {n} drones (written by scripts/gen_scale_scenarios.py; see there).",
        f"# Map 40 x {width:g} m = {area:g} m^2 ({area / n:g} m^2 per drone), {obstacles} obstacles",
        "# (paper density: 150 per 1200 m^2). Drones fly west -> east, goals mirrored in y within",
        f"# groups of {GROUP} so that each group's paths cross.",
        f"name: scale_{n}",
        "map:",
        f"  bounds: {{min: [{-HALF_X:g}, {-width / 2:g}, 0], max: [{HALF_X:g}, {width / 2:g}, 2]}}",
        "  resolution_m: 0.2",
        "  generator:",
        "    type: forest",
        "    seed: 1",
        f"    num_boxes: {boxes}",
        f"    num_cylinders: {cylinders}",
        "    box_side_min_m: 0.4",
        "    box_side_max_m: 1.2",
        "    cylinder_radius_min_m: 0.2",
        "    cylinder_radius_max_m: 0.5",
        "    clear_radius_m: 1.5",
        "    min_gap_m: 0.6",
        "vehicle:",
        "  radius_m: 0.2",
        "  v_max_mps: 2.0",
        "  a_max_mps2: 2.0",
        "agents:",
    ]
    for y0, y1 in agents:
        lines.append(f"  - {{start: [{START_X:g}, {y0:g}, 1.0], goal: [{GOAL_X:g}, {y1:g}, 1.0]}}")
    lines += [
        "network:",
        "  delay_ms: 50",
        f"  range_m: {RANGE_M:g}",
        "planner:",
        "  mode: cdd",
        "simulation:",
        "  time_limit_s: 60",
        "  compute_model: fixed",
    ]
    return "\n".join(lines) + "\n"


def main():
    counts = [int(a) for a in sys.argv[1:]] or [10, 32, 64, 100, 1000]
    for n in counts:
        path = f"configs/scenarios/scale_{n}.yaml"
        with open(path, "w") as f:
            f.write(scenario(n))
        print("wrote", path)


if __name__ == "__main__":
    main()
