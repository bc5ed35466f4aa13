#!/usr/bin/env python3
"""Condition ticks against compaction depth on the café goals (BTPG RW single / multi / mix).

For every goal and depth, plans with OBTEA at that compaction depth, executes the tree from the
initial state and records the condition ticks — the paper's measure (every literal of every
condition node ticked) and the tick engine's (literals evaluated, with short-circuit). Checks on
the way that compaction changes neither the executed actions nor the cost. Writes a Markdown
table and a line plot (one line per goal set).

    python python/examples/compaction_ablation.py --out-dir docs/img --depths 0-8
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

from _common import REPO, datasets_dir, progress, pyplot

import obtea_rs

SETS = ("single", "multi", "mix")


def parse_depths(s: str) -> list[int]:
    out: list[int] = []
    for part in s.split(","):
        if "-" in part:
            lo, hi = part.split("-")
            out += range(int(lo), int(hi) + 1)
        else:
            out.append(int(part))
    return sorted(set(out))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out-dir", type=Path, default=REPO / "target" / "plots", help="folder for the PNG and Markdown")
    ap.add_argument("--depths", default="0-8", help="compaction depths, e.g. 0-8 or 0,1,2,4 (default 0-8)")
    ap.add_argument("--goals", type=int, default=0, help="use only the first N goals of each set (0: all)")
    a = ap.parse_args()
    depths = parse_depths(a.depths)

    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    sets: dict[str, list[obtea_rs.Goal]] = {}
    for s in SETS:
        text = (datasets_dir() / "btpg" / f"RW_{s}_100_processed_data.txt").read_text()
        goals = [cafe.parse_goal(g.goal) for g in obtea_rs.parse_btpg_goals(text)]
        sets[s] = goals[: a.goals] if a.goals else goals

    # paper[s][d] / engine[s][d]: mean condition ticks of set s at depth d.
    paper: dict[str, dict[int, float]] = {s: {} for s in SETS}
    engine: dict[str, dict[int, float]] = {s: {} for s in SETS}
    nodes: dict[str, dict[int, float]] = {s: {} for s in SETS}
    total = sum(len(g) for g in sets.values()) * len(depths)
    with progress(total=total, desc="plans", unit="plan") as bar:
        for s, goals in sets.items():
            reference = [obtea_rs.plan(cafe, g, compaction_depth=0).tree.simulate() for g in goals]
            for d in depths:
                pt, et, nn = [], [], []
                for g, ref in zip(goals, reference):
                    tree = obtea_rs.plan(cafe, g, compaction_depth=d).tree
                    sim = tree.simulate()
                    if sim.actions != ref.actions or sim.cost != ref.cost:
                        raise SystemExit(f"compaction depth {d} changed the behaviour on {g}")
                    pt.append(tree.paper_condition_ticks()[0])
                    et.append(sim.condition_ticks)
                    nn.append(len(tree))
                    bar.update()
                paper[s][d] = statistics.mean(pt)
                engine[s][d] = statistics.mean(et)
                nodes[s][d] = statistics.mean(nn)

    a.out_dir.mkdir(parents=True, exist_ok=True)
    head = "| depth | " + " | ".join(f"RW {s}: ticks (paper) | ticks (engine) | nodes" for s in SETS) + " |"
    sep = "|---:|" + "---:|---:|---:|" * len(SETS)
    rows = [
        f"| {d} | " + " | ".join(f"{paper[s][d]:.1f} | {engine[s][d]:.1f} | {nodes[s][d]:.1f}" for s in SETS) + " |"
        for d in depths
    ]
    counts = ", ".join(f"{s} {len(sets[s])}" for s in SETS)
    md = "\n".join(
        [
            f"Mean condition ticks per goal when executing the OBTEA tree from the initial state, by compaction depth (goals: {counts}).",
            "Paper: every literal of every condition node ticked; engine: literals evaluated with short-circuit.",
            "",
            head,
            sep,
            *rows,
        ]
    )
    (a.out_dir / "compaction_ablation.md").write_text(md + "\n")
    print(md)

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for s, marker in zip(SETS, "osD"):
        ax.plot(depths, [paper[s][d] for d in depths], marker=marker, label=f"RW {s} ({len(sets[s])} goals)")
    ax.set_xlabel("compaction depth (0 = no compaction)")
    ax.set_ylabel("mean condition ticks per goal")
    ax.set_title("OBTEA on the café goals: condition ticks vs compaction depth")
    ax.set_xticks(depths)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = a.out_dir / "compaction_ablation.png"
    fig.savefig(png)
    print(f"wrote {png} and {a.out_dir / 'compaction_ablation.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
