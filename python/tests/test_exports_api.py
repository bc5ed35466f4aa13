"""Tree exports from Python: BT.CPP XML run in behaviortreepy, live py_trees trees, the JSON
document round trip, dot; each export run in its engine executes the actions `simulate()` does."""

import json
import xml.etree.ElementTree as ET

import pytest

import obtea_rs

GOALS = [
    "On(Coffee,Table1)",
    "On(Coffee,Table1) & ~Active(AC)",
    "Holding(Dessert) | On(Yogurt,Bar)",
    "Exists(Water) & IsClean(Floor) & Active(HallLight)",
    "(On(Chips,Table1) | On(Yogurt,Table1)) & ~Active(TubeLight)",
]
STEP_LIMIT = 1000


@pytest.fixture(scope="module")
def trees(cafe):
    return {g: obtea_rs.plan(cafe, g).tree for g in GOALS}


class World:
    """The scenario's symbolic world on the Python side: conditions read the true atoms,
    actions check their preconditions and apply their effects (counted as obtea counts them)."""

    def __init__(self, scenario: obtea_rs.Scenario):
        self.sc = scenario
        self.atoms = set(scenario.initial_state)
        self.executed: list[str] = []
        self.condition_ticks = 0

    def holds(self, atom: str) -> bool:
        self.condition_ticks += 1
        return atom in self.atoms

    def holds_literal(self, literal: str) -> bool:
        return not self.holds(literal[1:]) if literal.startswith("~") else self.holds(literal)

    def execute(self, name: str) -> bool:
        a = self.sc.action(name)
        if not all((p[1:] not in self.atoms) if p.startswith("~") else (p in self.atoms) for p in a.pre):
            return False
        self.atoms.difference_update(a.delete)
        self.atoms.update(a.add)
        self.executed.append(a.name)
        return True


# ---------------------------------------------------------------- BehaviorTree.CPP


@pytest.mark.parametrize("goal", GOALS)
def test_btcpp_runs_in_behaviortreepy_like_simulate(cafe, trees, goal):
    btp = pytest.importorskip("behaviortreepy")
    tree = trees[goal]
    # The bare tree, compared tick for tick with simulate() (the default adds the goal root).
    xml = tree.to_btcpp(bare_tree=True)
    root = ET.fromstring(xml)
    assert root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == "cafe"
    tags = {e.tag for e in root.find("BehaviorTree").iter()}
    assert not tags & {"Sequence", "Fallback"}, "obtea's composites are reactive"

    doc = json.loads(tree.to_json_document())
    world = World(cafe)
    S = btp.NodeStatus
    factory = btp.BehaviorTreeFactory()
    for node_id, literal in doc["conditions"].items():
        factory.register_simple_condition(
            node_id, lambda node, lit=literal: S.SUCCESS if world.holds_literal(lit) else S.FAILURE
        )
    for a in doc["actions"]:
        # Stateful: a sync action may not return RUNNING in BT.CPP v4. Each tick runs it once.
        def tick(node, name=a["name"]):
            return S.RUNNING if world.execute(name) else S.FAILURE

        factory.register_simple_stateful_action(a["id"], tick, tick)
    bt = factory.create_tree_from_text(xml)
    status, ticks = S.RUNNING, 0
    while status == S.RUNNING and len(world.executed) <= STEP_LIMIT:
        status = bt.tick_once()
        ticks += 1

    sim = tree.simulate()
    assert status == S.SUCCESS and sim.succeeded
    assert world.executed == sim.actions
    assert world.condition_ticks == sim.condition_ticks  # one leaf per literal
    assert ticks == sim.ticks


def test_btcpp_tree_id():
    sc = obtea_rs.Scenario.build("t", [("x", ["a"])], [("P", ["x"])], [("Do", [], ["P(a)"], [], 1)])
    xml = obtea_rs.plan(sc, "P(a)").tree.to_btcpp("my tree")
    assert ET.fromstring(xml).get("main_tree_to_execute") == "my_tree"


# ---------------------------------------------------------------- py_trees


@pytest.mark.parametrize("goal", GOALS)
def test_live_py_trees_ticks_to_success_like_simulate(cafe, trees, goal):
    py_trees = pytest.importorskip("py_trees")
    tree = trees[goal]
    world = World(cafe)
    root = tree.to_py_trees(world.holds, lambda a: obtea_rs.Status.RUNNING if world.execute(a) else False)
    assert isinstance(root, py_trees.behaviour.Behaviour)
    for n in root.iterate():
        if isinstance(n, py_trees.composites.Composite):
            assert n.memory is False, n.name
    ticks = 0
    while len(world.executed) <= STEP_LIMIT:
        root.tick_once()
        ticks += 1
        if root.status != py_trees.common.Status.RUNNING:
            break
    sim = tree.simulate()
    assert root.status == py_trees.common.Status.SUCCESS
    assert world.executed == sim.actions
    assert world.condition_ticks == sim.condition_ticks
    assert ticks == sim.ticks


