"""Planning goal sets and interpreting instruction datasets on several cores or a Ray cluster.

    >>> from obtea_rs import Scenario, parallel
    >>> cafe = Scenario.from_file("scenarios/cafe.toml")
    >>> for r in parallel.plan_goals(cafe, ["On(Coffee,Table1)", "On(Water,Table2)"], backend="process"):
    ...     print(r.index, r.value.cost if r.ok else r.error)

One API, three backends:

- ``"serial"``: in this process, one item after the other (the reference; no start-up cost).
- ``"process"``: a local process pool (:mod:`concurrent.futures`, ``spawn`` start method), for
  one machine. No extra dependency.
- ``"ray"``: Ray actors (:mod:`obtea_rs.ray`; ``pip install 'obtea-rs[ray]'``), for a cluster;
  on one machine it behaves like the process pool with Ray's start-up cost on top.

Every worker receives the scenarios once, as their source documents (see pickling in the
README), grounds them once and keeps them (with the planner's precomputation for the start
state) for all its items: the batch state lives in the worker. Items travel in chunks
(``chunk_size`` items each; by default, for a sized input, the first chunks hold half of a
worker's share and later ones shrink, down to an eighth of that, so per-call overheads are paid
rarely and the workers still finish together) and results come back as :class:`ItemResult` records, in submission
order (``ordered=True``) or as they finish. A failing item gives an :class:`ItemError` record
and the run goes on. A worker that dies (killed, out of memory) loses nothing: the chunks it
held are submitted again, item by item, and each item is reported exactly once. Items in
flight at a death run alone afterwards (a broken process pool or a dead actor also fails the
work queued with it), to tell which one it was; an item whose worker died ``max_attempts``
times while it ran alone is given up with an error record of type ``"WorkerLost"``. A death
shared with other items charges none of them, so an innocent neighbour is never given up for
the item that killed its worker.

Work is described by a *task*, a picklable object with ``setup(scenarios, worker) -> state``
(run once per worker; ``worker`` is its index) and ``run(state, item) -> value``;
:class:`PlanTask` and :class:`InterpretTask` are the built-in ones, :func:`map_items` runs any.
"""

from __future__ import annotations

import collections
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import obtea_rs

from ._obtea_rs import _plan_for_transfer
from ._workers import (  # noqa: F401 - part of this module's API
    ItemError,
    ItemResult,
    Lost,
    Pool,
    ProcessPool,
    SerialPool,
    Task,
    WorkerStartError,
    WorkerState,
    default_chunk_size,
    drive,
    progress_bar,
)

BACKENDS = ("serial", "process", "ray")

__all__ = [
    "BACKENDS", "InterpretRecord", "InterpretTask", "ItemError", "ItemResult", "Lost", "PlanRecord",
    "PlanTask", "Task", "WorkerPool", "WorkerStartError", "WorkerState", "interpret_instructions", "map_items", "plan_goals",
]


# ---------------------------------------------------------------- records of the built-in tasks


@dataclass(frozen=True)
class PlanRecord:
    """What planning one goal gave (a compact, picklable summary of a PlanResult)."""

    scenario: str
    goal: str
    cost: int
    costs: list[int | None]
    time: float
    """Seconds spent in the planner."""
    expanded: int
    explored: int
    nodes: int
    tree: str | None = None
    """The tree as an ``obtea-tree`` JSON document, when the task keeps trees."""


@dataclass(frozen=True)
class InterpretRecord:
    """The accepted goal of one instruction (a compact summary of an Interpretation)."""

    scenario: str
    instruction: str
    goal: str
    dnf: list[list[str]]
    rounds: int
    answer: str
    backend: str
    elapsed: float
    """Seconds the model took over all rounds."""


# ---------------------------------------------------------------- tasks


@dataclass
class PlanTask:
    """Items are ``(scenario_key, goal)``; values are PlanRecords (or the PlanResult itself
    with ``full=True``: it pickles with its scenario document). A full result is made in its
    wire form (its tree and goal encoded right after planning and decoded when first asked
    for, as after unpickling), so sending it to the driver copies bytes."""

    options: dict[str, Any] = field(default_factory=dict)
    """Keyword arguments of :func:`obtea_rs.plan`."""
    keep_trees: bool = False
    full: bool = False

    def setup(self, scenarios, worker):
        return scenarios

    def run(self, scenarios, item):
        key, goal = item
        sc = scenarios[key]
        if self.full:
            return _plan_for_transfer(sc, goal, **self.options)
        r = obtea_rs.plan(sc, goal, **self.options)
        return PlanRecord(
            scenario=key,
            goal=r.goal.text,
            cost=r.cost,
            costs=list(r.costs),
            time=r.time,
            expanded=r.expanded,
            explored=r.explored,
            nodes=r.tree.size["nodes"],
            tree=r.tree.to_json_document() if self.keep_trees else None,
        )


