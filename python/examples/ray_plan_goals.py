#!/usr/bin/env python3
"""Plans all BTPG goal sets (RW: café, VH: VirtualHome, RHS: RoboTHOR-small; 810 goals) over a
Ray cluster, or a local process pool, through `obtea_rs.parallel`, and prints a table per goal
file: goals planned, failures, mean cost, how many costs equal the dataset's reference plan's
(`Scenario.execute` of its `Optimal Actions`), planner time.

The workers return full `PlanResult`s (tree, goal, sub-goals; they pickle compactly and the tree
is decoded when first asked for), the same objects the in-process loop gives. `--compare` also
plans every goal in this process (`obtea_rs.plan` in a loop), checks that the costs are
identical, and times both side by side over `--rounds` passes with the workers kept warm (pool
start-up is reported separately), printing the throughput ratio and the load; after the timed
passes it decodes every tree of the last pass and checks it equals the loop's (timed apart).
With psutil installed it also accounts the CPU time of every local process per pool pass (the
driver, the workers, Ray's raylet, GCS and other processes), which says where a pass's time
goes independently of other load on the machine.

    python python/examples/ray_plan_goals.py --backend ray --workers 2 --compare --rounds 5
    python python/examples/ray_plan_goals.py --backend process --sets RW --limit 20
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

from _common import REPO, datasets_dir, report

import obtea_rs
from obtea_rs import parallel

SETS = {"RW": "cafe.toml", "VH": "virtualhome.toml", "RHS": "robothow_small.toml"}


def load(sets: list[str], limit: int):
    scenarios = {k: obtea_rs.Scenario.from_file(REPO / "scenarios" / SETS[k]) for k in sets}
    items, files, refs = [], [], []
    for k in sets:
        for kind in ("single", "multi", "mix"):
            name = f"{k}_{kind}_100_processed_data.txt"
            goals = obtea_rs.parse_btpg_goals((datasets_dir() / "btpg" / name).read_text())
            for g in goals[: limit or None]:
                items.append((k, g.goal))
                files.append(name.removesuffix("_100_processed_data.txt"))
                try:
                    refs.append(scenarios[k].execute(g.optimal_actions)[0])
                except (ValueError, KeyError):
                    refs.append(None)
    return scenarios, items, files, refs


def table(items, files, refs, results) -> str:
    rows = {}
    for (_, _), f, ref, r in zip(items, files, refs, results):
        row = rows.setdefault(f, {"n": 0, "ok": 0, "failed": 0, "costs": [], "same": 0, "ms": 0.0})
        row["n"] += 1
        if r.ok:
            row["ok"] += 1
            row["costs"].append(r.value.cost)
            row["same"] += ref == r.value.cost
            row["ms"] += r.value.time * 1e3
        else:
            row["failed"] += 1
    lines = [
        "| goal file | goals | planned | failed | mean cost | cost = BTPG reference | planner ms (sum) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for f, row in rows.items():
        mean = statistics.mean(row["costs"]) if row["costs"] else float("nan")
        lines.append(f"| {f} | {row['n']} | {row['ok']} | {row['failed']} | {mean:.1f} | {row['same']} | {row['ms']:.1f} |")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--backend", choices=parallel.BACKENDS, default="ray", help="default: ray")
    ap.add_argument("--workers", type=int, help="worker processes / actors (default: all CPUs)")
    ap.add_argument("--address", help="Ray cluster address (default: start a local runtime)")
    ap.add_argument("--sets", default="RW,VH,RHS", help="goal sets (default RW,VH,RHS)")
    ap.add_argument("--limit", type=int, default=0, help="first N goals per file (0: all)")
    ap.add_argument("--chunk-size", type=int, help="goals per task call (default: ~8 chunks per worker)")
    ap.add_argument("--compare", action="store_true", help="also plan in this process, compare costs and throughput")
    ap.add_argument("--rounds", type=int, default=3, help="timed passes for --compare (default 3)")
    ap.add_argument("--progress", action="store_true", help="tqdm progress bar on stderr")
    ap.add_argument("--out", type=Path, help="also write the tables here (Markdown)")
    a = ap.parse_args()

    sets = a.sets.split(",")
    unknown = [s for s in sets if s not in SETS]
    if unknown:
        ap.error(f"unknown goal set(s) {unknown}; known: {', '.join(SETS)}")
    scenarios, items, files, refs = load(sets, a.limit)
    options = {}
    if a.backend == "ray":
        import ray

        from obtea_rs import ray as obtea_ray

        if not ray.is_initialized():
            if a.address:
                ray.init(address=a.address, log_to_driver=False)
            else:
                obtea_ray.start_local(num_cpus=a.workers, log_to_driver=False)
    started = time.perf_counter()
    with parallel.WorkerPool(scenarios, backend=a.backend, workers=a.workers, **options) as pool:
        run = lambda progress=False: list(pool.plan_goals(items, chunk_size=a.chunk_size, progress=progress, full=True))  # noqa: E731
        results = run(a.progress)
        first = time.perf_counter() - started
        out = [f"{len(items)} BTPG goals, backend {a.backend} ({pool.workers} workers): first pass {first:.2f} s "
               "(worker start-up included)", "", table(items, files, refs, results)]
        assert [r.index for r in results] == list(range(len(items)))
        failures = [r for r in results if not r.ok]
        for r in failures[:5]:
            print(f"goal {r.index} ({items[r.index][1]}): {r.error}", file=sys.stderr)
        if a.compare:
            out += ["", compare(pool, run, scenarios, items, results, a.rounds)]
    text = "\n".join(out)
    report(text, a.out)
    return 0


def _role(proc) -> str:
    """What a descendant process of the driver is, for the CPU table."""
    try:
        cmd = " ".join(proc.cmdline())
        name = proc.name()
    except Exception:  # gone meanwhile
        return "other"
    if cmd.startswith("ray::_Worker") or "multiprocessing" in cmd and "resource_tracker" not in cmd:
        return "workers"
    if name in ("raylet", "gcs_server"):
        return name
    return "other"


def _cpu_seconds(pid: int) -> float:
    """CPU time of every thread of `pid`, in nanoseconds from schedstat (Linux), so per-pass
    differences are exact; psutil's clock-tick figures otherwise."""
    try:
        total = 0
        for tid in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{tid}/schedstat") as f:
                total += int(f.read().split()[0])
        return total / 1e9
    except (OSError, ValueError, IndexError):
        import psutil

        t = psutil.Process(pid).cpu_times()
        return t.user + t.system


