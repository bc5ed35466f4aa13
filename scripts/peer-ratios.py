#!/usr/bin/env python3
"""Their OBTEA / ours OBTEA per table and per run, and how much the runs differ.

Reads the JSONL files `scripts/bench-peers.sh` writes (one directory per run) and prints, for
each table (RW, RHS, VH, RAND10, RAND50):

- the ratio of means and the ratio of medians (their CPU / our in-process planning time, as in
  SUMMARY.md), with a 90 % bootstrap interval for the ratio of medians (2 000 resamples of the
  problems, fixed seed, so the figure is reproducible from the same files);
- on the BTPG tables (same goals for both), the median and quartiles of the per-goal ratio
  their_i / ours_i: a goal's two timings are taken seconds apart, so this is the figure least
  moved by a change of load between goals;
- across runs: each run's figures, and the spread (largest / smallest - 1) of each.

A peer timeout counts at the cap, which makes every ratio it enters a lower bound (`≥`).
Only the standard library is used.

    python3 scripts/peer-ratios.py out/peers/run1 out/peers/run2
"""
import json
import random
import statistics
import sys
from pathlib import Path

TABLES = ("RW", "RHS", "VH", "RAND10", "RAND50")


def read(path):
    rows, head = [], {}
    for line in path.read_text().splitlines():
        r = json.loads(line)
        if r["kind"] == "header":
            head = r
        elif r["kind"] in ("goal", "problem"):
            rows.append(r)
    return head, rows


def pairs(head, rows):
    """(their OBTEA ms, ours ms, peer timed out) per goal/problem, ours solved."""
    cap = head.get("timeout_s", 60.0) * 1e3
    out = []
    for r in rows:
        p = r["obtea"]
        theirs = p["cpu_s"] * 1e3 if p["status"] == "ok" else cap
        if "ours_plan" in r:  # BTPG: same goal for both
            o = r["ours_plan"]
            if o["status"] != "ok":
                continue
            ours = o["time_s"] * 1e3
        else:  # random: each system's own problem of the same size
            ours = r["ours"]["time_ms_obtea"]
        out.append((theirs, ours, p["status"] != "ok"))
    return out


def quantile(v, q):
    v = sorted(v)
    i = q * (len(v) - 1)
    lo = int(i)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (i - lo)


def figures(head, rows):
    ps = pairs(head, rows)
    theirs = [t for t, _, _ in ps]
    ours = [o for _, o, _ in ps]
    f = {
        "n": len(ps),
        "bound": any(to for _, _, to in ps),
        "mean": statistics.mean(theirs) / statistics.mean(ours),
        "median": statistics.median(theirs) / statistics.median(ours),
    }
    rng = random.Random(15)
    boot = []
    for _ in range(2000):
        t = [theirs[rng.randrange(len(ps))] for _ in ps]
        o = [ours[rng.randrange(len(ps))] for _ in ps]
        boot.append(statistics.median(t) / statistics.median(o))
    f["median_ci"] = (quantile(boot, 0.05), quantile(boot, 0.95))
    if rows and "ours_plan" in rows[0]:
        per = [t / o for t, o, _ in ps if o > 0]
        f["per_goal"] = (quantile(per, 0.25), statistics.median(per), quantile(per, 0.75))
    return f


def x(v):
    return f"{v:.0f}×" if v >= 10 else f"{v:.2g}×"


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    runs = [Path(a) for a in argv]
    table = {}
    for run in runs:
        for name in TABLES:
            path = run / f"{name}.jsonl"
            if path.exists():
                head, rows = read(path)
                table.setdefault(name, []).append((run, head, figures(head, rows)))
    print("| table | run | load at start | n | ratio of means | ratio of medians (90 % bootstrap) "
          "| per-goal ratio, median (quartiles) |")
    print("|---|---|---|---|---|---|---|")
    for name, per_run in table.items():
        for run, head, f in per_run:
            ge = "≥" if f["bound"] else ""
            lo, hi = f["median_ci"]
            pg = f.get("per_goal")
            pg = f"{ge}{x(pg[1])} ({x(pg[0])}–{x(pg[2])})" if pg else "– (not the same problems)"
            load = head.get("loadavg_start", [float("nan")])[0]
            print(f"| {name} | {run.name} | {load:.1f} | {f['n']} | {ge}{x(f['mean'])} | "
                  f"{ge}{x(f['median'])} ({x(lo)}–{x(hi)}) | {pg} |")
    if len(runs) > 1:
        print()
        print("Spread across runs (largest / smallest - 1):")
        print()
        for name, per_run in table.items():
            def spread(key, pick=lambda v: v):
                v = [pick(f[key]) for _, _, f in per_run if key in f]
                return f"{max(v) / min(v) - 1:.0%}" if len(v) > 1 else "–"
            print(f"- {name}: ratio of means {spread('mean')}, ratio of medians {spread('median')}"
                  f", per-goal median {spread('per_goal', lambda v: v[1])}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
