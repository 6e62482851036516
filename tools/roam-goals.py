#!/usr/bin/python3
"""The roaming goals per world and arm, from an rprime experiment's runs.csv.

    /usr/bin/python3 tools/roam-goals.py DIR/runs.csv [--teacher teacher]

Needs the reference arm (`--variant teacher,...`) in the same experiment.
Prints one Markdown row per (world, arm): greedy collision steps per 1000
(mean over seeds), pinned episodes (summed), metres per 1000 and coverage
cells (means, and as a share of the teacher's from the same poses), the mean
collision steps of the whole learning phase and of its first and last 2000
steps, the seeds
whose last window is below their first, and which goals fail:
  C  collisions above 2 per 1000, or an episode pinned;
  D  distance below 70 % of the teacher's;
  V  coverage below 60 % of the teacher's;
  L  last < first in fewer than 25 of 30 seeds (scaled: 5/6 of the seeds).
"""
import csv
import sys
from collections import OrderedDict


def world_of(condition):
    return condition.split(" phi=")[0]


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    teacher = "teacher"
    if "--teacher" in argv:
        teacher = argv[argv.index("--teacher") + 1]
    try:
        with open(argv[1], newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.stderr.write(f"roam-goals: {argv[1]}: {e.strerror}\n")
        return 1
    need = {"condition", "arm", "eval_collisions_per_1000", "eval_pinned", "eval_metres_per_1000",
            "eval_coverage_cells", "learn_collisions", "learn_collisions_first2000", "learn_collisions_last2000"}
    if not rows or not need.issubset(rows[0].keys()):
        sys.stderr.write(f"roam-goals: {argv[1]}: not an rprime runs.csv with the greedy and window columns\n")
        return 1
    groups = OrderedDict()
    for r in rows:
        groups.setdefault((world_of(r["condition"]), r["arm"]), []).append(r)

    def mean(rs, k):
        return sum(float(r[k]) for r in rs) / len(rs)

    print("| world | arm | coll/1000 | pinned | m/1000 (% teacher) | cells (% teacher) | learning | first / last 2000 | last<first | fails |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    failed = 0
    for (world, arm), rs in groups.items():
        ref = groups.get((world, teacher))
        coll = mean(rs, "eval_collisions_per_1000")
        pinned = sum(int(float(r["eval_pinned"])) for r in rs)
        dist = mean(rs, "eval_metres_per_1000")
        cells = mean(rs, "eval_coverage_cells")
        learn = mean(rs, "learn_collisions")
        first = mean(rs, "learn_collisions_first2000")
        last = mean(rs, "learn_collisions_last2000")
        falls = sum(1 for r in rs if float(r["learn_collisions_last2000"]) < float(r["learn_collisions_first2000"]))
        fails = ""
        dpct = cpct = "n/a"
        if arm != teacher:
            if coll > 2.0 or pinned > 0:
                fails += "C"
            if ref:
                td, tc = mean(ref, "eval_metres_per_1000"), mean(ref, "eval_coverage_cells")
                dpct = f"{100 * dist / td:.0f}%" if td > 0 else "n/a"
                cpct = f"{100 * cells / tc:.0f}%" if tc > 0 else "n/a"
                if td > 0 and dist < 0.7 * td:
                    fails += "D"
                if tc > 0 and cells < 0.6 * tc:
                    fails += "V"
            if 6 * falls < 5 * len(rs):
                fails += "L"
            failed += 1 if fails else 0
        print(f"| {world} | {arm} | {coll:.2f} | {pinned} | {dist:.1f} ({dpct}) | {cells:.1f} ({cpct}) | "
              f"{learn:.1f} | {first:.2f} / {last:.2f} | {falls}/{len(rs)} | {fails or '-'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
