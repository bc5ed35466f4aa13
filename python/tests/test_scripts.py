"""The evaluation scripts run on small settings and write their outputs (the full-size runs are
in python/run_tests.sh and the README)."""

import json
import os
import subprocess
import sys
import threading
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(script: str, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **(env or {})},
        check=True,
    )


def test_reproduce_table_small(tmp_path):
    pytest.importorskip("matplotlib")
    r = run("reproduce_table.py", "--problems", "3", "--settings", "1,4", "--out-dir", str(tmp_path))
    md = (tmp_path / "random_table.md").read_text()
    assert "| (100,10,10,0) |" in md and "| (100,10,10,5) |" in md
    assert (tmp_path / "random_table.png").stat().st_size > 1000
    assert "cost OBTEA" in r.stdout


def test_compaction_ablation_small(tmp_path):
    pytest.importorskip("matplotlib")
    run("compaction_ablation.py", "--goals", "10", "--depths", "0,1,4", "--out-dir", str(tmp_path))
    md = (tmp_path / "compaction_ablation.md").read_text()
    assert md.count("\n| ") == 4  # header + 3 depths
    assert (tmp_path / "compaction_ablation.png").stat().st_size > 1000


def test_bench_plan_runs(tmp_path):
    out = tmp_path / "bench.md"
    run("bench_plan.py", "--rounds", "1", "--warmup", "0", "--out", str(out))
    text = out.read_text()
    assert "210 × 1 rounds" in text and "binding overhead" in text


def test_llm_eval_skips_without_an_endpoint(tmp_path):
    env = {"OBTEA_LLM_URL": ""}
    r = run("llm_eval.py", "--out-dir", str(tmp_path), env=env)
    assert "skipped" in r.stdout


class _FakeLLM(BaseHTTPRequestHandler):
    """Answers a bad formula first, then the right one once it gets feedback (the conversation
    then holds its first answer); lists one model for `GET /models`."""

    def do_GET(self):  # noqa: N802 - http.server API
        self.reply({"data": [{"id": "fake"}]})

    def do_POST(self):  # noqa: N802 - http.server API
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        fed_back = any(m["role"] == "assistant" for m in body["messages"])
        # An answer about an object the instruction mentions (the interpreter sends one that
        # names none of them back as feedback), misspelt until the first feedback.
        about_cup = "vacuum cup" in body["messages"][-1 if not fed_back else 1]["content"].lower()
        answer = ("On_VacuumCup_WaterStation" if about_cup else "On_Coffee_Table1") if fed_back else "On_Cofee_Table1"
        self.reply({"choices": [{"message": {"role": "assistant", "content": answer}}]})

    def reply(self, body):
        data = json.dumps(body).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, *args):
        pass


def test_llm_eval_feedback_loop_against_a_fake_endpoint(tmp_path):
    pytest.importorskip("matplotlib")
    server = HTTPServer(("127.0.0.1", 0), _FakeLLM)
    t = threading.Thread(target=server.serve_forever, daemon=True)
    t.start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/v1"
        run("llm_eval.py", "--levels", "easy", "--shots", "0", "--limit", "2", "--out-dir", str(tmp_path), env={"OBTEA_LLM_URL": url})
    finally:
        server.shutdown()
    md = (tmp_path / "llm_eval.md").read_text()
    # Fails the check at first, passes after one round of feedback: GA-0F 0 %, GA-1F = GA-5F = 100 %.
    assert "| easy | 0 | 0.0 | 100.0 | 100.0 |" in md
    assert (tmp_path / "llm_eval.png").exists()
