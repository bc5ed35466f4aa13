"""Every class of the stubs that holds data pickles, and behaves the same after unpickling in
another process (same tree text, same simulation, same costs): the samples are pickled here,
unpickled and described by a fresh interpreter (where scenarios are re-grounded from their
documents), and the descriptions compared with those of the originals. A class added to the
stubs without a sample here fails `test_every_stub_class_has_a_sample`."""

from __future__ import annotations

import ast
import json
import pickle
import subprocess
import sys
import threading
from http.server import HTTPServer
from pathlib import Path

import pytest

import obtea_rs
from test_scripts import _FakeLLM as ScriptedLLM

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
STUB = HERE.parent / "obtea_rs" / "_obtea_rs.pyi"


def stub_classes() -> list[str]:
    return [n.name for n in ast.parse(STUB.read_text()).body if isinstance(n, ast.ClassDef)]


# ---------------------------------------------------------------- describing an object


def _plans(sc: obtea_rs.Scenario) -> list:
    """Costs (or the error class) of planning the default goal and the first atoms."""
    goals = ([sc.default_goal] if sc.default_goal else []) + sc.atoms[:8]
    out = []
    for g in goals:
        try:
            r = obtea_rs.plan(sc, g, max_expanded=20_000)
            out.append((g, r.cost, r.costs, r.tree.to_text()))
        except obtea_rs.ObteaError as e:
            out.append((g, type(e).__name__))
    return out


def _holds(goal: obtea_rs.Goal):
    return goal.holds(goal.scenario.initial_state) if goal.scenario else goal.holds([])


# No-argument behaviour compared besides the public properties.
BEHAVIOUR = {
    "Scenario": [_plans],
    "Goal": [lambda g: g.dnf(), lambda g: g.atoms(), str, _holds],
    "BehaviorTree": [
        lambda t: t.to_text(),
        lambda t: t.to_json_document(),
        lambda t: t.to_btcpp(),
        lambda t: t.simulate(),
        lambda t: t.paper_condition_ticks(),
        len,
    ],
    "TreeNode": [str],
    "Diagnostic": [str],
    "GoalIssue": [str],
}


def describe(x, depth: int = 0):
    """Plain data for `x`: its public properties (recursively) and its BEHAVIOUR results."""
    assert depth < 100, "unexpectedly deep object"
    if x is None or isinstance(x, (str, int, float, bool)):
        return x
    if isinstance(x, (list, tuple)):
        return [describe(i, depth + 1) for i in x]
    if isinstance(x, (set, frozenset)):
        return sorted(repr(describe(i, depth + 1)) for i in x)
    if isinstance(x, dict):
        return {str(k): describe(v, depth + 1) for k, v in sorted(x.items())}
    if isinstance(x, obtea_rs.Status):
        return ["Status", str(x)]
    if isinstance(x, BaseException):
        return [type(x).__name__, str(x), describe(vars(x), depth + 1)]
    cls = type(x).__name__
    out = {"class": cls}
    for name in dir(x):
        if name.startswith("_"):
            continue
        v = getattr(x, name)
        if not callable(v):
            out[name] = describe(v, depth + 1)
    for i, f in enumerate(BEHAVIOUR.get(cls, [])):
        out[f"behaviour{i}"] = describe(f(x), depth + 1)
    return out


# ---------------------------------------------------------------- samples of every class


class _FakeLLM(ScriptedLLM):
    """Answers `On_Coffee_Table1` to instructions saying 'coffee', nonsense otherwise."""

    def do_POST(self):  # noqa: N802 - http.server API
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        asked = body["messages"][-1]["content"]
        answer = "On_Coffee_Table1" if "coffee" in asked.lower() else "Nonsense(("
        self.reply({"choices": [{"message": {"role": "assistant", "content": answer}}]})


def _raised(f) -> BaseException:
    try:
        f()
    except obtea_rs.ObteaError as e:
        return e
    raise AssertionError("expected an ObteaError")