def test_py_trees_conditions_are_single_literal_leaves(cafe, trees):
    py_trees = pytest.importorskip("py_trees")
    tree = trees["Exists(Water) & IsClean(Floor) & Active(HallLight)"]
    root = tree.to_py_trees(lambda a: False, lambda a: None)
    leaves = [n for n in root.iterate() if not n.children and not isinstance(n, py_trees.behaviours.Success)]
    literals = sorted(n.name for n in leaves if hasattr(n, "atom"))
    expected = sorted(l for n in tree.nodes() if n.kind == "condition" for l in n.literals)
    assert literals == expected
    # The module export builds the same tree.
    ns: dict = {}
    exec(tree.to_py_trees_module(), ns)
    other = ns["create_root"]()
    assert [n.name for n in other.iterate()] == [n.name for n in root.iterate()]


@pytest.mark.parametrize(
    "ret,status", [(None, "RUNNING"), ("running", "RUNNING"), (True, "SUCCESS"), ("failure", "FAILURE"), (False, "FAILURE")]
)
def test_py_trees_action_returns(cafe, trees, ret, status):
    py_trees = pytest.importorskip("py_trees")
    called = []
    root = trees["On(Coffee,Table1)"].to_py_trees(cafe.initial_state.__contains__, lambda a: called.append(a) or ret)
    root.tick_once()
    assert called == ["Make(Coffee)"]
    action = next(n for n in root.iterate() if getattr(n, "action", None) == called[0])
    assert action.status == getattr(py_trees.common.Status, status)


def test_py_trees_bad_callbacks(cafe, trees):
    pytest.importorskip("py_trees")
    tree = trees["On(Coffee,Table1)"]
    with pytest.raises(TypeError):
        tree.to_py_trees(None, lambda a: None)
    root = tree.to_py_trees(cafe.initial_state.__contains__, lambda a: "maybe")
    with pytest.raises(ValueError, match="maybe"):
        root.tick_once()


def test_py_trees_missing_gives_clear_import_error(trees, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "py_trees", None)
    with pytest.raises(ImportError, match="py_trees"):
        trees["On(Coffee,Table1)"].to_py_trees(lambda a: False, lambda a: None)


# ---------------------------------------------------------------- JSON document, dot


@pytest.mark.parametrize("goal", GOALS)
def test_json_document_round_trips(cafe, trees, goal):
    tree = trees[goal]
    text = tree.to_json_document()
    doc = json.loads(text)
    assert doc["schema"] == "obtea-tree" and doc["version"] == 1 and doc["scenario"] == "cafe"
    back = obtea_rs.BehaviorTree.from_json_document(cafe, text)
    assert back == tree
    a, b = back.simulate(), tree.simulate()
    assert (a.actions, a.cost, a.ticks, a.condition_ticks) == (b.actions, b.cost, b.ticks, b.condition_ticks)


def test_json_document_errors_are_located(cafe, trees):
    text = trees["On(Coffee,Table1)"].to_json_document()
    with pytest.raises(obtea_rs.TreeImportError) as e:
        obtea_rs.BehaviorTree.from_json_document(cafe, text[:-10], source="t.json")
    assert e.value.source == "t.json" and e.value.line is not None and e.value.column is not None
    assert str(e.value).startswith(f"t.json:{e.value.line}:{e.value.column}:")
    assert e.value.json_path is None

    doc = json.loads(text)
    node = doc["tree"]
    while node["type"] != "action":
        node = node["children"][-1]
    node["name"] = "Fly(Coffee)"
    with pytest.raises(obtea_rs.TreeImportError, match="unknown action `Fly\\(Coffee\\)`") as e:
        obtea_rs.BehaviorTree.from_json_document(cafe, json.dumps(doc))
    assert e.value.json_path.startswith("tree.") and e.value.json_path.endswith(".name")
    assert e.value.line is None
    assert isinstance(e.value, obtea_rs.ObteaError)

    doc = json.loads(text)
    doc["scenario"] = "kitchen"
    with pytest.raises(obtea_rs.TreeImportError, match="scenario") as e:
        obtea_rs.BehaviorTree.from_json_document(cafe, json.dumps(doc))
    assert e.value.json_path == "scenario"


def test_dot(trees):
    dot = trees["On(Coffee,Table1)"].to_dot()
    assert dot.startswith('digraph "cafe" {') and dot.rstrip().endswith("}")
    assert "PutDown(Coffee,Table1)" in dot
