"""obtea's optimal cost equals Fast Downward's (A* + LM-cut, through unified-planning and
up-fast-downward) on the PDDL domains in tests/pddl and on café problems exported with
`obtea export-pddl`; obtea's tree reaches the goal in simulation. Malformed PDDL gives a located
error, never a crash."""

import json
import re

import pytest
import unified_planning as up  # required: a missing package fails the run
from unified_planning.io import PDDLReader
from unified_planning.model.metrics import MinimizeActionCosts
from unified_planning.shortcuts import OneshotPlanner
import up_fast_downward  # noqa: F401  required (the fast-downward-opt engine)

from conftest import CAFE, REPO, run_obtea

up.shortcuts.get_environment().credits_stream = None
PDDL = REPO / "tests" / "pddl"
DOMAINS = ["blocksworld", "gripper", "logistics", "lights", "travel"]
CAFE_GOALS = [
    "On_Coffee_Table1",
    "Low_ACTemperature & RobotNear_CoffeeStation",
    "Exists_Water & IsClean_Floor & Active_HallLight",
    "On(Coffee,Table1) & ~Active(AC)",
    "Holding(Dessert) | On(Yogurt,Bar)",
]


def plan_cost(problem, plan):
    """The plan's cost under the problem's metric (unit costs without one)."""
    if not problem.quality_metrics:
        return len(plan.actions)
    (metric,) = problem.quality_metrics
    assert isinstance(metric, MinimizeActionCosts)
    em = problem.environment.expression_manager
    total = 0
    for ai in plan.actions:
        e = metric.get_action_cost(ai.action)
        if e is None:
            continue
        e = e.substitute({em.ParameterExp(p): v for p, v in zip(ai.action.parameters, ai.actual_parameters)})
        if e.is_fluent_exp():
            e = problem.initial_value(e)
        total += e.simplify().constant_value()
    return total


def fast_downward_cost(domain, problem_file, grounded=False):
    problem = PDDLReader().parse_problem(str(domain), str(problem_file))
    with OneshotPlanner(name="fast-downward-opt") as planner:
        if grounded:
            # Our export has one 0-ary action per ground action: skip the translator's invariant
            # synthesis (8-30 s per call otherwise; same plans). The engine stays fast-downward-opt
            # (A* + LM-cut); up-fast-downward keeps translator options in this attribute.
            assert hasattr(planner, "_fd_translate_options")
            planner._fd_translate_options = ["--invariant-generation-max-candidates", "0"]
        res = planner.solve(problem)
    st = up.engines.PlanGenerationResultStatus
    # Without a metric UP calls the plan "satisficing" even from A* + LM-cut (admissible: the plan
    # is length-optimal); with the total-cost metric it must say optimal.
    allowed = {st.SOLVED_OPTIMALLY} if problem.quality_metrics else {st.SOLVED_OPTIMALLY, st.SOLVED_SATISFICING}
    assert res.status in allowed, res.status
    return plan_cost(problem, res.plan)


def obtea_cost(domain, problem_file):
    out = json.loads(run_obtea("plan", "--domain", domain, "--problem", problem_file, "--format", "json", "--simulate").stdout)
    assert out["simulation"]["outcome"] == "success"
    assert out["simulation"]["cost"] == out["cost"]
    return out["cost"]


@pytest.mark.parametrize("name", DOMAINS)
def test_pddl_domains_match_fast_downward(name):
    domain = PDDL / f"{name}-domain.pddl"
    problems = sorted(PDDL.glob(f"{name}-p*.pddl"))
    assert problems
    for p in problems:
        assert obtea_cost(domain, p) == fast_downward_cost(domain, p), p.name


@pytest.mark.parametrize("goal", CAFE_GOALS)
def test_cafe_export_pddl_matches_fast_downward(goal, tmp_path):
    run_obtea("export-pddl", CAFE, "--goal", goal, "--out-dir", tmp_path)
    domain, problem = tmp_path / "cafe-domain.pddl", tmp_path / "cafe-problem.pddl"
    direct = json.loads(run_obtea("plan", CAFE, "--goal", goal, "--format", "json").stdout)["cost"]
    assert obtea_cost(domain, problem) == direct == fast_downward_cost(domain, problem, grounded=True)


def test_requirements_cover_the_issue():
    reqs = {n: (PDDL / f"{n}-domain.pddl").read_text() for n in DOMAINS}
    assert ":negative-preconditions" in reqs["lights"]
    assert ":action-costs" in reqs["travel"] and "(road-length ?a ?b)" in reqs["travel"]
    assert "(:constants" in reqs["lights"]
    assert "(or " in (PDDL / "lights-p1.pddl").read_text()


# (text, pattern of the error, exit code): 3 for invalid input, 11 for valid PDDL beyond the
# supported fragment.
MALFORMED = [
    ("(define (domain d) (:requirements :strips :conditional-effects :fluents))", r"d\.pddl:1:\d+: unsupported requirement :fluents", 11),
    ("(define (domain d)\n  (:predicates (p ?x))\n  (:action a :parameters (?x) :precondition (p ?y) :effect (p ?x))", r"d\.pddl:\d+:\d+: ", 3),
    ("(define (domain lights) (:types lamp) (:constants main - lamp)\n  (:action a :parameters () :effect (and (p))))", r"\.pddl:\d+:\d+: unknown predicate `", 3),
    ("(define (domain d) (:action a :parameters (?x) :precondition (q ?y) :effect (p ?x)))", r"d\.pddl:1:\d+: ", 3),
    # forall/when are imported since the ADL support; a durative action is still beyond it.
    ("(define (domain lights) (:durative-action a))", r"d\.pddl:1:\d+: `:durative-action` is not supported", 11),
    ("", r"d\.pddl:1:1: empty input", 3),
    ("(define (domain d)) )", r"d\.pddl:1:\d+: unbalanced", 3),
    ("(" * 5000, r"d\.pddl:1:\d+: ", 3),
]


@pytest.mark.parametrize("text,pattern,code", MALFORMED)
def test_malformed_pddl_gives_located_errors(text, pattern, code, tmp_path):
    d = tmp_path / "d.pddl"
    d.write_text(text)
    p = run_obtea("plan", "--domain", d, "--problem", PDDL / "lights-p1.pddl", check=False)
    assert p.returncode == code, p.stderr
    assert re.search(pattern, p.stderr), p.stderr
    assert "panicked" not in p.stderr


def test_unknown_domain_name_and_missing_goal(tmp_path):
    prob = tmp_path / "p.pddl"
    prob.write_text("(define (problem x) (:domain lights) (:objects a - lamp) (:init))")
    p = run_obtea("plan", "--domain", PDDL / "lights-domain.pddl", "--problem", prob, check=False)
    assert p.returncode == 3 and "no `(:goal" in p.stderr
    prob.write_text("(define (problem x) (:domain other) (:goal (lit main)))")
    p = run_obtea("plan", "--domain", PDDL / "lights-domain.pddl", "--problem", prob, check=False)
    assert p.returncode == 3 and "domain `other`" in p.stderr
