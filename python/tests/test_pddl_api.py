"""PDDL from Python: the test domains import and plan at their optimal costs (the values
crates/obtea-pddl checks, confirmed by Fast Downward in tests/python/test_fast_downward.py),
the café round-trips through PDDL, and malformed inputs raise located PddlErrors."""

import pytest

import obtea_rs

# Optimal plan costs of tests/pddl/<name>-p1.pddl.
COSTS = {"blocksworld": 6, "gripper": 9, "logistics": 7, "lights": 6, "travel": 8}


@pytest.mark.parametrize("name,cost", sorted(COSTS.items()))
def test_from_pddl_plans_at_the_optimal_cost(repo, name, cost):
    d = repo / "tests" / "pddl"
    sc, goal = obtea_rs.Scenario.from_pddl(d / f"{name}-domain.pddl", d / f"{name}-p1.pddl")
    assert isinstance(sc, obtea_rs.Scenario) and isinstance(goal, obtea_rs.Goal)
    assert goal.scenario is not None
    r = obtea_rs.plan(sc, goal)
    assert r.cost == cost
    sim = r.tree.simulate()
    assert sim.succeeded and sim.cost == cost and goal.holds(sim.final_state)
    # The default goal is the problem's (set by obtea-pddl), also with PDDL's `-` in names.
    assert sc.default_goal == goal.text
    assert obtea_rs.plan(sc).cost == cost
    if name == "lights":
        assert "breaker-on" in str(goal)


def test_from_pddl_text_matches_from_pddl(repo):
    d = repo / "tests" / "pddl"
    dt, pt = (d / "travel-domain.pddl").read_text(), (d / "travel-p1.pddl").read_text()
    sc, goal = obtea_rs.Scenario.from_pddl_text(dt, pt)
    sc2, goal2 = obtea_rs.Scenario.from_pddl(d / "travel-domain.pddl", d / "travel-p1.pddl")
    assert sc.atoms == sc2.atoms and [a.name for a in sc.actions] == [a.name for a in sc2.actions]
    assert goal.dnf() == goal2.dnf()


@pytest.mark.parametrize(
    "goal", ["On(Coffee,Table1)", "On(Coffee,Table1) & ~Active(AC)", "Holding(Dessert) | On(Yogurt,Bar)"]
)
def test_cafe_to_pddl_and_back(cafe, goal):
    domain, problem = cafe.to_pddl(goal)
    assert domain.lstrip().startswith(("(define", ";")) and "(:action" in domain
    assert "(:goal" in problem
    sc, g = obtea_rs.Scenario.from_pddl_text(domain, problem)
    assert len(sc.actions) == len(cafe.actions)
    assert obtea_rs.plan(sc, g).cost == obtea_rs.plan(cafe, goal).cost
    # A Goal object works as well as text.
    assert cafe.to_pddl(cafe.parse_goal(goal)) == (domain, problem)


def test_to_pddl_needs_a_goal():
    sc = obtea_rs.Scenario.build("t", [("x", ["a"])], [("P", ["x"])], [("Do", [], ["P(a)"], [], 1)])
    with pytest.raises(obtea_rs.GoalError, match="no goal"):
        sc.to_pddl()
    with pytest.raises(obtea_rs.GoalSemanticError):
        sc.to_pddl("Q(a)")


def test_pddl_errors_are_located():
    with pytest.raises(obtea_rs.PddlError) as e:
        obtea_rs.Scenario.from_pddl_text(
            "(define (domain d) (:requirements :strips :fluents))", "(define (problem p) (:domain d))", domain_name="d.pddl"
        )
    err = e.value
    assert isinstance(err, obtea_rs.ScenarioError) and isinstance(err, obtea_rs.ObteaError)
    assert (err.file, err.line, err.column) == ("d.pddl", 1, 43)
    assert str(err).startswith("d.pddl:1:43: unsupported requirement")
    [diag] = err.diagnostics
    assert diag.location == "d.pddl:1:43" and ":fluents" in diag.message
    assert err.path is None
    assert err.kind == "unsupported"

    with pytest.raises(obtea_rs.PddlError) as e:
        obtea_rs.Scenario.from_pddl_text("(define (domain d)", "", domain_name="d.pddl")
    assert (e.value.line, e.value.column) == (1, 1) and "never closed" in str(e.value)
    assert e.value.kind == "syntax"


