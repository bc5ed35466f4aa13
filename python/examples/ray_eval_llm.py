#!/usr/bin/env python3
"""The LLM stage's GA/IA table (LLM-OBTEA easy / medium / hard, as llm_eval.py computes it)
with the instructions spread over a Ray cluster or a local process pool (`obtea_rs.parallel`):
each worker interprets its instructions against its own endpoint (`--llm-url`, repeatable;
worker i uses the i-th modulo their number), results come back in order with progress, and an
instruction that fails (no accepted goal, server error) is a record, not the end of the run.

The endpoints default to `$OBTEA_LLM_URL`. Without one, or when none answers `GET /models`,
the script says so and exits 0 — unless `OBTEA_REQUIRE_LLM=1`, then it exits 1.

    python python/examples/ray_eval_llm.py --llm-url http://127.0.0.1:8765/v1 --limit 5 --backend ray
"""

from __future__ import annotations

import argparse
import os
import sys
import urllib.request
from pathlib import Path

from _common import REPO, datasets_dir, report

import obtea_rs
from obtea_rs import parallel

ROUNDS = (0, 1, 5)


def reachable(url: str, timeout: float = 5.0) -> bool:
    try:
        with urllib.request.urlopen(url.rstrip("/") + "/models", timeout=timeout) as r:
            return r.status == 200
    except OSError:
        return False


def literals(dnf: list[list[str]]) -> set[str]:
    return {lit for term in dnf for lit in term}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--llm-url", action="append", default=[], help="OpenAI-compatible base URL up to /v1 (repeatable)")
    ap.add_argument("--backend", choices=parallel.BACKENDS, default="ray", help="default: ray")
    ap.add_argument("--workers", type=int, help="workers (default: all CPUs)")
    ap.add_argument("--address", help="Ray cluster address (default: start a local runtime)")
    ap.add_argument("--levels", default="easy,medium,hard")
    ap.add_argument("--shots", type=int, default=5, help="few-shot examples per prompt (default 5)")
    ap.add_argument("--limit", type=int, default=5, help="first N instructions per level (default 5; 0: all)")
    ap.add_argument("--max-feedback", type=int, default=max(ROUNDS), help=f"feedback rounds (default {max(ROUNDS)})")
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per request")
    ap.add_argument("--grammar", action="store_true", help="grammar-constrained decoding (llama.cpp servers)")
    ap.add_argument("--interpreter", choices=["llm", "hybrid", "parser"], default="llm",
                    help="who answers: the LLM alone (default: the paper's table), hybrid or the parser")
    ap.add_argument("--out", type=Path, help="also write the table here (Markdown)")
    a = ap.parse_args()

    required = os.environ.get("OBTEA_REQUIRE_LLM") == "1"
    urls = a.llm_url or [u for u in [os.environ.get("OBTEA_LLM_URL", "").strip()] if u]
    live = [u for u in urls if reachable(u)]
    if not live:
        why = f"no endpoint answers ({', '.join(urls)})" if urls else "no endpoint configured (--llm-url or OBTEA_LLM_URL)"
        print(f"ray_eval_llm: {why}; {'failing (OBTEA_REQUIRE_LLM=1)' if required else 'skipped'}.")
        return 1 if required else 0

    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    items, refs = [], []
    for lv in a.levels.split(","):
        pairs = obtea_rs.parse_instruction_pairs((datasets_dir() / "llm-obtea" / f"{lv}.txt").read_text())
        for instruction, reference in pairs[: a.limit or None]:
            items.append(instruction)
            refs.append((lv, literals(obtea_rs.parse_goal(reference, cafe).dnf())))
    if a.backend == "ray":
        import ray

        from obtea_rs import ray as obtea_ray

        if not ray.is_initialized():
            if a.address:
                ray.init(address=a.address, log_to_driver=False)
            else:
                obtea_ray.start_local(num_cpus=a.workers, log_to_driver=False)

    options = dict(shots=a.shots, max_feedback=a.max_feedback, grammar=a.grammar, timeout=a.timeout,
                   interpreter=a.interpreter)
    counts: dict[str, dict] = {}
    failures: dict[str, int] = {}
    with parallel.WorkerPool(cafe, backend=a.backend, workers=a.workers) as pool:
        for r in pool.interpret_instructions(items, urls=live, progress=True, **options):
            lv, ref = refs[r.index]
            c = counts.setdefault(lv, {"n": 0, **{f"ga{k}": 0 for k in ROUNDS}, **{f"ia{k}": 0 for k in ROUNDS}})
            c["n"] += 1
            if not r.ok:
                failures[r.error.type] = failures.get(r.error.type, 0) + 1
                if r.error.type != "NoValidGoal":
                    print(f"instruction {r.index}: {r.error}", file=sys.stderr)
                continue
            for k in ROUNDS:
                if r.value.rounds <= k:
                    c[f"ga{k}"] += 1
                    c[f"ia{k}"] += ref <= literals(r.value.dnf)
    head = "| difficulty | n | " + " | ".join(f"GA-{k}F" for k in ROUNDS) + " | " + " | ".join(f"IA-{k}F" for k in ROUNDS) + " |"
    lines = [
        f"LLM-OBTEA instructions ({a.shots}-shot) over {a.backend}, endpoints {', '.join(live)}; in %.",
        "", head, "|---|---:|" + "---:|" * (2 * len(ROUNDS)),
    ]
    for lv, c in counts.items():
        cells = [100 * c[f"{m}{k}"] / c["n"] for m in ("ga", "ia") for k in ROUNDS]
        lines.append(f"| {lv} | {c['n']} | " + " | ".join(f"{x:.1f}" for x in cells) + " |")
    lines.append("")
    lines.append("failed instructions: " + (", ".join(f"{n} {t}" for t, n in sorted(failures.items())) or "none"))
    text = "\n".join(lines)
    report(text, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
