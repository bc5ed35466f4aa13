"""The tick contract of the BehaviorTree.CPP export under BT.CPP's usual idiom: synchronous
actions that return SUCCESS once done, and `tick_while_running()`. An OBTEA tree returns SUCCESS
after each action and must be ticked again until its goal holds; the default export's root
returns SUCCESS only once the goal holds (RUNNING otherwise), so the idiom reaches the goal on
every RW goal. The bare tree (`--bare-tree`) stops after its first action on a multi-step goal."""

import json
import xml.etree.ElementTree as ET

import behaviortreepy as btp  # required: a missing package fails the run

from conftest import CAFE, SymbolicState, run_obtea, rw_goals

GOALS = rw_goals()


def run_sync(goal, *flags):
    """Runs the exported tree with synchronous actions and tick_while_running(); returns
    (final status, world, goal DNF as literal names)."""
    xml = run_obtea("plan", CAFE, "--goal", goal, "--format", "btcpp", *flags).stdout
    doc = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "tree-json").stdout)
    dnf = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "json").stdout)["dnf"]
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
    status = tree.tick_while_running()
    return status, world, dnf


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