def test_pddl_grounding_error_names_the_problem_file(repo):
    dt = (repo / "tests" / "pddl" / "travel-domain.pddl").read_text()
    with pytest.raises(obtea_rs.PddlError, match="unknown object or constant `b`") as e:
        obtea_rs.Scenario.from_pddl_text(
            dt, "(define (problem x) (:domain travel) (:objects a - city) (:goal (at b)))", problem_name="p.pddl"
        )
    assert e.value.file == "p.pddl" and e.value.line == 1
    assert e.value.kind == "invalid"


def test_pddl_goal_over_the_dnf_cap_is_planned_as_a_formula(repo):
    """A goal whose DNF exceeds the cap is planned as a formula at import: the scenario holds
    the optimal plan's steps and its goal is the conjunction that plan reaches, which implies
    the problem's goal; the cost is the one found with the DNF written out."""
    d = repo / "tests" / "pddl"
    dt, pt = (d / "lights-domain.pddl").read_text(), (d / "lights-p1.pddl").read_text()
    whole, _ = obtea_rs.Scenario.from_pddl_text(dt, pt, max_dnf_terms=2)  # its goal has two terms
    sc, goal = obtea_rs.Scenario.from_pddl_text(dt, pt, max_dnf_terms=1)
    assert "planned as a formula" in sc.description
    assert "|" not in goal.text and "lit(main)" in goal.text and "~lit(desk)" in goal.text
    assert obtea_rs.plan(sc, goal).cost == obtea_rs.plan(whole).cost
    # Another goal would look unreachable on a scenario holding one plan: refused instead.
    with pytest.raises(obtea_rs.GoalError, match="holds only the steps of the plan"):
        obtea_rs.plan(sc, "lit(main)")


def test_pddl_error_kind_survives_pickling():
    import pickle

    with pytest.raises(obtea_rs.PddlError) as e:
        obtea_rs.Scenario.from_pddl_text("(define (domain d)", "")
    again = pickle.loads(pickle.dumps(e.value))
    assert type(again) is obtea_rs.PddlError and again.kind == "syntax" and again.line == 1


def test_plan_defaults_to_the_pddl_planner_on_pddl_input(repo, cafe):
    """As `obtea plan --domain/--problem`: obtea-forward for a PDDL scenario (also after a
    pickle round trip), obtea for a TOML one; an explicit planner always wins."""
    import pickle

    d = repo / "tests" / "pddl"
    sc, goal = obtea_rs.Scenario.from_pddl(d / "travel-domain.pddl", d / "travel-p1.pddl")
    assert obtea_rs.plan(sc, goal).planner == "obtea-forward"
    assert obtea_rs.plan(sc).planner == "obtea-forward"
    assert obtea_rs.plan(pickle.loads(pickle.dumps(sc))).planner == "obtea-forward"
    assert obtea_rs.plan(sc, goal.text, planner="obtea").planner == "obtea"
    assert obtea_rs.plan(sc, planner=None).cost == obtea_rs.plan(sc, planner="obtea").cost == COSTS["travel"]
    assert obtea_rs.plan(cafe, "On(Coffee,Table1)").planner == "obtea"
    assert obtea_rs.plan(pickle.loads(pickle.dumps(cafe)), "On(Coffee,Table1)").planner == "obtea"
    built = obtea_rs.Scenario.build("t", [("x", ["a"])], [("P", ["x"])], [("Do", [], ["P(a)"], [], 1)])
    assert obtea_rs.plan(built, "P(a)").planner == "obtea"


def test_missing_pddl_file(tmp_path, repo):
    missing = tmp_path / "nope.pddl"
    with pytest.raises(obtea_rs.PddlError, match="cannot read") as e:
        obtea_rs.Scenario.from_pddl(repo / "tests" / "pddl" / "travel-domain.pddl", missing)
    assert str(e.value.path) == str(missing) and e.value.diagnostics == [] and e.value.line is None
    assert e.value.kind == "io"