@dataclass
class InterpretTask:
    """Items are ``(scenario_key, instruction)``; values are InterpretRecords. Worker ``i``
    talks to ``urls[i % len(urls)]`` (None: obtea-llm's default, ``$OBTEA_LLM_URL``)."""

    urls: list[str | None] = field(default_factory=lambda: [None])
    options: dict[str, Any] = field(default_factory=dict)
    """Keyword arguments of :func:`obtea_rs.interpret` (not ``url``)."""

    def setup(self, scenarios, worker):
        return scenarios, self.urls[worker % len(self.urls)]

    def run(self, state, item):
        scenarios, url = state
        key, instruction = item
        it = obtea_rs.interpret(scenarios[key], instruction, url=url, **self.options)
        return InterpretRecord(
            scenario=key,
            instruction=instruction,
            goal=str(it.goal),
            dnf=it.goal.dnf(),
            rounds=it.rounds,
            answer=it.answer,
            backend=it.backend,
            elapsed=sum(r.get("elapsed_s", 0.0) for r in it.transcript),
        )


def make_pool(backend: str, scenarios: dict[str, obtea_rs.Scenario], workers: int | None, **options) -> Pool:
    if backend == "serial":
        return SerialPool(scenarios)
    if backend == "process":
        return ProcessPool(scenarios, workers, options.get("mp_context"))
    if backend == "ray":
        from ._ray_pool import RayPool

        return RayPool(scenarios, workers, address=options.get("ray_address"), actor_options=options.get("actor_options"))
    raise ValueError(f"unknown backend {backend!r}: use one of {', '.join(BACKENDS)}")


