#!/usr/bin/env python3
"""Cost of one `obtea_rs.plan()` call from Python on the 210 BTPG café (RW) goals, against the
same call measured inside Rust, and against the authors' Python implementation.

For every goal and round it records
- the wall time of `plan(cafe, goal)` seen from Python (`time.perf_counter_ns`), and
- the planner's own `PlanResult.time`, measured in Rust around `obtea_planner::plan` (the same
  call `cargo bench -p obtea-benches --bench btpg_goals` times);
the difference is the binding's overhead (argument conversion, releasing and re-taking the GIL,
building the result objects). Goals are parsed once beforehand (`--parse-in-loop` includes it).
The CPU time per goal (`time.process_time`) is compared with the authors' 22.6 ms CPU per RW
goal on this machine kind.

    python python/examples/bench_plan.py --rounds 20 --out target/bench_plan.md
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from _common import REPO, datasets_dir, progress, report

import obtea_rs

AUTHORS_MS_PER_GOAL = 22.6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=20, help="passes over the 210 goals (default 20)")
    ap.add_argument("--warmup", type=int, default=2, help="untimed passes first (default 2)")
    ap.add_argument("--parse-in-loop", action="store_true", help="pass goal strings, so parsing is timed too")
    ap.add_argument("--out", type=Path, help="also write the Markdown summary here")
    a = ap.parse_args()

    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    texts = []
    for s in ("single", "multi", "mix"):
        path = datasets_dir() / "btpg" / f"RW_{s}_100_processed_data.txt"
        texts += [g.goal for g in obtea_rs.parse_btpg_goals(path.read_text())]
    goals = texts if a.parse_in_loop else [cafe.parse_goal(t) for t in texts]
    plan = obtea_rs.plan

    for _ in range(a.warmup):
        for g in goals:
            plan(cafe, g)

    py_ns: list[int] = []  # per call, seen from Python
    rust_s: list[float] = []  # per call, measured in Rust
    cpu0 = time.process_time()
    wall0 = time.perf_counter()
    for _ in progress(range(a.rounds), desc="rounds", unit="round"):
        for g in goals:
            t = time.perf_counter_ns()
            r = plan(cafe, g)
            py_ns.append(time.perf_counter_ns() - t)
            rust_s.append(r.time)
    cpu = time.process_time() - cpu0
    wall = time.perf_counter() - wall0
    calls = len(py_ns)

    py_us = [x / 1e3 for x in py_ns]
    rust_us = [x * 1e6 for x in rust_s]
    over_us = [p - r for p, r in zip(py_us, rust_us)]
    cpu_ms_per_goal = cpu / calls * 1e3
    rows = [
        ("plan() from Python (wall)", statistics.mean(py_us), statistics.median(py_us)),
        ("planner inside Rust (PlanResult.time)", statistics.mean(rust_us), statistics.median(rust_us)),
        ("binding overhead (difference)", statistics.mean(over_us), statistics.median(over_us)),
    ]
    lines = [
        f"RW goals: {len(goals)} × {a.rounds} rounds = {calls} calls"
        + (" (goal strings: parsing included)" if a.parse_in_loop else " (goals parsed once)"),
        "",
        "| per plan() call | mean (µs) | median (µs) |",
        "|---|---:|---:|",
        *[f"| {n} | {m:.1f} | {md:.1f} |" for n, m, md in rows],
        "",
        f"CPU time per goal from Python: {cpu_ms_per_goal * 1e3:.1f} µs "
        f"({wall / calls * 1e6:.1f} µs wall, loop included); authors' Python implementation: "
        f"{AUTHORS_MS_PER_GOAL} ms → speed-up ×{AUTHORS_MS_PER_GOAL / cpu_ms_per_goal:.0f}.",
    ]
    text = "\n".join(lines)
    report(text, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
