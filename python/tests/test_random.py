"""random_problems: the paper's benchmark generator through Python."""

import pytest

import obtea_rs


def test_paper_settings():
    s = obtea_rs.paper_settings()
    assert len(s) == 10 and s[0] == (100, 10, 10, 0, 10)


def test_problems_are_seeded_and_solvable():
    a = obtea_rs.random_problems(20, 10, 10, 2, count=5, seed=3)
    b = obtea_rs.random_problems(20, 10, 10, 2, count=5, seed=3)
    assert [p.seed for p in a] == [p.seed for p in b]
    assert [str(p.goal) for p in a] == [str(p.goal) for p in b]
    tail = obtea_rs.random_problems(20, 10, 10, 2, count=2, seed=3, first=3)
    assert [p.seed for p in tail] == [p.seed for p in a[3:]]
    for p in a:
        assert p.setting == (20, 10, 10, 2, 10)
        assert p.actions == len(p.scenario.actions)
        results = {}
        for name, kw in {"baseline": dict(planner="bt-expansion", compaction_depth=0), "obtea": {}, "obtea_nc": dict(compaction_depth=0)}.items():
            r = obtea_rs.plan(p.scenario, p.goal, start=p.start, **kw)
            sim = r.tree.simulate(p.start, max_steps=500)
            assert sim.succeeded and p.goal.holds(sim.final_state), name
            ticks, cost = r.tree.paper_condition_ticks(p.start)
            assert cost == sim.cost
            assert ticks == sim.paper_condition_ticks >= sim.condition_ticks
            results[name] = (sim.cost, ticks)
        assert results["obtea"][0] <= results["baseline"][0]
        assert results["obtea"][0] == results["obtea_nc"][0]
        assert results["obtea"][1] <= results["obtea_nc"][1]


def test_bad_setting_is_a_value_error():
    with pytest.raises(ValueError, match="must be ≥ the depth"):
        obtea_rs.random_problems(10, 10, 5, 0)
