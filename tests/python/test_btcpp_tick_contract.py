"""The tick contract of the BehaviorTree.CPP export under BT.CPP's usual idiom: synchronous
actions that return SUCCESS once done, and `tick_while_running()`. An OBTEA tree returns SUCCESS
after each action and must be ticked again until its goal holds; the default export's root
returns SUCCESS only once the goal holds (RUNNING otherwise), so the idiom reaches the goal on
every RW goal. The bare tree (`--bare-tree`) stops after its first action on a multi-step goal."""

import json
import xml.etree.ElementTree as ET

import pickle

import behaviortreepy as btp  # required: a missing package fails the run
import pytest

import obtea_rs
from obtea_rs._obtea_rs import _plan_for_transfer
from conftest import CAFE, SymbolicState, run_obtea, rw_goals

GOALS = rw_goals()


def run_sync(goal, *flags):
    """Runs the exported tree with synchronous actions and tick_while_running(); returns
    (final status, world, goal DNF as literal names)."""
    xml = run_obtea("plan", CAFE, "--goal", goal, "--format", "btcpp", *flags).stdout
    doc = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "tree-json").stdout)
    dnf = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "json").stdout)["dnf"]
    status, world = tick_while_running(xml, doc)
    return status, world, dnf


def tick_while_running(xml, doc):
    """Loads `xml` in BT.CPP with synchronous actions over the symbolic world of the tree-json
    document `doc` and runs tick_while_running(); returns (final status, world)."""
    root = ET.fromstring(xml)
    world = SymbolicState(doc)
    factory = btp.BehaviorTreeFactory()
    S = btp.NodeStatus
    # Every Condition ID, with its literal from the leaf's `name` (the goal check's literals too).
    literal_of = {e.tag: e.get("name") for e in root.find("BehaviorTree").iter() if e.tag in
                  {m.get("ID") for m in root.find("TreeNodesModel") if m.tag == "Condition"}}
    for node_id, literal in literal_of.items():
        factory.register_simple_condition(node_id, lambda node, lit=literal: S.SUCCESS if world.holds(lit) else S.FAILURE)
    for node_id in world.actions:
        factory.register_simple_action(node_id, lambda node, aid=node_id: S.SUCCESS if world.execute(aid) else S.FAILURE)
    tree = factory.create_tree_from_text(xml)
    return tree.tick_while_running(), world


def goal_holds(world, dnf):
    return any(all((l[1:] not in world.atoms) if l.startswith("~") else (l in world.atoms) for l in term) for term in dnf)


def test_tick_while_running_reaches_every_rw_goal_with_the_default_root():
    for item, goal in GOALS:
        status, world, dnf = run_sync(goal)
        assert status == btp.NodeStatus.SUCCESS, item
        assert goal_holds(world, dnf), (item, world.executed)
        assert world.inapplicable is None, item


def test_the_bare_tree_stops_after_one_action_under_that_idiom():
    # Multi-step goals (the bare tree's SUCCESS after its first action is not the goal).
    stopped_early = 0
    for item, goal in GOALS[:40]:
        status, world, dnf = run_sync(goal, "--bare-tree")
        if status == btp.NodeStatus.SUCCESS and not goal_holds(world, dnf):
            assert len(world.executed) == 1, item
            stopped_early += 1
    assert stopped_early > 0


# ---------------------------------------------------------------- the Python export, tree.to_btcpp()


@pytest.fixture(scope="module")
def cafe():
    return obtea_rs.Scenario.from_file(str(CAFE))


def test_python_to_btcpp_has_the_goal_root_by_default_and_reaches_every_rw_goal(cafe):
    for item, goal in GOALS:
        result = obtea_rs.plan(cafe, goal)
        status, world = tick_while_running(result.tree.to_btcpp(), json.loads(result.tree.to_json_document()))
        assert status == btp.NodeStatus.SUCCESS, item
        assert result.goal.holds(world.atoms), (item, world.executed)
        assert world.inapplicable is None, item


def test_python_to_btcpp_writes_what_the_cli_writes(cafe):
    for item, goal in GOALS[::25]:
        tree = obtea_rs.plan(cafe, goal).tree
        assert tree.to_btcpp() == run_obtea("plan", CAFE, "--goal", goal, "--format", "btcpp").stdout, item
        bare = run_obtea("plan", CAFE, "--goal", goal, "--format", "btcpp", "--bare-tree").stdout
        assert tree.to_btcpp(bare_tree=True) == bare, item


def test_python_bare_tree_stops_after_one_action_under_that_idiom(cafe):
    stopped_early = 0
    for item, goal in GOALS[:40]:
        result = obtea_rs.plan(cafe, goal)
        xml = result.tree.to_btcpp(bare_tree=True)
        status, world = tick_while_running(xml, json.loads(result.tree.to_json_document()))
        if status == btp.NodeStatus.SUCCESS and not result.goal.holds(world.atoms):
            assert len(world.executed) == 1, item
            stopped_early += 1
    assert stopped_early > 0


def test_the_goal_root_survives_pickling_the_wire_form_and_the_executor(cafe):
    goal = next(g for _, g in GOALS if "&" in g)
    expected = obtea_rs.plan(cafe, goal).tree.to_btcpp()
    assert "Until the goal holds" in expected
    result = obtea_rs.plan(cafe, goal)
    assert pickle.loads(pickle.dumps(result.tree)).to_btcpp() == expected
    assert pickle.loads(pickle.dumps(result)).tree.to_btcpp() == expected
    # What WorkerPool's workers return: the tree and goal travel as wire bytes.
    assert _plan_for_transfer(cafe, goal).tree.to_btcpp() == expected
    executor = obtea_rs.Executor(cafe, goal, observe=lambda: cafe.initial_state, act=lambda a: "running")
    executor.step()
    assert executor.tree.to_btcpp() == expected


def test_a_tree_read_from_a_json_document_needs_goal_or_bare_tree(cafe):
    goal = GOALS[0][1]
    tree = obtea_rs.plan(cafe, goal).tree
    read = obtea_rs.BehaviorTree.from_json_document(cafe, tree.to_json_document())
    with pytest.raises(ValueError, match="does not know its goal"):
        read.to_btcpp()
    assert read.to_btcpp(goal=goal) == tree.to_btcpp()
    assert read.to_btcpp(goal=obtea_rs.plan(cafe, goal).goal) == tree.to_btcpp()
    assert read.to_btcpp(bare_tree=True) == tree.to_btcpp(bare_tree=True)
    with pytest.raises(ValueError, match="bare_tree"):
        tree.to_btcpp(goal=goal, bare_tree=True)
    # A pickle from before trees kept their goal (two items of state) loads without one.
    unpickle, (kind, state) = tree.__reduce__()
    assert len(state) == 3 and state[2] is not None
    old = unpickle(kind, state[:2])
    assert old == tree and old.to_btcpp(bare_tree=True) == tree.to_btcpp(bare_tree=True)
    with pytest.raises(ValueError, match="does not know its goal"):
        old.to_btcpp()