class WorkerPool:
    """Workers that hold `scenarios` (one Scenario, or a mapping of keys to scenarios) and serve
    any number of runs: the scenarios are grounded once per worker for all of them.

        with parallel.WorkerPool({"cafe": cafe, "vh": vh}, backend="ray") as pool:
            records = [r.value for r in pool.plan_goals(pairs)]       # (key, goal) pairs
            more = [r.value for r in pool.plan_goals(goals, scenario="vh")]

    `backend` is "serial", "process" or "ray"; `workers` defaults to the CPU count (process) or
    the cluster's CPUs (ray). Backend options: ``mp_context`` (process), ``ray_address`` and
    ``actor_options`` (ray, see obtea_rs.ray)."""

    def __init__(
        self,
        scenarios: obtea_rs.Scenario | Mapping[str, obtea_rs.Scenario],
        *,
        backend: str = "process",
        workers: int | None = None,
        **options: Any,
    ):
        if isinstance(scenarios, obtea_rs.Scenario):
            self._single: str | None = scenarios.name
            scenarios = {scenarios.name: scenarios}
        else:
            self._single = None
        self.scenarios = dict(scenarios)
        self.backend = backend
        self._pool = make_pool(backend, self.scenarios, workers, **options)

    @property
    def workers(self) -> int:
        return self._pool.workers

    def map(
        self,
        task: Task,
        items: Iterable[Any],
        *,
        chunk_size: int | None = None,
        ordered: bool = True,
        max_attempts: int = 3,
        progress: Any = False,
        desc: str = "items",
    ) -> Iterator[ItemResult]:
        """Runs `task` over `items`; one ItemResult per item (see the module docs). `progress`:
        True for a tqdm bar on stderr (when tqdm is installed), or a tqdm-like object."""
        n = len(items) if isinstance(items, collections.abc.Sized) else None
        size = chunk_size or default_chunk_size(n, self.workers)
        bar = progress_bar(progress, n, desc)
        # A chunk size the caller chose is kept; the default one shrinks at the end of a sized input.
        total = n if chunk_size is None else None
        return drive(
            self._pool, task, items, chunk_size=size, ordered=ordered, max_attempts=max_attempts, progress=bar, close=False, total=total
        )

    def _keyed(self, items: Iterable[Any], scenario: str | None) -> Iterable[Any]:
        key = scenario or self._single
        if key is None:
            return items  # already (key, item) pairs
        if key not in self.scenarios:
            raise KeyError(f"no scenario {key!r} in this pool (it has {', '.join(self.scenarios)})")
        if isinstance(items, collections.abc.Sized):
            return [(key, x) for x in items]
        return ((key, x) for x in items)

    def plan_goals(
        self,
        goals: Iterable[Any],
        *,
        scenario: str | None = None,
        chunk_size: int | None = None,
        ordered: bool = True,
        max_attempts: int = 3,
        progress: Any = False,
        keep_trees: bool = False,
        full: bool = False,
        **plan_options: Any,
    ) -> Iterator[ItemResult]:
        """Plans every goal (a text or a Goal); values are PlanRecords (PlanResults with
        ``full=True``). Goals are for `scenario` (a key), or for the pool's one Scenario, or
        else `(key, goal)` pairs. `plan_options` go to :func:`obtea_rs.plan`."""
        task = PlanTask(plan_options, keep_trees, full)
        items = self._keyed(goals, scenario)
        return self.map(task, items, chunk_size=chunk_size, ordered=ordered, max_attempts=max_attempts, progress=progress, desc="goals")

    def interpret_instructions(
        self,
        instructions: Iterable[Any],
        *,
        scenario: str | None = None,
        urls: list[str | None] | None = None,
        chunk_size: int = 1,
        ordered: bool = True,
        max_attempts: int = 3,
        progress: Any = False,
        **interpret_options: Any,
    ) -> Iterator[ItemResult]:
        """Interprets every instruction through an LLM server; values are InterpretRecords,
        and an instruction without an accepted goal gives an error record of type
        ``NoValidGoal``. Items as for :meth:`plan_goals`. Worker ``i`` talks to
        ``urls[i % len(urls)]`` (default: ``$OBTEA_LLM_URL``); chunks are single instructions
        (each takes seconds). `interpret_options` go to :func:`obtea_rs.interpret`."""
        task = InterpretTask(list(urls) if urls else [None], interpret_options)
        items = self._keyed(instructions, scenario)
        return self.map(task, items, chunk_size=chunk_size, ordered=ordered, max_attempts=max_attempts, progress=progress, desc="instructions")

    def close(self) -> None:
        """Stops the workers (Ray itself stays initialised)."""
        self._pool.close()

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _closing(pool: WorkerPool, results: Iterator[ItemResult]) -> Iterator[ItemResult]:
    try:
        yield from results
    finally:
        pool.close()


def map_items(task: Task, scenarios, items: Iterable[Any], *, backend: str = "process", workers: int | None = None, **options: Any) -> Iterator[ItemResult]:
    """:meth:`WorkerPool.map` on a pool made for this run (closed when the results are
    exhausted or the iterator is closed). `options`: those of `WorkerPool.map` and the
    backend options of WorkerPool."""
    run = {k: options.pop(k) for k in ("chunk_size", "ordered", "max_attempts", "progress", "desc") if k in options}
    pool = WorkerPool(scenarios, backend=backend, workers=workers, **options)
    return _closing(pool, pool.map(task, items, **run))


def plan_goals(
    scenario: obtea_rs.Scenario | Mapping[str, obtea_rs.Scenario],
    goals: Iterable[Any],
    *,
    backend: str = "process",
    workers: int | None = None,
    backend_options: Mapping[str, Any] | None = None,
    **options: Any,
) -> Iterator[ItemResult]:
    """:meth:`WorkerPool.plan_goals` on a pool made for this run: with one Scenario, `goals`
    are goal texts or Goals; with a mapping `{key: Scenario}`, `(key, goal)` pairs. `options`
    are those of `WorkerPool.plan_goals` (plan options included)."""
    pool = WorkerPool(scenario, backend=backend, workers=workers, **(backend_options or {}))
    return _closing(pool, pool.plan_goals(goals, **options))


def interpret_instructions(
    scenario: obtea_rs.Scenario | Mapping[str, obtea_rs.Scenario],
    instructions: Iterable[Any],
    *,
    backend: str = "process",
    workers: int | None = None,
    backend_options: Mapping[str, Any] | None = None,
    **options: Any,
) -> Iterator[ItemResult]:
    """:meth:`WorkerPool.interpret_instructions` on a pool made for this run (items as for
    :func:`plan_goals`)."""
    pool = WorkerPool(scenario, backend=backend, workers=workers, **(backend_options or {}))
    return _closing(pool, pool.interpret_instructions(instructions, **options))
