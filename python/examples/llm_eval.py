#!/usr/bin/env python3
"""The LLM stage's GA/IA table (LLM-OBTEA easy / medium / hard) through the Python API.

Each instruction goes through `obtea_rs.interpret` (obtea-llm's reflective feedback loop: every
answer is checked against the café scenario and, while it fails, the checker's errors are sent
back, up to 5 rounds). GA-kF: share of instructions whose answer passed within k feedback rounds;
IA-kF (as the source computes it): passed within k rounds and the reference DNF's literals are a
subset of the answer's.

Runs only when an OpenAI-compatible endpoint is configured (`OBTEA_LLM_URL`, e.g. from
`scripts/llm-server.sh url`; optional `OBTEA_LLM_MODEL`, and the key in `OBTEA_API_KEY` or
`OPENAI_API_KEY`, read by obtea-llm); otherwise it says so and exits 0.

    OBTEA_LLM_URL=http://127.0.0.1:8765/v1 python python/examples/llm_eval.py --shots 0,5 --out-dir target/plots
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from _common import REPO, datasets_dir, progress, pyplot

import obtea_rs

ROUNDS = (0, 1, 5)


def literals(goal: obtea_rs.Goal) -> set[str]:
    return {l for term in goal.dnf() for l in term}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shots", default="0,5", help="few-shot counts (default 0,5)")
    ap.add_argument("--levels", default="easy,medium,hard")
    ap.add_argument("--limit", type=int, default=0, help="first N instructions per level (0: all)")
    ap.add_argument("--timeout", type=float, default=120.0, help="seconds per request")
    ap.add_argument("--grammar", action="store_true", help="grammar-constrained decoding (llama.cpp servers)")
    ap.add_argument("--interpreter", choices=["llm", "hybrid", "parser"], default="llm",
        help="who answers: the LLM alone (default: the paper's table), hybrid or the parser")
    ap.add_argument("--out-dir", type=Path, default=REPO / "target" / "plots")
    a = ap.parse_args()

    url = os.environ.get("OBTEA_LLM_URL", "").strip()
    if not url:
        print("llm_eval: no endpoint configured (set OBTEA_LLM_URL, e.g. `scripts/llm-server.sh url`); skipped.")
        return 0
    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    levels = a.levels.split(",")
    shots_list = [int(s) for s in a.shots.split(",")]
    data = {}
    for lv in levels:
        pairs = obtea_rs.parse_instruction_pairs((datasets_dir() / "llm-obtea" / f"{lv}.txt").read_text())
        data[lv] = pairs[: a.limit] if a.limit else pairs

    table = []
    model = os.environ.get("OBTEA_LLM_MODEL") or "(server default)"
    total = sum(len(v) for v in data.values()) * len(shots_list)
    with progress(total=total, desc="instructions", unit="instr") as bar:
        for lv in levels:
            for shots in shots_list:
                ga = {k: 0 for k in ROUNDS}
                ia = {k: 0 for k in ROUNDS}
                for instruction, reference in data[lv]:
                    ref = literals(obtea_rs.parse_goal(reference, cafe))
                    try:
                        it = obtea_rs.interpret(
                            cafe, instruction, url=url, shots=shots, max_feedback=max(ROUNDS),
                            grammar=a.grammar, timeout=a.timeout, interpreter=a.interpreter,
                        )
                    except obtea_rs.NoValidGoal:
                        bar.update()
                        continue
                    except obtea_rs.LlmError as e:
                        print(f"llm_eval: {e}", file=sys.stderr)
                        return 1
                    model = it.backend
                    for k in ROUNDS:
                        if it.rounds <= k:
                            ga[k] += 1
                            ia[k] += ref <= literals(it.goal)
                    bar.update()
                n = len(data[lv])
                table.append((lv, shots, [100 * ga[k] / n for k in ROUNDS], [100 * ia[k] / n for k in ROUNDS]))

    a.out_dir.mkdir(parents=True, exist_ok=True)
    head = "| difficulty | shots | " + " | ".join(f"GA-{k}F" for k in ROUNDS) + " | " + " | ".join(f"IA-{k}F" for k in ROUNDS) + " |"
    lines = [f"LLM-OBTEA instructions, {model}; in %.", "", head, "|---|---:|" + "---:|" * (2 * len(ROUNDS))]
    for lv, shots, g, i in table:
        lines.append(f"| {lv} | {shots} | " + " | ".join(f"{x:.1f}" for x in g + i) + " |")
    md = "\n".join(lines)
    (a.out_dir / "llm_eval.md").write_text(md + "\n")
    print(md)

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for lv, shots, g, _ in table:
        ax.plot(ROUNDS, g, marker="o", label=f"{lv}, {shots}-shot")
    ax.set_xlabel("feedback rounds")
    ax.set_ylabel("GA (%)")
    ax.set_ylim(0, 100)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(a.out_dir / "llm_eval.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
