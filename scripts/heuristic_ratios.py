#!/usr/bin/env python3
"""The obstacle-aware heuristic against the model's own (issue 24): reads the JSON Lines of
`bigha-experiments run --study bench/experiments/studies/heuristic.pbtxt` and prints, per system and
planner kind (forward, bi), how often each heuristic found a first solution within the budget and the
per-problem ratios obstacle / model of the expansions (both directions) and milliseconds to the first
solution (median and geometric mean, over the problems both solved), as a Markdown table.

usage: heuristic_ratios.py RESULTS.jsonl
"""
import collections
import json
import math
import statistics
import sys


def first(run):
    """(expansions, ms) at the first solution, or None."""
    sol = run.get("solutions") or []
    if not sol:
        return None
    return sol[0][0] + sol[0][1], sol[0][5]


def main(path):
    runs = collections.defaultdict(dict)  # (system, kind) -> problem -> heuristic -> run
    for line in open(path):
        line = line.strip()
        if not line:
            continue
        r = json.loads(line)
        runs[(r["system"], r["kind"])].setdefault(r["problem"], {})[r.get("heuristic", "model")] = r
    print("| system | planner | problems | first solution within budget: model / obstacle | both | "
          "expansions to first, obstacle / model: median / geo. mean | ms to first, obstacle / model: median / geo. mean |")
    print("|---|---|---|---|---|---|---|")
    for (system, kind) in sorted(runs):
        problems = runs[(system, kind)]
        pairs = [(p["model"], p["obstacle"]) for p in problems.values() if "model" in p and "obstacle" in p]
        solved_m = sum(first(m) is not None for m, _ in pairs)
        solved_o = sum(first(o) is not None for _, o in pairs)
        both = [(first(m), first(o)) for m, o in pairs if first(m) and first(o)]
        exp = [o[0] / m[0] for m, o in both if m[0] > 0 and o[0] > 0]
        ms = [o[1] / m[1] for m, o in both if m[1] > 0 and o[1] > 0]

        def cell(v):
            if not v:
                return "-"
            return f"{statistics.median(v):.2f} / {math.exp(sum(map(math.log, v)) / len(v)):.2f}"

        print(f"| {system} | {kind} | {len(pairs)} | {solved_m} / {solved_o} | {len(both)} | {cell(exp)} | {cell(ms)} |")


if __name__ == "__main__":
    main(sys.argv[1])