def build_samples(llm_url: str) -> dict[str, list]:
    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    vh = obtea_rs.Scenario.from_file(REPO / "scenarios" / "virtualhome.toml")
    inline = obtea_rs.Scenario.from_toml((REPO / "scenarios" / "cafe.toml").read_text(), name="inline.toml")
    pddl = REPO / "tests" / "pddl"
    lights, lights_goal = obtea_rs.Scenario.from_pddl(pddl / "lights-domain.pddl", pddl / "lights-p1.pddl")
    travel, travel_goal = obtea_rs.Scenario.from_pddl_text(
        (pddl / "travel-domain.pddl").read_text(), (pddl / "travel-p1.pddl").read_text()
    )
    built = obtea_rs.Scenario.build(
        "switches",
        types=[("Lamp", ["L1", "L2"]), ("Room", ["R"])],
        predicates=[("On", ["Lamp"]), ("Lit", ["Room"])],
        actions=[
            ("TurnOn(L1)", ["~On(L1)"], ["On(L1)"], [], 2),
            ("TurnOn(L2)", ["~On(L2)"], ["On(L2)"], [], 3),
            ("Light(R)", ["On(L1)", "On(L2)"], ["Lit(R)"], [], 1),
            ("TurnOff(L1)", ["On(L1)"], [], ["On(L1)"], 1),
        ],
        initial=[],
        default_goal="Lit(R)",
    )
    problem = obtea_rs.random_problems(30, 5, 5, 2, depth=5, count=1, seed=7)[0]
    plans = [
        obtea_rs.plan(cafe, "On(Coffee,Table1) & ~Active(AC)"),
        obtea_rs.plan(cafe, "On(Coffee,Table1) | On(Water,Table2)"),
        obtea_rs.plan(vh, vh.default_goal) if vh.default_goal else obtea_rs.plan(vh, vh.atoms[0]),
        obtea_rs.plan(lights, lights_goal),
        obtea_rs.plan(built),
        obtea_rs.plan(problem.scenario, problem.goal, start=problem.start),
    ]
    tree = plans[0].tree
    unreachable = obtea_rs.Scenario.build(
        "stuck", [("T", ["a"])], [("P", ["T"]), ("Q", ["T"])], [("MakeQ(a)", ["P(a)"], ["Q(a)"], [], 1)]
    )
    interpretation = obtea_rs.interpret(cafe, "Bring coffee to table 1", url=llm_url, retries=0)
    errors = [
        _raised(lambda: obtea_rs.Scenario.from_toml("[scenario]\nname = 3\n", name="bad.toml")),
        _raised(lambda: obtea_rs.Scenario.from_file(REPO / "no-such-file.toml")),
        _raised(lambda: obtea_rs.Scenario.from_pddl_text("(define (domain d)", "(define")),
        _raised(lambda: obtea_rs.BehaviorTree.from_json_document(cafe, '{"schema": 1')),
        _raised(lambda: obtea_rs.interpret(cafe, "x", url="http://127.0.0.1:9/v1", retries=0, timeout=2)),
        _raised(lambda: obtea_rs.interpret(cafe, "Sing a song", url=llm_url, retries=0, max_feedback=1)),
        _raised(lambda: obtea_rs.parse_goal("On(Coffee,Table1) & ~On(Coffee,Table1)", cafe)),
        _raised(lambda: obtea_rs.parse_goal("On(Coffee,", cafe)),
        _raised(lambda: obtea_rs.parse_goal("On(Cofee,Table1)", cafe)),
        _raised(lambda: obtea_rs.plan(unreachable, "Q(a)")),
        _raised(lambda: obtea_rs.plan(vh, plans[2].goal, max_expanded=1)),
        obtea_rs.PlanError("planning failed"),
        obtea_rs.ObteaError("base"),
    ]
    diagnostics = errors[0].diagnostics
    issues = errors[8].issues
    by_class: dict[str, list] = {}
    for x in [
        cafe, vh, inline, lights, travel, built, problem.scenario,
        *cafe.predicates[:2], *cafe.actions[:3], *travel.actions[:1], *built.actions,
        lights_goal, travel_goal, problem.goal, obtea_rs.parse_goal("A_b | ~C(d, e)"),
        cafe.parse_goal("On_Coffee_Table1"), interpretation.goal,
        obtea_rs.Status.SUCCESS, obtea_rs.Status.FAILURE, obtea_rs.Status.RUNNING,
        *tree.nodes()[:4], tree.root,
        tree.tick(), tree.tick(["Holding(Coffee)"]),
        *[p.tree.simulate() for p in plans],
        tree.simulate(max_steps=1),
        tree.tick_with(lambda atom: False, lambda action: "running", max_ticks=3),
        *[p.tree for p in plans],
        *[s for p in plans for s in p.subgoals],
        *plans,
        interpretation,
        problem,
        *diagnostics, *issues,
        *errors,
    ]:
        by_class.setdefault(type(x).__name__, []).append(x)
    return by_class


def _benchmark_goals() -> list:
    from conftest import datasets_dir

    path = datasets_dir() / "btpg" / "RW_single_100_processed_data.txt"
    return obtea_rs.parse_btpg_goals(path.read_text())[:3]


@pytest.fixture(scope="module")
def samples():
    server = HTTPServer(("127.0.0.1", 0), _FakeLLM)
    t = threading.Thread(target=server.serve_forever, daemon=True)
    t.start()
    try:
        s = build_samples(f"http://127.0.0.1:{server.server_address[1]}/v1")
    finally:
        server.shutdown()
    s["BenchmarkGoal"] = _benchmark_goals()
    # An exception class without a sample from a real failure still gets a plain instance
    # (exceptions pickle their message and attributes); any other class must have samples.
    for name in stub_classes():
        cls = getattr(obtea_rs, name)
        if not s.get(name) and isinstance(cls, type) and issubclass(cls, BaseException):
            s[name] = [cls(f"a {name}")]
    return s


# ---------------------------------------------------------------- the tests


