"""obtea_rs: optimal, reactive behavior trees (OBTEA, Chen, Cai et al., IJCAI 2024) from Python.

    >>> import obtea_rs
    >>> sc = obtea_rs.Scenario.from_file("scenarios/cafe.toml")
    >>> r = obtea_rs.plan(sc, "On(Coffee,Table1)")
    >>> r.tree.simulate().cost == r.cost
    True

Trees export to BehaviorTree.CPP (``tree.to_btcpp()``), py_trees (``tree.to_py_trees(check,
act)``), Graphviz and a versioned JSON document; ``Scenario.from_pddl`` reads PDDL; and
``interpret(scenario, instruction)`` turns an instruction into a checked goal through an
OpenAI-compatible LLM server.

Everything is implemented in Rust (the ``obtea_rs._obtea_rs`` extension); this package
re-exports it. Errors are subclasses of :class:`ObteaError`.
"""

from ._obtea_rs import (
    Action,
    BehaviorTree,
    BenchmarkGoal,
    Diagnostic,
    Executor,
    Goal,
    GoalError,
    GoalIssue,
    GoalSemanticError,
    GoalSyntaxError,
    Interpretation,
    LimitReached,
    LlmError,
    NoValidGoal,
    NeedsClarification,
    ObteaError,
    PddlError,
    PlanError,
    PlanResult,
    Predicate,
    RandomProblem,
    RunResult,
    Scenario,
    ScenarioError,
    SimulationResult,
    Status,
    Subgoal,
    TickResult,
    TreeImportError,
    TreeNode,
    UnreachableGoal,
    __version__,
    interpret,
    parse_btpg_goals,
    parse_goal,
    paper_settings,
    parse_instruction_pairs,
    plan,
    random_problems,
)

__all__ = [
    "Action",
    "BehaviorTree",
    "BenchmarkGoal",
    "Diagnostic",
    "Executor",
    "Goal",
    "GoalError",
    "GoalIssue",
    "GoalSemanticError",
    "GoalSyntaxError",
    "Interpretation",
    "LimitReached",
    "LlmError",
    "NoValidGoal",
    "NeedsClarification",
    "ObteaError",
    "PddlError",
    "PlanError",
    "PlanResult",
    "Predicate",
    "RandomProblem",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "SimulationResult",
    "Status",
    "Subgoal",
    "TickResult",
    "TreeImportError",
    "TreeNode",
    "UnreachableGoal",
    "__version__",
    "interpret",
    "paper_settings",
    "parse_btpg_goals",
    "parse_goal",
    "parse_instruction_pairs",
    "plan",
    "random_problems",
]
