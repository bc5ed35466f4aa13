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
(``chunk_size``; by default about eight chunks per worker, so per-item overheads are amortised
when items are cheap) and results come back as :class:`ItemResult` records, in submission
order (``ordered=True``) or as they finish. A failing item gives an :class:`ItemError` record
and the run goes on. A worker that dies (killed, out of memory) loses nothing: the chunks it
held are submitted again, item by item, and each item is reported exactly once. An item whose
worker died ``max_attempts`` times while running it (such items run alone after a death, since
a broken process pool or a dead actor also fails the work queued with it, to tell which one
it was) is given up with an error record of type
``"WorkerLost"``.

Work is described by a *task*, a picklable object with ``setup(scenarios, worker) -> state``
(run once per worker; ``worker`` is its index) and ``run(state, item) -> value``;
:class:`PlanTask` and :class:`InterpretTask` are the built-in ones, :func:`map_items` runs any.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import itertools
import multiprocessing
import os
import pickle
import time
import traceback
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import obtea_rs

BACKENDS = ("serial", "process", "ray")


# ---------------------------------------------------------------- records


@dataclass(frozen=True)
class ItemError:
    """Why one item failed: the exception's class name and message, the worker's traceback,
    and the exception itself when it could be pickled (obtea_rs errors can)."""

    type: str
    message: str
    traceback: str = ""
    exception: BaseException | None = None

    @classmethod
    def from_exception(cls, e: BaseException) -> ItemError:
        tb = "".join(traceback.format_exception(type(e), e, e.__traceback__))
        try:
            pickle.loads(pickle.dumps(e))
            exc: BaseException | None = e
        except Exception:  # an exception that cannot cross a process boundary
            exc = None
        return cls(type(e).__name__, str(e), tb, exc)

    def __str__(self) -> str:
        return f"{self.type}: {self.message}"


@dataclass(frozen=True)
class ItemResult:
    """One input item's outcome: `value` (what the task returned) or `error`."""

    index: int
    """Position of the item in the input."""
    item: Any
    value: Any = None
    error: ItemError | None = None
    worker: str = ""
    """Which worker ran it, e.g. ``process-1``, ``ray-0``, ``serial``."""
    pid: int = 0
    """The worker's process id."""
    attempts: int = 1
    """1, or more when workers died while the item was in flight."""
    cpu: float = 0.0
    """CPU seconds the worker's thread spent on the item (``time.thread_time``)."""

    @property
    def ok(self) -> bool:
        return self.error is None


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


class Task(Protocol):
    def setup(self, scenarios: dict[str, obtea_rs.Scenario], worker: int) -> Any: ...
    def run(self, state: Any, item: Any) -> Any: ...


@dataclass
class PlanTask:
    """Items are ``(scenario_key, goal)``; values are PlanRecords (or the PlanResult itself
    with ``full=True``: it pickles with its scenario document)."""

    options: dict[str, Any] = field(default_factory=dict)
    """Keyword arguments of :func:`obtea_rs.plan`."""
    keep_trees: bool = False
    full: bool = False

    def setup(self, scenarios, worker):
        return scenarios

    def run(self, scenarios, item):
        key, goal = item
        sc = scenarios[key]
        r = obtea_rs.plan(sc, goal, **self.options)
        if self.full:
            return r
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


class WorkerState:
    """What a worker keeps: the scenarios (grounded once) and, per task, its `setup` state."""

    def __init__(self, scenarios: dict[str, obtea_rs.Scenario], index: int, name: str):
        self.scenarios, self.index, self.name = scenarios, index, name
        self._states: dict[bytes, Any] = {}

    def run_chunk(self, task: Task, chunk: list[tuple[int, Any]]):
        """`(worker name, pid, [(index, value, error, cpu seconds)])`; item failures are caught
        and kept."""
        key = pickle.dumps(task)
        if key not in self._states:
            if len(self._states) >= 8:  # a long-lived pool running many different tasks
                self._states.clear()
            self._states[key] = task.setup(self.scenarios, self.index)
        state = self._states[key]
        out = []
        for index, item in chunk:
            cpu = time.thread_time()
            try:
                value, error = task.run(state, item), None
            except Exception as e:  # reported per item, never fatal for the run
                value, error = None, ItemError.from_exception(e)
            out.append((index, value, error, time.thread_time() - cpu))
        return self.name, os.getpid(), out


