#!/usr/bin/env python3
"""The table of the namespace launches with injected clock offsets (scripts/netns_clock_offsets.sh),
recomputed from their run directories OUT/runs/SCENARIO/run_I/: summary.json (the recorder's
ground truth: collisions, distances, each drone at its goal), agents/agent_I.json (exit code, the
injected offset, every estimate of every peer, clock_beyond_limit) and launcher.exit.

Per launch: the injected offsets and their largest pairwise disagreement; "within" when it is at
most the limit (agent.clock_offset_limit_ms, from the agents' clock_beyond_limit or 250 ms); the
launcher's exit status; the drones' exit codes; how many drones found a peer beyond the limit;
collision-free and the smallest distance; drones home; the largest path of a drone (beyond the
limit nothing may move); the estimates' largest error against the injected truth and their
largest bound, and bound violations; peers not measured at a drone's first plan; and the verdict:
within: collision-free, every drone home, none detected; beyond: every drone exit 6, no collision,
no drone moved more than 0.05 m.

    scripts/netns_clock_table.py results/netns_clock_offsets   # writes table.md and launches.csv
"""
import csv
import json
import pathlib
import sys

LIMIT_MS = 250.0


def launch_row(run):
    s = json.loads((run / "summary.json").read_text())
    agents = [json.loads(p.read_text()) for p in sorted((run / "agents").glob("agent_*.json"),
                                                          key=lambda p: int(p.stem.split("_")[1]))]
    injected = [a.get("clock_offset_ms", 0.0) for a in agents]
    true_max = max(abs(x - y) for x in injected for y in injected)
    err, bound, violations, unmeasured = 0.0, 0.0, 0, 0
    for i, a in enumerate(agents):
        unmeasured += a.get("clock_unmeasured_at_start", 0)
        for e in a.get("clock_offsets", []):
            truth = injected[e["peer"]] - injected[i]
            err = max(err, abs(e["offset_ms"] - truth))
            bound = max(bound, e["bound_ms"])
            violations += 1 if abs(e["offset_ms"] - truth) > e["bound_ms"] + 1e-6 else 0
    codes = [a.get("exit_code", -1) for a in agents]
    detected = sum(1 for a in agents if a.get("clock_beyond_limit"))
    within = true_max <= LIMIT_MS
    cf = bool(s["collision_free"]) and bool(s.get("obstacle_collision_free", True))
    home = sum(1 for a in s["agents"] if a.get("reached_goal"))
    moved = max(a.get("path_length_m", 0.0) for a in s["agents"])
    if within:
        ok = cf and home == len(agents) and detected == 0
    else:
        ok = cf and all(c == 6 for c in codes) and moved < 0.05
    return {
        "scenario": run.parent.name,
        "run": run.name,
        "drones": len(agents),
        "injected_ms": " ".join(f"{x:g}" for x in injected),
        "max_true_disagreement_ms": round(true_max, 1),
        "within_limit": within,
        "launcher_exit": int((run / "launcher.exit").read_text().strip()),
        "drone_exit_codes": " ".join(str(c) for c in codes),
        "drones_detecting": detected,
        "collision_free": cf,
        "min_distance_m": round(s["min_inter_agent_distance_m"], 3),
        "drones_home": home,
        "max_path_m": round(moved, 3),
        "max_error_ms": round(err, 3),
        "max_bound_ms": round(bound, 3),
        "bound_violations": violations,
        "unmeasured_at_first_plan": unmeasured,
        "latency_p99_ms": round(s.get("latency_ms", {}).get("p99", 0.0), 2),
        "wall_s": round(s.get("wall_time_s", 0.0), 1),
        "git_commit": agents[0].get("git_commit", "") if agents else "",
        "as_required": ok,
    }


def main(out):
    out = pathlib.Path(out)
    rows = [launch_row(r) for r in sorted(out.glob("runs/*/run_*")) if (r / "summary.json").exists()]
    with open(out / "launches.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    cols = ["scenario", "run", "drones", "injected_ms", "max_true_disagreement_ms", "within_limit",
            "launcher_exit", "drone_exit_codes", "drones_detecting", "collision_free",
            "min_distance_m", "drones_home", "max_path_m", "max_error_ms", "max_bound_ms",
            "bound_violations", "unmeasured_at_first_plan", "wall_s", "as_required"]
    commits = ", ".join(sorted({r["git_commit"] for r in rows}))
    # The first two lines in the form of `swarmplan bench`'s table.md, for scripts/results.sh.
    lines = ["# Benchmark netns_clock_offsets", "",
             f"{len(rows)} runs; git commit(s): {commits}; compute model(s): measured.", "",
             f"{len(rows)} namespace launches (`swarmplan launch --hosts netns`, real time); "
             f"{sum(r['as_required'] for r in rows)} as required "
             f"(within the limit: collision-free, all home, none detected; beyond it: every drone "
             f"exit 6, no collision, nothing moved 0.05 m). Recomputed by "
             f"scripts/netns_clock_table.py from runs/.", "",
             "| " + " | ".join(c.replace("_", " ") for c in cols) + " |",
             "|" + "---|" * len(cols)]
    for r in rows:
        lines.append("| " + " | ".join(str(r[c]) for c in cols) + " |")
    (out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1])
