"""Type stubs of the Rust extension `obtea_rs._obtea_rs` (re-exported by `obtea_rs`).

python/tests/test_stubs.py checks that every public name of the extension is declared here and
listed in `obtea_rs.__all__`.
"""

from collections.abc import Callable, Iterable, Iterator
from os import PathLike
from typing import Any, ClassVar, Literal, final

__version__: str

StateLike = Iterable[str]
"""A state: the atom names that are true (`On(Coffee,Table3)` or `On_Coffee_Table3`)."""

# ---------------------------------------------------------------- errors

class ObteaError(Exception):
    """Base class of every error raised by obtea_rs."""

class ScenarioError(ObteaError):
    """A scenario cannot be read or is invalid; the message is what `obtea check` prints."""

    diagnostics: list[Diagnostic]
    """Every problem with its file:line:column (empty for I/O and builder errors)."""
    path: str | None
    """Set when the file could not be read."""

class GoalError(ObteaError):
    """A goal cannot be planned for (raised itself for contradictory goals and DNF blow-ups)."""

    text: str
    issues: list[GoalIssue]
    column: int
    """1-based column of the first issue."""
    offset: int
    """Byte offset of the first issue."""

class GoalSyntaxError(GoalError):
    """The goal text is not a well-formed formula."""

class GoalSemanticError(GoalError):
    """The goal names unknown predicates or objects, or has wrong arities or argument types."""

class PlanError(ObteaError):
    """Planning failed."""

class UnreachableGoal(PlanError):
    """No sub-goal is reachable from the start state."""

    subgoals: list[Subgoal]

class LimitReached(PlanError):
    """An expansion, time or memory limit was hit before a tree was found."""

    limit: Literal["expanded", "time", "memory"]
    subgoal: int
    expanded: int
    explored: int
    elapsed: float
    """Seconds."""

@final
class Diagnostic:
    """A problem in a scenario file."""

    @property
    def file(self) -> str: ...
    @property
    def line(self) -> int: ...
    @property
    def column(self) -> int: ...
    @property
    def message(self) -> str: ...
    @property
    def location(self) -> str:
        """`file:line:col`."""

@final
class GoalIssue:
    """One located problem of a goal text."""

    @property
    def offset(self) -> int: ...
    @property
    def column(self) -> int: ...
    @property
    def kind(
        self,
    ) -> Literal["syntax", "unknown_predicate", "unknown_object", "wrong_arity", "wrong_type", "other"]: ...
    @property
    def message(self) -> str: ...
    @property
    def suggestion(self) -> str | None: ...

# ---------------------------------------------------------------- scenarios and goals

@final
class Predicate:
    @property
    def name(self) -> str: ...
    @property
    def params(self) -> list[str]:
        """Parameter type names."""

@final
class Action:
    """A ground action."""

    @property
    def name(self) -> str:
        """E.g. `PickUp(Coffee)`."""
    @property
    def schema(self) -> str:
        """The action predicate, e.g. `PickUp`."""
    @property
    def args(self) -> list[str]: ...
    @property
    def pre(self) -> list[str]:
        """Precondition literals; negated ones start with `~`."""
    @property
    def add(self) -> list[str]: ...
    @property
    def delete(self) -> list[str]: ...
    @property
    def cost(self) -> int: ...