# ---------------------------------------------------------------- pools


class Lost(Exception):
    """The worker running a chunk died; the chunk may be submitted again."""


class Pool(Protocol):
    """What the driver needs of a backend: `submit` a task's chunk, `wait` for at least one,
    where each finished handle maps to what `WorkerState.run_chunk` returned, or to Lost (the
    worker died) or another exception (the chunk could not be run or returned)."""

    workers: int
    name: str
    isolates_failures: bool
    """Whether a worker's death fails only the chunks that worker held."""

    def submit(self, task: Task, chunk: list[tuple[int, Any]]) -> Any: ...
    def wait(self, handles: list[Any]) -> list[tuple[Any, Any]]: ...
    def close(self) -> None: ...


_WORKER: WorkerState | None = None


def _init_process_worker(scenarios, counter):
    global _WORKER
    with counter.get_lock():
        index = counter.value
        counter.value += 1
    _WORKER = WorkerState(scenarios, index, f"process-{index}")


def _run_in_process_worker(task, chunk):
    return _WORKER.run_chunk(task, chunk)


class ProcessPool:
    """A concurrent.futures process pool, re-created when a worker dies (which breaks it and
    fails every chunk in flight: `isolates_failures` is False)."""

    name = "process"
    isolates_failures = False

    def __init__(self, scenarios, workers: int | None, mp_context=None):
        self.workers = workers or os.cpu_count() or 1
        self._ctx = mp_context or multiprocessing.get_context("spawn")
        self._scenarios = scenarios
        self._pool: cf.ProcessPoolExecutor | None = None
        self._owner: dict[cf.Future, cf.ProcessPoolExecutor] = {}

    def _executor(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            counter = self._ctx.Value("i", 0)
            self._pool = cf.ProcessPoolExecutor(
                self.workers, mp_context=self._ctx, initializer=_init_process_worker, initargs=(self._scenarios, counter)
            )
        return self._pool

    def submit(self, task, chunk):
        try:
            pool = self._executor()
            f = pool.submit(_run_in_process_worker, task, chunk)
        except cf.process.BrokenProcessPool:
            self._drop(pool)
            pool = self._executor()
            f = pool.submit(_run_in_process_worker, task, chunk)
        self._owner[f] = pool
        return f

    def _drop(self, pool):
        """Forgets `pool` if it is the current one (its futures all fail once it broke)."""
        if pool is self._pool:
            pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def wait(self, handles):
        done, _ = cf.wait(handles, return_when=cf.FIRST_COMPLETED)
        out = []
        for f in done:
            e = f.exception()
            pool = self._owner.pop(f)
            if isinstance(e, cf.process.BrokenProcessPool):
                self._drop(pool)
                out.append((f, Lost(str(e) or "a worker process died")))
            else:
                out.append((f, e if e is not None else f.result()))
        return out

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class SerialPool:
    """Runs each chunk at submission, in this process."""

    name = "serial"
    workers = 1
    isolates_failures = True

    def __init__(self, scenarios):
        self._worker = WorkerState(scenarios, 0, "serial")
        self._ids = itertools.count()
        self._done: dict[int, Any] = {}

    def submit(self, task, chunk):
        h = next(self._ids)
        self._done[h] = self._worker.run_chunk(task, chunk)
        return h

    def wait(self, handles):
        return [(h, self._done.pop(h)) for h in handles]

    def close(self):
        pass


# ---------------------------------------------------------------- the driver


@dataclass
class _Chunk:
    items: list[tuple[int, Any]]
    attempts: int = 1
    solo: bool = False
    """Submitted while nothing else ran, so a loss is its own doing."""


def drive(
    pool: Pool,
    task: Task,
    items: Iterable[Any],
    *,
    chunk_size: int,
    ordered: bool = True,
    max_attempts: int = 3,
    in_flight: int | None = None,
    progress=None,
    close: bool = True,
) -> Iterator[ItemResult]:
    """Feeds `items` to `task` on `pool` in chunks, at most `in_flight` chunks at a time (default: two per
    worker), resubmitting the chunks of dead workers, and yields one ItemResult per item."""
    if max_attempts < 1:
        raise ValueError("max_attempts must be at least 1")
    source = enumerate(items)
    by_index: dict[int, Any] = {}
    pending: dict[Any, _Chunk] = {}
    retry: collections.deque[_Chunk] = collections.deque()
    # Items that were in flight when a worker died. When one death fails every chunk in flight
    # (a process pool breaks as a whole), they run one at a time with nothing else, so a death
    # is blamed on the item that caused it and innocent neighbours are not given up.
    suspects: collections.deque[_Chunk] = collections.deque()
    precise = getattr(pool, "isolates_failures", False)
    finished: dict[int, ItemResult] = {}
    reported: set[int] = set()
    next_index = 0
    window = in_flight or 2 * pool.workers
    exhausted = False

    def fill():
        nonlocal exhausted
        while len(pending) < window:
            if any(c.solo for c in pending.values()):
                return
            if suspects:
                if pending:
                    return  # drain, then run the suspect alone
                chunk = suspects.popleft()
                chunk.solo = True
                pending[pool.submit(task, chunk.items)] = chunk
                return
            if retry:
                chunk = retry.popleft()
            elif not exhausted:
                batch = list(itertools.islice(source, chunk_size))
                if not batch:
                    exhausted = True
                    continue
                by_index.update(batch)
                chunk = _Chunk(batch)
            else:
                return
            pending[pool.submit(task, chunk.items)] = chunk

    def is_new(index: int) -> bool:
        return index >= next_index and index not in reported and index not in finished

    def finish(r: ItemResult):
        if is_new(r.index):
            finished[r.index] = r

    try:
        fill()
        while pending or finished:
            for handle, outcome in pool.wait(list(pending)) if pending else []:
                chunk = pending.pop(handle)
                if isinstance(outcome, Lost):
                    blamed = precise or chunk.solo
                    if len(chunk.items) == 1 and blamed and chunk.attempts >= max_attempts:
                        (index, item), = chunk.items
                        err = ItemError("WorkerLost", f"the worker died {chunk.attempts} times while running this item ({outcome})")
                        finish(ItemResult(index, item, error=err, attempts=chunk.attempts))
                    else:  # again, item by item, to isolate the one that kills its worker
                        again = [_Chunk([it], chunk.attempts + 1) for it in chunk.items]
                        (retry if precise else suspects).extendleft(reversed(again))
                elif isinstance(outcome, BaseException):
                    err = ItemError.from_exception(outcome)
                    for index, item in chunk.items:
                        finish(ItemResult(index, item, error=err, attempts=chunk.attempts))
                else:
                    worker, pid, values = outcome
                    for index, value, error, cpu in values:
                        if is_new(index):
                            finish(ItemResult(index, by_index[index], value, error, worker, pid, chunk.attempts, cpu))
            fill()
            while finished:
                key = next_index if ordered else next(iter(finished))
                if key not in finished:
                    break
                r = finished.pop(key)
                reported.add(key)
                by_index.pop(key, None)
                while next_index in reported:
                    reported.discard(next_index)
                    next_index += 1
                if progress is not None:
                    progress.update(1)
                yield r
    finally:
        if close:
            pool.close()
        if progress is not None:
            progress.close()


def default_chunk_size(n_items: int | None, workers: int) -> int:
    """About eight chunks per worker, between 1 and 64 items each (16 for unsized inputs)."""
    if n_items is None:
        return 16
    return max(1, min(64, -(-n_items // (8 * workers))))


def _progress_bar(progress, total: int | None, desc: str):
    if progress is False or progress is None:
        return None
    if progress is not True:
        return progress  # a tqdm-like object with update() and close()
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, desc=desc, unit="item")


def make_pool(backend: str, scenarios: dict[str, obtea_rs.Scenario], workers: int | None, **options) -> Pool:
    if backend == "serial":
        return SerialPool(scenarios)
    if backend == "process":
        return ProcessPool(scenarios, workers, options.get("mp_context"))
    if backend == "ray":
        from . import ray as obtea_ray

        return obtea_ray.RayPool(scenarios, workers, address=options.get("ray_address"), actor_options=options.get("actor_options"))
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
        bar = _progress_bar(progress, n, desc)
        return drive(self._pool, task, items, chunk_size=size, ordered=ordered, max_attempts=max_attempts, progress=bar, close=False)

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
