#!/usr/bin/python3
"""Markdown tables from an rprime experiment's summary.json (schema 2).

    /usr/bin/python3 tools/experiment-table.py DIR/summary.json [--metrics m1,m2,...]

Prints, per condition, one row per arm: mean +/- sd of each metric, and the
paired Wilcoxon p-value of the arm against the condition's baseline (the
win rule's baseline: the better of r and q) for each metric; then the win
rule's verdict table (raw and Holm p on the rule's metric, forward and
distance ratios, WIN or why not), and the decision on the validation world.
"""
import json
import sys

DEFAULT = ["learn_collisions", "learn_collisions_per_m", "learn_collisions_last2000", "learn_distance_m",
           "learn_forward_fraction", "eval_collisions_per_1000", "eval_stuck", "eval_distance_m"]
SHORT = {"learn_collisions": "learn coll", "learn_collisions_per_m": "coll/m", "learn_collisions_last2000": "late coll",
         "learn_distance_m": "dist m", "learn_forward_fraction": "fwd", "eval_collisions_per_1000": "eval coll/1000",
         "eval_stuck": "eval stuck", "eval_distance_m": "eval dist m", "final_rho": "rho",
         "reflex_overrides": "reflex overrides"}


def fmt(v):
    a = abs(v)
    if a >= 100:
        return f"{v:.0f}"
    if a >= 10:
        return f"{v:.1f}"
    return f"{v:.2f}" if a >= 0.1 or v == 0 else f"{v:.3f}"


def fmt_p(p):
    return f"{p:.1e}" if p < 0.001 else f"{p:.3f}"


def pair_p(cond, a, b, metric):
    for t in cond["tests"]:
        if {t["a"], t["b"]} == {a, b}:
            return t["metrics"][metric]["wilcoxon_p"]
    return None


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 1
    metrics = DEFAULT
    if len(argv) == 4 and argv[2] == "--metrics":
        metrics = argv[3].split(",")
    with open(argv[1]) as f:
        s = json.load(f)
    rule = s["win_rule"]
    for c in s["conditions"]:
        base = c["verdict"]["baseline"]
        print(f"\n#### {c['world']} ({c['label']}; {s['seeds']} paired seeds, baseline {base})\n")
        print("| arm | " + " | ".join(SHORT.get(m, m) for m in metrics) + " |")
        print("|---|" + "---|" * len(metrics))
        for arm, st in c["arms"].items():
            cells = []
            for m in metrics:
                cell = f"{fmt(st[m]['mean'])} ± {fmt(st[m]['sd'])}"
                if base and arm != base:
                    p = pair_p(c, arm, base, m)
                    if p is not None:
                        cell += f" (p {fmt_p(p)})"
                cells.append(cell)
            print(f"| {arm} | " + " | ".join(cells) + " |")
        v = c["verdict"]
        if v["applicable"]:
            print(f"\nWin rule on {rule['metric']} (vs {base}; Holm over {len(v['candidates'])} candidates):\n")
            print("| candidate | mean | baseline | p | Holm p | fwd ratio | dist ratio | verdict |")
            print("|---|---|---|---|---|---|---|---|")
            for x in v["candidates"]:
                print(f"| {x['arm']} | {fmt(x['mean'])} | {fmt(x['baseline_mean'])} | {fmt_p(x['wilcoxon_p'])} | "
                      f"{fmt_p(x['holm_p'])} | {x['forward_ratio']:.2f} | {x['distance_ratio']:.2f} | "
                      f"{'**WIN**' if x['win'] else x['reason']} |")
    reflex = [(a[: -len("+reflex")], a) for a in s["conditions"][0]["arms"] if a.endswith("+reflex")]
    if reflex:
        ms = ["learn_collisions", "learn_collisions_per_m", "learn_distance_m", "eval_collisions_per_1000",
              "reflex_overrides"]
        print("\nSafety reflex, paired against the same learner without it (mean without -> with, Wilcoxon p):\n")
        print("| world | arm | " + " | ".join(SHORT.get(m, m) for m in ms) + " |")
        print("|---|---|" + "---|" * len(ms))
        for c in s["conditions"]:
            for plain, with_r in reflex:
                if plain not in c["arms"]:
                    continue
                cells = []
                for m in ms:
                    p = pair_p(c, plain, with_r, m)
                    cells.append(f"{fmt(c['arms'][plain][m]['mean'])} -> {fmt(c['arms'][with_r][m]['mean'])}"
                                 + (f" (p {fmt_p(p)})" if p is not None else ""))
                print(f"| {c['world']} | {plain} | " + " | ".join(cells) + " |")
    d = s["decision"]
    print(f"\nDecision (validation world `{d['validation_world']}`): "
          + (("winners: " + ", ".join(d["winners"])) if d["winners"] else "no variant wins") + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
