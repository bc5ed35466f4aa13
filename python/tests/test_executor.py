"""obtea_rs.Executor: runs a goal against Python callbacks, replans only when the tree cannot
continue, reports every step as an event, and lets a new goal preempt the running one."""

import pytest

import obtea_rs


class SymbolicWorld:
    """The scenario's own semantics in Python, with optional scripted disturbances."""

    def __init__(self, sc, state=None):
        self.sc = sc
        self.state = set(sc.initial_state if state is None else sc.state(state))
        self.done = []
        self.fail_next = 0
        self.after_action = None  # callable(world, action name) run after each action

    def observe(self):
        return self.state

    def act(self, name):
        if self.fail_next > 0:
            self.fail_next -= 1
            return "failure"
        a = self.sc.action(name)
        for lit in a.pre:
            holds = (lit[1:] not in self.state) if lit.startswith("~") else (lit in self.state)
            if not holds:
                return obtea_rs.Status.FAILURE
        self.state -= set(a.delete)
        self.state |= set(a.add)
        self.done.append(name)
        if self.after_action:
            self.after_action(self, name)
        return obtea_rs.Status.SUCCESS


def test_undisturbed_run_reaches_the_goal_at_the_planned_cost(cafe):
    w = SymbolicWorld(cafe)
    goal = "On(Coffee,Table1)"
    ex = obtea_rs.Executor(cafe, goal, observe=w.observe, act=w.act)
    report = ex.run()
    assert report["finish"] == "success"
    assert report["replans"] == 0 and report["plans"] == 1
    cost, final = cafe.execute(w.done)
    assert cost == obtea_rs.plan(cafe, goal).cost
    assert cafe.parse_goal(goal).holds(final)
    kinds = [e["event"] for e in ex.events]
    assert kinds[0] == "replan" and ex.events[0]["reason"] == {"kind": "initial"}
    assert kinds[-1] == "finished" and ex.events[-1]["finish"] == {"kind": "success"}
    assert "action_started" in kinds and "action_result" in kinds


def test_a_disturbance_the_tree_covers_causes_no_replan(cafe):
    # Someone carries the robot back to the bar after its first action: a condition of the
    # tree still holds, so it just goes on.
    w = SymbolicWorld(cafe)

    def push_back(world, name):
        if len(world.done) == 1:
            world.state = {a for a in world.state if not a.startswith("RobotNear(")}
            world.state.add("RobotNear(Bar)")

    w.after_action = push_back
    report = obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=w.observe, act=w.act).run()
    assert report["finish"] == "success"
    assert report["replans"] == 0


def test_no_condition_holds_replans_from_the_observed_state(cafe):
    # Once the coffee is on the table, it disappears again and the goal changes meaning: the
    # tree planned from the start has no condition for "coffee gone, robot at the table".
    events = []
    w = SymbolicWorld(cafe)
    goal = "On(Coffee,Table1) & Active(AC)"
    ex = obtea_rs.Executor(cafe, goal, observe=w.observe, act=w.act, on_event=events.append)

    def wipe(world, name):
        if name.startswith("PutDown"):
            world.state = {a for a in world.state if not a.startswith("On(Coffee")}
            world.after_action = None

    w.after_action = wipe
    report = ex.run()
    assert report["finish"] == "success"
    assert events == ex.events
    replans = [e for e in events if e["event"] == "replan" and e["reason"]["kind"] != "initial"]
    assert replans and replans[0]["reason"] == {"kind": "no_condition_holds"}
    # Every replan follows a tree failure on the same tick.
    for r in replans:
        failed = [e for e in events if e["event"] == "tree_failed" and e["tick"] == r["tick"]]
        assert failed and failed[0]["reason"] == r["reason"]
        assert r["latency"] >= 0
    assert report["replans"] == len(replans)
    assert cafe.parse_goal(goal).holds(w.state)


def test_repeated_action_failure_past_the_retry_bound_replans(cafe):
    w = SymbolicWorld(cafe)
    w.fail_next = 3
    ex = obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=w.observe, act=w.act, retry_bound=2)
    report = ex.run()
    assert report["finish"] == "success"
    assert report["action_failures"] == 3
    assert report["replans"] == 1
    failed = [e for e in ex.events if e["event"] == "tree_failed"]
    assert failed[0]["reason"]["kind"] == "action_failed"
    assert failed[0]["reason"]["attempts"] == 3


def test_two_failures_within_the_bound_are_retried(cafe):
    w = SymbolicWorld(cafe)
    w.fail_next = 2
    report = obtea_rs.Executor(
        cafe, "On(Coffee,Table1)", observe=w.observe, act=w.act, retry_bound=2
    ).run()
    assert report["finish"] == "success" and report["replans"] == 0


def test_the_replan_bound_ends_a_run_whose_actions_always_fail(cafe):
    report = obtea_rs.Executor(
        cafe, "On(Coffee,Table1)", observe=lambda: cafe.initial_state, act=lambda a: False,
        retry_bound=0, max_replans=3,
    ).run()
    assert report["finish"] == "replan_limit"
    assert report["replans"] == 3


def test_new_goal_preempts_and_finished_runs_continue(cafe):
    w = SymbolicWorld(cafe)
    ex = obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=w.observe, act=w.act)
    assert ex.step() is None
    ex.set_goal("On(Water,Table2)")
    assert ex.goal == "On(Water,Table2)"
    assert ex.run()["finish"] == "success"
    assert "On(Water,Table2)" in w.state
    assert any(e["event"] == "goal_changed" for e in ex.events)
    assert ex.report()["goal_changes"] == 1
    assert isinstance(ex.tree, obtea_rs.BehaviorTree)
    with pytest.raises(RuntimeError):
        ex.step()
    ex.set_goal("Active(AC)")
    assert ex.run()["finish"] == "success"


def test_callback_exceptions_propagate(cafe):
    def boom():
        raise KeyError("sensor offline")

    ex = obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=boom, act=lambda a: True)
    with pytest.raises(KeyError, match="sensor offline"):
        ex.run()
    ex = obtea_rs.Executor(
        cafe, "On(Coffee,Table1)", observe=lambda: ["NoSuch(Atom)"], act=lambda a: True
    )
    with pytest.raises(ValueError):
        ex.run()
    ex = obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=lambda: cafe.initial_state, act=lambda a: 42)
    with pytest.raises(TypeError):
        ex.run()


def test_bad_arguments(cafe):
    with pytest.raises(TypeError):
        obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=1, act=lambda a: True)
    with pytest.raises(obtea_rs.GoalError):
        obtea_rs.Executor(cafe, "On(Cofee,Table1)", observe=list, act=lambda a: True)
    with pytest.raises(ValueError):
        obtea_rs.Executor(cafe, "On(Coffee,Table1)", observe=list, act=lambda a: True, timeout=-1)