# Classes that hold live callbacks and run state, not data: they are not sent between processes
# (build one per worker instead).
NOT_DATA = {"Executor"}


def test_every_stub_class_has_a_sample(samples):
    missing = [c for c in stub_classes() if not samples.get(c) and c not in NOT_DATA]
    assert missing == [], f"stub classes without a pickling sample in test_pickle.py: {missing}"


def test_round_trip_in_this_process(samples):
    for cls, objs in samples.items():
        for x in objs:
            y = pickle.loads(pickle.dumps(x))
            assert type(y) is type(x)
            assert describe(y) == describe(x), cls


def test_round_trip_in_a_fresh_interpreter(samples, tmp_path):
    """A fresh process has none of the scenarios: everything is re-grounded from documents."""
    blob = tmp_path / "samples.pickle"
    blob.write_bytes(pickle.dumps(samples))
    out = tmp_path / "described.json"
    subprocess.run([sys.executable, __file__, str(blob), str(out)], check=True, timeout=300, cwd=HERE)
    theirs = json.loads(out.read_text())
    mine = json.loads(json.dumps({c: [describe(x) for x in objs] for c, objs in samples.items()}))
    assert theirs.keys() == mine.keys()
    for cls in mine:
        assert theirs[cls] == mine[cls], cls


def test_one_pickle_stores_a_scenario_document_once(samples):
    plan = samples["PlanResult"][0]
    # A line of cafe.toml's header comment: it travels with the document, and only once.
    marker = "The café robot waiter".encode()
    assert marker in (REPO / "scenarios" / "cafe.toml").read_bytes()
    many = pickle.dumps([plan, plan.tree, plan.goal, plan.tree.root, plan.tree.scenario])
    assert many.count(marker) == 1


def test_a_plan_result_travels_compactly_and_decodes_its_tree_on_first_access():
    vh = obtea_rs.Scenario.from_file(REPO / "scenarios" / "virtualhome.toml")
    r = obtea_rs.plan(vh, "IsIn(milk,fridge) & IsClose(fridge)")
    blob = pickle.dumps(r)
    # The tree as ids, not as the named JSON document (several times larger).
    assert len(blob) < len(pickle.dumps(vh)) + len(r.tree.to_json_document()) / 3
    back = pickle.loads(blob)
    assert back.cost == r.cost and back.costs == r.costs and back.stats == r.stats
    assert [repr(s) for s in back.subgoals] == [repr(s) for s in r.subgoals]
    # Re-pickling a result whose tree was never decoded forwards the same bytes.
    assert pickle.dumps(back) == blob
    assert back.tree is back.tree and back.tree == r.tree and back.tree.scenario.name == "virtualhome"
    assert str(back.goal) == str(r.goal) and back.goal.dnf() == r.goal.dnf()
    assert back.tree.simulate().actions == r.tree.simulate().actions
    assert pickle.dumps(back) == blob


def test_a_plan_result_blob_for_another_scenario_is_refused():
    from obtea_rs._obtea_rs import _unpickle

    vh = obtea_rs.Scenario.from_file(REPO / "scenarios" / "virtualhome.toml")
    cafe = obtea_rs.Scenario.from_file(REPO / "scenarios" / "cafe.toml")
    big = obtea_rs.plan(vh, "IsIn(milk,fridge) & IsClose(fridge)")
    _, (kind, (_, summary, goal, tree)) = big.__reduce__()
    cafe_document = cafe.__reduce__()[1][1]
    wrong = _unpickle(kind, (cafe_document, summary, goal, tree))
    assert wrong.cost == big.cost  # the summary holds no ids
    with pytest.raises(ValueError, match="bad pickled plan result"):
        wrong.tree
    with pytest.raises(ValueError, match="bad pickled plan result"):
        _unpickle(kind, (cafe_document, b"\xff", goal, tree))


def test_built_and_random_scenarios_keep_their_grounding(samples):
    for sc in (samples["Scenario"][5], samples["Scenario"][6]):
        back = pickle.loads(pickle.dumps(sc))
        assert back.atoms == sc.atoms
        assert [repr(a) for a in back.actions] == [repr(a) for a in sc.actions]
        assert back.action_schemas == sc.action_schemas and back.initial_state == sc.initial_state


def test_a_corrupt_state_raises_instead_of_crashing():
    from obtea_rs._obtea_rs import _unpickle

    with pytest.raises(TypeError):
        _unpickle("NoSuchClass", ())
    with pytest.raises(obtea_rs.ScenarioError):
        _unpickle("Scenario", ("toml", "x.toml", "[scenario]\nname = 3\n"))
    with pytest.raises(ValueError):
        _unpickle("Scenario", ("built", "{}"))


if __name__ == "__main__":
    # Child of test_round_trip_in_a_fresh_interpreter: unpickle argv[1], describe into argv[2].
    objs = pickle.loads(Path(sys.argv[1]).read_bytes())
    Path(sys.argv[2]).write_text(json.dumps({c: [describe(x) for x in v] for c, v in objs.items()}))
