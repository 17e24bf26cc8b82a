#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_trajectory_decoder (layout: trajectory_decoder_fuzz.cc):
valid committed and new messages of a few shapes, plus a handful of invalid ones."""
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
}
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out), file=sys.stderr)
