#!/usr/bin/env python3
"""Decoding speed of the local LLM server with and without a GBNF grammar, on the exact
requests `obtea eval-llm --out FILE` sent (the first round of each run in FILE).

    python scripts/llm-grammar-speed.py --url http://127.0.0.1:8765/v1 --runs runs.jsonl \
        --grammar none --grammar cafe.gbnf [--max-tokens 48] [--limit 2]

`--grammar none` sends no grammar; a file is sent in the request's `grammar` field (what
`eval-llm --grammar` does; `cargo run --release -p obtea-llm --example gbnf -- SCENARIO` prints
the scenario's grammar). The answer is streamed: "first token s" is the time to the first
token (prompt evaluation included), "tokens/s" the rate of the tokens after it (decoding and
grammar-constrained sampling). Prints one Markdown row per request and grammar."""

from __future__ import annotations

import argparse
import json
import time
import urllib.request


def stream(url: str, body: dict, timeout: float) -> tuple[float, float, int, str]:
    """(seconds to the first token, seconds from it to the last, tokens, text)."""
    req = urllib.request.Request(url + "/chat/completions", json.dumps({**body, "stream": True}).encode(),
                                 {"Content-Type": "application/json"})
    start = time.monotonic()
    first = last = None
    tokens, text = 0, []
    with urllib.request.urlopen(req, timeout=timeout) as r:
        for raw in r:
            line = raw.decode().strip()
            if not line.startswith("data:") or line == "data: [DONE]":
                continue
            delta = json.loads(line[5:])["choices"][0].get("delta", {}).get("content")
            if not delta:
                continue
            now = time.monotonic()
            first = first if first is not None else now
            last = now
            tokens += 1
            text.append(delta)
    if first is None:
        return time.monotonic() - start, 0.0, 0, ""
    return first - start, last - first, tokens, "".join(text)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--url", required=True, help="base URL up to /v1")
    ap.add_argument("--runs", required=True, help="JSON lines written by obtea eval-llm --out")
    ap.add_argument("--grammar", action="append", required=True, help="'none' or a GBNF file; repeatable")
    ap.add_argument("--max-tokens", type=int, default=48)
    ap.add_argument("--limit", type=int, default=2, help="requests (runs) to replay")
    ap.add_argument("--timeout", type=float, default=900)
    a = ap.parse_args()
    runs = [json.loads(line) for line in open(a.runs) if line.strip()][: a.limit]
    print("| request | grammar | first token s | tokens | decode s | tokens/s | answer |")
    print("|---|---|---|---|---|---|---|")
    for run in runs:
        messages = run["transcript"]["messages"][:2]  # system + the first user message
        for g in a.grammar:
            body = {"messages": messages, "max_tokens": a.max_tokens, "temperature": 0, "seed": 0}
            if g != "none":
                body["grammar"] = open(g).read()
            t0, dt, n, text = stream(a.url, body, a.timeout)
            rate = (n - 1) / dt if n > 1 and dt > 0 else float("nan")
            answer = text.strip().replace("|", "\\|").replace("\n", " ")[:60]
            print(f"| {run['difficulty']}:{run['index']} | {g} | {t0:.1f} | {n} | {dt:.1f} | {rate:.2f} | `{answer}` |", flush=True)


if __name__ == "__main__":
    main()
