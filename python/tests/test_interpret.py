"""`obtea_rs.interpret` against a scripted OpenAI-compatible server run in this process (which
also shows that the GIL is released during HTTP: the server is a Python thread), plus the error
mapping; and, when the test harness provides one (`OBTEA_LLM_URL`), a real llama.cpp server."""

import json
import os
import socket
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

import obtea_rs

SECRET = "sk-test-Secret-4f9a2c"


class FakeServer:
    """Answers chat completions with `answers` in turn (the last one repeats); `status` other
    than 200 makes every request fail with it."""

    def __init__(self, answers, status=200):
        self.answers = list(answers)
        self.status = status
        self.requests: list[dict] = []
        self.auth: list[str | None] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a):
                pass

            def reply(self, status, body):
                data = json.dumps(body).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def do_GET(self):
                self.reply(200, {"object": "list", "data": [{"id": "fake-model"}]})

            def do_POST(self):
                n = int(self.headers.get("Content-Length", 0))
                req = json.loads(self.rfile.read(n))
                auth = self.headers.get("Authorization")
                outer.requests.append(req)
                outer.auth.append(auth)
                if outer.status != 200:
                    self.reply(outer.status, {"error": {"message": f"no: {auth}"}})
                    return
                i = min(len(outer.requests), len(outer.answers)) - 1
                content = outer.answers[i].replace("{auth}", auth or "")
                self.reply(
                    200,
                    {
                        "model": "fake-model",
                        "choices": [{"index": 0, "message": {"role": "assistant", "content": content}, "finish_reason": "stop"}],
                    },
                )

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def secret_env(monkeypatch):
    monkeypatch.setenv("OBTEA_API_KEY", SECRET)
    monkeypatch.delenv("OBTEA_LLM_MODEL", raising=False)


def test_invalid_then_valid_answer_takes_one_feedback_round(cafe, secret_env):
    # The first answer is wrong (an unknown object) and even echoes the Authorization header.
    answers = ["On(Coffee,Table9) {auth}", "Goal: On(Coffee,Table1) & ~Active(AC)"]
    with FakeServer(answers) as srv:
        it = obtea_rs.interpret(
            cafe, "Bring a coffee to table 1 and turn off the AC", url=srv.url, seed=7, interpreter="llm", grammar=False
        )
    assert isinstance(it, obtea_rs.Interpretation)
    assert it.rounds == 1
    assert isinstance(it.goal, obtea_rs.Goal) and it.goal.scenario is not None
    assert it.goal.dnf() == cafe.parse_goal("On(Coffee,Table1) & ~Active(AC)").dnf()
    assert it.answer == "On(Coffee,Table1) & ~Active(AC)"
    assert it.instruction.startswith("Bring a coffee") and srv.url in it.backend and not it.grammar
    assert obtea_rs.plan(cafe, it.goal).tree.simulate().succeeded

    t = it.transcript
    assert [r["valid"] for r in t] == [False, True] and [r["round"] for r in t] == [0, 1]
    assert t[0]["errors"] and "Table9" in t[0]["feedback"]
    assert [m["role"] for m in it.messages] == ["system", "user", "assistant", "user", "assistant"]

    # The key went to the server as a bearer token, and nowhere else.
    assert srv.auth == [f"Bearer {SECRET}"] * 2
    everything = json.dumps(t) + json.dumps(it.messages) + repr(it) + it.backend + str(it.goal)
    assert SECRET not in everything
    assert "[redacted]" in t[0]["raw_answer"]
    # The second request carried the feedback conversation; options were sent.
    assert srv.requests[1]["messages"][-1]["role"] == "user"
    assert srv.requests[0]["seed"] == 7 and srv.requests[0]["temperature"] == 0.0
    assert "grammar" not in srv.requests[0]


def test_grammar_is_sent(cafe):
    with FakeServer(["On(Coffee,Table1)"]) as srv:
        it = obtea_rs.interpret(cafe, "coffee to table 1", interpreter="llm", url=srv.url, model="m", grammar=True)
    assert it.rounds == 0 and it.grammar
    req = srv.requests[0]
    assert "root" in req["grammar"] and req["model"] == "m" and req["max_tokens"] >= 128


def test_no_valid_goal(cafe, secret_env):
    with FakeServer(["On(Coffee,Table9)", "Fly(Coffee) {auth}"]) as srv:
        with pytest.raises(obtea_rs.NoValidGoal) as e:
            obtea_rs.interpret(cafe, "coffee", interpreter="llm", url=srv.url, max_feedback=2)
    err = e.value
    assert isinstance(err, obtea_rs.ObteaError) and not isinstance(err, obtea_rs.LlmError)
    assert err.rounds == 2 and len(err.transcript) == 3 and len(srv.requests) == 3
    assert not any(r["valid"] for r in err.transcript)
    assert "Fly" in err.last_answer and err.last_error
    assert SECRET not in json.dumps(err.transcript) + str(err) + err.last_answer


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_refused_connection_raises_llm_error_quickly(cafe, secret_env):
    url = f"http://127.0.0.1:{free_port()}/v1"
    t0 = time.monotonic()
    with pytest.raises(obtea_rs.LlmError) as e:
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url=url, model="m", retries=0, timeout=5)
    assert time.monotonic() - t0 < 5
    err = e.value
    assert err.kind == "transport" and err.url.startswith(url) and err.attempts == 1
    assert err.transcript == [] and SECRET not in str(err)
    # Without a model name the client asks the server (GET /models) first: same error.
    with pytest.raises(obtea_rs.LlmError):
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url=url, retries=0, timeout=5)


def test_rejected_request(cafe, secret_env):
    with FakeServer([""], status=401) as srv:
        with pytest.raises(obtea_rs.LlmError) as e:
            obtea_rs.interpret(cafe, "coffee", interpreter="llm", url=srv.url, retries=2)
    assert e.value.kind == "rejected" and e.value.status == 401
    assert len(srv.requests) == 1  # a 4xx is not retried
    assert SECRET not in str(e.value)


def test_bad_arguments(cafe):
    with pytest.raises(ValueError, match="http"):
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url="ftp://example.org/v1")
    with pytest.raises(ValueError, match="timeout"):
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url="http://127.0.0.1:1/v1", timeout=0)
    with pytest.raises(ValueError, match="timeout"):
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url="http://127.0.0.1:1/v1", timeout=1e300)
    with pytest.raises(ValueError, match="temperature"):
        obtea_rs.interpret(cafe, "coffee", interpreter="llm", url="http://127.0.0.1:1/v1", temperature=-1)


def test_real_server_with_grammar(cafe):
    url = os.environ.get("OBTEA_LLM_URL", "").strip()
    if not url:
        if os.environ.get("OBTEA_REQUIRE_LLM", "").strip() == "1":
            pytest.fail("OBTEA_REQUIRE_LLM=1 but OBTEA_LLM_URL is unset (start scripts/llm-server.sh)")
        pytest.skip("OBTEA_LLM_URL is unset: no real LLM server")
    it = obtea_rs.interpret(
        cafe, "Please bring a coffee to table 1.", interpreter="llm", grammar=True, max_feedback=2, seed=0, timeout=120, retries=1
    )
    assert isinstance(it.goal, obtea_rs.Goal) and it.goal.scenario is not None
    assert cafe.parse_goal(it.answer).dnf() == it.goal.dnf()
    assert it.grammar and it.transcript[-1]["valid"]
    assert obtea_rs.plan(cafe, it.goal).cost >= 0
