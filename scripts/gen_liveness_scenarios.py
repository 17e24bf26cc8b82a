#!/usr/bin/env python3
"""Writes configs/scenarios/live_*.yaml: crowded scenes where drones must get past each other.

The liveness suite (configs/bench/liveness.yaml) flies them. Every scene staggers the drones'
first plans by a seeded random delay (simulation.start_stagger_s), so that every trial differs
even under fixed compute and without a forest.

  live_circle10   RMADER's circle (10 drones, 10 m) with staggered starts
  live_circle20   20 drones on an 8 m circle, each to the antipodal point
  live_circle32   32 drones on a 10 m circle
  live_gap        6 drones swapping sides of a wall through one 1.2 m wide gap
  live_gap_lossy  the same over a bad radio (200 ms, 0-100 ms jitter, 30 % loss)
  live_corridor   8 drones swapping ends of a 2.4 m wide, 20 m long corridor on two altitude
                  layers, goals stacked 1.0 m apart vertically
  live_formation  2 x 6 drones on 1 m grids swapping places (goals 1 m apart)
  live_maze       6 drones crossing a maze of walls with 4 m corridors

Usage: scripts/gen_liveness_scenarios.py
"""
import math
import os

OUT = os.path.join(os.path.dirname(__file__), "..", "configs", "scenarios")

VEHICLE = """vehicle:
  radius_m: 0.2
  v_max_mps: 2.0
  a_max_mps2: 2.0"""


def tail(time_limit_s, stagger_s=0.5, network="  delay_ms: 50\n"):
    return f"""network:
{network}planner:
  mode: cdd
simulation:
  time_limit_s: {time_limit_s}
  compute_model: fixed
  start_stagger_s: {stagger_s}
"""


def fmt_vec(v):
    return "[" + ", ".join(f"{x + 0.0:g}" for x in v) + "]"


def agents_block(pairs):
    return "agents:\n" + "".join(
        f"  - {{start: {fmt_vec(s)}, goal: {fmt_vec(g)}}}\n" for s, g in pairs)


def box(lo, hi):
    return f"    - {{type: box, min: {fmt_vec(lo)}, max: {fmt_vec(hi)}}}\n"


def write(name, comment, body):
    path = os.path.join(OUT, f"{name}.yaml")
    with open(path, "w") as f:
        f.write("".join(f"# {line}\n" for line in comment.splitlines()))
        f.write("# Written by scripts/gen_liveness_scenarios.py.\n")
        f.write(f"name: {name}\n")
        f.write(body)
    print(path)


def circle(n, radius, time_limit):
    half = radius + 2
    write(f"live_circle{n}",
          f"{n} drones evenly spaced on a circle of radius {radius} m at z = 1 m, each flying to\n"
          "the antipodal point (RMADER's circle, crowded).",
          f"""map:
  bounds: {{min: [{-half}, {-half}, 0], max: [{half}, {half}, 2]}}
  resolution_m: 0.2
{VEHICLE}
agents:
  circle: {{count: {n}, radius_m: {radius}, z_m: 1.0, center: [0, 0]}}
{tail(time_limit)}""")


def gap(name="live_gap", extra_comment="", network="  delay_ms: 50\n"):
    # Wall at x in [-0.1, 0.1] across the map, gap of 1.2 m at y in [-0.6, 0.6], full height.
    obstacles = "  obstacles:\n" + box([-0.1, -8, 0], [0.1, -0.6, 2.5]) + box(
        [-0.1, 0.6, 0], [0.1, 8, 2.5])
    pairs = []
    for i, y in enumerate([-2.0, 0.0, 2.0]):
        pairs.append(([-4.0, y, 1.2], [4.0, -y, 1.2]))
        pairs.append(([4.0, y, 1.2], [-4.0, -y, 1.2]))
    write(name, "6 drones swap sides of a wall through its only gap, 1.2 m wide (the drones\n"
          "are 0.4 m wide and keep 0.5 m apart: one at a time)." + extra_comment,
          f"""map:
  bounds: {{min: [-8, -8, 0], max: [8, 8, 2.5]}}
  resolution_m: 0.1
{obstacles}{VEHICLE}
{agents_block(pairs)}{tail(90, network=network)}""")


