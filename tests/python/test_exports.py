"""Exported trees run in BehaviorTree.CPP (behaviortreepy) and py_trees exactly as in obtea's own
simulator, for every goal of the RW (café) benchmark; plus the dot export and error handling."""

import importlib.util
import json
import re
import sys
import xml.etree.ElementTree as ET

import behaviortreepy as btp  # required: a missing package fails the run
import py_trees  # required
import pytest

from conftest import CAFE, SymbolicState, cafe_plan, run_obtea, rw_goals

GOALS = rw_goals()
STEP_LIMIT = 1000
BT_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
BUILTIN = {"ReactiveSequence", "ReactiveFallback", "Inverter", "AlwaysSuccess", "AlwaysFailure"}


def test_all_rw_goals_present():
    assert len(GOALS) == 210


def check_btcpp_document(xml):
    root = ET.fromstring(xml)
    assert root.tag == "root" and root.get("BTCPP_format") == "4"
    trees = root.findall("BehaviorTree")
    assert len(trees) == 1 and trees[0].get("ID") == root.get("main_tree_to_execute")
    model = root.find("TreeNodesModel")
    declared = {(e.tag, e.get("ID")) for e in model}
    kinds = {i: k for k, i in declared}
    assert len(kinds) == len(declared)  # an ID is an Action or a Condition, not both
    used = set()
    for e in trees[0].iter():
        if e.tag in kinds:
            assert set(e.attrib) == {"name"}, e.attrib
            assert BT_IDENT.match(e.tag), e.tag
            used.add((kinds[e.tag], e.tag))
        elif e.tag != "BehaviorTree":
            assert e.tag not in ("Action", "Condition")  # BT.CPP 4 rejects the explicit form
            assert e.tag in BUILTIN, e.tag
            # obtea's composites are reactive: memory Sequence/Fallback must not appear.
            assert e.tag not in ("Sequence", "Fallback")
    assert used == declared
    return declared


def run_btcpp(xml, doc, reset_after=None, check_doc=True):
    if check_doc:
        check_btcpp_document(xml)
    world = SymbolicState(doc, reset_after)
    factory = btp.BehaviorTreeFactory()
    S = btp.NodeStatus

    for node_id, literal in doc["conditions"].items():
        factory.register_simple_condition(node_id, lambda node, lit=literal: S.SUCCESS if world.holds(lit) else S.FAILURE)

    for node_id in world.actions:
        def tick(node, aid=node_id):
            return S.RUNNING if world.execute(aid) else S.FAILURE
        # A stateful action: simple (sync) actions may not return RUNNING in BT.CPP v4. Every
        # tick of the action executes it once, on start and while running, as in obtea.
        factory.register_simple_stateful_action(node_id, tick, tick)

    tree = factory.create_tree_from_text(xml)
    ticks = 0
    status = S.RUNNING
    while status == S.RUNNING and len(world.executed) <= STEP_LIMIT:
        status = tree.tick_once()
        ticks += 1
    outcome = {S.SUCCESS: "success", S.FAILURE: "failure"}.get(status, "step_limit")
    return outcome, world, ticks


@pytest.mark.parametrize("item,goal", GOALS, ids=[g[0] for g in GOALS])
def test_btcpp_matches_simulator(item, goal):
    xml, _, doc, ref = cafe_plan(goal)
    outcome, world, ticks = run_btcpp(xml, doc)
    sim = ref["simulation"]
    assert outcome == sim["outcome"] == "success"
    assert world.executed == sim["actions"]
    assert world.cost == sim["cost"] == ref["cost"]
    assert world.inapplicable is None
    # One Condition leaf per literal: the leaf ticks equal obtea's literal evaluations.
    assert world.condition_ticks == sim["condition_ticks"]
    assert ticks == sim["ticks"]


def load_module(text, name):
    spec = importlib.util.spec_from_loader(name, loader=None)
    mod = importlib.util.module_from_spec(spec)
    exec(compile(text, f"<{name}>", "exec"), mod.__dict__)
    return mod


