#!/usr/bin/env python3
"""Compares two sweep folders made by different splits of one sweep (docs/cluster.md).

Usage: compare_runs.py A B

results.jsonl must hold the same runs in the same order and every run folder the same files:
result.json equal but for its wall-clock fields, planner.csv equal but for its tick_ms column,
trajectory.csv, events.jsonl and scenario.lua byte for byte. Prints one line per difference and
exits 1 when there is one, 0 (and "N runs equal") otherwise.
"""

import json
import pathlib
import sys

# fields that measure the machine, not the simulation
WALL_FIELDS = {
    "wall_time_s", "oracle_wall_time_s", "rtf", "planner_tick_ms_p50", "planner_tick_ms_p99",
    "planner_cpu_ms_p50", "planner_cpu_ms_p99",
}
BYTE_FILES = ["trajectory.csv", "events.jsonl", "scenario.lua"]


def without_wall(row):
    return {k: v for k, v in row.items() if k not in WALL_FIELDS}


def results(folder):
    lines = (folder / "results.jsonl").read_text().splitlines()
    return [without_wall(json.loads(line)) for line in lines]


def planner_csv(path):
    rows = [line.split(",") for line in path.read_text().splitlines()]
    if not rows:
        return rows
    drop = rows[0].index("tick_ms") if "tick_ms" in rows[0] else None
    return [[c for i, c in enumerate(r) if i != drop] for r in rows]


def main():
    a, b = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    diffs = []
    ra, rb = results(a), results(b)
    if ra != rb:
        ids_a = [r.get("id") for r in ra]
        ids_b = [r.get("id") for r in rb]
        if ids_a != ids_b:
            diffs.append(f"results.jsonl: runs {ids_a} vs {ids_b}")
        else:
            for x, y in zip(ra, rb):
                if x != y:
                    keys = sorted(k for k in set(x) | set(y) if x.get(k) != y.get(k))
                    diffs.append(f"results.jsonl: run {x['id']} differs in {keys}")
    for row in ra:
        run = row["id"]
        da, db = a / "runs" / run, b / "runs" / run
        ja = json.loads((da / "result.json").read_text())
        jb = json.loads((db / "result.json").read_text())
        if without_wall(ja) != without_wall(jb):
            keys = sorted(k for k in set(ja) | set(jb)
                          if k not in WALL_FIELDS and ja.get(k) != jb.get(k))
            diffs.append(f"{run}/result.json differs in {keys}")
        for name in BYTE_FILES:
            if (da / name).read_bytes() != (db / name).read_bytes():
                diffs.append(f"{run}/{name} differs")
        if planner_csv(da / "planner.csv") != planner_csv(db / "planner.csv"):
            diffs.append(f"{run}/planner.csv differs (beyond tick_ms)")
    for d in diffs:
        print(f"compare {a} {b}: {d}")
    if not ra:
        print(f"compare {a} {b}: no runs in results.jsonl")
        return 1
    if diffs:
        return 1
    print(f"{len(ra)} runs equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
