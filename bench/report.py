#!/usr/bin/python3
"""Prints bench/run's table from the raw results in DIR (Google Benchmark
JSON, /usr/bin/time -v output, probe and callgrind text).

Usage: /usr/bin/python3 bench/report.py DIR
Times are CPU time per item (the median of the repetitions where there are
repetitions). Rows whose input is missing are printed as "not run".
"""
import json
import os
import re
import sys

d = sys.argv[1] if len(sys.argv) > 1 else "build/perf/out"
rows = []  # (section, figure, value, note)


def add(section, figure, value, note=""):
    rows.append((section, figure, value, note))


def load_bench(name):
    path = os.path.join(d, name + ".json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        agg = b.get("aggregate_name")
        if agg not in (None, "median"):
            continue
        key = b.get("run_name", b["name"])
        out[key] = b
    return out


def ns(b):
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    return b["cpu_time"] * scale


def text(name):
    path = os.path.join(d, name)
    return open(path).read() if os.path.exists(path) else ""


def fmt_ns(v):
    return f"{v:.1f} ns" if v < 1000 else f"{v / 1000:.2f} µs"


def rate(v):
    return f"{v / 1e6:.2f} M/s" if v >= 1e6 else f"{v / 1e3:.1f} k/s"


# 1. fuzzy encoding
fz = load_bench("fuzzy_vs_fuzzylite_bench")
if fz:
    r = ns(fz["BM_encode_rprime"])
    hi, te, en = ns(fz["BM_encode_fl_highest"]), ns(fz["BM_encode_fl_terms"]), ns(fz["BM_encode_fl_engine"])
    cheapest = min(hi, te)
    add("fuzzy", "rprime encode (7 readings; host: three_signal_table_encoder)", fmt_ns(r))
    if "BM_encode_rprime_computing" in fz:
        add("fuzzy", "rprime three_signal_encoder::encode (Cortex-M builds' encoder)",
            fmt_ns(ns(fz["BM_encode_rprime_computing"])))
    add("fuzzy", "fuzzylite highestMembership x3 (+ min of 5)", fmt_ns(hi), f"{hi / r:.1f}x rprime")
    add("fuzzy", "fuzzylite per-term membership x12 (+ min of 5)", fmt_ns(te), f"{te / r:.1f}x rprime")
    add("fuzzy", "fuzzylite Engine::process (12 rules, SOM)", fmt_ns(en), f"{en / r:.0f}x rprime")
    add("fuzzy", "ratio over fuzzylite's cheapest path (full encode)", f"{cheapest / r:.1f}x")
    if "BM_state_rprime" in fz:
        sr = ns(fz["BM_state_rprime"])
        shi, ste = ns(fz["BM_state_fl_highest"]), ns(fz["BM_state_fl_terms"])
        add("fuzzy", "rprime encode_state: 7 readings -> state + φ (host: table encoder)", fmt_ns(sr))
        if "BM_state_rprime_computing" in fz:
            sc = ns(fz["BM_state_rprime_computing"])
            add("fuzzy", "rprime three_signal_encoder::encode_state (Cortex-M builds')", fmt_ns(sc),
                f"{min(ns(fz['BM_state_fl_highest']), ns(fz['BM_state_fl_terms'])) / sc:.1f}x fuzzylite's cheapest")
        add("fuzzy", "fuzzylite state + φ: highestMembership / per-term", f"{fmt_ns(shi)} / {fmt_ns(ste)}")
        add("fuzzy", "ratio over fuzzylite's cheapest path (state + φ)", f"{min(shi, ste) / sr:.1f}x", "goal >= 20x")
    cgf = text("callgrind.fuzzy.txt")
    if cgf:
        per = {}
        for path in ("state_table", "state_computing", "encode_table", "encode_computing", "loop"):
            m = re.search(r"^\s*([\d,]+) \([^)]*\)\s+.*encode_loop<.*profile_" + path + r"\(", cgf, re.M)
            if m:
                per[path] = int(m.group(1).replace(",", "")) / 100000
        if len(per) == 5:
            add("fuzzy", "callgrind instructions/encode state+φ table | computing (loop incl.)",
                f"{per['state_table']:.1f} | {per['state_computing']:.1f}", f"loop alone {per['loop']:.1f}")
            add("fuzzy", "callgrind instructions/encode full encode table | computing",
                f"{per['encode_table']:.1f} | {per['encode_computing']:.1f}")
    m = re.search(r"highestMembership ([0-9.e+-]+), per-term membership ([0-9.e+-]+), Engine::process ([0-9.e+-]+)",
                  text("fuzzy_vs_fuzzylite_bench.txt"))
    if m:
        add("fuzzy", "worst degree/φ difference (4096 obs, classes equal)", max(map(float, m.groups())), "limit 1/1024")
else:
    add("fuzzy", "fuzzylite comparison", "not run")

# 2. fixed vs float, host
ff = load_bench("fixed_vs_float_bench")
if ff:
    fx, db, fl = ns(ff["BM_step_fixed"]), ns(ff["BM_step_double"]), ns(ff["BM_step_float"])
    add("fixed/float host", "R' learn_step, fixed point (q16/q30)", fmt_ns(fx), "target <= 100 ns")
    add("fixed/float host", "R' learn_step, double", fmt_ns(db), f"fixed/double time {fx / db:.2f}")
    add("fixed/float host", "R' learn_step, float", fmt_ns(fl), f"fixed/float time {fx / fl:.2f}")
    for line in text("fixed_vs_float_bench.txt").splitlines():
        m = re.match(r"agreement (\w+)\s*: same action on (\d+/\d+) steps, worst table difference ([^,\s]+)", line)
        if m:
            add("fixed/float host", f"{m.group(1)} vs fixed: same actions", m.group(2),
                f"worst table difference {m.group(3)} reward units")
cg = text("callgrind.step.txt")
if cg:
    steps = 100000
    counts = {}
    for name in ("run_fixed", "run_double", "run_float", "three_signal_encoder::encode", "agent::step",
                 "agent::update_previous", "agent::choose", "fuzzy_encoder::classify"):
        m = re.search(r"^\s*([\d,]+) \([^)]*\)\s+.*?" + re.escape(name) + r"\(", cg, re.M)
        if m:
            counts[name] = int(m.group(1).replace(",", "")) / steps
    if "run_fixed" in counts:
        add("fixed/float host", "callgrind instructions/step fixed | double | float",
            f"{counts['run_fixed']:.0f} | {counts.get('run_double', 0):.0f} | {counts.get('run_float', 0):.0f}",
            "x86-64, -O2")
        add("fixed/float host", "  fixed: encode | agent::step (update | choose)",
            f"{counts.get('three_signal_encoder::encode', 0):.0f} | {counts.get('agent::step', 0):.0f} "
            f"({counts.get('agent::update_previous', 0):.0f} | {counts.get('agent::choose', 0):.0f})")

for t, label in (("m0", "Cortex-M0 (armv6-m, soft float)"), ("m4f", "Cortex-M4F (FPv4-SP, double soft)")):
    p = text(f"probe-{t}.txt")
    v = dict(re.findall(r"fixed_float_probe: ([\w-]+) mean (\d+)", p))
    if v:
        f, s, dd = int(v["fixed"]), int(v["float"]), int(v["double"])
        add("fixed/float MCU", f"{label}: instr/step fixed | float | double", f"{f} | {s} | {dd}",
            f"float/fixed {s / f:.2f}, double/fixed {dd / f:.2f}")
        if "fixed-counters" in v:
            c = int(v["fixed-counters"])
            add("fixed/float MCU", f"{label}: instr/step fixed, telemetry::counters (firmware)", c,
                f"float/fixed {s / c:.2f}, double/fixed {dd / c:.2f}")
        add("fixed/float MCU", f"{label}: fixed step at 168 MHz (mean, 1 instr/cycle)", f"{f / 168:.2f} µs")
        helpers = text(f"probe-{t}.helpers.txt").split()
        if helpers:
            add("fixed/float MCU", f"{label}: libgcc helpers linked", len(helpers), " ".join(helpers[:12]) +
                (" ..." if len(helpers) > 12 else ""))
    else:
        add("fixed/float MCU", label, "not run")

# 3. learning core vs Python
tp = text("tabular_numpy.json")
if ff and tp:
    t = json.loads(tp)
    core_rate = 1e9 / ns(ff["BM_agent_replay"])
    add("tabular", "rprime core::agent replay (teach, 65x4)", rate(core_rate))
    for k in ("python", "numpy"):
        add("tabular", f"Python R' replay ({k})", rate(t[k]["steps_per_s"]),
            f"rprime {core_rate / t[k]['steps_per_s']:.0f}x; worst table diff {t[k]['worst_table_diff']:.2g}")

# 4. simulator
sb = load_bench("sim_bench")
for k, b in sb.items():
    if "items_per_second" in b:
        add("simulator", k, rate(b["items_per_second"]) + " steps",
            "target >= 100k/s" if k.endswith("corridor") else "")
for j in (1, 2):
    tt = text(f"experiment-j{j}.time.txt")
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", tt)
    if m:
        parts = [float(x) for x in m.group(1).split(":")]
        secs = parts[-1] + 60 * (parts[-2] if len(parts) > 1 else 0) + 3600 * (parts[-3] if len(parts) > 2 else 0)
        cpu = re.search(r"Percent of CPU this job got: (\d+)%", tt)
        add("simulator", f"rprime experiment --seeds 30 --jobs {j} --no-plot", f"{secs:.1f} s wall",
            (f"{cpu.group(1)}% CPU" if cpu else "") + ("; target <= 60 s" if j == 2 else ""))

# 5. links
pb = load_bench("psos_bench")
for k, b in pb.items():
    if "bytes_per_second" in b:
        add("links", f"PSOS {k}", f"{b['bytes_per_second'] / 1e6:.0f} MB/s")
    elif "median_us" in b:
        add("links", f"PSOS {k}", f"median {b['median_us']:.0f} µs", f"p99 {b['p99_us']:.0f} µs, max {b['max_us']:.0f} µs")
    else:
        add("links", f"PSOS {k}", fmt_ns(ns(b)))
for name in ("can_bench", "can_vcan"):
    for k, b in load_bench(name).items():
        if "median_us" in b:
            add("links", f"CAN {k}", f"median {b['median_us']:.0f} µs", f"p99 {b['p99_us']:.0f} µs")
        elif "items_per_second" in b and "vcan" in k:
            add("links", f"CAN {k}", rate(b["items_per_second"]) + " frames")
        else:
            add("links", f"CAN {k}", fmt_ns(ns(b)))

# 6. memory
for f, label in (("train.time.txt", "rprime train --no-plot peak RSS"),
                 ("train-plot.time.txt", "rprime train peak RSS (incl. the matplotlib child)")):
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text(f))
    if m:
        add("memory", label, f"{int(m.group(1)) / 1024:.1f} MiB")
ct = text("core_bench.txt")
for pat, label in ((r"sizeof\(paper_controller\)\s+= (\d+)", "paper_controller (65 states), x86-64"),
                   (r"sizeof\(seven_signal_controller\) = (\d+)", "seven_signal_controller (4^7+1 states), x86-64"),
                   (r"policy image \(paper\)\s+= (\d+)", "policy image (paper)")):
    m = re.search(pat, ct)
    if m:
        add("memory", label, f"{int(m.group(1))} B")
cb = load_bench("core_bench")
for k in ("BM_controller_learn_step", "BM_controller_eval_step", "BM_three_signal_encode"):
    if k in cb:
        add("core", k, fmt_ns(ns(cb[k])))

w = max(len(r[1]) for r in rows)
v = max(len(str(r[2])) for r in rows)
section = None
for s, f, val, note in rows:
    if s != section:
        print(f"\n[{s}]")
        section = s
    print(f"  {f:<{w}}  {str(val):>{v}}  {note}")