def run_py_trees(module_text, doc, reset_after=None, name="obtea_tree"):
    mod = load_module(module_text, name)
    world = SymbolicState(doc, reset_after)
    by_name = {a["name"]: a["id"] for a in doc["actions"]}
    St = py_trees.common.Status

    def act(action):
        return St.RUNNING if world.execute(by_name[action]) else St.FAILURE

    def check(atom):
        return world.holds(atom)  # Condition compares with `positive` itself

    root = mod.create_root(check, act)
    for n in root.iterate():
        if isinstance(n, py_trees.composites.Composite):
            assert n.memory is False, n.name
    ticks = 0
    while len(world.executed) <= STEP_LIMIT:
        root.tick_once()
        ticks += 1
        if root.status != St.RUNNING:
            break
    outcome = {St.SUCCESS: "success", St.FAILURE: "failure"}.get(root.status, "step_limit")
    return outcome, world, ticks


@pytest.mark.parametrize("item,goal", GOALS, ids=[g[0] for g in GOALS])
def test_py_trees_matches_simulator(item, goal):
    _, module, doc, ref = cafe_plan(goal)
    outcome, world, ticks = run_py_trees(module, doc)
    sim = ref["simulation"]
    assert outcome == sim["outcome"] == "success"
    assert world.executed == sim["actions"]
    assert world.cost == sim["cost"]
    assert world.condition_ticks == sim["condition_ticks"]
    assert ticks == sim["ticks"]


def test_reactive_recovery_btcpp_and_py_trees():
    """A disturbance mid-run (after two actions the world is put back to the initial state) is
    repaired by both exports as obtea's trees repair it: the reactive composites re-check from
    the first child, so the optimal sequence simply starts over."""
    goal = "On_Coffee_Table1"
    xml, module, doc, ref = cafe_plan(goal)
    expected = ref["simulation"]["actions"]
    assert len(expected) > 2
    for outcome, world, _ in (run_btcpp(xml, doc, reset_after=2), run_py_trees(module, doc, reset_after=2)):
        assert outcome == "success"
        assert world.executed == expected[:2] + expected
        assert "On(Coffee,Table1)" in world.atoms


def test_memory_composites_would_not_be_equivalent():
    """Why the export uses ReactiveSequence/ReactiveFallback: with BT.CPP's memory Sequence and
    Fallback the same tree does not behave like obtea's under the same disturbance."""
    xml, _, doc, ref = cafe_plan("On_Coffee_Table1")
    memory_xml = xml.replace("ReactiveSequence", "Sequence").replace("ReactiveFallback", "Fallback")
    expected = ref["simulation"]["actions"]
    outcome, world, _ = run_btcpp(memory_xml, doc, reset_after=2, check_doc=False)
    assert (outcome, world.executed) != ("success", expected[:2] + expected)


def test_py_trees_module_file_create_root_without_callbacks(tmp_path):
    """The module imports as a file and `create_root()` works with no arguments (py-trees-render)."""
    _, module, _, _ = cafe_plan("On_Coffee_Table1")
    path = tmp_path / "cafe_tree.py"
    path.write_text(module)
    spec = importlib.util.spec_from_file_location("cafe_tree", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    root = mod.create_root()
    assert isinstance(root, py_trees.behaviour.Behaviour)
    text = py_trees.display.unicode_tree(root)
    assert "PutDown(Coffee,Table1)" in text


def test_dot_export():
    dot = run_obtea("plan", CAFE, "--goal", "On_Coffee_Table1", "--format", "dot").stdout
    assert dot.startswith('digraph "cafe" {') and dot.rstrip().endswith("}")
    assert 'label="→' in dot and 'label="?' in dot and "shape=ellipse" in dot
    assert "PutDown(Coffee,Table1)\\n[cost" in dot
    assert re.search(r'label="\?\\ncost \d+"', dot)


def test_svg_export_or_clear_message():
    p = run_obtea("plan", CAFE, "--goal", "On_Coffee_Table1", "--format", "svg", check=False)
    import shutil
    if shutil.which("dot"):
        assert p.returncode == 0 and "<svg" in p.stdout
    else:
        assert p.returncode == 2 and "Graphviz `dot`" in p.stderr


def test_btcpp_loader_rejects_unregistered_ids():
    """Our XML is strict enough that BT.CPP refuses it unless every ID is registered."""
    xml, _, _, _ = cafe_plan("On_Coffee_Table1")
    with pytest.raises(Exception):
        btp.BehaviorTreeFactory().create_tree_from_text(xml)
