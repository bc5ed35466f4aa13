"""A real behavior-tree runtime in the loop: obtea's tree, exported to BehaviorTree.CPP v4 XML
(`tree.to_btcpp()`), runs in BehaviorTree.CPP (PyPI `behaviortreepy`) against a simulated world
with disturbances; when the tree cannot continue, obtea_rs replans from the observed state and
the new XML is loaded in place of the old one.

The world is the scenario's own symbolic model. After each action, with probability
`--event-rate`, an exogenous event happens — the effects of a random ground action applied
regardless of its preconditions (the robot carried elsewhere, an appliance toggled, an item put
somewhere), or a fact the run made true is undone (an item taken away); the event kind is drawn
uniformly among the action schemas plus "undo". Each action fails with probability
`--failure-rate`.

As in obtea's executor (crates/obtea-exec), a failed action is retried (the action node returns
RUNNING, so BT.CPP re-ticks the root) up to `--retry-bound` times in a row; past that, or when the
root returns FAILURE (no condition holds), the run replans. Nothing else triggers a replan. The
cost executed after the last disturbance is compared with a fresh optimal plan from the state the
last disturbance left (OBTEA's cost there).

    python python/examples/btcpp_replan.py --scenario scenarios/cafe.toml --runs 20 --seed 3

Exits 1 if a run whose goal stayed reachable did not reach it, or was not optimal after its last
disturbance.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path

import behaviortreepy as btp

import obtea_rs

REPO = Path(__file__).resolve().parents[2]
S = btp.NodeStatus


class DisturbedWorld:
    def __init__(self, sc: obtea_rs.Scenario, rng: random.Random, event_rate: float,
                 failure_rate: float, max_disturbances: int):
        self.sc = sc
        self.rng = rng
        self.event_rate = event_rate
        self.failure_rate = failure_rate
        self.budget = max_disturbances
        self.initial = frozenset(sc.initial_state)
        self.state = set(self.initial)
        self.actions = {a.name: a for a in sc.actions}
        by_schema: dict[str, list] = {}
        for a in sc.actions:
            by_schema.setdefault(a.schema, []).append(a)
        self.by_schema = list(by_schema.values())
        self.restorable = {p for a in sc.actions for p in a.add}
        self.after_last_disturbance = frozenset(self.state)
        self.cost_since_disturbance = 0
        self.disturbances = 0

    def holds(self, literal: str) -> bool:
        return (literal[1:] not in self.state) if literal.startswith("~") else (literal in self.state)

    def disturbed(self):
        self.disturbances += 1
        self.budget -= 1
        self.after_last_disturbance = frozenset(self.state)
        self.cost_since_disturbance = 0

    def act(self, name: str) -> bool:
        """Runs one action; False if it failed (injected, or preconditions not holding)."""
        a = self.actions[name]
        if self.budget > 0 and self.rng.random() < self.failure_rate:
            self.disturbed()
            ok = False
        elif not all(self.holds(p) for p in a.pre):
            ok = False
        else:
            self.state -= set(a.delete)
            self.state |= set(a.add)
            self.cost_since_disturbance += a.cost
            ok = True
        if self.budget > 0 and self.rng.random() < self.event_rate:
            self.exogenous_event()
        return ok

    def exogenous_event(self):
        before = set(self.state)
        k = self.rng.randrange(len(self.by_schema) + 1)
        undoable = sorted(p for p in self.state if p in self.restorable and p not in self.initial)
        if k < len(self.by_schema) or not undoable:
            a = self.rng.choice(self.by_schema[k % len(self.by_schema)])
            self.state -= set(a.delete)
            self.state |= set(a.add)
        else:
            self.state.discard(self.rng.choice(undoable))
        if self.state != before:
            self.disturbed()


class BtcppRun:
    """One goal: load the exported tree in BT.CPP, tick it, replan and reload when it fails."""

    def __init__(self, sc, goal, world: DisturbedWorld, retry_bound: int):
        self.sc, self.goal, self.world = sc, goal, world
        self.retry_bound = retry_bound
        self.failures = (None, 0)
        self.needs_replan = None
        self.replans = 0
        self.reloads = 0

    def load(self, start):
        """Plans from `start` with obtea_rs and loads the tree into a fresh BT.CPP factory."""
        result = obtea_rs.plan(self.sc, self.goal, start=start)
        xml = result.tree.to_btcpp()
        doc = json.loads(result.tree.to_json_document())
        factory = btp.BehaviorTreeFactory()
        for node_id, literal in doc["conditions"].items():
            factory.register_simple_condition(
                node_id, lambda node, lit=literal: S.SUCCESS if self.world.holds(lit) else S.FAILURE)
        for a in doc["actions"]:
            def tick(node, name=a["name"]):
                return self.tick_action(name)
            # Stateful: BT.CPP v4 simple actions may not return RUNNING.
            factory.register_simple_stateful_action(a["id"], tick, tick)
        self.reloads += 1
        return factory.create_tree_from_text(xml)

    def tick_action(self, name):
        if self.world.act(name):
            self.failures = (None, 0)
            # RUNNING: the root is ticked again and the reactive tree picks the next action.
            return S.RUNNING
        n = self.failures[1] + 1 if self.failures[0] == name else 1
        self.failures = (name, n)
        if n > self.retry_bound:
            self.needs_replan = f"{name} failed {n} times"
        # Retry on the next tick rather than letting the Fallback try a costlier branch now.
        return S.RUNNING

    def run(self, max_ticks: int, max_replans: int):
        try:
            tree = self.load(self.world.state)
        except obtea_rs.UnreachableGoal:
            return "unreachable", 0
        for ticks in range(1, max_ticks + 1):
            status = tree.tick_once()
            if status == S.SUCCESS:
                return "success", ticks
            if status == S.FAILURE or self.needs_replan:
                if self.replans >= max_replans:
                    return "replan_limit", ticks
                self.replans += 1
                self.needs_replan = None
                self.failures = (None, 0)
                try:
                    tree = self.load(self.world.state)
                except obtea_rs.UnreachableGoal:
                    return "unreachable", ticks
        return "tick_limit", max_ticks


def read_goals(path: Path) -> list[str]:
    text = path.read_text()
    if "Goals:" in text:
        return [g.goal for g in obtea_rs.parse_btpg_goals(text)]
    return [line.strip() for line in text.splitlines() if line.strip() and not line.startswith("#")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", type=Path, default=REPO / "scenarios" / "cafe.toml")
    ap.add_argument("--goals", type=Path, help="goal file (BTPG or one formula per line); default: the scenario's default goal")
    ap.add_argument("--runs", type=int, default=10, help="runs (seeds) per goal")
    ap.add_argument("--limit", type=int, default=None, help="use only the first N goals")
    ap.add_argument("--event-rate", type=float, default=0.2)
    ap.add_argument("--failure-rate", type=float, default=0.1)
    ap.add_argument("--max-disturbances", type=int, default=10)
    ap.add_argument("--retry-bound", type=int, default=2)
    ap.add_argument("--max-ticks", type=int, default=1000)
    ap.add_argument("--max-replans", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)

    sc = obtea_rs.Scenario.from_file(str(a.scenario))
    goals = read_goals(a.goals) if a.goals else [sc.default_goal]
    goals = goals[: a.limit] if a.limit else goals
    rng = random.Random(a.seed)
    totals = {"runs": 0, "reachable": 0, "success": 0, "optimal": 0, "replans": 0, "disturbances": 0}
    bad = []
    for goal in goals:
        for _ in range(a.runs):
            world = DisturbedWorld(sc, rng, a.event_rate, a.failure_rate, a.max_disturbances)
            run = BtcppRun(sc, goal, world, a.retry_bound)
            outcome, ticks = run.run(a.max_ticks, a.max_replans)
            try:
                optimum = obtea_rs.plan(sc, goal, start=world.after_last_disturbance).cost
            except obtea_rs.UnreachableGoal:
                optimum = None
            totals["runs"] += 1
            totals["replans"] += run.replans
            totals["disturbances"] += world.disturbances
            if optimum is None:
                if outcome != "unreachable":
                    bad.append((goal, f"unreachable after the last disturbance, but the run says {outcome}"))
                continue
            totals["reachable"] += 1
            if outcome != "success":
                bad.append((goal, f"{outcome} after {ticks} ticks"))
                continue
            totals["success"] += 1
            if world.cost_since_disturbance == optimum:
                totals["optimal"] += 1
            else:
                bad.append((goal, f"cost {world.cost_since_disturbance} after the last disturbance, optimum {optimum}"))
    print(
        f"{totals['runs']} runs in BehaviorTree.CPP: {totals['success']}/{totals['reachable']} reachable runs "
        f"reached the goal, {totals['optimal']} optimal after the last disturbance; "
        f"{totals['disturbances']} disturbances, {totals['replans']} replans (tree reloaded each time)"
    )
    for goal, why in bad[:20]:
        print(f"  FAILED {goal}: {why}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
