"""obtea_rs.ray on a local Ray runtime (`ray.init(num_cpus=2)`): both examples run on small
inputs, results match the in-process ones, and killing an actor mid-run loses and duplicates
no item. Skipped when Ray is not installed; the LLM example against the real server runs when
OBTEA_LLM_URL is set (and must, with OBTEA_REQUIRE_LLM=1)."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import urllib.request
from http.server import HTTPServer
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

import obtea_rs  # noqa: E402
from obtea_rs import ray as obtea_ray  # noqa: E402
from parallel_tasks import Closure, DieOn, Echo, kill_first_worker  # noqa: E402

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent / "examples"


@pytest.fixture(scope="module")
def local_ray():
    started = not ray.is_initialized()
    if started:
        # The actors import the test tasks from this directory.
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, runtime_env={"env_vars": {"PYTHONPATH": str(HERE)}})
    yield
    if started:
        ray.shutdown()


def example(script: str, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        capture_output=True, text=True, timeout=600, env={**os.environ, **(env or {})}, check=False,
    )


def test_plan_goals_on_ray_matches_in_process(local_ray, cafe, rw):
    texts = [g.goal for _, g in rw[:30]]
    got = list(obtea_ray.plan_goals(cafe, texts, chunk_size=4, progress=False))
    assert [r.index for r in got] == list(range(30))
    assert [r.value.cost for r in got] == [obtea_rs.plan(cafe, g).cost for g in texts]
    assert {r.worker for r in got} <= {"ray-0", "ray-1"} and all(r.pid != os.getpid() for r in got)


def test_a_killed_actor_loses_and_duplicates_nothing(local_ray):
    items = list(range(40))
    with obtea_ray.worker_pool({}, workers=2) as pool:
        seen, killed = kill_first_worker(pool.map(Echo(0.03), items, chunk_size=2))
    assert [r.index for r in seen] == items
    assert all(r.ok and r.value[0] == 2 * r.item for r in seen), [r.error for r in seen if not r.ok]
    assert any(r.attempts > 1 for r in seen)


def test_an_item_that_kills_its_actor_is_retried_then_given_up(local_ray, tmp_path):
    marker = tmp_path / "died"
    once = list(obtea_ray.map_items(DieOn(3, str(marker)), {}, list(range(8)), workers=2, chunk_size=2))
    assert [r.index for r in once] == list(range(8)) and all(r.ok for r in once) and once[3].attempts > 1
    always = list(obtea_ray.map_items(DieOn(1), {}, list(range(5)), workers=2, chunk_size=5, max_attempts=2))
    assert [r.index for r in always] == list(range(5))
    assert [r.ok for r in always] == [True, False, True, True, True] and always[1].error.type == "WorkerLost"


OOM_RUN = """
import json, sys
import ray
from obtea_rs import ray as obtea_ray
from parallel_tasks import HogOn, memory_in_use

here, marker = sys.argv[1], sys.argv[2]
hog = 2 << 30
used, total = memory_in_use()
# Ray's memory monitor kills a worker once the machine's memory in use passes the threshold:
# set it above what is in use now plus Ray's own processes (~0.6 GiB), below that plus half of
# what the item allocates, so the item (and only it) runs its actor out of memory.
threshold = (used + 0.6 * (1 << 30) + hog / 2) / total
ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
         runtime_env={"env_vars": {"PYTHONPATH": here}},
         _system_config={"memory_usage_threshold": threshold, "memory_monitor_refresh_ms": 100})
