#!/usr/bin/env python3
"""Measures what one drone costs the simulator at N drones: flies configs/scenarios/scale_<N>.yaml
twice with the same flags, for T and for 1 simulated second, under /usr/bin/time -v, and appends
one CSV row per N:

  cpu_per_drone_ms_per_sim_s = (CPU(T) - CPU(1)) / (N * (T - 1))   (set-up and the map cancel)
  mem_per_drone_kb           = peak RSS(T) / N                      (everything, map included)

plus the flight's replan compute (charged, fixed model), the most peers one drone stored and the
simulated/wall speed of the T run.

Usage: scripts/scale_cost.py --bin build/swarmplan --label after --out results/scale/cost.csv \
         [--time-limit-s 8] [--threads 1] [--scenes configs/scenarios] N [N ...]
Each run: swarmplan sim scale_N.yaml --mode cdd --delay-ms 100 --compute fixed --no-states
--quiet --time-limit-s T --threads THREADS --out <tmp>/scale_N_T.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import tempfile


def fly(binary, scenes, n, t, threads, out_dir):
    out = os.path.join(out_dir, f"scale_{n}_{t:g}")
    cmd = ["/usr/bin/time", "-v", binary, "sim", os.path.join(scenes, f"scale_{n}.yaml"), "--mode",
           "cdd", "--delay-ms", "100", "--compute", "fixed", "--no-states", "--quiet",
           "--time-limit-s", f"{t:g}", "--threads", str(threads), "--out", out]
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    text = p.stderr

    def field(name):
        return float(re.search(re.escape(name) + r":\s*([0-9.]+)", text).group(1))

    cpu = field("User time (seconds)") + field("System time (seconds)")
    rss = field("Maximum resident set size (kbytes)")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return cpu, rss, summary, " ".join(cmd[2:])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default="build/swarmplan")
    ap.add_argument("--label", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--time-limit-s", type=float, default=8.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--scenes", default="configs/scenarios",
                    help="where scale_<N>.yaml are (an older build needs the files of its commit)")
    ap.add_argument("counts", type=int, nargs="+")
    a = ap.parse_args()
    new = not os.path.exists(a.out)
    with tempfile.TemporaryDirectory() as tmp, open(a.out, "a", newline="") as f:
        w = csv.writer(f)
        if new:
            w.writerow(["label", "drones", "time_limit_s", "threads", "cpu_s", "cpu_1s_s",
                        "peak_rss_kb", "cpu_per_drone_ms_per_sim_s", "mem_per_drone_kb",
                        "replan_median_ms", "replans", "max_peers_stored", "real_time_factor",
                        "command"])
        for n in a.counts:
            cpu, rss, s, cmd = fly(a.bin, a.scenes, n, a.time_limit_s, a.threads, tmp)
            cpu1, _, _, _ = fly(a.bin, a.scenes, n, 1.0, a.threads, tmp)
            sim_s = s["sim_time_s"]
            per_drone = (cpu - cpu1) / (n * (sim_s - 1.0)) * 1e3
            stored = [ag.get("peers_in_range", {}).get("max_peers_stored", n - 1)
                      for ag in s["agents"]]
            replans = sum(ag["compute_ms"]["count"] for ag in s["agents"])
            row = [a.label, n, sim_s, a.threads, round(cpu, 2), round(cpu1, 2), int(rss),
                   round(per_drone, 3), round(rss / n, 1), s["compute_ms"]["median"], replans,
                   max(stored), round(s["real_time_factor"], 3), cmd]
            w.writerow(row)
            f.flush()
            print(",".join(str(x) for x in row), flush=True)


if __name__ == "__main__":
    main()
