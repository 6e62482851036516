#!/usr/bin/python3
"""Plain Python / numpy tabular R'-learning, the peer of rprime's learning core.

Replays the transitions written by `fixed_vs_float_bench --transitions=FILE`
(the golden toy scenario: 2000 teacher + 8000 learning steps on the paper's
65-state x 4-action problem) with the same update rule as rprime::core::agent
(R', phi of the reached state, alpha 0.2, beta 0.001, paper rewards, greedy
tested after the update, Fig. 2), in double precision, two ways:

  numpy   the table is a numpy (65, 4) float64 array, one step at a time
          (R-learning is sequential: each update reads the previous one);
  python  the table is a list of lists of floats.

It checks that both end within 0.5 reward units of the fixed-point table
(FILE.table.csv) and prints one JSON object with steps per second (best of
--repeat passes over the transitions).

Usage: /usr/bin/python3 bench/tabular_numpy.py FILE [--repeat N]
"""
import argparse
import csv
import json
import sys
import time

import numpy as np

ALPHA = 0.2
BETA = 0.001
REWARD = (100.0, 50.0, 50.0, -50.0)  # forward, spin_right, spin_left, backward
BUMP_REWARD = -700.0
STATES, ACTIONS = 65, 4


def load(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append((int(r["state"]), int(r["phi_raw"]) / 65536.0, r["bump"] == "1", int(r["action"])))
    return rows


def replay_numpy(transitions):
    q = np.zeros((STATES, ACTIONS))
    rho = 0.0
    prev = None
    for s, phi, bump, a in transitions:
        if prev is not None:
            ps, pa = prev
            rp = (BUMP_REWARD if bump else REWARD[pa]) * phi
            q[ps, pa] += ALPHA * (rp - rho + q[s].max() - q[ps, pa])
            cur_max = q[ps].max()
            if q[ps, pa] == cur_max:
                rho += BETA * (rp - rho + q[s].max() - cur_max)
        prev = (s, a)
    return q, rho


def replay_python(transitions):
    q = [[0.0] * ACTIONS for _ in range(STATES)]
    rho = 0.0
    prev = None
    for s, phi, bump, a in transitions:
        if prev is not None:
            ps, pa = prev
            rp = (BUMP_REWARD if bump else REWARD[pa]) * phi
            row = q[ps]
            row[pa] += ALPHA * (rp - rho + max(q[s]) - row[pa])
            cur_max = max(row)
            if row[pa] == cur_max:
                rho += BETA * (rp - rho + max(q[s]) - cur_max)
        prev = (s, a)
    return q, rho


def best_rate(fn, transitions, repeat):
    best = float("inf")
    result = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn(transitions)
        best = min(best, time.perf_counter() - t0)
    return len(transitions) / best, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("transitions")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    transitions = load(args.transitions)
    if not transitions:
        print(f"tabular_numpy: no transitions in {args.transitions}", file=sys.stderr)
        return 1
    fixed = {}
    fixed_rho = None
    with open(args.transitions + ".table.csv", newline="") as f:
        for r in csv.DictReader(f):
            if r["state"] == "rho":
                fixed_rho = float(r["value"])
            else:
                fixed[(int(r["state"]), int(r["action"]))] = float(r["value"])

    out = {"transitions": len(transitions)}
    for name, fn in (("numpy", replay_numpy), ("python", replay_python)):
        rate, (q, rho) = best_rate(fn, transitions, args.repeat)
        worst = max(abs(float(q[s][a]) - fixed[(s, a)]) for s in range(STATES) for a in range(ACTIONS))
        out[name] = {"steps_per_s": rate, "worst_table_diff": worst, "rho": rho, "fixed_rho": fixed_rho}
        if worst > 0.5 or abs(rho - fixed_rho) > 0.01 * abs(fixed_rho):
            print(f"tabular_numpy: {name} replay disagrees with the fixed-point table "
                  f"(worst {worst}, rho {rho} vs {fixed_rho})", file=sys.stderr)
            return 1
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
