"""Reference p-values from scipy.stats for cli_stats_vs_scipy.

Reads a JSON list of cases {"test": "wilcoxon"|"mwu", "x": [...],
"y": [...], "exact": bool} from argv[1] and prints one JSON list of
[statistic, p] pairs, using the method the C++ side says it used.
Exit 77 when scipy is not importable.
"""
import json
import sys
import warnings

warnings.simplefilter("ignore")

try:
    from scipy import stats
except ImportError:
    print("scipy is not installed for /usr/bin/python3 "
          "(apt-get install python3-scipy); skipping", file=sys.stderr)
    sys.exit(77)

with open(sys.argv[1]) as f:
    cases = json.load(f)
out = []
for c in cases:
    if c["test"] == "wilcoxon":
        if c["exact"]:
            # rprime drops zero differences before the exact test; scipy
            # would switch to the approximation instead, so drop them here.
            pairs = [(a, b) for a, b in zip(c["x"], c["y"]) if a != b]
            r = stats.wilcoxon([a for a, _ in pairs], [b for _, b in pairs], method="exact")
        else:
            r = stats.wilcoxon(c["x"], c["y"], method="approx", correction=True)
    else:
        method = "exact" if c["exact"] else "asymptotic"
        r = stats.mannwhitneyu(c["x"], c["y"], alternative="two-sided",
                               use_continuity=True, method=method)
    out.append([float(r.statistic), float(r.pvalue)])
print(json.dumps(out))
