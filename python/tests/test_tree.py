"""Behavior trees from Python: ticking, callbacks, simulation, rendering, iteration."""

import json

import pytest

import obtea_rs

GOAL = "On(Coffee,Table1)"


@pytest.fixture(scope="module")
def tree(cafe) -> obtea_rs.BehaviorTree:
    return obtea_rs.plan(cafe, GOAL).tree


def test_tick_with_python_callbacks_drives_the_tree_to_success(cafe, tree):
    state = set(cafe.initial_state)
    checked: list[str] = []

    def condition(atom: str) -> bool:
        checked.append(atom)
        return atom in state

    def action(name: str) -> obtea_rs.Status:
        a = cafe.action(name)
        assert all((l[1:] not in state) if l.startswith("~") else (l in state) for l in a.pre), name
        state.difference_update(a.delete)
        state.update(a.add)
        return obtea_rs.Status.RUNNING

    run = tree.tick_with(condition, action)
    assert run.status == obtea_rs.Status.SUCCESS
    assert "On(Coffee,Table1)" in state
    sim = tree.simulate()
    assert run.actions == sim.actions
    assert run.ticks == sim.ticks and run.condition_ticks == sim.condition_ticks == len(checked)


def test_tick_with_accepts_strings_bools_and_none(cafe, tree):
    for ret in ("running", None):
        state = set(cafe.initial_state)

        def action(name: str, ret=ret, state=state):
            _, new = cafe.execute([name], state)
            state.clear()
            state.update(new)
            return ret

        assert tree.tick_with(state.__contains__, action).status == obtea_rs.Status.SUCCESS
    # An action that fails makes the tree fail.
    run = tree.tick_with(lambda a: a in cafe.initial_state, lambda a: False)
    assert run.status == obtea_rs.Status.FAILURE and run.ticks == 1
    # A robot still busy: max_ticks stops the loop with RUNNING.
    run = tree.tick_with(cafe.initial_state.__contains__, lambda a: "running", max_ticks=3)
    assert run.status == obtea_rs.Status.RUNNING and run.ticks == 3 and run.actions == ["Make(Coffee)"] * 3
    with pytest.raises(ValueError):
        tree.tick_with(cafe.initial_state.__contains__, lambda a: "maybe")
    with pytest.raises(TypeError):
        tree.tick_with(cafe.initial_state.__contains__, lambda a: 3.5)


def test_callback_exceptions_propagate(tree):
    class Broken(Exception):
        pass

    def condition(atom: str) -> bool:
        raise Broken(atom)

    with pytest.raises(Broken):
        tree.tick_with(condition, lambda a: None)


def test_tick_once_applies_the_action(cafe, tree):
    t = tree.tick()
    assert t.status == obtea_rs.Status.RUNNING
    assert t.action == "Make(Coffee)" and "Exists(Coffee)" in t.state
    done = tree.tick(set(cafe.initial_state) | {"On(Coffee,Table1)"})
    assert done.status == obtea_rs.Status.SUCCESS and done.action is None
    assert done.condition_ticks == 1


def test_simulate(cafe, tree):
    sim = tree.simulate()
    assert sim.succeeded and sim.outcome == "success"
    assert sim.actions[-1] == "PutDown(Coffee,Table1)"
    assert sim.cost == sum(cafe.action(a).cost for a in sim.actions)
    assert "On(Coffee,Table1)" in sim.final_state
    assert sim.ticks == len(sim.actions) + 1
    assert sim.condition_ticks >= sim.condition_node_ticks > 0
    limited = tree.simulate(max_steps=1)
    assert limited.outcome == "step_limit" and len(limited.actions) == 1


def test_render_and_iterate(cafe, tree):
    text = tree.to_text()
    assert text.splitlines()[0].startswith("Fallback") and "Action PutDown(Coffee,Table1)  [cost 20]" in text
    assert str(tree) == text
    d = json.loads(tree.to_json())
    assert d == tree.to_dict()
    assert d["type"] == "fallback" and d["children"][0] == {"type": "condition", "literals": [GOAL]}
    assert tree.to_json(indent=2).startswith("{\n  ")
    nodes = list(tree)
    assert len(nodes) == len(tree) == tree.size["nodes"]
    assert nodes[0].kind == "fallback" and nodes[0].depth == 0
    assert nodes[1].kind == "condition" and nodes[1].literals == [GOAL]
    actions = [n.action for n in nodes if n.kind == "action"]
    assert len(actions) == tree.size["actions"] and "PutDown(Coffee,Table1)" in actions
    assert all(n.cost == cafe.action(n.action).cost for n in nodes if n.kind == "action")
    assert [c.kind for c in tree.root.children] == [n.kind for n in nodes if n.depth == 1]
    assert max(n.depth for n in nodes) + 1 == tree.size["depth"]


def test_trees_compare_by_structure(cafe, tree):
    again = obtea_rs.plan(cafe, GOAL).tree
    assert again == tree and hash(again) == hash(tree)
    assert obtea_rs.plan(cafe, "On(Coffee,Table2)").tree != tree
    assert tree != "tree"


def test_goal_api(cafe):
    g = obtea_rs.parse_goal("On_Coffee_Table3 & (On(Yogurt, Table3) | ~Active_AC)")
    assert str(g) == "On(Coffee,Table3) & (On(Yogurt,Table3) | ~Active(AC))"
    assert g.dnf() == [["On(Coffee,Table3)", "On(Yogurt,Table3)"], ["~Active(AC)", "On(Coffee,Table3)"]]
    assert g.holds(["On_Coffee_Table3"]) and not g.holds(["On(Coffee,Table3)", "Active(AC)"])
    checked = cafe.parse_goal("On(Coffee,WindowTable6)")  # alias
    assert checked.dnf() == [["On(Coffee,BrightTable6)"]]
    assert checked.scenario is not None


def test_build_a_scenario_in_code():
    sc = obtea_rs.Scenario.build(
        "switch",
        types=[("Lamp", ["L1"])],
        predicates=[("On", ["Lamp"])],
        actions=[("TurnOn(L1)", ["~On(L1)"], ["On(L1)"], [], 1)],
    )
    r = obtea_rs.plan(sc, "On(L1)")
    assert r.cost == 1 and r.tree.simulate().actions == ["TurnOn(L1)"]
