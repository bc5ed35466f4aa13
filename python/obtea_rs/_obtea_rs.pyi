"""Type stubs of the Rust extension `obtea_rs._obtea_rs` (re-exported by `obtea_rs`).

python/tests/test_stubs.py checks that every public name of the extension is declared here and
listed in `obtea_rs.__all__`. Every class here that holds data pickles (scenarios as their
source document, trees as their `obtea-tree` JSON document); python/tests/test_pickle.py needs a
sample of each.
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

class PddlError(ScenarioError):
    """A PDDL domain or problem cannot be read, is malformed or uses an unsupported construct;
    the message starts with `file:line:col` when the problem has a location."""

    kind: Literal["io", "syntax", "unsupported", "invalid", "limit"]
    """What went wrong (obtea-pddl's `PddlErrorKind`): a file could not be read, malformed
    S-expressions or sections, valid PDDL outside the supported fragment, well-formed but wrong
    (undeclared names, type errors, bad costs), or grounding stopped at a limit (atoms, ground
    actions, the goal's DNF terms)."""
    file: str | None
    """The domain or problem source name the problem is in, when known."""
    line: int | None
    column: int | None

class TreeImportError(ObteaError):
    """A JSON tree document (`BehaviorTree.from_json_document`) cannot be imported."""

    source: str
    """The source name given to `from_json_document`."""
    line: int | None
    """Set for JSON syntax errors (with `column`)."""
    column: int | None
    json_path: str | None
    """Set for content that does not fit the scenario, e.g. `tree.children[1].name`."""

class LlmError(ObteaError):
    """The language-model server could not be used (after the retries, for transport faults)."""

    kind: Literal["transport", "rejected"]
    url: str
    attempts: int
    status: int | None
    """The HTTP status of a rejected request."""
    transcript: list[dict[str, Any]] | None
    """The rounds completed before the failure (None if no request was made)."""

class NoValidGoal(ObteaError):
    """No answer of the model passed the checker within `max_feedback` feedback rounds."""

    rounds: int
    last_answer: str
    last_error: str
    transcript: list[dict[str, Any]]
    """Every round: answer, errors, feedback sent back."""

class NeedsClarification(ObteaError):
    """The instruction names something the scenario lacks, or stays ambiguous: no goal was made.
    Raised by :func:`interpret`, it takes the user's answer: ``e.answer("2")``."""

    question: str
    options: list[str]
    """The closest choices the scenario offers."""
    reason: Literal["unknown_object", "missing_argument", "ambiguous", "no_goal"]
    instruction: str
    """The instruction the question is about (what an answer continues)."""
    def answer(self, answer: str) -> Interpretation:
        """The interpretation once `answer` is given: an option's number ("2") or words ("a
        yogurt"), read by the offline parser (the CLI's dialogue). Returns an Interpretation
        (``source == "parser"``, ``.instruction`` the instruction with the answer in it), or
        raises the next NeedsClarification, answered the same way. Raises ValueError for an
        empty answer or a number no option has."""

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
    @staticmethod
    def from_pddl(
        domain: str | PathLike[str], problem: str | PathLike[str], *, max_dnf_terms: int = 4096
    ) -> tuple[Scenario, Goal]:
        """Grounds a PDDL domain and problem; returns the scenario and the problem's goal.
        The scenario's `default_goal` is the goal's text (set by obtea-pddl, as for the CLI).
        Raises PddlError (located), GoalError."""
    @staticmethod
    def from_pddl_text(
        domain: str,
        problem: str,
        *,
        domain_name: str = "domain.pddl",
        problem_name: str = "problem.pddl",
        max_dnf_terms: int = 4096,
    ) -> tuple[Scenario, Goal]:
        """`from_pddl` for texts; the names are used in error locations."""
    def to_pddl(self, goal: Goal | str | None = None, *, max_dnf_terms: int = 4096) -> tuple[str, str]:
        """`(domain_text, problem_text)` with one parameterless action per ground action; `goal`
        defaults to the scenario's default goal (GoalError if it has none)."""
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
        """Literals evaluated, stopping at each condition's first false literal, over all ticks."""
    @property
    def condition_node_ticks(self) -> int: ...
    @property
    def paper_condition_ticks(self) -> int:
        """Every literal of every condition node ticked (the authors' measure)."""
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
    def to_btcpp(
        self, tree_id: str | None = None, *, goal: Goal | str | None = None, bare_tree: bool = False
    ) -> str:
        """BehaviorTree.CPP v4 XML (ReactiveSequence/ReactiveFallback, one Condition per literal).
        By default under a root that returns SUCCESS only once the goal holds and RUNNING otherwise
        (as `obtea plan --format btcpp`), so `tick_while_running()` with synchronous actions runs
        the tree to its goal: the goal it was planned for, or `goal` (needed for a tree read by
        `from_json_document`, else ValueError). `bare_tree=True`: the tree alone (`--bare-tree`)."""
    def to_dot(self) -> str:
        """Graphviz dot text."""
    def to_json_document(self) -> str:
        """The versioned `obtea-tree` JSON document; `from_json_document` reads it back."""
    @staticmethod
    def from_json_document(scenario: Scenario, text: str, *, source: str = "<string>") -> BehaviorTree:
        """Imports an `obtea-tree` JSON document for `scenario`. Raises TreeImportError."""
    def to_py_trees_module(self) -> str:
        """A py_trees module whose `create_root(check, act)` builds the tree."""
    def to_py_trees(
        self,
        condition_fn: Callable[[str], object],
        action_fn: Callable[[str], ActionReturn | Any],
    ) -> Any:
        """A live py_trees (2.x) root behaviour; `action_fn` may also return a py_trees Status.
        Raises ImportError when py_trees is not installed."""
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
    planner: Literal["obtea", "obtea-astar", "obtea-forward", "bt-expansion"] | None = None,
    compaction_depth: int = 4,
    max_expanded: int | None = 1000000,
    timeout: float | None = None,
    max_memory: int | None = 4096,
    start: StateLike | None = None,
    max_dnf_terms: int = 4096,
) -> PlanResult:
    """Plans an optimal reactive tree; releases the GIL while planning.

    `planner` None (the default) picks by the scenario's source, as `obtea plan` does by its
    input: 'obtea-forward' (the PDDL default) for a scenario read from PDDL (`from_pddl`,
    `from_pddl_text`, or one of those unpickled), 'obtea' for any other.

    Raises GoalSyntaxError / GoalSemanticError / GoalError, UnreachableGoal, LimitReached,
    ValueError (bad planner name, negative timeout, unknown atom in `start`)."""

# ---------------------------------------------------------------- instructions (LLM)

@final
class Interpretation:
    """An instruction's accepted goal and the conversation that led to it."""

    @property
    def goal(self) -> Goal:
        """Checked against the scenario; ready for `plan`."""
    @property
    def rounds(self) -> int:
        """Feedback rounds it took (0: the first answer was accepted)."""
    @property
    def answer(self) -> str:
        """The accepted answer, cleaned of code fences and labels."""
    @property
    def instruction(self) -> str: ...
    @property
    def backend(self) -> str:
        """Server URL and model; never the API key."""
    @property
    def grammar(self) -> bool: ...
    @property
    def transcript(self) -> list[dict[str, Any]]:
        """One dict per answer: round, raw_answer, cleaned, valid, errors, feedback, blacklists,
        finish_reason, attempts, elapsed_s."""
    @property
    def messages(self) -> list[dict[str, str]]:
        """The whole conversation as `{"role", "content"}` dicts."""
    @property
    def source(self) -> Literal["parser", "llm", "parser_fallback"]:
        """Who answered (parser_fallback: hybrid without a usable server)."""
    @property
    def confidence(self) -> float:
        """Share of the instruction's content words the parser used (0-1)."""
    @property
    def warning(self) -> str | None: ...

def interpret(
    scenario: Scenario,
    instruction: str,
    *,
    interpreter: Literal["parser", "llm", "hybrid"] = "hybrid",
    url: str | None = None,
    model: str | None = None,
    max_feedback: int = 5,
    grammar: bool = True,
    shots: int = 5,
    temperature: float = 0.0,
    seed: int | None = None,
    max_tokens: int = 128,
    timeout: float = 60.0,
    retries: int = 3,
    api_key: str | None = None,
) -> Interpretation:
    """Instruction → checked goal: the offline parser, an OpenAI-compatible server with
    reflective feedback and candidate-constrained decoding, or hybrid (default: the parser when
    it accounts for the whole instruction, else the LLM; the parser alone when no server
    answers). Raises NeedsClarification when the instruction names something the scenario
    lacks or stays ambiguous; its ``.answer(text)`` gives the next interpretation.

    `url` / `model` default to $OBTEA_LLM_URL / $OBTEA_LLM_MODEL; the key to `api_key`, else
    $OBTEA_API_KEY or $OPENAI_API_KEY. Releases the GIL. Raises LlmError (server unusable),
    NoValidGoal (no accepted answer), ValueError (bad URL, temperature or timeout)."""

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

# ---------------------------------------------------------------- execution against a live world

class Executor:
    """Runs a goal against a world given by callbacks, replanning from the observed state only
    when the tree cannot continue (no condition holds, or an action failed more than
    `retry_bound` times in a row). The GIL is released while it runs; callbacks take it back.
    An exception raised by a callback stops the run and propagates unchanged.

    Events are dicts: {"event": "tick" | "action_started" | "action_result" | "tree_failed" |
    "replan" | "goal_changed" | "finished", "tick": int, ...}; actions are named; a replan
    carries "reason" ({"kind": "initial" | "no_condition_holds" | "action_failed" |
    "goal_changed"}), "latency" (seconds), "cost" and "expanded"."""

    def __init__(
        self,
        scenario: Scenario,
        goal: Goal | str | None = None,
        *,
        observe: Callable[[], StateLike],
        act: Callable[[str], Status | str | bool | None],
        on_event: Callable[[dict[str, Any]], object] | None = None,
        retry_bound: int = 2,
        max_ticks: int = 10000,
        max_replans: int = 100,
        timeout: float | None = None,
        planner: Literal["obtea", "obtea-astar", "obtea-forward", "bt-expansion"] = "obtea",
        max_expanded: int | None = 1000000,
    ) -> None: ...
    def run(self) -> dict[str, Any]:
        """Runs to the end; returns the report: finish ('success', 'unreachable', 'tick_limit',
        'replan_limit', 'time_limit', 'plan_limit'), ticks, plans, replans, goal_changes,
        actions_done, action_failures, plan_latencies, replan_latencies (seconds)."""
    def step(self) -> str | None:
        """One tick; None while the run goes on, else how it finished (see `run`)."""
    def set_goal(self, goal: Goal | str) -> None:
        """Preempts the running goal; the next step plans for it from the observed state."""
    @property
    def tree(self) -> BehaviorTree | None: ...
    @property
    def goal(self) -> str: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    def report(self) -> dict[str, Any]: ...
