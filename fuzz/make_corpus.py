#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_trajectory_decoder (layout: trajectory_decoder_fuzz.cc):
valid committed and new messages of a few shapes, plus a handful of invalid ones, and one per
plausibility rule of swarm::checkMessage under the target's options (roster 0..4, receiver 0,
bounds [-20, 20] x [-15, 15] x [0, 2] m, v_max 2 m/s, a_max 4 m/s^2, tolerance 2)."""
import os
import struct
import sys

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "trajectory_decoder")
os.makedirs(out, exist_ok=True)


def msg(now, agent, seq, kind, stamp, start, dt, degree, radius, points):
    b = struct.pack("<diQBdddid", now, agent, seq, kind, stamp, start, dt, degree, radius)
    flat = [c for p in points for c in p]
    return b + struct.pack("<H", len(flat)) + struct.pack("<%dd" % len(flat), *flat)


line = [(0.1 * i, 0.05 * i * i - 2.0, 1.0) for i in range(10)]
rest = [(1.0, 2.0, 1.0)] * 6
# 1.5 m/s east at 1 m altitude inside the target's bounds, then the same with a 0.2 m zigzag in
# y every knot (about 18 m/s^2: too agile, yet below 4 m/s).
cruise = [(-10.0 + 0.225 * i, 1.0, 1.0) for i in range(12)]
zigzag = [(x, y + (0.2 if i % 2 else 0.0), z) for i, (x, y, z) in enumerate(cruise)]
seeds = {
    "committed_line": msg(100.0, 1, 5, 1, 100.0, 100.5, 0.15, 3, 0.2, line),
    "new_line": msg(100.0, 2, 6, 0, 99.9, 100.0, 0.1, 3, 0.25, line),
    "at_rest": msg(10.0, 3, 1, 1, 10.0, 10.0, 0.2, 3, 0.2, rest),
    "long": msg(5.0, 4, 9, 1, 5.0, 5.0, 0.15, 3, 0.2,
                [(0.01 * i, 0.0, 1.0) for i in range(512)]),
    "nan_point": msg(1.0, 1, 2, 1, 1.0, 1.0, 0.15, 3, 0.2, line[:4] + [(float("nan"), 0, 0)]),
    "future_stamp": msg(1.0, 1, 3, 1, 50.0, 50.0, 0.15, 3, 0.2, line),
    "own_id": msg(1.0, 0, 3, 1, 1.0, 1.0, 0.15, 3, 0.2, line),
    "bad_degree": msg(1.0, 1, 3, 1, 1.0, 1.0, 0.15, 5, 0.2, line),
    "short": b"\x00" * 7,
    # One per rule of checkMessage (the seeds above: own_id, non-finite, malformed, too fast).
    "plausible_cruise": msg(20.0, 2, 40, 1, 19.95, 19.0, 0.15, 3, 0.2, cruise),
    "not_in_roster": msg(20.0, 7, 40, 1, 19.95, 19.0, 0.15, 3, 0.2, cruise),
    "out_of_bounds": msg(20.0, 2, 40, 1, 19.95, 19.0, 0.15, 3, 0.2,
                         [(x + 30.0, y, z) for (x, y, z) in cruise]),
    "too_agile": msg(20.0, 2, 40, 1, 19.95, 19.0, 0.15, 3, 0.2, zigzag),
    "stamp_too_old": msg(20.0, 2, 40, 1, 10.0, 19.0, 0.15, 3, 0.2, cruise),
    "start_out_of_window": msg(20.0, 2, 40, 0, 19.95, 30.0, 0.15, 3, 0.2, cruise),
}
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out), file=sys.stderr)
