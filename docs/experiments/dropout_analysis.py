#!/usr/bin/python3
"""Dropout analysis (docs/EXPERIMENTS.md, "The spin trap, and what sonar
dropouts reveal"): reads step logs written by the rprime CLI, prints means.

  trap DIR...   each DIR from `rprime train --out DIR --log DIR/log.csv`
                (plus `rprime inspect DIR/table.rpt > DIR/inspect.txt`):
                learning-phase share of steps in the most visited state, in
                front-nearest states, same-state left/right spin reversals,
                the lowest table value.
  full LOG...   each LOG from `rprime run --table T --steps 2000 --log LOG`
                (a frozen greedy policy run to full length): what the
                evaluation's stuck rules would have cut, and what they hide.
"""
import csv
import math
import re
import statistics
import sys
from collections import Counter

BUMP = "64"  # the three-signal encoder's collision state
REVERSAL = {"spin_left", "spin_right"}


def mean_sd(values):
    return f"{statistics.mean(values):.3g} ± {statistics.stdev(values) if len(values) > 1 else 0.0:.2g}"


def trap(dirs):
    m = {k: [] for k in ("top_state_share", "front_nearest_share", "spin_reversal_share", "lowest_value")}
    for d in dirs:
        rows = [r for r in csv.DictReader(open(f"{d}/log.csv")) if r["phase"] == "learn"]
        n = len(rows)
        visits = Counter(r["state"] for r in rows if r["state"] != BUMP)
        m["top_state_share"].append(visits.most_common(1)[0][1] / n)
        # state = left * 16 + front * 4 + right, class 0 = nearest
        m["front_nearest_share"].append(
            sum(1 for r in rows if r["state"] != BUMP and (int(r["state"]) // 4) % 4 == 0) / n)
        m["spin_reversal_share"].append(
            sum(1 for a, b in zip(rows, rows[1:]) if a["state"] == b["state"] and {a["action"], b["action"]} == REVERSAL) / n)
        values = []
        for line in open(f"{d}/inspect.txt"):
            if re.match(r"\s*\d+\s+(L=|bump)", line):
                values += [float(x) for x in re.findall(r"-?\d+\.\d+", line)]
        m["lowest_value"].append(min(values))
    print(f"{len(dirs)} runs")
    for k, v in m.items():
        print(f"  {k:22s} {mean_sd(v)}  (median {statistics.median(v):.3g})")


def full(logs, bump_run=50, window=500, min_disp_mm=500.0):
    kinds = Counter()
    cut_steps = cut_coll = all_coll = all_steps = 0
    reversal_share = []
    for f in logs:
        rows = list(csv.DictReader(open(f)))
        xs = [float(r["x_mm"]) for r in rows]
        ys = [float(r["y_mm"]) for r in rows]
        stop, kind, streak = len(rows), "none", 0
        for i, r in enumerate(rows):  # the eval_recorder's rules
            streak = streak + 1 if r["bump_after"] == "1" else 0
            if streak >= bump_run:
                stop, kind = i + 1, "pinned"
                break
            if i >= window and math.hypot(xs[i] - xs[i - window], ys[i] - ys[i - window]) < min_disp_mm:
                stop, kind = i + 1, "displacement"
                break
        kinds[kind] += 1
        cut_steps += stop
        cut_coll += sum(r["bump_after"] == "1" for r in rows[:stop])
        all_steps += len(rows)
        all_coll += sum(r["bump_after"] == "1" for r in rows)
        reversal_share.append(sum(1 for a, b in zip(rows, rows[1:]) if {a["action"], b["action"]} == REVERSAL) / len(rows))
    print(f"{len(logs)} episodes; stuck by {dict(kinds)}")
    print(f"  collisions per 1000 steps, episodes cut where stuck: {1000.0 * cut_coll / cut_steps:.1f}")
    print(f"  collisions per 1000 steps, episodes run to the end:  {1000.0 * all_coll / all_steps:.1f}")
    print(f"  spin reversal share of all steps: {mean_sd(reversal_share)}")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("trap", "full"):
        sys.exit(__doc__)
    (trap if sys.argv[1] == "trap" else full)(sys.argv[2:])