@final
class Scenario:
    """A validated, grounded scenario. Immutable; safe to share between threads."""

    @staticmethod
    def from_file(path: str | PathLike[str]) -> Scenario:
        """Reads and validates a scenario TOML file. Raises ScenarioError."""
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Scenario:
        """Validates scenario TOML text; `name` is used in locations. Raises ScenarioError."""
    @staticmethod
    def build(
        name: str,
        types: Iterable[tuple[str, Iterable[str]]],
        predicates: Iterable[tuple[str, Iterable[str]]],
        actions: Iterable[tuple[str, Iterable[str], Iterable[str], Iterable[str], int]],
        initial: Iterable[str] = ...,
        default_goal: str | None = None,
    ) -> Scenario:
        """Builds a scenario in code; `actions` are `(name, pre, add, delete, cost)`."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def default_goal(self) -> str | None: ...
    @property
    def objects(self) -> list[str]: ...
    @property
    def types(self) -> dict[str, list[str]]: ...
    @property
    def predicates(self) -> list[Predicate]: ...
    @property
    def atoms(self) -> list[str]: ...
    @property
    def actions(self) -> list[Action]: ...
    @property
    def action_schemas(self) -> list[tuple[str, int]]: ...
    @property
    def initial_state(self) -> frozenset[str]: ...
    @property
    def aliases(self) -> list[tuple[str, str]]: ...
    @property
    def examples(self) -> list[tuple[str, str]]: ...
    def action(self, name: str) -> Action:
        """Looks up `PickUp(Coffee)` or `PickUp_Coffee`. Raises KeyError."""
    def state(self, atoms: StateLike) -> frozenset[str]:
        """Validates atom names (ValueError on unknown ones) and canonicalises them."""
    def parse_goal(self, text: str, *, max_dnf_terms: int = 4096) -> Goal: ...
    def execute(self, actions: Iterable[str], state: StateLike | None = None) -> tuple[int, frozenset[str]]:
        """Runs actions from `state` (default: initial); returns (cost, final state)."""

@final
class Goal:
    """A goal formula; checked against a scenario when parsed with one."""

    @property
    def text(self) -> str: ...
    @property
    def scenario(self) -> Scenario | None: ...
    def dnf(self) -> list[list[str]]:
        """Sub-goals: a list of terms, each a list of literals (`~` for negated)."""
    def atoms(self) -> list[str]: ...
    def holds(self, state: StateLike) -> bool: ...

def parse_goal(text: str, scenario: Scenario | None = None, *, max_dnf_terms: int = 4096) -> Goal:
    """Parses (and, with a scenario, checks) a goal. Raises GoalSyntaxError, GoalSemanticError, GoalError."""

@final
class BenchmarkGoal:
    """One BTPG benchmark item."""

    @property
    def id(self) -> int: ...
    @property
    def goal(self) -> str: ...
    @property
    def optimal_actions(self) -> list[str]: ...
    @property
    def line(self) -> int: ...

def parse_btpg_goals(text: str) -> list[BenchmarkGoal]:
    """Parses the text of a BTPG `*_processed_data.txt` file. Raises ValueError."""

def parse_instruction_pairs(text: str) -> list[tuple[str, str]]:
    """Parses LLM-OBTEA `Instruction:`/`Goal:` blocks into (instruction, goal) pairs."""

# ---------------------------------------------------------------- trees

@final
class Status:
    SUCCESS: ClassVar[Status]
    FAILURE: ClassVar[Status]
    RUNNING: ClassVar[Status]
    def __int__(self) -> int: ...

@final
class TreeNode:
    @property
    def kind(self) -> Literal["condition", "action", "sequence", "fallback", "inverter"]: ...
    @property
    def depth(self) -> int: ...
    @property
    def literals(self) -> list[str]: ...
    @property
    def action(self) -> str | None: ...
    @property
    def cost(self) -> int | None: ...
    @property
    def children(self) -> list[TreeNode]: ...

@final
class TickResult:
    @property
    def status(self) -> Status: ...
    @property
    def action(self) -> str | None: ...
    @property
    def state(self) -> frozenset[str]: ...
    @property
    def condition_ticks(self) -> int: ...
    @property
    def inapplicable(self) -> str | None: ...

@final
class SimulationResult:
    @property
    def outcome(self) -> Literal["success", "failure", "step_limit"]: ...
    @property
    def succeeded(self) -> bool: ...
    @property
    def actions(self) -> list[str]: ...
    @property
    def cost(self) -> int: ...
    @property
    def ticks(self) -> int: ...
    @property
    def condition_ticks(self) -> int:
        """Literals evaluated over all condition nodes and ticks (the paper's measure)."""
    @property
    def condition_node_ticks(self) -> int: ...
    @property
    def action_ticks(self) -> int: ...
    @property
    def final_state(self) -> frozenset[str]: ...
    @property
    def inapplicable(self) -> str | None: ...

@final
class RunResult:
    @property
    def status(self) -> Status: ...
    @property
    def ticks(self) -> int: ...
    @property
    def condition_ticks(self) -> int: ...
    @property
    def condition_node_ticks(self) -> int: ...
    @property
    def action_ticks(self) -> int: ...
    @property
    def actions(self) -> list[str]: ...

ActionReturn = Status | Literal["success", "failure", "running"] | bool | None

@final
class BehaviorTree:
    """A behavior tree; iterating yields its nodes in pre-order."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def root(self) -> TreeNode: ...
    @property
    def size(self) -> dict[str, int]:
        """nodes, conditions, literals, actions, depth."""
    def tick(self, state: StateLike | None = None) -> TickResult: ...
    def simulate(self, state: StateLike | None = None, *, max_steps: int = 10000) -> SimulationResult: ...
    def paper_condition_ticks(self, state: StateLike | None = None, *, max_steps: int = 500) -> tuple[int, int]:
        """The authors' measure: all literals of every condition node ticked; returns (ticks, cost)."""
    def tick_with(
        self,
        condition_fn: Callable[[str], object],
        action_fn: Callable[[str], ActionReturn],
        *,
        max_ticks: int = 10000,
    ) -> RunResult: ...
    def to_json(self, *, indent: int | None = None) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_text(self) -> str: ...
    def nodes(self) -> list[TreeNode]: ...
    def __iter__(self) -> Iterator[TreeNode]: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

# ---------------------------------------------------------------- planning

@final
class Subgoal:
    @property
    def index(self) -> int: ...
    @property
    def goal(self) -> str: ...
    @property
    def literals(self) -> list[str]: ...
    @property
    def status(self) -> Literal["already_true", "planned", "unreachable"]: ...
    @property
    def cost(self) -> int | None: ...
    @property
    def path(self) -> list[str]: ...
    @property
    def expanded(self) -> int: ...
    @property
    def explored(self) -> int: ...
    @property
    def time(self) -> float: ...

@final
class PlanResult:
    @property
    def tree(self) -> BehaviorTree: ...
    @property
    def goal(self) -> Goal: ...
    @property
    def cost(self) -> int: ...
    @property
    def costs(self) -> list[int | None]: ...
    @property
    def subgoals(self) -> list[Subgoal]: ...
    @property
    def planner(self) -> str: ...
    @property
    def compaction_depth(self) -> int: ...
    @property
    def expanded(self) -> int: ...
    @property
    def explored(self) -> int: ...
    @property
    def time(self) -> float:
        """Seconds spent in the planner."""
    @property
    def stats(self) -> dict[str, float]: ...

def plan(
    scenario: Scenario,
    goal: Goal | str | None = None,
    *,
    planner: Literal["obtea", "obtea-astar", "bt-expansion"] = "obtea",
    compaction_depth: int = 4,
    max_expanded: int | None = 1000000,
    timeout: float | None = None,
    max_memory: int | None = 4294967296,
    start: StateLike | None = None,
    max_dnf_terms: int = 4096,
) -> PlanResult:
    """Plans an optimal reactive tree; releases the GIL while planning.

    Raises GoalSyntaxError / GoalSemanticError / GoalError, UnreachableGoal, LimitReached,
    ValueError (bad planner name, negative timeout, unknown atom in `start`)."""

# ---------------------------------------------------------------- random benchmark problems

@final
class RandomProblem:
    """A generated problem of the paper's random experiment."""

    @property
    def scenario(self) -> Scenario: ...
    @property
    def goal(self) -> Goal: ...
    @property
    def start(self) -> frozenset[str]: ...
    @property
    def seed(self) -> int: ...
    @property
    def setting(self) -> tuple[int, int, int, int, int]:
        """(objects, cond_predicates, action_predicates, max_action_copies, depth)."""
    @property
    def literals(self) -> int: ...
    @property
    def reached_states(self) -> int: ...
    @property
    def distinct_states(self) -> int: ...
    @property
    def actions(self) -> int: ...
    @property
    def action_predicates(self) -> int: ...

def random_problems(
    objects: int = 100,
    cond_predicates: int = 10,
    action_predicates: int = 10,
    max_action_copies: int = 0,
    *,
    depth: int = 10,
    count: int = 1,
    seed: int = 0,
    first: int = 0,
) -> list[RandomProblem]:
    """Problems `first .. first+count` of the seeded batch of one setting (|O|, |Pc|, |Pa|, MAC).

    Large settings take ~150 MB per problem: generate them a few at a time. Raises ValueError
    on a bad setting."""

def paper_settings() -> list[tuple[int, int, int, int, int]]:
    """The ten settings of the paper's table: (objects, cond_predicates, action_predicates, max_action_copies, depth)."""