def corridor():
    # Corridor x in [-10, 10], walls outside |y| > 1.2; open halls at both ends.
    obstacles = "  obstacles:\n" + box([-10, -6, 0], [10, -1.2, 3]) + box([-10, 1.2, 0],
                                                                        [10, 6, 3])
    ends = [(y, z) for z in (1.0, 2.0) for y in (-0.6, 0.6)]
    pairs = []
    for y, z in ends:
        pairs.append(([-12.0, y, z], [12.0, y, z]))
        pairs.append(([12.0, y, z], [-12.0, y, z]))
    write("live_corridor",
          "8 drones swap ends of a 2.4 m wide, 20 m long corridor, on two altitude layers\n"
          "(z = 1 and 2 m) with goals stacked 1.0 m apart vertically.",
          f"""map:
  bounds: {{min: [-14, -6, 0], max: [14, 6, 3]}}
  resolution_m: 0.2
{obstacles}{VEHICLE}
{agents_block(pairs)}{tail(120)}""")


def formation():
    cells = [(y, z) for z in (0.8, 1.8) for y in (-1.0, 0.0, 1.0)]
    pairs = []
    for y, z in cells:
        pairs.append(([-4.0, y, z], [4.0, -y, z]))
        pairs.append(([4.0, y, z], [-4.0, -y, z]))
    write("live_formation",
          "Two formations of 6 drones on 1 m grids (y in {-1, 0, 1}, z in {0.8, 1.8}) 8 m apart\n"
          "swap places, each goal mirrored in y: neighbours' goals are 1 m apart.",
          f"""map:
  bounds: {{min: [-7, -5, 0], max: [7, 5, 2.6]}}
  resolution_m: 0.2
{VEHICLE}
{agents_block(pairs)}{tail(60)}""")


def maze():
    # 16 x 16 m, walls 0.2 m thick and 2.5 m high, corridors 4 m wide, 4 m openings.
    walls = [
        ([-8, -8, 0], [8, -7.8, 2.5]), ([-8, 7.8, 0], [8, 8, 2.5]),
        ([-8, -8, 0], [-7.8, 8, 2.5]), ([7.8, -8, 0], [8, 8, 2.5]),
        ([-4.1, -7.8, 0], [-3.9, 3.8, 2.5]),   # west inner wall, open at the north
        ([-0.1, -3.8, 0], [0.1, 7.8, 2.5]),    # middle wall, open at the south
        ([3.9, -7.8, 0], [4.1, 3.8, 2.5]),     # east inner wall, open at the north
        ([-2.0, -0.1, 0], [-0.1, 0.1, 2.5]),   # stub into the west-middle corridor
        ([0.1, 1.9, 0], [2.0, 2.1, 2.5]),      # stub into the middle-east corridor
    ]
    obstacles = "  obstacles:\n" + "".join(box(lo, hi) for lo, hi in walls)
    pairs = [
        ([-6.0, -6.0, 1.0], [6.0, -6.0, 1.0]),
        ([6.0, -6.0, 1.0], [-6.0, -6.0, 1.0]),
        ([-6.0, -3.0, 1.5], [6.0, -3.0, 1.5]),
        ([6.0, -3.0, 1.5], [-6.0, -3.0, 1.5]),
        ([-2.0, 6.0, 1.0], [2.0, -6.0, 1.0]),
        ([2.0, -6.0, 1.0], [-2.0, 6.0, 1.0]),
    ]
    write("live_maze",
          "6 drones cross a maze (16 x 16 m, 4 m corridors, walls 2.5 m high, the paper's future\n"
          "work): the only way from the west hall to the east hall winds through every corridor.",
          f"""map:
  bounds: {{min: [-8, -8, 0], max: [8, 8, 2.5]}}
  resolution_m: 0.1
{obstacles}{VEHICLE}
{agents_block(pairs)}{tail(120)}""")


if __name__ == "__main__":
    circle(10, 10.0, 60)
    circle(20, 8.0, 90)
    circle(32, 10.0, 120)
    gap()
    gap("live_gap_lossy", "\nA bad radio: 200 ms delay, 0-100 ms uniform jitter, 30 % loss.",
        "  delay_ms: 200\n  jitter_ms: 100\n  jitter: uniform\n  loss_probability: 0.3\n"
        "  seed: 3\n")
    corridor()
    formation()
    maze()
