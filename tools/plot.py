#!/usr/bin/python3
"""Plots for an rprime output directory (rprime train / experiment --out DIR).

    /usr/bin/python3 tools/plot.py DIR

Reads DIR/windows.csv (per 500-step window, one block per arm and seed),
DIR/trajectory.csv and DIR/world.json when present, and writes:

    rho.png         rho at the end of each window, mean over seeds per arm
                    (band: +/- 1 sd), like the paper's Fig. 7 and 8;
    collisions.png  cumulative collision steps over steps, mean per arm
                    (band: +/- 1 sd), like the paper's Fig. 9;
    trajectory.png  one run's path over the world map, teacher and learning
                    phases in different colours, collision steps marked;
                    for `rprime eval --out` (trajectory.csv with an
                    `episode` column) every evaluation episode, one colour
                    each, its start marked;
    variants.png    (experiments with summary.json) per condition, the win
                    rule's metric per arm, mean +/- sd, the baseline and
                    the winners marked.

With several conditions, rho.png and collisions.png show the first
condition only (its label is in the title).

Needs Debian's python3-matplotlib (apt-get install python3-matplotlib).
Exit status: 0 plots written, 1 bad input, 3 matplotlib missing.
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon
except ImportError:
    print("plot.py: matplotlib is not installed for /usr/bin/python3; "
          "install it with: sudo apt-get install python3-matplotlib", file=sys.stderr)
    sys.exit(3)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_rows(out_dir, name):
    """The rows of out_dir/name; [] if there is no such file."""
    path = os.path.join(out_dir, name)
    return read_csv(path) if os.path.exists(path) else []


def save(fig, out_dir, name):
    """Writes fig to out_dir/name (110 dpi) and closes it. Returns: [name]."""
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, name), dpi=110)
    plt.close(fig)
    return [name]


def mean_sd(values):
    n = len(values)
    m = sum(values) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return m, sd


def per_arm_series(rows, column):
    """{arm: (steps, means, sds)} of `column` by window end, over seeds."""
    by_arm = {}
    for r in rows:
        by_arm.setdefault(r["arm"], {}).setdefault(int(r["step_end"]), []).append(float(r[column]))
    out = {}
    for arm, by_step in by_arm.items():
        steps = sorted(by_step)
        stats = [mean_sd(by_step[s]) for s in steps]
        out[arm] = (steps, [m for m, _ in stats], [s for _, s in stats])
    return out


def band_plot(ax, series, teacher_steps):
    for arm, (steps, means, sds) in sorted(series.items()):
        line, = ax.plot(steps, means, label=arm, linewidth=1.5)
        lo = [m - s for m, s in zip(means, sds)]
        hi = [m + s for m, s in zip(means, sds)]
        ax.fill_between(steps, lo, hi, color=line.get_color(), alpha=0.15, linewidth=0)
    if teacher_steps:
        ax.axvline(teacher_steps, color="grey", linestyle=":", linewidth=1)
        ax.text(teacher_steps, ax.get_ylim()[1], " teacher ends", va="top", fontsize=8, color="grey")
    ax.set_xlabel("step")
    ax.grid(alpha=0.3)
    ax.legend()


def teacher_steps_of(rows):
    ends = [int(r["step_end"]) for r in rows if r.get("phase") == "teacher"]
    return max(ends) if ends else 0


def plot_windows(out_dir):
    rows = read_rows(out_dir, "windows.csv")
    if not rows:
        return []
    labels = [r["condition"] for r in rows if "condition" in r]
    title_extra = ""
    if labels and len(set(labels)) > 1:
        first = labels[0]
        rows = [r for r in rows if r["condition"] == first]
        title_extra = f"\n{first}"
    teach = teacher_steps_of(rows)
    n_seeds = len({(r["arm"], r["seed"]) for r in rows}) // max(1, len({r["arm"] for r in rows}))
    written = []
    for column, ylabel, what, name in (("rho", "average reward estimate rho", "rho", "rho.png"),
                                       ("cumulative_collisions", "cumulative collision steps", "collisions",
                                        "collisions.png")):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        band_plot(ax, per_arm_series(rows, column), teach)
        ax.set_ylabel(ylabel)
        ax.set_title(f"{what} over steps (mean +/- sd over {n_seeds} seed(s)){title_extra}")
        written += save(fig, out_dir, name)
    return written


def draw_world(ax, world):
    for s in world.get("segments", []):
        ax.plot([s[0], s[2]], [s[1], s[3]], color="black", linewidth=1)
    for b in world.get("boxes", []):
        ax.add_patch(Polygon(b, closed=True, facecolor="0.6", edgecolor="black", linewidth=0.8))
    for c in world.get("circles", []):
        ax.add_patch(Circle((c[0], c[1]), c[2], facecolor="0.6", edgecolor="black", linewidth=0.8))
    for d in world.get("dynamic_paths", []):
        xs = [p[0] for p in d]
        ys = [p[1] for p in d]
        ax.plot(xs, ys, color="tab:purple", linestyle="--", linewidth=0.8, alpha=0.6)


def plot_eval_episodes(ax, rows):
    """Every evaluation episode of `rprime eval --out`: one line per episode."""
    episodes = {}
    for r in rows:
        episodes.setdefault(int(r["episode"]), []).append(r)
    cmap = plt.get_cmap("tab10")
    for i, (ep, pts) in enumerate(sorted(episodes.items())):
        colour = cmap(i % 10)
        ax.plot([float(p["x_mm"]) for p in pts], [float(p["y_mm"]) for p in pts], color=colour, linewidth=0.7,
                alpha=0.85, label=f"episode {ep}")
        ax.scatter([float(pts[0]["x_mm"])], [float(pts[0]["y_mm"])], marker="*", s=90, color=colour,
                   edgecolor="black", linewidth=0.5, zorder=4)
    return len(episodes)


def mark_collisions(ax, rows):
    """The steps with the bump set, as red dots."""
    bx = [float(r["x_mm"]) for r in rows if r["bump"] == "1"]
    by = [float(r["y_mm"]) for r in rows if r["bump"] == "1"]
    if bx:
        ax.scatter(bx, by, s=6, color="red", zorder=3, label=f"collision steps ({len(bx)})")


def map_axes(ax):
    """Equal scales, axes in mm."""
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def plot_trajectory(out_dir):
    rows = read_rows(out_dir, "trajectory.csv")
    if not rows:
        return []
    fig, ax = plt.subplots(figsize=(9, 6))
    world_path = os.path.join(out_dir, "world.json")
    title = "trajectory"
    if os.path.exists(world_path):
        with open(world_path) as f:
            world = json.load(f)
        draw_world(ax, world)
        title = f"trajectory in '{world.get('name', '?')}'"
    if "episode" in rows[0]:
        n = plot_eval_episodes(ax, rows)
        mark_collisions(ax, rows)
        map_axes(ax)
        ax.set_title(f"greedy evaluation{title[len('trajectory'):]}: {n} episodes (stars: start poses), "
                     f"{len(rows)} steps", fontsize=10)
        ax.legend(loc="upper right", fontsize=7, ncol=2)
        return save(fig, out_dir, "trajectory.png")
    colours = {"teacher": "tab:green", "learn": "tab:blue", "eval": "tab:orange", "run": "tab:blue"}
    phases = []
    for r in rows:
        if not phases or phases[-1][0] != r["phase"]:
            phases.append((r["phase"], [], []))
        phases[-1][1].append(float(r["x_mm"]))
        phases[-1][2].append(float(r["y_mm"]))
    seen = set()
    for phase, xs, ys in phases:
        label = phase if phase not in seen else None
        seen.add(phase)
        ax.plot(xs, ys, color=colours.get(phase, "tab:gray"), linewidth=0.6, alpha=0.8, label=label)
    mark_collisions(ax, rows)
    start = rows[0]
    ax.scatter([float(start["x_mm"])], [float(start["y_mm"])], marker="*", s=120, color="black", zorder=4,
               label="start")
    map_axes(ax)
    label = rows[0].get("arm", "")
    seed = rows[0].get("seed", "")
    ax.set_title(f"{title}: {label} seed {seed}, {len(rows)} steps")
    ax.legend(loc="upper right", fontsize=8)
    return save(fig, out_dir, "trajectory.png")


def plot_variants(out_dir):
    path = os.path.join(out_dir, "summary.json")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        s = json.load(f)
    if not str(s.get("schema", "")).startswith("rprime-experiment/") or "win_rule" not in s:
        return []
    metric = s["win_rule"]["metric"]
    conds = s["conditions"]
    if not conds or len(conds[0]["arms"]) < 2:
        return []
    fig, axes = plt.subplots(1, len(conds), figsize=(3.2 * len(conds) + 1.5, 0.32 * len(conds[0]["arms"]) + 1.6),
                             sharey=True, squeeze=False)
    for ax, c in zip(axes[0], conds):
        arms = list(c["arms"])
        means = [c["arms"][a][metric]["mean"] for a in arms]
        sds = [c["arms"][a][metric]["sd"] for a in arms]
        verdict = c.get("verdict", {})
        wins = {x["arm"] for x in verdict.get("candidates", []) if x.get("win")}
        base = verdict.get("baseline", "")
        colours = ["tab:green" if a in wins else ("tab:gray" if a == base else "tab:blue") for a in arms]
        y = list(range(len(arms)))
        ax.barh(y, means, xerr=sds, color=colours, alpha=0.8, capsize=2)
        ax.set_yticks(y)
        ax.set_yticklabels(arms, fontsize=8)
        ax.invert_yaxis()
        ax.set_title(c["world"] + ("" if len({x["world"] for x in conds}) == len(conds) else "\n" + c["label"]),
                     fontsize=9)
        ax.set_xlabel(metric, fontsize=8)
        ax.tick_params(axis="x", labelsize=8)
    fig.suptitle(f"{metric}, mean +/- sd (grey: baseline, green: wins by the rule)", fontsize=10)
    return save(fig, out_dir, "variants.png")


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 1 if len(argv) != 2 else 0
    out_dir = argv[1]
    if not os.path.isdir(out_dir):
        print(f"plot.py: '{out_dir}' is not a directory", file=sys.stderr)
        return 1
    try:
        written = plot_windows(out_dir) + plot_trajectory(out_dir) + plot_variants(out_dir)
    except (KeyError, ValueError) as e:
        print(f"plot.py: malformed input in '{out_dir}': {e}", file=sys.stderr)
        return 1
    if not written:
        print(f"plot.py: nothing to plot in '{out_dir}' (no windows.csv or trajectory.csv)", file=sys.stderr)
        return 1
    for w in written:
        print(os.path.join(out_dir, w))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
