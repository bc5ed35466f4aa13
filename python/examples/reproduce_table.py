#!/usr/bin/env python3
"""The paper's random-problem table (Chen, Cai et al., IJCAI 2024, Table 1) through the Python
API: for each setting (|O|, |Pc|, |Pa|, MAC), generate seeded random problems, plan each with
the baseline (BT Expansion), OBTEA and OBTEA without compaction, execute the three trees from the
start state, and average the executed cost and the condition ticks (the authors' measure: every
literal of every condition node ticked). Writes the table as Markdown and a grouped-bar PNG.

    python python/examples/reproduce_table.py --problems 100 --out-dir docs/img

Settings run in parallel threads (`--jobs`): generation and planning release the GIL.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from _common import REPO, progress, pyplot

import obtea_rs

PLANNERS = {
    "baseline": dict(planner="bt-expansion", compaction_depth=0),
    "obtea": dict(planner="obtea"),
    "obtea_nc": dict(planner="obtea", compaction_depth=0),
}
LABELS = {"baseline": "BT Expansion (baseline)", "obtea": "OBTEA", "obtea_nc": "OBTEA w/o compaction"}


def label(s: tuple[int, ...]) -> str:
    return "({},{},{},{})".format(*s[:4])


def run_setting(setting, problems: int, seed: int, max_steps: int, depth: int, bar, lock) -> dict:
    o, c, a, m, d = setting
    acc: dict[str, dict[str, list[float]]] = {k: {"cost": [], "ticks": [], "nodes": [], "time": []} for k in PLANNERS}
    optimal_baseline = 0
    sizes = []
    for i in range(problems):
        # One at a time: a (500,50,50,5) problem holds ~150 MB.
        (p,) = obtea_rs.random_problems(o, c, a, m, depth=d, count=1, seed=seed, first=i)
        sizes.append((p.literals, p.reached_states, p.actions))
        costs = {}
        for name, kw in PLANNERS.items():
            kw = dict(kw)
            if name == "obtea":
                kw["compaction_depth"] = depth
            r = obtea_rs.plan(p.scenario, p.goal, start=p.start, **kw)
            sim = r.tree.simulate(p.start, max_steps=max_steps)
            if not (sim.succeeded and p.goal.holds(sim.final_state)):
                raise SystemExit(f"{label(setting)} seed {p.seed:#x}: the {name} tree did not reach the goal")
            ticks, _ = r.tree.paper_condition_ticks(p.start, max_steps=max_steps)
            acc[name]["cost"].append(sim.cost)
            acc[name]["ticks"].append(ticks)
            acc[name]["nodes"].append(len(r.tree))
            acc[name]["time"].append(r.time * 1e3)
            costs[name] = sim.cost
        if costs["obtea"] > costs["baseline"] or costs["obtea"] != costs["obtea_nc"]:
            raise SystemExit(f"{label(setting)} seed {p.seed:#x}: OBTEA is not optimal: {costs}")
        optimal_baseline += costs["baseline"] == costs["obtea"]
        with lock:
            bar.update()
    mean = {k: {f: statistics.mean(v) for f, v in fs.items()} for k, fs in acc.items()}
    return {
        "setting": setting,
        "literals": statistics.mean(x[0] for x in sizes),
        "states": statistics.mean(x[1] for x in sizes),
        "actions": statistics.mean(x[2] for x in sizes),
        "mean": mean,
        "baseline_optimal": optimal_baseline / problems,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--problems", type=int, default=100, help="problems per setting (default 100)")
    ap.add_argument("--settings", default="all", help="1-based rows of the paper's table, e.g. 1,2,4 (default all)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--compaction-depth", type=int, default=4, help="OBTEA's compaction depth (default 4)")
    ap.add_argument("--max-steps", type=int, default=500, help="execution step limit (the authors' 500)")
    ap.add_argument("--jobs", type=int, default=0, help="threads (default: CPU count)")
    ap.add_argument("--out-dir", type=Path, default=REPO / "target" / "plots", help="folder for the PNG and Markdown")
    a = ap.parse_args()

    settings = obtea_rs.paper_settings()
    if a.settings != "all":
        settings = [settings[int(i) - 1] for i in a.settings.split(",")]
    jobs = a.jobs or (len(__import__("os").sched_getaffinity(0)) if hasattr(__import__("os"), "sched_getaffinity") else 2)

    lock = threading.Lock()
    with progress(total=len(settings) * a.problems, desc="problems", unit="problem") as bar:
        with ThreadPoolExecutor(max_workers=jobs) as ex:
            futs = [ex.submit(run_setting, s, a.problems, a.seed, a.max_steps, a.compaction_depth, bar, lock) for s in settings]
            results = [f.result() for f in futs]

    a.out_dir.mkdir(parents=True, exist_ok=True)
    lines = [
        f"Random problems, {a.problems} per setting (seed {a.seed}); means of the executed cost and of the",
        "condition ticks (every literal of every condition node ticked) from the start state.",
        f"OBTEA compaction depth {a.compaction_depth}; the baseline is BT Expansion without compaction.",
        "",
        "| (\\|O\\|,\\|Pc\\|,\\|Pa\\|,MAC) | literals | states | actions | cost baseline | cost OBTEA | "
        "ticks baseline | ticks OBTEA | ticks OBTEA w/o compaction | baseline optimal |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        m = r["mean"]
        lines.append(
            f"| {label(r['setting'])} | {r['literals']:.0f} | {r['states']:.0f} | {r['actions']:.0f} | "
            f"{m['baseline']['cost']:.1f} | {m['obtea']['cost']:.1f} | "
            f"{m['baseline']['ticks']:.1f} | {m['obtea']['ticks']:.1f} | {m['obtea_nc']['ticks']:.1f} | "
            f"{100 * r['baseline_optimal']:.0f}% |"
        )
    md = "\n".join(lines)
    (a.out_dir / "random_table.md").write_text(md + "\n")
    print(md)

    plt = pyplot()
    import numpy as np

    x = np.arange(len(results))
    w = 0.27
    fig, axes = plt.subplots(2, 1, figsize=(max(6.4, 1.0 * len(results) + 2), 6.4), dpi=120, sharex=True)
    for ax, field, title in ((axes[0], "cost", "executed cost"), (axes[1], "ticks", "condition ticks")):
        for i, k in enumerate(PLANNERS):
            ax.bar(x + (i - 1) * w, [r["mean"][k][field] for r in results], w, label=LABELS[k])
        ax.set_ylabel(f"mean {title}")
        ax.grid(True, axis="y", alpha=0.3)
    axes[1].set_yscale("log")
    axes[0].legend(fontsize="small")
    axes[0].set_title(f"Random problems ({a.problems} per setting): baseline vs OBTEA vs OBTEA w/o compaction")
    axes[1].set_xticks(x, [label(r["setting"]) for r in results], rotation=30, ha="right")
    axes[1].set_xlabel("setting (|O|, |Pc|, |Pa|, MAC)")
    fig.tight_layout()
    png = a.out_dir / "random_table.png"
    fig.savefig(png)
    print(f"wrote {png} and {a.out_dir / 'random_table.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