class ProcessCpu:
    """CPU seconds of this process and its descendants by role: the driver, the workers
    (actors or pool processes), the raylet, the GCS, other processes (Ray's log monitor,
    agents, idle workers). Needs psutil (to find the descendants); None without it. Sees the
    processes of this machine only (on a cluster: the driver's node)."""

    def __init__(self):
        import psutil

        self._me = psutil.Process()

    def snapshot(self, driver_first: bool) -> dict[tuple[str, int], float]:
        """CPU seconds by (role, pid). Reading the others' figures costs the driver some CPU:
        read its own last before a pass and first after it, so that is not counted."""
        out = {("driver", self._me.pid): _cpu_seconds(self._me.pid)} if driver_first else {}
        for c in self._me.children(recursive=True):
            try:
                out[(_role(c), c.pid)] = _cpu_seconds(c.pid)
            except Exception:  # gone meanwhile
                pass
        if not driver_first:
            out[("driver", self._me.pid)] = _cpu_seconds(self._me.pid)
        return out

    @staticmethod
    def by_role(before, after) -> dict[str, float]:
        roles: dict[str, float] = {}
        for key, v in after.items():
            roles[key[0]] = roles.get(key[0], 0.0) + v - before.get(key, 0.0)
        return roles


def process_cpu() -> ProcessCpu | None:
    try:
        return ProcessCpu()
    except ImportError:
        return None


