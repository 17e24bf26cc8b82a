#!/usr/bin/env python3
"""Moves the keys of a scenario's old planner section to the sections that now hold them
(delay_check, agent, optimizer), in place, keeping comments and order. Usage:
    scripts/migrate-scenario.py FILE.yaml...
The removed on/off switches (guide, keep_committed_way, ...) are not converted: the loader's
error names the list edit that replaces each."""
import re
import sys

MOVED = {
    "mode": ("delay_check", "mode"), "failure_rule": ("delay_check", "failure_rule"),
    "danger_set": ("delay_check", "danger_set"), "delta_dc_ms": ("delay_check", "delta_dc_ms"),
    "t_max_ms": ("delay_check", "t_max_ms"), "adaptive_delta_dc": ("delay_check", "adaptive"),
    "delta_dc_quantile": ("delay_check", "adaptive_quantile"),
    "delta_dc_margin_ms": ("delay_check", "adaptive_margin_ms"),
    "delta_dc_max_ms": ("delay_check", "adaptive_max_ms"),
    "republish_period_s": ("agent", "republish_period_s"), "horizon_m": ("agent", "horizon_m"),
    "replan_period_s": ("agent", "replan_period_s"),
    "give_way_lane_m": ("agent", "give_way_lane_m"),
    "give_way_aside_m": ("agent", "give_way_aside_m"),
    "give_way_hold_s": ("agent", "give_way_hold_s"), "peer_brake": ("agent", "peer_brake"),
    "polish_swarm_margin_m": ("optimizer", "polish_swarm_margin_m"),
    "smoothness_preconditioner_mu": ("optimizer", "smoothness_preconditioner_mu"),
    "optimizer_evaluations": ("optimizer", "max_evaluations"),
    "optimizer_relative_tolerance": ("optimizer", "relative_tolerance"),
    "obstacle_safe_distance_m": ("optimizer", "obstacle_safe_distance_m"),
    "swarm_margin_m": ("optimizer", "swarm_margin_m"), "swarm_relax": ("optimizer", "swarm_relax"),
}
for k in ["smooth", "obstacle", "feasibility", "swarm", "terminal", "bounds"]:
    MOVED["lambda_" + k] = ("optimizer", "lambda_" + k)
ORDER = ["agent", "delay_check", "optimizer"]


def migrate(text):
    lines = text.split("\n")
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r"^planner:\s*\{(.*)\}\s*(#.*)?$", line)
        if m:  # flow style: planner: {a: 1, b: 2}
            kept, moved = [], {}
            for item in [x.strip() for x in m.group(1).split(",") if x.strip()]:
                key, value = [x.strip() for x in item.split(":", 1)]
                if key in MOVED:
                    sec, new = MOVED[key]
                    moved.setdefault(sec, []).append(f"{new}: {value}")
                else:
                    kept.append(item)
            if kept:
                out.append("planner: {" + ", ".join(kept) + "}")
            for sec in ORDER:
                if sec in moved:
                    out.append(f"{sec}: {{" + ", ".join(moved[sec]) + "}")
            i += 1
            continue
        if re.match(r"^planner:\s*(#.*)?$", line):  # block style
            block = []
            i += 1
            while i < len(lines) and (lines[i].startswith(" ") or lines[i].strip() == ""):
                block.append(lines[i])
                i += 1
            kept, moved = [], {}
            for b in block:
                km = re.match(r"^  ([a-z_]+):(.*)$", b)
                if km and km.group(1) in MOVED:
                    sec, new = MOVED[km.group(1)]
                    moved.setdefault(sec, []).append(f"  {new}:{km.group(2)}")
                else:
                    kept.append(b)
            trailing = []
            while kept and kept[-1].strip() == "":
                trailing.append(kept.pop())
            if any(k.strip() for k in kept):
                out.append(line)
                out.extend(kept)
            for sec in ORDER:
                if sec in moved:
                    out.append(f"{sec}:")
                    out.extend(moved[sec])
            out.extend(trailing)
            continue
        out.append(line)
        i += 1
    return "\n".join(out)


def main():
    for path in sys.argv[1:]:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        new = migrate(text)
        if new != text:
            with open(path, "w", encoding="utf-8") as f:
                f.write(new)
            print(f"migrated {path}")


if __name__ == "__main__":
    main()