once = list(obtea_ray.map_items(HogOn(2, hog, marker), {}, list(range(6)), workers=2, chunk_size=2))
always = list(obtea_ray.map_items(HogOn(1, hog), {}, list(range(4)), workers=2, chunk_size=4, max_attempts=2))
print(json.dumps([[(r.index, r.ok, r.value, r.attempts, str(r.error or "")) for r in rs] for rs in (once, always)]))
"""


def test_an_actor_ray_kills_for_memory_is_replaced_and_its_chunk_resubmitted(tmp_path):
    # Real Ray, its memory monitor armed low in a runtime of its own (a subprocess): the item
    # that allocates 2 GiB gets its actor killed, and `ray.get` raises OutOfMemoryError. That
    # used to end the whole run; now it is a lost worker: retried, and given up when it
    # happens on every attempt.
    # The threshold is set from the memory in use when the runtime starts; when that falls by
    # a GiB before the item allocates (processes of earlier tests exiting), the monitor never
    # fires and the item returns "not killed". That run says nothing about resubmission, so it
    # is run again, at most three times in all; any other outcome is judged as it is.
    import json

    for attempt in range(3):
        p = subprocess.run(
            [sys.executable, "-c", OOM_RUN, str(HERE), str(tmp_path / f"hogged-{attempt}")],
            capture_output=True, text=True, timeout=300, env={**os.environ, "PYTHONPATH": str(HERE)}, check=False,
        )
        assert p.returncode == 0, p.stderr[-3000:]
        once, always = json.loads(p.stdout.strip().splitlines()[-1])
        if all(r[2] != "not killed" for r in once + always):
            break
    assert [r[0] for r in once] == list(range(6))
    assert all(ok and value == 2 * index for index, ok, value, _, _ in once), once
    assert once[2][3] > 1, "the item that ran out of memory was not resubmitted"
    assert [r[0] for r in always] == list(range(4))
    assert not always[1][1], always
    # The other items of item 1's chunk died with it once, but not alone: they are not charged
    # for that death, so they come back with their values (they used to be given up beside it).
    for index, ok, value, _, _ in always[:1] + always[2:]:
        assert ok and value == 2 * index, always
    assert always[1][4].startswith("WorkerLost: ") and "OutOfMemoryError" in always[1][4], always[1]


def test_a_value_plain_pickle_refuses_comes_back_through_cloudpickle(local_ray):
    got = list(obtea_ray.map_items(Closure(), {}, [1, 2, 3], workers=2, chunk_size=1))
    assert [r.value(10) for r in got] == [11, 12, 13]


def test_ray_plan_goals_example_small(tmp_path):
    out = tmp_path / "table.md"
    r = example("ray_plan_goals.py", "--backend", "ray", "--workers", "2", "--limit", "5", "--compare", "--rounds", "1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert "45 BTPG goals, backend ray (2 workers)" in text
    assert "| VH_multi | 5 | 5 | 0 |" in text and "costs: identical on all 45 goals" in text


def test_ray_plan_goals_example_help():
    r = example("ray_plan_goals.py", "--help")
    assert r.returncode == 0 and "--backend" in r.stdout


def test_ray_eval_llm_example_against_a_fake_endpoint(tmp_path):
    from test_scripts import _FakeLLM

    server = HTTPServer(("127.0.0.1", 0), _FakeLLM)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/v1"
        out = tmp_path / "llm.md"
        r = example("ray_eval_llm.py", "--llm-url", url, "--levels", "easy", "--limit", "2", "--shots", "0", "--workers", "2", "--out", str(out))
    finally:
        server.shutdown()
    assert r.returncode == 0, r.stderr
    # The fake answers wrong first and right after one round of feedback (see test_scripts.py).
    assert "| easy | 2 | 0.0 | 100.0 | 100.0 |" in out.read_text()


def _llm_url() -> str | None:
    url = os.environ.get("OBTEA_LLM_URL", "").strip()
    if not url:
        return None
    try:
        with urllib.request.urlopen(url.rstrip("/") + "/models", timeout=5):
            return url
    except OSError:
        return None


def test_ray_eval_llm_example_against_the_local_server(tmp_path):
    url = _llm_url()
    if url is None:
        if os.environ.get("OBTEA_REQUIRE_LLM") == "1":
            pytest.fail(f"OBTEA_REQUIRE_LLM=1 but no LLM server answers at {os.environ.get('OBTEA_LLM_URL')!r}")
        pytest.skip("no LLM server (set OBTEA_LLM_URL, e.g. to http://127.0.0.1:8765/v1)")
    out = tmp_path / "llm.md"
    r = example("ray_eval_llm.py", "--llm-url", url, "--levels", "easy", "--limit", "1", "--shots", "0",
                "--max-feedback", "0", "--workers", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert "| easy | 1 |" in text and "failed instructions:" in text


def test_without_an_endpoint_the_llm_example_skips_or_fails_when_required():
    env = {"OBTEA_LLM_URL": "", "OBTEA_REQUIRE_LLM": "0"}
    assert "skipped" in example("ray_eval_llm.py", env=env).stdout
    r = example("ray_eval_llm.py", env={**env, "OBTEA_REQUIRE_LLM": "1"})
    assert r.returncode == 1 and "OBTEA_REQUIRE_LLM" in r.stdout
