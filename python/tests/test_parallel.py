"""obtea_rs.parallel without Ray: the serial and process-pool backends give the in-process
costs in submission order, report failing items without stopping, and lose or duplicate no
item when a worker process is killed mid-run."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

import obtea_rs
from obtea_rs import parallel
from conftest import datasets_dir
from parallel_tasks import DieAlwaysAndOnItsSecondRun, DieOn, Echo, kill_first_worker

HERE = Path(__file__).resolve().parent


def goals(rw, n=40):
    return [g.goal for _, g in rw[:n]]


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_plan_goals_matches_the_in_process_loop(cafe, rw, backend):
    texts = goals(rw)
    want = [obtea_rs.plan(cafe, g).cost for g in texts]
    got = list(parallel.plan_goals(cafe, texts, backend=backend, workers=2, chunk_size=7))
    assert [r.index for r in got] == list(range(len(texts)))
    assert [r.item for r in got] == [("cafe", g) for g in texts]
    assert all(r.ok for r in got)
    assert [r.value.cost for r in got] == want
    assert {r.value.scenario for r in got} == {"cafe"}
    if backend == "process":
        assert {r.pid for r in got} - {os.getpid()} and all(r.worker.startswith("process-") for r in got)


def test_failing_items_are_records_not_fatal(cafe, rw):
    texts = goals(rw, 10)
    texts[3] = "On(Coffee,"  # syntax error
    texts[6] = "On(Cofee,Table1)"  # unknown object
    got = list(parallel.plan_goals(cafe, texts, backend="process", workers=2, chunk_size=3))
    assert [r.ok for r in got] == [i not in (3, 6) for i in range(10)]
    assert got[3].error.type == "GoalSyntaxError" and isinstance(got[3].error.exception, obtea_rs.GoalSyntaxError)
    assert got[6].error.type == "GoalSemanticError" and got[6].error.exception.issues[0].kind == "unknown_object"
    assert "Traceback" in got[3].error.traceback


def test_several_scenarios_full_results_and_trees(repo, cafe, rw):
    vh = obtea_rs.Scenario.from_file(repo / "scenarios" / "virtualhome.toml")
    items = [("RW", g) for g in goals(rw, 5)] + [("VH", vh.atoms[0]), ("RW", "On(Coffee,Table1)")]
    with parallel.WorkerPool({"RW": cafe, "VH": vh}, backend="process", workers=2) as pool:
        full = list(pool.plan_goals(items, full=True))
        trees = list(pool.plan_goals(["On(Coffee,Table1)"], scenario="RW", keep_trees=True))
    for (key, g), r in zip(items, full):
        sc = {"RW": cafe, "VH": vh}[key]
        if r.ok:
            local = obtea_rs.plan(sc, g)
            assert isinstance(r.value, obtea_rs.PlanResult)
            assert r.value.tree.to_text() == local.tree.to_text() and r.value.cost == local.cost
        else:
            with pytest.raises(obtea_rs.ObteaError):
                obtea_rs.plan(sc, g)
    tree = obtea_rs.BehaviorTree.from_json_document(cafe, trees[0].value.tree)
    assert tree.simulate().cost == trees[0].value.cost


def _same_result(a: obtea_rs.PlanResult, b: obtea_rs.PlanResult):
    assert (a.cost, a.costs, a.planner, a.compaction_depth, a.expanded, a.explored) == (
        b.cost, b.costs, b.planner, b.compaction_depth, b.expanded, b.explored
    )
    assert {k: v for k, v in a.stats.items() if k != "time"} == {k: v for k, v in b.stats.items() if k != "time"}
    assert [(s.index, s.literals, s.status, s.cost, s.path) for s in a.subgoals] == [
        (s.index, s.literals, s.status, s.cost, s.path) for s in b.subgoals
    ]
    assert a.tree == b.tree and a.tree.to_text() == b.tree.to_text()
    assert (a.goal.text, a.goal.dnf(), str(a.goal)) == (b.goal.text, b.goal.dnf(), str(b.goal))


def test_full_results_are_made_in_their_wire_form_and_equal_plans(repo, cafe, rw):
    """PlanTask(full=True) plans through `_plan_for_transfer`: the tree and goal are encoded at
    once and decoded on first access; everything seen from Python equals `plan`'s result, also
    after a pickle round trip, for a large VirtualHome tree and on PDDL input (default planner)."""
    from obtea_rs._obtea_rs import _plan_for_transfer

    vh = obtea_rs.Scenario.from_file(repo / "scenarios" / "virtualhome.toml")
    vh_goals = [g.goal for g in obtea_rs.parse_btpg_goals((datasets_dir() / "btpg" / "VH_multi_100_processed_data.txt").read_text())[:5]]
    d = repo / "tests" / "pddl"
    travel, travel_goal = obtea_rs.Scenario.from_pddl(d / "travel-domain.pddl", d / "travel-p1.pddl")
    cases = [(cafe, g) for g in goals(rw, 10)] + [(vh, g) for g in vh_goals] + [(travel, travel_goal), (travel, None)]
    for sc, g in cases:
        want = obtea_rs.plan(sc, g)
        got = _plan_for_transfer(sc, g)
        assert got.tree is got.tree and got.goal is got.goal
        _same_result(got, want)
        _same_result(pickle.loads(pickle.dumps(_plan_for_transfer(sc, g))), want)
    assert _plan_for_transfer(travel).planner == "obtea-forward"
    with pytest.raises(obtea_rs.GoalSyntaxError):
        _plan_for_transfer(cafe, "On(Coffee,")
    with pytest.raises(obtea_rs.LimitReached):
        _plan_for_transfer(cafe, goals(rw, 1)[0], max_expanded=0)
    serial = [r.value for r in parallel.plan_goals(cafe, goals(rw, 10), backend="serial", full=True)]
    for r, g in zip(serial, goals(rw, 10)):
        _same_result(r, obtea_rs.plan(cafe, g))


def test_unordered_results_cover_every_item_once():
    got = list(parallel.map_items(Echo(0.005), {}, list(range(30)), backend="process", workers=2, chunk_size=2, ordered=False))
    assert sorted(r.index for r in got) == list(range(30))
    assert all(r.value[0] == 2 * r.item for r in got)


def test_a_worker_killed_mid_run_loses_and_duplicates_nothing():
    items = list(range(40))
    seen, killed = kill_first_worker(parallel.map_items(Echo(0.03), {}, items, backend="process", workers=2, chunk_size=2))
    assert [r.index for r in seen] == items
    assert all(r.ok and r.value[0] == 2 * r.item for r in seen), [r.error for r in seen if not r.ok]
    assert any(r.attempts > 1 for r in seen), "the kill should have hit items in flight"
    assert killed not in {r.value[1] for r in seen if r.attempts > 1}


def test_an_item_that_kills_its_worker_once_is_retried(tmp_path):
    marker = tmp_path / "died"
    got = list(parallel.map_items(DieOn(5, str(marker)), {}, list(range(12)), backend="process", workers=2, chunk_size=4))
    assert marker.exists()
    assert [r.index for r in got] == list(range(12))
    assert all(r.ok and r.value == 2 * r.item for r in got)
    assert got[5].attempts > 1


def test_an_item_that_always_kills_its_worker_is_given_up():
    got = list(parallel.map_items(DieOn(2), {}, list(range(6)), backend="process", workers=2, chunk_size=3, max_attempts=2))
    assert [r.index for r in got] == list(range(6))
    assert [r.ok for r in got] == [True, True, False, True, True, True]
    assert got[2].error.type == "WorkerLost"


def test_a_neighbour_of_the_item_that_kills_its_worker_is_not_charged_for_it(tmp_path):
    # Item 1 kills the worker running the chunk [0, 1, 2]; then each runs alone, and item 0
    # dies once there too. It used to be charged for the chunk's death as well and given up at
    # max_attempts=2 although it had died alone only once.
    task = DieAlwaysAndOnItsSecondRun(always=1, second=0, counter=str(tmp_path / "runs"))
    got = list(parallel.map_items(task, {}, [0, 1, 2], backend="process", workers=2, chunk_size=3, max_attempts=2))
    assert [r.ok for r in got] == [True, False, True], got
    assert got[0].value == 0 and got[0].attempts == 3
    assert got[1].error.type == "WorkerLost" and "2 times" in got[1].error.message


SCRIPT = """
import obtea_rs
from obtea_rs import parallel
cafe = obtea_rs.Scenario.from_file({cafe!r})
{guard}with parallel.WorkerPool({{"RW": cafe}}, backend="process", workers=2) as pool:
{indent}    for r in pool.plan_goals([("RW", "On(Coffee,Table1)"), ("RW", "Active(AC)")]):
{indent}        print(r.index, r.value.cost if r.ok else r.error)
"""


def run_pool_script(tmp_path, guarded: bool):
    cafe = str(HERE.parents[1] / "scenarios" / "cafe.toml")
    guard, indent = ('if __name__ == "__main__":\n    ', "    ") if guarded else ("", "")
    script = tmp_path / "pool_script.py"
    script.write_text(SCRIPT.format(cafe=cafe, guard=guard, indent=indent))
    return subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120), script


def test_a_script_without_the_main_guard_gets_a_clear_error_not_worker_lost(tmp_path):
    # The README's snippet pasted into a script without `if __name__ == "__main__":`: every
    # spawned worker re-imports the script and dies; it used to return WorkerLost per item, exit 0.
    p, script = run_pool_script(tmp_path, guarded=False)
    assert p.returncode != 0
    assert "WorkerLost" not in p.stdout
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("obtea_rs._workers.WorkerStartError: "), p.stderr[-2000:]
    assert 'if __name__ == "__main__":' in last and str(script) in last
    # Each worker says it too, on its own stderr (shared with the parent's here).
    assert "was created while a worker process imports the main module" in p.stderr


def test_the_same_script_with_the_guard_plans(tmp_path, cafe):
    p, _ = run_pool_script(tmp_path, guarded=True)
    assert p.returncode == 0, p.stderr[-2000:]
    want = [obtea_rs.plan(cafe, g).cost for g in ("On(Coffee,Table1)", "Active(AC)")]
    assert p.stdout.split() == ["0", str(want[0]), "1", str(want[1])]


def test_records_pickle(cafe, rw):
    got = list(parallel.plan_goals(cafe, goals(rw, 3) + ["On(Coffee,"], backend="serial", keep_trees=True))
    back = pickle.loads(pickle.dumps(got))
    assert [r.value for r in back[:3]] == [r.value for r in got[:3]]
    assert back[3].error.type == "GoalSyntaxError" and back[3].index == 3


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown backend"):
        parallel.WorkerPool({}, backend="dask")
    with pytest.raises(KeyError):
        parallel.WorkerPool({}, backend="serial").plan_goals(["x"], scenario="nope")


def test_default_chunks_shrink_at_the_end_and_cover_every_item():
    from obtea_rs._workers import default_chunk_size, tail_chunk_size

    for n, workers in [(810, 2), (30, 2), (7, 3), (1, 1), (5000, 8)]:
        largest = default_chunk_size(n, workers)
        sizes, left = [], n
        while left > 0:
            sizes.append(min(left, tail_chunk_size(left, workers, largest)))
            left -= sizes[-1]
        assert sum(sizes) == n and max(sizes) <= largest
        assert sizes == sorted(sizes, reverse=True)
        assert sizes[-1] <= max(1, largest // 8) or len(sizes) == 1
    # Unsized inputs get fixed chunks.
    assert default_chunk_size(None, 2) == 16


def test_default_chunks_give_every_item_once_on_a_pool(cafe, rw):
    texts = goals(rw, 40)
    with parallel.WorkerPool(cafe, backend="process", workers=2) as pool:
        got = list(pool.plan_goals(texts))
    assert [r.index for r in got] == list(range(40)) and all(r.ok for r in got)
    assert [r.value.cost for r in got] == [obtea_rs.plan(cafe, t).cost for t in texts]


def test_progress_true_without_tqdm_warns(monkeypatch):
    import warnings

    from obtea_rs import _workers

    monkeypatch.setitem(sys.modules, "tqdm", None)  # `import tqdm` now fails
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert _workers.progress_bar(True, 3, "items") is None
    assert any("needs tqdm" in str(w.message) for w in caught)