def compare(pool, run, scenarios, items, results, rounds: int) -> str:
    """Costs of the in-process loop against the pool's; both timed in alternation, with the
    CPU time of every local process per pool pass when psutil is installed."""

    def loop():
        cpu = time.thread_time()
        out = []
        for k, g in items:
            try:
                out.append(obtea_rs.plan(scenarios[k], g))
            except obtea_rs.ObteaError:
                out.append(None)
        loop_cpu.append(time.thread_time() - cpu)
        return out

    loop_cpu: list[float] = []
    mine = loop()
    local = [r.cost if r is not None else None for r in mine]
    theirs = [r.value.cost if r.ok else None for r in results]
    same = sum(x == y for x, y in zip(local, theirs))
    if same != len(items):
        raise SystemExit(f"costs differ on {len(items) - same} of {len(items)} goals")
    accounting = process_cpu()
    cpus = os.cpu_count() or 1
    load_before = os.getloadavg()
    t_loop, t_pool, projected, roles, planning, unused = [], [], [], [], [], []
    for _ in range(rounds):
        t = time.perf_counter()
        loop()
        t_loop.append(time.perf_counter() - t)
        before = accounting.snapshot(driver_first=False) if accounting else None
        t, cpu = time.perf_counter(), time.thread_time()
        again = run()
        t_pool.append(time.perf_counter() - t)
        driver_cpu = time.thread_time() - cpu
        after = accounting.snapshot(driver_first=True) if accounting else None
        assert [r.value.cost if r.ok else None for r in again] == local
        per_worker: dict[str, float] = {}
        for r in again:
            per_worker[r.worker] = per_worker.get(r.worker, 0.0) + r.cpu
        planning.append(sum(per_worker.values()))
        if accounting:
            by_pid = {k[1]: v - before.get(k, 0.0) for k, v in after.items() if k[0] == "workers"}
            roles.append(ProcessCpu.by_role(before, after))
            unused.append(cpus * t_pool[-1] - sum(roles[-1].values()))
            # On idle cores a pass takes at least its busiest worker process's CPU time, and at
            # least the CPU time of every local process spread over the cores.
            busy = max(max(by_pid.values(), default=0.0), sum(roles[-1].values()) / cpus)
        else:
            busy = max(max(per_worker.values()), (sum(per_worker.values()) + driver_cpu) / cpus)
        projected.append(loop_cpu[-1] / busy)
    load_after = os.getloadavg()
    t = time.perf_counter()
    trees = [r.value.tree if r.ok else None for r in again]
    t_trees = time.perf_counter() - t
    if any((a is None) != (b is None) or (a is not None and a.tree != b) for a, b in zip(mine, trees)):
        raise SystemExit("a tree from the workers differs from the in-process one")
    n = len(items)
    lp, pp = statistics.median(t_loop), statistics.median(t_pool)
    lines = [
        f"costs: identical on all {n} goals (in-process loop vs {pool.backend} workers)",
        f"| run ({rounds} passes, median) | s per pass | goals/s |",
        "|---|---:|---:|",
        f"| single-process loop | {lp:.3f} | {n / lp:.0f} |",
        f"| {pool.backend}, {pool.workers} workers (warm) | {pp:.3f} | {n / pp:.0f} |",
        "",
        f"throughput ratio (wall clock): {lp / pp:.2f}x; load average (1 min) {load_before[0]:.2f} before, "
        f"{load_after[0]:.2f} after, on {cpus} CPUs",
    ]
    if roles:
        ms = {k: 1e3 * statistics.median(r.get(k, 0.0) for r in roles) for k in ("workers", "driver", "raylet", "gcs_server", "other")}
        total = 1e3 * statistics.median(sum(r.values()) for r in roles)
        lines += [
            "",
            "| CPU ms per pass (median) | loop | pool pass |",
            "|---|---:|---:|",
            f"| planning (inside `obtea_rs.plan`) | {1e3 * statistics.median(loop_cpu):.1f} | {1e3 * statistics.median(planning):.1f} |",
            *(f"| {k} processes | | {v:.1f} |" for k, v in ms.items() if v > 0 or k in ("workers", "driver")),
            f"| all local processes | | {total:.1f} |",
            "",
            f"a pass needs at least {total / cpus / 1e3:.3f} s of {cpus} idle CPUs (all local processes' CPU / {cpus}); "
            f"CPU beyond planning: {total - 1e3 * statistics.median(planning):.1f} ms",
            f"CPU time left unused during a pass ({cpus} x wall clock - all local processes' CPU; on an idle machine, "
            f"workers waiting at the pass's end or for the driver): {1e3 * statistics.median(unused):.1f} ms",
        ]
    lines += [
        f"CPU-time projection for idle cores (loop CPU / the pass's critical CPU path): {statistics.median(projected):.2f}x",
        f"trees: all {n} equal to the loop's; decoding them all on the driver took {t_trees:.3f} s (once, on first access)",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
