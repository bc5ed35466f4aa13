"""Planning through Python: the 210 RW benchmark goals at their optimal cost, parallel planning,
limits, baselines. Mirrors crates/obtea-planner/tests/btpg_goals.rs."""

import threading

import pytest

import obtea_rs


def test_cafe_loads(cafe):
    assert cafe.name == "cafe"
    assert len(cafe.actions) == 174
    assert len(cafe.atoms) == 306
    assert len(cafe.initial_state) == 13
    pick = cafe.action("PickUp_Coffee")
    assert pick.name == "PickUp(Coffee)" and pick.cost == 2 and pick.schema == "PickUp"
    assert "Holding(Nothing)" in pick.pre and "Holding(Coffee)" in pick.add
    assert "Holding(Nothing)" in pick.delete
    assert [p.name for p in cafe.predicates][:2] == ["RobotNear", "On"]
    assert "Coffee" in cafe.types["Item"]
    assert cafe.initial_state <= set(cafe.atoms)


def test_every_rw_goal_at_the_optimal_cost(cafe, rw):
    for name, g in rw:
        goal = obtea_rs.parse_goal(g.goal, cafe)
        want, after = cafe.execute(g.optimal_actions)
        assert goal.holds(after), f"{name}: reference plan does not reach the goal"
        r = obtea_rs.plan(cafe, goal)
        assert r.cost == want, name
        sim = r.tree.simulate(max_steps=1000)
        assert sim.outcome == "success", name
        assert goal.holds(sim.final_state), name
        assert sim.cost == want, name
        assert min(c for c in r.costs if c is not None) == want


def test_baseline_never_beats_the_optimum(cafe, rw):
    for name, g in rw:
        want, _ = cafe.execute(g.optimal_actions)
        r = obtea_rs.plan(cafe, g.goal, planner="bt-expansion")
        sim = r.tree.simulate()
        assert sim.succeeded, name
        assert sim.cost >= want, name


def test_compaction_never_adds_condition_ticks(cafe, rw):
    for name, g in rw[::7]:
        flat = obtea_rs.plan(cafe, g.goal, compaction_depth=0).tree.simulate()
        comp = obtea_rs.plan(cafe, g.goal, compaction_depth=4).tree.simulate()
        assert flat.actions == comp.actions, name
        assert comp.condition_ticks <= flat.condition_ticks, name


def test_four_threads_plan_the_same_trees_as_serially(cafe, rw):
    goals = [g.goal for _, g in rw]
    serial = [obtea_rs.plan(cafe, g).tree for g in goals]
    results: dict[int, obtea_rs.BehaviorTree] = {}
    errors: list[BaseException] = []
    barrier = threading.Barrier(4)

    def work(k: int) -> None:
        try:
            barrier.wait()
            for i in range(k, len(goals), 4):
                results[i] = obtea_rs.plan(cafe, goals[i]).tree
        except BaseException as e:  # noqa: BLE001 - re-raised below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert len(results) == len(goals)
    for i, tree in enumerate(serial):
        assert results[i] == tree, goals[i]
        assert results[i].to_json() == tree.to_json()


def test_plan_releases_the_gil(cafe):
    """A Python thread keeps running while another thread plans a large goal."""
    goal = "On(Coffee,Table1) & On(Water,Table2) & On(Dessert,Table3) & IsClean(Floor)"
    done = threading.Event()
    counter = 0

    def spin() -> None:
        nonlocal counter
        while not done.is_set():
            counter += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        r = obtea_rs.plan(cafe, goal)
    finally:
        done.set()
        t.join()
    assert r.tree.simulate().succeeded
    assert counter > 0


def test_disjunctive_goal_costs_per_subgoal(cafe):
    r = obtea_rs.plan(cafe, "On(Water,Table2) | On(Yogurt,Table2)")
    assert len(r.subgoals) == 2 and len(r.costs) == 2
    assert r.cost == min(r.costs)
    assert r.tree.root.kind == "fallback"
    assert r.tree.simulate().cost == r.cost
    assert r.stats["expanded"] == r.expanded > 0
    assert r.stats["nodes"] == len(r.tree)


def test_default_goal_and_start_state(cafe):
    r = obtea_rs.plan(cafe, "RobotNear(Bar) & Holding(Nothing)")
    assert r.cost == 0 and r.subgoals[0].status == "already_true"
    start = set(cafe.initial_state) - {"RobotNear(Bar)"} | {"RobotNear(Table1)"}
    r2 = obtea_rs.plan(cafe, "RobotNear(Bar)", start=start)
    assert r2.cost > 0
    assert r2.tree.simulate(start).succeeded


def test_unreachable_subgoals_are_reported(cafe):
    r = obtea_rs.plan(cafe, "On(Chips,CoffeeTable) | On(Chips,Table1)")
    assert [s.status for s in r.subgoals] == ["unreachable", "planned"]
    assert r.costs[0] is None
    with pytest.raises(obtea_rs.UnreachableGoal) as e:
        obtea_rs.plan(cafe, "On(Chips,CoffeeTable)")
    assert "no sub-goal is reachable" in str(e.value)
    assert e.value.subgoals[0].status == "unreachable"
    assert isinstance(e.value, obtea_rs.PlanError) and isinstance(e.value, obtea_rs.ObteaError)


def test_limits(cafe):
    goal = "On(Coffee,Table1) & On(Water,Table2) & On(Dessert,Table3)"
    with pytest.raises(obtea_rs.LimitReached) as e:
        obtea_rs.plan(cafe, goal, max_expanded=10)
    assert e.value.limit == "expanded" and e.value.expanded == 10
    assert "expansion limit reached while planning sub-goal 1 " in str(e.value)
    with pytest.raises(obtea_rs.LimitReached) as e:
        obtea_rs.plan(cafe, goal, timeout=0.0)
    assert e.value.limit == "time"
    with pytest.raises(ValueError):
        obtea_rs.plan(cafe, goal, timeout=-1.0)
    with pytest.raises(ValueError, match="unknown planner"):
        obtea_rs.plan(cafe, goal, planner="astar")


def test_changing_start_states_does_not_mix_up_cached_contexts(cafe, repo):
    fresh = lambda: obtea_rs.Scenario.from_file(repo / "scenarios" / "cafe.toml")  # noqa: E731
    other = set(cafe.initial_state) - {"RobotNear(Bar)"} | {"RobotNear(Table2)"}
    for start in (None, other, None, other):
        a = obtea_rs.plan(cafe, "On(Coffee,Table1)", start=start)
        b = obtea_rs.plan(fresh(), "On(Coffee,Table1)", start=start)
        assert a.tree == b.tree and a.cost == b.cost
